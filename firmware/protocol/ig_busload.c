/* ig_busload: worst-case frame lengths and bus load; formulas and sources
 * in ig_busload.h. Integer arithmetic, every time rounded up. */
#include "firmware/protocol/ig_busload.h"

#include <stddef.h>

#define CLASSIC_OVERHEAD_SFF 47u /* SOF..CRC delimiter, ACK, EOF, IFS without data */
#define CLASSIC_OVERHEAD_EFF 67u
#define CLASSIC_STUFFED_SFF 34u  /* SOF..CRC: the bits subject to stuffing */
#define CLASSIC_STUFFED_EFF 54u
#define FD_HEADER_SFF 22u        /* SOF, ID 11, RRS, IDE, FDF, res, BRS, ESI, DLC 4 */
#define FD_HEADER_EFF 41u        /* + SRR, ID 18 */
#define FD_ARB_SFF 17u           /* SOF .. BRS: at the nominal rate */
#define FD_ARB_EFF 36u
#define FD_TAIL 13u              /* CRC delimiter, ACK slot + delimiter, EOF 7, IFS 3 */
#define FD_SBC 4u                /* stuff bit count: 3 Gray-coded bits + parity */

static bool fd_len_ok(uint8_t len)
{
    return (len <= 8u) || (len == 12u) || (len == 16u) || (len == 20u) || (len == 24u) || (len == 32u) ||
           (len == 48u) || (len == 64u);
}

static uint32_t stuff_worst(uint32_t m)
{
    return (m == 0u) ? 0u : ((m - 1u) / 4u);
}

uint32_t ig_busload_frame_bits(const ig_busload_frame *fr, bool worst_case)
{
    if (fr == NULL) {
        return 0u;
    }
    const uint32_t data_bits = 8u * (uint32_t)fr->len;
    if (!fr->fd) {
        if (fr->len > 8u) {
            return 0u;
        }
        const uint32_t base = (fr->eff ? CLASSIC_OVERHEAD_EFF : CLASSIC_OVERHEAD_SFF) + data_bits;
        const uint32_t stuffed = (fr->eff ? CLASSIC_STUFFED_EFF : CLASSIC_STUFFED_SFF) + data_bits;
        return worst_case ? (base + stuff_worst(stuffed)) : base;
    }
    if (!fd_len_ok(fr->len)) {
        return 0u;
    }
    uint32_t crc = 17u; /* CRC-17 up to 16 bytes, CRC-21 above */
    if (fr->len > 16u) {
        crc = 21u;
    }
    /* fixed stuff bits: one before the stuff count, then one after every 4 bits */
    const uint32_t crc_field = FD_SBC + crc + 1u + ((FD_SBC + crc) / 4u);
    const uint32_t header = fr->eff ? FD_HEADER_EFF : FD_HEADER_SFF;
    const uint32_t base = header + data_bits + crc_field + FD_TAIL;
    return worst_case ? (base + stuff_worst(header + data_bits)) : base;
}

/* Bit time in ns; 0 if the rate does not give a whole number of ns (every
 * usual CAN rate does: 125k, 250k, 500k, 800k, 1M, 2M, 4M, 5M, 8M), so all
 * times are exact and no 64-bit division is needed on 32-bit targets. */
static uint32_t bit_ns(uint32_t bps)
{
    if ((bps == 0u) || ((1000000000u % bps) != 0u)) {
        return 0u;
    }
    return 1000000000u / bps;
}

ig_status ig_busload_frame_time_ns(const ig_busload_bus *bus, const ig_busload_frame *fr, uint32_t *ns)
{
    if ((bus == NULL) || (fr == NULL) || (ns == NULL) || (fr->brs && !fr->fd)) {
        return IG_E_ARG;
    }
    const uint32_t bits = ig_busload_frame_bits(fr, true);
    if (bits == 0u) {
        return IG_E_ARG;
    }
    const uint32_t tn = bit_ns(bus->nominal_bps);
    if ((bus->nominal_bps < 10000u) || (bus->nominal_bps > 1000000u) || (tn == 0u)) {
        return IG_E_CONFIG;
    }
    if (!fr->brs) {
        *ns = bits * tn;
        return IG_OK;
    }
    const uint32_t td = bit_ns(bus->data_bps);
    if ((bus->data_bps < bus->nominal_bps) || (bus->data_bps > 8000000u) || (td == 0u)) {
        return IG_E_CONFIG;
    }
    const uint32_t arb = fr->eff ? FD_ARB_EFF : FD_ARB_SFF;
    const uint32_t nominal_bits = arb + stuff_worst(arb) + FD_TAIL;
    const uint32_t data_bits = bits - nominal_bits;
    *ns = (nominal_bits * tn) + (data_bits * td);
    return IG_OK;
}

