/* Integration: the target loop (tick_wait -> ig_app_cycle) over the
 * simulated bus with a bit-rate-limited wire and drives that follow the
 * clamped command: runs deterministically, reaches RUN, never sends more
 * than was requested, keeps the watchdog alive without overruns; on an
 * overloaded bus the TX queue fills, the cycle counts as incomplete and the
 * watchdog is no longer kicked (so it expires). */
#include "firmware/app/ig_app.h"
#include "firmware/protocol/ig_native.h"
#include "hal/sim/ig_sim_bus.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

#define EXPECT_ST(call, want)              \
    do {                                   \
        const int st_ = (int)(call);       \
        IG_CHECK_EQ_INT(st_, (int)(want)); \
    } while (0)

static ig_sim_bus bus;
static ig_app app;
static ig_app_config cfg;

typedef struct {
    uint64_t hash;
    unsigned run_cycles;
    unsigned clamped_frames;
    double max_excess;   /* max |clamped| - |requested| */
    uint32_t overruns;
    uint32_t kicks;
    bool wd_expired;
    uint32_t tx_full;
} loop_result;

static void hash_frame(uint64_t *h, const ig_can_frame *f)
{
    const uint8_t *p = (const uint8_t *)f;
    for (size_t k = 0; k < sizeof *f; k++) {
        *h = (*h ^ p[k]) * 1099511628211ull;
    }
}

/* Drives with a first-order lag (time constant 20 ms) toward the clamped
 * command and a motion controller asking `request` rad/s on every joint. */
static loop_result run_loop(uint32_t bitrate_bps, unsigned rate_hz, unsigned cycles, float request)
{
    loop_result r;
    memset(&r, 0, sizeof r);
    r.hash = 1469598103934665603ull;
    r.max_excess = -1e9;
    ig_sim_bus_init(&bus, bitrate_bps, 0u);
    ig_sim_node *mon = ig_sim_bus_add_node(&bus);
    ig_sim_node *plant = ig_sim_bus_add_node(&bus);
    static ig_hal mon_hal, pl_hal;
    mon_hal = ig_sim_node_hal(mon);
    pl_hal = ig_sim_node_hal(plant);
    const ig_robot_desc *robot = ig_robot_find("test_2link");
    IG_CHECK(robot != NULL);
    if (robot == NULL) {
        return r;
    }
    EXPECT_ST(ig_app_config_default(&cfg, robot, IG_APP_PROFILE_NATIVE, rate_hz), IG_OK);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    EXPECT_ST(ig_hal_tick_start(&mon_hal, cfg.cycle_us), IG_OK);
    static ig_native_tx tx;
    static ig_native_rx rx;
    ig_native_tx_init(&tx);
    EXPECT_ST(ig_native_rx_init(&rx, 14u), IG_OK);
    double q[2] = {0.1, -0.2}, dq[2] = {0, 0};
    float clamped[2] = {0, 0};
    const double dt = (double)cfg.cycle_us * 1e-6;
    uint8_t tag = 0;
    for (unsigned c = 0; c < cycles; c++) {
        /* the plant publishes its state for this cycle */
        ig_can_frame f;
        for (uint8_t j = 0; j < 2; j++) {
            ig_native_joint_state js = {j, tag, (float)q[j], (float)dq[j]};
            if (ig_native_encode_joint_state(&tx, &js, &f) == IG_OK) {
                (void)ig_hal_can_send(&pl_hal, &f);
            }
        }
        ig_native_vel_group vg;
        memset(&vg, 0, sizeof vg);
        vg.cycle_tag = tag;
        vg.dq_rad_s[0] = request;
        vg.dq_rad_s[1] = -request;
        if (ig_native_encode_vel_request(&tx, &vg, &f) == IG_OK) {
            (void)ig_hal_can_send(&pl_hal, &f);
        }
        tag = (uint8_t)((tag + 1u) & 0xFu);
        /* the target loop: wait for the deadline (the wire runs meanwhile), one cycle */
        ig_hal_tick t;
        EXPECT_ST(ig_hal_tick_wait(&mon_hal, &t), IG_OK);
        ig_app_note_tick(&app, &t);
        ig_app_cycle(&app);
        r.overruns = t.overruns_total;
        if (ig_app_outputs(&app)->state == IG_MONITOR_RUN) {
            r.run_cycles++;
        }
        if (ig_sim_node_watchdog_expired(mon)) {
            r.wd_expired = true;
        }
        /* let the monitor's frames cross the wire before the drives act */
        ig_sim_bus_advance(&bus, cfg.cycle_us / 2u);
        while (ig_hal_can_receive(&pl_hal, &f) == IG_OK) {
            hash_frame(&r.hash, &f);
            ig_native_msg m;
            if (ig_native_decode(&rx, &f, &m) == IG_OK && m.kind == IG_NATIVE_MSG_VEL_CLAMPED) {
                clamped[0] = m.vel_group.dq_rad_s[0];
                clamped[1] = m.vel_group.dq_rad_s[1];
                r.clamped_frames++;
                for (unsigned j = 0; j < 2; j++) {
                    const double ex = fabs((double)clamped[j]) - fabs((double)request);
                    if (ex > r.max_excess) {
                        r.max_excess = ex;
                    }
                }
            }
        }
        ig_native_rx_cycle_end(&rx);
        for (unsigned j = 0; j < 2; j++) {
            /* first-order lag; trapezoid position update */
            const double dq_new = dq[j] + (dt / 0.02) * ((double)clamped[j] - dq[j]);
            q[j] += 0.5 * (dq[j] + dq_new) * dt;
            dq[j] = dq_new;
        }
    }
    r.kicks = mon->watchdog_kicks;
    r.tx_full = ig_app_get_counters(&app)->tx_full;
    return r;
}

static void test_loop_runs_clamps_and_is_deterministic(void)
{
    /* 500 Hz on a 1 Mbit/s wire: 2 joint states + 1 request + 1 clamped +
     * 1 status = 5 x 135 us per 2 ms cycle, plus diagnostics and heartbeat */
    loop_result a = run_loop(1000000u, 500u, 1500u, 0.8f);
    loop_result b = run_loop(1000000u, 500u, 1500u, 0.8f);
    IG_CHECK_EQ_U(a.hash, b.hash);
    IG_CHECK_GT(a.run_cycles, 1000u);
    IG_CHECK_GT(a.clamped_frames, 1400u);
    IG_CHECK_LE(a.max_excess, 1e-6);
    IG_CHECK_EQ_U(a.overruns, 0u);
    IG_CHECK(!a.wd_expired);
    IG_CHECK_EQ_U(a.kicks, 1500u);
    IG_CHECK_EQ_U(a.tx_full, 0u);
    /* another request gives another trace */
    loop_result c = run_loop(1000000u, 500u, 1500u, 0.5f);
    IG_CHECK(c.hash != a.hash);
}

static void test_overloaded_bus_starves_the_watchdog(void)
{
    /* 20 kbit/s: one 135-bit frame takes 6.75 ms, so the monitor's own
     * frames (>= 2 per 2 ms cycle) back up until its TX queue is full */
    loop_result r = run_loop(20000u, 500u, 400u, 0.3f);
    IG_CHECK_GT(r.tx_full, 0u);
    IG_CHECK_LT(r.kicks, 400u);
    IG_CHECK(r.wd_expired);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_loop_runs_clamps_and_is_deterministic);
    IG_RUN(test_overloaded_bus_starves_the_watchdog);
    return ig_test_finish();
}
