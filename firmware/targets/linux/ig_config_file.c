/* ig_config_file: parser of the Linux target's key = value file (host code).
 * Everything is parsed into a copy and copied back only when the whole
 * file was accepted, so an error never half-applies a file. */
#include "firmware/targets/linux/ig_config_file.h"
#include "firmware/targets/linux/ig_config_checks.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "host_sim/common/ig_cli_args.h"
#include "models/core/ig_body.h"
#include "models/core/ig_model_uncertainty.h"

typedef enum { T_FLOAT, T_DOUBLE, T_U16, T_U32, T_U8, T_INT, T_BOOL, T_BASIS, T_ZONE, T_STOP, T_PATH } val_type;

typedef struct {
    val_type type;
    void *ptr;
    double min;
    double max;
    const char *why; /* reason for a bound beyond plain sanity (NULL: none), in the range error */
} key_desc;

/* Bounds that are safety rules, not sanity ranges (docs/configuration.md,
 * "Safety bounds"). The latency allowance a_max * (T_cycle + latency_s)
 * is the speed a point can gain before a clamped command takes effect
 * (firmware/monitor); 0 in either factor silently removes it. */
/* input + output transport, one 250 us cycle each at the fastest rate the
 * app accepts (firmware/app/ig_app.h: cycle_us >= 250) */
#define LATENCY_MIN_S 0.0005
/* a floor against 0, not a realistic value: the default is the Panda's
 * 13 m/s^2 (docs/monitor.md) */
#define ACCEL_MIN_M_S2 1.0
/* 4-6 % of the allowed speeds at the nasal bone for the Panda's points
 * (0.33-0.50 m/s, `ig-sim limit` with the default configuration) */
#define OVERSPEED_TOL_MAX_M_S 0.02
static const char why_latency[] = "less than the input + output transport at the fastest cycle (2 x 250 us) "
                                  "would shrink or remove the latency allowance";
static const char why_accel[] = "the latency allowance is a_max x (cycle + latency): below 1 m/s^2 it all but "
                                "vanishes (use the arm's measured value)";
static const char why_overspeed[] = "measured speed may exceed the clamp's target by this until the stop; more is "
                                    "a sizeable share of the allowed speed";

static const char *const contact_names[IG_CONTACT_COUNT] = {"free", "clamped"};

static int name_index(const char *name, const char *const *names, int n)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(name, names[i]) == 0) {
            return i;
        }
    }
    return -1;
}

/* region names: the one vocabulary of models/core/ig_body.h */
static int region_index(const char *name)
{
    const ig_region r = ig_region_parse(name);
    return (r == IG_REGION_COUNT) ? -1 : (int)r;
}

void ig_target_settings_defaults(ig_target_settings *s)
{
    if (s == NULL) {
        return;
    }
    s->stop_kind = IG_LINUX_STOP_NONE;
    s->stop_path[0] = '\0';
    s->stop_can_id = 0u;
    s->watchdog_path[0] = '\0';
    s->sched_fifo_priority = 0;
    s->lock_memory = false;
    s->rcvbuf_bytes = 0;
    s->file_name[0] = '\0';
    s->n_keys_set = 0u;
    s->n_weakened = 0u;
}

static key_desc kd(val_type t, void *p, double lo, double hi)
{
    key_desc d;
    d.type = t;
    d.ptr = p;
    d.min = lo;
    d.max = hi;
    d.why = NULL;
    return d;
}

/* The reason of a safety bound (NULL for a plain sanity range). */
static const char *bound_reason(const char *key)
{
    static const struct {
        const char *key;
        const char *why;
    } reasons[] = {
        {"latency_s", why_latency},
        {"cart_accel_max_m_s2", why_accel},
        {"overspeed_tol_m_s", why_overspeed},
    };
    for (size_t i = 0; i < sizeof reasons / sizeof reasons[0]; i++) {
        if (strcmp(key, reasons[i].key) == 0) {
            return reasons[i].why;
        }
    }
    return NULL;
}

