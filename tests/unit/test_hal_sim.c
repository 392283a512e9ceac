/* Tests of the simulated HAL backend (hal/sim): delivery, timing, queue
 * limits, filters, fault hooks, bus states, tick, watchdog, stop output,
 * determinism. */
#include "hal/ig_hal.h"
#include "hal/sim/ig_sim_bus.h"
#include "tests/harness/ig_test.h"

#include <string.h>

/* the harness macros evaluate their arguments twice: call once, then check */
#define EXPECT_ST(call, want)            \
    do {                                 \
        const int st_ = (int)(call);     \
        IG_CHECK_EQ_INT(st_, (int)(want)); \
    } while (0)

static ig_sim_bus bus; /* large: static */

static ig_can_frame mk(uint32_t id, uint8_t len, uint8_t flags, uint8_t fill)
{
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = len;
    f.flags = flags;
    for (uint8_t i = 0; i < len; i++) {
        f.data[i] = (uint8_t)(fill + i);
    }
    return f;
}

/* Published worst-case lengths: Linux include/linux/can/length.h,
 * can_frame_bits() (V. Mailhol, 2023): classic SFF 8 B 135, EFF 8 B 160,
 * FD SFF 64 B 712, FD EFF 64 B 736 bits. */
static void test_frame_bits_match_kernel_table(void)
{
    ig_can_frame f = mk(0x123, 8, 0, 0);
    IG_CHECK_EQ_U(ig_sim_frame_bits_worst(&f), 135u);
    f.flags = IG_CAN_FLAG_EFF;
    IG_CHECK_EQ_U(ig_sim_frame_bits_worst(&f), 160u);
    f = mk(0x123, 64, IG_CAN_FLAG_FD, 0);
    IG_CHECK_EQ_U(ig_sim_frame_bits_worst(&f), 712u);
    f.flags = IG_CAN_FLAG_FD | IG_CAN_FLAG_EFF;
    IG_CHECK_EQ_U(ig_sim_frame_bits_worst(&f), 736u);
    /* fewer data bytes never make a longer frame */
    ig_can_frame g = mk(0x123, 0, 0, 0);
    IG_CHECK_LT(ig_sim_frame_bits_worst(&g), 135u);
}

static void test_len_helpers(void)
{
    IG_CHECK(ig_hal_can_len_valid(8, false));
    IG_CHECK(!ig_hal_can_len_valid(9, false));
    IG_CHECK(!ig_hal_can_len_valid(9, true));
    IG_CHECK(ig_hal_can_len_valid(12, true));
    IG_CHECK(ig_hal_can_len_valid(64, true));
    IG_CHECK(!ig_hal_can_len_valid(65, true));
    IG_CHECK_EQ_U(ig_hal_can_fd_len_round_up(9), 12u);
    IG_CHECK_EQ_U(ig_hal_can_fd_len_round_up(33), 48u);
    IG_CHECK_EQ_U(ig_hal_can_fd_len_round_up(49), 64u);
    IG_CHECK_EQ_U(ig_hal_can_fd_len_round_up(5), 5u);
    /* every round-up is a valid FD length and not shorter */
    for (unsigned l = 0; l <= 64; l++) {
        uint8_t r = ig_hal_can_fd_len_round_up((uint8_t)l);
        IG_CHECK(r >= l && ig_hal_can_len_valid(r, true));
    }
}

static void test_broadcast_no_loopback_and_rx_time(void)
{
    ig_sim_bus_init(&bus, 0, 1000);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus), *c = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b), hc = ig_sim_node_hal(c);
    ig_can_frame f = mk(0x101, 8, 0, 0x10), r;
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    /* nothing is on the wire until the clock moves */
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_E_EMPTY);
    ig_sim_bus_advance(&bus, 0);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK_EQ_U(r.id, 0x101u);
    IG_CHECK(memcmp(r.data, f.data, 8) == 0);
    IG_CHECK_EQ_U(r.rx_time_us, 1000u);
    EXPECT_ST(ig_hal_can_receive(&hc, &r), IG_OK);
    EXPECT_ST(ig_hal_can_receive(&ha, &r), IG_E_EMPTY); /* no loopback */
    IG_CHECK_EQ_U(ig_hal_now_us(&ha), 1000u);
}

