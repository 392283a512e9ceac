/* ig_audit_log_report: report.md, CSV, JSON and SVG of `ig-audit log`. */
#include "host_sim/audit/ig_audit_log.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/audit/ig_audit_plot.h"
#include "host_sim/audit/ig_audit_report.h"

static const char *basis_name(ig_monitor_basis b)
{
    return (b == IG_MONITOR_BASIS_ISO) ? "ISO/TS 15066 Annex A"
           : (b == IG_MONITOR_BASIS_MIN) ? "the lower of the paper model and ISO/TS 15066"
                                         : "the paper's collision model";
}

static void write_md(FILE *f, const void *ctx)
{
    const ig_audit_log_result *res = ctx;
    const ig_monitor_config *mc = &res->opts.app.monitor;
    char now[32];
    ig_audit_now_utc(now, sizeof now);
    const uint64_t total = ig_audit_log_total_findings(res);
    const char *why = ig_audit_log_inconclusive(res);
    fprintf(f, "# Log audit: %s\n\nWritten by `ig-audit log` on %s. How to read it: docs/audit.md.\n\n",
            res->file_name, now);
    if (why != NULL) {
        /* nothing was checked: never "clean" (docs/audit.md, Input) */
        fprintf(f, "**Result: INCONCLUSIVE: %s.** The log holds nothing the audit can check: it shows neither that "
                   "the monitor kept its limits nor that it broke them (%llu limit, %llu safe-stop, %llu protection "
                   "findings).\n\n",
                why, (unsigned long long)res->n_findings[IG_AUDIT_FIND_LIMIT],
                (unsigned long long)res->n_findings[IG_AUDIT_FIND_STOP],
                (unsigned long long)res->n_findings[IG_AUDIT_FIND_PROTECTION]);
    } else {
        fprintf(f, "**Result: %s** (%llu limit, %llu safe-stop, %llu protection findings).\n\n",
                (total == 0u) ? "clean, no finding" : "FINDINGS",
                (unsigned long long)res->n_findings[IG_AUDIT_FIND_LIMIT],
                (unsigned long long)res->n_findings[IG_AUDIT_FIND_STOP],
                (unsigned long long)res->n_findings[IG_AUDIT_FIND_PROTECTION]);
    }
    fprintf(f, "## Inputs\n\n| input | value |\n|---|---|\n");
    fprintf(f, "| log | `%s`: %llu lines, %llu frames, %llu lines skipped, %.6f .. %.6f s |\n", res->file_name,
            (unsigned long long)res->lines, (unsigned long long)res->records, (unsigned long long)res->skipped,
            res->time_first_s, res->time_last_s);
    fprintf(f, "| frames | %llu native, %llu CiA 402, %llu unknown ids (ignored), %llu error frames |\n",
            (unsigned long long)res->frames_native, (unsigned long long)res->frames_cia402,
            (unsigned long long)res->frames_unknown, (unsigned long long)res->frames_error);
    fprintf(f, "| E2E first frames | cyclic ids: synchronise only (not a finding); event ids (FAULT_RESET, "
               "CONFIG_REQUEST): %llu first frames used, as the monitor does |\n",
            (unsigned long long)res->frames_event_first);
    fprintf(f, "| robot | `%s` (%s) |\n", res->opts.robot->name,
            (res->opts.robot->source != NULL) ? res->opts.robot->source : "-");
    fprintf(f, "| profile | %s, cycle %u us, E2E max delta %u |\n",
            (res->opts.app.profile == IG_APP_PROFILE_CIA402) ? "CiA 402" : "native", (unsigned)res->opts.app.cycle_us,
            (unsigned)res->opts.app.e2e_max_delta_counter);
    fprintf(f, "| limit basis | %s |\n", basis_name(mc->basis));
    fprintf(f, "| collision model | %s, default parameters (models/collision, docs/model.md) |\n",
            IG_COLLISION_MODEL_VERSION);
    fprintf(f, "| uncertainty factor | %.3f |\n", (double)mc->model_uncertainty_factor);
    fprintf(f, "| tolerances | nasal %.1f N, larynx %.1f N, chest %.1f N and %.1f mm, frontal %.1f N |\n",
            (double)mc->force_limit_N[IG_REGION_NASAL], (double)mc->force_limit_N[IG_REGION_LARYNX],
            (double)mc->force_limit_N[IG_REGION_CHEST], (double)mc->chest_deflection_limit_mm,
            (double)mc->force_limit_N[IG_REGION_FRONTAL]);
    fprintf(f, "| guarded | regions:");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if (mc->region_guarded[r]) {
            fprintf(f, " %s", ig_collision_site_name((ig_region)r));
        }
    }
    fprintf(f, "; contact cases:%s%s; points mask 0x%X |\n", mc->contact_guarded[0] ? " free" : "",
            mc->contact_guarded[1] ? " clamped" : "", (unsigned)mc->point_mask);
    fprintf(f, "| latency allowance | a_max %.3f m/s^2 x (cycle %.4f s + latency %.4f s) = %.4f m/s |\n",
            (double)mc->cart_accel_max_m_s2, (double)mc->cycle_s, (double)mc->latency_s,
            (double)mc->cart_accel_max_m_s2 * ((double)mc->cycle_s + (double)mc->latency_s));
    fprintf(f, "| supervision | stale %u, input fault %u, overspeed %u cycles (tol %.3f m/s), stop ramp %u, stop "
               "timeout %u cycles |\n",
            (unsigned)mc->stale_cycles, (unsigned)mc->input_fault_cycles, (unsigned)mc->overspeed_cycles,
            (double)mc->overspeed_tol_m_s, (unsigned)mc->stop_ramp_cycles, (unsigned)mc->stop_timeout_cycles);
    fprintf(f, "\n");
    ig_audit_report_weakened(f, &res->opts.weakened);
    fprintf(f, "## Method\n\nEvery frame is decoded with the protocol's codecs (E2E checked per id). A cycle "
               "ends at each STATUS frame (cycle numbers count them from 0). Per cycle and monitored point, in double "
               "precision: the clamped command's point speed J_v(q) dq, the reflected mass along it, the allowed "
               "impact speed for that mass (full collision model: fine curve at the grid mass at or above, the exact "
               "model where the curve cannot decide; or ISO/TS 15066), compared with speed + allowance. Stop rules "
               "and their slack: docs/audit.md.\n\n");
    fprintf(f, "## Results\n\n| quantity | value |\n|---|---|\n");
    fprintf(f, "| cycles | %llu |\n", (unsigned long long)res->n_cycles);
    fprintf(f, "| RUN cycles without a complete clamped command | %llu |\n",
            (unsigned long long)res->cycles_missing_command);
    fprintf(f, "| cycles decided by the exact model | %llu |\n", (unsigned long long)res->exact_evaluations);
    if (res->curve != NULL) {
        fprintf(f, "| fine curve | %zu masses %.4g..%.4g kg, ratio %.3f, %lu model runs |\n", res->curve->n,
                res->curve->mass_kg[0], res->curve->mass_kg[res->curve->n - 1u], res->curve->ratio, res->curve->n_sims);
    }
    if (res->time_backwards) {
        fprintf(f, "| note | timestamps go backwards somewhere: the order of the lines was used |\n");
    }
    fprintf(f, "\n## Findings\n\n");
    if (total == 0u) {
        fprintf(f, "None.\n");
    } else {
        fprintf(f, "| cycle | line | time (s) | class | finding |\n|---|---|---|---|---|\n");
        for (size_t i = 0u; i < res->n_kept; i++) {
            const ig_audit_finding *x = &res->findings[i];
            fprintf(f, "| %llu | %llu | %.6f | %s | %s%s |\n", (unsigned long long)x->cycle, (unsigned long long)x->line,
                    (double)x->time_us * 1e-6, ig_audit_finding_class_name(x->cls), x->what,
                    x->exact ? " (exact model)" : "");
        }
        if (res->n_kept < total) {
            fprintf(f, "\n%llu further findings are counted but not listed.\n",
                    (unsigned long long)(total - res->n_kept));
        }
    }
    fprintf(f, "\n## Figures and data\n\n- `speed.svg`: per cycle, the largest ratio of (commanded point speed + "
               "allowance) to the allowed speed over the monitored points; above 1 is a violation. Source: "
               "`cycles.csv`.\n- `cycles.csv`: every cycle (state, alpha, per point speed, mass, allowed speed).\n"
               "- `findings.csv`, `findings.json`: the findings above.\n");
}

