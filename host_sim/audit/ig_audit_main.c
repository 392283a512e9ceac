/* build/ig-audit: the speed-limit audits (docs/audit.md).
 *
 *   ig-audit design --robot R [--payload KG] [--tool NAME] [--model paper|iso|both]
 *                   [--samples N] [--seed S] [--out DIR] [--quiet]
 *   ig-audit log FILE.log --robot R [--config FILE] [--profile native|cia402]
 *                   [--rate HZ] [--out DIR] [--quiet]
 * Bad arguments: one line naming the argument, exit 2. design: exit 0.
 * log: exit 0 clean, 1 findings, 2 unreadable input (FILE:LINE: reason) or
 * an inconclusive log (FILE: no frames / FILE: no monitor status cycles). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/targets/linux/ig_config_file.h"
#include "host_sim/audit/ig_audit_design.h"
#include "host_sim/audit/ig_audit_log.h"
#include "host_sim/audit/ig_audit_report.h"
#include "host_sim/common/ig_cli_args.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: ig-audit design --robot R [--payload KG] [--tool none|default|NAME] [--model paper|iso|both]\n"
               "                       [--config FILE] [--samples N] [--seed S] [--out DIR] [--quiet]\n"
               "       ig-audit log FILE.log --robot R [--config FILE] [--profile native|cia402] [--rate HZ]\n"
               "                       [--out DIR] [--quiet]\n"
               "  design: the configuration's allowed speeds over the workspace (docs/audit.md)\n"
               "    --robot R        shipped robot\n"
               "    --payload KG     payload at the flange, decimal kg\n"
               "    --tool T         none, default or a tool NAME\n"
               "    --model M        paper, iso or both (default)\n"
               "    --config FILE    the monitor's configuration file: its limits (weakened settings are flagged)\n"
               "    --samples N      workspace samples, decimal\n"
               "    --seed S         random seed, decimal\n"
               "    --out DIR        report directory (default audit-design)\n"
               "    --quiet          no progress lines\n"
               "  log: a candump -L log of impactguard (--log) checked cycle by cycle\n"
               "    --robot R        the robot the log was recorded with\n"
               "    --config FILE    the monitor's configuration file (weakened settings are flagged)\n"
               "    --profile P      native (default) or cia402\n"
               "    --rate HZ        the monitor's rate, 10..4000 (default 1000)\n"
               "    --out DIR        report directory (default audit-log)\n"
               "    --quiet          no progress lines\n"
               "  --help, -h         this text (also after design or log)\n"
               "Numbers are decimal; each option at most once.\n");
}

static int bad(const char *what)
{
    fprintf(stderr, "ig-audit: %s\n", what);
    return 2;
}

/* decimal only (host_sim/common/ig_cli_args.h) */
static bool parse_u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    return ig_args_uint(s, lo, hi, out);
}

static bool parse_double(const char *s, double lo, double hi, double *out)
{
    return ig_args_decimal(s, lo, hi, out);
}

/* The configuration's weakened settings, for the reports and stdout. */
static void copy_weakened(const ig_target_settings *ts, const char *config, ig_audit_weakened *w)
{
    memset(w, 0, sizeof *w);
    if (config == NULL) {
        return;
    }
    (void)snprintf(w->config_file, sizeof w->config_file, "%s", config);
    for (size_t i = 0u; (i < ts->n_weakened) && (i < sizeof w->key / sizeof w->key[0]); i++) {
        const ig_config_weakened *x = &ts->weakened[i];
        (void)snprintf(w->key[i], sizeof w->key[i], "%s", x->key);
        (void)snprintf(w->value[i], sizeof w->value[i], "%s", x->value);
        (void)snprintf(w->reference[i], sizeof w->reference[i], "%s", x->reference);
        (void)snprintf(w->reason[i], sizeof w->reason[i], "%s", x->reason);
        w->line[i] = x->line;
        w->override_line[i] = x->override_line;
        w->n = i + 1u;
    }
}

/* design --config: the monitor's limits of the file (as ig-audit log and
 * impactguard read it) replace the defaults. */
static int design_config(const char *config, ig_audit_design_opts *o)
{
    static ig_target_settings ts;
    ig_target_settings_defaults(&ts);
    if (ig_app_config_default(&ts.app, o->robot, IG_APP_PROFILE_NATIVE, 1000u) != IG_OK) {
        return bad("design: no default configuration for this robot");
    }
    char err[512];
    if (ig_config_load_file(config, &ts, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-audit design: %s\n", err);
        return 2;
    }
    const ig_monitor_config *mc = &ts.app.monitor;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        o->limits.region_guarded[r] = mc->region_guarded[r];
        o->limits.force_limit_N[r] = (double)mc->force_limit_N[r];
    }
    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
        o->limits.contact_guarded[c] = mc->contact_guarded[c];
    }
    o->limits.deflection_limit_mm = (double)mc->chest_deflection_limit_mm;
    o->limits.uncertainty_factor = (double)mc->model_uncertainty_factor;
    copy_weakened(&ts, config, &o->weakened);
    return 0;
}

