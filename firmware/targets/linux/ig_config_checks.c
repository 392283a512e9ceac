/* ig_config_checks: see the header. Host code. */
#include "firmware/targets/linux/ig_config_checks.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "models/core/ig_body.h"
#include "models/core/ig_model_uncertainty.h"

static void fmt(char *err, size_t len, const char *f, ...)
{
    if ((err == NULL) || (len == 0u)) {
        return;
    }
    va_list ap;
    va_start(ap, f);
    (void)vsnprintf(err, len, f, ap);
    va_end(ap);
}

/* Published tolerances (models/core/ig_body.h: the paper, Tables I, II,
 * Sec. 2.3); a configured limit above one weakens the default. */
static double published_force_N(int r)
{
    static const double tol[IG_REGION_COUNT] = {IG_TOL_FRONTAL_FORCE_N, IG_TOL_NASAL_FORCE_N, IG_TOL_LARYNX_FORCE_N,
                                                IG_TOL_CHEST_FORCE_N};
    return tol[r];
}

static int region_of_suffix(const char *key, const char *prefix)
{
    const size_t n = strlen(prefix);
    if (strncmp(key, prefix, n) != 0) {
        return -1;
    }
    const ig_region r = ig_region_parse(key + n);
    return (r == IG_REGION_COUNT) ? -1 : (int)r;
}

/* true if key (set in the file) weakens a default; then value and ref
 * describe it. */
static bool weakens(const char *key, const ig_target_settings *now, const ig_target_settings *before, char *value,
                    size_t vlen, char *ref, size_t rlen)
{
    const ig_monitor_config *m = &now->app.monitor;
    const ig_monitor_config *b = &before->app.monitor;
    int r = region_of_suffix(key, "force_limit_N.");
    if (r >= 0) {
        if ((double)m->force_limit_N[r] > published_force_N(r)) {
            fmt(value, vlen, "%g N", (double)m->force_limit_N[r]);
            fmt(ref, rlen, "published tolerance %g N (models/core/ig_body.h)", published_force_N(r));
            return true;
        }
        return false;
    }
    if (strcmp(key, "chest_deflection_limit_mm") == 0) {
        if ((double)m->chest_deflection_limit_mm > IG_TOL_CHEST_DEFLECTION_MM) {
            fmt(value, vlen, "%g mm", (double)m->chest_deflection_limit_mm);
            fmt(ref, rlen, "published tolerance %g mm (models/core/ig_body.h)", IG_TOL_CHEST_DEFLECTION_MM);
            return true;
        }
        return false;
    }
    if (strcmp(key, "model_uncertainty_factor") == 0) {
        /* compared in float, as the monitor holds it */
        if (m->model_uncertainty_factor < (float)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT) {
            fmt(value, vlen, "%g", (double)m->model_uncertainty_factor);
            fmt(ref, rlen, "default %g (models/core/ig_model_uncertainty.h, docs/model.md)",
                IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT);
            return true;
        }
        return false;
    }
    r = region_of_suffix(key, "guard.");
    if (r >= 0) {
        if (b->region_guarded[r] && !m->region_guarded[r]) {
            fmt(value, vlen, "no");
            fmt(ref, rlen, "default: guarded");
            return true;
        }
        return false;
    }
    if ((strcmp(key, "contact.free") == 0) || (strcmp(key, "contact.clamped") == 0)) {
        const int c = (key[8] == 'f') ? (int)IG_CONTACT_FREE : (int)IG_CONTACT_CLAMPED;
        if (b->contact_guarded[c] && !m->contact_guarded[c]) {
            fmt(value, vlen, "no");
            fmt(ref, rlen, "default: guarded");
            return true;
        }
        return false;
    }
    return false;
}

ig_status ig_config_check_weakened(ig_target_settings *now, const ig_target_settings *before,
                                   const ig_config_override *ov, size_t n_ov, char *err, size_t err_len)
{
    bool used[IG_CONFIG_MAX_WEAKENED] = {false};
    now->n_weakened = 0u;
    for (uint16_t k = 0u; k < now->n_keys_set; k++) {
        const char *key = now->key_set[k];
        char value[64], ref[96];
        if (!weakens(key, now, before, value, sizeof value, ref, sizeof ref)) {
            continue;
        }
        size_t o = 0u;
        while ((o < n_ov) && (strcmp(ov[o].key, key) != 0)) {
            o++;
        }
        if (o == n_ov) {
            fmt(err, err_len,
                "%s:%u: %s: %s weakens the %s; allowed only with a line 'override.%s = REASON' "
                "(docs/configuration.md, Overrides)",
                now->file_name, now->key_line[k], key, value, ref, key);
            return IG_E_CONFIG;
        }
        if (now->n_weakened >= IG_CONFIG_MAX_WEAKENED) {
            fmt(err, err_len, "%s:%u: %s: more than %u weakened settings", now->file_name, now->key_line[k], key,
                IG_CONFIG_MAX_WEAKENED);
            return IG_E_CONFIG;
        }
        used[o] = true;
        ig_config_weakened *w = &now->weakened[now->n_weakened++];
        memcpy(w->key, key, sizeof w->key); /* both 48 bytes, NUL-terminated */
        w->key[sizeof w->key - 1u] = '\0';
        (void)snprintf(w->value, sizeof w->value, "%s", value);
        (void)snprintf(w->reference, sizeof w->reference, "%s", ref);
        (void)snprintf(w->reason, sizeof w->reason, "%s", ov[o].reason);
        w->line = now->key_line[k];
        w->override_line = ov[o].line;
    }
    for (size_t o = 0u; o < n_ov; o++) {
        if (!used[o]) {
            fmt(err, err_len,
                "%s:%u: override.%s: %s does not weaken a default here (not set, or not beyond the default / "
                "published tolerance): remove the override",
                now->file_name, ov[o].line, ov[o].key, ov[o].key);
            return IG_E_CONFIG;
        }
    }
    return IG_OK;
}

