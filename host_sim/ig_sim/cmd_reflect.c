/* ig-sim reflect: position, velocity and reflected mass of a monitored point
 * of a shipped robot (models/rbd), in double precision, with the firmware's
 * float value next to it.
 *
 *   ig-sim reflect --robot NAME --q q1,...,qn [--point NAME]
 *                  [--dir x,y,z | --dq v1,...,vn] [--payload KG] [--json]
 *
 * The direction is --dir, or the point's velocity J_v dq with --dq; with
 * neither, the reflected mass reported is the worst direction's (the
 * largest over all directions). --payload is a point mass at the flange
 * origin. Bad input (unknown robot or point, wrong number of joints, a
 * joint outside its limits, a zero direction or velocity, NaN, a malformed
 * number, a payload outside 0..IG_RBD_PAYLOAD_MAX_KG) prints one line on
 * stderr and exits 2. */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "host_sim/common/ig_cli_args.h"
#include "models/rbd/ig_rbd.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *robot;
    const char *q;
    const char *point;
    const char *dir;
    const char *dq;
    const char *payload;
    int json;
} reflect_args;

static void reflect_usage(FILE *f)
{
    fprintf(f, "usage: ig-sim reflect --robot NAME --q q1,...,qn [--point NAME] [--dir x,y,z | --dq v1,...,vn]\n"
               "                      [--payload KG] [--json]\n"
               "robots:");
    for (size_t i = 0; i < ig_robot_count(); i++) {
        fprintf(f, " %s", ig_robot_at(i)->name);
    }
    fprintf(f, "\n");
}

/* Parses "a,b,c" into exactly `want` finite doubles (want <= max). Returns
 * the count parsed, -1 for a malformed number, -2 for a non-finite one. */
static int parse_list(const char *s, double *out, int max)
{
    return ig_args_decimal_list(s, out, max); /* decimal only, host_sim/common/ig_cli_args.h */
}

static int list_error(FILE *err, const char *opt, int got, int want, int max)
{
    if (got == -2) {
        fprintf(err, "ig-sim reflect: %s: NaN or infinite value (finite numbers only)\n", opt);
    } else if (got < 0) {
        fprintf(err, "ig-sim reflect: %s: malformed number (comma-separated decimals expected)\n", opt);
    } else if (got > max) {
        fprintf(err, "ig-sim reflect: %s: more than %d values given, %d expected\n", opt, max, want);
    } else {
        fprintf(err, "ig-sim reflect: %s: %d values given, %d expected\n", opt, got, want);
    }
    return 2;
}

static int parse_args(int argc, char **argv, reflect_args *a, FILE *out, FILE *err, int *help)
{
    memset(a, 0, sizeof *a);
    *help = 0;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if ((strcmp(o, "--help") == 0) || (strcmp(o, "-h") == 0)) {
            reflect_usage(out);
            *help = 1;
            return 0;
        }
        if (strcmp(o, "--json") == 0) {
            a->json = 1;
            continue;
        }
        const char **slot = NULL;
        if (strcmp(o, "--robot") == 0) {
            slot = &a->robot;
        } else if (strcmp(o, "--q") == 0) {
            slot = &a->q;
        } else if (strcmp(o, "--point") == 0) {
            slot = &a->point;
        } else if (strcmp(o, "--dir") == 0) {
            slot = &a->dir;
        } else if (strcmp(o, "--dq") == 0) {
            slot = &a->dq;
        } else if (strcmp(o, "--payload") == 0) {
            slot = &a->payload;
        } else {
            fprintf(err, "ig-sim reflect: unknown option '%s' (see ig-sim reflect --help)\n", o);
            return 2;
        }
        if (i + 1 >= argc) {
            fprintf(err, "ig-sim reflect: %s needs a value\n", o);
            return 2;
        }
        *slot = argv[++i];
    }
    if ((a->robot == NULL) || (a->q == NULL)) {
        fprintf(err, "ig-sim reflect: --robot and --q are required (see ig-sim reflect --help)\n");
        return 2;
    }
    if ((a->dir != NULL) && (a->dq != NULL)) {
        fprintf(err, "ig-sim reflect: give --dir or --dq, not both\n");
        return 2;
    }
    return 0;
}

static void print_vec_json(FILE *f, const double *v, int n)
{
    fprintf(f, "[");
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s%.9g", i ? ", " : "", v[i]);
    }
    fprintf(f, "]");
}

