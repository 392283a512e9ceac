/* The STM32G4 FDCAN driver (hal/stm32g4/ig_fdcan.c) against a fake register
 * block and a fake message RAM in host memory. The test plays the hardware:
 * it sets the status registers (RXFnS, TXFQS, PSR, ECR, CCCR) and message RAM
 * elements the way RM0440 describes the controller doing it, and checks what
 * the driver writes. Expected register values are built here independently
 * from RM0440's field positions (ig_fdcan_regs.h names them; the layouts
 * restated at each check), never copied from the driver's output. */
#include "hal/ig_hal.h"
#include "hal/stm32g4/ig_fdcan.h"
#include "tests/harness/ig_test.h"

#include <stddef.h>
#include <string.h>

/* The harness's comparison macros evaluate their arguments twice: calls
 * with side effects go through CHECK_ST. */
#define CHECK_ST(call, want)                  \
    do {                                      \
        ig_status st_ = (call);               \
        IG_CHECK_EQ_INT(st_, (want));         \
    } while (0)

static ig_fdcan_regs regs;
static ig_fdcan_msgram ram;
static ig_fdcan drv;

/* ---- the fake hardware -------------------------------------------------- */
typedef struct {
    int polls;
    int stuck_init;       /* 1: INIT never reads 1 (a dead peripheral clock) */
    uint32_t nbtp_at_first_poll;
    uint32_t cccr_at_first_poll;
    uint32_t nbtp_at_last_poll;
    uint32_t cccr_at_last_poll;
} fake_hw;
static fake_hw hw;

static void hw_poll(void *ctx)
{
    fake_hw *h = (fake_hw *)ctx;
    if (h->polls == 0) {
        h->nbtp_at_first_poll = regs.NBTP;
        h->cccr_at_first_poll = regs.CCCR;
    }
    h->nbtp_at_last_poll = regs.NBTP;
    h->cccr_at_last_poll = regs.CCCR;
    h->polls++;
    if (h->stuck_init) {
        regs.CCCR &= ~IG_FDCAN_CCCR_INIT;
    }
}

static uint32_t stamp_value;
static uint32_t fake_stamp(void *ctx)
{
    (void)ctx;
    return stamp_value;
}

static void reset_hw(void)
{
    memset(&regs, 0, sizeof regs);
    memset(&ram, 0xA5, sizeof ram); /* garbage the driver must clear */
    memset(&drv, 0, sizeof drv);
    memset(&hw, 0, sizeof hw);
    regs.CCCR = IG_FDCAN_CCCR_INIT; /* reset value: INIT = 1 (RM0440 CCCR) */
    regs.NBTP = 0x06000A03u;        /* reset value of NBTP (RM0440) */
    regs.TXFQS = 3u;                /* 3 free TX buffers, put index 0 */
    drv.poll_hook = hw_poll;
    drv.hook_ctx = &hw;
    drv.stamp_us = fake_stamp;
}

static ig_fdcan_config cfg_classic_1m(void)
{
    ig_fdcan_config c = {170000000u, 1000000u, 800u, 0u, 0u, false, true};
    return c;
}

static ig_fdcan_config cfg_fd_500k_5m(void)
{
    ig_fdcan_config c = {170000000u, 500000u, 800u, 5000000u, 750u, true, true};
    return c;
}

static int init_ok(ig_fdcan_config cfg)
{
    reset_hw();
    return ig_fdcan_init(&drv, &regs, &ram, &cfg) == IG_OK;
}

/* ---- layout --------------------------------------------------------------- */
static void test_register_offsets_match_rm0440(void)
{
    /* RM0440 FDCAN register map */
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, DBTP), 0x00Cu);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, CCCR), 0x018u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, NBTP), 0x01Cu);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, TSCC), 0x020u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, ECR), 0x040u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, PSR), 0x044u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, TDCR), 0x048u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, IR), 0x050u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, IE), 0x054u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, ILE), 0x05Cu);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, RXGFC), 0x080u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, XIDAM), 0x084u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, RXF0S), 0x090u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, RXF0A), 0x094u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, RXF1S), 0x098u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, RXF1A), 0x09Cu);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, TXBC), 0x0C0u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, TXFQS), 0x0C4u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, TXBAR), 0x0CCu);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, TXEFA), 0x0E8u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_regs, CKDIV), 0x100u);
    /* RM0440 message RAM: 28 x 1 + 8 x 2 words of filters, 2 x 3 x 18 words
     * of RX FIFOs, 3 x 2 words of TX events, 3 x 18 words of TX buffers */
    IG_CHECK_EQ_U(offsetof(ig_fdcan_msgram, ext_filter), 4u * 28u);
    IG_CHECK_EQ_U(offsetof(ig_fdcan_msgram, rx_fifo0), 4u * (28u + 16u));
    IG_CHECK_EQ_U(offsetof(ig_fdcan_msgram, rx_fifo1), 4u * (28u + 16u + 54u));
    IG_CHECK_EQ_U(offsetof(ig_fdcan_msgram, tx_event), 4u * (28u + 16u + 108u));
    IG_CHECK_EQ_U(offsetof(ig_fdcan_msgram, tx_buffer), 4u * (28u + 16u + 108u + 6u));
    IG_CHECK_EQ_U(sizeof(ig_fdcan_msgram), 4u * 212u);
}

