/* ig-sim collide: one robot-human collision with the paper's model
 * (models/collision); prints every injury index with its unit. The output
 * files (--trace, --svg) are opened before the simulation, so an
 * unwritable one is refused with one line and nothing else printed. */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "models/collision/ig_collision.h"
#include "models/collision/ig_collision_cli.h"

#include <stdio.h>
#include <stdlib.h>

#define TRACE_CAPACITY 40000u

static void usage(FILE *f)
{
    fprintf(f, "usage: ig-sim collide --part frontal|nasal|larynx|chest --mass KG --speed M_S [--constrained]\n"
               "                      [--json] [--trace FILE.csv] [--svg FILE.svg]\n"
               "  --part   body region hit: frontal (ISO/TS 15066 region skull_forehead), nasal (face),\n"
               "           larynx (neck), chest (chest); old spellings nose, neck still accepted, with a note\n"
               "  --mass   reflected robot mass, %g..%g kg\n"
               "  --speed  robot speed at contact, 0..%g m/s\n"
               "  --constrained  human clamped (body fixed), robot stops in category 0 after detection\n"
               "  --json   one JSON object instead of the text report\n"
               "  --trace FILE.csv  write the time series; --svg FILE.svg  plot it\n",
            IG_COLLISION_MASS_MIN_KG, IG_COLLISION_MASS_MAX_KG, IG_COLLISION_SPEED_MAX_M_S);
}

/* an output file opened up front but not written: closed and removed */
static void discard_output(FILE *f, const char *path)
{
    if (f != NULL) {
        (void)fclose(f);
        (void)remove(path);
    }
}

