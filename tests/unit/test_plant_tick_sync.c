/* The bus-synchronous cycle source of the Linux target
 * (firmware/targets/linux/ig_tick_sync.h) over scripted socket operations:
 * one cycle per start frame, the cycle's frames delivered and the start
 * frame consumed, backlogs, batched sends, the timeout fallback (lost
 * SYNC -> own timer), filters and bus state from error frames. */
#include <string.h>

#include "firmware/targets/linux/ig_tick_sync.h"
#include "tests/harness/ig_test.h"

#define MAX_STEPS 16
#define MAX_PER_STEP 8

/* Calls with side effects are stored before they are checked, so each runs
 * exactly once whatever the check macros do. A script: each recv call takes
 * the next step (its frames, or a timeout). */
typedef struct {
    ig_can_frame f[MAX_STEPS][MAX_PER_STEP];
    size_t n[MAX_STEPS];
    size_t steps, next;
    uint32_t last_timeout_us;
    unsigned recv_calls, send_calls;
    ig_can_frame sent[64];
    size_t n_sent;
    uint64_t now;
} script;

static script sc;

static size_t f_recv(void *ctx, ig_can_frame *f, size_t cap, uint32_t timeout_us)
{
    script *s = ctx;
    s->recv_calls++;
    s->last_timeout_us = timeout_us;
    if (s->next >= s->steps) {
        s->now += timeout_us;
        return 0;
    }
    size_t k = s->n[s->next];
    if (k == 0) {
        s->now += timeout_us; /* a scripted timeout */
    }
    for (size_t i = 0; i < k && i < cap; i++) {
        f[i] = s->f[s->next][i];
    }
    s->next++;
    return k < cap ? k : cap;
}

static size_t f_send(void *ctx, const ig_can_frame *f, size_t n)
{
    script *s = ctx;
    s->send_calls++;
    for (size_t i = 0; i < n && s->n_sent < 64; i++) {
        s->sent[s->n_sent++] = f[i];
    }
    return n;
}

static uint64_t f_now(void *ctx)
{
    return ((script *)ctx)->now;
}

static ig_can_frame fr(uint32_t id, uint64_t t)
{
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = 1;
    f.data[0] = (uint8_t)id;
    f.rx_time_us = t;
    return f;
}

static void add_step(const ig_can_frame *f, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        sc.f[sc.steps][i] = f[i];
    }
    sc.n[sc.steps] = n;
    sc.steps++;
}

/* a minimal inner HAL: filters recorded, status empty */
static ig_hal_can_filter g_filters[IG_HAL_MAX_FILTERS];
static uint8_t g_nfilters;
static ig_status in_filters(void *ctx, const ig_hal_can_filter *f, uint8_t n)
{
    (void)ctx;
    for (uint8_t i = 0; i < n; i++) {
        g_filters[i] = f[i];
    }
    g_nfilters = n;
    return IG_OK;
}
static ig_status in_status(void *ctx, ig_hal_can_status *st)
{
    (void)ctx;
    memset(st, 0, sizeof *st);
    return IG_OK;
}
static ig_hal_ops g_inner_ops;

static ig_tick_sync g_ts;
static ig_hal g_hal;

static void setup(void)
{
    memset(&sc, 0, sizeof sc);
    sc.now = 1000;
    memset(&g_inner_ops, 0, sizeof g_inner_ops);
    g_inner_ops.can_set_filters = in_filters;
    g_inner_ops.can_get_status = in_status;
    ig_hal inner = {&g_inner_ops, NULL};
    ig_tick_sync_io io = {f_recv, f_send, f_now, NULL, &sc};
    { const ig_status r_ = ig_tick_sync_init(&g_ts, &inner, &io, 0x080u, 50000u); IG_CHECK_EQ_INT(r_, IG_OK); }
    g_hal = ig_tick_sync_hal(&g_ts);
    { const ig_status r_ = ig_hal_tick_start(&g_hal, 1000u); IG_CHECK_EQ_INT(r_, IG_OK); }
}

