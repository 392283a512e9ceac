/* Fuzz target: the Linux target's configuration file parser
 * (firmware/targets/linux/ig_config_file.c). Any input must be either
 * accepted or refused with a one-line message naming the file, and a
 * refusal must leave the settings exactly as they were. */
#include "firmware/targets/linux/ig_config_file.h"
#include "models/rbd/ig_robot.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static ig_target_settings base;
static ig_target_settings work;
static int ready;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!ready) {
        const ig_robot_desc *r = ig_robot_find("panda");
        if ((r == NULL) || (ig_app_config_default(&base.app, r, IG_APP_PROFILE_CIA402, 1000u) != IG_OK)) {
            abort();
        }
        ig_target_settings_defaults(&base);
        ready = 1;
    }
    work = base;
    char err[512];
    err[0] = '\0';
    const ig_status st = ig_config_parse((const char *)data, size, "fuzz.conf", &work, err, sizeof err);
    if (st != IG_OK) {
        if ((strncmp(err, "fuzz.conf:", 10) != 0) && (strncmp(err, "fuzz.conf: file larger", 22) != 0)) {
            abort(); /* every message names the file */
        }
        if (strchr(err, '\n') != NULL) {
            abort(); /* one line */
        }
        if (memcmp(&work, &base, sizeof work) != 0) {
            abort(); /* never half-applied */
        }
    } else {
        /* accepted values stay finite where the parser promises it */
        if (!(work.app.monitor.latency_s >= 0.0f && work.app.monitor.latency_s <= 1.0f)) {
            abort();
        }
        for (uint16_t k = 0; k < work.n_keys_set; k++) {
            if (ig_config_line_of(&work, work.key_set[k]) == 0u) {
                abort();
            }
        }
    }
    return 0;
}
