/* ig_native: codecs of the native profile. Layouts and rules: ig_native.h.
 * Every encoder builds the payload in a zeroed local buffer and copies it
 * out only when every field was accepted; every decoder checks the whole
 * frame into a local message and copies it out only at the end, so nothing
 * is ever half-written. */
#include "firmware/protocol/ig_native.h"

#include "models/core/ig_math.h"

/* ---- the frame table: one row per native CAN ID (row = slot) ------------ */
typedef struct {
    uint16_t id;
    uint8_t kind; /* ig_native_msg_kind */
    uint8_t index;
    uint8_t len;
    bool fd_only;
} native_row;

static const native_row k_rows[] = {
    {0x100u, (uint8_t)IG_NATIVE_MSG_STATUS, 0u, 8u, false},
    {0x108u, (uint8_t)IG_NATIVE_MSG_VEL_CLAMPED, 0u, 8u, false},
    {0x109u, (uint8_t)IG_NATIVE_MSG_VEL_CLAMPED, 1u, 8u, false},
    {0x10Au, (uint8_t)IG_NATIVE_MSG_VEL_CLAMPED, 2u, 8u, false},
    {0x10Fu, (uint8_t)IG_NATIVE_MSG_VEL_CLAMPED_FD, 0u, 20u, true},
    {0x110u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 0u, 8u, false},
    {0x111u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 1u, 8u, false},
    {0x112u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 2u, 8u, false},
    {0x113u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 3u, 8u, false},
    {0x114u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 4u, 8u, false},
    {0x115u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 5u, 8u, false},
    {0x116u, (uint8_t)IG_NATIVE_MSG_JOINT_STATE, 6u, 8u, false},
    {0x11Fu, (uint8_t)IG_NATIVE_MSG_JOINT_STATES_FD, 0u, 48u, true},
    {0x120u, (uint8_t)IG_NATIVE_MSG_VEL_REQUEST, 0u, 8u, false},
    {0x121u, (uint8_t)IG_NATIVE_MSG_VEL_REQUEST, 1u, 8u, false},
    {0x122u, (uint8_t)IG_NATIVE_MSG_VEL_REQUEST, 2u, 8u, false},
    {0x12Fu, (uint8_t)IG_NATIVE_MSG_VEL_REQUEST_FD, 0u, 20u, true},
    {0x140u, (uint8_t)IG_NATIVE_MSG_DIAG_POINT, 0u, 8u, false},
    {0x141u, (uint8_t)IG_NATIVE_MSG_DIAG_POINT, 1u, 8u, false},
    {0x142u, (uint8_t)IG_NATIVE_MSG_DIAG_POINT, 2u, 8u, false},
    {0x143u, (uint8_t)IG_NATIVE_MSG_DIAG_POINT, 3u, 8u, false},
    {0x148u, (uint8_t)IG_NATIVE_MSG_DIAG_FORCES, 0u, 8u, false},
    {0x14Fu, (uint8_t)IG_NATIVE_MSG_DIAG_FD, 0u, 48u, true},
    {0x150u, (uint8_t)IG_NATIVE_MSG_CONFIG_REQUEST, 0u, 8u, false},
    {0x151u, (uint8_t)IG_NATIVE_MSG_CONFIG_ACK, 0u, 8u, false},
    {0x158u, (uint8_t)IG_NATIVE_MSG_CONFIG_REQUEST_FD, 0u, 24u, true},
    {0x159u, (uint8_t)IG_NATIVE_MSG_CONFIG_ACK_FD, 0u, 24u, true},
    {0x160u, (uint8_t)IG_NATIVE_MSG_FAULT_RESET, 0u, 8u, false},
    {0x170u, (uint8_t)IG_NATIVE_MSG_HEARTBEAT, 0u, 8u, false},
    {0x171u, (uint8_t)IG_NATIVE_MSG_HEARTBEAT, 1u, 8u, false},
};
#define ROW_COUNT (sizeof(k_rows) / sizeof(k_rows[0]))

static int row_of_id(uint32_t id)
{
    for (uint32_t i = 0u; i < (uint32_t)ROW_COUNT; ++i) {
        if ((uint32_t)k_rows[i].id == id) {
            return (int)i;
        }
    }
    return -1;
}

static int row_of_kind(ig_native_msg_kind kind, uint8_t index)
{
    for (uint32_t i = 0u; i < (uint32_t)ROW_COUNT; ++i) {
        if ((k_rows[i].kind == (uint8_t)kind) && (k_rows[i].index == index)) {
            return (int)i;
        }
    }
    return -1;
}

int ig_native_slot_of_id(uint32_t can_id)
{
    return row_of_id(can_id);
}

uint32_t ig_native_id_of(ig_native_msg_kind kind, uint8_t index)
{
    const int r = row_of_kind(kind, index);
    return (r < 0) ? 0u : (uint32_t)k_rows[r].id;
}

ig_status ig_native_e2e_config(uint32_t can_id, uint8_t max_delta_counter, ig_e2e_config *cfg)
{
    if ((cfg == NULL) || (row_of_id(can_id) < 0)) {
        return IG_E_ARG;
    }
    cfg->data_id = (uint16_t)(IG_NATIVE_DATA_ID_BASE + can_id);
    cfg->mode = IG_E2E_ID_BOTH;
    cfg->max_delta_counter = max_delta_counter;
    return IG_OK;
}

ig_native_msg_kind ig_native_identify(const ig_can_frame *f, uint8_t *index)
{
    if (f == NULL) {
        return IG_NATIVE_MSG_NONE;
    }
    if ((f->flags & (uint8_t)(IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR | IG_CAN_FLAG_ERR)) != 0u) {
        return IG_NATIVE_MSG_NONE;
    }
    const int r = row_of_id(f->id);
    if (r < 0) {
        return IG_NATIVE_MSG_NONE;
    }
    if (index != NULL) {
        *index = k_rows[r].index;
    }
    return (ig_native_msg_kind)k_rows[r].kind;
}

const char *ig_native_kind_name(ig_native_msg_kind kind)
{
    static const char *const names[] = {
        "none",          "status",         "vel_clamped",         "vel_clamped_fd", "joint_state",
        "joint_states_fd", "vel_request",  "vel_request_fd",      "diag_point",     "diag_forces",
        "diag_fd",       "config_request", "config_ack",          "config_request_fd", "config_ack_fd",
        "fault_reset",   "heartbeat",
    };
    const uint32_t k = (uint32_t)kind;
    if (k >= (uint32_t)(sizeof(names) / sizeof(names[0]))) {
        return "unknown";
    }
    return names[k];
}

void ig_native_tx_init(ig_native_tx *tx)
{
    if (tx == NULL) {
        return;
    }
    for (uint32_t i = 0u; i < IG_NATIVE_SLOT_COUNT; ++i) {
        tx->counter[i] = 0u;
    }
}

ig_status ig_native_rx_init(ig_native_rx *rx, uint8_t max_delta_counter)
{
    if ((rx == NULL) || (max_delta_counter < 1u) || (max_delta_counter > IG_E2E_COUNTER_MAX)) {
        return IG_E_ARG;
    }
    rx->max_delta_counter = max_delta_counter;
    rx->last_e2e = IG_E2E_NONEWDATA;
    for (uint32_t i = 0u; i < IG_NATIVE_SLOT_COUNT; ++i) {
        ig_e2e_config c;
        c.data_id = 0u;
        c.mode = IG_E2E_ID_BOTH;
        c.max_delta_counter = max_delta_counter;
        ig_e2e_rx_init(&rx->e2e[i], &c);
        rx->seen_this_cycle[i] = false;
    }
    return IG_OK;
}