/* ---- bit timing ----------------------------------------------------------- */

/* Independent brute force: the smallest achievable |sample point error|
 * over every prescaler and segment split with the exact bit rate. */
static double best_sample_error(uint32_t f, uint32_t bps, double sp, const ig_fdcan_timing_limits *l)
{
    double best = 1e9;
    for (uint32_t p = 1; p <= l->prescaler_max; p++) {
        if (f % (p * bps) != 0u) {
            continue;
        }
        uint32_t n = f / (p * bps);
        for (uint32_t t1 = l->tseg1_min; t1 <= l->tseg1_max; t1++) {
            if (n < 1u + t1 + l->tseg2_min || n > 1u + t1 + l->tseg2_max) {
                continue;
            }
            double e = (double)(1u + t1) / n - sp;
            e = e < 0 ? -e : e;
            if (e < best) {
                best = e;
            }
        }
    }
    return best;
}

static void check_timing(uint32_t f, uint32_t bps, uint16_t sp, const ig_fdcan_timing_limits *l)
{
    ig_fdcan_timing t;
    CHECK_ST(ig_fdcan_timing_compute(f, bps, sp, l, &t), IG_OK);
    uint32_t n = 1u + t.tseg1 + t.tseg2;
    /* exact bit rate: f = prescaler * n * bps */
    IG_CHECK_EQ_U((uint64_t)t.prescaler * n * bps, f);
    IG_CHECK(t.prescaler >= 1 && t.prescaler <= l->prescaler_max);
    IG_CHECK(t.tseg1 >= l->tseg1_min && t.tseg1 <= l->tseg1_max);
    IG_CHECK(t.tseg2 >= l->tseg2_min && t.tseg2 <= l->tseg2_max);
    IG_CHECK(t.sjw >= 1 && t.sjw <= t.tseg2 && t.sjw <= l->sjw_max);
    double got = (double)(1u + t.tseg1) / n - sp / 1000.0;
    got = got < 0 ? -got : got;
    /* as close as any split can be (to the rounding of ppm arithmetic) */
    IG_CHECK_LE(got, best_sample_error(f, bps, sp / 1000.0, l) + 2e-6);
}

static void test_bit_timing_170mhz(void)
{
    check_timing(170000000u, 500000u, 800u, &ig_fdcan_nominal_limits);
    check_timing(170000000u, 1000000u, 800u, &ig_fdcan_nominal_limits);
    check_timing(170000000u, 1000000u, 875u, &ig_fdcan_nominal_limits);
    check_timing(170000000u, 250000u, 875u, &ig_fdcan_nominal_limits);
    check_timing(170000000u, 2000000u, 750u, &ig_fdcan_data_limits);
    check_timing(170000000u, 5000000u, 750u, &ig_fdcan_data_limits);
    check_timing(160000000u, 8000000u, 700u, &ig_fdcan_data_limits);
    check_timing(80000000u, 1000000u, 800u, &ig_fdcan_nominal_limits);
}

static void test_bit_timing_refuses_inexact_rates(void)
{
    ig_fdcan_timing t;
    /* 170 MHz / 3 Mbit/s is not an integer number of kernel clocks */
    CHECK_ST(ig_fdcan_timing_compute(170000000u, 3000000u, 750u, &ig_fdcan_data_limits, &t), IG_E_RANGE);
    CHECK_ST(ig_fdcan_timing_compute(0u, 500000u, 800u, &ig_fdcan_nominal_limits, &t), IG_E_ARG);
    CHECK_ST(ig_fdcan_timing_compute(170000000u, 500000u, 1000u, &ig_fdcan_nominal_limits, &t), IG_E_ARG);
    CHECK_ST(ig_fdcan_timing_compute(170000000u, 500000u, 800u, NULL, &t), IG_E_ARG);
    /* init refuses a data rate it cannot make exactly */
    ig_fdcan_config c = cfg_fd_500k_5m();
    c.data_bps = 3000000u;
    reset_hw();
    CHECK_ST(ig_fdcan_init(&drv, &regs, &ram, &c), IG_E_RANGE);
}