static void test_bitrate_timing_and_arbitration(void)
{
    ig_sim_bus_init(&bus, 1000000u, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus), *c = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b), hc = ig_sim_node_hal(c);
    ig_can_frame hi = mk(0x100, 8, 0, 1), lo = mk(0x200, 8, 0, 2), r;
    EXPECT_ST(ig_hal_can_send(&ha, &lo), IG_OK);
    EXPECT_ST(ig_hal_can_send(&hb, &hi), IG_OK);
    /* 135 bits at 1 Mbit/s = 135 us per frame */
    ig_sim_bus_advance_to(&bus, 134);
    IG_CHECK_EQ_U(ig_sim_node_rx_pending(c), 0u);
    ig_sim_bus_advance_to(&bus, 135);
    IG_CHECK_EQ_U(ig_sim_node_rx_pending(c), 1u);
    EXPECT_ST(ig_hal_can_receive(&hc, &r), IG_OK);
    IG_CHECK_EQ_U(r.id, 0x100u); /* lower id wins arbitration */
    IG_CHECK_EQ_U(r.rx_time_us, 135u);
    ig_sim_bus_advance_to(&bus, 270);
    EXPECT_ST(ig_hal_can_receive(&hc, &r), IG_OK);
    IG_CHECK_EQ_U(r.id, 0x200u);
    IG_CHECK_EQ_U(r.rx_time_us, 270u);
    IG_CHECK_EQ_U(bus.busy_us, 270u);
    /* SFF beats EFF of the same base identifier */
    ig_can_frame e = mk(0x100u << 18, 8, IG_CAN_FLAG_EFF, 3), s = mk(0x100, 8, 0, 4);
    EXPECT_ST(ig_hal_can_send(&ha, &e), IG_OK);
    EXPECT_ST(ig_hal_can_send(&hb, &s), IG_OK);
    ig_sim_bus_advance(&bus, 1000);
    EXPECT_ST(ig_hal_can_receive(&hc, &r), IG_OK);
    IG_CHECK_EQ_U(r.flags & IG_CAN_FLAG_EFF, 0u);
    EXPECT_ST(ig_hal_can_receive(&hc, &r), IG_OK);
    IG_CHECK_EQ_U(r.flags & IG_CAN_FLAG_EFF, IG_CAN_FLAG_EFF);
}

static void test_queue_limits(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    ig_can_frame f = mk(0x10, 1, 0, 0), r;
    for (unsigned i = 0; i < IG_SIM_QUEUE_LEN; i++) {
        f.data[0] = (uint8_t)i;
        EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    }
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_E_FULL);
    ig_hal_can_status st;
    EXPECT_ST(ig_hal_can_get_status(&ha, &st), IG_OK);
    IG_CHECK_EQ_U(st.tx_full, 1u);
    ig_sim_bus_advance(&bus, 1);
    IG_CHECK_EQ_U(ig_sim_node_rx_pending(b), IG_SIM_QUEUE_LEN);
    /* receiver full: the next frame is lost and counted */
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    ig_sim_bus_advance(&bus, 1);
    EXPECT_ST(ig_hal_can_get_status(&hb, &st), IG_OK);
    IG_CHECK_EQ_U(st.rx_overflows, 1u);
    /* FIFO order preserved */
    for (unsigned i = 0; i < IG_SIM_QUEUE_LEN; i++) {
        EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
        IG_CHECK_EQ_U(r.data[0], i);
    }
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_E_EMPTY);
}

