/* ig_plant_scenario: the scenario parser. One pass, line by line, into a
 * scratch copy that replaces *out only when the whole file is valid. */
#include "host_sim/plant/ig_plant_scenario.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TOKENS 24
#define TOKEN_LEN 128

typedef struct {
    const char *file;
    uint32_t line;
    char *err;
    size_t err_len;
    int ntok;
    char tok[MAX_TOKENS][TOKEN_LEN];
} parser;

static ig_status fail(parser *p, ig_status st, const char *field, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (p->err != NULL && p->err_len > 0u) {
        (void)snprintf(p->err, p->err_len, "%s:%u: field '%s': %s", p->file, (unsigned)p->line, field, msg);
    }
    return st;
}

/* A number: the whole token, finite, within [lo, hi]. */
static ig_status num(parser *p, int i, const char *field, double lo, double hi, double *out)
{
    if (i >= p->ntok) {
        return fail(p, IG_E_FORMAT, field, "missing value (expected a number in [%g, %g])", lo, hi);
    }
    const char *t = p->tok[i];
    char *end = NULL;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || *end != '\0' || errno == ERANGE) {
        return fail(p, IG_E_FORMAT, field, "'%s' is not a number", t);
    }
    if (!isfinite(v)) {
        return fail(p, IG_E_RANGE, field, "'%s' is not finite", t);
    }
    if (v < lo || v > hi) {
        return fail(p, IG_E_RANGE, field, "%g is outside [%g, %g]", v, lo, hi);
    }
    *out = v;
    return IG_OK;
}

static bool is_number_token(const char *t)
{
    char *end = NULL;
    (void)strtod(t, &end);
    return end != t && *end == '\0';
}

static ig_status tokenize(parser *p, const char *line, size_t n)
{
    p->ntok = 0;
    size_t i = 0;
    while (i < n) {
        while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) {
            i++;
        }
        if (i >= n || line[i] == '#') {
            break;
        }
        size_t start = i;
        while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' && line[i] != '#') {
            if ((unsigned char)line[i] < 0x20u || (unsigned char)line[i] >= 0x7Fu) {
                return fail(p, IG_E_FORMAT, "line", "byte 0x%02X at column %u is not printable ASCII",
                            (unsigned)(unsigned char)line[i], (unsigned)(i + 1u));
            }
            i++;
        }
        if (p->ntok >= MAX_TOKENS) {
            return fail(p, IG_E_FORMAT, "line", "more than %d words", MAX_TOKENS);
        }
        size_t w = i - start;
        if (w >= TOKEN_LEN) {
            return fail(p, IG_E_FORMAT, "line", "a word longer than %d characters", TOKEN_LEN - 1);
        }
        memcpy(p->tok[p->ntok], line + start, w);
        p->tok[p->ntok][w] = '\0';
        p->ntok++;
    }
    return IG_OK;
}

/* Optional "key value" pairs after position `from`, for the step lines. */
static ig_status step_options(parser *p, int from, ig_scn_step *st, bool cart)
{
    bool have_speed = false;
    for (int i = from; i < p->ntok; i += 2) {
        const char *k = p->tok[i];
        ig_status r;
        if (strcmp(k, "speed") == 0) {
            /* 10 m/s is the collision model's upper bound; joints likewise */
            r = num(p, i + 1, "speed", 1e-6, 10.0, &st->speed);
            have_speed = true;
        } else if (strcmp(k, "accel") == 0) {
            r = num(p, i + 1, "accel", 1e-3, 1000.0, &st->accel);
        } else if (strcmp(k, "timeout_s") == 0) {
            r = num(p, i + 1, "timeout_s", 1e-3, 3600.0, &st->timeout_s);
        } else if (cart && strcmp(k, "point") == 0) {
            double v;
            r = num(p, i + 1, "point", 0.0, 3.0, &v);
            if (r == IG_OK && v != floor(v)) {
                r = fail(p, IG_E_RANGE, "point", "%g is not a whole number", v);
            }
            if (r == IG_OK) { /* v is unset when num() refused it */
                st->point = (uint8_t)v;
            }
        } else {
            return fail(p, IG_E_FORMAT, k, "unknown option (expected speed, accel, timeout_s%s)",
                        cart ? ", point" : "");
        }
        if (r != IG_OK) {
            return r;
        }
    }
    if (!have_speed) {
        return fail(p, IG_E_FORMAT, "speed", "a move needs 'speed V'");
    }
    return IG_OK;
}

