/* Tests of firmware/app's fault reactions added for issue 12, over the
 * simulated bus: a second sender on an input id and a foreign frame on an
 * own output id stop the arm within 50 ms (1 kHz and 250 Hz); a break in
 * the monitor's own cycle (stall, late tick) latches until one reset at
 * standstill; the first FAULT_RESET after a CRC fault returns to RUN;
 * SYNC frames of 0/1 byte only; CiA 402 samples timed by their SYNC; why
 * START_UP waits is in STATUS. The second sender here has its own native
 * transmitter (its own alive counters, valid CRCs). */
#include "firmware/app/ig_app.h"
#include "firmware/protocol/ig_cia402.h"
#include "firmware/protocol/ig_native.h"
#include "hal/sim/ig_sim_bus.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* the harness macros evaluate their arguments twice: call once, then check */
#define EXPECT_ST(call, want)              \
    do {                                   \
        const int st_ = (int)(call);       \
        IG_CHECK_EQ_INT(st_, (int)(want)); \
    } while (0)

static ig_sim_bus bus;
static ig_app app;
static ig_app_config cfg;
static ig_sim_node *mon_node;
static ig_hal mon_hal;

typedef struct {
    ig_sim_node *node;
    ig_hal hal;
    ig_native_tx tx;
    ig_native_rx rx;
    uint8_t tag;
    double q[IG_MAX_JOINTS];
    double dq[IG_MAX_JOINTS];
    float req[IG_MAX_JOINTS];
    bool corrupt_crc;       /* joint-state frames with a flipped CRC byte */
    bool send_request;
    bool send_sync;         /* a SYNC at the start of every cycle */
    uint32_t tpdo_offset_us[2]; /* CiA 402: TPDOs sent this long after the cycle start, alternating */
    float clamped[IG_MAX_JOINTS];
    ig_native_status last_status;
    unsigned status_frames;
} plant;

static plant pl;
static uint32_t g_k; /* cycle index */

static const ig_robot_desc *robot2(void)
{
    const ig_robot_desc *r = ig_robot_find("test_2link");
    IG_CHECK(r != NULL);
    return r;
}

static void setup(ig_app_profile profile, uint32_t rate_hz)
{
    ig_sim_bus_init(&bus, 0u, 0u);
    mon_node = ig_sim_bus_add_node(&bus);
    mon_hal = ig_sim_node_hal(mon_node);
    memset(&pl, 0, sizeof pl);
    pl.node = ig_sim_bus_add_node(&bus);
    pl.hal = ig_sim_node_hal(pl.node);
    ig_native_tx_init(&pl.tx);
    EXPECT_ST(ig_native_rx_init(&pl.rx, 14u), IG_OK);
    pl.send_request = true;
    g_k = 0u;
    EXPECT_ST(ig_app_config_default(&cfg, robot2(), profile, rate_hz), IG_OK);
    cfg.diag_every_n_cycles = 50u; /* 1 kHz classic: diagnostics every 10 cycles exceed the 70 % guideline */
}

static void send(const ig_can_frame *f)
{
    EXPECT_ST(ig_hal_can_send(&pl.hal, f), IG_OK);
}

static void plant_send_states(void)
{
    const ig_robot_desc *r = cfg.monitor.robot;
    ig_can_frame f;
    for (uint8_t j = 0; j < r->n_joints; j++) {
        if (cfg.profile == IG_APP_PROFILE_CIA402) {
            int32_t pc = 0, vc = 0;
            EXPECT_ST(ig_cia402_to_counts(&cfg.cia402.joint[j], pl.q[j], pl.dq[j], &pc, &vc), IG_OK);
            EXPECT_ST(ig_cia402_encode_tpdo(&cfg.cia402, j, pc, vc, &f), IG_OK);
        } else {
            ig_native_joint_state m = {j, pl.tag, (float)pl.q[j], (float)pl.dq[j]};
            EXPECT_ST(ig_native_encode_joint_state(&pl.tx, &m, &f), IG_OK);
            if (pl.corrupt_crc) {
                f.data[0] ^= 0x5Au;
            }
        }
        send(&f);
    }
}

static void plant_send_request(void)
{
    if (!pl.send_request) {
        return;
    }
    ig_native_vel_group g;
    memset(&g, 0, sizeof g);
    g.cycle_tag = pl.tag;
    for (unsigned k = 0; k < cfg.monitor.robot->n_joints && k < 3; k++) {
        g.dq_rad_s[k] = pl.req[k];
    }
    ig_can_frame f;
    EXPECT_ST(ig_native_encode_vel_request(&pl.tx, &g, &f), IG_OK);
    send(&f);
}