static size_t drain(uint32_t *ids, size_t cap)
{
    size_t n = 0;
    ig_can_frame f;
    while (n < cap && ig_hal_can_receive(&g_hal, &f) == IG_OK) {
        ids[n++] = f.id;
    }
    return n;
}

static void test_one_cycle_per_start_frame(void)
{
    setup();
    ig_can_frame a[3] = {fr(0x12F, 10), fr(0x11F, 11), fr(0x080, 12)};
    add_step(a, 3);
    ig_can_frame b[2] = {fr(0x12F, 20), fr(0x11F, 21)};
    add_step(b, 2);
    ig_can_frame c[1] = {fr(0x080, 22)};
    add_step(c, 1);
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(t.deadline_us, 12u); /* the start frame's receive time */
    IG_CHECK_EQ_U(t.missed, 0u);
    uint32_t ids[8];
    size_t n = drain(ids, 8);
    IG_CHECK_EQ_U(n, 3u); /* the start frame is the cycle's last frame (the log sees it) */
    IG_CHECK_EQ_U(ids[0], 0x12Fu);
    IG_CHECK_EQ_U(ids[1], 0x11Fu);
    IG_CHECK_EQ_U(ids[2], 0x080u);
    /* a cycle whose start frame comes in a later read */
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(t.deadline_us, 22u);
    IG_CHECK_EQ_U(t.woke_us, 22u); /* received while waiting: not late */
    { const size_t n_ = drain(ids, 8); IG_CHECK_EQ_U(n_, 3u); }
    IG_CHECK_EQ_U(g_ts.cycles, 2u);
    IG_CHECK_EQ_U(g_ts.timeouts, 0u);
}

static void test_backlog_is_one_cycle_each(void)
{
    setup();
    /* two cycles (and the start of a third's data) in one read */
    ig_can_frame a[6] = {fr(0x11F, 1), fr(0x080, 2), fr(0x11F, 3), fr(0x12F, 4), fr(0x080, 5), fr(0x11F, 6)};
    add_step(a, 6);
    ig_hal_tick t;
    uint32_t ids[8];
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    { const size_t n_ = drain(ids, 8); IG_CHECK_EQ_U(n_, 2u); }
    unsigned calls = sc.recv_calls;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(sc.recv_calls, calls); /* served from the buffer, no read */
    IG_CHECK_EQ_U(t.deadline_us, 5u);
    /* its start frame was already waiting: late by the time since (the clock, 1000) */
    IG_CHECK_EQ_U(t.woke_us, 1000u);
    IG_CHECK_EQ_U(g_ts.backlog_cycles, 1u);
    { const size_t n_ = drain(ids, 8); IG_CHECK_EQ_U(n_, 3u); }
    IG_CHECK_EQ_U(ids[1], 0x12Fu);
    /* the third cycle's frame stays buffered until its start arrives */
    ig_can_frame c[1] = {fr(0x080, 9)};
    add_step(c, 1);
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    { const size_t n_ = drain(ids, 8); IG_CHECK_EQ_U(n_, 2u); }
    IG_CHECK_EQ_U(ids[0], 0x11Fu);
}

/* Only a 0- or 1-byte classic frame on the start id is a SYNC (CiA 301);
 * others on that id are passed on as frames of the cycle (the app counts
 * them as malformed), and a start frame left unread is no second start. */