/* ---- CAN ids ------------------------------------------------------------ */

#define MAX_IDS 96u

typedef struct {
    uint32_t id;
    char what[64]; /* "the native STATUS", "joint 2's TPDO", ... */
    char key[48];  /* the key that sets it ("" for a fixed id) */
} id_use;

typedef struct {
    id_use u[MAX_IDS];
    size_t n;
} id_list;

static void add_id(id_list *l, uint32_t id, const char *key, const char *what_fmt, unsigned arg)
{
    if (l->n < MAX_IDS) {
        id_use *x = &l->u[l->n++];
        x->id = id;
        (void)snprintf(x->what, sizeof x->what, what_fmt, arg);
        (void)snprintf(x->key, sizeof x->key, "%s", key);
    }
}

/* The native profile's ids (firmware/protocol/ig_native.h). */
static void add_native_ids(id_list *l)
{
    add_id(l, IG_NATIVE_ID_STATUS, "", "the native STATUS%.0u", 0u);
    for (unsigned j = 0u; j < IG_NATIVE_MAX_JOINTS; j++) {
        add_id(l, IG_NATIVE_ID_VEL_CLAMPED_BASE + j, "", "the native VEL_CLAMPED of joint %u", j);
        add_id(l, IG_NATIVE_ID_JOINT_STATE_BASE + j, "", "the native JOINT_STATE of joint %u", j);
        add_id(l, IG_NATIVE_ID_VEL_REQUEST_BASE + j, "", "the native VEL_REQUEST of joint %u", j);
    }
    add_id(l, IG_NATIVE_ID_VEL_CLAMPED_FD, "", "the native VEL_CLAMPED_FD%.0u", 0u);
    add_id(l, IG_NATIVE_ID_JOINT_STATES_FD, "", "the native JOINT_STATES_FD%.0u", 0u);
    add_id(l, IG_NATIVE_ID_VEL_REQUEST_FD, "", "the native VEL_REQUEST_FD%.0u", 0u);
    for (unsigned p = 0u; p < IG_NATIVE_MAX_POINTS; p++) {
        add_id(l, IG_NATIVE_ID_DIAG_POINT_BASE + p, "", "the native DIAG_POINT of point %u", p);
    }
    add_id(l, IG_NATIVE_ID_DIAG_FORCES, "", "the native DIAG_FORCES%.0u", 0u);
    add_id(l, IG_NATIVE_ID_DIAG_FD, "", "the native DIAG_FD%.0u", 0u);
    add_id(l, IG_NATIVE_ID_CONFIG_REQUEST, "", "the native CONFIG_REQUEST%.0u", 0u);
    add_id(l, IG_NATIVE_ID_CONFIG_ACK, "", "the native CONFIG_ACK%.0u", 0u);
    add_id(l, IG_NATIVE_ID_CONFIG_REQUEST_FD, "", "the native CONFIG_REQUEST_FD%.0u", 0u);
    add_id(l, IG_NATIVE_ID_CONFIG_ACK_FD, "", "the native CONFIG_ACK_FD%.0u", 0u);
    add_id(l, IG_NATIVE_ID_FAULT_RESET, "", "the native FAULT_RESET%.0u", 0u);
    add_id(l, IG_NATIVE_ID_HEARTBEAT_BASE + 0u, "", "the monitor's native HEARTBEAT%.0u", 0u);
    add_id(l, IG_NATIVE_ID_HEARTBEAT_BASE + 1u, "", "the controller's native HEARTBEAT%.0u", 0u);
}

/* "FILE:LINE: KEY" of a use (the option name when from the command line). */
static void where(const ig_target_settings *s, const id_use *x, char *out, size_t len)
{
    const uint32_t line = ig_config_line_of(s, x->key);
    if (line > 0u) {
        (void)snprintf(out, len, "%s:%u: %s", s->file_name, line, x->key);
    } else if (strncmp(x->key, "--", 2) == 0) {
        (void)snprintf(out, len, "%s", x->key);
    } else if (s->file_name[0] != '\0') {
        (void)snprintf(out, len, "%s: %s (default)", s->file_name, x->key);
    } else {
        (void)snprintf(out, len, "%s (default)", x->key);
    }
}