void ig_native_rx_cycle_end(ig_native_rx *rx)
{
    if (rx == NULL) {
        return;
    }
    for (uint32_t i = 0u; i < IG_NATIVE_SLOT_COUNT; ++i) {
        if (!rx->seen_this_cycle[i]) {
            (void)ig_e2e_rx_no_new_data(&rx->e2e[i]);
        }
        rx->seen_this_cycle[i] = false;
    }
}

/* ---- bit fields (Intel order: bit k of a field at absolute bit start+k,
 * absolute bit a = byte a/8, bit a%8) ------------------------------------ */
static void put_bits(uint8_t *d, uint32_t start, uint32_t n, uint32_t raw)
{
    for (uint32_t k = 0u; k < n; ++k) {
        const uint32_t a = start + k;
        const uint8_t m = (uint8_t)(1u << (a % 8u));
        if (((raw >> k) & 1u) != 0u) {
            d[a / 8u] = (uint8_t)(d[a / 8u] | m);
        } else {
            d[a / 8u] = (uint8_t)(d[a / 8u] & (uint8_t)~m);
        }
    }
}

static uint32_t get_bits(const uint8_t *d, uint32_t start, uint32_t n)
{
    uint32_t v = 0u;
    for (uint32_t k = 0u; k < n; ++k) {
        const uint32_t a = start + k;
        if (((uint32_t)d[a / 8u] & (1u << (a % 8u))) != 0u) {
            v |= (1u << k);
        }
    }
    return v;
}

/* n <= 24: two's complement field to int32. */
static int32_t get_sbits(const uint8_t *d, uint32_t start, uint32_t n)
{
    const uint32_t u = get_bits(d, start, n);
    if ((u & (1u << (n - 1u))) != 0u) {
        const uint32_t span = 1u << n;
        return (int32_t)u - (int32_t)span;
    }
    return (int32_t)u;
}

static void put_sbits(uint8_t *d, uint32_t start, uint32_t n, int32_t v)
{
    const uint32_t mask = (uint32_t)((1ULL << n) - 1ULL); /* n <= 24 */
    put_bits(d, start, n, (uint32_t)v & mask);
}

/* Zero check of bytes [from, to). */
static bool bytes_zero(const uint8_t *d, uint32_t from, uint32_t to)
{
    for (uint32_t i = from; i < to; ++i) {
        if (d[i] != 0u) {
            return false;
        }
    }
    return true;
}

/* ---- quantisation ---------------------------------------------------------
 * v is the value in raw steps (physical / factor), computed in double
 * because float cannot hold 24-bit fields at 1e-4 steps exactly. A value
 * within 2 float ulps (relative 2^-22) of a step counts as on the step: the
 * input came through float, and without this a decoded value re-encoded
 * with "round up" would move one step. */
#define QUANT_REL_TOL 2.384185791015625e-7 /* 2^-22 */

static double floor_d(double v)
{
    /* |v| < 2^31 guaranteed by the callers' range pre-checks */
    const double t = (double)(int64_t)v;
    return (t > v) ? (t - 1.0) : t;
}

static int32_t quant_nearest(double v)
{
    return (int32_t)floor_d(v + 0.5);
}

static int32_t quant_up(double v) /* v >= 0 */
{
    const double r = floor_d(v);
    const double tol = (v * QUANT_REL_TOL) + 1e-9;
    return ((v - r) > tol) ? ((int32_t)r + 1) : (int32_t)r;
}

static int32_t quant_down(double v) /* v >= 0 */
{
    const double r = floor_d(v);
    const double tol = (v * QUANT_REL_TOL) + 1e-9;
    return (((r + 1.0) - v) <= tol) ? ((int32_t)r + 1) : (int32_t)r;
}

typedef enum { RND_NEAREST, RND_AWAY, RND_TOWARD, RND_UP, RND_DOWN } rounding;

/* Physical x -> raw step in [-raw_max, raw_max] (or [0, raw_max] for the
 * unsigned UP/DOWN fields). saturate: clamp instead of refusing (used by
 * diagnostics only, and only toward raw_max). */
static ig_status quantise(float x, double steps_per_unit, rounding rnd, int32_t raw_min, int32_t raw_max,
                          bool saturate, int32_t *raw)
{
    if (!ig_isfinite_f(x)) {
        return IG_E_NONFINITE;
    }
    const double v = (double)x * steps_per_unit;
    /* Pre-check against overflow of the conversions below. */
    const double lim = 2.0 * ((double)raw_max + 1.0);
    if ((v > lim) || (v < -lim)) {
        if (saturate && (v > 0.0)) {
            *raw = raw_max;
            return IG_OK;
        }
        return IG_E_RANGE;
    }
    int32_t r;
    switch (rnd) {
    case RND_AWAY:
        r = (v >= 0.0) ? quant_up(v) : -quant_up(-v);
        break;
    case RND_TOWARD:
        r = (v >= 0.0) ? quant_down(v) : -quant_down(-v);
        break;
    case RND_UP:
        r = (v >= 0.0) ? quant_up(v) : -quant_down(-v);
        break;
    case RND_DOWN:
        r = (v >= 0.0) ? quant_down(v) : -quant_up(-v);
        break;
    case RND_NEAREST:
    default:
        r = quant_nearest(v);
        break;
    }
    if (r > raw_max) {
        if (saturate) {
            *raw = raw_max;
            return IG_OK;
        }
        return IG_E_RANGE;
    }
    if (r < raw_min) {
        return IG_E_RANGE;
    }
    *raw = r;
    return IG_OK;
}

/* Scalings (steps per unit) and raw limits; see ig_native.h. */
#define POS_STEPS 1e4
#define POS_RAW_MAX 1000000
#define JVEL_STEPS 1e4
#define JVEL_RAW_MAX 500000
#define CMD_STEPS 1e3
#define CMD_RAW_MAX 30000
#define ALPHA_STEPS 1e4
#define ALPHA_RAW_MAX 10000
#define MASS_STEPS 1e2
#define SPEED_STEPS 1e4
#define U16_MAX 65535
#define FORCE_CL_STEPS 0.5
#define FORCE_CL_RAW_MAX 4095
#define FORCE_FD_STEPS 10.0
#define CFG_MASS_CL_STEPS 1e2
#define CFG_MASS_CL_RAW_MAX 4095
#define CFG_COM_CL_STEPS 1e3
#define CFG_COM_CL_RAW_MAX 2047
#define CFG_MASS_FD_STEPS 1e3
#define CFG_COM_FD_STEPS 1e4
#define CFG_I_FD_STEPS 1e4
#define S16_SYM_MAX 32767

static float dequant(int32_t raw, double steps_per_unit)
{
    return (float)((double)raw / steps_per_unit);
}