/* ---- init ------------------------------------------------------------------ */
static void test_init_classic_sequence_and_registers(void)
{
    reset_hw();
    ig_fdcan_config c = cfg_classic_1m();
    CHECK_ST(ig_fdcan_init(&drv, &regs, &ram, &c), IG_OK);
    /* the first wait (for INIT) saw INIT requested and NBTP untouched; the
     * last wait (leaving INIT) saw NBTP programmed and INIT/CCE released */
    IG_CHECK(hw.polls >= 2);
    IG_CHECK((hw.cccr_at_first_poll & IG_FDCAN_CCCR_INIT) != 0u);
    IG_CHECK_EQ_U(hw.nbtp_at_first_poll, 0x06000A03u);
    IG_CHECK((hw.cccr_at_last_poll & (IG_FDCAN_CCCR_INIT | IG_FDCAN_CCCR_CCE)) == 0u);
    IG_CHECK_EQ_U(hw.nbtp_at_last_poll, regs.NBTP);
    /* CCCR: running (INIT 0, CCE 0), classic (FDOE 0, BRSE 0), DAR 0 */
    IG_CHECK_EQ_U(regs.CCCR & (IG_FDCAN_CCCR_INIT | IG_FDCAN_CCCR_CCE | IG_FDCAN_CCCR_FDOE | IG_FDCAN_CCCR_BRSE |
                               IG_FDCAN_CCCR_DAR),
                  0u);
    /* NBTP decodes (NSJW 31:25, NBRP 24:16, NTSEG1 15:8, NTSEG2 6:0, each
     * minus one) to a 1 Mbit/s timing at 170 MHz */
    uint32_t brp = ((regs.NBTP >> 16) & 0x1FFu) + 1u;
    uint32_t t1 = ((regs.NBTP >> 8) & 0xFFu) + 1u;
    uint32_t t2 = (regs.NBTP & 0x7Fu) + 1u;
    uint32_t sjw = ((regs.NBTP >> 25) & 0x7Fu) + 1u;
    IG_CHECK_EQ_U(brp * (1u + t1 + t2) * 1000000u, 170000000u);
    IG_CHECK_NEAR((double)(1u + t1) / (1u + t1 + t2), 0.8, 0.01);
    IG_CHECK(sjw <= t2);
    /* message RAM cleared */
    const uint32_t *w = (const uint32_t *)(const void *)&ram;
    uint32_t nonzero = 0;
    for (size_t i = 0; i < sizeof ram / 4u; i++) {
        nonzero += (w[i] != 0u);
    }
    IG_CHECK_EQ_U(nonzero, 0u);
    /* RXGFC: reject non-matching std (ANFS 5:4 = 2) and ext (ANFE 3:2 = 2),
     * reject remote (RRFS 1, RRFE 0), no filters (LSS 20:16, LSE 27:24 = 0) */
    IG_CHECK_EQ_U(regs.RXGFC, (2u << 4) | (2u << 2) | 2u | 1u);
    IG_CHECK_EQ_U(regs.TXBC & (1u << 24), 0u); /* TFQM 0: FIFO */
    IG_CHECK_EQ_U(regs.TSCC & 3u, 1u);         /* internal timestamp counter */
    /* interrupts: RF0N 0, RF0L 2, RF1N 3, RF1L 5, TC 7, TFE 9, EP 17, EW 18, BO 19 on line 0 */
    IG_CHECK_EQ_U(regs.IE, (1u << 0) | (1u << 2) | (1u << 3) | (1u << 5) | (1u << 7) | (1u << 9) | (1u << 17) |
                               (1u << 18) | (1u << 19));
    IG_CHECK_EQ_U(regs.ILS, 0u);
    IG_CHECK_EQ_U(regs.ILE & 1u, 1u);
    ig_hal_can_status st;
    CHECK_ST(ig_fdcan_get_status(&drv, &st), IG_OK);
    IG_CHECK_EQ_INT(st.state, IG_HAL_BUS_ACTIVE);
    IG_CHECK(!st.fd_enabled);
}

