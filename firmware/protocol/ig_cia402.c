/* ig_cia402: CiA 402 PDO codecs and the velocity/position cross-check. */
#include "firmware/protocol/ig_cia402.h"

#include <stddef.h>

#include "models/core/ig_math.h"

#define NODE_ID_MAX 127u
#define Q_ABS_MAX_RAD 1.0e6 /* beyond this the scaling is wrong, not the drive */
#define INT32_MAX_D 2147483647.0

static uint32_t get_u32le(const uint8_t *d)
{
    return (uint32_t)d[0] | ((uint32_t)d[1] << 8u) | ((uint32_t)d[2] << 16u) | ((uint32_t)d[3] << 24u);
}

static int32_t s32_of_u32(uint32_t u)
{
    if ((u & 0x80000000u) != 0u) {
        const uint32_t mag = ~u; /* <= INT32_MAX: two's complement without implementation-defined casts */
        const int32_t m = (int32_t)mag;
        return -m - 1;
    }
    return (int32_t)u;
}

static void put_s32le(uint8_t *d, int32_t v)
{
    const uint32_t u = (uint32_t)v;
    d[0] = (uint8_t)(u & 0xFFu);
    d[1] = (uint8_t)((u >> 8u) & 0xFFu);
    d[2] = (uint8_t)((u >> 16u) & 0xFFu);
    d[3] = (uint8_t)((u >> 24u) & 0xFFu);
}

static void frame_clear(ig_can_frame *f, uint32_t id, uint8_t len)
{
    f->id = id;
    f->len = len;
    f->flags = 0u;
    f->reserved = 0u;
    f->rx_time_us = 0u;
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; ++i) {
        f->data[i] = 0u;
    }
}

static bool plain_classic(const ig_can_frame *f)
{
    return (f->flags & (uint8_t)(IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR | IG_CAN_FLAG_ERR | IG_CAN_FLAG_FD)) == 0u;
}

ig_status ig_cia402_config_default(ig_cia402_config *cfg, uint8_t n_joints, uint8_t first_node,
                                   double counts_per_rad, double vel_units_per_rad_s)
{
    if ((cfg == NULL) || (n_joints < 1u) || (n_joints > IG_CIA402_MAX_JOINTS) || (first_node < 1u) ||
        (((uint32_t)first_node + (uint32_t)n_joints - 1u) > NODE_ID_MAX)) {
        return IG_E_ARG;
    }
    cfg->n_joints = n_joints;
    cfg->sync_id = (uint16_t)IG_CIA402_SYNC_ID_DEFAULT;
    for (uint32_t j = 0u; j < IG_CIA402_MAX_JOINTS; ++j) {
        ig_cia402_joint_config *jc = &cfg->joint[j];
        const uint32_t node = (j < (uint32_t)n_joints) ? ((uint32_t)first_node + j) : 0u;
        jc->node_id = (uint8_t)node;
        jc->tpdo_id = (node == 0u) ? 0u : (uint16_t)(IG_CIA402_TPDO2_BASE + node);
        jc->rpdo_id = (node == 0u) ? 0u : (uint16_t)(IG_CIA402_RPDO2_BASE + node);
        jc->counts_per_rad = counts_per_rad;
        jc->vel_units_per_rad_s = vel_units_per_rad_s;
        jc->vel_abs_max_rad_s = 50.0f;
        jc->status_tpdo_id = 0u;
        jc->control_rpdo_id = 0u;
    }
    cfg->heartbeat_consumer_ms = 0u;
    cfg->heartbeat_producer_ms = 0u;
    return IG_OK;
}

static bool scale_ok(double s)
{
    return ig_isfinite_d(s) && (s != 0.0) && (ig_fabs_d(s) < 1.0e12) && (ig_fabs_d(s) > 1.0e-12);
}

/* Every COB-ID a configuration uses, in one list (0 = unused slot). */
#define IDS_PER_JOINT 5u
static uint32_t collect_ids(const ig_cia402_config *cfg, uint16_t *ids)
{
    uint32_t k = 0u;
    ids[k] = cfg->sync_id;
    k++;
    for (uint32_t j = 0u; j < (uint32_t)cfg->n_joints; ++j) {
        const ig_cia402_joint_config *a = &cfg->joint[j];
        ids[k] = a->tpdo_id;
        ids[k + 1u] = a->rpdo_id;
        ids[k + 2u] = a->status_tpdo_id;
        ids[k + 3u] = a->control_rpdo_id;
        ids[k + 4u] = (uint16_t)(IG_CIA402_HEARTBEAT_BASE + (uint32_t)a->node_id);
        k += IDS_PER_JOINT;
    }
    return k;
}