/* Finds key; false if unknown. */
static bool lookup(ig_target_settings *s, const char *key, key_desc *d)
{
    ig_monitor_config *m = &s->app.monitor;
    ig_app_config *a = &s->app;
    static const struct {
        const char *name;
        val_type type;
        size_t off;
        double lo, hi;
    } scalars[] = {
#define MON(f) offsetof(ig_target_settings, app.monitor.f)
#define APP(f) offsetof(ig_target_settings, app.f)
        {"point_mask", T_U8, MON(point_mask), 1, 15},
        {"latency_s", T_FLOAT, MON(latency_s), LATENCY_MIN_S, 1},
        {"cart_accel_max_m_s2", T_FLOAT, MON(cart_accel_max_m_s2), ACCEL_MIN_M_S2, 1000},
        {"basis", T_BASIS, MON(basis), 0, 0},
        {"chest_deflection_limit_mm", T_FLOAT, MON(chest_deflection_limit_mm), 0, 200},
        {"model_uncertainty_factor", T_FLOAT, MON(model_uncertainty_factor), 1, 10},
        {"zone_margin_m", T_FLOAT, MON(zone_margin_m), 0, 10},
        {"pos_margin_rad", T_FLOAT, MON(pos_margin_rad), 0, 1},
        {"vel_margin_rel", T_FLOAT, MON(vel_margin_rel), 0, 1},
        {"consistency_tol_rad", T_FLOAT, MON(consistency_tol_rad), 0, 1},
        {"direction_eps_m_s", T_FLOAT, MON(direction_eps_m_s), 0, 1},
        {"overspeed_tol_m_s", T_FLOAT, MON(overspeed_tol_m_s), 0, OVERSPEED_TOL_MAX_M_S},
        {"standstill_rad_s", T_FLOAT, MON(standstill_rad_s), 0, 1},
        {"stale_cycles", T_U16, MON(stale_cycles), 0, 65534},
        {"input_fault_cycles", T_U16, MON(input_fault_cycles), 0, 65534},
        {"overspeed_cycles", T_U16, MON(overspeed_cycles), 0, 65534},
        {"stop_ramp_cycles", T_U16, MON(stop_ramp_cycles), 0, 65534},
        {"stop_timeout_cycles", T_U16, MON(stop_timeout_cycles), 0, 65534},
        {"startup_cycles", T_U16, MON(startup_cycles), 0, 65534},
        {"payload_mass_max_kg", T_FLOAT, MON(payload_mass_max_kg), 0, 1000},
        {"payload_com_max_m", T_FLOAT, MON(payload_com_max_m), 0, 10},
        {"payload_inertia_max_kgm2", T_FLOAT, MON(payload_inertia_max_kgm2), 0, 100},
        {"bus.bitrate", T_U32, APP(bus.nominal_bps), 10000, 1000000},
        {"bus.data_bitrate", T_U32, APP(bus.data_bps), 0, 8000000},
        {"bus.fd", T_BOOL, APP(bus.fd), 0, 0},
        {"max_rx_frames_per_cycle", T_U16, APP(max_rx_frames_per_cycle), 1, 256},
        {"diag_every_n_cycles", T_U16, APP(diag_every_n_cycles), 0, 65535},
        {"heartbeat_every_n_cycles", T_U16, APP(heartbeat_every_n_cycles), 0, 65535},
        {"e2e_max_delta_counter", T_U8, APP(e2e_max_delta_counter), 1, 14},
        {"safe_stop_timeout_cycles", T_U32, APP(safe_stop_timeout_cycles), 1, 1000000},
        {"watchdog_timeout_ms", T_U32, APP(watchdog_timeout_ms), 0, 60000},
        {"cia402.sync_id", T_U16, APP(cia402.sync_id), 1, 0x7FF},
        {"cia402.heartbeat_consumer_ms", T_U16, APP(cia402.heartbeat_consumer_ms), 0, 65535},
        {"cia402.heartbeat_producer_ms", T_U16, APP(cia402.heartbeat_producer_ms), 0, 65535},
        {"cia402.xcheck.tol_abs_rad_s", T_FLOAT, APP(cia402_xcheck.tol_abs_rad_s), 0, 100},
        {"cia402.xcheck.tol_rel", T_FLOAT, APP(cia402_xcheck.tol_rel), 0, 10},
        {"cia402.xcheck.dt_min_us", T_U32, APP(cia402_xcheck.dt_min_us), 1, 10000000},
        {"cia402.xcheck.dt_max_us", T_U32, APP(cia402_xcheck.dt_max_us), 1, 10000000},
        {"stop_output", T_STOP, offsetof(ig_target_settings, stop_kind), 0, 0},
        {"watchdog_device", T_PATH, offsetof(ig_target_settings, watchdog_path), 0, 0},
        {"sched_fifo_priority", T_INT, offsetof(ig_target_settings, sched_fifo_priority), 0, 99},
        {"lock_memory", T_BOOL, offsetof(ig_target_settings, lock_memory), 0, 0},
        {"rcvbuf_bytes", T_INT, offsetof(ig_target_settings, rcvbuf_bytes), 0, 64 * 1024 * 1024},
#undef MON
#undef APP
    };
    for (size_t i = 0; i < sizeof scalars / sizeof scalars[0]; i++) {
        if (strcmp(key, scalars[i].name) == 0) {
            *d = kd(scalars[i].type, (char *)s + scalars[i].off, scalars[i].lo, scalars[i].hi);
            d->why = bound_reason(key);
            return true;
        }
    }
    char word[48];
    int idx = -1;
    int n = 0;
    if ((sscanf(key, "guard.%47[a-z]%n", word, &n) == 1) && (key[n] == '\0') &&
        ((idx = region_index(word)) >= 0)) {
        *d = kd(T_BOOL, &m->region_guarded[idx], 0, 0);
        return true;
    }
    if ((sscanf(key, "contact.%47[a-z]%n", word, &n) == 1) && (key[n] == '\0') &&
        ((idx = name_index(word, contact_names, IG_CONTACT_COUNT)) >= 0)) {
        *d = kd(T_BOOL, &m->contact_guarded[idx], 0, 0);
        return true;
    }
    if ((sscanf(key, "force_limit_N.%47[a-z]%n", word, &n) == 1) && (key[n] == '\0') &&
        ((idx = region_index(word)) >= 0)) {
        *d = kd(T_FLOAT, &m->force_limit_N[idx], 1, 100000);
        return true;
    }
    unsigned p = 0;
    char canon[64];
    /* indices as written by the docs only ("zone.0", not "zone.00"): an
     * alias would let one setting be given twice */
    if ((sscanf(key, "zone.%u.%47[a-z]%n", &p, word, &n) == 2) && (key[n] == '\0') && (p < IG_MAX_POINTS) &&
        (snprintf(canon, sizeof canon, "zone.%u.%s", p, word) > 0) && (strcmp(canon, key) == 0) &&
        ((idx = region_index(word)) >= 0)) {
        *d = kd(T_ZONE, &m->zone[p][idx], 0, 0);
        return true;
    }
    unsigned j = 0;
    if ((sscanf(key, "cia402.joint%u.%47[a-z_]%n", &j, word, &n) == 2) && (key[n] == '\0') &&
        (j < IG_CIA402_MAX_JOINTS) && (snprintf(canon, sizeof canon, "cia402.joint%u.%s", j, word) > 0) &&
        (strcmp(canon, key) == 0)) {
        ig_cia402_joint_config *jc = &a->cia402.joint[j];
        if (strcmp(word, "node_id") == 0) {
            *d = kd(T_U8, &jc->node_id, 1, 127);
        } else if (strcmp(word, "tpdo_id") == 0) {
            *d = kd(T_U16, &jc->tpdo_id, 1, 0x7FF);
        } else if (strcmp(word, "rpdo_id") == 0) {
            *d = kd(T_U16, &jc->rpdo_id, 1, 0x7FF);
        } else if (strcmp(word, "status_tpdo_id") == 0) {
            *d = kd(T_U16, &jc->status_tpdo_id, 0, 0x7FF);
        } else if (strcmp(word, "control_rpdo_id") == 0) {
            *d = kd(T_U16, &jc->control_rpdo_id, 0, 0x7FF);
        } else if (strcmp(word, "counts_per_rad") == 0) {
            *d = kd(T_DOUBLE, &jc->counts_per_rad, -1e12, 1e12);
        } else if (strcmp(word, "vel_units_per_rad_s") == 0) {
            *d = kd(T_DOUBLE, &jc->vel_units_per_rad_s, -1e12, 1e12);
        } else if (strcmp(word, "vel_abs_max_rad_s") == 0) {
            *d = kd(T_FLOAT, &jc->vel_abs_max_rad_s, 0, 1000);
        } else {
            return false;
        }
        return true;
    }
    return false;
}