static void test_init_fd_data_phase_and_tdc(void)
{
    IG_CHECK(init_ok(cfg_fd_500k_5m()));
    IG_CHECK((regs.CCCR & IG_FDCAN_CCCR_FDOE) != 0u);
    IG_CHECK((regs.CCCR & IG_FDCAN_CCCR_BRSE) != 0u);
    /* DBTP: DBRP 20:16, DTSEG1 12:8, DTSEG2 7:4, DSJW 3:0 (minus one), TDC 23 */
    uint32_t brp = ((regs.DBTP >> 16) & 0x1Fu) + 1u;
    uint32_t t1 = ((regs.DBTP >> 8) & 0x1Fu) + 1u;
    uint32_t t2 = ((regs.DBTP >> 4) & 0xFu) + 1u;
    IG_CHECK_EQ_U(brp * (1u + t1 + t2) * 5000000u, 170000000u);
    IG_CHECK_NEAR((double)(1u + t1) / (1u + t1 + t2), 0.75, 0.05);
    IG_CHECK((regs.DBTP & (1u << 23)) != 0u);
    /* TDCO (14:8) = the data sample point in kernel clocks */
    IG_CHECK_EQ_U((regs.TDCR >> 8) & 0x7Fu, (1u + t1) * brp);
    uint32_t nbrp = ((regs.NBTP >> 16) & 0x1FFu) + 1u;
    uint32_t nt1 = ((regs.NBTP >> 8) & 0xFFu) + 1u;
    uint32_t nt2 = (regs.NBTP & 0x7Fu) + 1u;
    IG_CHECK_EQ_U(nbrp * (1u + nt1 + nt2) * 500000u, 170000000u);
    ig_hal_can_status st;
    CHECK_ST(ig_fdcan_get_status(&drv, &st), IG_OK);
    IG_CHECK(st.fd_enabled);
}

static void test_init_timeout_leaves_controller_off_bus(void)
{
    reset_hw();
    hw.stuck_init = 1;
    regs.CCCR = 0u;
    ig_fdcan_config c = cfg_classic_1m();
    CHECK_ST(ig_fdcan_init(&drv, &regs, &ram, &c), IG_E_TIMEOUT);
    IG_CHECK_EQ_INT(hw.polls, (int)IG_FDCAN_INIT_POLLS);
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_IO);
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_E_IO);
    ig_hal_can_status st;
    CHECK_ST(ig_fdcan_get_status(&drv, &st), IG_OK);
    IG_CHECK_EQ_INT(st.state, IG_HAL_BUS_STOPPED);
}

static void test_init_refuses_bad_config(void)
{
    ig_fdcan_config c = cfg_classic_1m();
    reset_hw();
    CHECK_ST(ig_fdcan_init(NULL, &regs, &ram, &c), IG_E_ARG);
    CHECK_ST(ig_fdcan_init(&drv, NULL, &ram, &c), IG_E_ARG);
    c.nominal_bps = 2000000u; /* beyond classic CAN */
    CHECK_ST(ig_fdcan_init(&drv, &regs, &ram, &c), IG_E_ARG);
    c = cfg_classic_1m();
    c.data_bps = 5000000u; /* a data phase without FD */
    CHECK_ST(ig_fdcan_init(&drv, &regs, &ram, &c), IG_E_ARG);
    /* nothing was written: NBTP still at its reset value */
    IG_CHECK_EQ_U(regs.NBTP, 0x06000A03u);
}

/* ---- transmission ----------------------------------------------------------- */
static ig_can_frame frame(uint32_t id, uint8_t len, uint8_t flags)
{
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = len;
    f.flags = flags;
    for (uint8_t i = 0; i < len; i++) {
        f.data[i] = (uint8_t)(0x10u + i);
    }
    return f;
}

static uint32_t le_word(const ig_can_frame *f, unsigned w)
{
    uint32_t v = 0;
    for (unsigned b = 0; b < 4; b++) {
        v |= (uint32_t)f->data[4 * w + b] << (8 * b);
    }
    return v;
}

static void test_send_classic_standard_frame(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    ig_can_frame f = frame(0x123u, 8u, 0u);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_OK);
    /* T0: standard id in 28:18; T1: DLC 19:16, FDF 21 = 0, BRS 20 = 0 */
    IG_CHECK_EQ_U(ram.tx_buffer[0][0], 0x123u << 18);
    IG_CHECK_EQ_U(ram.tx_buffer[0][1], 8u << 16);
    IG_CHECK_EQ_U(ram.tx_buffer[0][2], le_word(&f, 0));
    IG_CHECK_EQ_U(ram.tx_buffer[0][3], le_word(&f, 1));
    IG_CHECK_EQ_U(regs.TXBAR, 1u);
}

static void test_send_fd_extended_frame_with_brs(void)
{
    IG_CHECK(init_ok(cfg_fd_500k_5m()));
    regs.TXFQS = 3u | (2u << 16); /* put index 2 */
    ig_can_frame f = frame(0x1ABCDEF0u, 12u, IG_CAN_FLAG_EFF | IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_OK);
    /* XTD 30 + 29-bit id; FDF 21, BRS 20, DLC 9 = 12 bytes */
    IG_CHECK_EQ_U(ram.tx_buffer[2][0], (1u << 30) | 0x1ABCDEF0u);
    IG_CHECK_EQ_U(ram.tx_buffer[2][1], (1u << 21) | (1u << 20) | (9u << 16));
    for (unsigned w = 0; w < 3; w++) {
        IG_CHECK_EQ_U(ram.tx_buffer[2][2 + w], le_word(&f, w));
    }
    IG_CHECK_EQ_U(regs.TXBAR, 1u << 2);
    /* 64-byte frame: DLC 15, 16 data words */
    regs.TXFQS = 3u;
    ig_can_frame g = frame(0x7FFu, 64u, IG_CAN_FLAG_FD);
    CHECK_ST(ig_fdcan_send(&drv, &g), IG_OK);
    IG_CHECK_EQ_U(ram.tx_buffer[0][1], (1u << 21) | (15u << 16));
    IG_CHECK_EQ_U(ram.tx_buffer[0][17], le_word(&g, 15));
}

