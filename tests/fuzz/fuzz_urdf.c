/* Fuzz target: the URDF importer (models/urdf). Any input is either
 * accepted, giving a description ig_rbd accepts and the C writer renders,
 * or refused with one line naming the file, leaving the output untouched.
 * The first input byte picks the options (default tip and points, or a
 * --tip and --point naming link "l2"), the rest is the URDF text. */
#include "models/rbd/ig_rbd.h"
#include "models/urdf/ig_urdf.h"
#include "models/urdf/ig_urdf_write.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static ig_urdf_robot out;
static ig_urdf_robot before;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "fuzz";
    const char *text = (const char *)data;
    if (size > 0u) {
        if ((data[0] & 1u) != 0u) {
            opt.tip_link = "l2";
        }
        if ((data[0] & 2u) != 0u) {
            opt.n_points = 1u;
            if (ig_urdf_parse_point_option("p:l2:0.1,0,0:0.05", &opt.points[0]) != IG_OK) {
                abort();
            }
        }
        text++;
        size--;
    }
    memset(&out, 0x5A, sizeof out);
    memcpy(&before, &out, sizeof out);
    ig_urdf_error err;
    const ig_status st = ig_urdf_parse_mem(text, size, "fuzz.urdf", &opt, &out, &err);
    if (st != IG_OK) {
        char line[1024];
        ig_urdf_error_format(&err, line, sizeof line);
        if (strncmp(line, "fuzz.urdf:", 10) != 0) {
            abort(); /* names the file */
        }
        if (strchr(line, '\n') != NULL) {
            abort(); /* one line */
        }
        if (memcmp(&out, &before, sizeof out) != 0) {
            abort(); /* never half-written */
        }
        return 0;
    }
    if ((out.desc.n_joints < 1u) || (out.desc.n_joints > IG_MAX_JOINTS) || (out.desc.n_points < 1u)) {
        abort();
    }
    static ig_rbd_model_d m;
    if (ig_rbd_model_init_d(&m, &out.desc) != IG_OK) {
        abort(); /* the loader promises a description ig_rbd accepts */
    }
    char *c_text = NULL;
    size_t len = 0u;
    if (ig_urdf_write_c_text(&out, &c_text, &len) != IG_OK) {
        abort();
    }
    if ((len == 0u) || (strlen(c_text) != len)) {
        abort(); /* no NUL inside the C text: every string was escaped */
    }
    free(c_text);
    return 0;
}
