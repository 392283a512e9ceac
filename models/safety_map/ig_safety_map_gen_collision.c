/* ig_safety_map_gen_collision: the map generator over models/collision, and
 * its command line (shared by ig-sim map and build/ig-mapgen). */
#include "models/safety_map/ig_safety_map_gen_collision.h"

#include "host_sim/common/ig_cli_args.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static ig_status sim_cb(void *ctx, ig_region site, ig_contact_case contact, double mass_kg, double speed_m_s,
                        double *force_N, double *deflection_mm)
{
    const ig_map_collision_ctx *c = ctx;
    ig_injury_indices out;
    ig_status st = ig_collision_simulate(&c->params, site, mass_kg, speed_m_s, contact, &out, NULL);
    if (st == IG_OK) {
        *force_N = out.peak_force_N;
        *deflection_mm = (site == IG_REGION_CHEST) ? out.chest_deflection_mm : 0.0;
    }
    return st;
}

/* appends one "name = value" line; %.17g so the listing pins every bit */
static void add_param(char *buf, size_t cap, const char *name, double value)
{
    size_t len = strlen(buf);
    if (len < cap) {
        (void)snprintf(buf + len, cap - len, "  %s = %.17g\n", name, value);
    }
}

/* FNV-1a over the listing: a short digest that changes with any parameter */
static uint32_t fnv1a(const char *s)
{
    uint32_t h = 2166136261u;
    for (const char *p = s; *p != '\0'; p++) {
        h ^= (uint32_t)(unsigned char)*p;
        h *= 16777619u;
    }
    return h;
}

ig_status ig_map_model_from_collision(ig_map_collision_ctx *ctx, const ig_collision_params *params_or_NULL,
                                      ig_map_model *model)
{
    if ((ctx == NULL) || (model == NULL)) {
        return IG_E_ARG;
    }
    memset(ctx, 0, sizeof *ctx);
    if (params_or_NULL != NULL) {
        ctx->params = *params_or_NULL;
    } else {
        ig_collision_params_default(&ctx->params);
    }
    ig_status st = ig_collision_params_validate(&ctx->params);
    if (st != IG_OK) {
        return st;
    }
    const ig_collision_params *p = &ctx->params;
    char *d = ctx->description;
    size_t cap = sizeof ctx->description;
    (void)snprintf(d, cap, "Parameters (ig_collision_params, models/collision/ig_collision_params.c;\n"
                           "sources and assumptions in docs/model.md):\n");
#define P(field) add_param(d, cap, #field, (double)p->field)
    P(torso_mass_kg);
    P(torso_length_m);
    P(torso_com_m);
    P(torso_inertia_hip_kgm2);
    P(neck_mass_kg);
    P(neck_length_m);
    P(neck_com_m);
    P(neck_inertia_kgm2);
    P(head_mass_kg);
    P(head_com_m);
    P(head_inertia_kgm2);
    P(neck_k_flexion_Nm_rad);
    P(neck_k_extension_Nm_rad);
    P(neck_c_flexion_Nms_rad);
    P(neck_c_extension_Nms_rad);
    P(neck_switch_on_velocity);
    P(hip_k_Nm_rad);
    P(hip_c_Nms_rad);
    P(sternum_mass_kg);
    P(node_mass_kg);
    P(chest_kr_low_N_m);
    P(chest_kr_high_N_m);
    P(chest_kr_knee_m);
    P(chest_cb_compress_Ns_m);
    P(chest_cb_recover_Ns_m);
    P(chest_kve_N_m);
    P(chest_cve_Ns_m);
    P(chest_accel_lever_m);
    P(gravity_m_s2);
    for (unsigned r = 0u; r < (unsigned)IG_REGION_COUNT; r++) {
        char name[64];
        const char *site = ig_collision_site_name((ig_region)r);
        (void)snprintf(name, sizeof name, "site[%s].stiffness_N_m", site);
        add_param(d, cap, name, p->site[r].stiffness_N_m);
        (void)snprintf(name, sizeof name, "site[%s].lever_m", site);
        add_param(d, cap, name, p->site[r].lever_m);
        (void)snprintf(name, sizeof name, "site[%s].normal_tilt_deg", site);
        add_param(d, cap, name, p->site[r].normal_tilt_deg);
        (void)snprintf(name, sizeof name, "site[%s].radius_sum_m", site);
        add_param(d, cap, name, p->site[r].radius_sum_m);
    }
    P(contact_hc_damping_s_m);
    P(approach_distance_m);
    P(drive_bandwidth_rad_s);
    P(drive_damping_ratio);
    P(drive_force_max_N);
    P(detect_force_N);
    P(detect_delay_s);
    P(brake_decel_m_s2);
    P(step_s);
    P(max_duration_s);
    P(settle_time_s);
    P(settle_rel);
#undef P
    (void)snprintf(ctx->model_id, sizeof ctx->model_id, "Park-Song-Haddadin collision model %s, params %08lx",
                   IG_COLLISION_MODEL_VERSION, (unsigned long)fnv1a(d));
    *model = (ig_map_model){sim_cb, ctx, ctx->model_id, ctx->description};
    return IG_OK;
}

