/* ig_plant_human: see the header. */
#include "host_sim/plant/ig_plant_human.h"

#include "host_sim/common/ig_cli_args.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *ig_plant_region_name(ig_region r)
{
    return ig_region_name((int32_t)r); /* the one vocabulary, models/core/ig_body.h */
}

void ig_plant_human_default(ig_plant_human *h)
{
    memset(h, 0, sizeof *h);
    h->h_point_m[0] = 0.75;
    h->h_point_m[1] = 0.0;
    h->h_point_m[2] = -0.25;
    h->yaw_rad = M_PI; /* facing the robot (-x of the base frame) */
    h->contact = IG_CONTACT_FREE;
    /* human frame, origin H-point; see the header for which are the paper's */
    static const double c[IG_REGION_COUNT][4] = {
        [IG_REGION_FRONTAL] = {0.10, 0.0, 0.77, 0.05},
        [IG_REGION_NASAL] = {0.12, 0.0, 0.70, 0.03},
        [IG_REGION_LARYNX] = {0.07, 0.0, 0.58, 0.035},
        [IG_REGION_CHEST] = {0.13, 0.0, 0.36, 0.10}, /* 0.36 m: paper Sec. 4.1 */
    };
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        h->region[r].enabled = true;
        h->region[r].center_m[0] = c[r][0];
        h->region[r].center_m[1] = c[r][1];
        h->region[r].center_m[2] = c[r][2];
        h->region[r].radius_m = c[r][3];
    }
}

void ig_plant_human_region_base(const ig_plant_human *h, ig_region r, double out_m[3])
{
    const double *c = h->region[r].center_m;
    double cy = cos(h->yaw_rad);
    double sy = sin(h->yaw_rad);
    out_m[0] = h->h_point_m[0] + cy * c[0] - sy * c[1];
    out_m[1] = h->h_point_m[1] + sy * c[0] + cy * c[1];
    out_m[2] = h->h_point_m[2] + c[2];
}

int ig_plant_human_touch(const ig_plant_human *h, const double p_m[3], double radius_m, double *gap_m)
{
    int best = -1;
    double best_gap = HUGE_VAL;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if (!h->region[r].enabled) {
            continue;
        }
        double c[3];
        ig_plant_human_region_base(h, (ig_region)r, c);
        double dx = p_m[0] - c[0];
        double dy = p_m[1] - c[1];
        double dz = p_m[2] - c[2];
        double gap = sqrt(dx * dx + dy * dy + dz * dz) - radius_m - h->region[r].radius_m;
        if (gap < best_gap) {
            best_gap = gap;
            best = r;
        }
    }
    if (gap_m != NULL) {
        *gap_m = best_gap;
    }
    return (best >= 0 && best_gap <= 0.0) ? best : -1;
}

/* ---- parser ---------------------------------------------------------------- */

#define HMAX_TOK 8
#define HTOK_LEN 64

static ig_status hfail(char *err, size_t err_len, const char *file, unsigned line, const char *field,
                       const char *what)
{
    if (err != NULL && err_len > 0u) {
        (void)snprintf(err, err_len, "%s:%u: field '%s': %s", file, line, field, what);
    }
    return IG_E_FORMAT;
}

/* decimal only, finite, in [lo, hi] (host_sim/common/ig_cli_args.h) */
static bool hnum(const char *t, double lo, double hi, double *v)
{
    return ig_args_decimal(t, lo, hi, v);
}

static int region_by_name(const char *n)
{
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if (strcmp(n, ig_plant_region_name((ig_region)r)) == 0) {
            return r;
        }
    }
    return -1;
}