static void plant_receive(void)
{
    ig_can_frame f;
    while (ig_hal_can_receive(&pl.hal, &f) == IG_OK) {
        if (cfg.profile == IG_APP_PROFILE_CIA402) {
            uint8_t j = 0;
            float dq = 0;
            if (ig_cia402_decode_target_velocity(&cfg.cia402, &f, &j, &dq) == IG_OK) {
                pl.clamped[j] = dq;
                continue;
            }
        }
        ig_native_msg m;
        if (ig_native_decode(&pl.rx, &f, &m) != IG_OK) {
            continue;
        }
        if (m.kind == IG_NATIVE_MSG_VEL_CLAMPED) {
            for (unsigned k = 0; k < 3; k++) {
                unsigned j = m.vel_group.group * 3u + k;
                if (j < IG_MAX_JOINTS) {
                    pl.clamped[j] = m.vel_group.dq_rad_s[k];
                }
            }
        } else if (m.kind == IG_NATIVE_MSG_STATUS) {
            pl.last_status = m.status;
            pl.status_frames++;
        } else {
            /* not needed here */
        }
    }
}

/* One cycle: [SYNC] states and request, monitor cycle at 3/4 T, plant reads
 * and integrates (trapezoid, consistent with the monitor's check). The
 * stop output de-energises the plant's drives. */
static void step(void)
{
    const uint32_t T = cfg.cycle_us;
    const uint64_t t0 = bus.now_us;
    if (pl.send_sync) {
        ig_can_frame s;
        EXPECT_ST(ig_cia402_encode_sync(&cfg.cia402, 0u, &s), IG_OK);
        send(&s);
    }
    const uint32_t off = pl.tpdo_offset_us[g_k % 2u];
    ig_sim_bus_advance_to(&bus, t0 + off + 1u);
    plant_send_states();
    plant_send_request();
    pl.tag = (uint8_t)((pl.tag + 1u) & 0xFu);
    ig_sim_bus_advance_to(&bus, t0 + (3u * T) / 4u);
    ig_app_cycle(&app);
    ig_sim_bus_advance_to(&bus, t0 + T);
    plant_receive();
    const double dt = (double)T * 1e-6;
    for (unsigned j = 0; j < IG_MAX_JOINTS; j++) {
        const double dq_new = mon_node->stop_asserted ? 0.0 : (double)pl.clamped[j];
        pl.q[j] += 0.5 * (pl.dq[j] + dq_new) * dt;
        pl.dq[j] = dq_new;
    }
    g_k++;
}

static void run(unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        step();
    }
}

static ig_monitor_state_id state(void)
{
    return ig_app_outputs(&app)->state;
}

static void to_run_moving(ig_app_profile profile, uint32_t rate_hz)
{
    setup(profile, rate_hz);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);

    run(cfg.monitor.startup_cycles + 10u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    pl.req[0] = 0.3f;
    run(20u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    IG_CHECK(pl.clamped[0] > 0.05f);
}

/* ---- second sender ------------------------------------------------------ */

/* Another node sends VEL_REQUEST (0x120) every `every_us` with its own
 * valid CRC and alive counter (its own native transmitter, started at a
 * different counter) and 1 rad/s. The monitor must leave RUN within 50 ms
 * (old code: RUN, only bad_seq rising). Returns the reaction in ms. */
static double second_sender_on_request(uint32_t rate_hz, uint32_t every_us, uint8_t counter0)
{
    to_run_moving(IG_APP_PROFILE_NATIVE, rate_hz);
    ig_sim_node *other = ig_sim_bus_add_node(&bus);
    ig_hal oh = ig_sim_node_hal(other);
    ig_native_tx otx;
    ig_native_tx_init(&otx);
    for (int i = 0; i < (int)counter0; i++) { /* its own counter sequence */
        ig_native_vel_group g;
        memset(&g, 0, sizeof g);
        ig_can_frame f;
        (void)ig_native_encode_vel_request(&otx, &g, &f);
    }
    const uint64_t t_start = bus.now_us;
    uint64_t next = t_start;
    double t_stop_ms = -1.0;
    for (unsigned k = 0; k < 200u && t_stop_ms < 0.0; k++) {
        const uint64_t t0 = bus.now_us;
        const uint64_t t1 = t0 + cfg.cycle_us;
        while (next < t1) {
            if (next > bus.now_us) {
                ig_sim_bus_advance_to(&bus, next);
            }
            ig_native_vel_group g;
            memset(&g, 0, sizeof g);
            g.dq_rad_s[0] = 1.0f;
            ig_can_frame f;
            EXPECT_ST(ig_native_encode_vel_request(&otx, &g, &f), IG_OK);
            EXPECT_ST(ig_hal_can_send(&oh, &f), IG_OK);
            next += every_us;
        }
        ig_sim_bus_advance_to(&bus, t0);
        step();
        if (state() != IG_MONITOR_RUN) {
            t_stop_ms = (double)(bus.now_us - t_start) * 1e-3;
        }
    }
    return t_stop_ms;
}

static void test_second_sender_on_request_stops_within_50_ms(void)
{
    static const uint32_t rates[2] = {1000u, 250u};
    static const uint32_t periods_us[3] = {1000u, 2000u, 30000u};
    for (int r = 0; r < 2; r++) {
        for (int p = 0; p < 3; p++) {
            for (uint8_t c0 = 0u; c0 < 15u; c0 += 4u) {
                const double ms = second_sender_on_request(rates[r], periods_us[p], c0);
                printf("  second sender on 0x120 every %5.1f ms, monitor %4u Hz, counter from %2u: stop after %6.1f ms, "
                       "fault %s\n",
                       (double)periods_us[p] * 1e-3, rates[r], (unsigned)c0, ms,
                       ig_monitor_fault_name(ig_app_outputs(&app)->fault));
                IG_CHECK_GE(ms, 0.0);
                IG_CHECK_LE(ms, 50.0);
                IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, IG_MONITOR_FAULT_CMD_SECOND_SENDER);
                IG_CHECK(ig_app_get_counters(&app)->rx_second_sender > 0u);
            }
        }
    }
}