/* ---- common encode / decode steps ------------------------------------------
 * Every encoder: tx_begin (argument check, zeroed payload buffer), its own
 * field checks and packing, then tx_finish or tx_finish_after (E2E protect,
 * frame out). Every decoder: rx_begin (argument check, identification,
 * format and E2E), its own field checks, then one copy out. */

static void buf_clear(uint8_t *buf)
{
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; ++i) {
        buf[i] = 0u;
    }
}

/* false if any pointer is NULL (the caller returns IG_E_ARG); else buf (of
 * IG_CAN_MAX_DATA bytes) is zeroed. m is the caller's message, checked only
 * against NULL. */
static bool tx_begin(const ig_native_tx *tx, const void *m, const ig_can_frame *f, uint8_t *buf)
{
    if ((tx == NULL) || (m == NULL) || (f == NULL)) {
        return false;
    }
    buf_clear(buf);
    return true;
}

/* Protects buf as the frame (kind, index) with the slot's next counter and
 * writes *f; only on success is the counter advanced. */
static ig_status tx_finish(ig_native_tx *tx, ig_native_msg_kind kind, uint8_t index, uint8_t *buf, ig_can_frame *f)
{
    const int row = row_of_kind(kind, index);
    if ((row < 0) || ((uint32_t)row >= IG_NATIVE_SLOT_COUNT)) {
        return IG_E_ARG;
    }
    const native_row *nr = &k_rows[row];
    ig_e2e_config cfg;
    (void)ig_native_e2e_config((uint32_t)nr->id, 1u, &cfg);
    const uint8_t counter = (tx->counter[row] > IG_E2E_COUNTER_MAX) ? 0u : tx->counter[row];
    if (ig_e2e_protect(&cfg, counter, buf, (size_t)nr->len) != IG_OK) {
        return IG_E_ARG;
    }
    f->id = (uint32_t)nr->id;
    f->len = nr->len;
    f->flags = nr->fd_only ? (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS) : 0u;
    f->reserved = 0u;
    f->rx_time_us = 0u;
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; ++i) {
        f->data[i] = (i < (uint32_t)nr->len) ? buf[i] : 0u;
    }
    tx->counter[row] = ig_e2e_next_counter(counter);
    return IG_OK;
}

/* tx_finish once the payload packing returned pack_st == IG_OK; otherwise
 * pack_st, with tx and *f untouched. */
static ig_status tx_finish_after(ig_status pack_st, ig_native_tx *tx, ig_native_msg_kind kind, uint8_t index,
                                 uint8_t *buf, ig_can_frame *f)
{
    if (pack_st != IG_OK) {
        return pack_st;
    }
    return tx_finish(tx, kind, index, buf, f);
}

/* Argument check (rx, f and the caller's output out, the latter only against
 * NULL), identification as kind k1 or k2, flags/length and E2E. On IG_OK
 * *row is the frame's row. */
static ig_status rx_begin(ig_native_rx *rx, const ig_can_frame *f, const void *out, ig_native_msg_kind k1,
                          ig_native_msg_kind k2, int *row)
{
    if ((out == NULL) || (rx == NULL) || (f == NULL)) {
        return IG_E_ARG;
    }
    const ig_native_msg_kind k = ig_native_identify(f, NULL);
    if ((k == IG_NATIVE_MSG_NONE) || ((k != k1) && (k != k2))) {
        return IG_NATIVE_NOT_MINE;
    }
    const int r = row_of_id(f->id);
    if ((r < 0) || ((uint32_t)r >= IG_NATIVE_SLOT_COUNT)) {
        return IG_NATIVE_NOT_MINE;
    }
    const native_row *nr = &k_rows[r];
    const bool is_fd = (f->flags & (uint8_t)IG_CAN_FLAG_FD) != 0u;
    if ((f->len != nr->len) || (nr->fd_only && !is_fd) || (!is_fd && ((f->flags & (uint8_t)IG_CAN_FLAG_BRS) != 0u))) {
        return IG_E_FORMAT;
    }
    ig_e2e_config cfg;
    (void)ig_native_e2e_config((uint32_t)nr->id, rx->max_delta_counter, &cfg);
    const ig_e2e_status s = ig_e2e_check(&cfg, &rx->e2e[r], f->data, (size_t)f->len);
    rx->last_e2e = s;
    if (s == IG_E2E_WRONGCRC) {
        return IG_E_CRC;
    }
    rx->seen_this_cycle[r] = true;
    /* An event (a fault reset or configuration request: one frame per
     * operator action) is usable from its first frame: refusing INITIAL
     * would make the first press do nothing. A replayed request gains
     * nothing: the monitor acts on either only at standstill with valid
     * data. Cyclic data keep INITIAL as synchronisation only. */
    const bool event = (nr->kind == (uint8_t)IG_NATIVE_MSG_FAULT_RESET) ||
                       (nr->kind == (uint8_t)IG_NATIVE_MSG_CONFIG_REQUEST) ||
                       (nr->kind == (uint8_t)IG_NATIVE_MSG_CONFIG_REQUEST_FD);
    if (!ig_e2e_is_fresh(s) && !(event && (s == IG_E2E_INITIAL))) {
        return IG_E_SEQUENCE;
    }
    *row = r;
    return IG_OK;
}

static uint8_t nibble_of_index(int8_t idx)
{
    return (idx < 0) ? (uint8_t)IG_NATIVE_NONE_IDX : (uint8_t)idx;
}

/* 4-bit point/region field: 0..max or 0xF (none) -> -1. */
static bool index_of_nibble(uint32_t nib, uint32_t max, int8_t *idx)
{
    if (nib == IG_NATIVE_NONE_IDX) {
        *idx = -1;
        return true;
    }
    if (nib > max) {
        return false;
    }
    *idx = (int8_t)nib;
    return true;
}

static bool index_ok(int8_t idx, int32_t max)
{
    return (idx == -1) || ((idx >= 0) && ((int32_t)idx <= max));
}

/* ---- STATUS ---------------------------------------------------------------- */

ig_status ig_native_encode_status(ig_native_tx *tx, const ig_native_status *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    if ((m->state > 15u) || (m->stop_category > 2u) || (m->payload_status >= (uint8_t)IG_NATIVE_CFG_RESULT_COUNT) ||
        (m->startup_reason > IG_NATIVE_STARTUP_REASON_MAX) ||
        !index_ok(m->limiting_point, (int32_t)IG_NATIVE_MAX_POINTS - 1) ||
        !index_ok(m->limiting_region, (int32_t)IG_NATIVE_REGIONS - 1)) {
        return IG_E_RANGE;
    }
    int32_t alpha;
    const ig_status st = quantise(m->alpha, ALPHA_STEPS, RND_DOWN, 0, ALPHA_RAW_MAX, false, &alpha);
    if (st != IG_OK) {
        return st;
    }
    put_bits(b, 16u, 4u, m->state);
    put_bits(b, 20u, 1u, m->stop_output ? 1u : 0u);
    put_bits(b, 21u, 2u, m->stop_category);
    put_bits(b, 23u, 1u, m->standstill ? 1u : 0u);
    put_bits(b, 24u, 16u, (uint32_t)alpha);
    put_bits(b, 40u, 4u, nibble_of_index(m->limiting_point));
    put_bits(b, 44u, 4u, nibble_of_index(m->limiting_region));
    put_bits(b, 48u, 8u, m->fault_code);
    put_bits(b, 56u, 1u, m->inputs_valid ? 1u : 0u);
    put_bits(b, 57u, 3u, m->startup_reason);
    put_bits(b, 60u, 4u, m->payload_status);
    return tx_finish(tx, IG_NATIVE_MSG_STATUS, 0u, b, f);
}