static const char *const fault_names[IG_FAULT_KIND_COUNT] = {
    "drop", "delay", "duplicate", "reorder", "crc", "counter_jump",
    "nan", "range", "ignore_clamp", "bus_off", "spoof", "stall_monitor",
};

const char *ig_scn_fault_name(ig_scn_fault_kind k)
{
    return ((unsigned)k < (unsigned)IG_FAULT_KIND_COUNT) ? fault_names[k] : "?";
}

const char *ig_scn_msg_name(ig_scn_msg m)
{
    switch (m) {
    case IG_SCN_MSG_ANY:
        return "any";
    case IG_SCN_MSG_STATE:
        return "state";
    case IG_SCN_MSG_COMMAND:
        return "command";
    case IG_SCN_MSG_CLAMPED:
        return "clamped";
    default:
        return "?";
    }
}

static ig_status parse_fault(parser *p, ig_scenario *s)
{
    if (s->n_faults >= IG_SCN_MAX_FAULTS) {
        return fail(p, IG_E_FULL, "fault", "more than %d faults", IG_SCN_MAX_FAULTS);
    }
    if (p->ntok < 2) {
        return fail(p, IG_E_FORMAT, "fault", "missing kind");
    }
    ig_scn_fault f;
    memset(&f, 0, sizeof f);
    f.line = p->line;
    f.joint = -1;
    f.value = (double)NAN;
    int kind = -1;
    for (int k = 0; k < (int)IG_FAULT_KIND_COUNT; k++) {
        if (strcmp(p->tok[1], fault_names[k]) == 0) {
            kind = k;
        }
    }
    if (kind < 0) {
        return fail(p, IG_E_FORMAT, "fault", "unknown kind '%s' (drop, delay, duplicate, reorder, crc, "
                                             "counter_jump, nan, range, ignore_clamp, bus_off, spoof, stall_monitor)",
                    p->tok[1]);
    }
    f.kind = (ig_scn_fault_kind)kind;
    bool have_at = false;
    for (int i = 2; i < p->ntok; i += 2) {
        const char *k = p->tok[i];
        ig_status r = IG_OK;
        if (strcmp(k, "at") == 0) {
            r = num(p, i + 1, "at", 0.0, 3600.0, &f.at_s);
            have_at = true;
        } else if (strcmp(k, "for") == 0) {
            r = num(p, i + 1, "for", 0.0, 3600.0, &f.for_s);
        } else if (strcmp(k, "delay_ms") == 0) {
            r = num(p, i + 1, "delay_ms", 0.0, 10000.0, &f.delay_ms);
        } else if (strcmp(k, "value") == 0) {
            r = num(p, i + 1, "value", -1e6, 1e6, &f.value);
        } else if (strcmp(k, "msg") == 0) {
            if (i + 1 >= p->ntok) {
                return fail(p, IG_E_FORMAT, "msg", "missing value (state, command, clamped, any)");
            }
            const char *m = p->tok[i + 1];
            if (strcmp(m, "any") == 0) {
                f.msg = IG_SCN_MSG_ANY;
            } else if (strcmp(m, "state") == 0) {
                f.msg = IG_SCN_MSG_STATE;
            } else if (strcmp(m, "command") == 0) {
                f.msg = IG_SCN_MSG_COMMAND;
            } else if (strcmp(m, "clamped") == 0) {
                f.msg = IG_SCN_MSG_CLAMPED;
            } else {
                return fail(p, IG_E_FORMAT, "msg", "'%s' is not state, command, clamped or any", m);
            }
        } else if (strcmp(k, "joint") == 0) {
            if (i + 1 < p->ntok && strcmp(p->tok[i + 1], "all") == 0) {
                f.joint = -1;
            } else {
                double v;
                r = num(p, i + 1, "joint", 0.0, (double)(IG_SCN_MAX_JOINTS - 1), &v);
                if (r == IG_OK && v != floor(v)) {
                    r = fail(p, IG_E_RANGE, "joint", "%g is not a whole number", v);
                }
                if (r == IG_OK) { /* v is unset when num() refused it */
                    f.joint = (int8_t)v;
                }
            }
        } else {
            return fail(p, IG_E_FORMAT, k, "unknown option (expected at, for, msg, joint, delay_ms, value)");
        }
        if (r != IG_OK) {
            return r;
        }
    }
    if (!have_at) {
        return fail(p, IG_E_FORMAT, "at", "a fault needs 'at T' (seconds from the start)");
    }
    if (f.kind == IG_FAULT_DELAY && !(f.delay_ms > 0.0)) {
        return fail(p, IG_E_FORMAT, "delay_ms", "a delay fault needs 'delay_ms X' > 0");
    }
    if (f.kind == IG_FAULT_RANGE && isnan(f.value)) {
        return fail(p, IG_E_FORMAT, "value", "a range fault needs 'value X' (the position to report)");
    }
    if (f.kind == IG_FAULT_COUNTER_JUMP) {
        if (isnan(f.value)) {
            f.value = 5.0;
        }
        if (f.value < 1.0 || f.value > 14.0 || f.value != floor(f.value)) {
            return fail(p, IG_E_RANGE, "value", "a counter jump is 1..14 steps, got %g", f.value);
        }
    }
    s->faults[s->n_faults++] = f;
    return IG_OK;
}