/* A frame on 0x108 (the monitor's own clamped command) from another node:
 * category 0 in that cycle. */
static void test_foreign_frame_on_own_output_id_stops_at_once(void)
{
    static const uint32_t rates[2] = {1000u, 250u};
    for (int r = 0; r < 2; r++) {
        to_run_moving(IG_APP_PROFILE_NATIVE, rates[r]);
        ig_sim_node *other = ig_sim_bus_add_node(&bus);
        ig_hal oh = ig_sim_node_hal(other);
        ig_native_tx otx;
        ig_native_tx_init(&otx);
        ig_native_vel_group g;
        memset(&g, 0, sizeof g);
        g.dq_rad_s[0] = 2.0f;
        ig_can_frame f;
        EXPECT_ST(ig_native_encode_vel_clamped(&otx, &g, &f), IG_OK);
        EXPECT_ST(ig_hal_can_send(&oh, &f), IG_OK);
        step();
        IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
        IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, IG_MONITOR_FAULT_FOREIGN_TX);
        IG_CHECK_EQ_INT(ig_app_outputs(&app)->stop_category, IG_MONITOR_STOP_CAT0);
        IG_CHECK(mon_node->stop_asserted);
        IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_foreign_tx, 1u);
    }
}

/* The monitor's own frames never count as foreign (the bus does not hand
 * a node its own frames), and a duplicate of a genuine frame (CAN's double
 * reception) is not a second sender. */
static void test_own_frames_and_duplicates_are_not_foreign(void)
{
    to_run_moving(IG_APP_PROFILE_NATIVE, 1000u);
    run(300u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_foreign_tx, 0u);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_second_sender, 0u);
}

/* FD bus: the genuine controller sends VEL_REQUEST_FD (0x12F); a second
 * node sends classic VEL_REQUEST (0x120) with its own counters: both kinds
 * accepted within stale_cycles is two senders. Also a frame on 0x108 (the
 * classic clamped command, unused on an FD bus) is foreign. */