void ig_busload_acc_init(ig_busload_acc *acc)
{
    if (acc != NULL) {
        acc->busy_ns_per_s = 0u;
        acc->frames_per_s = 0u;
    }
}

ig_status ig_busload_acc_add(ig_busload_acc *acc, const ig_busload_bus *bus, const ig_busload_frame *fr,
                             uint32_t frames_per_s)
{
    if (acc == NULL) {
        return IG_E_ARG;
    }
    uint32_t ns = 0u;
    const ig_status st = ig_busload_frame_time_ns(bus, fr, &ns);
    if (st != IG_OK) {
        return st;
    }
    /* saturate at UINT32_MAX ns per s (429 % load): far beyond any verdict */
    uint64_t busy = acc->busy_ns_per_s + ((uint64_t)ns * (uint64_t)frames_per_s);
    if (busy > (uint64_t)UINT32_MAX) {
        busy = (uint64_t)UINT32_MAX;
    }
    acc->busy_ns_per_s = busy;
    acc->frames_per_s = ((UINT32_MAX - acc->frames_per_s) < frames_per_s) ? UINT32_MAX : (acc->frames_per_s + frames_per_s);
    return IG_OK;
}

uint32_t ig_busload_acc_ppm(const ig_busload_acc *acc)
{
    if (acc == NULL) {
        return 0u;
    }
    /* ns per s -> ppm, rounded up; busy_ns_per_s <= UINT32_MAX by acc_add */
    const uint32_t busy = (acc->busy_ns_per_s > (uint64_t)UINT32_MAX) ? UINT32_MAX : (uint32_t)acc->busy_ns_per_s;
    return (busy / 1000u) + (((busy % 1000u) != 0u) ? 1u : 0u);
}

static uint32_t per_s(uint32_t cycle_hz, uint16_t every_n)
{
    return (every_n == 0u) ? 0u : ((cycle_hz + (uint32_t)every_n - 1u) / (uint32_t)every_n);
}

static void finish(const ig_busload_acc *acc, ig_busload_result *r)
{
    r->frames_per_s = acc->frames_per_s;
    r->busy_ns_per_s = acc->busy_ns_per_s;
    r->load_ppm = ig_busload_acc_ppm(acc);
    r->within_guideline = r->load_ppm <= IG_BUSLOAD_GUIDELINE_PPM;
}

static ig_busload_frame mk(uint8_t len, bool fd)
{
    ig_busload_frame f;
    f.len = len;
    f.eff = false;
    f.fd = fd;
    f.brs = fd;
    return f;
}

ig_status ig_busload_native(const ig_busload_native_config *c, ig_busload_result *r)
{
    if ((c == NULL) || (r == NULL) || (c->n_joints < 1u) || (c->n_joints > 7u) || (c->n_points > 4u) ||
        (c->cycle_hz < 1u) || (c->cycle_hz > 10000u)) {
        return IG_E_ARG;
    }
    if (c->fd && (c->bus.data_bps == 0u)) {
        return IG_E_CONFIG;
    }
    ig_busload_acc acc;
    ig_busload_acc_init(&acc);
    const uint32_t hz = c->cycle_hz;
    const uint32_t diag = per_s(hz, c->diag_every_n_cycles);
    const uint32_t hb = per_s(hz, c->heartbeat_every_n_cycles);
    const ig_busload_frame f8 = mk(8u, c->fd);
    ig_status st;
    if (c->fd) {
        const ig_busload_frame f48 = mk(48u, true);
        const ig_busload_frame f20 = mk(20u, true);
        st = ig_busload_acc_add(&acc, &c->bus, &f48, hz);          /* JOINT_STATES_FD */
        if (st == IG_OK) {
            st = ig_busload_acc_add(&acc, &c->bus, &f20, 2u * hz); /* VEL_REQUEST_FD + VEL_CLAMPED_FD */
        }
        if (st == IG_OK) {
            st = ig_busload_acc_add(&acc, &c->bus, &f48, diag);    /* DIAG_FD */
        }
    } else {
        const uint32_t groups = ((uint32_t)c->n_joints + 2u) / 3u;
        const uint32_t per_cycle = (uint32_t)c->n_joints + (2u * groups);
        st = ig_busload_acc_add(&acc, &c->bus, &f8, per_cycle * hz);
        if (st == IG_OK) {
            st = ig_busload_acc_add(&acc, &c->bus, &f8, ((uint32_t)c->n_points + 1u) * diag);
        }
    }
    if (st == IG_OK) {
        st = ig_busload_acc_add(&acc, &c->bus, &f8, hz); /* STATUS */
    }
    if (st == IG_OK) {
        st = ig_busload_acc_add(&acc, &c->bus, &f8, 2u * hb); /* heartbeats */
    }
    if (st != IG_OK) {
        return st;
    }
    finish(&acc, r);
    return IG_OK;
}

