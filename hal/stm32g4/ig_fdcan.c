/* ig_fdcan: STM32G4 FDCAN driver (contracts in ig_fdcan.h; register facts
 * in ig_fdcan_regs.h with their RM0440 sections). */
#include "hal/stm32g4/ig_fdcan.h"

#include <stddef.h>

/* The struct layouts must match RM0440's offsets; checked at compile time. */
typedef char ig_fdcan_check_cccr[(offsetof(ig_fdcan_regs, CCCR) == 0x018u) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design
typedef char ig_fdcan_check_ecr[(offsetof(ig_fdcan_regs, ECR) == 0x040u) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design
typedef char ig_fdcan_check_rxgfc[(offsetof(ig_fdcan_regs, RXGFC) == 0x080u) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design
typedef char ig_fdcan_check_txbc[(offsetof(ig_fdcan_regs, TXBC) == 0x0C0u) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design
typedef char ig_fdcan_check_ckdiv[(offsetof(ig_fdcan_regs, CKDIV) == 0x100u) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design
typedef char ig_fdcan_check_ram[(sizeof(ig_fdcan_msgram) == IG_FDCAN_MSGRAM_BYTES) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design
typedef char ig_fdcan_check_txbuf[(offsetof(ig_fdcan_msgram, tx_buffer) == 0x278u) ? 1 : -1]; // cppcheck-suppress misra-c2012-2.3 ; compile-time layout check, never used by design

const ig_fdcan_timing_limits ig_fdcan_nominal_limits = {512u, 2u, 256u, 2u, 128u, 128u};
const ig_fdcan_timing_limits ig_fdcan_data_limits = {32u, 1u, 32u, 1u, 16u, 16u};

#define RING_MASK (IG_FDCAN_RING - 1u)
#define STD_ID_MAX 0x7FFu
#define EXT_ID_MAX 0x1FFFFFFFu
#define TDCO_MAX 127u

/* ---- bit timing ---------------------------------------------------------- */

ig_status ig_fdcan_timing_compute(uint32_t kernel_hz, uint32_t bitrate_bps, uint16_t sample_permille,
                                  const ig_fdcan_timing_limits *lim, ig_fdcan_timing *out)
{
    if ((lim == NULL) || (out == NULL) || (kernel_hz == 0u) || (bitrate_bps == 0u) || (sample_permille == 0u) ||
        (sample_permille >= 1000u)) {
        return IG_E_ARG;
    }
    bool found = false;
    uint32_t best_err = 0u;
    ig_fdcan_timing best = {0u, 0u, 0u, 0u};
    for (uint32_t p = 1u; p <= lim->prescaler_max; p++) {
        uint64_t div = (uint64_t)p * (uint64_t)bitrate_bps;
        if (((uint64_t)kernel_hz % div) != 0u) {
            continue;
        }
        uint32_t n = (uint32_t)((uint64_t)kernel_hz / div); /* quanta per bit */
        /* feasible tseg1: 1 + tseg1 + tseg2 = n with both within limits */
        uint32_t lo = lim->tseg1_min;
        uint32_t hi = lim->tseg1_max;
        if ((n < (1u + (uint32_t)lim->tseg1_min + (uint32_t)lim->tseg2_min)) ||
            (n > (1u + (uint32_t)lim->tseg1_max + (uint32_t)lim->tseg2_max))) {
            continue;
        }
        if (((n - 1u) > (uint32_t)lim->tseg2_max) && ((n - 1u - (uint32_t)lim->tseg2_max) > lo)) {
            lo = n - 1u - (uint32_t)lim->tseg2_max;
        }
        if ((n - 1u - (uint32_t)lim->tseg2_min) < hi) {
            hi = n - 1u - (uint32_t)lim->tseg2_min;
        }
        /* 1 + tseg1 = round(sample * n), half up (the later point) */
        uint32_t t1 = ((((uint32_t)sample_permille * n) + 500u) / 1000u);
        t1 = (t1 > 1u) ? (t1 - 1u) : 0u;
        t1 = (t1 < lo) ? lo : ((t1 > hi) ? hi : t1);
        /* error of the sample point in 1/1e6 of the bit */
        uint32_t sp_ppm = (uint32_t)((((uint64_t)1u + (uint64_t)t1) * 1000000u) / (uint64_t)n);
        uint32_t want_ppm = (uint32_t)sample_permille * 1000u;
        uint32_t err = (sp_ppm > want_ppm) ? (sp_ppm - want_ppm) : (want_ppm - sp_ppm);
        if ((!found) || (err < best_err)) {
            uint32_t t2 = n - 1u - t1;
            found = true;
            best_err = err;
            best.prescaler = (uint16_t)p;
            best.tseg1 = (uint16_t)t1;
            best.tseg2 = (uint16_t)t2;
            best.sjw = (uint16_t)((t2 < lim->sjw_max) ? t2 : lim->sjw_max);
        }
    }
    if (!found) {
        return IG_E_RANGE;
    }
    *out = best;
    return IG_OK;
}

/* ---- DLC ----------------------------------------------------------------- */

uint8_t ig_fdcan_len_to_dlc(uint8_t len)
{
    static const uint8_t fd_lens[7] = {12u, 16u, 20u, 24u, 32u, 48u, 64u};
    uint8_t dlc = 15u;
    if (len <= 8u) {
        dlc = len;
    } else {
        for (uint8_t i = 0u; i < 7u; i++) {
            if (len <= fd_lens[i]) {
                dlc = (uint8_t)(9u + i);
                break;
            }
        }
    }
    return dlc;
}

uint8_t ig_fdcan_dlc_to_len(uint8_t dlc, bool fd)
{
    static const uint8_t lens[16] = {0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 12u, 16u, 20u, 24u, 32u, 48u, 64u};
    uint8_t d = (uint8_t)(dlc & 0xFu);
    if (!fd) {
        return (d > 8u) ? 8u : d;
    }
    return lens[d];
}

/* ---- helpers ------------------------------------------------------------- */

static void lock(ig_fdcan *c)
{
    if (c->lock != NULL) {
        c->lock(c->hook_ctx);
    }
}

static void unlock(ig_fdcan *c)
{
    if (c->unlock != NULL) {
        c->unlock(c->hook_ctx);
    }
}

/* Bounded wait until CCCR.INIT reads `set`. */
static bool wait_init(ig_fdcan *c, bool set)
{
    for (uint32_t i = 0u; i < IG_FDCAN_INIT_POLLS; i++) {
        /* the hook runs before each read: the host test plays the hardware */
        if (c->poll_hook != NULL) {
            c->poll_hook(c->hook_ctx);
        }
        bool is_set = (c->regs->CCCR & IG_FDCAN_CCCR_INIT) != 0u;
        if (is_set == set) {
            return true;
        }
    }
    return false;
}

/* INIT, then CCE (RM0440: CCE can be set only while INIT = 1). */
static ig_status enter_config(ig_fdcan *c)
{
    c->regs->CCCR |= IG_FDCAN_CCCR_INIT;
    if (!wait_init(c, true)) {
        return IG_E_TIMEOUT;
    }
    c->regs->CCCR |= IG_FDCAN_CCCR_CCE;
    return IG_OK;
}

static ig_status leave_config(ig_fdcan *c)
{
    c->regs->CCCR &= ~(IG_FDCAN_CCCR_INIT | IG_FDCAN_CCCR_CCE);
    return wait_init(c, false) ? IG_OK : IG_E_TIMEOUT;
}

#ifdef IG_FDCAN_CLASSIC_ONLY
/* frame <-> ring element (len <= IG_FDCAN_RING_DATA checked by the callers) */
static void ring_store(ig_fdcan_ring_frame *e, const ig_can_frame *f)
{
    e->id = f->id;
    e->len = f->len;
    e->flags = f->flags;
    e->reserved = f->reserved;
    e->rx_time_us = f->rx_time_us;
    for (uint32_t i = 0u; i < IG_FDCAN_RING_DATA; i++) {
        e->data[i] = f->data[i];
    }
}
static void ring_load(ig_can_frame *f, const ig_fdcan_ring_frame *e)
{
    f->id = e->id;
    f->len = e->len;
    f->flags = e->flags;
    f->reserved = e->reserved;
    f->rx_time_us = e->rx_time_us;
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; i++) {
        f->data[i] = (i < IG_FDCAN_RING_DATA) ? e->data[i] : 0u;
    }
}
#define RING_STORE(e, f) ring_store((e), (f))
#define RING_LOAD(f, e) ring_load((f), (e))
#else
#define RING_STORE(e, f) (*(e) = *(f))
#define RING_LOAD(f, e) (*(f) = *(e))
#endif

static void rx_push(ig_fdcan *c, const ig_can_frame *f)
{
#ifdef IG_FDCAN_CLASSIC_ONLY
    if (f->len > IG_FDCAN_RING_DATA) {
        c->status.rx_overflows++; /* an FD frame the classic rings cannot hold */
        return;
    }
#endif
    if ((c->rx_head - c->rx_tail) >= IG_FDCAN_RING) {
        c->status.rx_overflows++;
        return;
    }
    RING_STORE(&c->rx_ring[c->rx_head & RING_MASK], f);
    c->rx_head++;
}

static uint32_t stamp(const ig_fdcan *c)
{
    return (c->stamp_us != NULL) ? c->stamp_us(c->stamp_ctx) : 0u;
}

static void push_error_frame(ig_fdcan *c, uint32_t err_class, uint8_t crtl)
{
    ig_can_frame ef;
    ig_hal_make_error_frame(&ef, err_class | IG_CAN_ERR_CNT, crtl, c->status.tx_error_count,
                            c->status.rx_error_count, (uint64_t)stamp(c));
    c->status.error_frames++;
    rx_push(c, &ef);
}

/* ---- reception ----------------------------------------------------------- */

static void parse_element(const volatile uint32_t *e, ig_can_frame *f)
{
    uint32_t r0 = e[0];
    uint32_t r1 = e[1];
    bool fd = (r1 & IG_FDCAN_E1_FDF) != 0u;
    f->flags = 0u;
    f->reserved = 0u;
    if ((r0 & IG_FDCAN_E0_XTD) != 0u) {
        f->flags |= IG_CAN_FLAG_EFF;
        f->id = r0 & EXT_ID_MAX;
    } else {
        f->id = (r0 >> IG_FDCAN_E0_STDID_SHIFT) & STD_ID_MAX;
    }
    if (fd) {
        f->flags |= IG_CAN_FLAG_FD;
        if ((r1 & IG_FDCAN_E1_BRS) != 0u) {
            f->flags |= IG_CAN_FLAG_BRS;
        }
        if ((r0 & IG_FDCAN_E0_ESI) != 0u) {
            f->flags |= IG_CAN_FLAG_ESI;
        }
    } else if ((r0 & IG_FDCAN_E0_RTR) != 0u) {
        f->flags |= IG_CAN_FLAG_RTR;
    } else {
        /* a classic data frame: no further flags */
    }
    f->len = ig_fdcan_dlc_to_len((uint8_t)((r1 >> IG_FDCAN_E1_DLC_SHIFT) & 0xFu), fd);
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; i++) {
        f->data[i] = 0u;
    }
    if ((f->flags & IG_CAN_FLAG_RTR) == 0u) {
        for (uint32_t i = 0u; i < f->len; i++) {
            f->data[i] = (uint8_t)(e[2u + (i / 4u)] >> (8u * (i % 4u)));
        }
    }
}

typedef struct {
    volatile uint32_t (*elems)[IG_FDCAN_ELEM_WORDS];
    uint32_t gi;    /* get index of the first pending element */
    uint32_t n;     /* pending elements */
    uint32_t taken; /* taken so far */
} fifo_view;

static void fifo_open(fifo_view *v, volatile uint32_t (*elems)[IG_FDCAN_ELEM_WORDS], uint32_t status)
{
    v->elems = elems;
    v->gi = IG_FDCAN_RXFS_GI(status);
    v->n = IG_FDCAN_RXFS_FL(status);
    if (v->n > IG_FDCAN_RX_FIFO_ELEMS) {
        v->n = IG_FDCAN_RX_FIFO_ELEMS; /* never trust a count beyond the RAM */
    }
    if (v->gi >= IG_FDCAN_RX_FIFO_ELEMS) {
        v->n = 0u;
    }
    v->taken = 0u;
}

static const volatile uint32_t *fifo_head(const fifo_view *v)
{
    return v->elems[(v->gi + v->taken) % IG_FDCAN_RX_FIFO_ELEMS];
}

/* Returns the IR bits to clear (write 1 to clear). */
static uint32_t service_rx(ig_fdcan *c)
{
    fifo_view f0;
    fifo_view f1;
    uint32_t s0 = c->regs->RXF0S;
    uint32_t s1 = c->regs->RXF1S;
    fifo_open(&f0, c->ram->rx_fifo0, s0);
    fifo_open(&f1, c->ram->rx_fifo1, s1);
    /* Merge the two FIFOs by their 16-bit RX timestamps (R1 15:0) so the
     * ring stays in arrival order; at most 6 frames. */
    for (uint32_t k = 0u; k < (2u * IG_FDCAN_RX_FIFO_ELEMS); k++) {
        bool have0 = f0.taken < f0.n;
        bool have1 = f1.taken < f1.n;
        fifo_view *src = NULL;
        if (have0 && have1) {
            uint16_t t0 = (uint16_t)(fifo_head(&f0)[1] & 0xFFFFu);
            uint16_t t1 = (uint16_t)(fifo_head(&f1)[1] & 0xFFFFu);
            src = (((uint16_t)(t0 - t1) & 0x8000u) != 0u) || (t0 == t1) ? &f0 : &f1;
        } else if (have0) {
            src = &f0;
        } else if (have1) {
            src = &f1;
        } else {
            break;
        }
        ig_can_frame fr;
        parse_element(fifo_head(src), &fr);
        fr.rx_time_us = (uint64_t)stamp(c);
        src->taken++;
        rx_push(c, &fr);
    }
    /* acknowledging index i releases every element up to i (RM0440 RXFnA) */
    if (f0.taken > 0u) {
        c->regs->RXF0A = (f0.gi + f0.taken - 1u) % IG_FDCAN_RX_FIFO_ELEMS;
    }
    if (f1.taken > 0u) {
        c->regs->RXF1A = (f1.gi + f1.taken - 1u) % IG_FDCAN_RX_FIFO_ELEMS;
    }
    uint32_t lost = 0u;
    uint32_t clear = IG_FDCAN_IR_RF0N | IG_FDCAN_IR_RF1N;
    if ((s0 & IG_FDCAN_RXFS_LOST) != 0u) {
        lost++;
        clear |= IG_FDCAN_IR_RF0L;
    }
    if ((s1 & IG_FDCAN_RXFS_LOST) != 0u) {
        lost++;
        clear |= IG_FDCAN_IR_RF1L;
    }
    if (lost > 0u) {
        /* the hardware reports that frames were lost, not how many */
        c->status.rx_overflows += lost;
        push_error_frame(c, IG_CAN_ERR_CRTL, IG_CAN_ERR_CRTL_RX_OVERFLOW);
    }
    return clear;
}

/* ---- transmission -------------------------------------------------------- */

static void write_element(volatile uint32_t *e, const ig_can_frame *f)
{
    uint32_t t0;
    if ((f->flags & IG_CAN_FLAG_EFF) != 0u) {
        t0 = IG_FDCAN_E0_XTD | (f->id & EXT_ID_MAX);
    } else {
        t0 = (f->id & STD_ID_MAX) << IG_FDCAN_E0_STDID_SHIFT;
    }
    if ((f->flags & IG_CAN_FLAG_RTR) != 0u) {
        t0 |= IG_FDCAN_E0_RTR;
    }
    /* T1: no TX event (EFC 0), marker 0 */
    uint32_t t1 = (uint32_t)ig_fdcan_len_to_dlc(f->len) << IG_FDCAN_E1_DLC_SHIFT;
    if ((f->flags & IG_CAN_FLAG_FD) != 0u) {
        t1 |= IG_FDCAN_E1_FDF;
        if ((f->flags & IG_CAN_FLAG_BRS) != 0u) {
            t1 |= IG_FDCAN_E1_BRS;
        }
    }
    e[0] = t0;
    e[1] = t1;
    uint32_t words = ((uint32_t)f->len + 3u) / 4u;
    for (uint32_t w = 0u; w < words; w++) {
        uint32_t v = 0u;
        for (uint32_t b = 0u; b < 4u; b++) {
            uint32_t i = (4u * w) + b;
            if (i < f->len) {
                v |= (uint32_t)f->data[i] << (8u * b);
            }
        }
        e[2u + w] = v;
    }
}

static uint32_t service_tx(ig_fdcan *c)
{
    uint32_t q = c->regs->TXFQS;
    if ((q & IG_FDCAN_TXFQS_TFQF) != 0u) {
        return 0u;
    }
    uint32_t free_n = IG_FDCAN_TXFQS_TFFL(q);
    uint32_t pi = IG_FDCAN_TXFQS_PI(q);
    if ((free_n > IG_FDCAN_TX_ELEMS) || (pi >= IG_FDCAN_TX_ELEMS)) {
        return 0u; /* inconsistent status: send nothing rather than overwrite */
    }
    uint32_t add = 0u;
    /* FIFO mode fills the buffers consecutively from the put index */
    for (uint32_t k = 0u; (k < free_n) && (c->tx_tail != c->tx_head); k++) {
        uint32_t idx = (pi + k) % IG_FDCAN_TX_ELEMS;
#ifdef IG_FDCAN_CLASSIC_ONLY
        ig_can_frame f;
        ring_load(&f, &c->tx_ring[c->tx_tail & RING_MASK]);
        write_element(c->ram->tx_buffer[idx], &f);
#else
        write_element(c->ram->tx_buffer[idx], &c->tx_ring[c->tx_tail & RING_MASK]);
#endif
        c->tx_tail++;
        add |= 1u << idx;
    }
    if (add != 0u) {
        c->regs->TXBAR = add;
    }
    return IG_FDCAN_IR_TC | IG_FDCAN_IR_TFE;
}

/* ---- error state --------------------------------------------------------- */

static uint32_t service_errors(ig_fdcan *c)
{
    uint32_t psr = c->regs->PSR;
    uint32_t ecr = c->regs->ECR;
    uint8_t tec = IG_FDCAN_ECR_TEC(ecr);
    uint8_t rec = IG_FDCAN_ECR_REC(ecr);
    ig_hal_bus_state st = IG_HAL_BUS_ACTIVE;
    if ((psr & IG_FDCAN_PSR_BO) != 0u) {
        st = IG_HAL_BUS_OFF;
    } else if ((psr & IG_FDCAN_PSR_EP) != 0u) {
        st = IG_HAL_BUS_PASSIVE;
    } else if ((psr & IG_FDCAN_PSR_EW) != 0u) {
        st = IG_HAL_BUS_WARNING;
    } else {
        st = IG_HAL_BUS_ACTIVE;
    }
    /* in bus-off the TEC is above 255 and reads saturated */
    c->status.tx_error_count = (st == IG_HAL_BUS_OFF) ? 255u : tec;
    c->status.rx_error_count = (((ecr & IG_FDCAN_ECR_RP) != 0u) && (rec < 128u)) ? 128u : rec;
    if (st != c->state) {
        ig_hal_bus_state prev = c->state;
        uint32_t cls = IG_CAN_ERR_CRTL;
        uint8_t crtl = 0u;
        if (st == IG_HAL_BUS_OFF) {
            cls = IG_CAN_ERR_BUSOFF;
            c->status.bus_off_events++;
        } else if (st == IG_HAL_BUS_PASSIVE) {
            crtl = (c->status.tx_error_count >= 128u) ? IG_CAN_ERR_CRTL_TX_PASSIVE : 0u;
            crtl |= (c->status.rx_error_count >= 128u) ? IG_CAN_ERR_CRTL_RX_PASSIVE : 0u;
            crtl = (crtl == 0u) ? (uint8_t)(IG_CAN_ERR_CRTL_TX_PASSIVE | IG_CAN_ERR_CRTL_RX_PASSIVE) : crtl;
        } else if (st == IG_HAL_BUS_WARNING) {
            crtl = (c->status.tx_error_count >= 96u) ? IG_CAN_ERR_CRTL_TX_WARNING : 0u;
            crtl |= (c->status.rx_error_count >= 96u) ? IG_CAN_ERR_CRTL_RX_WARNING : 0u;
            crtl = (crtl == 0u) ? (uint8_t)(IG_CAN_ERR_CRTL_TX_WARNING | IG_CAN_ERR_CRTL_RX_WARNING) : crtl;
        } else {
            crtl = IG_CAN_ERR_CRTL_ACTIVE;
        }
        if ((prev == IG_HAL_BUS_OFF) && (st != IG_HAL_BUS_OFF)) {
            cls |= IG_CAN_ERR_RESTARTED;
            c->recovery_requested = false;
        }
        c->state = st;
        push_error_frame(c, cls, crtl);
    }
    if ((st == IG_HAL_BUS_OFF) && c->cfg.auto_recover && (!c->recovery_requested)) {
        /* the controller set INIT on bus-off; clearing it starts recovery */
        c->regs->CCCR &= ~(IG_FDCAN_CCCR_INIT | IG_FDCAN_CCCR_CCE);
        c->recovery_requested = true;
    }
    return IG_FDCAN_IR_EP | IG_FDCAN_IR_EW | IG_FDCAN_IR_BO;
}

void ig_fdcan_service(ig_fdcan *c)
{
    if ((c == NULL) || (!c->initialised)) {
        return;
    }
    uint32_t clear = service_errors(c);
    clear |= service_rx(c);
    if (c->state != IG_HAL_BUS_OFF) {
        clear |= service_tx(c);
    }
    c->regs->IR = clear; /* one write: the flags are write-1-to-clear */
}

/* ---- init ------------------------------------------------------------------ */

static bool config_valid(const ig_fdcan_config *cfg)
{
    bool ok = (cfg->kernel_hz > 0u) && (cfg->nominal_bps >= 10000u) && (cfg->nominal_bps <= 1000000u);
#ifdef IG_FDCAN_CLASSIC_ONLY
    ok = ok && (!cfg->fd); /* the rings keep 8 data bytes */
#endif
    ok = ok && (cfg->nominal_sample_permille >= 500u) && (cfg->nominal_sample_permille <= 950u);
    if (cfg->data_bps != 0u) {
        ok = ok && cfg->fd && (cfg->data_bps >= cfg->nominal_bps) && (cfg->data_bps <= 8000000u);
        ok = ok && (cfg->data_sample_permille >= 500u) && (cfg->data_sample_permille <= 950u);
    }
    return ok;
}

ig_status ig_fdcan_init(ig_fdcan *c, ig_fdcan_regs *regs, ig_fdcan_msgram *ram, const ig_fdcan_config *cfg)
{
    if ((c == NULL) || (regs == NULL) || (ram == NULL) || (cfg == NULL) || (!config_valid(cfg))) {
        return IG_E_ARG;
    }
    ig_fdcan_timing nt;
    ig_fdcan_timing dt = {1u, 1u, 1u, 1u};
    ig_status st = ig_fdcan_timing_compute(cfg->kernel_hz, cfg->nominal_bps, cfg->nominal_sample_permille,
                                           &ig_fdcan_nominal_limits, &nt);
    if ((st == IG_OK) && (cfg->data_bps != 0u)) {
        st = ig_fdcan_timing_compute(cfg->kernel_hz, cfg->data_bps, cfg->data_sample_permille,
                                     &ig_fdcan_data_limits, &dt);
    }
    if (st != IG_OK) {
        return st;
    }
    /* keep the hooks, reset the rest */
    void (*lk)(void *) = c->lock;
    void (*ulk)(void *) = c->unlock;
    void (*ph)(void *) = c->poll_hook;
    void *hctx = c->hook_ctx;
    uint32_t (*su)(void *) = c->stamp_us;
    void *sctx = c->stamp_ctx;
    uint8_t *raw = (uint8_t *)c;
    for (size_t i = 0u; i < sizeof(*c); i++) {
        raw[i] = 0u;
    }
    c->lock = lk;
    c->unlock = ulk;
    c->poll_hook = ph;
    c->hook_ctx = hctx;
    c->stamp_us = su;
    c->stamp_ctx = sctx;
    c->regs = regs;
    c->ram = ram;
    c->cfg = *cfg;
    c->state = IG_HAL_BUS_STOPPED;
    c->status.state = IG_HAL_BUS_STOPPED;

    st = enter_config(c);
    if (st != IG_OK) {
        return st;
    }
    volatile uint32_t *words = (volatile uint32_t *)(void *)ram; // cppcheck-suppress misra-c2012-11.5 ; the message RAM is cleared word by word, as the hardware sees it
    for (uint32_t i = 0u; i < (IG_FDCAN_MSGRAM_BYTES / 4u); i++) {
        words[i] = 0u;
    }
    regs->NBTP = IG_FDCAN_NBTP(nt.sjw, nt.prescaler, nt.tseg1, nt.tseg2);
    uint32_t cccr = IG_FDCAN_CCCR_INIT | IG_FDCAN_CCCR_CCE;
    if (cfg->fd) {
        cccr |= IG_FDCAN_CCCR_FDOE;
    }
    if (cfg->data_bps != 0u) {
        uint32_t dbtp = IG_FDCAN_DBTP(dt.sjw, dt.prescaler, dt.tseg1, dt.tseg2);
        /* TDC offset = the data-phase sample point in kernel clocks */
        uint32_t tdco = (1u + (uint32_t)dt.tseg1) * (uint32_t)dt.prescaler;
        if (tdco <= TDCO_MAX) {
            dbtp |= IG_FDCAN_DBTP_TDC;
            regs->TDCR = IG_FDCAN_TDCR(tdco, 0u);
        }
        regs->DBTP = dbtp;
        cccr |= IG_FDCAN_CCCR_BRSE;
    }
    regs->CCCR = cccr; /* DAR = 0: automatic retransmission on */
    regs->TXBC = 0u;   /* TFQM = 0: TX FIFO (send order kept) */
    regs->TSCC = IG_FDCAN_TSCC_INTERNAL;
    regs->RXGFC = IG_FDCAN_RXGFC_ANFS_REJECT | IG_FDCAN_RXGFC_ANFE_REJECT | IG_FDCAN_RXGFC_RRFS |
                  IG_FDCAN_RXGFC_RRFE | IG_FDCAN_RXGFC_LSS(0u) | IG_FDCAN_RXGFC_LSE(0u);
    regs->XIDAM = EXT_ID_MAX;
    regs->IR = 0xFFFFFFFFu;
    regs->ILS = 0u; /* every source on interrupt line 0 */
    regs->IE = IG_FDCAN_IR_RF0N | IG_FDCAN_IR_RF0L | IG_FDCAN_IR_RF1N | IG_FDCAN_IR_RF1L | IG_FDCAN_IR_TC |
               IG_FDCAN_IR_TFE | IG_FDCAN_IR_EP | IG_FDCAN_IR_EW | IG_FDCAN_IR_BO;
    regs->ILE = IG_FDCAN_ILE_EINT0;
    st = leave_config(c);
    if (st != IG_OK) {
        return st;
    }
    c->initialised = true;
    c->state = IG_HAL_BUS_ACTIVE;
    return IG_OK;
}

/* ---- HAL operations -------------------------------------------------------- */

ig_status ig_fdcan_send(void *ctx, const ig_can_frame *frame)
{
    ig_fdcan *c = (ig_fdcan *)ctx; // cppcheck-suppress misra-c2012-11.5 ; the HAL passes its context as void * (hal/ig_hal.h)
    if ((c == NULL) || (frame == NULL)) {
        return IG_E_ARG;
    }
    if (!c->initialised) {
        return IG_E_IO;
    }
    bool fd = (frame->flags & IG_CAN_FLAG_FD) != 0u;
    bool eff = (frame->flags & IG_CAN_FLAG_EFF) != 0u;
    bool bad = ((frame->flags & IG_CAN_FLAG_ERR) != 0u) || (fd && (!c->cfg.fd)) ||
               (((frame->flags & IG_CAN_FLAG_BRS) != 0u) && ((!fd) || (c->cfg.data_bps == 0u))) ||
               (((frame->flags & IG_CAN_FLAG_RTR) != 0u) && fd) || (frame->id > (eff ? EXT_ID_MAX : STD_ID_MAX)) ||
               (!ig_hal_can_len_valid(frame->len, fd));
    if (bad) {
        return IG_E_ARG;
    }
    ig_status st = IG_OK;
    lock(c);
    uint32_t clear = service_errors(c);
    if (c->state == IG_HAL_BUS_OFF) {
        st = IG_E_IO;
    } else if ((c->tx_head - c->tx_tail) >= IG_FDCAN_RING) {
        c->status.tx_full++;
        st = IG_E_FULL;
    } else {
        RING_STORE(&c->tx_ring[c->tx_head & RING_MASK], frame);
        c->tx_head++;
        clear |= service_tx(c);
    }
    c->regs->IR = clear;
    unlock(c);
    return st;
}

ig_status ig_fdcan_receive(void *ctx, ig_can_frame *frame)
{
    ig_fdcan *c = (ig_fdcan *)ctx; // cppcheck-suppress misra-c2012-11.5 ; the HAL passes its context as void * (hal/ig_hal.h)
    if ((c == NULL) || (frame == NULL)) {
        return IG_E_ARG;
    }
    if (!c->initialised) {
        return IG_E_IO;
    }
    ig_status st = IG_E_EMPTY;
    lock(c);
    ig_fdcan_service(c);
    if (c->rx_tail != c->rx_head) {
        RING_LOAD(frame, &c->rx_ring[c->rx_tail & RING_MASK]);
        c->rx_tail++;
        st = IG_OK;
    }
    unlock(c);
    return st;
}

ig_status ig_fdcan_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n)
{
    ig_fdcan *c = (ig_fdcan *)ctx; // cppcheck-suppress misra-c2012-11.5 ; the HAL passes its context as void * (hal/ig_hal.h)
    if ((c == NULL) || ((filters == NULL) && (n > 0u)) || (n > IG_HAL_MAX_FILTERS)) {
        return IG_E_ARG;
    }
    if (!c->initialised) {
        return IG_E_IO;
    }
    /* validate everything before touching the hardware (never half-applied) */
    uint32_t n_std = 0u;
    uint32_t n_ext = 0u;
    for (uint32_t i = 0u; i < n; i++) {
        uint32_t lim = filters[i].eff ? EXT_ID_MAX : STD_ID_MAX;
        if ((filters[i].id > lim) || (filters[i].mask > lim)) {
            return IG_E_ARG;
        }
        if (filters[i].eff) {
            n_ext++;
        } else {
            n_std++;
        }
    }
    if ((n_std > IG_FDCAN_STD_FILTERS) || (n_ext > IG_FDCAN_EXT_FILTERS)) {
        return IG_E_FULL;
    }
    lock(c);
    ig_status st = enter_config(c);
    if (st == IG_OK) {
        uint32_t s = 0u;
        uint32_t e = 0u;
        for (uint32_t i = 0u; i < IG_FDCAN_STD_FILTERS; i++) {
            c->ram->std_filter[i] = 0u; /* SFT/SFEC 0: disabled */
        }
        for (uint32_t i = 0u; i < IG_FDCAN_EXT_FILTERS; i++) {
            c->ram->ext_filter[i][0] = 0u;
            c->ram->ext_filter[i][1] = 0u;
        }
        for (uint32_t i = 0u; i < n; i++) {
            if (filters[i].eff) {
                c->ram->ext_filter[e][0] = IG_FDCAN_EFE_FIFO1 | filters[i].id;
                c->ram->ext_filter[e][1] = IG_FDCAN_EFE_CLASSIC | filters[i].mask;
                e++;
            } else {
                c->ram->std_filter[s] = IG_FDCAN_SFE_CLASSIC | IG_FDCAN_SFE_FIFO0 | (filters[i].id << 16) |
                                        filters[i].mask;
                s++;
            }
        }
        c->regs->RXGFC = IG_FDCAN_RXGFC_ANFS_REJECT | IG_FDCAN_RXGFC_ANFE_REJECT | IG_FDCAN_RXGFC_RRFS |
                         IG_FDCAN_RXGFC_RRFE | IG_FDCAN_RXGFC_LSS(s) | IG_FDCAN_RXGFC_LSE(e);
        c->n_std_filters = (uint8_t)s;
        c->n_ext_filters = (uint8_t)e;
        st = leave_config(c);
    }
    unlock(c);
    return st;
}

ig_status ig_fdcan_get_status(void *ctx, ig_hal_can_status *status)
{
    ig_fdcan *c = (ig_fdcan *)ctx; // cppcheck-suppress misra-c2012-11.5 ; the HAL passes its context as void * (hal/ig_hal.h)
    if ((c == NULL) || (status == NULL)) {
        return IG_E_ARG;
    }
    lock(c);
    if (c->initialised) {
        c->regs->IR = service_errors(c);
    }
    *status = c->status;
    status->state = c->initialised ? c->state : IG_HAL_BUS_STOPPED;
    status->fd_enabled = c->initialised && c->cfg.fd;
    unlock(c);
    return IG_OK;
}