bool ig_audit_log_write_report(const ig_audit_log_result *res, const char *dir, char *err, size_t err_len)
{
    if (!ig_audit_mkdir(dir, err, err_len)) {
        return false;
    }
    bool ok = true;
    if (!ig_audit_write_file(dir, "report.md", write_md, res, &ok, err, err_len)) {
        return false;
    }
    FILE *f = ig_audit_open_in(dir, "findings.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "cycle,line,time_s,class,can_id,point,region,speed_m_s,allowance_m_s,allowed_m_s,mass_kg,exact,what\n");
    for (size_t i = 0u; i < res->n_kept; i++) {
        const ig_audit_finding *x = &res->findings[i];
        fprintf(f, "%llu,%llu,%.6f,%s,0x%03X,%d,%d,%.6g,%.6g,%.6g,%.6g,%d,\"", (unsigned long long)x->cycle,
                (unsigned long long)x->line, (double)x->time_us * 1e-6, ig_audit_finding_class_name(x->cls),
                (unsigned)x->can_id, x->point, x->region, x->speed_m_s, x->allowance_m_s, x->allowed_m_s, x->mass_kg,
                x->exact ? 1 : 0);
        for (const char *s = x->what; *s != '\0'; s++) {
            if (*s == '"') {
                fputc('"', f);
            }
            fputc(*s, f);
        }
        fprintf(f, "\"\n");
    }
    ok = ig_audit_close_ok(f, ok);
    f = ig_audit_open_in(dir, "findings.json", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "{\n  \"audit\": \"log\",\n  \"file\": ");
    ig_audit_json_str(f, res->file_name);
    fprintf(f, ",\n  \"robot\": ");
    ig_audit_json_str(f, res->opts.robot->name);
    fprintf(f, ",\n  \"model_version\": ");
    ig_audit_json_str(f, IG_COLLISION_MODEL_VERSION);
    const char *why = ig_audit_log_inconclusive(res);
    fprintf(f, ",\n  \"result\": \"%s\",\n  \"inconclusive_reason\": ",
            (why != NULL) ? "inconclusive" : ((ig_audit_log_total_findings(res) == 0u) ? "clean" : "findings"));
    if (why != NULL) {
        ig_audit_json_str(f, why);
    } else {
        fputs("null", f);
    }
    fprintf(f, ",\n  \"cycles\": %llu,\n  \"counts\": {\"limit\": %llu, \"safe_stop\": %llu, \"protection\": %llu},\n"
               "  \"findings\": [",
            (unsigned long long)res->n_cycles, (unsigned long long)res->n_findings[0],
            (unsigned long long)res->n_findings[1], (unsigned long long)res->n_findings[2]);
    for (size_t i = 0u; i < res->n_kept; i++) {
        const ig_audit_finding *x = &res->findings[i];
        fprintf(f, "%s\n    {\"cycle\": %llu, \"line\": %llu, \"time_s\": %.6f, \"class\": \"%s\", \"can_id\": %u, "
                   "\"point\": %d, \"region\": %d, \"speed_m_s\": ",
                (i > 0u) ? "," : "", (unsigned long long)x->cycle, (unsigned long long)x->line,
                (double)x->time_us * 1e-6, ig_audit_finding_class_name(x->cls), (unsigned)x->can_id, x->point,
                x->region);
        ig_audit_json_num(f, x->speed_m_s);
        ig_audit_json_key_num(f, "allowed_m_s", x->allowed_m_s);
        ig_audit_json_key_num(f, "mass_kg", x->mass_kg);
        ig_audit_json_key_str(f, "what", x->what);
        fprintf(f, "}");
    }
    fprintf(f, "\n  ]\n}\n");
    ok = ig_audit_close_ok(f, ok);
    f = ig_audit_open_in(dir, "cycles.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    const size_t np = res->opts.robot->n_points;
    fprintf(f, "cycle,line,time_s,state,stop_output,alpha,have_clamped");
    for (size_t p = 0u; p < np; p++) {
        const char *n = res->opts.robot->points[p].name;
        fprintf(f, ",%s_speed_cmd_m_s,%s_mass_cmd_kg,%s_allowed_m_s,%s_speed_meas_m_s", n, n, n, n);
    }
    fprintf(f, "\n");
    double *t = malloc(((size_t)res->n_cycles + 1u) * sizeof *t);
    double *ratio = malloc(((size_t)res->n_cycles + 1u) * sizeof *ratio);
    const ig_monitor_config *mc = &res->opts.app.monitor;
    const double allowance = (double)mc->cart_accel_max_m_s2 * ((double)mc->cycle_s + (double)mc->latency_s);
    for (uint64_t k = 0u; k < res->n_cycles; k++) {
        const ig_audit_log_cycle *c = &res->cycles[k];
        fprintf(f, "%llu,%llu,%.6f,%u,%d,%.4f,%d", (unsigned long long)k, (unsigned long long)c->line,
                (double)c->time_us * 1e-6, (unsigned)c->state, c->stop_output ? 1 : 0, (double)c->alpha,
                c->have_clamped ? 1 : 0);
        double worst = 0.0;
        for (size_t p = 0u; p < np; p++) {
            fprintf(f, ",%.6g,%.6g,%.6g,%.6g", c->speed_cmd[p], c->mass_cmd[p], c->allowed_cmd[p], c->speed_meas[p]);
            if (isfinite(c->allowed_cmd[p]) && (c->allowed_cmd[p] > 0.0)) {
                worst = fmax(worst, (c->speed_cmd[p] + allowance) / c->allowed_cmd[p]);
            }
        }
        fprintf(f, "\n");
        if ((t != NULL) && (ratio != NULL)) {
            t[k] = (double)k;
            ratio[k] = worst;
        }
    }
    ok = ig_audit_close_ok(f, ok);
    if ((t != NULL) && (ratio != NULL)) {
        ig_audit_plot pl;
        ig_audit_plot_init(&pl, "Commanded speed + allowance over allowed speed (worst point, per cycle)", "cycle",
                           "ratio (violation above 1)", false);
        (void)ig_audit_plot_add_series(&pl, t, ratio, (size_t)res->n_cycles, "worst point", false, false);
        (void)ig_audit_plot_add_hline(&pl, 1.0, "limit", false);
        pl.caption = "data: cycles.csv (speed_cmd + allowance) / allowed, cycles with a commanded motion";
        char path[1024];
        ok = ig_audit_path(path, sizeof path, dir, "speed.svg") && ig_audit_plot_write(&pl, path) && ok;
    }
    free(t);
    free(ratio);
    if (!ok) {
        (void)snprintf(err, err_len, "--out: write error in %s", dir);
    }
    return ok;
}
