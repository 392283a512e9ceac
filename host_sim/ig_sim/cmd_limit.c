/* ig-sim limit: one monitor step on the host, printing everything the step
 * decides.
 *
 *   ig-sim limit --robot R --q q1,...,qn --dq-cmd c1,...,cn
 *                [--dq d1,...,dn] [--payload KG] [--basis map|iso|min]
 *                [--frontal] [--json]
 *
 * The monitor is initialised with ig_monitor_config_default(robot) (basis
 * and frontal guarding can be changed), brought from START_UP to RUN with
 * startup_cycles of consistent measured data ending at --q with velocity
 * --dq (default 0; positions advance by the trapezoid rule, so the
 * consistency check passes), the payload (if any) requested at standstill
 * before that, and then one step with the command --dq-cmd is printed.
 * A region the configuration does not guard has no limit: its allowed
 * speed, predicted force and force limit print as null (JSON) or "not
 * guarded" / "-" (text), never as the monitor's internal "unlimited"
 * placeholder, which would read like a real limit.
 * Exit 0 on success, 2 on bad arguments (one line naming the argument and
 * the accepted range). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "host_sim/common/ig_cli_args.h"

#include "firmware/monitor/ig_monitor.h"
#include "models/rbd/ig_robot.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the one vocabulary (models/core/ig_body.h) */

/* [p, end) is a decimal number, not hex or inf/nan (host_sim/common/ig_cli_args.h) */
static bool decimal_token(const char *p, const char *end)
{
    char tok[64];
    const size_t n = (size_t)(end - p);
    if (n >= sizeof tok) {
        return false;
    }
    memcpy(tok, p, n);
    tok[n] = '\0';
    return ig_args_decimal_syntax(tok);
}
static const char *region_name(int r)
{
    return ig_region_name((int32_t)r);
}

/* "key": value per region, null where the region is not guarded */
static void json_regions(const ig_monitor_config *cfg, const float v[IG_REGION_COUNT])
{
    printf("{");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        printf("%s\"%s\": ", (r > 0) ? ", " : "", region_name(r));
        if (cfg->region_guarded[r]) {
            printf("%.9g", (double)v[r]);
        } else {
            printf("null");
        }
    }
    printf("}");
}

/* a point's allowed speed, null when no guarded region applies to it (no
 * limit, not the "unlimited" placeholder) */
static void json_limit(const ig_monitor_point_out *po)
{
    if (po->region_active_mask != 0u) {
        printf("%.9g", (double)po->v_allowed_m_s);
    } else {
        printf("null");
    }
}

/* the same for the text tables: "none" when no guarded region applies */
static const char *text_limit(const ig_monitor_point_out *po, char *buf, size_t len)
{
    if (po->region_active_mask != 0u) {
        (void)snprintf(buf, len, "%.4f", (double)po->v_allowed_m_s);
    } else {
        (void)snprintf(buf, len, "none");
    }
    return buf;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: ig-sim limit --robot R --q q1,..,qn --dq-cmd c1,..,cn [--dq d1,..,dn] [--payload KG]\n"
               "                    [--basis map|iso|min] [--frontal] [--json]\n"
               "  runs the monitor into RUN at --q (measured velocity --dq, default 0) and prints one step\n"
               "  for the command --dq-cmd (rad/s): alpha, limiting point/region, per point reflected mass,\n"
               "  speeds, allowed speed and predicted forces.\n");
}

/* Parses "a,b,c" into out[0..n-1]; returns the count or -1 on error. */
static int parse_list(const char *s, double *out, int max)
{
    int n = 0;
    const char *p = s;
    while (*p != '\0') {
        if (n >= max) {
            return -1;
        }
        char *end = NULL;
        errno = 0;
        double v = strtod(p, &end);
        if ((end == p) || (errno != 0) || !isfinite(v) || !decimal_token(p, end)) {
            return -1;
        }
        out[n++] = v;
        if (*end == ',') {
            p = end + 1;
            if (*p == '\0') {
                return -1;
            }
        } else if (*end == '\0') {
            p = end;
        } else {
            return -1;
        }
    }
    return n;
}

