/* ig-sim iso --region R --mass KG [--json]: the ISO/TS 15066 Annex A
 * two-body speed limits (quasi-static and transient) for one body region
 * and robot effective mass (models/iso15066). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "host_sim/common/ig_cli_args.h"

#include "models/iso15066/ig_iso15066.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The canonical names (models/core/ig_body.h for the four guarded
 * regions, ISO short names for the others), each with its ISO region. */
static void region_list(FILE *f)
{
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        const char *canon = ig_iso15066_region_canonical_name((ig_iso_region)i);
        const char *iso = ig_iso15066_region_name((ig_iso_region)i);
        fprintf(f, "%s%s", (i == 0) ? "" : ", ", canon);
        if (strcmp(canon, iso) != 0) {
            fprintf(f, " (ISO %s)", iso);
        }
    }
    fprintf(f, "; old spellings (face, skull_forehead, neck, nose, skull, hand, ...) still accepted, with a note");
}

static int bad_region(const char *given)
{
    fprintf(stderr, "ig-sim iso: --region '%s' is not a body region (accepted: ", given);
    region_list(stderr);
    fprintf(stderr, ")\n");
    return 2;
}

static int bad_mass(void)
{
    fprintf(stderr, "ig-sim iso: --mass must be a finite number in (0, %g] kg (the robot's effective mass)\n",
            IG_ISO15066_MASS_MAX_KG);
    return 2;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: ig-sim iso --region R --mass KG [--json]\n"
               "  ISO/TS 15066 Annex A two-body limits: v_max = F / sqrt(mu k), mu = (1/m_H + 1/m_R)^-1,\n"
               "  for the quasi-static limit F_s (Table A.2) and the transient limit 2 F_s (footnote c).\n"
               "  R: ");
    region_list(f);
    fprintf(f, "\n  KG: the robot's effective (reflected) mass, (0, %g] kg\n", IG_ISO15066_MASS_MAX_KG);
}

int ig_sim_cmd_iso(int argc, char **argv)
{
    const char *region_arg = NULL;
    const char *mass_arg = NULL;
    bool json = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--json") == 0) {
            json = true;
        } else if ((strcmp(a, "--region") == 0) || (strcmp(a, "--mass") == 0)) {
            if (i + 1 >= argc) {
                if (strcmp(a, "--region") == 0) {
                    return bad_region("");
                }
                return bad_mass();
            }
            if (strcmp(a, "--region") == 0) {
                region_arg = argv[++i];
            } else {
                mass_arg = argv[++i];
            }
        } else {
            fprintf(stderr, "ig-sim iso: unknown argument '%s' (accepted: --region R, --mass KG, --json, --help)\n", a);
            return 2;
        }
    }
    if (region_arg == NULL) {
        fprintf(stderr, "ig-sim iso: --region is required (accepted: ");
        region_list(stderr);
        fprintf(stderr, ")\n");
        return 2;
    }
    ig_iso_region r = ig_iso15066_region_parse(region_arg);
    if (r == IG_ISO_REGION_COUNT) {
        return bad_region(region_arg);
    }
    const char *canon = ig_iso15066_region_canonical_name(r);
    if (strcmp(region_arg, canon) != 0) { /* scripts written before the one vocabulary keep working */
        fprintf(stderr, "ig-sim iso: note: --region %s is an old name of --region %s; please use %s\n", region_arg,
                canon, canon);
    }
    if (mass_arg == NULL) {
        return bad_mass();
    }
    double mass = 0.0; /* decimal only: host_sim/common/ig_cli_args.h */
    if (!ig_args_decimal(mass_arg, 0.0, IG_ISO15066_MASS_MAX_KG, &mass) || (mass <= 0.0)) {
        return bad_mass();
    }
    ig_iso_region_data_d d;
    if (ig_iso15066_region_data_d(r, &d) != IG_OK) {
        return bad_region(region_arg);
    }
    double mu = ig_iso15066_reduced_mass_kg_d(r, mass);
    double v_qs = ig_iso15066_v_max_d(r, mass, false);
    double v_tr = ig_iso15066_v_max_d(r, mass, true);
    double e_qs = ig_iso15066_energy_limit_J_d(r, false);
    double e_tr = ig_iso15066_energy_limit_J_d(r, true);
    const char *iso_name = ig_iso15066_region_name(r);
    if (json) {
        printf("{\"basis\":\"ISO/TS 15066:2016 Annex A\",\"region\":\"%s\",\"iso_region\":\"%s\",\"robot_mass_kg\":%.10g,"
               "\"effective_mass_kg\":%.10g,\"spring_N_m\":%.10g,\"reduced_mass_kg\":%.10g,"
               "\"quasi_static_force_N\":%.10g,\"quasi_static_energy_J\":%.10g,\"v_max_quasi_static_m_s\":%.10g,"
               "\"transient_permitted\":%s,\"transient_force_N\":%.10g,\"transient_energy_J\":%.10g,"
               "\"v_max_transient_m_s\":%.10g}\n",
               canon, iso_name, mass, d.effective_mass_kg, d.spring_N_m, mu, d.quasi_static_force_N, e_qs, v_qs,
               d.transient_permitted ? "true" : "false", d.transient_force_N, e_tr, v_tr);
        return 0;
    }
    printf("ISO/TS 15066:2016 Annex A two-body limits (models/iso15066)\n");
    printf("  region            %s (ISO/TS 15066 region %s): m_H %.4g kg, k %.4g N/mm (Table A.3)\n", canon,
           iso_name, d.effective_mass_kg, d.spring_N_m / 1000.0);
    printf("  robot mass m_R    %.4g kg -> reduced mass mu %.4g kg\n", mass, mu);
    printf("  quasi-static      F_s %.4g N (Table A.2), E %.4g J, v_max %.4f m/s\n", d.quasi_static_force_N, e_qs,
           v_qs);
    if (d.transient_permitted) {
        printf("  transient         F_T %.4g N (2 F_s, footnote c), E %.4g J, v_max %.4f m/s\n", d.transient_force_N,
               e_tr, v_tr);
    } else {
        printf("  transient         not permissible for this region (A.3.2): no transient limit; the quasi-static\n"
               "                    limit applies, v_max %.4f m/s\n",
               v_tr);
    }
    printf("  v_max = F / sqrt(mu k), mu = (1/m_H + 1/m_R)^-1 (A.4); lower speeds are on the safe side.\n");
    return 0;
}