static double now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f, const char *prog)
{
    (void)fprintf(f, "usage: %s [--out DIR] [--threads N] [--quiet] [--verbose]\n"
                     "  writes DIR/" IG_SAFETY_MAP_DATA_FILE " (default DIR: models/generated) from the paper's\n"
                     "  collision model: peak force (and chest deflection) per site, contact case, reflected\n"
                     "  mass and speed, for the firmware's conservative lookup (models/safety_map).\n"
                     "  --threads N  worker threads, 1..16 (default 2)\n"
                     "  --verbose    where the monotone envelope and the interior check raised values\n",
                  prog);
}

int ig_safety_map_gen_cli(const char *prog, int argc, char **argv)
{
    const char *dir = "models/generated";
    ig_map_gen_options opt;
    ig_map_gen_options_default(&opt);
    bool quiet = false;
    char arg_err[256];
    if (!ig_args_check_repeats(argc, argv, 1, prog, NULL, arg_err, sizeof arg_err)) {
        (void)fprintf(stderr, "%s\n", arg_err);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout, prog);
            return 0;
        } else if (strcmp(a, "--out") == 0) {
            if ((i + 1 >= argc) || (argv[i + 1][0] == '\0')) {
                (void)fprintf(stderr, "%s: --out needs a directory (an existing, writable path)\n", prog);
                return 2;
            }
            dir = argv[++i];
        } else if (strcmp(a, "--threads") == 0) {
            uint32_t n = 0u; /* decimal only (host_sim/common/ig_cli_args.h) */
            if ((i + 1 >= argc) || !ig_args_u32(argv[i + 1], 1u, 16u, &n)) {
                (void)fprintf(stderr, "%s: --threads must be an integer in [1, 16]\n", prog);
                return 2;
            }
            opt.threads = n;
            i++;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = true;
        } else if (strcmp(a, "--verbose") == 0) {
            opt.verbose = true;
        } else {
            (void)fprintf(stderr, "%s: unknown argument '%s' (accepted: --out DIR, --threads 1..16, --quiet, --verbose, --help)\n",
                          prog, a);
            return 2;
        }
    }
    if (access(dir, W_OK | X_OK) != 0) {
        (void)fprintf(stderr, "%s: --out '%s' must be an existing, writable directory\n", prog, dir);
        return 2;
    }
    static ig_map_collision_ctx ctx;
    ig_map_model model;
    ig_status st = ig_map_model_from_collision(&ctx, NULL, &model);
    if (st != IG_OK) {
        (void)fprintf(stderr, "%s: the collision model's default parameters are invalid (status %d)\n", prog, (int)st);
        return 1;
    }
    static ig_safety_map map;
    ig_map_gen_report rep;
    double t0 = now_s();
    st = ig_safety_map_generate(&model, &opt, &map, &rep);
    double t1 = now_s();
    if (st != IG_OK) {
        (void)fprintf(stderr, "%s: generation failed (status %d): the model refused an input or the result failed its checks\n",
                      prog, (int)st);
        return 1;
    }
    bool changed = false;
    st = ig_safety_map_write_file(dir, &map, &model, &rep, &changed);
    if (st != IG_OK) {
        (void)fprintf(stderr, "%s: cannot write %s/%s (status %d)\n", prog, dir, IG_SAFETY_MAP_DATA_FILE, (int)st);
        return 1;
    }
    if (!quiet) {
        size_t data_bytes = sizeof map.mass_kg + sizeof map.speed_m_s + sizeof map.force_N +
                            sizeof map.chest_deflection_mm + sizeof map.heavy_force_factor +
                            sizeof map.heavy_deflection_factor + sizeof map.heavy_mass_max_kg +
                            sizeof map.default_force_limit_N + sizeof map.default_deflection_limit_mm +
                            sizeof map.default_max_speed_m_s;
        (void)printf("%s: %s/%s %s\n", prog, dir, IG_SAFETY_MAP_DATA_FILE, changed ? "written" : "unchanged");
        (void)printf("  model: %s\n", map.model_id);
        (void)printf("  grid: %u masses (%.3g .. %.4g kg, log), %u speeds (0 .. %.3g m/s); table data %zu bytes\n",
                     (unsigned)IG_SAFETY_MAP_N_MASS, (double)map.mass_kg[0],
                     (double)map.mass_kg[IG_SAFETY_MAP_N_MASS - 1u], (unsigned)IG_SAFETY_MAP_N_SPEED,
                     (double)map.speed_m_s[IG_SAFETY_MAP_N_SPEED - 1u], data_bytes);
        (void)printf("  model runs %lu; envelope raised %lu values (max %.3g %%); "
                     "interior samples %lu, %lu raised (max %.3g %%); heavy factor max %.4g\n",
                     rep.simulations, rep.envelope_raised, 100.0 * rep.envelope_max_raise_rel,
                     rep.interior_samples, rep.interior_raised, 100.0 * rep.interior_max_raise_rel,
                     rep.heavy_force_factor_max);
        (void)printf("  time %.2f s on %u thread(s)\n", t1 - t0, opt.threads);
    }
    return 0;
}