static void fmt_err(char *err, size_t len, const char *fmt, ...)
{
    if ((err == NULL) || (len == 0u)) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(err, len, fmt, ap);
    va_end(ap);
}

/* decimal only: no hex float, no inf/nan (host_sim/common/ig_cli_args.h) */
static bool parse_double(const char *v, double *out)
{
    return ig_args_decimal(v, -HUGE_VAL, HUGE_VAL, out);
}

/* decimal or 0x hex, never octal */
static bool parse_integer(const char *v, long long *out)
{
    int64_t x = 0;
    if (!ig_args_integer(v, INT64_MIN, INT64_MAX, &x)) {
        return false;
    }
    *out = (long long)x;
    return true;
}

static bool parse_bool(const char *v, bool *out)
{
    if ((strcmp(v, "yes") == 0) || (strcmp(v, "true") == 0) || (strcmp(v, "1") == 0)) {
        *out = true;
        return true;
    }
    if ((strcmp(v, "no") == 0) || (strcmp(v, "false") == 0) || (strcmp(v, "0") == 0)) {
        *out = false;
        return true;
    }
    return false;
}

/* Applies value v to d; on error writes "what is wrong" into msg. */
static bool apply_value(ig_target_settings *s, const key_desc *d, const char *v, char *msg, size_t msg_len)
{
    double x = 0.0;
    long long i = 0;
    switch (d->type) {
    case T_FLOAT:
    case T_DOUBLE:
        if (!parse_double(v, &x)) {
            fmt_err(msg, msg_len, "'%s' is not a finite number (decimal only: no hex, inf or nan)", v);
            return false;
        }
        if ((x < d->min) || (x > d->max)) {
            if (d->why != NULL) {
                fmt_err(msg, msg_len, "%s is out of range [%g, %g]: %s", v, d->min, d->max, d->why);
            } else {
                fmt_err(msg, msg_len, "%s is out of range [%g, %g]", v, d->min, d->max);
            }
            return false;
        }
        if (d->type == T_FLOAT) {
            *(float *)d->ptr = (float)x;
        } else {
            *(double *)d->ptr = x;
        }
        return true;
    case T_U8:
    case T_U16:
    case T_U32:
    case T_INT:
        if (!parse_integer(v, &i)) {
            fmt_err(msg, msg_len, "'%s' is not an integer (decimal or 0x hex)", v);
            return false;
        }
        if (((double)i < d->min) || ((double)i > d->max)) {
            fmt_err(msg, msg_len, "%s is out of range [%.0f, %.0f]", v, d->min, d->max);
            return false;
        }
        if (d->type == T_U8) {
            *(uint8_t *)d->ptr = (uint8_t)i;
        } else if (d->type == T_U16) {
            *(uint16_t *)d->ptr = (uint16_t)i;
        } else if (d->type == T_U32) {
            *(uint32_t *)d->ptr = (uint32_t)i;
        } else {
            *(int *)d->ptr = (int)i;
        }
        return true;
    case T_BOOL:
        if (!parse_bool(v, (bool *)d->ptr)) {
            fmt_err(msg, msg_len, "'%s' is not yes or no", v);
            return false;
        }
        return true;
    case T_BASIS: {
        ig_monitor_basis *b = d->ptr;
        if (strcmp(v, "map") == 0) {
            *b = IG_MONITOR_BASIS_MAP;
        } else if (strcmp(v, "iso") == 0) {
            *b = IG_MONITOR_BASIS_ISO;
        } else if (strcmp(v, "min") == 0) {
            *b = IG_MONITOR_BASIS_MIN;
        } else {
            fmt_err(msg, msg_len, "'%s' is not one of map, iso, min", v);
            return false;
        }
        return true;
    }
    case T_ZONE: {
        ig_monitor_zone *z = d->ptr;
        if (strcmp(v, "off") == 0) {
            z->enabled = false;
            z->z_min_m = 0.0f;
            z->z_max_m = 0.0f;
            return true;
        }
        char a[64], b[64], extra[2];
        double lo = 0.0, hi = 0.0;
        if ((sscanf(v, "%63s %63s %1s", a, b, extra) != 2) || !parse_double(a, &lo) || !parse_double(b, &hi)) {
            fmt_err(msg, msg_len, "'%s' is not 'off' or two heights 'z_min_m z_max_m'", v);
            return false;
        }
        if ((lo > hi) || (fabs(lo) > 100.0) || (fabs(hi) > 100.0)) {
            fmt_err(msg, msg_len, "'%s': need z_min_m <= z_max_m within [-100, 100] m", v);
            return false;
        }
        z->enabled = true;
        z->z_min_m = (float)lo;
        z->z_max_m = (float)hi;
        return true;
    }
    case T_STOP: {
        if (strcmp(v, "none") == 0) {
            s->stop_kind = IG_LINUX_STOP_NONE;
            return true;
        }
        if (strncmp(v, "file:", 5) == 0) {
            const size_t n = strlen(v + 5);
            if ((n == 0u) || (n >= IG_CONFIG_PATH_MAX)) {
                fmt_err(msg, msg_len, "file path must be 1..%u characters", IG_CONFIG_PATH_MAX - 1u);
                return false;
            }
            s->stop_kind = IG_LINUX_STOP_FILE;
            memcpy(s->stop_path, v + 5, n + 1u);
            return true;
        }
        if (strncmp(v, "can:", 4) == 0) {
            if (!parse_integer(v + 4, &i) || (i < 1) || (i > 0x7FF)) {
                fmt_err(msg, msg_len, "'%s': CAN id must be an 11-bit id 0x001..0x7FF", v);
                return false;
            }
            s->stop_kind = IG_LINUX_STOP_CAN;
            s->stop_can_id = (uint32_t)i;
            return true;
        }
        fmt_err(msg, msg_len, "'%s' is not none, file:PATH or can:ID", v);
        return false;
    }
    case T_PATH: {
        char *dst = d->ptr;
        if (strcmp(v, "none") == 0) {
            dst[0] = '\0';
            return true;
        }
        const size_t n = strlen(v);
        if (n >= IG_CONFIG_PATH_MAX) {
            fmt_err(msg, msg_len, "path longer than %u characters", IG_CONFIG_PATH_MAX - 1u);
            return false;
        }
        memcpy(dst, v, n + 1u);
        return true;
    }
    default:
        fmt_err(msg, msg_len, "internal: unknown value type");
        return false;
    }
}

