/* Tests of firmware/app over the simulated bus: frames in -> clamped frames
 * out, ages of stale data, bad CRC / length counted and ignored, bus-off and
 * a forced stop end in the stop output, watchdog only after complete
 * cycles, stop output read-back, config ack, CiA 402 profile, refusal of a
 * configuration whose bus load cannot fit. */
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

#define RATE_HZ 100u

static ig_sim_bus bus;
static ig_app app;
static ig_app_config cfg;

typedef struct {
    ig_sim_node *node;
    ig_hal hal;
    ig_native_tx tx;
    ig_native_rx rx;
    uint8_t tag;
    double q[IG_MAX_JOINTS];
    double dq[IG_MAX_JOINTS];
    float req[IG_MAX_JOINTS];
    bool send_joint[IG_MAX_JOINTS];
    bool send_request;
    /* what the monitor sent, decoded */
    float clamped[IG_MAX_JOINTS];
    unsigned clamped_frames;
    unsigned status_frames;
    unsigned diag_frames;
    unsigned heartbeat_frames;
    unsigned ack_frames;
    ig_native_status last_status;
    ig_native_config_ack last_ack;
    unsigned rpdo_frames;
    uint32_t last_uptime_ms;
} plant;

static plant pl;
static ig_sim_node *mon_node;
static ig_hal mon_hal;

static const ig_robot_desc *robot2(void)
{
    const ig_robot_desc *r = ig_robot_find("test_2link");
    IG_CHECK(r != NULL);
    return r;
}

static void setup(ig_app_profile profile)
{
    ig_sim_bus_init(&bus, 0u, 0u);
    mon_node = ig_sim_bus_add_node(&bus);
    mon_hal = ig_sim_node_hal(mon_node);
    memset(&pl, 0, sizeof pl);
    pl.node = ig_sim_bus_add_node(&bus);
    pl.hal = ig_sim_node_hal(pl.node);
    ig_native_tx_init(&pl.tx);
    EXPECT_ST(ig_native_rx_init(&pl.rx, 14u), IG_OK);
    for (unsigned j = 0; j < IG_MAX_JOINTS; j++) {
        pl.send_joint[j] = true;
    }
    pl.send_request = true;
    EXPECT_ST(ig_app_config_default(&cfg, robot2(), profile, RATE_HZ), IG_OK);
}

static void plant_send(void)
{
    const ig_robot_desc *r = cfg.monitor.robot;
    ig_can_frame f;
    for (uint8_t j = 0; j < r->n_joints; j++) {
        if (!pl.send_joint[j]) {
            continue;
        }
        if (cfg.profile == IG_APP_PROFILE_CIA402) {
            int32_t pc = 0, vc = 0;
            EXPECT_ST(ig_cia402_to_counts(&cfg.cia402.joint[j], pl.q[j], pl.dq[j], &pc, &vc), IG_OK);
            EXPECT_ST(ig_cia402_encode_tpdo(&cfg.cia402, j, pc, vc, &f), IG_OK);
        } else {
            ig_native_joint_state m = {j, pl.tag, (float)pl.q[j], (float)pl.dq[j]};
            EXPECT_ST(ig_native_encode_joint_state(&pl.tx, &m, &f), IG_OK);
        }
        EXPECT_ST(ig_hal_can_send(&pl.hal, &f), IG_OK);
    }
    if (pl.send_request) {
        ig_native_vel_group g;
        memset(&g, 0, sizeof g);
        g.group = 0;
        g.cycle_tag = pl.tag;
        for (unsigned k = 0; k < r->n_joints && k < 3; k++) {
            g.dq_rad_s[k] = pl.req[k];
        }
        EXPECT_ST(ig_native_encode_vel_request(&pl.tx, &g, &f), IG_OK);
        EXPECT_ST(ig_hal_can_send(&pl.hal, &f), IG_OK);
    }
    pl.tag = (uint8_t)((pl.tag + 1u) & 0xFu);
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
                pl.rpdo_frames++;
                continue;
            }
        }
        ig_native_msg m;
        if (ig_native_decode(&pl.rx, &f, &m) != IG_OK) {
            continue;
        }
        switch (m.kind) {
        case IG_NATIVE_MSG_VEL_CLAMPED:
            for (unsigned k = 0; k < 3; k++) {
                unsigned j = m.vel_group.group * 3u + k;
                if (j < IG_MAX_JOINTS) {
                    pl.clamped[j] = m.vel_group.dq_rad_s[k];
                }
            }
            pl.clamped_frames++;
            break;
        case IG_NATIVE_MSG_STATUS:
            pl.status_frames++;
            pl.last_status = m.status;
            break;
        case IG_NATIVE_MSG_DIAG_POINT:
        case IG_NATIVE_MSG_DIAG_FORCES:
            pl.diag_frames++;
            break;
        case IG_NATIVE_MSG_HEARTBEAT:
            pl.heartbeat_frames++;
            pl.last_uptime_ms = m.heartbeat.uptime_ms;
            break;
        case IG_NATIVE_MSG_CONFIG_ACK:
            pl.ack_frames++;
            pl.last_ack = m.config_ack;
            break;
        default:
            break;
        }
    }
}