static void test_send_queues_when_hardware_fifo_full(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    regs.TXFQS = 1u << 21; /* TFQF: full */
    for (uint32_t i = 0; i < IG_FDCAN_RING; i++) {
        ig_can_frame f = frame(0x100u + i, 1u, 0u);
        CHECK_ST(ig_fdcan_send(&drv, &f), IG_OK);
    }
    IG_CHECK_EQ_U(regs.TXBAR, 0u);
    ig_can_frame extra = frame(0x200u, 1u, 0u);
    CHECK_ST(ig_fdcan_send(&drv, &extra), IG_E_FULL);
    ig_hal_can_status st;
    ig_fdcan_get_status(&drv, &st);
    IG_CHECK_EQ_U(st.tx_full, 1u);
    /* the hardware frees its 3 buffers, put index 1: the oldest 3 go, in order */
    regs.TXFQS = 3u | (1u << 16);
    ig_fdcan_service(&drv);
    IG_CHECK_EQ_U(regs.TXBAR, 0x7u);
    IG_CHECK_EQ_U(ram.tx_buffer[1][0], 0x100u << 18);
    IG_CHECK_EQ_U(ram.tx_buffer[2][0], 0x101u << 18);
    IG_CHECK_EQ_U(ram.tx_buffer[0][0], 0x102u << 18);
}

static void test_send_refuses_bad_frames(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    ig_can_frame f = frame(0x123u, 8u, IG_CAN_FLAG_FD);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* FD while classic */
    f = frame(0x123u, 9u, 0u);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* classic len 9 */
    f = frame(0x800u, 1u, 0u);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* 12-bit standard id */
    f = frame(0x20000000u, 1u, IG_CAN_FLAG_EFF);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* 30-bit id */
    f = frame(0x1u, 8u, IG_CAN_FLAG_ERR);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG);
    IG_CHECK(init_ok(cfg_fd_500k_5m()));
    f = frame(0x123u, 13u, IG_CAN_FLAG_FD);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* not an FD length */
    f = frame(0x123u, 0u, IG_CAN_FLAG_FD | IG_CAN_FLAG_RTR);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* no remote frames in FD */
    f = frame(0x123u, 8u, IG_CAN_FLAG_BRS);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* BRS on a classic frame */
    ig_fdcan_config c = cfg_fd_500k_5m();
    c.data_bps = 0u;
    IG_CHECK(init_ok(c));
    f = frame(0x123u, 8u, IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
    CHECK_ST(ig_fdcan_send(&drv, &f), IG_E_ARG); /* BRS with no data phase */
    IG_CHECK_EQ_U(regs.TXBAR, 0u);
    CHECK_ST(ig_fdcan_send(NULL, &f), IG_E_ARG);
}

/* ---- reception -------------------------------------------------------------- */
static void put_rx(volatile uint32_t *e, uint32_t r0, uint32_t r1, const uint8_t *data, unsigned len)
{
    e[0] = r0;
    e[1] = r1;
    for (unsigned w = 0; w < 16; w++) {
        uint32_t v = 0;
        for (unsigned b = 0; b < 4; b++) {
            unsigned i = 4 * w + b;
            v |= (uint32_t)(i < len ? data[i] : 0xEEu) << (8 * b);
        }
        e[2 + w] = v;
    }
}

static void test_receive_classic_from_fifo0(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    const uint8_t d[3] = {0xDE, 0xAD, 0x42};
    put_rx(ram.rx_fifo0[1], 0x321u << 18, (3u << 16) | 77u, d, 3);
    regs.RXF0S = 1u | (1u << 8); /* fill level 1, get index 1 */
    stamp_value = 123456u;
    ig_can_frame f;
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x321u);
    IG_CHECK_EQ_U(f.len, 3u);
    IG_CHECK_EQ_U(f.flags, 0u);
    IG_CHECK_EQ_U(f.data[0], 0xDEu);
    IG_CHECK_EQ_U(f.data[2], 0x42u);
    IG_CHECK_EQ_U(f.data[3], 0u); /* beyond len: zero, not the RAM's garbage */
    IG_CHECK_EQ_U(f.rx_time_us, 123456u);
    IG_CHECK_EQ_U(regs.RXF0A, 1u); /* acknowledged element 1 */
    regs.RXF0S = 0u;
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_E_EMPTY);
    /* a classic frame with DLC 12 carries 8 bytes (ISO 11898-1) */
    put_rx(ram.rx_fifo0[2], 0x10u << 18, 12u << 16, d, 3);
    regs.RXF0S = 1u | (2u << 8);
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
    IG_CHECK_EQ_U(f.len, 8u);
}