static ig_status parse_line(parser *p, ig_scenario *s)
{
    const char *kw = p->tok[0];
    ig_status r = IG_OK;
    if (strcmp(kw, "robot") == 0) {
        if (p->ntok != 2 || strlen(p->tok[1]) >= IG_SCN_NAME_LEN) {
            return fail(p, IG_E_FORMAT, "robot", "expected one name of at most %d characters", IG_SCN_NAME_LEN - 1);
        }
        size_t rl = strlen(p->tok[1]); /* < IG_SCN_NAME_LEN, checked above */
        memcpy(s->robot, p->tok[1], rl + 1u);
    } else if (strcmp(kw, "rate_hz") == 0) {
        r = num(p, 1, "rate_hz", 10.0, 10000.0, &s->rate_hz);
    } else if (strcmp(kw, "duration_s") == 0) {
        r = num(p, 1, "duration_s", 0.001, 3600.0, &s->duration_s);
    } else if (strcmp(kw, "profile") == 0) {
        if (p->ntok == 2 && strcmp(p->tok[1], "native") == 0) {
            s->profile = IG_SCN_PROFILE_NATIVE;
        } else if (p->ntok == 2 && strcmp(p->tok[1], "cia402") == 0) {
            s->profile = IG_SCN_PROFILE_CIA402;
        } else {
            return fail(p, IG_E_FORMAT, "profile", "expected native or cia402");
        }
    } else if (strcmp(kw, "seed") == 0) {
        double v;
        r = num(p, 1, "seed", 0.0, 4294967295.0, &v);
        if (r == IG_OK && v != floor(v)) {
            return fail(p, IG_E_RANGE, "seed", "%g is not a whole number", v);
        }
        if (r == IG_OK) { /* v is unset when num() refused it */
            s->seed = (uint64_t)v;
            s->has_seed = true;
        }
    } else if (strcmp(kw, "start") == 0) {
        int n = p->ntok - 1;
        if (n < 1 || n > IG_SCN_MAX_JOINTS) {
            return fail(p, IG_E_FORMAT, "start", "expected 1..%d joint positions", IG_SCN_MAX_JOINTS);
        }
        for (int i = 0; i < n && r == IG_OK; i++) {
            r = num(p, i + 1, "start", -10.0, 10.0, &s->start_q[i]);
        }
        s->n_start = (uint8_t)n;
        s->start_line = p->line;
    } else if (strcmp(kw, "drive") == 0) {
        if (p->ntok < 3 || (p->ntok % 2) == 0) {
            return fail(p, IG_E_FORMAT, "drive", "expected key value pairs");
        }
        for (int i = 1; i < p->ntok && r == IG_OK; i += 2) {
            const char *k = p->tok[i];
            if (strcmp(k, "lag_s") == 0) {
                r = num(p, i + 1, "lag_s", 0.0, 1.0, &s->drive_lag_s);
            } else if (strcmp(k, "accel_rad_s2") == 0) {
                r = num(p, i + 1, "accel_rad_s2", 0.01, 10000.0, &s->drive_accel_rad_s2);
            } else if (strcmp(k, "quant_rad") == 0) {
                r = num(p, i + 1, "quant_rad", 0.0, 0.1, &s->drive_quant_rad);
            } else if (strcmp(k, "noise_rad") == 0) {
                r = num(p, i + 1, "noise_rad", 0.0, 0.1, &s->drive_noise_rad);
            } else if (strcmp(k, "vel_noise_rad_s") == 0) {
                r = num(p, i + 1, "vel_noise_rad_s", 0.0, 1.0, &s->drive_vel_noise_rad_s);
            } else if (strcmp(k, "cmd_timeout_s") == 0) {
                r = num(p, i + 1, "cmd_timeout_s", 0.0005, 10.0, &s->drive_cmd_timeout_s);
            } else {
                return fail(p, IG_E_FORMAT, k,
                            "unknown drive option (lag_s, accel_rad_s2, quant_rad, noise_rad, vel_noise_rad_s, "
                            "cmd_timeout_s)");
            }
        }
    } else if (strcmp(kw, "human") == 0) {
        if (p->ntok != 2 || strlen(p->tok[1]) >= IG_SCN_PATH_LEN) {
            return fail(p, IG_E_FORMAT, "human", "expected default, none or one file name");
        }
        if (strcmp(p->tok[1], "none") == 0) {
            s->human[0] = '\0';
        } else {
            size_t hl = strlen(p->tok[1]); /* < IG_SCN_PATH_LEN, checked above */
            memcpy(s->human, p->tok[1], hl + 1u);
        }
    } else if (strcmp(kw, "move_joint") == 0 || strcmp(kw, "move_cart") == 0 || strcmp(kw, "pause") == 0 ||
               strcmp(kw, "payload") == 0) {
        if (s->n_steps >= IG_SCN_MAX_STEPS) {
            return fail(p, IG_E_FULL, kw, "more than %d steps", IG_SCN_MAX_STEPS);
        }
        ig_scn_step st;
        memset(&st, 0, sizeof st);
        st.line = p->line;
        st.timeout_s = 30.0;
        if (strcmp(kw, "move_joint") == 0) {
            st.kind = IG_SCN_STEP_MOVE_JOINT;
            st.accel = 5.0;
            int n = 0;
            while (1 + n < p->ntok && n < IG_SCN_MAX_JOINTS && is_number_token(p->tok[1 + n])) {
                r = num(p, 1 + n, "move_joint", -10.0, 10.0, &st.target[n]);
                if (r != IG_OK) {
                    return r;
                }
                n++;
            }
            if (n == 0) {
                return fail(p, IG_E_FORMAT, "move_joint", "expected 1..%d joint positions", IG_SCN_MAX_JOINTS);
            }
            st.n_values = (uint8_t)n;
            r = step_options(p, 1 + n, &st, false);
        } else if (strcmp(kw, "move_cart") == 0) {
            st.kind = IG_SCN_STEP_MOVE_CART;
            st.accel = 5.0;
            st.point = 0xFFu; /* the last monitored point */
            for (int i = 0; i < 3 && r == IG_OK; i++) {
                r = num(p, 1 + i, "move_cart", -5.0, 5.0, &st.target[i]);
            }
            st.n_values = 3;
            if (r == IG_OK) {
                r = step_options(p, 4, &st, true);
            }
        } else if (strcmp(kw, "pause") == 0) {
            st.kind = IG_SCN_STEP_PAUSE;
            if (p->ntok != 2) {
                return fail(p, IG_E_FORMAT, "pause", "expected one duration in s");
            }
            r = num(p, 1, "pause", 0.0, 3600.0, &st.duration_s);
        } else {
            st.kind = IG_SCN_STEP_PAYLOAD;
            r = num(p, 1, "payload", 0.0, 100.0, &st.payload_kg);
            if (r == IG_OK && p->ntok > 2) {
                if (p->ntok != 6 || strcmp(p->tok[2], "com") != 0) {
                    return fail(p, IG_E_FORMAT, "payload", "expected 'payload KG [com X Y Z]'");
                }
                for (int i = 0; i < 3 && r == IG_OK; i++) {
                    r = num(p, 3 + i, "com", -1.0, 1.0, &st.payload_com_m[i]);
                }
            }
        }
        if (r == IG_OK) {
            s->steps[s->n_steps++] = st;
        }
    } else if (strcmp(kw, "fault") == 0) {
        r = parse_fault(p, s);
    } else if (strcmp(kw, "expect") == 0) {
        if ((p->ntok == 4 || (p->ntok == 6 && strcmp(p->tok[4], "output_within_ms") == 0)) &&
            strcmp(p->tok[1], "safe_stop") == 0 && strcmp(p->tok[2], "within_ms") == 0) {
            r = num(p, 3, "within_ms", 0.0, 60000.0, &s->expect_stop_within_ms);
            if (r == IG_OK && p->ntok == 6) {
                r = num(p, 5, "output_within_ms", 0.0, 60000.0, &s->expect_output_within_ms);
            }
            s->expect_safe_stop = true;
        } else if (p->ntok == 2 && strcmp(p->tok[1], "no_injury") == 0) {
            s->expect_no_injury = true;
        } else if (p->ntok == 2 && strcmp(p->tok[1], "rejected") == 0) {
            s->expect_rejected = true;
        } else {
            return fail(p, IG_E_FORMAT, "expect", "expected 'safe_stop within_ms X [output_within_ms Y]', 'rejected' or 'no_injury'");
        }
    } else {
        return fail(p, IG_E_FORMAT, kw,
                    "unknown keyword (robot, rate_hz, duration_s, profile, seed, start, drive, human, "
                    "move_joint, move_cart, pause, payload, fault, expect)");
    }
    if (r == IG_OK && p->ntok > 1) {
        /* single-value settings take exactly one value */
        static const char *const single[] = {"rate_hz", "duration_s", "seed"};
        for (size_t i = 0; i < sizeof single / sizeof single[0]; i++) {
            if (strcmp(kw, single[i]) == 0 && p->ntok != 2) {
                return fail(p, IG_E_FORMAT, kw, "expected exactly one value");
            }
        }
    }
    return r;
}