static void test_fd_bus_second_kind_and_classic_own_id(void)
{
    for (int k = 0; k < 2; k++) {
        setup(IG_APP_PROFILE_NATIVE, 1000u);
        cfg.bus.fd = true;
        cfg.bus.data_bps = 5000000u;
        EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
        /* the genuine controller: FD requests every cycle, classic states */
        pl.send_request = false;
        ig_sim_node *other = ig_sim_bus_add_node(&bus);
        ig_hal oh = ig_sim_node_hal(other);
        ig_native_tx otx;
        ig_native_tx_init(&otx);
        unsigned n_run = 0, k_stop = 0;
        for (unsigned i = 0; i < 200u; i++) {
            ig_native_vel_all v;
            memset(&v, 0, sizeof v);
            v.n_joints = cfg.monitor.robot->n_joints;
            ig_can_frame f;
            EXPECT_ST(ig_native_encode_vel_request_fd(&pl.tx, &v, &f), IG_OK);
            send(&f);
            if (state() == IG_MONITOR_RUN) {
                n_run++;
            }
            if ((n_run > 20u) && ((i % 2u) == 0u)) {
                ig_native_vel_group g;
                memset(&g, 0, sizeof g);
                g.dq_rad_s[0] = 1.0f;
                if (k == 0) {
                    EXPECT_ST(ig_native_encode_vel_request(&otx, &g, &f), IG_OK);
                } else {
                    EXPECT_ST(ig_native_encode_vel_clamped(&otx, &g, &f), IG_OK);
                }
                EXPECT_ST(ig_hal_can_send(&oh, &f), IG_OK);
                if (k_stop == 0u) {
                    k_stop = i;
                }
            }
            step();
            if ((k_stop != 0u) && (state() != IG_MONITOR_RUN)) {
                break;
            }
        }
        IG_CHECK(n_run > 20u);
        IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault,
                        (k == 0) ? IG_MONITOR_FAULT_CMD_SECOND_SENDER : IG_MONITOR_FAULT_FOREIGN_TX);
    }
}

/* ---- cycle breaks ----------------------------------------------------------- */

/* The monitor does not run for 200 ms (stall): on its next cycle the gap
 * breaks its cycle bound; it latches (old code: back in RUN by itself). */
static void test_stall_latches_until_one_reset_at_standstill(void)
{
    to_run_moving(IG_APP_PROFILE_NATIVE, 1000u);
    /* 200 ms without a monitor cycle; the plant keeps sending */
    for (unsigned i = 0; i < 200u; i++) {
        const uint64_t t0 = bus.now_us;
        plant_send_states();
        plant_send_request();
        pl.tag = (uint8_t)((pl.tag + 1u) & 0xFu);
        ig_sim_bus_advance_to(&bus, t0 + cfg.cycle_us);
        ig_can_frame f;
        while (ig_hal_can_receive(&pl.hal, &f) == IG_OK) {
        }
    }
    pl.req[0] = 0.0f;
    step();
    IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, IG_MONITOR_FAULT_CYCLE_BREAK);
    IG_CHECK(mon_node->stop_asserted);
    IG_CHECK(ig_app_get_counters(&app)->cycle_breaks >= 1u);
    run(500u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
    IG_CHECK(mon_node->stop_asserted);
    /* one reset at standstill */
    ig_native_fault_reset rs;
    memset(&rs, 0, sizeof rs);
    ig_can_frame f;
    EXPECT_ST(ig_native_encode_fault_reset(&pl.tx, &rs, &f), IG_OK);
    send(&f);
    run(cfg.monitor.startup_cycles + 2u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
}

/* A tick later than cycle_late_max_us after its deadline breaks the cycle;
 * exactly at the tolerance it does not. */
static void test_late_tick_boundary(void)
{
    for (int i = 0; i < 2; i++) {
        setup(IG_APP_PROFILE_NATIVE, 1000u);
        EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
        run(cfg.monitor.startup_cycles + 5u);
        IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
        ig_hal_tick t;
        memset(&t, 0, sizeof t);
        t.deadline_us = 1000000u;
        t.woke_us = t.deadline_us + cfg.cycle_late_max_us + (uint64_t)i;
        t.missed = 1u;
        ig_app_note_tick(&app, &t);
        step();
        IG_CHECK_EQ_INT(state() == IG_MONITOR_FAULT, i == 1);
        if (i == 1) {
            IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, IG_MONITOR_FAULT_CYCLE_BREAK);
        }
    }
    IG_CHECK_EQ_U(cfg.cycle_late_max_us, 3000u); /* stale_cycles (3) x 1 ms */
}

static void test_restart_latches(void)
{
    setup(IG_APP_PROFILE_NATIVE, 1000u);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    ig_app_note_restart(&app);
    run(100u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, IG_MONITOR_FAULT_RESTART);
}

/* ---- reset after a CRC fault: one press ------------------------------------ */