static void test_receive_fd_extended_from_fifo1(void)
{
    IG_CHECK(init_ok(cfg_fd_500k_5m()));
    uint8_t d[64];
    for (unsigned i = 0; i < 64; i++) {
        d[i] = (uint8_t)(3u * i + 1u);
    }
    put_rx(ram.rx_fifo1[0], (1u << 30) | (1u << 31) | 0x1234567u, (1u << 21) | (1u << 20) | (15u << 16), d, 64);
    regs.RXF1S = 1u;
    ig_can_frame f;
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x1234567u);
    IG_CHECK_EQ_U(f.flags, IG_CAN_FLAG_EFF | IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS | IG_CAN_FLAG_ESI);
    IG_CHECK_EQ_U(f.len, 64u);
    IG_CHECK(memcmp(f.data, d, 64) == 0);
    IG_CHECK_EQ_U(regs.RXF1A, 0u);
}

static void test_receive_merges_fifos_by_timestamp(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    const uint8_t d[1] = {1};
    /* FIFO 0 holds a frame stamped 0xFFF0, FIFO 1 one stamped 0x0010: the
     * timestamp counter wrapped in between, FIFO 0's is older */
    put_rx(ram.rx_fifo0[0], 0x100u << 18, (1u << 16) | 0xFFF0u, d, 1);
    put_rx(ram.rx_fifo0[1], 0x101u << 18, (1u << 16) | 0x0020u, d, 1);
    put_rx(ram.rx_fifo1[0], (1u << 30) | 0x200u, (1u << 16) | 0x0010u, d, 1);
    regs.RXF0S = 2u;
    regs.RXF1S = 1u;
    ig_can_frame f;
    uint32_t order[3];
    for (int i = 0; i < 3; i++) {
        CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
        order[i] = f.id;
        regs.RXF0S = 0u;
        regs.RXF1S = 0u;
    }
    IG_CHECK_EQ_U(order[0], 0x100u);
    IG_CHECK_EQ_U(order[1], 0x200u);
    IG_CHECK_EQ_U(order[2], 0x101u);
    IG_CHECK_EQ_U(regs.RXF0A, 1u);
}

static void test_receive_reports_lost_frames(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    regs.RXF0S = 1u << 25; /* RF0L: the hardware lost a frame */
    ig_can_frame f;
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
    IG_CHECK((f.flags & IG_CAN_FLAG_ERR) != 0u);
    IG_CHECK((f.id & IG_CAN_ERR_CRTL) != 0u);
    IG_CHECK((f.data[1] & IG_CAN_ERR_CRTL_RX_OVERFLOW) != 0u);
    IG_CHECK((regs.IR & IG_FDCAN_IR_RF0L) != 0u); /* cleared by writing 1 */
    ig_hal_can_status st;
    ig_fdcan_get_status(&drv, &st);
    IG_CHECK_EQ_U(st.rx_overflows, 1u);
    /* the software ring overflows: 40 frames, nobody reading */
    regs.RXF0S = 0u;
    const uint8_t d[1] = {9};
    for (int i = 0; i < 40; i++) {
        put_rx(ram.rx_fifo0[0], (uint32_t)i << 18, 1u << 16, d, 1);
        regs.RXF0S = 1u;
        ig_fdcan_service(&drv);
    }
    ig_fdcan_get_status(&drv, &st);
    IG_CHECK_EQ_U(st.rx_overflows, 1u + (40u - IG_FDCAN_RING));
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0u); /* the oldest are kept, the newest dropped */
}