static void test_send_validation_and_fd(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    ig_can_frame f = mk(0x800, 8, 0, 0), r;
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_E_ARG); /* > 11 bits */
    f = mk(0x123, 9, 0, 0);
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_E_ARG); /* classic len 9 */
    f = mk(0x123, 12, IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS, 0);
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    ig_sim_bus_advance(&bus, 0);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK_EQ_U(r.len, 12u);
    IG_CHECK_EQ_U(r.flags, (unsigned)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS));
    /* a classic-only receiver does not see FD frames; a classic-only sender refuses them */
    ig_sim_node_set_fd(b, false);
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    ig_sim_bus_advance(&bus, 0);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_E_EMPTY);
    EXPECT_ST(ig_hal_can_send(&hb, &f), IG_E_ARG);
    ig_hal_can_status st;
    EXPECT_ST(ig_hal_can_get_status(&hb, &st), IG_OK);
    IG_CHECK(!st.fd_enabled);
    ig_can_frame err = mk(0x40, 8, IG_CAN_FLAG_ERR, 0);
    EXPECT_ST(ig_hal_can_send(&ha, &err), IG_E_ARG); /* error frames are not sent */
}

static void test_filters(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    ig_hal_can_filter flt[2] = {{0x100, 0x7F0, false}, {0x1234567, IG_CAN_EFF_MASK, true}};
    EXPECT_ST(ig_hal_can_set_filters(&hb, flt, 2), IG_OK);
    uint32_t ids[5] = {0x100, 0x10F, 0x110, 0x1234567, 0x105};
    uint8_t flags[5] = {0, 0, 0, IG_CAN_FLAG_EFF, IG_CAN_FLAG_EFF};
    for (int i = 0; i < 5; i++) {
        ig_can_frame f = mk(ids[i], 1, flags[i], 0);
        EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    }
    ig_sim_bus_advance(&bus, 0);
    ig_can_frame r;
    uint32_t got[5];
    int n = 0;
    while (n < 5 && ig_hal_can_receive(&hb, &r) == IG_OK) {
        got[n++] = r.id;
    }
    IG_CHECK_EQ_INT(n, 3);
    IG_CHECK_EQ_U(got[0], 0x100u);
    IG_CHECK_EQ_U(got[1], 0x10Fu);
    IG_CHECK_EQ_U(got[2], 0x1234567u);
    /* zero filters: only error frames */
    EXPECT_ST(ig_hal_can_set_filters(&hb, NULL, 0), IG_OK);
    ig_can_frame f = mk(0x100, 1, 0, 0);
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    ig_sim_bus_advance(&bus, 0);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_E_EMPTY);
    EXPECT_ST(ig_sim_node_inject_error(b, IG_CAN_ERR_PROT, 0), IG_OK);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK(r.flags & IG_CAN_FLAG_ERR);
    EXPECT_ST(ig_hal_can_set_filters(&hb, flt, IG_HAL_MAX_FILTERS + 1), IG_E_ARG);
}

/* fault hook driven by a script: action per transmitted frame index */
typedef struct {
    ig_sim_fault_action act[16];
    uint32_t delay[16];
    bool corrupt[16];
    unsigned idx;
} script;

static ig_sim_fault_action scripted(void *ctx, uint8_t src, ig_can_frame *f, uint32_t *delay_us)
{
    script *s = ctx;
    (void)src;
    unsigned i = s->idx++;
    if (i >= 16) {
        return IG_SIM_FAULT_PASS;
    }
    if (s->corrupt[i]) {
        f->data[0] ^= 0xFFu;
    }
    *delay_us = s->delay[i];
    return s->act[i];
}

static int drain_ids(ig_hal *h, uint8_t out[], int max, uint64_t times[])
{
    ig_can_frame r;
    int n = 0;
    while (n < max && ig_hal_can_receive(h, &r) == IG_OK) {
        out[n] = r.data[1];
        if (times) {
            times[n] = r.rx_time_us;
        }
        n++;
    }
    return n;
}