static int reflect_run(int argc, char **argv, FILE *out, FILE *err)
{
    reflect_args a;
    int help = 0;
    int rc = parse_args(argc, argv, &a, out, err, &help);
    if ((rc != 0) || help) {
        return rc;
    }
    const ig_robot_desc *d = ig_robot_find(a.robot);
    if (d == NULL) {
        fprintf(err, "ig-sim reflect: --robot: unknown robot '%s' (accepted:", a.robot);
        for (size_t i = 0; i < ig_robot_count(); i++) {
            fprintf(err, " %s", ig_robot_at(i)->name);
        }
        fprintf(err, ")\n");
        return 2;
    }
    const int n = d->n_joints;
    double q[IG_MAX_JOINTS];
    int got = parse_list(a.q, q, IG_MAX_JOINTS);
    if (got != n) {
        return list_error(err, "--q", got, n, IG_MAX_JOINTS);
    }
    for (int i = 0; i < n; i++) {
        const ig_joint_desc *j = &d->joints[i];
        if ((q[i] < j->pos_min) || (q[i] > j->pos_max)) {
            fprintf(err, "ig-sim reflect: --q: joint %d (%s) = %g outside its limits [%g, %g] %s\n", i + 1, j->name,
                    q[i], j->pos_min, j->pos_max, j->type == IG_JOINT_REVOLUTE ? "rad" : "m");
            return 2;
        }
    }
    int point = 0;
    if (a.point != NULL) {
        point = -1;
        for (int p = 0; p < d->n_points; p++) {
            if (strcmp(d->points[p].name, a.point) == 0) {
                point = p;
            }
        }
        if (point < 0) {
            fprintf(err, "ig-sim reflect: --point: robot %s has no point '%s' (accepted:", d->name, a.point);
            for (int p = 0; p < d->n_points; p++) {
                fprintf(err, " %s", d->points[p].name);
            }
            fprintf(err, ")\n");
            return 2;
        }
    }
    double payload_kg = 0.0;
    if (a.payload != NULL) {
        got = parse_list(a.payload, &payload_kg, 1);
        if (got != 1) {
            return list_error(err, "--payload", got, 1, 1);
        }
        if ((payload_kg < 0.0) || (payload_kg > IG_RBD_PAYLOAD_MAX_KG)) {
            fprintf(err, "ig-sim reflect: --payload: %g kg outside [0, %g] kg\n", payload_kg, IG_RBD_PAYLOAD_MAX_KG);
            return 2;
        }
    }
    double dq[IG_MAX_JOINTS] = {0};
    double u[3] = {0, 0, 0};
    const char *dir_source = "worst";
    if (a.dq != NULL) {
        got = parse_list(a.dq, dq, IG_MAX_JOINTS);
        if (got != n) {
            return list_error(err, "--dq", got, n, IG_MAX_JOINTS);
        }
        for (int i = 0; i < n; i++) {
            if (fabs(dq[i]) > d->joints[i].vel_max) {
                fprintf(err, "ig-sim reflect: --dq: joint %d (%s) speed %g beyond its limit %g %s\n", i + 1,
                        d->joints[i].name, dq[i], d->joints[i].vel_max,
                        d->joints[i].type == IG_JOINT_REVOLUTE ? "rad/s" : "m/s");
                return 2;
            }
        }
        dir_source = "velocity";
    } else if (a.dir != NULL) {
        got = parse_list(a.dir, u, 3);
        if (got != 3) {
            return list_error(err, "--dir", got, 3, 3);
        }
        dir_source = "given";
    }

    /* double model (the host's) and float model (the firmware's) */
    ig_rbd_model_d md;
    ig_rbd_model_f mf;
    ig_inertial pl = {payload_kg, {0, 0, 0}, {0, 0, 0, 0, 0, 0}};
    if ((ig_rbd_model_init_d(&md, d) != IG_OK) || (ig_rbd_model_init_f(&mf, d) != IG_OK)) {
        fprintf(err, "ig-sim reflect: the description of %s failed validation\n", d->name);
        return 1;
    }
    if (a.payload != NULL) {
        (void)ig_rbd_set_payload_d(&md, &pl);
        (void)ig_rbd_set_payload_f(&mf, &pl);
    }
    ig_rbd_state_d sd;
    ig_rbd_state_f sf;
    float qf[IG_MAX_JOINTS];
    for (int i = 0; i < n; i++) {
        /* a value at a limit may round outside it in float: step inward */
        const float mid = (float)(0.5 * (d->joints[i].pos_min + d->joints[i].pos_max));
        qf[i] = (float)q[i];
        for (int k = 0; (k < 4) && (((double)qf[i] < d->joints[i].pos_min) || ((double)qf[i] > d->joints[i].pos_max)); k++) {
            qf[i] = nextafterf(qf[i], mid);
        }
    }
    ig_status st = ig_rbd_update_d(&md, q, &sd);
    ig_status stf = ig_rbd_update_f(&mf, qf, &sf);
    if ((st != IG_OK) || (stf != IG_OK)) {
        fprintf(err, "ig-sim reflect: evaluation failed (status %d / %d): mass matrix not positive definite\n", (int)st,
                (int)stf);
        return 1;
    }
    const uint8_t pt = (uint8_t)point;
    double v[3] = {0, 0, 0};
    if (a.dq != NULL) {
        ig_rbd_point_velocity_d(&sd, pt, dq, v);
        u[0] = v[0];
        u[1] = v[1];
        u[2] = v[2];
    }
    double un = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if ((a.dir != NULL || a.dq != NULL) && !(un > 1e-9)) {
        fprintf(err, "ig-sim reflect: %s: zero direction (|u| = %g; the point %s)\n", a.dq ? "--dq" : "--dir", un,
                a.dq ? "does not move at this velocity" : "needs a non-zero direction");
        return 2;
    }
    double mass, mass_f;
    double worst = ig_rbd_worst_reflected_mass_d(&sd, pt);
    double worst_f = (double)ig_rbd_worst_reflected_mass_f(&sf, pt);
    if (un > 0.0) {
        for (int k = 0; k < 3; k++) {
            u[k] /= un;
        }
        float uf[3] = {(float)u[0], (float)u[1], (float)u[2]};
        mass = ig_rbd_reflected_mass_along_d(&sd, pt, u);
        mass_f = (double)ig_rbd_reflected_mass_along_f(&sf, pt, uf);
    } else {
        mass = worst;
        mass_f = worst_f;
    }
    double mc[9], eig[3], vec[9];
    (void)ig_rbd_reflected_mass_matrix_d(&sd, pt, mc);
    (void)ig_rbd_reflected_mass_eig_d(&sd, pt, eig, vec);
    const int capped = (mass >= IG_RBD_MASS_CAP_KG);
    const ig_point_desc *pd = &d->points[point];

    if (a.json) {
        fprintf(out, "{\"robot\": \"%s\", \"point\": \"%s\", \"radius_m\": %.9g, \"payload_kg\": %.9g, \"q\": ",
                d->name, pd->name, pd->radius_m, payload_kg);
        print_vec_json(out, q, n);
        fprintf(out, ", \"position_m\": ");
        print_vec_json(out, sd.point_pos_m[point], 3);
        fprintf(out, ", \"velocity_m_s\": ");
        if (a.dq != NULL) {
            print_vec_json(out, v, 3);
        } else {
            fprintf(out, "null");
        }
        fprintf(out, ", \"direction\": ");
        if (un > 0.0) {
            print_vec_json(out, u, 3);
        } else {
            fprintf(out, "null");
        }
        fprintf(out, ", \"direction_source\": \"%s\", \"reflected_mass_kg\": %.9g, \"reflected_mass_firmware_kg\": %.9g",
                dir_source, mass, mass_f);
        fprintf(out, ", \"worst_reflected_mass_kg\": %.9g, \"capped\": %s, \"mass_cap_kg\": %.9g, \"mc_kg\": [", worst,
                capped ? "true" : "false", IG_RBD_MASS_CAP_KG);
        for (int r = 0; r < 3; r++) {
            fprintf(out, "%s", r ? ", " : "");
            print_vec_json(out, &mc[3 * r], 3);
        }
        fprintf(out, "], \"mc_eigenvalues_kg\": ");
        print_vec_json(out, eig, 3);
        fprintf(out, "}\n");
    } else {
        fprintf(out, "robot %s, point %s (contact radius %.3f m), payload %.3f kg\n", d->name, pd->name, pd->radius_m,
                payload_kg);
        fprintf(out, "position_m            %10.6f %10.6f %10.6f\n", sd.point_pos_m[point][0], sd.point_pos_m[point][1],
                sd.point_pos_m[point][2]);
        if (a.dq != NULL) {
            fprintf(out, "velocity_m_s          %10.6f %10.6f %10.6f   (|v| = %.6f m/s)\n", v[0], v[1], v[2], un);
        }
        if (un > 0.0) {
            fprintf(out, "direction (%-8s)   %10.6f %10.6f %10.6f\n", dir_source, u[0], u[1], u[2]);
            fprintf(out, "reflected_mass_kg     %.6g%s\n", mass, capped ? "   (capped: near-singular direction)" : "");
        } else {
            fprintf(out, "reflected_mass_kg     %.6g   (worst direction: no --dir or --dq given)%s\n", mass,
                    capped ? ", capped" : "");
        }
        fprintf(out, "firmware (float)      %.6g   (never lighter than the double value)\n", mass_f);
        fprintf(out, "worst_direction_kg    %.6g\n", worst);
        fprintf(out, "M_c_kg (eq. 3)        %12.6g %12.6g %12.6g\n", mc[0], mc[1], mc[2]);
        fprintf(out, "                      %12.6g %12.6g %12.6g\n", mc[3], mc[4], mc[5]);
        fprintf(out, "                      %12.6g %12.6g %12.6g\n", mc[6], mc[7], mc[8]);
        fprintf(out, "mc_eigenvalues_kg     %12.6g %12.6g %12.6g   (cap %g kg)\n", eig[0], eig[1], eig[2],
                IG_RBD_MASS_CAP_KG);
    }
    return 0;
}

int ig_sim_cmd_reflect(int argc, char **argv)
{
    return reflect_run(argc, argv, stdout, stderr);
}