/* ---- filters ---------------------------------------------------------------- */
static void test_filters_written_as_classic_id_mask(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    ig_hal_can_filter fl[3] = {{0x180u, 0x7F0u, false}, {0x701u, 0x7FFu, false}, {0x18FF0000u, 0x1FFF0000u, true}};
    CHECK_ST(ig_fdcan_set_filters(&drv, fl, 3), IG_OK);
    /* SFE: SFT 31:30 = 2 (classic), SFEC 29:27 = 1 (FIFO 0), SFID1 26:16, SFID2 10:0 */
    IG_CHECK_EQ_U(ram.std_filter[0], (2u << 30) | (1u << 27) | (0x180u << 16) | 0x7F0u);
    IG_CHECK_EQ_U(ram.std_filter[1], (2u << 30) | (1u << 27) | (0x701u << 16) | 0x7FFu);
    IG_CHECK_EQ_U(ram.std_filter[2], 0u);
    /* EFE: F0 EFEC 31:29 = 2 (FIFO 1) + EFID1; F1 EFT 31:30 = 2 (classic) + EFID2 */
    IG_CHECK_EQ_U(ram.ext_filter[0][0], (2u << 29) | 0x18FF0000u);
    IG_CHECK_EQ_U(ram.ext_filter[0][1], (2u << 30) | 0x1FFF0000u);
    IG_CHECK_EQ_U((regs.RXGFC >> 16) & 0x1Fu, 2u); /* LSS */
    IG_CHECK_EQ_U((regs.RXGFC >> 24) & 0xFu, 1u);  /* LSE */
    IG_CHECK_EQ_U(regs.RXGFC & 0x3Fu, (2u << 4) | (2u << 2) | 3u);
    IG_CHECK_EQ_U(regs.CCCR & (IG_FDCAN_CCCR_INIT | IG_FDCAN_CCCR_CCE), 0u);
    /* zero filters: accept nothing */
    CHECK_ST(ig_fdcan_set_filters(&drv, NULL, 0), IG_OK);
    IG_CHECK_EQ_U(ram.std_filter[0], 0u);
    IG_CHECK_EQ_U(regs.RXGFC & 0x0FFF0000u, 0u);
}

static void test_filters_never_half_applied(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    ig_hal_can_filter one = {0x100u, 0x7FFu, false};
    CHECK_ST(ig_fdcan_set_filters(&drv, &one, 1), IG_OK);
    uint32_t before = ram.std_filter[0];
    uint32_t rxgfc = regs.RXGFC;
    ig_hal_can_filter many[29];
    for (unsigned i = 0; i < 29; i++) {
        many[i].id = i;
        many[i].mask = 0x7FFu;
        many[i].eff = false;
    }
    CHECK_ST(ig_fdcan_set_filters(&drv, many, 29), IG_E_FULL); /* 28 standard elements */
    many[5].id = 0x800u;
    CHECK_ST(ig_fdcan_set_filters(&drv, many, 10), IG_E_ARG);
    IG_CHECK_EQ_U(ram.std_filter[0], before);
    IG_CHECK_EQ_U(ram.std_filter[1], 0u);
    IG_CHECK_EQ_U(regs.RXGFC, rxgfc);
    CHECK_ST(ig_fdcan_set_filters(&drv, many, 28), IG_E_ARG); /* still the bad id */
    many[5].id = 5u;
    CHECK_ST(ig_fdcan_set_filters(&drv, many, 28), IG_OK);
    IG_CHECK_EQ_U((regs.RXGFC >> 16) & 0x1Fu, 28u);
}

/* ---- error state -------------------------------------------------------------- */
static ig_hal_bus_state next_error_state(ig_hal_bus_state prev, ig_can_frame *f)
{
    CHECK_ST(ig_fdcan_receive(&drv, f), IG_OK);
    IG_CHECK((f->flags & IG_CAN_FLAG_ERR) != 0u);
    IG_CHECK((f->id & IG_CAN_ERR_CNT) != 0u);
    return ig_hal_bus_state_from_error_frame(f, prev);
}