static bool joint_ok(const ig_cia402_joint_config *a)
{
    return (a->node_id >= 1u) && (a->node_id <= NODE_ID_MAX) && (a->tpdo_id != 0u) && (a->rpdo_id != 0u) &&
           (a->tpdo_id <= IG_CAN_SFF_MASK) && (a->rpdo_id <= IG_CAN_SFF_MASK) &&
           (a->status_tpdo_id <= IG_CAN_SFF_MASK) && (a->control_rpdo_id <= IG_CAN_SFF_MASK) &&
           scale_ok(a->counts_per_rad) && scale_ok(a->vel_units_per_rad_s) && ig_isfinite_f(a->vel_abs_max_rad_s) &&
           (a->vel_abs_max_rad_s > 0.0f);
}

ig_status ig_cia402_config_check(const ig_cia402_config *cfg)
{
    if (cfg == NULL) {
        return IG_E_ARG;
    }
    if ((cfg->n_joints < 1u) || (cfg->n_joints > IG_CIA402_MAX_JOINTS) || (cfg->sync_id == 0u) ||
        (cfg->sync_id > IG_CAN_SFF_MASK) ||
        ((cfg->heartbeat_consumer_ms != 0u) && (cfg->heartbeat_consumer_ms <= cfg->heartbeat_producer_ms))) {
        return IG_E_CONFIG;
    }
    const uint32_t n = (uint32_t)cfg->n_joints;
    for (uint32_t j = 0u; j < n; ++j) {
        if (!joint_ok(&cfg->joint[j])) {
            return IG_E_CONFIG;
        }
        for (uint32_t k = j + 1u; k < n; ++k) {
            if (cfg->joint[j].node_id == cfg->joint[k].node_id) {
                return IG_E_CONFIG;
            }
        }
    }
    uint16_t ids[1u + (IDS_PER_JOINT * IG_CIA402_MAX_JOINTS)];
    const uint32_t m = collect_ids(cfg, ids);
    for (uint32_t a = 0u; a < m; ++a) {
        for (uint32_t b = a + 1u; (ids[a] != 0u) && (b < m); ++b) {
            if (ids[a] == ids[b]) {
                return IG_E_CONFIG;
            }
        }
    }
    return IG_OK;
}

void ig_cia402_config_supervise(ig_cia402_config *cfg)
{
    if (cfg == NULL) {
        return;
    }
    const uint32_t n = (cfg->n_joints > IG_CIA402_MAX_JOINTS) ? IG_CIA402_MAX_JOINTS : (uint32_t)cfg->n_joints;
    for (uint32_t j = 0u; j < n; ++j) {
        ig_cia402_joint_config *jc = &cfg->joint[j];
        if ((jc->node_id >= 1u) && (jc->node_id <= NODE_ID_MAX)) {
            jc->status_tpdo_id = (uint16_t)(IG_CIA402_TPDO1_BASE + (uint32_t)jc->node_id);
            jc->control_rpdo_id = (uint16_t)(IG_CIA402_RPDO1_BASE + (uint32_t)jc->node_id);
        }
    }
    cfg->heartbeat_producer_ms = IG_CIA402_HEARTBEAT_PRODUCER_MS_DEFAULT;
    cfg->heartbeat_consumer_ms = IG_CIA402_HEARTBEAT_CONSUMER_MS_DEFAULT;
}

ig_status ig_cia402_encode_sync(const ig_cia402_config *cfg, uint8_t counter, ig_can_frame *f)
{
    if ((cfg == NULL) || (f == NULL) || (counter > IG_CIA402_SYNC_COUNTER_MAX)) {
        return IG_E_ARG;
    }
    frame_clear(f, (uint32_t)cfg->sync_id, (uint8_t)((counter == 0u) ? 0u : 1u));
    f->data[0] = counter;
    return IG_OK;
}

bool ig_cia402_is_sync(const ig_cia402_config *cfg, const ig_can_frame *f)
{
    return (cfg != NULL) && (f != NULL) && plain_classic(f) && (f->id == (uint32_t)cfg->sync_id) && (f->len <= 1u);
}