/* One lockstep cycle: plant sends, bus delivers, monitor cycle, bus delivers,
 * plant reads, plant integrates its joints with the clamped command. */
static void step(void)
{
    plant_send();
    ig_sim_bus_advance(&bus, cfg.cycle_us / 2u);
    ig_app_cycle(&app);
    ig_sim_bus_advance(&bus, cfg.cycle_us - cfg.cycle_us / 2u);
    plant_receive();
    const double dt = (double)cfg.cycle_us * 1e-6;
    for (unsigned j = 0; j < IG_MAX_JOINTS; j++) {
        /* trapezoid: consistent with the monitor's velocity check */
        const double dq_new = (double)pl.clamped[j];
        pl.q[j] += 0.5 * (pl.dq[j] + dq_new) * dt;
        pl.dq[j] = dq_new;
    }
}

static void run(unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        step();
    }
}

static void test_default_config_is_accepted(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    /* the stop output is asserted until the monitor has valid data */
    IG_CHECK(mon_node->stop_asserted);
    IG_CHECK(ig_app_stop_asserted(&app));
    IG_CHECK(mon_node->filters_set);
    IG_CHECK(mon_node->watchdog_started);
}

static void test_frames_in_clamped_frames_out(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(50); /* start-up with zero request */
    const ig_monitor_outputs *o = ig_app_outputs(&app);
    IG_CHECK_EQ_INT(o->state, IG_MONITOR_RUN);
    IG_CHECK(!mon_node->stop_asserted);
    pl.req[0] = 0.5f;
    pl.req[1] = -0.4f;
    unsigned checked = 0;
    for (unsigned i = 0; i < 100; i++) {
        step();
        const float *out = ig_app_outputs(&app)->dq_out_rad_s;
        for (unsigned j = 0; j < 2; j++) {
            /* the frame carries the monitor's output rounded toward zero
             * at 1e-3 rad/s (ig_native.h): never more, at most one step less */
            IG_CHECK_LE(fabs((double)pl.clamped[j]), fabs((double)out[j]) + 1e-6);
            IG_CHECK_LE(fabs((double)out[j]) - fabs((double)pl.clamped[j]), 1e-3 + 1e-6);
            /* and never more than was requested, same sign */
            IG_CHECK_LE(fabs((double)pl.clamped[j]), fabs((double)pl.req[j]) + 1e-6);
            IG_CHECK(pl.clamped[j] * pl.req[j] >= 0.0f);
            checked++;
        }
    }
    IG_CHECK_EQ_U(checked, 200u);
    /* one clamped frame per cycle for 2 joints (one group) and one status;
     * the plant's E2E receiver only synchronises on the first frame of
     * each id (INITIAL), so it decodes one less of each */
    IG_CHECK_EQ_U(pl.clamped_frames, 150u - 1u);
    IG_CHECK_EQ_U(pl.status_frames, 150u - 1u);
    /* diagnostics every 10 cycles: 1 point frame per monitored point + forces */
    const unsigned pts = robot2()->n_points;
    IG_CHECK_EQ_U(pl.diag_frames, (15u - 1u) * (pts + 1u));
    IG_CHECK_EQ_U(pl.heartbeat_frames, 150u / (RATE_HZ / 10u) - 1u);
    /* the last heartbeat went out in cycle 150: 150 x 10 ms of uptime */
    IG_CHECK_EQ_U(pl.last_uptime_ms, 150u * (1000u / RATE_HZ));
    const ig_app_counters *c = ig_app_get_counters(&app);
    IG_CHECK_EQ_U(c->rx_bad_crc, 0u);
    IG_CHECK_EQ_U(c->cycles, 150u);
    /* watchdog kicked after every complete cycle */
    IG_CHECK_EQ_U(mon_node->watchdog_kicks, 150u);
    IG_CHECK_EQ_INT(pl.last_status.state, IG_MONITOR_RUN);
}