static int cmd_design(int argc, char **argv)
{
    const char *robot = NULL;
    const char *out = "audit-design";
    const char *config = NULL;
    ig_audit_design_opts o;
    ig_audit_design_opts_default(&o, NULL);
    o.threads = 2;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--quiet") == 0) {
            o.quiet = true;
            continue;
        }
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        }
        if (v == NULL) {
            fprintf(stderr, "ig-audit design: %s: value missing\n", a);
            return 2;
        }
        i++;
        if (strcmp(a, "--robot") == 0) {
            robot = v;
        } else if (strcmp(a, "--payload") == 0) {
            if (!parse_double(v, 0.0, IG_RBD_PAYLOAD_MAX_KG, &o.payload_kg)) {
                fprintf(stderr, "ig-audit design: --payload: '%s' (a number of kg in 0..%g)\n", v, IG_RBD_PAYLOAD_MAX_KG);
                return 2;
            }
        } else if (strcmp(a, "--tool") == 0) {
            o.tool_name = v;
        } else if (strcmp(a, "--model") == 0) {
            if (strcmp(v, "paper") == 0) {
                o.models = IG_AUDIT_DESIGN_PAPER;
            } else if (strcmp(v, "iso") == 0) {
                o.models = IG_AUDIT_DESIGN_ISO;
            } else if (strcmp(v, "both") == 0) {
                o.models = IG_AUDIT_DESIGN_BOTH;
            } else {
                fprintf(stderr, "ig-audit design: --model: '%s' (paper, iso or both)\n", v);
                return 2;
            }
        } else if (strcmp(a, "--samples") == 0) {
            if (!parse_u64(v, 1u, IG_AUDIT_DESIGN_MAX_SAMPLES, &o.samples)) {
                fprintf(stderr, "ig-audit design: --samples: '%s' (an integer in 1..%llu)\n", v,
                        (unsigned long long)IG_AUDIT_DESIGN_MAX_SAMPLES);
                return 2;
            }
        } else if (strcmp(a, "--seed") == 0) {
            if (!parse_u64(v, 0u, UINT64_MAX, &o.seed)) {
                fprintf(stderr, "ig-audit design: --seed: '%s' (an unsigned integer)\n", v);
                return 2;
            }
        } else if (strcmp(a, "--out") == 0) {
            out = v;
        } else if (strcmp(a, "--config") == 0) {
            config = v;
        } else {
            fprintf(stderr, "ig-audit design: unknown option '%s' (see ig-audit --help)\n", a);
            return 2;
        }
    }
    if (robot == NULL) {
        return bad("design: --robot: missing (a shipped robot, e.g. panda)");
    }
    o.robot = ig_robot_find(robot);
    if (o.robot == NULL) {
        fprintf(stderr, "ig-audit design: --robot: unknown robot '%s'\n", robot);
        return 2;
    }
    if (config != NULL) {
        const int crc = design_config(config, &o);
        if (crc != 0) {
            return crc;
        }
    }
    static ig_audit_design_result res;
    char err[512];
    ig_status st = ig_audit_design_run(&o, &res, err, sizeof err);
    if (st != IG_OK) {
        fprintf(stderr, "ig-audit design: %s\n", err);
        (void)ig_audit_withdraw(out, "ig-audit design", err);
        ig_audit_design_free(&res);
        return 2;
    }
    if (!ig_audit_design_write_report(&res, out, err, sizeof err)) {
        fprintf(stderr, "ig-audit design: %s\n", err);
        (void)ig_audit_withdraw(out, "ig-audit design", err);
        ig_audit_design_free(&res);
        return 2;
    }
    printf("ig-audit design: %s, %llu samples in %.2f s (sweep %.2f s): speed allowed everywhere: paper %.4f m/s, "
           "ISO %.4f m/s; report in %s/report.md\n",
           o.robot->name, (unsigned long long)o.samples, res.total_s, res.sweep_s, res.v_everywhere[0],
           res.v_everywhere[1], out);
    ig_audit_print_weakened(stdout, "ig-audit design", &o.weakened);
    ig_audit_design_free(&res);
    return 0;
}