ig_status ig_native_decode_status(ig_native_rx *rx, const ig_can_frame *f, ig_native_status *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_STATUS, IG_NATIVE_MSG_STATUS, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    if (get_bits(d, 12u, 4u) != 0u) {
        return IG_E_FORMAT;
    }
    ig_native_status m;
    m.state = (uint8_t)get_bits(d, 16u, 4u);
    m.stop_output = get_bits(d, 20u, 1u) != 0u;
    m.stop_category = (uint8_t)get_bits(d, 21u, 2u);
    m.standstill = get_bits(d, 23u, 1u) != 0u;
    const uint32_t alpha = get_bits(d, 24u, 16u);
    m.fault_code = (uint8_t)get_bits(d, 48u, 8u);
    m.inputs_valid = get_bits(d, 56u, 1u) != 0u;
    m.payload_status = (uint8_t)get_bits(d, 60u, 4u);
    m.startup_reason = (uint8_t)get_bits(d, 57u, 3u);
    if ((m.stop_category > 2u) || (alpha > (uint32_t)ALPHA_RAW_MAX) || (m.startup_reason > IG_NATIVE_STARTUP_REASON_MAX) ||
        (m.payload_status >= (uint8_t)IG_NATIVE_CFG_RESULT_COUNT) ||
        !index_of_nibble(get_bits(d, 40u, 4u), IG_NATIVE_MAX_POINTS - 1u, &m.limiting_point) ||
        !index_of_nibble(get_bits(d, 44u, 4u), IG_NATIVE_REGIONS - 1u, &m.limiting_region)) {
        return IG_E_RANGE;
    }
    m.alpha = dequant((int32_t)alpha, ALPHA_STEPS);
    *out = m;
    return IG_OK;
}

/* ---- joint states ------------------------------------------------------------ */

static ig_status enc_joint(float q, float dq, uint8_t *b, uint32_t start)
{
    int32_t rq;
    int32_t rv;
    ig_status st = quantise(q, POS_STEPS, RND_NEAREST, -POS_RAW_MAX, POS_RAW_MAX, false, &rq);
    if (st != IG_OK) {
        return st;
    }
    /* measured speed rounded up in magnitude: the monitor sees the faster motion */
    st = quantise(dq, JVEL_STEPS, RND_AWAY, -JVEL_RAW_MAX, JVEL_RAW_MAX, false, &rv);
    if (st != IG_OK) {
        return st;
    }
    put_sbits(b, start, 24u, rq);
    put_sbits(b, start + 24u, 24u, rv);
    return IG_OK;
}

static bool dec_joint(const uint8_t *d, uint32_t start, float *q, float *dq)
{
    const int32_t rq = get_sbits(d, start, 24u);
    const int32_t rv = get_sbits(d, start + 24u, 24u);
    if ((rq > POS_RAW_MAX) || (rq < -POS_RAW_MAX) || (rv > JVEL_RAW_MAX) || (rv < -JVEL_RAW_MAX)) {
        return false;
    }
    *q = dequant(rq, POS_STEPS);
    *dq = dequant(rv, JVEL_STEPS);
    return true;
}

ig_status ig_native_encode_joint_state(ig_native_tx *tx, const ig_native_joint_state *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b) || (m->joint >= IG_NATIVE_MAX_JOINTS)) {
        return IG_E_ARG;
    }
    if (m->cycle_tag > 15u) {
        return IG_E_RANGE;
    }
    put_bits(b, 12u, 4u, m->cycle_tag);
    const ig_status st = enc_joint(m->q_rad, m->dq_rad_s, b, 16u);
    return tx_finish_after(st, tx, IG_NATIVE_MSG_JOINT_STATE, m->joint, b, f);
}

ig_status ig_native_decode_joint_state(ig_native_rx *rx, const ig_can_frame *f, ig_native_joint_state *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_JOINT_STATE, IG_NATIVE_MSG_JOINT_STATE, &row);
    if (st != IG_OK) {
        return st;
    }
    ig_native_joint_state m;
    m.joint = k_rows[row].index;
    m.cycle_tag = (uint8_t)get_bits(f->data, 12u, 4u);
    if (!dec_joint(f->data, 16u, &m.q_rad, &m.dq_rad_s)) {
        return IG_E_RANGE;
    }
    *out = m;
    return IG_OK;
}

#define JS_FD_SLOT0 24u
#define JS_FD_SLOT_BITS 48u
#define JS_FD_END_BYTE 45u

ig_status ig_native_encode_joint_states_fd(ig_native_tx *tx, const ig_native_joint_states *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    if ((m->cycle_tag > 15u) || (m->n_joints < 1u) || (m->n_joints > IG_NATIVE_MAX_JOINTS)) {
        return IG_E_RANGE;
    }
    put_bits(b, 12u, 4u, m->cycle_tag);
    put_bits(b, 16u, 8u, m->n_joints);
    for (uint32_t j = 0u; j < (uint32_t)m->n_joints; ++j) {
        const ig_status st = enc_joint(m->q_rad[j], m->dq_rad_s[j], b, JS_FD_SLOT0 + (JS_FD_SLOT_BITS * j));
        if (st != IG_OK) {
            return st;
        }
    }
    return tx_finish(tx, IG_NATIVE_MSG_JOINT_STATES_FD, 0u, b, f);
}

ig_status ig_native_decode_joint_states_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_joint_states *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_JOINT_STATES_FD, IG_NATIVE_MSG_JOINT_STATES_FD, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    ig_native_joint_states m;
    m.cycle_tag = (uint8_t)get_bits(d, 12u, 4u);
    const uint32_t n = get_bits(d, 16u, 8u);
    if ((n < 1u) || (n > IG_NATIVE_MAX_JOINTS)) {
        return IG_E_RANGE;
    }
    m.n_joints = (uint8_t)n;
    /* unused slots and the tail must be zero */
    if (!bytes_zero(d, (JS_FD_SLOT0 + (JS_FD_SLOT_BITS * n)) / 8u, IG_NATIVE_LEN_JOINT_STATES_FD)) {
        return IG_E_FORMAT;
    }
    for (uint32_t j = 0u; j < IG_NATIVE_MAX_JOINTS; ++j) {
        m.q_rad[j] = 0.0f;
        m.dq_rad_s[j] = 0.0f;
        if ((j < n) && !dec_joint(d, JS_FD_SLOT0 + (JS_FD_SLOT_BITS * j), &m.q_rad[j], &m.dq_rad_s[j])) {
            return IG_E_RANGE;
        }
    }
    *out = m;
    return IG_OK;
}

/* ---- velocity commands ---------------------------------------------------------- */