/* "link7a at s=1" etc.: the limiting element of the whole surface */
static const char *limiting_element(const ig_robot_desc *d, const ig_monitor_state *st, const ig_monitor_outputs *o,
                                    char *buf, size_t len)
{
    if (o->limiting_point >= 0) {
        (void)snprintf(buf, len, "%s", d->points[o->limiting_point].name);
    } else if (o->limiting_capsule >= 0) {
        (void)snprintf(buf, len, "%s at s=%.0f", ig_monitor_capsule_name(st, (uint8_t)o->limiting_capsule),
                       (double)o->limiting_capsule_s);
    } else {
        (void)snprintf(buf, len, "none");
    }
    return buf;
}

static void print_json_capsules(const ig_monitor_state *st, const ig_monitor_config *cfg, const ig_monitor_outputs *o)
{
    (void)cfg;
    printf("  \"limiting_capsule\": ");
    if (o->limiting_capsule >= 0) {
        printf("{\"name\": \"%s\", \"s\": %.9g},\n", ig_monitor_capsule_name(st, (uint8_t)o->limiting_capsule),
               (double)o->limiting_capsule_s);
    } else {
        printf("null,\n");
    }
    printf("  \"capsules\": [\n");
    for (int c = 0; c < (int)o->n_capsules; c++) {
        const ig_monitor_capsule_out *co = &o->capsule[c];
        printf("    {\"name\": \"%s\", \"speed_meas_m_s\": %.9g, \"speed_cmd_m_s\": %.9g, \"impact_speed_m_s\": %.9g, "
               "\"mass_kg\": %.9g, \"v_allowed_m_s\": %.9g, \"alpha\": %.9g, \"fast_s\": %.9g, \"limiting_region\": ",
               ig_monitor_capsule_name(st, (uint8_t)c), (double)co->speed_meas_m_s, (double)co->speed_cmd_m_s,
               (double)co->impact_speed_m_s, (double)co->mass_kg, (double)co->v_allowed_m_s, (double)co->alpha,
               (double)co->fast_s);
        if (co->limiting_region >= 0) {
            printf("\"%s\"}", region_name(co->limiting_region));
        } else {
            printf("null}");
        }
        printf("%s\n", (c + 1 < (int)o->n_capsules) ? "," : "");
    }
    printf("  ],\n");
}

/* a predicted force: a number, or null when it is not a finite prediction
 * (beyond the map: the monitor stops there, there is no force to print) */
static void json_force(float f)
{
    if (isfinite(f) && (f < 0.5f * FLT_MAX)) {
        printf("%.9g", (double)f);
    } else {
        printf("null");
    }
}

/* per region forces: null where not guarded or not a finite prediction */
static void json_force_regions(const ig_monitor_config *cfg, const float v[IG_REGION_COUNT])
{
    printf("{");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        printf("%s\"%s\": ", (r > 0) ? ", " : "", region_name(r));
        if (cfg->region_guarded[r]) {
            json_force(v[r]);
        } else {
            printf("null");
        }
    }
    printf("}");
}