int ig_sim_cmd_collide(int argc, char **argv)
{
    ig_collision_cli_opts o;
    char err[256];
    if (!ig_collision_cli_parse(argc, argv, false, &o, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (o.help) {
        usage(stdout);
        return 0;
    }
    FILE *trace_f = NULL;
    FILE *svg_f = NULL;
    if (o.trace_path != NULL) {
        trace_f = ig_collision_cli_open_output("collide", "--trace", o.trace_path, err, sizeof err);
        if (trace_f == NULL) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
    }
    if (o.svg_path != NULL) {
        svg_f = ig_collision_cli_open_output("collide", "--svg", o.svg_path, err, sizeof err);
        if (svg_f == NULL) {
            fprintf(stderr, "%s\n", err);
            discard_output(trace_f, o.trace_path);
            return 2;
        }
    }
    ig_collision_params p;
    ig_collision_params_default(&p);
    ig_contact_case cc = o.constrained ? IG_CONTACT_CLAMPED : IG_CONTACT_FREE;
    ig_collision_trace tr = {NULL, 0u, 0u, 1u, false};
    ig_collision_trace *trp = NULL;
    if ((trace_f != NULL) || (svg_f != NULL)) {
        tr.samples = malloc(TRACE_CAPACITY * sizeof *tr.samples);
        if (tr.samples == NULL) {
            fprintf(stderr, "ig-sim collide: out of memory for the trace\n");
            discard_output(trace_f, o.trace_path);
            discard_output(svg_f, o.svg_path);
            return 2;
        }
        tr.capacity = TRACE_CAPACITY;
        trp = &tr;
    }
    ig_injury_indices r;
    ig_status st = ig_collision_simulate(&p, o.part, o.mass_kg, o.speed_m_s, cc, &r, trp);
    if (st != IG_OK) {
        fprintf(stderr, "ig-sim collide: simulation refused the input (status %d)\n", (int)st);
        free(tr.samples);
        discard_output(trace_f, o.trace_path);
        discard_output(svg_f, o.svg_path);
        return 2;
    }
    const char *part = ig_collision_site_name(o.part);
    double tol = ig_collision_force_tolerance_N(o.part);
    const char *mark = ig_collision_force_mark(o.part, r.peak_force_N);
    if (o.json) {
        printf("{\"model\":\"%s\",\"part\":\"%s\",\"iso_region\":\"%s\",\"mass_kg\":%.6g,\"speed_m_s\":%.6g,\"constrained\":%s,"
               "\"peak_force_N\":%.3f,\"force_tolerance_N\":%.1f,\"force_mark\":\"%s\",\"hic36\":%.4f,"
               "\"a3ms_head_g\":%.4f,\"a_max_head_g\":%.4f,\"neck_compression_N\":%.3f,\"neck_tension_N\":%.3f,"
               "\"neck_shear_N\":%.3f,\"neck_moment_Nm\":%.4f,\"neck_flexion_Nm\":%.4f,\"neck_extension_Nm\":%.4f,"
               "\"chest_deflection_mm\":%.4f,\"vc_m_s\":%.5f,\"a3ms_chest_g\":%.4f,\"contact_duration_s\":%.5f",
               IG_COLLISION_MODEL_VERSION, part, ig_region_iso15066_name((int32_t)o.part), o.mass_kg, o.speed_m_s,
               o.constrained ? "true" : "false", r.peak_force_N, tol, mark, r.hic36, r.a3ms_head_g, r.a_max_head_g, r.neck_compression_N,
               r.neck_tension_N, r.neck_shear_N, r.neck_moment_Nm, r.neck_flexion_Nm, r.neck_extension_Nm,
               r.chest_deflection_mm, r.vc_m_s, r.a3ms_chest_g, r.contact_duration_s);
        if (o.part == IG_REGION_CHEST) { /* the chest compression mark (paper Sec. 2.3, 4.3.3) */
            printf(",\"cc_tolerance_mm\":%.1f,\"cc_mark\":\"%s\"", IG_TOL_CHEST_DEFLECTION_MM,
                   ig_collision_cc_mark(r.chest_deflection_mm));
        }
        printf("}\n");
    } else {
        printf("collision model %s: %s (ISO/TS 15066 region %s), %g kg at %g m/s, %s human\n",
               IG_COLLISION_MODEL_VERSION, part, ig_region_iso15066_name((int32_t)o.part), o.mass_kg, o.speed_m_s,
               o.constrained ? "constrained" : "unconstrained");
        printf("  peak contact force     %10.1f N   (tolerance %.0f N: %s)\n", r.peak_force_N, tol, mark);
        printf("  HIC36                  %10.3f\n", r.hic36);
        printf("  head a3ms              %10.2f g   (highest 3 ms moving average)\n", r.a3ms_head_g);
        printf("  head a_max             %10.2f g\n", r.a_max_head_g);
        printf("  neck compression (O.C.)%10.1f N\n", r.neck_compression_N);
        printf("  neck tension (O.C.)    %10.1f N\n", r.neck_tension_N);
        printf("  neck shear (O.C.)      %10.1f N\n", r.neck_shear_N);
        printf("  neck moment (O.C.)     %10.2f Nm  (flexion %.2f, extension %.2f)\n", r.neck_moment_Nm,
               r.neck_flexion_Nm, r.neck_extension_Nm);
        if (o.part == IG_REGION_CHEST) {
            printf("  chest deflection CC    %10.2f mm  (tolerance %.0f mm, medium injury from %.0f mm: %s)\n",
                   r.chest_deflection_mm, IG_TOL_CHEST_DEFLECTION_MM, IG_COLLISION_CC_MEDIUM_INJURY_MM,
                   ig_collision_cc_mark(r.chest_deflection_mm));
        } else {
            printf("  chest deflection CC    %10.2f mm\n", r.chest_deflection_mm);
        }
        printf("  viscous criterion VC   %10.4f m/s\n", r.vc_m_s);
        printf("  chest a3ms             %10.3f g\n", r.a3ms_chest_g);
        printf("  contact duration       %10.2f ms\n", r.contact_duration_s * 1e3);
    }
    int rc = 0;
    if (trp != NULL) {
        if (tr.truncated) {
            fprintf(stderr, "ig-sim collide: trace truncated at %zu samples\n", tr.count);
        }
        char title[160];
        snprintf(title, sizeof title, "%s, %g kg at %g m/s, %s", part, o.mass_kg, o.speed_m_s,
                 o.constrained ? "constrained" : "unconstrained");
        if (trace_f != NULL) {
            bool ok = ig_collision_write_trace_csv(trace_f, &tr);
            ok = (fclose(trace_f) == 0) && ok;
            if (!ok) {
                fprintf(stderr, "ig-sim collide: --trace: write error in '%s'\n", o.trace_path);
                rc = 2;
            }
        }
        if (svg_f != NULL) {
            bool ok = ig_collision_write_trace_svg(svg_f, &tr, title);
            ok = (fclose(svg_f) == 0) && ok;
            if (!ok) {
                fprintf(stderr, "ig-sim collide: --svg: write error in '%s'\n", o.svg_path);
                rc = 2;
            }
        }
    }
    free(tr.samples);
    return rc;
}