static ig_status enc_group(ig_native_tx *tx, ig_native_msg_kind kind, rounding rnd, const ig_native_vel_group *m,
                           ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b) || (m->group >= IG_NATIVE_VEL_GROUPS)) {
        return IG_E_ARG;
    }
    if (m->cycle_tag > 15u) {
        return IG_E_RANGE;
    }
    put_bits(b, 12u, 4u, m->cycle_tag);
    for (uint32_t k = 0u; k < IG_NATIVE_JOINTS_PER_GROUP; ++k) {
        const uint32_t joint = ((uint32_t)m->group * IG_NATIVE_JOINTS_PER_GROUP) + k;
        if (joint >= IG_NATIVE_MAX_JOINTS) {
            if (!ig_isfinite_f(m->dq_rad_s[k])) {
                return IG_E_NONFINITE;
            }
            if (m->dq_rad_s[k] != 0.0f) {
                return IG_E_RANGE; /* no such joint: the slot must stay 0 */
            }
            continue;
        }
        int32_t r;
        const ig_status st = quantise(m->dq_rad_s[k], CMD_STEPS, rnd, -CMD_RAW_MAX, CMD_RAW_MAX, false, &r);
        if (st != IG_OK) {
            return st;
        }
        put_sbits(b, 16u + (16u * k), 16u, r);
    }
    return tx_finish(tx, kind, m->group, b, f);
}

static ig_status dec_group(ig_native_rx *rx, const ig_can_frame *f, ig_native_msg_kind kind, ig_native_vel_group *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, kind, kind, &row);
    if (st != IG_OK) {
        return st;
    }
    ig_native_vel_group m;
    m.group = k_rows[row].index;
    m.cycle_tag = (uint8_t)get_bits(f->data, 12u, 4u);
    for (uint32_t k = 0u; k < IG_NATIVE_JOINTS_PER_GROUP; ++k) {
        const int32_t r = get_sbits(f->data, 16u + (16u * k), 16u);
        const uint32_t joint = ((uint32_t)m.group * IG_NATIVE_JOINTS_PER_GROUP) + k;
        if ((joint >= IG_NATIVE_MAX_JOINTS) && (r != 0)) {
            return IG_E_FORMAT;
        }
        if ((r > CMD_RAW_MAX) || (r < -CMD_RAW_MAX)) {
            return IG_E_RANGE;
        }
        m.dq_rad_s[k] = dequant(r, CMD_STEPS);
    }
    *out = m;
    return IG_OK;
}

#define VEL_FD_SLOT0 24u
#define VEL_FD_END_BYTE 17u

static ig_status enc_all(ig_native_tx *tx, ig_native_msg_kind kind, rounding rnd, const ig_native_vel_all *m,
                         ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    if ((m->cycle_tag > 15u) || (m->n_joints < 1u) || (m->n_joints > IG_NATIVE_MAX_JOINTS)) {
        return IG_E_RANGE;
    }
    put_bits(b, 12u, 4u, m->cycle_tag);
    put_bits(b, 16u, 8u, m->n_joints);
    for (uint32_t j = 0u; j < (uint32_t)m->n_joints; ++j) {
        int32_t r;
        const ig_status st = quantise(m->dq_rad_s[j], CMD_STEPS, rnd, -CMD_RAW_MAX, CMD_RAW_MAX, false, &r);
        if (st != IG_OK) {
            return st;
        }
        put_sbits(b, VEL_FD_SLOT0 + (16u * j), 16u, r);
    }
    return tx_finish(tx, kind, 0u, b, f);
}

static ig_status dec_all(ig_native_rx *rx, const ig_can_frame *f, ig_native_msg_kind kind, ig_native_vel_all *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, kind, kind, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    ig_native_vel_all m;
    m.cycle_tag = (uint8_t)get_bits(d, 12u, 4u);
    const uint32_t n = get_bits(d, 16u, 8u);
    if ((n < 1u) || (n > IG_NATIVE_MAX_JOINTS)) {
        return IG_E_RANGE;
    }
    m.n_joints = (uint8_t)n;
    if (!bytes_zero(d, (VEL_FD_SLOT0 + (16u * n)) / 8u, IG_NATIVE_LEN_VEL_FD)) {
        return IG_E_FORMAT;
    }
    for (uint32_t j = 0u; j < IG_NATIVE_MAX_JOINTS; ++j) {
        const int32_t r = (j < n) ? get_sbits(d, VEL_FD_SLOT0 + (16u * j), 16u) : 0;
        if ((r > CMD_RAW_MAX) || (r < -CMD_RAW_MAX)) {
            return IG_E_RANGE;
        }
        m.dq_rad_s[j] = dequant(r, CMD_STEPS);
    }
    *out = m;
    return IG_OK;
}

/* The clamped command is rounded toward zero: the drives never get more than
 * the monitor allowed. The request is rounded to nearest (the monitor clamps
 * it anyway). */
ig_status ig_native_encode_vel_clamped(ig_native_tx *tx, const ig_native_vel_group *m, ig_can_frame *f)
{
    return enc_group(tx, IG_NATIVE_MSG_VEL_CLAMPED, RND_TOWARD, m, f);
}
ig_status ig_native_encode_vel_request(ig_native_tx *tx, const ig_native_vel_group *m, ig_can_frame *f)
{
    return enc_group(tx, IG_NATIVE_MSG_VEL_REQUEST, RND_NEAREST, m, f);
}
ig_status ig_native_encode_vel_clamped_fd(ig_native_tx *tx, const ig_native_vel_all *m, ig_can_frame *f)
{
    return enc_all(tx, IG_NATIVE_MSG_VEL_CLAMPED_FD, RND_TOWARD, m, f);
}
ig_status ig_native_encode_vel_request_fd(ig_native_tx *tx, const ig_native_vel_all *m, ig_can_frame *f)
{
    return enc_all(tx, IG_NATIVE_MSG_VEL_REQUEST_FD, RND_NEAREST, m, f);
}
ig_status ig_native_decode_vel_clamped(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_group *out)
{
    return dec_group(rx, f, IG_NATIVE_MSG_VEL_CLAMPED, out);
}
ig_status ig_native_decode_vel_request(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_group *out)
{
    return dec_group(rx, f, IG_NATIVE_MSG_VEL_REQUEST, out);
}
ig_status ig_native_decode_vel_clamped_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_all *out)
{
    return dec_all(rx, f, IG_NATIVE_MSG_VEL_CLAMPED_FD, out);
}
ig_status ig_native_decode_vel_request_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_all *out)
{
    return dec_all(rx, f, IG_NATIVE_MSG_VEL_REQUEST_FD, out);
}

/* ---- diagnostics ------------------------------------------------------------------ */

/* Diagnostic values are >= 0 and saturate at the field's top (a saturated
 * value reads "at least this"); allowed speeds are rounded down. */
static ig_status enc_diag_u16(float x, double steps, rounding rnd, uint8_t *b, uint32_t start)
{
    if (ig_isfinite_f(x) && (x < 0.0f)) {
        return IG_E_RANGE;
    }
    int32_t r;
    const ig_status st = quantise(x, steps, rnd, 0, U16_MAX, true, &r);
    if (st != IG_OK) {
        return st;
    }
    put_bits(b, start, 16u, (uint32_t)r);
    return IG_OK;
}

static ig_status enc_point(float mass, float speed, float allowed, uint8_t *b, uint32_t start)
{
    ig_status st = enc_diag_u16(mass, MASS_STEPS, RND_UP, b, start);
    if (st == IG_OK) {
        st = enc_diag_u16(speed, SPEED_STEPS, RND_UP, b, start + 16u);
    }
    if (st == IG_OK) {
        st = enc_diag_u16(allowed, SPEED_STEPS, RND_DOWN, b, start + 32u);
    }
    return st;
}