void ig_scenario_defaults(ig_scenario *s)
{
    memset(s, 0, sizeof *s);
    s->rate_hz = 1000.0;
    s->duration_s = 10.0;
    s->profile = IG_SCN_PROFILE_UNSET;
    s->drive_lag_s = 0.005;
    s->drive_accel_rad_s2 = 50.0;
    s->drive_quant_rad = 6.283185307179586 / 1048576.0; /* a 20-bit encoder */
    s->drive_noise_rad = 0.0;
    s->drive_vel_noise_rad_s = 0.0;
    s->drive_cmd_timeout_s = 0.020;
}

ig_status ig_scenario_parse(const char *text, size_t len, const char *file_name, ig_scenario *out, char *err,
                            size_t err_len)
{
    /* token buffers and the scratch copy are large: on the heap (host code) */
    parser *pp = calloc(1u, sizeof *pp);
    ig_scenario *s = malloc(sizeof *s);
    if (err != NULL && err_len > 0u) {
        err[0] = '\0';
    }
    if (s == NULL || pp == NULL) {
        free(pp);
        free(s);
        return IG_E_IO;
    }
    parser *p = pp;
    p->file = (file_name != NULL) ? file_name : "<scenario>";
    p->err = err;
    p->err_len = err_len;
    ig_status r = IG_OK;
    if (text == NULL || out == NULL) {
        r = fail(p, IG_E_ARG, "file", "no text");
    } else if (len > IG_SCN_MAX_BYTES) {
        r = fail(p, IG_E_RANGE, "file", "%zu bytes, more than %d", len, IG_SCN_MAX_BYTES);
    }
    if (r == IG_OK) {
        ig_scenario_defaults(s);
    }
    size_t pos = 0;
    while (r == IG_OK && pos < len) {
        size_t end = pos;
        while (end < len && text[end] != '\n') {
            end++;
        }
        p->line++;
        if (end - pos > IG_SCN_MAX_LINE) {
            r = fail(p, IG_E_FORMAT, "line", "longer than %d characters", IG_SCN_MAX_LINE);
            break;
        }
        r = tokenize(p, text + pos, end - pos);
        if (r == IG_OK && p->ntok > 0) {
            r = parse_line(p, s);
        }
        pos = end + 1u;
    }
    if (r == IG_OK) {
        /* cross-field checks */
        for (uint8_t i = 0; i < s->n_faults && r == IG_OK; i++) {
            if (s->faults[i].at_s > s->duration_s) {
                p->line = s->faults[i].line;
                r = fail(p, IG_E_RANGE, "at", "%g s is after the end of the run (duration_s %g)",
                         s->faults[i].at_s, s->duration_s);
            }
        }
        if (r == IG_OK && s->robot[0] != '\0' && ig_robot_find(s->robot) != NULL) {
            r = ig_scenario_check_robot(s, ig_robot_find(s->robot), p->file, err, err_len);
        }
        if (r == IG_OK && (s->expect_safe_stop || s->expect_rejected) && s->n_faults == 0u) {
            p->line = 0;
            r = fail(p, IG_E_CONFIG, "expect", "'expect safe_stop' and 'expect rejected' need at least one fault");
        }
    }
    if (r == IG_OK) {
        *out = *s;
    }
    free(s);
    free(pp);
    return r;
}