static bool is_space(char c)
{
    return (c == ' ') || (c == '\t') || (c == '\r');
}

/* Trim in place: returns the first non-space char, cuts trailing spaces. */
static char *trim(char *p)
{
    while (is_space(*p)) {
        p++;
    }
    size_t n = strlen(p);
    while ((n > 0u) && is_space(p[n - 1u])) {
        p[--n] = '\0';
    }
    return p;
}

static bool key_chars_ok(const char *k)
{
    if (*k == '\0') {
        return false;
    }
    for (; *k != '\0'; k++) {
        const char c = *k;
        const bool ok = ((c >= 'a') && (c <= 'z')) || ((c >= 'A') && (c <= 'Z')) || ((c >= '0') && (c <= '9')) ||
                        (c == '_') || (c == '.');
        if (!ok) {
            return false;
        }
    }
    return true;
}

ig_status ig_config_parse(const char *text, size_t len, const char *fname, ig_target_settings *s, char *err,
                          size_t err_len)
{
    if ((s == NULL) || ((text == NULL) && (len > 0u))) {
        fmt_err(err, err_len, "internal: NULL argument");
        return IG_E_ARG;
    }
    if (fname == NULL) {
        fname = "(config)";
    }
    if (len > IG_CONFIG_MAX_BYTES) {
        fmt_err(err, err_len, "%s: file larger than %u bytes", fname, IG_CONFIG_MAX_BYTES);
        return IG_E_FORMAT;
    }
    /* work on a copy: nothing is applied unless the whole file is good */
    static ig_target_settings work;
    work = *s;
    static ig_config_override overrides[IG_CONFIG_MAX_WEAKENED];
    size_t n_overrides = 0u;
    (void)snprintf(work.file_name, sizeof work.file_name, "%s", fname);
    size_t pos = 0u;
    uint32_t line_no = 0u;
    while (pos < len) {
        line_no++;
        size_t end = pos;
        while ((end < len) && (text[end] != '\n')) {
            end++;
        }
        const size_t n = end - pos;
        if (n >= IG_CONFIG_MAX_LINE) {
            fmt_err(err, err_len, "%s:%u: line longer than %u characters", fname, line_no, IG_CONFIG_MAX_LINE - 1u);
            return IG_E_FORMAT;
        }
        char buf[IG_CONFIG_MAX_LINE];
        memcpy(buf, text + pos, n);
        buf[n] = '\0';
        pos = (end < len) ? (end + 1u) : end;
        if (memchr(buf, '\0', n) != NULL) {
            fmt_err(err, err_len, "%s:%u: NUL byte in line", fname, line_no);
            return IG_E_FORMAT;
        }
        char *hash = strchr(buf, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *l = trim(buf);
        if (*l == '\0') {
            continue;
        }
        char *eq = strchr(l, '=');
        if (eq == NULL) {
            fmt_err(err, err_len, "%s:%u: '%.60s': expected 'key = value'", fname, line_no, l);
            return IG_E_FORMAT;
        }
        *eq = '\0';
        char *key = trim(l);
        char *val = trim(eq + 1);
        if (!key_chars_ok(key) || (strlen(key) >= sizeof work.key_set[0])) {
            fmt_err(err, err_len, "%s:%u: '%.60s': not a valid key name", fname, line_no, key);
            return IG_E_FORMAT;
        }
        if (*val == '\0') {
            fmt_err(err, err_len, "%s:%u: %s: missing value", fname, line_no, key);
            return IG_E_FORMAT;
        }
        for (uint16_t k = 0u; k < work.n_keys_set; k++) {
            if (strcmp(work.key_set[k], key) == 0) {
                fmt_err(err, err_len, "%s:%u: %s: set twice (first on line %u)", fname, line_no, key,
                        work.key_line[k]);
                return IG_E_CONFIG;
            }
        }
        key_desc d;
        const size_t ovl = strlen(IG_CONFIG_OVERRIDE_PREFIX);
        const bool is_override = strncmp(key, IG_CONFIG_OVERRIDE_PREFIX, ovl) == 0;
        if (!lookup(&work, is_override ? (key + ovl) : key, &d)) {
            fmt_err(err, err_len, "%s:%u: %s: unknown key (see docs/configuration.md)", fname, line_no, key);
            return IG_E_CONFIG;
        }
        char msg[320];
        if (is_override) { /* checked against the settings once the whole file is read */
            if (n_overrides >= IG_CONFIG_MAX_WEAKENED) {
                fmt_err(err, err_len, "%s:%u: %s: more than %u overrides", fname, line_no, key,
                        IG_CONFIG_MAX_WEAKENED);
                return IG_E_CONFIG;
            }
            ig_config_override *o = &overrides[n_overrides++];
            (void)snprintf(o->key, sizeof o->key, "%s", key + ovl);
            (void)snprintf(o->reason, sizeof o->reason, "%s", val);
            o->line = line_no;
        } else if (!apply_value(&work, &d, val, msg, sizeof msg)) {
            fmt_err(err, err_len, "%s:%u: %s: %s", fname, line_no, key, msg);
            return IG_E_RANGE;
        }
        if (work.n_keys_set >= IG_CONFIG_MAX_KEYS) {
            fmt_err(err, err_len, "%s:%u: %s: more than %u keys", fname, line_no, key, IG_CONFIG_MAX_KEYS);
            return IG_E_CONFIG;
        }
        (void)snprintf(work.key_set[work.n_keys_set], sizeof work.key_set[0], "%s", key);
        work.key_line[work.n_keys_set] = line_no;
        work.n_keys_set++;
    }
    const ig_status wst = ig_config_check_weakened(&work, s, overrides, n_overrides, err, err_len);
    if (wst != IG_OK) {
        return wst;
    }
    const ig_status ist = ig_config_check_ids(&work, -1, NULL, err, err_len);
    if (ist != IG_OK) {
        return ist;
    }
    *s = work;
    return IG_OK;
}

ig_status ig_config_load_file(const char *path, ig_target_settings *s, char *err, size_t err_len)
{
    if ((path == NULL) || (s == NULL)) {
        fmt_err(err, err_len, "internal: NULL argument");
        return IG_E_ARG;
    }
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        fmt_err(err, err_len, "%s: cannot read (%s)", path, strerror(errno));
        return IG_E_IO;
    }
    static char buf[IG_CONFIG_MAX_BYTES + 1u];
    const size_t n = fread(buf, 1u, sizeof buf, fp);
    const bool failed = ferror(fp) != 0;
    (void)fclose(fp);
    if (failed) {
        fmt_err(err, err_len, "%s: cannot read (I/O error)", path);
        return IG_E_IO;
    }
    return ig_config_parse(buf, n, path, s, err, err_len);
}