ig_status ig_cia402_decode_tpdo(const ig_cia402_config *cfg, const ig_can_frame *f, ig_cia402_joint_sample *out)
{
    if ((cfg == NULL) || (f == NULL) || (out == NULL)) {
        return IG_E_ARG;
    }
    if (!plain_classic(f)) {
        return IG_E_UNSUPPORTED;
    }
    const uint32_t n = (cfg->n_joints > IG_CIA402_MAX_JOINTS) ? IG_CIA402_MAX_JOINTS : (uint32_t)cfg->n_joints;
    for (uint32_t j = 0u; j < n; ++j) {
        const ig_cia402_joint_config *jc = &cfg->joint[j];
        if (f->id != (uint32_t)jc->tpdo_id) {
            continue;
        }
        if (f->len != IG_CIA402_TPDO_LEN) {
            return IG_E_FORMAT;
        }
        ig_cia402_joint_sample s;
        s.joint = (uint8_t)j;
        s.position_counts = s32_of_u32(get_u32le(&f->data[0]));
        s.velocity_units = s32_of_u32(get_u32le(&f->data[4]));
        const double q = (double)s.position_counts / jc->counts_per_rad;
        const double dq = (double)s.velocity_units / jc->vel_units_per_rad_s;
        if (!ig_isfinite_d(q) || !ig_isfinite_d(dq) || (ig_fabs_d(q) > Q_ABS_MAX_RAD) ||
            (ig_fabs_d(dq) > (double)jc->vel_abs_max_rad_s)) {
            return IG_E_RANGE;
        }
        s.q_rad = (float)q;
        s.dq_rad_s = (float)dq;
        s.rx_time_us = f->rx_time_us;
        *out = s;
        return IG_OK;
    }
    return IG_E_UNSUPPORTED;
}

/* Strictly toward zero: drive units are finer than float's precision at
 * typical scalings, so there is no float round trip to protect. */
static double trunc_toward_zero(double v)
{
    const double t = (double)(int64_t)ig_fabs_d(v); /* |v| < 2^31 checked by the caller */
    return (v < 0.0) ? -t : t;
}

ig_status ig_cia402_encode_target_velocity(const ig_cia402_config *cfg, uint8_t joint, float dq_rad_s,
                                           ig_can_frame *f)
{
    if ((cfg == NULL) || (f == NULL) || (joint >= cfg->n_joints) || (joint >= IG_CIA402_MAX_JOINTS)) {
        return IG_E_ARG;
    }
    if (!ig_isfinite_f(dq_rad_s)) {
        return IG_E_NONFINITE;
    }
    const ig_cia402_joint_config *jc = &cfg->joint[joint];
    if (ig_fabs_f(dq_rad_s) > jc->vel_abs_max_rad_s) {
        return IG_E_RANGE;
    }
    const double u = (double)dq_rad_s * jc->vel_units_per_rad_s;
    if (!ig_isfinite_d(u) || (ig_fabs_d(u) > INT32_MAX_D)) {
        return IG_E_RANGE;
    }
    const double t = trunc_toward_zero(u);
    if (ig_fabs_d(t) > INT32_MAX_D) {
        return IG_E_RANGE;
    }
    frame_clear(f, (uint32_t)jc->rpdo_id, (uint8_t)IG_CIA402_RPDO_LEN);
    put_s32le(f->data, (int32_t)t);
    return IG_OK;
}

ig_status ig_cia402_decode_target_velocity(const ig_cia402_config *cfg, const ig_can_frame *f, uint8_t *joint,
                                           float *dq_rad_s)
{
    if ((cfg == NULL) || (f == NULL) || (joint == NULL) || (dq_rad_s == NULL)) {
        return IG_E_ARG;
    }
    if (!plain_classic(f)) {
        return IG_E_UNSUPPORTED;
    }
    const uint32_t n = (cfg->n_joints > IG_CIA402_MAX_JOINTS) ? IG_CIA402_MAX_JOINTS : (uint32_t)cfg->n_joints;
    for (uint32_t j = 0u; j < n; ++j) {
        if (f->id != (uint32_t)cfg->joint[j].rpdo_id) {
            continue;
        }
        if (f->len != IG_CIA402_RPDO_LEN) {
            return IG_E_FORMAT;
        }
        const int32_t u = s32_of_u32(get_u32le(f->data));
        *joint = (uint8_t)j;
        *dq_rad_s = (float)((double)u / cfg->joint[j].vel_units_per_rad_s);
        return IG_OK;
    }
    return IG_E_UNSUPPORTED;
}

