/* Fuzz the human-file parser (docs/simulator.md "Human file"): any bytes give
 * IG_OK or an error whose message names the file; on an error the human
 * passed in is left as it was; a parsed human has finite numbers, positive
 * radii and a known contact case, and the geometry queries stay finite. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/plant/ig_plant_human.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[300];
    ig_plant_human h;
    ig_plant_human before;
    ig_plant_human_default(&h);
    before = h;
    ig_status r = ig_plant_human_parse((const char *)data, size, "fuzz.human", &h, err, sizeof err);
    if (r != IG_OK) {
        if (strnlen(err, sizeof err) >= sizeof err || strncmp(err, "fuzz.human:", 11) != 0 ||
            memcmp(&h, &before, sizeof h) != 0) {
            abort();
        }
        return 0;
    }
    if (!isfinite(h.yaw_rad) || (h.contact != IG_CONTACT_FREE && h.contact != IG_CONTACT_CLAMPED)) {
        abort();
    }
    for (int k = 0; k < 3; k++) {
        if (!isfinite(h.h_point_m[k])) {
            abort();
        }
    }
    for (int r_i = 0; r_i < (int)IG_REGION_COUNT; r_i++) {
        const ig_plant_body_region *g = &h.region[r_i];
        if (!g->enabled) {
            continue;
        }
        if (!(g->radius_m > 0.0) || !isfinite(g->radius_m) || !isfinite(g->center_m[0]) ||
            !isfinite(g->center_m[1]) || !isfinite(g->center_m[2])) {
            abort();
        }
        double c[3];
        ig_plant_human_region_base(&h, (ig_region)r_i, c);
        if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2])) {
            abort();
        }
    }
    const double p[3] = {0.6, 0.0, 0.45};
    double gap = 0.0;
    int touched = ig_plant_human_touch(&h, p, 0.05, &gap);
    if (touched < -1 || touched >= (int)IG_REGION_COUNT || isnan(gap)) {
        abort();
    }
    return 0;
}