static void test_error_states_and_bus_off_recovery(void)
{
    IG_CHECK(init_ok(cfg_classic_1m()));
    ig_can_frame f;
    ig_hal_bus_state seen = IG_HAL_BUS_ACTIVE;
    ig_hal_can_status st;
    /* warning: TEC 100 (ECR 7:0) */
    regs.ECR = 100u;
    regs.PSR = IG_FDCAN_PSR_EW;
    seen = next_error_state(seen, &f);
    IG_CHECK_EQ_INT(seen, IG_HAL_BUS_WARNING);
    IG_CHECK((f.data[1] & IG_CAN_ERR_CRTL_TX_WARNING) != 0u);
    IG_CHECK_EQ_U(f.data[6], 100u);
    /* passive: REC 130 (ECR 14:8) */
    regs.ECR = 20u | (127u << 8) | (1u << 15);
    regs.PSR = IG_FDCAN_PSR_EW | IG_FDCAN_PSR_EP;
    seen = next_error_state(seen, &f);
    IG_CHECK_EQ_INT(seen, IG_HAL_BUS_PASSIVE);
    IG_CHECK((f.data[1] & IG_CAN_ERR_CRTL_RX_PASSIVE) != 0u);
    IG_CHECK_EQ_U(f.data[7], 128u); /* RP: the REC is at least 128 */
    /* bus-off: the controller sets INIT itself (RM0440) */
    regs.PSR = IG_FDCAN_PSR_BO | IG_FDCAN_PSR_EP | IG_FDCAN_PSR_EW;
    regs.CCCR |= IG_FDCAN_CCCR_INIT;
    seen = next_error_state(seen, &f);
    IG_CHECK_EQ_INT(seen, IG_HAL_BUS_OFF);
    IG_CHECK((f.id & IG_CAN_ERR_BUSOFF) != 0u);
    IG_CHECK_EQ_U(regs.CCCR & IG_FDCAN_CCCR_INIT, 0u); /* recovery started */
    ig_can_frame tx = frame(0x10u, 1u, 0u);
    CHECK_ST(ig_fdcan_send(&drv, &tx), IG_E_IO);
    CHECK_ST(ig_fdcan_get_status(&drv, &st), IG_OK);
    IG_CHECK_EQ_INT(st.state, IG_HAL_BUS_OFF);
    IG_CHECK_EQ_U(st.bus_off_events, 1u);
    IG_CHECK_EQ_U(st.tx_error_count, 255u);
    /* still bus-off: no second recovery request, no new error frame */
    regs.CCCR |= IG_FDCAN_CCCR_INIT;
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_E_EMPTY);
    IG_CHECK((regs.CCCR & IG_FDCAN_CCCR_INIT) != 0u);
    /* recovered */
    regs.CCCR &= ~IG_FDCAN_CCCR_INIT;
    regs.PSR = 0u;
    regs.ECR = 0u;
    seen = next_error_state(seen, &f);
    IG_CHECK_EQ_INT(seen, IG_HAL_BUS_ACTIVE);
    IG_CHECK((f.id & IG_CAN_ERR_RESTARTED) != 0u);
    CHECK_ST(ig_fdcan_send(&drv, &tx), IG_OK);
    CHECK_ST(ig_fdcan_get_status(&drv, &st), IG_OK);
    IG_CHECK_EQ_U(st.error_frames, 4u);
}

static void test_bus_off_without_auto_recovery_stays_off(void)
{
    ig_fdcan_config c = cfg_classic_1m();
    c.auto_recover = false;
    IG_CHECK(init_ok(c));
    regs.PSR = IG_FDCAN_PSR_BO;
    regs.CCCR |= IG_FDCAN_CCCR_INIT;
    ig_can_frame f;
    CHECK_ST(ig_fdcan_receive(&drv, &f), IG_OK);
    IG_CHECK((f.id & IG_CAN_ERR_BUSOFF) != 0u);
    IG_CHECK((regs.CCCR & IG_FDCAN_CCCR_INIT) != 0u);
}

static void test_dlc_round_trip(void)
{
    for (unsigned len = 0; len <= 64; len++) {
        uint8_t dlc = ig_fdcan_len_to_dlc((uint8_t)len);
        uint8_t back = ig_fdcan_dlc_to_len(dlc, true);
        if (ig_hal_can_len_valid((uint8_t)len, true)) {
            IG_CHECK_EQ_U(back, len);
        } else {
            /* a non-FD length rounds up to the next FD length */
            IG_CHECK_EQ_U(back, ig_hal_can_fd_len_round_up((uint8_t)len));
        }
    }
    for (unsigned dlc = 9; dlc < 16; dlc++) {
        IG_CHECK_EQ_U(ig_fdcan_dlc_to_len((uint8_t)dlc, false), 8u);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_register_offsets_match_rm0440);
    IG_RUN(test_bit_timing_170mhz);
    IG_RUN(test_bit_timing_refuses_inexact_rates);
    IG_RUN(test_init_classic_sequence_and_registers);
    IG_RUN(test_init_fd_data_phase_and_tdc);
    IG_RUN(test_init_timeout_leaves_controller_off_bus);
    IG_RUN(test_init_refuses_bad_config);
    IG_RUN(test_send_classic_standard_frame);
    IG_RUN(test_send_fd_extended_frame_with_brs);
    IG_RUN(test_send_queues_when_hardware_fifo_full);
    IG_RUN(test_send_refuses_bad_frames);
    IG_RUN(test_receive_classic_from_fifo0);
    IG_RUN(test_receive_fd_extended_from_fifo1);
    IG_RUN(test_receive_merges_fifos_by_timestamp);
    IG_RUN(test_receive_reports_lost_frames);
    IG_RUN(test_filters_written_as_classic_id_mask);
    IG_RUN(test_filters_never_half_applied);
    IG_RUN(test_error_states_and_bus_off_recovery);
    IG_RUN(test_bus_off_without_auto_recovery_stays_off);
    IG_RUN(test_dlc_round_trip);
    return ig_test_finish();
}