ig_status ig_cia402_encode_tpdo(const ig_cia402_config *cfg, uint8_t joint, int32_t position_counts,
                                int32_t velocity_units, ig_can_frame *f)
{
    if ((cfg == NULL) || (f == NULL) || (joint >= cfg->n_joints) || (joint >= IG_CIA402_MAX_JOINTS)) {
        return IG_E_ARG;
    }
    frame_clear(f, (uint32_t)cfg->joint[joint].tpdo_id, (uint8_t)IG_CIA402_TPDO_LEN);
    put_s32le(&f->data[0], position_counts);
    put_s32le(&f->data[4], velocity_units);
    return IG_OK;
}

static ig_status to_s32_nearest(double v, int32_t *out)
{
    if (!ig_isfinite_d(v)) {
        return IG_E_NONFINITE;
    }
    if ((v > INT32_MAX_D) || (v < -INT32_MAX_D)) {
        return IG_E_RANGE;
    }
    const double a = ig_fabs_d(v) + 0.5;
    const double t = (double)(int64_t)a;
    if (t > INT32_MAX_D) {
        return IG_E_RANGE;
    }
    *out = (v < 0.0) ? -(int32_t)t : (int32_t)t;
    return IG_OK;
}

ig_status ig_cia402_to_counts(const ig_cia402_joint_config *j, double q_rad, double dq_rad_s, int32_t *position_counts,
                              int32_t *velocity_units)
{
    if ((j == NULL) || (position_counts == NULL) || (velocity_units == NULL)) {
        return IG_E_ARG;
    }
    int32_t p;
    int32_t v;
    ig_status st = to_s32_nearest(q_rad * j->counts_per_rad, &p);
    if (st == IG_OK) {
        st = to_s32_nearest(dq_rad_s * j->vel_units_per_rad_s, &v);
    }
    if (st != IG_OK) {
        return st;
    }
    *position_counts = p;
    *velocity_units = v;
    return IG_OK;
}

void ig_cia402_xcheck_init(ig_cia402_xcheck_state *st)
{
    if (st != NULL) {
        st->have_prev = false;
        st->prev_counts = 0;
        st->prev_dq_rad_s = 0.0f;
        st->prev_time_us = 0u;
    }
}

ig_status ig_cia402_xcheck_update(ig_cia402_xcheck_state *st, const ig_cia402_joint_config *j,
                                  const ig_cia402_xcheck_limits *lim, const ig_cia402_joint_sample *sample,
                                  float *residual_rad_s)
{
    if ((st == NULL) || (j == NULL) || (lim == NULL) || (sample == NULL) || !scale_ok(j->counts_per_rad) ||
        !ig_isfinite_f(lim->tol_abs_rad_s) || !ig_isfinite_f(lim->tol_rel) || (lim->tol_abs_rad_s < 0.0f) ||
        (lim->tol_rel < 0.0f) || (lim->dt_min_us == 0u) || (lim->dt_max_us < lim->dt_min_us) ||
        !ig_isfinite_f(sample->dq_rad_s)) {
        return IG_E_ARG;
    }
    const bool had_prev = st->have_prev;
    const int32_t prev_counts = st->prev_counts;
    const float prev_dq = st->prev_dq_rad_s;
    const uint64_t prev_t = st->prev_time_us;
    st->have_prev = true;
    st->prev_counts = sample->position_counts;
    st->prev_dq_rad_s = sample->dq_rad_s;
    st->prev_time_us = sample->rx_time_us;
    if (residual_rad_s != NULL) {
        *residual_rad_s = 0.0f;
    }
    if (!had_prev) {
        return IG_E_EMPTY;
    }
    if ((sample->rx_time_us < prev_t) || ((sample->rx_time_us - prev_t) < (uint64_t)lim->dt_min_us) ||
        ((sample->rx_time_us - prev_t) > (uint64_t)lim->dt_max_us)) {
        return IG_E_TIMEOUT;
    }
    const uint64_t dt_us = sample->rx_time_us - prev_t;
    const double dt_s = (double)dt_us * 1e-6;
    /* wrapping difference: a multi-turn counter overflow between samples is harmless */
    const int32_t dcounts = s32_of_u32((uint32_t)sample->position_counts - (uint32_t)prev_counts);
    const double dq_pos = ((double)dcounts / j->counts_per_rad) / dt_s;
    const double mean = 0.5 * ((double)prev_dq + (double)sample->dq_rad_s);
    const double resid = ig_fabs_d(dq_pos - mean);
    const double vmax = ig_fmax_d(ig_fabs_d((double)prev_dq), ig_fabs_d((double)sample->dq_rad_s));
    const double allowed = (double)lim->tol_abs_rad_s + ((double)lim->tol_rel * vmax);
    if (resid > allowed) {
        if (residual_rad_s != NULL) {
            *residual_rad_s = (float)resid;
        }
        return IG_E_RANGE;
    }
    return IG_OK;
}