static void test_fault_hook_actions(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    static script s;
    memset(&s, 0, sizeof s);
    s.act[1] = IG_SIM_FAULT_DROP;
    s.act[2] = IG_SIM_FAULT_DUPLICATE;
    s.act[3] = IG_SIM_FAULT_HOLD; /* 3 arrives after 4 */
    s.act[5] = IG_SIM_FAULT_DELAY;
    s.delay[5] = 500;
    s.corrupt[6] = true;
    ig_sim_bus_set_fault_hook(&bus, scripted, &s);
    for (uint8_t k = 0; k < 8; k++) {
        ig_can_frame f = mk(0x300, 2, 0, 0);
        f.data[0] = 0x55;
        f.data[1] = k;
        EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    }
    ig_sim_bus_advance_to(&bus, 100);
    uint8_t seq[16];
    int n = drain_ids(&hb, seq, 16, NULL);
    /* 0, (1 dropped), 2, 2, 4, 3, (5 delayed), 6 corrupted, 7 */
    const uint8_t want[] = {0, 2, 2, 4, 3, 6, 7};
    IG_CHECK_EQ_INT(n, 7);
    for (int i = 0; i < n && i < 7; i++) {
        IG_CHECK_EQ_U(seq[i], want[i]);
    }
    IG_CHECK_EQ_U(bus.frames_dropped_by_fault, 1u);
    ig_sim_bus_advance_to(&bus, 499);
    IG_CHECK_EQ_U(ig_sim_node_rx_pending(b), 0u);
    ig_sim_bus_advance_to(&bus, 600);
    ig_can_frame r;
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK_EQ_U(r.data[1], 5u);
    IG_CHECK_EQ_U(r.rx_time_us, 500u); /* sent at 0, delayed 500 us */
    /* the corrupted frame carried the modified byte */
    ig_sim_bus_set_fault_hook(&bus, NULL, NULL);
    memset(&s, 0, sizeof s);
    s.corrupt[0] = true;
    ig_sim_bus_set_fault_hook(&bus, scripted, &s);
    ig_can_frame f = mk(0x300, 2, 0, 0);
    f.data[0] = 0x55;
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    ig_sim_bus_advance(&bus, 1);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK_EQ_U(r.data[0], 0xAAu);
}

static void test_bus_off_and_restart(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    ig_can_frame f = mk(0x100, 8, 0, 0), r;
    EXPECT_ST(ig_hal_can_send(&hb, &f), IG_OK); /* pending, flushed by bus-off */
    ig_sim_node_set_bus_state(b, IG_HAL_BUS_WARNING);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    EXPECT_ST(ig_hal_bus_state_from_error_frame(&r, IG_HAL_BUS_ACTIVE), IG_HAL_BUS_WARNING);
    ig_sim_node_set_bus_state(b, IG_HAL_BUS_PASSIVE);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    EXPECT_ST(ig_hal_bus_state_from_error_frame(&r, IG_HAL_BUS_WARNING), IG_HAL_BUS_PASSIVE);
    ig_sim_node_set_bus_state(b, IG_HAL_BUS_OFF);
    IG_CHECK_EQ_U(ig_sim_node_tx_pending(b), 0u);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK(r.flags & IG_CAN_FLAG_ERR);
    IG_CHECK(r.id & IG_CAN_ERR_BUSOFF);
    IG_CHECK_EQ_U(r.len, 8u);
    IG_CHECK_EQ_U(r.data[6], 255u);
    EXPECT_ST(ig_hal_bus_state_from_error_frame(&r, IG_HAL_BUS_PASSIVE), IG_HAL_BUS_OFF);
    EXPECT_ST(ig_hal_can_send(&hb, &f), IG_E_IO);
    EXPECT_ST(ig_hal_can_send(&ha, &f), IG_OK);
    ig_sim_bus_advance(&bus, 10);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_E_EMPTY); /* bus-off: deaf */
    ig_hal_can_status st;
    EXPECT_ST(ig_hal_can_get_status(&hb, &st), IG_OK);
    IG_CHECK_EQ_INT(st.state, IG_HAL_BUS_OFF);
    IG_CHECK_EQ_U(st.bus_off_events, 1u);
    ig_sim_node_set_bus_state(b, IG_HAL_BUS_ACTIVE);
    EXPECT_ST(ig_hal_can_receive(&hb, &r), IG_OK);
    IG_CHECK(r.id & IG_CAN_ERR_RESTARTED);
    EXPECT_ST(ig_hal_bus_state_from_error_frame(&r, IG_HAL_BUS_OFF), IG_HAL_BUS_ACTIVE);
    EXPECT_ST(ig_hal_can_send(&hb, &f), IG_OK);
    /* a non-error frame never changes the state */
    EXPECT_ST(ig_hal_bus_state_from_error_frame(&f, IG_HAL_BUS_PASSIVE), IG_HAL_BUS_PASSIVE);
}