static void print_json(const ig_robot_desc *d, const ig_monitor_state *st, const ig_monitor_config *cfg,
                       const ig_monitor_outputs *o, int deciding)
{
    printf("{\n  \"robot\": \"%s\",\n", d->name);
    printf("  \"region_guarded\": {");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        printf("%s\"%s\": %s", (r > 0) ? ", " : "", region_name(r), cfg->region_guarded[r] ? "true" : "false");
    }
    printf("},\n");
    printf("  \"state\": \"%s\",\n  \"fault\": \"%s\",\n", ig_monitor_state_name(o->state), ig_monitor_fault_name(o->fault));
    printf("  \"stop_output\": %s,\n", o->stop_output ? "true" : "false");
    printf("  \"alpha\": %.9g,\n", (double)o->alpha);
    char el[64];
    printf("  \"limiting_element\": \"%s\",\n", limiting_element(d, st, o, el, sizeof el));
    if (o->limiting_capsule >= 0) {
        const ig_monitor_capsule_out *lc = &o->capsule[o->limiting_capsule];
        printf("  \"limiting_element_v_allowed_m_s\": %.9g,\n  \"limiting_element_impact_speed_m_s\": %.9g,\n",
               (double)lc->v_allowed_m_s, (double)lc->impact_speed_m_s);
    } else if (o->limiting_point >= 0) {
        const ig_monitor_point_out *lp = &o->point[o->limiting_point];
        printf("  \"limiting_element_v_allowed_m_s\": %.9g,\n  \"limiting_element_impact_speed_m_s\": %.9g,\n",
               (double)lp->v_allowed_m_s, (double)lp->impact_speed_m_s);
    } else {
        printf("  \"limiting_element_v_allowed_m_s\": null,\n  \"limiting_element_impact_speed_m_s\": null,\n");
    }
    print_json_capsules(st, cfg, o);
    printf("  \"limiting_point\": %s%s%s,\n", (o->limiting_point >= 0) ? "\"" : "",
           (o->limiting_point >= 0) ? d->points[o->limiting_point].name : "null", (o->limiting_point >= 0) ? "\"" : "");
    if (o->limiting_region >= 0) {
        printf("  \"limiting_region\": \"%s\",\n", region_name(o->limiting_region));
    } else {
        printf("  \"limiting_region\": null,\n");
    }
    const ig_monitor_point_out *dp = &o->point[deciding];
    printf("  \"deciding_point\": \"%s\",\n", d->points[deciding].name);
    printf("  \"reflected_mass_kg\": %.9g,\n", (double)dp->reflected_mass_kg);
    printf("  \"v_allowed_m_s\": ");
    json_limit(dp);
    printf(",\n");
    printf("  \"impact_speed_m_s\": %.9g,\n", (double)dp->impact_speed_m_s);
    printf("  \"predicted_force_N\": ");
    json_force_regions(cfg, o->predicted_force_N);
    printf(",\n  \"payload_status\": %d,\n  \"payload_mass_kg\": %.9g,\n", (int)o->payload_status,
           (double)o->payload_mass_kg);
    printf("  \"dq_out_rad_s\": [");
    for (int j = 0; j < (int)d->n_joints; j++) {
        printf("%s%.9g", (j > 0) ? ", " : "", (double)o->dq_out_rad_s[j]);
    }
    printf("],\n  \"points\": [\n");
    for (int p = 0; p < (int)d->n_points; p++) {
        const ig_monitor_point_out *po = &o->point[p];
        printf("    {\"name\": \"%s\", \"monitored\": %s, \"pos_m\": [%.6g, %.6g, %.6g], ", d->points[p].name,
               po->monitored ? "true" : "false", (double)po->pos_m[0], (double)po->pos_m[1], (double)po->pos_m[2]);
        printf("\"speed_meas_m_s\": %.9g, \"speed_cmd_m_s\": %.9g, \"speed_clamped_m_s\": %.9g, "
               "\"allowance_m_s\": %.9g, \"impact_speed_m_s\": %.9g, \"reflected_mass_kg\": %.9g, "
               "\"v_allowed_m_s\": ",
               (double)po->speed_meas_m_s, (double)po->speed_cmd_m_s, (double)po->speed_clamped_m_s,
               (double)po->allowance_m_s, (double)po->impact_speed_m_s, (double)po->reflected_mass_kg);
        json_limit(po);
        printf(", \"alpha\": %.9g, \"limiting_region\": ", (double)po->alpha);
        if (po->limiting_region >= 0) {
            printf("\"%s\", ", region_name(po->limiting_region));
        } else {
            printf("null, ");
        }
        printf("\"region_active\": {");
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            printf("%s\"%s\": %s", (r > 0) ? ", " : "", region_name(r),
                   (((po->region_active_mask >> r) & 1u) != 0u) ? "true" : "false");
        }
        printf("}, \"predicted_force_N\": ");
        json_force_regions(cfg, po->predicted_force_N);
        printf(", \"force_limit_N\": ");
        json_regions(cfg, po->force_limit_N);
        printf(", \"allowed_speed_m_s\": ");
        json_regions(cfg, po->allowed_speed_m_s);
        printf("}%s\n", (p + 1 < (int)d->n_points) ? "," : "");
    }
    printf("  ]\n}\n");
}