ig_status ig_native_encode_diag_point(ig_native_tx *tx, const ig_native_diag_point *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b) || (m->point >= IG_NATIVE_MAX_POINTS)) {
        return IG_E_ARG;
    }
    if (!index_ok(m->limiting_region, (int32_t)IG_NATIVE_REGIONS - 1)) {
        return IG_E_RANGE;
    }
    put_bits(b, 12u, 4u, nibble_of_index(m->limiting_region));
    const ig_status st = enc_point(m->reflected_mass_kg, m->speed_m_s, m->allowed_speed_m_s, b, 16u);
    return tx_finish_after(st, tx, IG_NATIVE_MSG_DIAG_POINT, m->point, b, f);
}

ig_status ig_native_decode_diag_point(ig_native_rx *rx, const ig_can_frame *f, ig_native_diag_point *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_DIAG_POINT, IG_NATIVE_MSG_DIAG_POINT, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    ig_native_diag_point m;
    m.point = k_rows[row].index;
    if (!index_of_nibble(get_bits(d, 12u, 4u), IG_NATIVE_REGIONS - 1u, &m.limiting_region)) {
        return IG_E_RANGE;
    }
    m.reflected_mass_kg = dequant((int32_t)get_bits(d, 16u, 16u), MASS_STEPS);
    m.speed_m_s = dequant((int32_t)get_bits(d, 32u, 16u), SPEED_STEPS);
    m.allowed_speed_m_s = dequant((int32_t)get_bits(d, 48u, 16u), SPEED_STEPS);
    *out = m;
    return IG_OK;
}

ig_status ig_native_encode_diag_forces(ig_native_tx *tx, const ig_native_diag_forces *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    for (uint32_t r = 0u; r < IG_NATIVE_REGIONS; ++r) {
        if (ig_isfinite_f(m->force_N[r]) && (m->force_N[r] < 0.0f)) {
            return IG_E_RANGE;
        }
        int32_t raw;
        const ig_status st = quantise(m->force_N[r], FORCE_CL_STEPS, RND_UP, 0, FORCE_CL_RAW_MAX, true, &raw);
        if (st != IG_OK) {
            return st;
        }
        put_bits(b, 16u + (12u * r), 12u, (uint32_t)raw);
    }
    return tx_finish(tx, IG_NATIVE_MSG_DIAG_FORCES, 0u, b, f);
}

ig_status ig_native_decode_diag_forces(ig_native_rx *rx, const ig_can_frame *f, ig_native_diag_forces *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_DIAG_FORCES, IG_NATIVE_MSG_DIAG_FORCES, &row);
    if (st != IG_OK) {
        return st;
    }
    if (get_bits(f->data, 12u, 4u) != 0u) {
        return IG_E_FORMAT;
    }
    ig_native_diag_forces m;
    for (uint32_t r = 0u; r < IG_NATIVE_REGIONS; ++r) {
        m.force_N[r] = dequant((int32_t)get_bits(f->data, 16u + (12u * r), 12u), FORCE_CL_STEPS);
    }
    *out = m;
    return IG_OK;
}

#define DIAG_FD_POINT0 24u
#define DIAG_FD_FORCE0 216u
#define DIAG_FD_REGION0 280u
#define DIAG_FD_END_BYTE 37u

ig_status ig_native_encode_diag_fd(ig_native_tx *tx, const ig_native_diag_all *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    if (m->n_points > IG_NATIVE_MAX_POINTS) {
        return IG_E_RANGE;
    }
    put_bits(b, 16u, 8u, m->n_points);
    for (uint32_t p = 0u; p < IG_NATIVE_MAX_POINTS; ++p) {
        uint8_t nib = (uint8_t)IG_NATIVE_NONE_IDX;
        if (p < (uint32_t)m->n_points) {
            if (!index_ok(m->limiting_region[p], (int32_t)IG_NATIVE_REGIONS - 1)) {
                return IG_E_RANGE;
            }
            nib = nibble_of_index(m->limiting_region[p]);
            const ig_status st = enc_point(m->reflected_mass_kg[p], m->speed_m_s[p], m->allowed_speed_m_s[p], b,
                                           DIAG_FD_POINT0 + (48u * p));
            if (st != IG_OK) {
                return st;
            }
        }
        put_bits(b, DIAG_FD_REGION0 + (4u * p), 4u, nib);
    }
    for (uint32_t r = 0u; r < IG_NATIVE_REGIONS; ++r) {
        const ig_status st = enc_diag_u16(m->force_N[r], FORCE_FD_STEPS, RND_UP, b, DIAG_FD_FORCE0 + (16u * r));
        if (st != IG_OK) {
            return st;
        }
    }
    return tx_finish(tx, IG_NATIVE_MSG_DIAG_FD, 0u, b, f);
}

ig_status ig_native_decode_diag_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_diag_all *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_DIAG_FD, IG_NATIVE_MSG_DIAG_FD, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    if ((get_bits(d, 12u, 4u) != 0u) || !bytes_zero(d, DIAG_FD_END_BYTE, IG_NATIVE_LEN_DIAG_FD)) {
        return IG_E_FORMAT;
    }
    ig_native_diag_all m;
    const uint32_t n = get_bits(d, 16u, 8u);
    if (n > IG_NATIVE_MAX_POINTS) {
        return IG_E_RANGE;
    }
    m.n_points = (uint8_t)n;
    for (uint32_t p = 0u; p < IG_NATIVE_MAX_POINTS; ++p) {
        const uint32_t start = DIAG_FD_POINT0 + (48u * p);
        const uint32_t nib = get_bits(d, DIAG_FD_REGION0 + (4u * p), 4u);
        if (p >= n) {
            if ((nib != IG_NATIVE_NONE_IDX) || (get_bits(d, start, 16u) != 0u) ||
                (get_bits(d, start + 16u, 16u) != 0u) || (get_bits(d, start + 32u, 16u) != 0u)) {
                return IG_E_FORMAT;
            }
        }
        if (!index_of_nibble(nib, IG_NATIVE_REGIONS - 1u, &m.limiting_region[p])) {
            return IG_E_RANGE;
        }
        m.reflected_mass_kg[p] = dequant((int32_t)get_bits(d, start, 16u), MASS_STEPS);
        m.speed_m_s[p] = dequant((int32_t)get_bits(d, start + 16u, 16u), SPEED_STEPS);
        m.allowed_speed_m_s[p] = dequant((int32_t)get_bits(d, start + 32u, 16u), SPEED_STEPS);
    }
    for (uint32_t r = 0u; r < IG_NATIVE_REGIONS; ++r) {
        m.force_N[r] = dequant((int32_t)get_bits(d, DIAG_FD_FORCE0 + (16u * r), 16u), FORCE_FD_STEPS);
    }
    *out = m;
    return IG_OK;
}

/* ---- configuration request / acknowledgement ---------------------------------------- */

/* Payload fields, classic: mass u12 at bit 16, COM int12 at 28, 40, 52.
 * The mass is rounded up (a heavier payload errs safe), the COM to nearest. */