static void test_tick_deadlines_and_overruns(void)
{
    ig_sim_bus_init(&bus, 0, 5000);
    ig_sim_node *a = ig_sim_bus_add_node(&bus);
    ig_hal h = ig_sim_node_hal(a);
    ig_hal_tick t;
    EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_E_ARG); /* not started */
    EXPECT_ST(ig_hal_tick_start(&h, 1000), IG_OK);
    for (uint64_t k = 1; k <= 3; k++) {
        EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_OK);
        IG_CHECK_EQ_U(t.deadline_us, 5000 + 1000 * k);
        IG_CHECK_EQ_U(t.woke_us, 5000 + 1000 * k);
        IG_CHECK_EQ_U(t.missed, 0u);
    }
    /* a cycle that took 2.5 periods: deadline 9000 is late by 1500 us ->
     * missed 2 (9000 and 10000), next deadline 11000 (phase kept) */
    ig_sim_bus_advance_to(&bus, 10500);
    EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_OK);
    IG_CHECK_EQ_U(t.deadline_us, 9000u);
    IG_CHECK_EQ_U(t.missed, 2u);
    IG_CHECK_EQ_U(t.woke_us, 10500u);
    EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_OK);
    IG_CHECK_EQ_U(t.deadline_us, 11000u);
    IG_CHECK_EQ_U(t.missed, 0u);
    IG_CHECK_EQ_U(t.overruns_total, 2u);
}

static void test_watchdog_and_stop_output(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    ig_sim_node *a = ig_sim_bus_add_node(&bus);
    ig_hal h = ig_sim_node_hal(a);
    EXPECT_ST(ig_hal_watchdog_kick(&h), IG_E_UNSUPPORTED);
    EXPECT_ST(ig_hal_watchdog_start(&h, 10), IG_OK);
    ig_sim_bus_advance_to(&bus, 10000);
    IG_CHECK(!ig_sim_node_watchdog_expired(a));
    ig_sim_bus_advance_to(&bus, 10001);
    IG_CHECK(ig_sim_node_watchdog_expired(a));
    EXPECT_ST(ig_hal_watchdog_kick(&h), IG_OK);
    IG_CHECK(!ig_sim_node_watchdog_expired(a));
    bool v = false;
    EXPECT_ST(ig_hal_stop_output_set(&h, true), IG_OK);
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_OK);
    IG_CHECK(v);
    ig_sim_node_set_stop_stuck(a, true, false);
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_OK);
    IG_CHECK(!v);
}