static int cmd_log(int argc, char **argv)
{
    const char *robot = NULL;
    const char *file = NULL;
    const char *config = NULL;
    const char *out = "audit-log";
    ig_app_profile profile = IG_APP_PROFILE_NATIVE;
    uint64_t rate = 1000u;
    bool quiet = false;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] != '-') {
            if (file != NULL) {
                fprintf(stderr, "ig-audit log: more than one log file ('%s')\n", a);
                return 2;
            }
            file = a;
            continue;
        }
        if (strcmp(a, "--quiet") == 0) {
            quiet = true;
            continue;
        }
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        }
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (v == NULL) {
            fprintf(stderr, "ig-audit log: %s: value missing\n", a);
            return 2;
        }
        i++;
        if (strcmp(a, "--robot") == 0) {
            robot = v;
        } else if (strcmp(a, "--config") == 0) {
            config = v;
        } else if (strcmp(a, "--out") == 0) {
            out = v;
        } else if (strcmp(a, "--rate") == 0) {
            if (!parse_u64(v, 10u, 4000u, &rate)) {
                fprintf(stderr, "ig-audit log: --rate: '%s' (an integer in 10..4000 Hz)\n", v);
                return 2;
            }
        } else if (strcmp(a, "--profile") == 0) {
            if (strcmp(v, "native") == 0) {
                profile = IG_APP_PROFILE_NATIVE;
            } else if (strcmp(v, "cia402") == 0) {
                profile = IG_APP_PROFILE_CIA402;
            } else {
                fprintf(stderr, "ig-audit log: --profile: '%s' (native or cia402)\n", v);
                return 2;
            }
        } else {
            fprintf(stderr, "ig-audit log: unknown option '%s' (see ig-audit --help)\n", a);
            return 2;
        }
    }
    if (file == NULL) {
        return bad("log: the log file is missing (ig-audit log FILE.log --robot R)");
    }
    if (robot == NULL) {
        return bad("log: --robot: missing (a shipped robot, e.g. panda)");
    }
    const ig_robot_desc *rd = ig_robot_find(robot);
    if (rd == NULL) {
        fprintf(stderr, "ig-audit log: --robot: unknown robot '%s'\n", robot);
        return 2;
    }
    static ig_audit_log_opts o;
    (void)ig_audit_log_opts_default(&o, rd);
    o.quiet = quiet;
    static ig_target_settings ts;
    ig_target_settings_defaults(&ts);
    if (ig_app_config_default(&ts.app, rd, profile, (uint32_t)rate) != IG_OK) {
        return bad("log: --rate: refused by the application defaults");
    }
    char err[512];
    if ((config != NULL) && (ig_config_load_file(config, &ts, err, sizeof err) != IG_OK)) {
        fprintf(stderr, "ig-audit log: %s\n", err);
        (void)ig_audit_withdraw(out, "ig-audit log", err);
        return 2;
    }
    o.app = ts.app;
    copy_weakened(&ts, config, &o.weakened);
    FILE *fp = fopen(file, "r");
    if (fp == NULL) {
        fprintf(stderr, "ig-audit log: %s: cannot open (%s)\n", file, strerror(errno));
        (void)ig_audit_withdraw(out, "ig-audit log", "the log cannot be opened");
        return 2;
    }
    static ig_audit_log_result res;
    ig_status st = ig_audit_log_run(&o, fp, file, &res, err, sizeof err);
    (void)fclose(fp);
    if (st != IG_OK) {
        /* an unreadable log has no verdict: withdraw any earlier one in --out */
        fprintf(stderr, "ig-audit log: %s\n", err);
        (void)ig_audit_withdraw(out, "ig-audit log", err);
        ig_audit_log_free(&res);
        return 2;
    }
    if (!ig_audit_log_write_report(&res, out, err, sizeof err)) {
        fprintf(stderr, "ig-audit log: %s\n", err);
        (void)ig_audit_withdraw(out, "ig-audit log", err);
        ig_audit_log_free(&res);
        return 2;
    }
    const char *why = ig_audit_log_inconclusive(&res);
    if (why != NULL) {
        /* nothing to check is not "clean": one line, exit 2 (the report
         * just written says INCONCLUSIVE, so no stale clean one remains) */
        fprintf(stderr, "ig-audit log: %s: %s\n", file, why);
        ig_audit_log_free(&res);
        return 2;
    }
    const uint64_t n = ig_audit_log_total_findings(&res);
    printf("ig-audit log: %s: %llu cycles, %llu findings (%llu limit, %llu safe stop, %llu protection); report in "
           "%s/report.md\n",
           file, (unsigned long long)res.n_cycles, (unsigned long long)n, (unsigned long long)res.n_findings[0],
           (unsigned long long)res.n_findings[1], (unsigned long long)res.n_findings[2], out);
    ig_audit_print_weakened(stdout, "ig-audit log", &o.weakened);
    for (size_t i = 0u; (i < res.n_kept) && (i < 20u); i++) {
        const ig_audit_finding *x = &res.findings[i];
        printf("  cycle %llu (line %llu): %s: %s\n", (unsigned long long)x->cycle, (unsigned long long)x->line,
               ig_audit_finding_class_name(x->cls), x->what);
    }
    const int rc = ig_audit_log_exit_code(&res);
    ig_audit_log_free(&res);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if ((strcmp(argv[1], "--help") == 0) || (strcmp(argv[1], "-h") == 0)) {
        usage(stdout);
        return 0;
    }
    char err[256];
    if (!ig_args_check_repeats(argc, argv, 2, "ig-audit", NULL, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (strcmp(argv[1], "design") == 0) {
        return cmd_design(argc, argv);
    }
    if (strcmp(argv[1], "log") == 0) {
        return cmd_log(argc, argv);
    }
    fprintf(stderr, "ig-audit: unknown command '%s' (design or log)\n", argv[1]);
    return 2;
}