static void test_stale_joint_age_counts_cycles(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(30);
    IG_CHECK_EQ_U(ig_app_inputs(&app)->meas_age_cycles[1], 0u);
    pl.send_joint[1] = false;
    for (unsigned k = 1; k <= 5; k++) {
        step();
        IG_CHECK_EQ_U(ig_app_inputs(&app)->meas_age_cycles[1], k);
        IG_CHECK_EQ_U(ig_app_inputs(&app)->meas_age_cycles[0], 0u);
    }
    /* joints beyond the robot never arrived */
    IG_CHECK_EQ_U(ig_app_inputs(&app)->meas_age_cycles[2], IG_MONITOR_AGE_NEVER);
    /* long enough and the monitor leaves RUN (stale data is a fault) */
    run(40);
    IG_CHECK(ig_app_outputs(&app)->state != IG_MONITOR_RUN);
    IG_CHECK(ig_app_outputs(&app)->counters.meas_stale > 0u);
}

/* corrupt every JOINT_STATE frame of joint 0 while armed */
static bool corrupt_armed;
static ig_sim_fault_action corrupt_joint0(void *ctx, uint8_t src, ig_can_frame *f, uint32_t *delay_us)
{
    (void)ctx;
    (void)delay_us;
    if (corrupt_armed && src == pl.node->index && f->id == IG_NATIVE_ID_JOINT_STATE_BASE) {
        f->data[4] ^= 0x01u; /* a payload bit: the CRC no longer matches */
    }
    return IG_SIM_FAULT_PASS;
}

static void test_bad_crc_counted_and_ignored(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    ig_sim_bus_set_fault_hook(&bus, corrupt_joint0, NULL);
    run(30);
    const float q_before = ig_app_inputs(&app)->q_rad[0];
    pl.q[0] += 0.2; /* a value that must not get through */
    corrupt_armed = true;
    run(2);
    corrupt_armed = false;
    const ig_app_counters *c = ig_app_get_counters(&app);
    IG_CHECK_EQ_U(c->rx_bad_crc, 2u);
    IG_CHECK_EQ_DBL(ig_app_inputs(&app)->q_rad[0], q_before);
    IG_CHECK_EQ_U(ig_app_inputs(&app)->meas_age_cycles[0], 2u);
    ig_sim_bus_set_fault_hook(&bus, NULL, NULL);
}

static void test_wrong_length_counted_unknown_filtered(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(5);
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = IG_NATIVE_ID_JOINT_STATE_BASE;
    f.len = 5;
    EXPECT_ST(ig_hal_can_send(&pl.hal, &f), IG_OK);
    f.id = 0x7FF; /* not ours: the filter keeps it out */
    f.len = 8;
    EXPECT_ST(ig_hal_can_send(&pl.hal, &f), IG_OK);
    const uint32_t rx_before = ig_app_get_counters(&app)->rx_frames;
    step();
    const ig_app_counters *c = ig_app_get_counters(&app);
    IG_CHECK_EQ_U(c->rx_bad_length, 1u);
    /* 2 joint states + 1 request + the bad-length frame; 0x7FF never arrived */
    IG_CHECK_EQ_U(c->rx_frames - rx_before, 4u);
}

static void test_bus_off_asserts_stop_output(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(30);
    IG_CHECK(!mon_node->stop_asserted);
    ig_sim_node_set_bus_state(mon_node, IG_HAL_BUS_OFF);
    step();
    IG_CHECK(mon_node->stop_asserted);
    IG_CHECK(ig_app_stop_asserted(&app));
    const ig_app_counters *c = ig_app_get_counters(&app);
    IG_CHECK_EQ_U(c->bus_off_events, 1u);
    IG_CHECK_EQ_U(c->rx_error_frames, 1u);
    /* the command is withdrawn: the monitor's output goes to zero */
    ig_sim_node_set_bus_state(mon_node, IG_HAL_BUS_ACTIVE);
    run(20);
    IG_CHECK(mon_node->stop_asserted); /* latched until a reset */
    for (unsigned j = 0; j < 2; j++) {
        IG_CHECK_EQ_DBL(ig_app_outputs(&app)->dq_out_rad_s[j], 0.0);
    }
}