static void test_wrappers_fail_safe(void)
{
    ig_hal_ops empty;
    memset(&empty, 0, sizeof empty);
    ig_hal h = {&empty, NULL};
    ig_can_frame f = mk(1, 0, 0, 0);
    EXPECT_ST(ig_hal_can_send(&h, &f), IG_E_UNSUPPORTED);
    EXPECT_ST(ig_hal_can_receive(NULL, &f), IG_E_ARG);
    IG_CHECK_EQ_U(ig_hal_now_us(&h), 0u);
    bool v;
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_E_UNSUPPORTED);
    EXPECT_ST(ig_hal_tick_start(&h, 0), IG_E_ARG);
}

/* pseudo-random faults from a seeded generator: two runs must agree bit for bit */
typedef struct {
    ig_test_rng rng;
} rnd_ctx;

static ig_sim_fault_action random_faults(void *ctx, uint8_t src, ig_can_frame *f, uint32_t *delay_us)
{
    rnd_ctx *c = ctx;
    (void)src;
    uint64_t r = ig_test_rng_u64(&c->rng) % 10u;
    *delay_us = (uint32_t)(ig_test_rng_u64(&c->rng) % 3000u);
    if (r == 9u) {
        f->data[0] ^= 1u;
    }
    return (r < 5u) ? IG_SIM_FAULT_PASS : (ig_sim_fault_action)(r - 4u <= 4u ? r - 4u : 0u);
}

static uint64_t run_random(uint64_t seed)
{
    static rnd_ctx c;
    ig_test_rng_seed(&c.rng, seed);
    ig_sim_bus_init(&bus, 500000u, 0);
    ig_sim_node *n[3];
    ig_hal h[3];
    for (int i = 0; i < 3; i++) {
        n[i] = ig_sim_bus_add_node(&bus);
        h[i] = ig_sim_node_hal(n[i]);
    }
    ig_sim_bus_set_fault_hook(&bus, random_faults, &c);
    uint64_t hash = 1469598103934665603ull;
    for (uint32_t cyc = 0; cyc < 500; cyc++) {
        for (int i = 0; i < 3; i++) {
            ig_can_frame f = mk(0x100u + (uint32_t)i * 0x10u + (cyc % 3u), 8, 0, (uint8_t)cyc);
            (void)ig_hal_can_send(&h[i], &f);
        }
        ig_sim_bus_advance(&bus, 1000);
        for (int i = 0; i < 3; i++) {
            ig_can_frame r;
            while (ig_hal_can_receive(&h[i], &r) == IG_OK) {
                const uint8_t *p = (const uint8_t *)&r;
                for (size_t k = 0; k < sizeof r; k++) {
                    hash = (hash ^ p[k]) * 1099511628211ull;
                }
            }
        }
    }
    return hash;
}

static void test_deterministic_under_random_faults(void)
{
    uint64_t h1 = run_random(42), h2 = run_random(42), h3 = run_random(43);
    IG_CHECK_EQ_U(h1, h2);
    IG_CHECK(h1 != h3);
}

static void test_node_limit(void)
{
    ig_sim_bus_init(&bus, 0, 0);
    for (unsigned i = 0; i < IG_SIM_MAX_NODES; i++) {
        IG_CHECK(ig_sim_bus_add_node(&bus) != NULL);
    }
    IG_CHECK(ig_sim_bus_add_node(&bus) == NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_frame_bits_match_kernel_table);
    IG_RUN(test_len_helpers);
    IG_RUN(test_broadcast_no_loopback_and_rx_time);
    IG_RUN(test_bitrate_timing_and_arbitration);
    IG_RUN(test_queue_limits);
    IG_RUN(test_send_validation_and_fd);
    IG_RUN(test_filters);
    IG_RUN(test_fault_hook_actions);
    IG_RUN(test_bus_off_and_restart);
    IG_RUN(test_tick_deadlines_and_overruns);
    IG_RUN(test_watchdog_and_stop_output);
    IG_RUN(test_wrappers_fail_safe);
    IG_RUN(test_deterministic_under_random_faults);
    IG_RUN(test_node_limit);
    return ig_test_finish();
}