static ig_status enc_payload_classic(const ig_native_payload *p, uint8_t *b)
{
    if (p->has_inertia) {
        return IG_E_UNSUPPORTED;
    }
    if (ig_isfinite_f(p->mass_kg) && (p->mass_kg < 0.0f)) {
        return IG_E_RANGE;
    }
    int32_t r;
    ig_status st = quantise(p->mass_kg, CFG_MASS_CL_STEPS, RND_UP, 0, CFG_MASS_CL_RAW_MAX, false, &r);
    if (st != IG_OK) {
        return st;
    }
    put_bits(b, 16u, 12u, (uint32_t)r);
    for (uint32_t k = 0u; k < 3u; ++k) {
        st = quantise(p->com_m[k], CFG_COM_CL_STEPS, RND_NEAREST, -CFG_COM_CL_RAW_MAX, CFG_COM_CL_RAW_MAX, false, &r);
        if (st != IG_OK) {
            return st;
        }
        put_sbits(b, 28u + (12u * k), 12u, r);
    }
    return IG_OK;
}

static bool dec_payload_classic(const uint8_t *d, ig_native_payload *p)
{
    p->mass_kg = dequant((int32_t)get_bits(d, 16u, 12u), CFG_MASS_CL_STEPS);
    p->has_inertia = false;
    for (uint32_t k = 0u; k < 3u; ++k) {
        const int32_t r = get_sbits(d, 28u + (12u * k), 12u);
        if (r < -CFG_COM_CL_RAW_MAX) {
            return false;
        }
        p->com_m[k] = dequant(r, CFG_COM_CL_STEPS);
    }
    for (uint32_t k = 0u; k < 6u; ++k) {
        p->inertia_kgm2[k] = 0.0f;
    }
    return true;
}

/* FD: flags byte 3 bit 0 has_inertia; mass u16 at 32, COM int16 at 48..,
 * inertia diagonal u16 at 96.., products int16 at 144.. Inertia diagonal
 * rounded up, products to nearest. */
static ig_status enc_payload_fd(const ig_native_payload *p, uint8_t *b)
{
    if (ig_isfinite_f(p->mass_kg) && (p->mass_kg < 0.0f)) {
        return IG_E_RANGE;
    }
    int32_t r;
    ig_status st = quantise(p->mass_kg, CFG_MASS_FD_STEPS, RND_UP, 0, U16_MAX, false, &r);
    if (st != IG_OK) {
        return st;
    }
    put_bits(b, 24u, 1u, p->has_inertia ? 1u : 0u);
    put_bits(b, 32u, 16u, (uint32_t)r);
    for (uint32_t k = 0u; k < 3u; ++k) {
        st = quantise(p->com_m[k], CFG_COM_FD_STEPS, RND_NEAREST, -S16_SYM_MAX, S16_SYM_MAX, false, &r);
        if (st != IG_OK) {
            return st;
        }
        put_sbits(b, 48u + (16u * k), 16u, r);
    }
    if (!p->has_inertia) {
        return IG_OK;
    }
    for (uint32_t k = 0u; k < 3u; ++k) {
        if (ig_isfinite_f(p->inertia_kgm2[k]) && (p->inertia_kgm2[k] < 0.0f)) {
            return IG_E_RANGE;
        }
        st = quantise(p->inertia_kgm2[k], CFG_I_FD_STEPS, RND_UP, 0, U16_MAX, false, &r);
        if (st != IG_OK) {
            return st;
        }
        put_bits(b, 96u + (16u * k), 16u, (uint32_t)r);
    }
    for (uint32_t k = 0u; k < 3u; ++k) {
        st = quantise(p->inertia_kgm2[3u + k], CFG_I_FD_STEPS, RND_NEAREST, -S16_SYM_MAX, S16_SYM_MAX, false, &r);
        if (st != IG_OK) {
            return st;
        }
        put_sbits(b, 144u + (16u * k), 16u, r);
    }
    return IG_OK;
}

/* IG_OK, IG_E_FORMAT (reserved bits, inertia without the flag), IG_E_RANGE. */
static ig_status dec_payload_fd(const uint8_t *d, ig_native_payload *p)
{
    if (get_bits(d, 25u, 3u) != 0u) {
        return IG_E_FORMAT;
    }
    p->has_inertia = get_bits(d, 24u, 1u) != 0u;
    if (!p->has_inertia && !bytes_zero(d, 12u, IG_NATIVE_LEN_CONFIG_FD)) {
        return IG_E_FORMAT;
    }
    p->mass_kg = dequant((int32_t)get_bits(d, 32u, 16u), CFG_MASS_FD_STEPS);
    for (uint32_t k = 0u; k < 3u; ++k) {
        const int32_t r = get_sbits(d, 48u + (16u * k), 16u);
        const int32_t rp = get_sbits(d, 144u + (16u * k), 16u);
        if ((r < -S16_SYM_MAX) || (rp < -S16_SYM_MAX)) {
            return IG_E_RANGE;
        }
        p->com_m[k] = dequant(r, CFG_COM_FD_STEPS);
        p->inertia_kgm2[k] = dequant((int32_t)get_bits(d, 96u + (16u * k), 16u), CFG_I_FD_STEPS);
        p->inertia_kgm2[3u + k] = dequant(rp, CFG_I_FD_STEPS);
    }
    return IG_OK;
}

ig_status ig_native_encode_config_request(ig_native_tx *tx, const ig_native_config_request *m, bool fd,
                                          ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    ig_status st;
    if (fd) {
        put_bits(b, 16u, 8u, m->tag);
        st = enc_payload_fd(&m->payload, b);
    } else {
        st = enc_payload_classic(&m->payload, b);
    }
    return tx_finish_after(st, tx, fd ? IG_NATIVE_MSG_CONFIG_REQUEST_FD : IG_NATIVE_MSG_CONFIG_REQUEST, 0u, b, f);
}

ig_status ig_native_decode_config_request(ig_native_rx *rx, const ig_can_frame *f, ig_native_config_request *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_CONFIG_REQUEST, IG_NATIVE_MSG_CONFIG_REQUEST_FD, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    ig_native_config_request m;
    if (k_rows[row].kind == (uint8_t)IG_NATIVE_MSG_CONFIG_REQUEST_FD) {
        if ((get_bits(d, 12u, 4u) != 0u) || (get_bits(d, 28u, 4u) != 0u)) {
            return IG_E_FORMAT;
        }
        m.tag = (uint8_t)get_bits(d, 16u, 8u);
        const ig_status ps = dec_payload_fd(d, &m.payload);
        if (ps != IG_OK) {
            return ps;
        }
    } else {
        if (get_bits(d, 12u, 4u) != 0u) {
            return IG_E_FORMAT;
        }
        m.tag = 0u;
        if (!dec_payload_classic(d, &m.payload)) {
            return IG_E_RANGE;
        }
    }
    *out = m;
    return IG_OK;
}