static void test_only_short_frames_start_a_cycle(void)
{
    setup();
    ig_can_frame bad = fr(0x080, 1);
    bad.len = 2;
    ig_can_frame fd = fr(0x080, 2);
    fd.flags = IG_CAN_FLAG_FD;
    ig_can_frame zero = fr(0x080, 3);
    zero.len = 0;
    ig_can_frame a[4] = {bad, fr(0x11F, 2), fd, zero};
    add_step(a, 4);
    ig_can_frame b[1] = {fr(0x080, 9)};
    add_step(b, 1);
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(t.deadline_us, 3u); /* the 0-byte SYNC, not the 2-byte frame */
    ig_can_frame f;
    unsigned n = 0;
    while (ig_hal_can_receive(&g_hal, &f) == IG_OK && n < 8) {
        IG_CHECK_EQ_U(f.reserved, 0u); /* the source's mark does not leak */
        n++;
    }
    IG_CHECK_EQ_U(n, 4u);
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(t.deadline_us, 9u);
    IG_CHECK_EQ_U(g_ts.cycles, 2u);
}

static void test_sends_are_batched(void)
{
    setup();
    ig_can_frame a[1] = {fr(0x080, 1)};
    add_step(a, 1);
    add_step(a, 1);
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    ig_can_frame o1 = fr(0x10F, 0), o2 = fr(0x100, 0);
    { const ig_status r_ = ig_hal_can_send(&g_hal, &o1); IG_CHECK_EQ_INT(r_, IG_OK); }
    { const ig_status r_ = ig_hal_can_send(&g_hal, &o2); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(sc.send_calls, 0u); /* queued, not sent yet */
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(sc.send_calls, 1u); /* one call for the whole cycle */
    IG_CHECK_EQ_U(sc.n_sent, 2u);
    IG_CHECK_EQ_U(sc.sent[0].id, 0x10Fu); /* in order */
    IG_CHECK_EQ_U(sc.sent[1].id, 0x100u);
    /* a full queue refuses, it never overwrites */
    for (unsigned i = 0; i < IG_TICK_SYNC_TX_MAX; i++) {
        { const ig_status r_ = ig_hal_can_send(&g_hal, &o1); IG_CHECK_EQ_INT(r_, IG_OK); }
    }
    { const ig_status r_ = ig_hal_can_send(&g_hal, &o1); IG_CHECK_EQ_INT(r_, IG_E_FULL); }
    ig_hal_can_status st;
    { const ig_status r_ = ig_hal_can_get_status(&g_hal, &st); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(st.tx_full, 1u);
}

static void test_lost_sync_falls_back_to_own_timer(void)
{
    setup();
    ig_can_frame a[1] = {fr(0x080, 1)};
    add_step(a, 1);
    add_step(NULL, 0); /* no start frame within the timeout */
    add_step(NULL, 0); /* ... nor within the next period */
    ig_can_frame b[2] = {fr(0x11F, 100), fr(0x080, 101)};
    add_step(b, 2);
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(sc.last_timeout_us, 50000u); /* waited the configured bound */
    IG_CHECK_EQ_U(t.missed, 1u);              /* reported as a lost cycle start */
    IG_CHECK(g_ts.fallback);
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(sc.last_timeout_us, 1000u); /* own timer: one period */
    IG_CHECK_EQ_U(t.missed, 0u);
    IG_CHECK_EQ_U(g_ts.timeouts, 1u);
    IG_CHECK_EQ_U(g_ts.fallback_ticks, 2u);
    /* a start frame ends the fallback */
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK(!g_ts.fallback);
    IG_CHECK_EQ_U(t.deadline_us, 101u);
    uint32_t ids[4];
    /* not drained in between: the first cycle's start frame, 0x11F, this start frame */
    { const size_t n_ = drain(ids, 4); IG_CHECK_EQ_U(n_, 3u); }
    IG_CHECK_EQ_U(ids[2], 0x080u);
}

static void test_frames_without_start_do_not_extend_the_bound(void)
{
    setup();
    /* a node babbling without SYNC: the bound counts from the last start */
    for (int i = 0; i < 5; i++) {
        ig_can_frame a[1] = {fr(0x12F, 0)};
        add_step(a, 1);
        sc.now += 0; /* time advances in f_now's script below */
    }
    /* f_now returns sc.now; move it past the bound before the 2nd pass */
    sc.now = 1000u + 60000u;
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(t.missed, 1u); /* timed out although frames kept coming */
    IG_CHECK_EQ_U(sc.recv_calls, 1u);
}

static void test_filters_and_bus_state(void)
{
    setup();
    ig_hal_can_filter f[2] = {{0x11F, 0x7FF, false}, {0x12F, 0x7FF, false}};
    { const ig_status r_ = ig_hal_can_set_filters(&g_hal, f, 2); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_U(g_nfilters, 3u);
    IG_CHECK_EQ_U(g_filters[2].id, 0x080u); /* the start frame passes */
    ig_hal_can_filter many[IG_HAL_MAX_FILTERS];
    memset(many, 0, sizeof many);
    { const ig_status r_ = ig_hal_can_set_filters(&g_hal, many, IG_HAL_MAX_FILTERS); IG_CHECK_EQ_INT(r_, IG_E_FULL); }
    ig_can_frame e[2];
    ig_hal_make_error_frame(&e[0], IG_CAN_ERR_BUSOFF, 0u, 255u, 0u, 5u);
    e[1] = fr(0x080, 6);
    add_step(e, 2);
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&g_hal, &t); IG_CHECK_EQ_INT(r_, IG_OK); }
    ig_hal_can_status st;
    { const ig_status r_ = ig_hal_can_get_status(&g_hal, &st); IG_CHECK_EQ_INT(r_, IG_OK); }
    IG_CHECK_EQ_INT(st.state, IG_HAL_BUS_OFF);
    IG_CHECK_EQ_U(st.bus_off_events, 1u);
    ig_can_frame got;
    { const ig_status r_ = ig_hal_can_receive(&g_hal, &got); IG_CHECK_EQ_INT(r_, IG_OK); } /* the app sees the error frame too */
    IG_CHECK((got.flags & IG_CAN_FLAG_ERR) != 0u);
}

static void test_init_refuses_bad_arguments(void)
{
    ig_hal inner = {&g_inner_ops, NULL};
    ig_tick_sync_io io = {f_recv, f_send, f_now, NULL, &sc};
    { const ig_status r_ = ig_tick_sync_init(&g_ts, &inner, &io, 0x800u, 1000u); IG_CHECK_EQ_INT(r_, IG_E_ARG); }
    { const ig_status r_ = ig_tick_sync_init(&g_ts, &inner, &io, 0x080u, 0u); IG_CHECK_EQ_INT(r_, IG_E_ARG); }
    io.recv = NULL;
    { const ig_status r_ = ig_tick_sync_init(&g_ts, &inner, &io, 0x080u, 1000u); IG_CHECK_EQ_INT(r_, IG_E_ARG); }
    ig_hal h = ig_tick_sync_hal(&g_ts);
    (void)h;
    ig_tick_sync fresh;
    memset(&fresh, 0, sizeof fresh);
    io.recv = f_recv;
    { const ig_status r_ = ig_tick_sync_init(&fresh, &inner, &io, 0x080u, 1000u); IG_CHECK_EQ_INT(r_, IG_OK); }
    ig_hal fh = ig_tick_sync_hal(&fresh);
    ig_hal_tick t;
    { const ig_status r_ = ig_hal_tick_wait(&fh, &t); IG_CHECK_EQ_INT(r_, IG_E_ARG); } /* before tick_start */
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_one_cycle_per_start_frame);
    IG_RUN(test_backlog_is_one_cycle_each);
    IG_RUN(test_only_short_frames_start_a_cycle);
    IG_RUN(test_sends_are_batched);
    IG_RUN(test_lost_sync_falls_back_to_own_timer);
    IG_RUN(test_frames_without_start_do_not_extend_the_bound);
    IG_RUN(test_filters_and_bus_state);
    IG_RUN(test_init_refuses_bad_arguments);
    return ig_test_finish();
}