static void print_text(const ig_robot_desc *d, const ig_monitor_state *st, const ig_monitor_config *cfg,
                       const ig_monitor_outputs *o, int deciding)
{
    char el[64];
    printf("robot %s: state %s, fault %s, stop output %s\n", d->name, ig_monitor_state_name(o->state),
           ig_monitor_fault_name(o->fault), o->stop_output ? "asserted" : "released");
    printf("alpha %.6f  limiting point %s  limiting region %s\n", (double)o->alpha,
           (o->limiting_point >= 0) ? d->points[o->limiting_point].name : "none", region_name(o->limiting_region));
    printf("limiting element %s (of %d named points and %d capsules)\n", limiting_element(d, st, o, el, sizeof el),
           (int)d->n_points, (int)o->n_capsules);
    char lim[32];
    printf("deciding point %s: reflected mass %.4f kg, v_allowed %s m/s\n", d->points[deciding].name,
           (double)o->point[deciding].reflected_mass_kg, text_limit(&o->point[deciding], lim, sizeof lim));
    printf("dq_out rad/s:");
    for (int j = 0; j < (int)d->n_joints; j++) {
        printf(" %.6f", (double)o->dq_out_rad_s[j]);
    }
    printf("\n%-10s %9s %9s %9s %9s %9s %9s %6s  %-8s %s\n", "point", "m_kg", "v_meas", "v_cmd", "v_clamp", "v_impact",
           "v_allow", "alpha", "region", "force N (frontal nasal larynx chest)");
    for (int p = 0; p < (int)d->n_points; p++) {
        const ig_monitor_point_out *po = &o->point[p];
        printf("%-10s %9.4f %9.4f %9.4f %9.4f %9.4f %9s %6.4f  %-8s", d->points[p].name,
               (double)po->reflected_mass_kg, (double)po->speed_meas_m_s, (double)po->speed_cmd_m_s,
               (double)po->speed_clamped_m_s, (double)po->impact_speed_m_s, text_limit(po, lim, sizeof lim),
               (double)po->alpha, region_name(po->limiting_region));
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            if (cfg->region_guarded[r]) {
                printf(" %.1f", (double)po->predicted_force_N[r]);
            } else {
                printf(" -");
            }
        }
        printf("\n");
    }
    printf("allowed speed m/s per region (worst guarded contact case):\n%-10s", "point");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        printf(" %12s", region_name(r));
    }
    printf("\n");
    for (int p = 0; p < (int)d->n_points; p++) {
        printf("%-10s", d->points[p].name);
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            if (cfg->region_guarded[r]) {
                printf(" %12.4f", (double)o->point[p].allowed_speed_m_s[r]);
            } else {
                printf(" %12s", "not guarded");
            }
        }
        printf("\n");
    }
    printf("%-10s %9s %9s %9s %9s %9s %6s  %-8s %s\n", "capsule", "m_kg", "v_meas", "v_cmd", "v_impact", "v_allow",
           "alpha", "region", "fast end");
    for (int c = 0; c < (int)o->n_capsules; c++) {
        const ig_monitor_capsule_out *co = &o->capsule[c];
        printf("%-10s %9.4f %9.4f %9.4f %9.4f %9.4f %6.4f  %-8s s=%.0f\n", ig_monitor_capsule_name(st, (uint8_t)c),
               (double)co->mass_kg, (double)co->speed_meas_m_s, (double)co->speed_cmd_m_s,
               (double)co->impact_speed_m_s, (double)co->v_allowed_m_s, (double)co->alpha,
               region_name(co->limiting_region), (double)co->fast_s);
    }
}