ig_status ig_native_encode_config_ack(ig_native_tx *tx, const ig_native_config_ack *m, bool fd, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    if ((uint32_t)m->result >= (uint32_t)IG_NATIVE_CFG_RESULT_COUNT) {
        return IG_E_RANGE;
    }
    ig_status st;
    if (fd) {
        put_bits(b, 16u, 8u, m->tag);
        put_bits(b, 28u, 4u, (uint32_t)m->result);
        st = enc_payload_fd(&m->applied, b);
    } else {
        put_bits(b, 12u, 4u, (uint32_t)m->result);
        st = enc_payload_classic(&m->applied, b);
    }
    return tx_finish_after(st, tx, fd ? IG_NATIVE_MSG_CONFIG_ACK_FD : IG_NATIVE_MSG_CONFIG_ACK, 0u, b, f);
}

ig_status ig_native_decode_config_ack(ig_native_rx *rx, const ig_can_frame *f, ig_native_config_ack *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_CONFIG_ACK, IG_NATIVE_MSG_CONFIG_ACK_FD, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    ig_native_config_ack m;
    uint32_t result;
    if (k_rows[row].kind == (uint8_t)IG_NATIVE_MSG_CONFIG_ACK_FD) {
        if (get_bits(d, 12u, 4u) != 0u) {
            return IG_E_FORMAT;
        }
        m.tag = (uint8_t)get_bits(d, 16u, 8u);
        result = get_bits(d, 28u, 4u);
        const ig_status ps = dec_payload_fd(d, &m.applied);
        if (ps != IG_OK) {
            return ps;
        }
    } else {
        m.tag = 0u;
        result = get_bits(d, 12u, 4u);
        if (!dec_payload_classic(d, &m.applied)) {
            return IG_E_RANGE;
        }
    }
    if (result >= (uint32_t)IG_NATIVE_CFG_RESULT_COUNT) {
        return IG_E_RANGE;
    }
    m.result = (ig_native_config_result)result;
    *out = m;
    return IG_OK;
}

/* ---- fault reset, heartbeat ---------------------------------------------------------- */

ig_status ig_native_encode_fault_reset(ig_native_tx *tx, const ig_native_fault_reset *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b)) {
        return IG_E_ARG;
    }
    put_bits(b, 16u, 16u, IG_NATIVE_FAULT_RESET_KEY);
    put_bits(b, 32u, 16u, m->fault_code);
    return tx_finish(tx, IG_NATIVE_MSG_FAULT_RESET, 0u, b, f);
}

ig_status ig_native_decode_fault_reset(ig_native_rx *rx, const ig_can_frame *f, ig_native_fault_reset *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_FAULT_RESET, IG_NATIVE_MSG_FAULT_RESET, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    if ((get_bits(d, 12u, 4u) != 0u) || (get_bits(d, 16u, 16u) != IG_NATIVE_FAULT_RESET_KEY) ||
        !bytes_zero(d, 6u, 8u)) {
        return IG_E_FORMAT;
    }
    ig_native_fault_reset m;
    m.fault_code = (uint16_t)get_bits(d, 32u, 16u);
    *out = m;
    return IG_OK;
}

ig_status ig_native_encode_heartbeat(ig_native_tx *tx, const ig_native_heartbeat *m, ig_can_frame *f)
{
    uint8_t b[IG_CAN_MAX_DATA];
    if (!tx_begin(tx, m, f, b) || (m->node > 1u)) {
        return IG_E_ARG;
    }
    put_bits(b, 16u, 8u, m->node_state);
    put_bits(b, 24u, 32u, m->uptime_ms);
    put_bits(b, 56u, 8u, IG_NATIVE_PROTOCOL_VERSION);
    return tx_finish(tx, IG_NATIVE_MSG_HEARTBEAT, m->node, b, f);
}

ig_status ig_native_decode_heartbeat(ig_native_rx *rx, const ig_can_frame *f, ig_native_heartbeat *out)
{
    int row = -1;
    const ig_status st = rx_begin(rx, f, out, IG_NATIVE_MSG_HEARTBEAT, IG_NATIVE_MSG_HEARTBEAT, &row);
    if (st != IG_OK) {
        return st;
    }
    const uint8_t *d = f->data;
    if ((get_bits(d, 12u, 4u) != 0u) || (get_bits(d, 56u, 8u) != IG_NATIVE_PROTOCOL_VERSION)) {
        return IG_E_FORMAT;
    }
    ig_native_heartbeat m;
    m.node = k_rows[row].index;
    m.node_state = (uint8_t)get_bits(d, 16u, 8u);
    m.uptime_ms = get_bits(d, 24u, 32u);
    *out = m;
    return IG_OK;
}

/* ---- any frame --------------------------------------------------------------------------- */

ig_status ig_native_decode(ig_native_rx *rx, const ig_can_frame *f, ig_native_msg *out)
{
    if ((rx == NULL) || (f == NULL) || (out == NULL)) {
        return IG_E_ARG;
    }
    uint8_t index = 0u;
    const ig_native_msg_kind kind = ig_native_identify(f, &index);
    ig_status st;
    switch (kind) {
    case IG_NATIVE_MSG_STATUS:
        st = ig_native_decode_status(rx, f, &out->status);
        break;
    case IG_NATIVE_MSG_VEL_CLAMPED:
        st = ig_native_decode_vel_clamped(rx, f, &out->vel_group);
        break;
    case IG_NATIVE_MSG_VEL_CLAMPED_FD:
        st = ig_native_decode_vel_clamped_fd(rx, f, &out->vel_all);
        break;
    case IG_NATIVE_MSG_JOINT_STATE:
        st = ig_native_decode_joint_state(rx, f, &out->joint_state);
        break;
    case IG_NATIVE_MSG_JOINT_STATES_FD:
        st = ig_native_decode_joint_states_fd(rx, f, &out->joint_states);
        break;
    case IG_NATIVE_MSG_VEL_REQUEST:
        st = ig_native_decode_vel_request(rx, f, &out->vel_group);
        break;
    case IG_NATIVE_MSG_VEL_REQUEST_FD:
        st = ig_native_decode_vel_request_fd(rx, f, &out->vel_all);
        break;
    case IG_NATIVE_MSG_DIAG_POINT:
        st = ig_native_decode_diag_point(rx, f, &out->diag_point);
        break;
    case IG_NATIVE_MSG_DIAG_FORCES:
        st = ig_native_decode_diag_forces(rx, f, &out->diag_forces);
        break;
    case IG_NATIVE_MSG_DIAG_FD:
        st = ig_native_decode_diag_fd(rx, f, &out->diag_all);
        break;
    case IG_NATIVE_MSG_CONFIG_REQUEST:
    case IG_NATIVE_MSG_CONFIG_REQUEST_FD:
        st = ig_native_decode_config_request(rx, f, &out->config_request);
        break;
    case IG_NATIVE_MSG_CONFIG_ACK:
    case IG_NATIVE_MSG_CONFIG_ACK_FD:
        st = ig_native_decode_config_ack(rx, f, &out->config_ack);
        break;
    case IG_NATIVE_MSG_FAULT_RESET:
        st = ig_native_decode_fault_reset(rx, f, &out->fault_reset);
        break;
    case IG_NATIVE_MSG_HEARTBEAT:
        st = ig_native_decode_heartbeat(rx, f, &out->heartbeat);
        break;
    case IG_NATIVE_MSG_NONE:
    case IG_NATIVE_MSG_KIND_COUNT:
    default:
        st = IG_NATIVE_NOT_MINE;
        break;
    }
    if (st == IG_OK) {
        out->kind = kind;
        out->index = index;
    }
    return st;
}