ig_status ig_plant_human_parse(const char *text, size_t len, const char *file_name, ig_plant_human *out, char *err,
                               size_t err_len)
{
    const char *file = file_name != NULL ? file_name : "<human>";
    if (err != NULL && err_len > 0u) {
        err[0] = '\0';
    }
    if (text == NULL || out == NULL) {
        return IG_E_ARG;
    }
    ig_plant_human h;
    ig_plant_human_default(&h);
    size_t pos = 0;
    unsigned line = 0;
    char msg[160];
    while (pos < len) {
        size_t end = pos;
        while (end < len && text[end] != '\n') {
            end++;
        }
        line++;
        char tok[HMAX_TOK][HTOK_LEN];
        int nt = 0;
        size_t i = pos;
        while (i < end) {
            while (i < end && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) {
                i++;
            }
            if (i >= end || text[i] == '#') {
                break;
            }
            size_t s = i;
            while (i < end && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' && text[i] != '#') {
                if ((unsigned char)text[i] < 0x20u || (unsigned char)text[i] >= 0x7Fu) {
                    return hfail(err, err_len, file, line, "line", "not printable ASCII");
                }
                i++;
            }
            if (nt >= HMAX_TOK || i - s >= HTOK_LEN) {
                return hfail(err, err_len, file, line, "line", "too many or too long words");
            }
            memcpy(tok[nt], text + s, i - s);
            tok[nt][i - s] = '\0';
            nt++;
        }
        pos = end + 1u;
        if (nt == 0) {
            continue;
        }
        if (strcmp(tok[0], "position") == 0) {
            if (nt != 4) {
                return hfail(err, err_len, file, line, "position", "expected X Y Z (m, base frame)");
            }
            for (int k = 0; k < 3; k++) {
                if (!hnum(tok[1 + k], -10.0, 10.0, &h.h_point_m[k])) {
                    (void)snprintf(msg, sizeof msg, "'%s' is not a number in [-10, 10] m", tok[1 + k]);
                    return hfail(err, err_len, file, line, "position", msg);
                }
            }
        } else if (strcmp(tok[0], "yaw_deg") == 0) {
            double d;
            if (nt != 2 || !hnum(tok[1], -360.0, 360.0, &d)) {
                return hfail(err, err_len, file, line, "yaw_deg", "expected one angle in [-360, 360] deg");
            }
            h.yaw_rad = d * M_PI / 180.0;
        } else if (strcmp(tok[0], "contact") == 0) {
            if (nt == 2 && strcmp(tok[1], "free") == 0) {
                h.contact = IG_CONTACT_FREE;
            } else if (nt == 2 && strcmp(tok[1], "clamped") == 0) {
                h.contact = IG_CONTACT_CLAMPED;
            } else {
                return hfail(err, err_len, file, line, "contact", "expected free or clamped");
            }
        } else if (strcmp(tok[0], "region") == 0) {
            int r = nt >= 2 ? region_by_name(tok[1]) : -1;
            if (r < 0) {
                return hfail(err, err_len, file, line, "region", "expected frontal, nasal, larynx or chest");
            }
            if (nt == 3 && strcmp(tok[2], "none") == 0) {
                h.region[r].enabled = false;
                continue;
            }
            if (nt != 6) {
                return hfail(err, err_len, file, line, "region", "expected NAME X Y Z RADIUS (m, human frame) or NAME none");
            }
            ig_plant_body_region br;
            br.enabled = true;
            for (int k = 0; k < 3; k++) {
                if (!hnum(tok[2 + k], -2.0, 2.0, &br.center_m[k])) {
                    (void)snprintf(msg, sizeof msg, "'%s' is not a number in [-2, 2] m", tok[2 + k]);
                    return hfail(err, err_len, file, line, "region", msg);
                }
            }
            if (!hnum(tok[5], 0.001, 1.0, &br.radius_m)) {
                return hfail(err, err_len, file, line, "radius", "expected a radius in [0.001, 1] m");
            }
            h.region[r] = br;
        } else {
            (void)snprintf(msg, sizeof msg, "unknown keyword '%s' (position, yaw_deg, contact, region)", tok[0]);
            return hfail(err, err_len, file, line, tok[0], msg);
        }
    }
    *out = h;
    return IG_OK;
}

ig_status ig_plant_human_load(const char *path, ig_plant_human *h, char *err, size_t err_len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        }
        return IG_E_IO;
    }
    static char buf[16384];
    size_t n = fread(buf, 1u, sizeof buf, f);
    fclose(f);
    if (n == sizeof buf) {
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "%s: larger than %zu bytes", path, sizeof buf - 1u);
        }
        return IG_E_RANGE;
    }
    return ig_plant_human_parse(buf, n, path, h, err, err_len);
}