/* Which of two uses to blame: the one set later in the file (or on the
 * command line), so the message points at the line that made the clash. */
static bool blame_second(const ig_target_settings *s, const id_use *a, const id_use *b)
{
    if (b->key[0] == '\0') {
        return false;
    }
    if (a->key[0] == '\0') {
        return true;
    }
    if (strncmp(b->key, "--", 2) == 0) {
        return true;
    }
    return ig_config_line_of(s, b->key) >= ig_config_line_of(s, a->key);
}

static ig_status check_node_ids(const ig_target_settings *s, char *err, size_t err_len)
{
    const ig_cia402_config *c = &s->app.cia402;
    const unsigned n = (c->n_joints <= IG_CIA402_MAX_JOINTS) ? c->n_joints : IG_CIA402_MAX_JOINTS;
    for (unsigned k = 1u; k < n; k++) {
        for (unsigned j = 0u; j < k; j++) {
            if (c->joint[j].node_id == c->joint[k].node_id) {
                char kk[48], kj[48];
                (void)snprintf(kk, sizeof kk, "cia402.joint%u.node_id", k);
                (void)snprintf(kj, sizeof kj, "cia402.joint%u.node_id", j);
                const bool later_k = ig_config_line_of(s, kk) >= ig_config_line_of(s, kj);
                const char *key = later_k ? kk : kj;
                const uint32_t line = ig_config_line_of(s, key);
                fmt(err, err_len, "%s:%u: %s: node id %u is already joint %u's (every CiA 402 node id once)",
                    s->file_name, line, key, (unsigned)c->joint[k].node_id, later_k ? j : k);
                return IG_E_CONFIG;
            }
        }
    }
    return IG_OK;
}

ig_status ig_config_check_ids(const ig_target_settings *s, int32_t extra_id, const char *extra_name, char *err,
                              size_t err_len)
{
    if (s == NULL) {
        fmt(err, err_len, "internal: NULL settings");
        return IG_E_ARG;
    }
    if (check_node_ids(s, err, err_len) != IG_OK) {
        return IG_E_CONFIG;
    }
    static id_list l;
    l.n = 0u;
    add_native_ids(&l);
    const ig_cia402_config *c = &s->app.cia402;
    const unsigned n = (c->n_joints <= IG_CIA402_MAX_JOINTS) ? c->n_joints : IG_CIA402_MAX_JOINTS;
    add_id(&l, c->sync_id, "cia402.sync_id", "the CiA 402 SYNC%.0u", 0u);
    for (unsigned j = 0u; j < n; j++) {
        char key[48];
        (void)snprintf(key, sizeof key, "cia402.joint%u.tpdo_id", j);
        add_id(&l, c->joint[j].tpdo_id, key, "joint %u's CiA 402 TPDO", j);
        (void)snprintf(key, sizeof key, "cia402.joint%u.rpdo_id", j);
        add_id(&l, c->joint[j].rpdo_id, key, "joint %u's CiA 402 RPDO", j);
        (void)snprintf(key, sizeof key, "cia402.joint%u.node_id", j);
        add_id(&l, 0x700u + c->joint[j].node_id, key, "joint %u's drive heartbeat (0x700 + node id, CiA 301)", j);
        if (c->joint[j].status_tpdo_id != 0u) {
            (void)snprintf(key, sizeof key, "cia402.joint%u.status_tpdo_id", j);
            add_id(&l, c->joint[j].status_tpdo_id, key, "joint %u's CiA 402 statusword TPDO", j);
        }
        if (c->joint[j].control_rpdo_id != 0u) {
            (void)snprintf(key, sizeof key, "cia402.joint%u.control_rpdo_id", j);
            add_id(&l, c->joint[j].control_rpdo_id, key, "joint %u's CiA 402 controlword RPDO", j);
        }
    }
    if (s->stop_kind == IG_LINUX_STOP_CAN) {
        add_id(&l, s->stop_can_id, "stop_output", "the CAN stop output%.0u", 0u);
    }
    if (extra_id >= 0) {
        /* the command-line cycle-start id may be the CiA 402 SYNC itself */
        if ((uint32_t)extra_id != c->sync_id) {
            add_id(&l, (uint32_t)extra_id, (extra_name != NULL) ? extra_name : "--sync-id", "the cycle start%.0u", 0u);
        }
    }
    for (size_t k = 1u; k < l.n; k++) {
        for (size_t j = 0u; j < k; j++) {
            if (l.u[j].id != l.u[k].id) {
                continue;
            }
            const bool second = blame_second(s, &l.u[j], &l.u[k]);
            const id_use *bad = second ? &l.u[k] : &l.u[j];
            const id_use *other = second ? &l.u[j] : &l.u[k];
            char at[IG_CONFIG_PATH_MAX + 80u];
            where(s, bad, at, sizeof at);
            fmt(err, err_len,
                "%s: CAN id 0x%03X (%s) is already %s (every CAN id once across profiles and directions, "
                "docs/configuration.md)",
                at, (unsigned)bad->id, bad->what, other->what);
            return IG_E_CONFIG;
        }
    }
    return IG_OK;
}