ig_status ig_scenario_check_robot(const ig_scenario *s, const ig_robot_desc *robot, const char *file_name, char *err,
                                  size_t err_len)
{
    if ((s == NULL) || (robot == NULL)) {
        return IG_E_ARG;
    }
    if ((s->n_start == 0u) || (s->n_start == robot->n_joints)) {
        return IG_OK;
    }
    if ((err != NULL) && (err_len > 0u)) {
        (void)snprintf(err, err_len, "%s:%u: field 'start': %u joint positions, robot '%s' has %u joints (give every "
                       "joint)",
                       (file_name != NULL) ? file_name : "<scenario>", (unsigned)s->start_line, (unsigned)s->n_start,
                       robot->name, (unsigned)robot->n_joints);
    }
    return IG_E_CONFIG;
}

ig_status ig_scenario_load(const char *path, ig_scenario *out, char *err, size_t err_len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        }
        return IG_E_IO;
    }
    char *buf = malloc(IG_SCN_MAX_BYTES + 1u);
    if (buf == NULL) {
        fclose(f);
        return IG_E_IO;
    }
    size_t n = fread(buf, 1u, IG_SCN_MAX_BYTES + 1u, f);
    bool bad = ferror(f) != 0;
    fclose(f);
    ig_status r;
    if (bad) {
        if (err != NULL && err_len > 0u) {
            (void)snprintf(err, err_len, "%s: read error", path);
        }
        r = IG_E_IO;
    } else {
        r = ig_scenario_parse(buf, n, path, out, err, err_len);
    }
    free(buf);
    return r;
}