static void test_forced_safe_stop_ends_with_stop_output(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(30);
    pl.req[0] = 0.3f;
    run(20);
    IG_CHECK(fabs((double)pl.clamped[0]) > 0.0);
    ig_app_request_safe_stop(&app);
    IG_CHECK(!ig_app_safe_stop_complete(&app));
    unsigned n = 0;
    while (!ig_app_safe_stop_complete(&app) && n < 5000u) {
        step();
        n++;
    }
    IG_CHECK(ig_app_safe_stop_complete(&app));
    IG_CHECK(mon_node->stop_asserted);
    IG_CHECK_LE(n, cfg.safe_stop_timeout_cycles);
    IG_CHECK_EQ_DBL(pl.clamped[0], 0.0);
    IG_CHECK(ig_app_outputs(&app)->state == IG_MONITOR_SAFE_STOP || ig_app_outputs(&app)->state == IG_MONITOR_FAULT);
}

static void test_stop_output_readback_mismatch_latches(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(30);
    ig_sim_node_set_stop_stuck(mon_node, true, true); /* output stuck asserted */
    step();
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->stop_output_mismatch, 1u);
    IG_CHECK(ig_app_stop_asserted(&app));
}

static void test_config_request_acknowledged(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(40); /* RUN at standstill */
    ig_native_config_request rq;
    memset(&rq, 0, sizeof rq);
    rq.payload.mass_kg = 0.5f;
    rq.payload.com_m[2] = 0.05f;
    ig_can_frame f;
    EXPECT_ST(ig_native_encode_config_request(&pl.tx, &rq, false, &f), IG_OK);
    /* the first frame of an event id is usable (issue 12: it used to only
     * synchronise the E2E receiver, so one request did nothing) */
    EXPECT_ST(ig_hal_can_send(&pl.hal, &f), IG_OK);
    step();
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->payload_status, IG_MONITOR_PAYLOAD_APPLIED);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_first_used, 1u);
    /* the plant's receiver also drops the first ack (E2E INITIAL): one more */
    EXPECT_ST(ig_native_encode_config_request(&pl.tx, &rq, false, &f), IG_OK);
    EXPECT_ST(ig_hal_can_send(&pl.hal, &f), IG_OK);
    step();
    IG_CHECK_EQ_U(pl.ack_frames, 1u);
    IG_CHECK_EQ_INT(pl.last_ack.result, IG_NATIVE_CFG_APPLIED);
    IG_CHECK_NEAR(pl.last_ack.applied.mass_kg, 0.5, 0.01);
    IG_CHECK_NEAR(pl.last_ack.applied.com_m[2], 0.05, 0.001);
}

static void test_cia402_profile(void)
{
    setup(IG_APP_PROFILE_CIA402);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    run(50);
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->state, IG_MONITOR_RUN);
    pl.req[0] = 0.2f;
    run(20);
    IG_CHECK_EQ_U(pl.rpdo_frames, 70u * 2u);
    IG_CHECK(pl.clamped[0] > 0.0f);
    IG_CHECK_LE(pl.clamped[0], 0.2 + 1e-6);
    /* an inconsistent TPDO (velocity far from the position change) is not applied */
    const uint32_t bad_before = ig_app_get_counters(&app)->rx_out_of_range;
    pl.dq[1] = 3.0; /* claims 3 rad/s while q does not move */
    plant_send();
    ig_sim_bus_advance(&bus, cfg.cycle_us);
    ig_app_cycle(&app);
    IG_CHECK_EQ_U(ig_app_get_counters(&app)->rx_out_of_range - bad_before, 1u);
    IG_CHECK(fabs((double)ig_app_inputs(&app)->dq_rad_s[1]) < 1.0);
}