const char *ig_config_key_for_monitor_fault(ig_monitor_fault f)
{
    switch (f) {
    case IG_MONITOR_FAULT_CFG_POINT_MASK: return "point_mask";
    case IG_MONITOR_FAULT_CFG_CYCLE: return "--rate";
    case IG_MONITOR_FAULT_CFG_LATENCY: return "latency_s";
    case IG_MONITOR_FAULT_CFG_ACCEL: return "cart_accel_max_m_s2";
    case IG_MONITOR_FAULT_CFG_BASIS: return "basis";
    case IG_MONITOR_FAULT_CFG_MAP: return "basis";
    case IG_MONITOR_FAULT_CFG_REGIONS: return "guard.*";
    case IG_MONITOR_FAULT_CFG_CONTACTS: return "contact.*";
    case IG_MONITOR_FAULT_CFG_FORCE_LIMIT: return "force_limit_N.*";
    case IG_MONITOR_FAULT_CFG_DEFLECTION_LIMIT: return "chest_deflection_limit_mm";
    case IG_MONITOR_FAULT_CFG_UNCERTAINTY: return "model_uncertainty_factor";
    case IG_MONITOR_FAULT_CFG_ZONE: return "zone.*";
    case IG_MONITOR_FAULT_CFG_ZONE_MARGIN: return "zone_margin_m";
    case IG_MONITOR_FAULT_CFG_POS_MARGIN: return "pos_margin_rad";
    case IG_MONITOR_FAULT_CFG_VEL_MARGIN: return "vel_margin_rel";
    case IG_MONITOR_FAULT_CFG_CONSISTENCY: return "consistency_tol_rad";
    case IG_MONITOR_FAULT_CFG_STALE: return "stale_cycles";
    case IG_MONITOR_FAULT_CFG_INPUT_FAULT: return "input_fault_cycles";
    case IG_MONITOR_FAULT_CFG_OVERSPEED: return "overspeed_cycles";
    case IG_MONITOR_FAULT_CFG_STOP_RAMP: return "stop_ramp_cycles";
    case IG_MONITOR_FAULT_CFG_STOP_TIMEOUT: return "stop_timeout_cycles";
    case IG_MONITOR_FAULT_CFG_STANDSTILL: return "standstill_rad_s";
    case IG_MONITOR_FAULT_CFG_STARTUP: return "startup_cycles";
    case IG_MONITOR_FAULT_CFG_PAYLOAD: return "payload_mass_max_kg";
    case IG_MONITOR_FAULT_CFG_DIRECTION: return "direction_eps_m_s";
    default: return "";
    }
}

uint32_t ig_config_line_of(const ig_target_settings *s, const char *key)
{
    if ((s == NULL) || (key == NULL)) {
        return 0u;
    }
    const size_t kl = strlen(key);
    const bool wildcard = (kl >= 2u) && (key[kl - 1u] == '*');
    for (uint16_t k = 0u; k < s->n_keys_set; k++) {
        if (wildcard ? (strncmp(s->key_set[k], key, kl - 1u) == 0) : (strcmp(s->key_set[k], key) == 0)) {
            return s->key_line[k];
        }
    }
    return 0u;
}