static bool cia402_args_ok(const ig_busload_cia402_config *c)
{
    return (c != NULL) && (c->n_joints >= 1u) && (c->n_joints <= 7u) && (c->cycle_hz >= 1u) &&
           (c->cycle_hz <= 10000u) && (c->n_points <= 4u);
}

/* The CiA 402 frames of one segment (SYNC, PDOs, drive heartbeats), and,
 * if monitor_native, the monitor's native frames (and the controller's
 * native requests if c->native_requests). */
static ig_status cia402_segment(const ig_busload_cia402_config *c, bool monitor_native, ig_busload_acc *acc)
{
    const uint32_t hz = c->cycle_hz;
    const uint32_t n = (uint32_t)c->n_joints;
    const ig_busload_frame sync = mk(0u, false);
    const ig_busload_frame f8 = mk(8u, false);
    const ig_busload_frame rpdo = mk(4u, false);
    const ig_busload_frame word = mk(2u, false); /* statusword 0x6041 / controlword 0x6040, UNSIGNED16 */
    const ig_busload_frame hb1 = mk(1u, false);  /* CiA 301 heartbeat: NMT state byte */
    ig_status st = ig_busload_acc_add(acc, &c->bus, &sync, hz);
    if (st == IG_OK) {
        st = ig_busload_acc_add(acc, &c->bus, &f8, n * hz); /* TPDO2 */
    }
    if (st == IG_OK) {
        st = ig_busload_acc_add(acc, &c->bus, &rpdo, n * hz); /* RPDO2 */
    }
    if ((st == IG_OK) && c->statusword_tpdo) {
        st = ig_busload_acc_add(acc, &c->bus, &word, n * hz);
    }
    if ((st == IG_OK) && c->controlword_rpdo) {
        st = ig_busload_acc_add(acc, &c->bus, &word, n * hz);
    }
    if ((st == IG_OK) && (c->drive_heartbeat_ms != 0u)) {
        const uint32_t per_drive = (1000u + (uint32_t)c->drive_heartbeat_ms - 1u) / (uint32_t)c->drive_heartbeat_ms;
        st = ig_busload_acc_add(acc, &c->bus, &hb1, n * per_drive);
    }
    if (!monitor_native) {
        return st;
    }
    if ((st == IG_OK) && c->native_requests) {
        st = ig_busload_acc_add(acc, &c->bus, &f8, hz * ((n + 2u) / 3u)); /* VEL_REQUEST groups */
    }
    if ((st == IG_OK) && c->with_native_status) {
        st = ig_busload_acc_add(acc, &c->bus, &f8, hz);
    }
    if (st == IG_OK) {
        st = ig_busload_acc_add(acc, &c->bus, &f8, ((uint32_t)c->n_points + 1u) * per_s(hz, c->diag_every_n_cycles));
    }
    if (st == IG_OK) {
        st = ig_busload_acc_add(acc, &c->bus, &f8, 2u * per_s(hz, c->heartbeat_every_n_cycles));
    }
    return st;
}

ig_status ig_busload_cia402(const ig_busload_cia402_config *c, ig_busload_result *r)
{
    if (!cia402_args_ok(c) || (r == NULL)) {
        return IG_E_ARG;
    }
    ig_busload_acc acc;
    ig_busload_acc_init(&acc);
    const ig_status st = cia402_segment(c, true, &acc);
    if (st != IG_OK) {
        return st;
    }
    finish(&acc, r);
    return IG_OK;
}

ig_status ig_busload_cia402_gateway(const ig_busload_cia402_config *c, ig_busload_result *ctl,
                                    ig_busload_result *drv)
{
    if (!cia402_args_ok(c) || (ctl == NULL) || (drv == NULL)) {
        return IG_E_ARG;
    }
    ig_busload_acc a_ctl;
    ig_busload_acc a_drv;
    ig_busload_acc_init(&a_ctl);
    ig_busload_acc_init(&a_drv);
    ig_status st = cia402_segment(c, true, &a_ctl);
    if (st == IG_OK) {
        st = cia402_segment(c, false, &a_drv);
    }
    if (st != IG_OK) {
        return st;
    }
    finish(&a_ctl, ctl);
    finish(&a_drv, drv);
    return IG_OK;
}

ig_status ig_busload_check(const ig_busload_result *r)
{
    if (r == NULL) {
        return IG_E_ARG;
    }
    return (r->load_ppm <= IG_BUSLOAD_GUIDELINE_PPM) ? IG_OK : IG_E_CONFIG;
}