ig_status ig_cia402_decode_heartbeat(const ig_can_frame *f, uint8_t *node, uint8_t *state)
{
    if ((f == NULL) || (node == NULL) || (state == NULL)) {
        return IG_E_ARG;
    }
    if (!plain_classic(f) || (f->id <= IG_CIA402_HEARTBEAT_BASE) || (f->id > (IG_CIA402_HEARTBEAT_BASE + NODE_ID_MAX))) {
        return IG_E_UNSUPPORTED;
    }
    if (f->len != 1u) {
        return IG_E_FORMAT;
    }
    *node = (uint8_t)(f->id - IG_CIA402_HEARTBEAT_BASE);
    *state = (uint8_t)(f->data[0] & 0x7Fu);
    return IG_OK;
}

ig_status ig_cia402_encode_heartbeat(uint8_t node, uint8_t state, ig_can_frame *f)
{
    if ((f == NULL) || (node < 1u) || (node > NODE_ID_MAX)) {
        return IG_E_ARG;
    }
    frame_clear(f, IG_CIA402_HEARTBEAT_BASE + (uint32_t)node, 1u);
    f->data[0] = (uint8_t)(state & 0x7Fu);
    return IG_OK;
}

ig_status ig_cia402_decode_statusword(const ig_cia402_config *cfg, const ig_can_frame *f, uint8_t *joint,
                                      uint16_t *statusword)
{
    if ((cfg == NULL) || (f == NULL) || (joint == NULL) || (statusword == NULL)) {
        return IG_E_ARG;
    }
    if (!plain_classic(f)) {
        return IG_E_UNSUPPORTED;
    }
    const uint32_t n = (cfg->n_joints > IG_CIA402_MAX_JOINTS) ? IG_CIA402_MAX_JOINTS : (uint32_t)cfg->n_joints;
    for (uint32_t j = 0u; j < n; ++j) {
        if ((cfg->joint[j].status_tpdo_id == 0u) || (f->id != (uint32_t)cfg->joint[j].status_tpdo_id)) {
            continue;
        }
        if (f->len < 2u) {
            return IG_E_FORMAT;
        }
        *joint = (uint8_t)j;
        *statusword = (uint16_t)((uint32_t)f->data[0] | ((uint32_t)f->data[1] << 8u));
        return IG_OK;
    }
    return IG_E_UNSUPPORTED;
}

ig_status ig_cia402_encode_statusword(const ig_cia402_config *cfg, uint8_t joint, uint16_t statusword,
                                      ig_can_frame *f)
{
    if ((cfg == NULL) || (f == NULL) || (joint >= cfg->n_joints) || (joint >= IG_CIA402_MAX_JOINTS) ||
        (cfg->joint[joint].status_tpdo_id == 0u)) {
        return IG_E_ARG;
    }
    frame_clear(f, (uint32_t)cfg->joint[joint].status_tpdo_id, 2u);
    f->data[0] = (uint8_t)(statusword & 0xFFu);
    f->data[1] = (uint8_t)((statusword >> 8u) & 0xFFu);
    return IG_OK;
}

ig_status ig_cia402_encode_controlword(const ig_cia402_config *cfg, uint8_t joint, uint16_t controlword,
                                       ig_can_frame *f)
{
    if ((cfg == NULL) || (f == NULL) || (joint >= cfg->n_joints) || (joint >= IG_CIA402_MAX_JOINTS) ||
        (cfg->joint[joint].control_rpdo_id == 0u)) {
        return IG_E_ARG;
    }
    frame_clear(f, (uint32_t)cfg->joint[joint].control_rpdo_id, 2u);
    f->data[0] = (uint8_t)(controlword & 0xFFu);
    f->data[1] = (uint8_t)((controlword >> 8u) & 0xFFu);
    return IG_OK;
}