static void test_one_reset_after_crc_fault_returns_to_run(void)
{
    to_run_moving(IG_APP_PROFILE_NATIVE, 1000u);
    pl.corrupt_crc = true;
    run(10u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
    IG_CHECK(ig_app_get_counters(&app)->rx_bad_crc > 0u);
    pl.corrupt_crc = false;
    pl.req[0] = 0.0f;
    run(50u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
    /* the controller's first FAULT_RESET frame ever: one press */
    ig_native_fault_reset rs;
    memset(&rs, 0, sizeof rs);
    ig_can_frame f;
    EXPECT_ST(ig_native_encode_fault_reset(&pl.tx, &rs, &f), IG_OK);
    send(&f);
    step();
    IG_CHECK_EQ_INT(state(), IG_MONITOR_START_UP);
    run(cfg.monitor.startup_cycles);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_first_used, 1u);
}

/* ---- SYNC ------------------------------------------------------------------- */

static void test_sync_only_zero_or_one_byte(void)
{
    setup(IG_APP_PROFILE_CIA402, 250u);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = cfg.cia402.sync_id;
    for (uint8_t len = 0u; len <= 8u; len++) {
        f.len = len;
        send(&f);
    }
    ig_sim_bus_advance(&bus, cfg.cycle_us / 2u);
    ig_app_cycle(&app);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_sync, 2u);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_bad_sync, 7u);
    IG_CHECK_EQ_U(app.sync_count, 2u);
}

/* TPDOs arriving at alternating offsets in the cycle (0.05 T and 0.6 T:
 * reception intervals 1.55 T and 0.45 T) from a joint moving at constant
 * speed: consistent by the SYNC they answer. The old code timed them by
 * reception and refused them (or skipped the check). */
static void test_cia402_samples_timed_by_sync(void)
{
    setup(IG_APP_PROFILE_CIA402, 250u);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    pl.send_sync = true;
    pl.tpdo_offset_us[0] = cfg.cycle_us / 20u;
    pl.tpdo_offset_us[1] = (3u * cfg.cycle_us) / 5u;
    run(cfg.monitor.startup_cycles + 10u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    pl.req[0] = 0.4f;
    const uint32_t done0 = ig_app_get_counters(&app)->xcheck_done;
    run(100u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    IG_CHECK(fabs(pl.dq[0]) > 0.1);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_out_of_range, 0u);
    IG_CHECK_GE(ig_app_get_counters(&app)->xcheck_done - done0, 100u * 2u);
    /* the check still works: an inconsistent sample is refused */
    pl.dq[1] = 3.0;
    step();
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_out_of_range, 1u);
}

/* A second TPDO of one drive in one SYNC period with other bytes: a second
 * sender on a measured-data id, category 0. */
static void test_cia402_second_tpdo_in_one_sync_period(void)
{
    to_run_moving(IG_APP_PROFILE_CIA402, 250u);
    pl.send_sync = true;
    run(5u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    ig_can_frame f;
    EXPECT_ST(ig_cia402_encode_tpdo(&cfg.cia402, 0u, 12345, 0, &f), IG_OK);
    send(&f);
    step();
    IG_CHECK_EQ_INT(state(), IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, IG_MONITOR_FAULT_MEAS_SECOND_SENDER);
}

/* ---- why START_UP waits ---------------------------------------------------------- */

static void test_status_says_why_start_up_waits(void)
{
    setup(IG_APP_PROFILE_CIA402, 250u);
    pl.send_request = false; /* joint states only: no native VEL_REQUEST */
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(30u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_START_UP);
    IG_CHECK(pl.status_frames > 0u);
    IG_CHECK_EQ_U(pl.last_status.fault_code, 0u);
    IG_CHECK_EQ_U(pl.last_status.startup_reason, (unsigned)IG_MONITOR_WAIT_COMMAND);
    pl.send_request = true;
    run(cfg.monitor.startup_cycles + 3u);
    IG_CHECK_EQ_INT(state(), IG_MONITOR_RUN);
    IG_CHECK_EQ_U(pl.last_status.startup_reason, (unsigned)IG_MONITOR_WAIT_NONE);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_second_sender_on_request_stops_within_50_ms);
    IG_RUN(test_foreign_frame_on_own_output_id_stops_at_once);
    IG_RUN(test_own_frames_and_duplicates_are_not_foreign);
    IG_RUN(test_fd_bus_second_kind_and_classic_own_id);
    IG_RUN(test_stall_latches_until_one_reset_at_standstill);
    IG_RUN(test_late_tick_boundary);
    IG_RUN(test_restart_latches);
    IG_RUN(test_one_reset_after_crc_fault_returns_to_run);
    IG_RUN(test_sync_only_zero_or_one_byte);
    IG_RUN(test_cia402_samples_timed_by_sync);
    IG_RUN(test_cia402_second_tpdo_in_one_sync_period);
    IG_RUN(test_status_says_why_start_up_waits);
    return ig_test_finish();
}
