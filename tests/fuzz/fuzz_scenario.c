/* Fuzz the scenario and human-file parsers: any bytes must give IG_OK or an
 * error with a terminated message naming the file, never a crash, and a
 * successful parse must be internally consistent. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/plant/ig_plant_human.h"
#include "host_sim/plant/ig_plant_scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ig_scenario s;
    char err[300];
    ig_status r = ig_scenario_parse((const char *)data, size, "fuzz.scn", &s, err, sizeof err);
    if (r != IG_OK) {
        if (strlen(err) >= sizeof err || strncmp(err, "fuzz.scn:", 9) != 0) {
            abort();
        }
    } else {
        if (s.n_steps > IG_SCN_MAX_STEPS || s.n_faults > IG_SCN_MAX_FAULTS || s.n_start > IG_SCN_MAX_JOINTS ||
            !(s.rate_hz >= 10.0 && s.rate_hz <= 10000.0)) {
            abort();
        }
        for (uint8_t i = 0; i < s.n_faults; i++) {
            if (s.faults[i].at_s > s.duration_s || (unsigned)s.faults[i].kind >= (unsigned)IG_FAULT_KIND_COUNT) {
                abort();
            }
        }
    }
    ig_plant_human h;
    r = ig_plant_human_parse((const char *)data, size, "fuzz.human", &h, err, sizeof err);
    if (r != IG_OK && strncmp(err, "fuzz.human:", 11) != 0) {
        abort();
    }
    return 0;
}