int ig_sim_cmd_limit(int argc, char **argv)
{
    const char *robot_name = NULL;
    const char *q_arg = NULL;
    const char *cmd_arg = NULL;
    const char *dq_arg = NULL;
    double payload_kg = -1.0;
    bool json = false;
    bool frontal = false;
    int basis = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has_val = (i + 1) < argc;
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--json") == 0) {
            json = true;
        } else if (strcmp(a, "--frontal") == 0) {
            frontal = true;
        } else if ((strcmp(a, "--robot") == 0) && has_val) {
            robot_name = argv[++i];
        } else if ((strcmp(a, "--q") == 0) && has_val) {
            q_arg = argv[++i];
        } else if ((strcmp(a, "--dq-cmd") == 0) && has_val) {
            cmd_arg = argv[++i];
        } else if ((strcmp(a, "--dq") == 0) && has_val) {
            dq_arg = argv[++i];
        } else if ((strcmp(a, "--payload") == 0) && has_val) {
            if (!ig_args_decimal(argv[++i], 0.0, HUGE_VAL, &payload_kg)) {
                fprintf(stderr, "ig-sim limit: --payload: expected a mass in kg >= 0, got '%s'\n", argv[i]);
                return 2;
            }
        } else if ((strcmp(a, "--basis") == 0) && has_val) {
            const char *b = argv[++i];
            if (strcmp(b, "map") == 0) {
                basis = (int)IG_MONITOR_BASIS_MAP;
            } else if (strcmp(b, "iso") == 0) {
                basis = (int)IG_MONITOR_BASIS_ISO;
            } else if (strcmp(b, "min") == 0) {
                basis = (int)IG_MONITOR_BASIS_MIN;
            } else {
                fprintf(stderr, "ig-sim limit: --basis: expected map, iso or min, got '%s'\n", b);
                return 2;
            }
        } else {
            fprintf(stderr, "ig-sim limit: unknown or incomplete argument '%s' (see ig-sim limit --help)\n", a);
            return 2;
        }
    }
    if (robot_name == NULL) {
        fprintf(stderr, "ig-sim limit: --robot: required (panda, panda_hand, iiwa14, ur5e, ...)\n");
        return 2;
    }
    const ig_robot_desc *d = ig_robot_find(robot_name);
    if (d == NULL) {
        fprintf(stderr, "ig-sim limit: --robot: unknown robot '%s' (accepted: panda, panda_hand, iiwa14, ur5e, "
                        "test_1link, test_2link, test_kr6)\n",
                robot_name);
        return 2;
    }
    const int nj = (int)d->n_joints;
    double q[IG_MAX_JOINTS] = {0};
    double c[IG_MAX_JOINTS] = {0};
    double dq[IG_MAX_JOINTS] = {0};
    if ((q_arg == NULL) || (parse_list(q_arg, q, IG_MAX_JOINTS) != nj)) {
        fprintf(stderr, "ig-sim limit: --q: expected %d comma-separated joint positions (rad) for %s\n", nj, d->name);
        return 2;
    }
    if ((cmd_arg == NULL) || (parse_list(cmd_arg, c, IG_MAX_JOINTS) != nj)) {
        fprintf(stderr, "ig-sim limit: --dq-cmd: expected %d comma-separated joint velocities (rad/s) for %s\n", nj,
                d->name);
        return 2;
    }
    if ((dq_arg != NULL) && (parse_list(dq_arg, dq, IG_MAX_JOINTS) != nj)) {
        fprintf(stderr, "ig-sim limit: --dq: expected %d comma-separated joint velocities (rad/s) for %s\n", nj,
                d->name);
        return 2;
    }
    for (int j = 0; j < nj; j++) {
        const ig_joint_desc *jd = &d->joints[j];
        if ((q[j] < jd->pos_min) || (q[j] > jd->pos_max)) {
            fprintf(stderr, "ig-sim limit: --q: joint %d (%s) = %g outside [%g, %g]\n", j + 1, jd->name, q[j],
                    jd->pos_min, jd->pos_max);
            return 2;
        }
        if (fabs(c[j]) > jd->vel_max) {
            fprintf(stderr, "ig-sim limit: --dq-cmd: joint %d (%s) = %g outside [-%g, %g] rad/s\n", j + 1, jd->name,
                    c[j], jd->vel_max, jd->vel_max);
            return 2;
        }
        if (fabs(dq[j]) > jd->vel_max) {
            fprintf(stderr, "ig-sim limit: --dq: joint %d (%s) = %g outside [-%g, %g] rad/s\n", j + 1, jd->name,
                    dq[j], jd->vel_max, jd->vel_max);
            return 2;
        }
    }

    static ig_monitor_config cfg;
    static ig_monitor_state st;
    static ig_monitor_inputs in;
    static ig_monitor_outputs out;
    ig_monitor_config_default(&cfg, d);
    if (basis >= 0) {
        cfg.basis = (ig_monitor_basis)basis;
    }
    if (frontal) {
        cfg.region_guarded[IG_REGION_FRONTAL] = true;
    }
    if ((payload_kg >= 0.0) && (payload_kg > (double)cfg.payload_mass_max_kg)) {
        fprintf(stderr, "ig-sim limit: --payload: %g kg outside [0, %g] kg (the rated payload of %s)\n", payload_kg,
                (double)cfg.payload_mass_max_kg, d->name);
        return 2;
    }
    if (ig_monitor_init(&st, &cfg) != IG_OK) {
        fprintf(stderr, "ig-sim limit: the default configuration was refused: %s\n", ig_monitor_fault_name(st.fault));
        return 2;
    }
    /* measured velocity profile: 0 for the payload cycle, then dq; the
     * positions follow the trapezoid rule backwards from q */
    const int n_pre = (int)cfg.startup_cycles + 1;
    const int n_total = n_pre + 1; /* + the printed step */
    double qs[64][IG_MAX_JOINTS];
    double dqs[64][IG_MAX_JOINTS];
    for (int j = 0; j < nj; j++) {
        qs[n_total - 1][j] = q[j];
        for (int k = 0; k < n_total; k++) {
            dqs[k][j] = (k == 0) ? 0.0 : dq[j];
        }
        for (int k = n_total - 2; k >= 0; k--) {
            qs[k][j] = qs[k + 1][j] - (0.5 * (dqs[k][j] + dqs[k + 1][j]) * (double)cfg.cycle_s);
            if (qs[k][j] < d->joints[j].pos_min) {
                qs[k][j] = d->joints[j].pos_min;
            }
            if (qs[k][j] > d->joints[j].pos_max) {
                qs[k][j] = d->joints[j].pos_max;
            }
        }
    }
    ig_monitor_inputs_clear(&in);
    for (int k = 0; k < n_total; k++) {
        bool last = (k == n_total - 1);
        for (int j = 0; j < nj; j++) {
            in.q_rad[j] = (float)qs[k][j];
            in.dq_rad_s[j] = (float)dqs[k][j];
            in.meas_age_cycles[j] = 0u;
            /* pre-roll: the command follows the measured motion */
            in.dq_cmd_rad_s[j] = last ? (float)c[j] : (float)dqs[k][j];
            in.cmd_age_cycles[j] = 0u;
        }
        in.payload_request = (k == 0) && (payload_kg >= 0.0);
        if (in.payload_request) {
            memset(&in.payload, 0, sizeof in.payload);
            in.payload.mass_kg = (float)payload_kg;
        }
        ig_monitor_step(&st, &in, &out);
    }
    if ((payload_kg >= 0.0) && (out.payload_status != IG_MONITOR_PAYLOAD_APPLIED)) {
        fprintf(stderr, "ig-sim limit: --payload: the monitor refused %g kg (status %d)\n", payload_kg,
                (int)out.payload_status);
        return 2;
    }
    /* the point that decides: the limiting one, else the smallest own alpha
     * (ties: the least speed margin) */
    int deciding = 0;
    float best_alpha = 2.0f;
    float best_margin = 1.0e30f;
    for (int p = 0; p < (int)d->n_points; p++) {
        const ig_monitor_point_out *po = &out.point[p];
        float margin = po->v_allowed_m_s - po->impact_speed_m_s;
        if (po->monitored && ((po->alpha < best_alpha) || ((po->alpha == best_alpha) && (margin < best_margin)))) {
            best_alpha = po->alpha;
            best_margin = margin;
            deciding = p;
        }
    }
    if (out.limiting_point >= 0) {
        deciding = out.limiting_point;
    }
    if (json) {
        print_json(d, &st, &cfg, &out, deciding);
    } else {
        print_text(d, &st, &cfg, &out, deciding);
    }
    return 0;
}