static void test_refuses_bus_load_and_bad_config(void)
{
    /* 7 joints at 1 kHz on classic 1 Mbit/s: 7 states + 3 requests + 3 clamped
     * + status = 14 frames x 135 us = 189 % of the bus (far above 70 %) */
    ig_sim_bus_init(&bus, 0u, 0u);
    mon_node = ig_sim_bus_add_node(&bus);
    mon_hal = ig_sim_node_hal(mon_node);
    const ig_robot_desc *panda = ig_robot_find("panda");
    IG_CHECK(panda != NULL);
    EXPECT_ST(ig_app_config_default(&cfg, panda, IG_APP_PROFILE_NATIVE, 1000u), IG_OK);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_E_CONFIG);
    IG_CHECK_EQ_INT(app.init_error, IG_APP_INIT_BUS_LOAD);
    /* at least the 14 cyclic frames of 135 bits (worst-case stuffed SFF,
     * Linux can_frame_bits()) every millisecond at 1 Mbit/s */
    IG_CHECK_GE(app.bus_load_ppm, 14u * 135u * 1000u);
    /* the same on CAN FD 1/5 Mbit/s fits */
    cfg.bus.fd = true;
    cfg.bus.data_bps = 5000000u;
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    /* FD configured but the controller is classic-only */
    ig_sim_node_set_fd(mon_node, false);
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_E_CONFIG);
    IG_CHECK_EQ_INT(app.init_error, IG_APP_INIT_FD_UNAVAILABLE);
    /* monitor cycle different from the loop's */
    setup(IG_APP_PROFILE_NATIVE);
    cfg.monitor.cycle_s = 0.001f;
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_E_CONFIG);
    IG_CHECK_EQ_INT(app.init_error, IG_APP_INIT_CYCLE_MISMATCH);
    /* a monitor field refused: the monitor names it */
    setup(IG_APP_PROFILE_NATIVE);
    cfg.monitor.latency_s = -1.0f;
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_E_CONFIG);
    IG_CHECK_EQ_INT(app.init_error, IG_APP_INIT_MONITOR);
    IG_CHECK_EQ_INT(app.monitor.fault, IG_MONITOR_FAULT_CFG_LATENCY);
    /* bad arguments */
    EXPECT_ST(ig_app_config_default(&cfg, NULL, IG_APP_PROFILE_NATIVE, 100u), IG_E_ARG);
    EXPECT_ST(ig_app_config_default(&cfg, robot2(), IG_APP_PROFILE_NATIVE, 5u), IG_E_ARG);
    EXPECT_ST(ig_app_init(NULL, &cfg, &mon_hal), IG_E_ARG);
}

static void test_fd_profile_round_trip(void)
{
    setup(IG_APP_PROFILE_NATIVE);
    cfg.bus.fd = true;
    cfg.bus.data_bps = 5000000u;
    EXPECT_ST(ig_app_init(&app, &cfg, &mon_hal), IG_OK);
    /* the plant sends classic joint frames, the monitor answers in FD */
    run(50);
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->state, IG_MONITOR_RUN);
    /* clamped frames arrive as one FD frame per cycle: plant_receive does
     * not decode VEL_CLAMPED_FD, so count raw frames instead */
    pl.req[0] = 0.1f;
    plant_send();
    ig_sim_bus_advance(&bus, cfg.cycle_us);
    ig_app_cycle(&app);
    ig_sim_bus_advance(&bus, cfg.cycle_us);
    ig_can_frame f;
    bool saw_fd_cmd = false;
    while (ig_hal_can_receive(&pl.hal, &f) == IG_OK) {
        if (f.id == IG_NATIVE_ID_VEL_CLAMPED_FD) {
            saw_fd_cmd = true;
            IG_CHECK(f.flags & IG_CAN_FLAG_FD);
            IG_CHECK_EQ_U(f.len, IG_NATIVE_LEN_VEL_FD);
        }
    }
    IG_CHECK(saw_fd_cmd);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_default_config_is_accepted);
    IG_RUN(test_frames_in_clamped_frames_out);
    IG_RUN(test_stale_joint_age_counts_cycles);
    IG_RUN(test_bad_crc_counted_and_ignored);
    IG_RUN(test_wrong_length_counted_unknown_filtered);
    IG_RUN(test_bus_off_asserts_stop_output);
    IG_RUN(test_forced_safe_stop_ends_with_stop_output);
    IG_RUN(test_stop_output_readback_mismatch_latches);
    IG_RUN(test_config_request_acknowledged);
    IG_RUN(test_cia402_profile);
    IG_RUN(test_refuses_bus_load_and_bad_config);
    IG_RUN(test_fd_profile_round_trip);
    return ig_test_finish();
}
