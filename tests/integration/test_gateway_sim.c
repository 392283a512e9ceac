/* The CiA 402 gateway (firmware/app/ig_gateway.h) end to end over two
 * simulated buses: a CANopen master on the controller segment (SYNC,
 * RPDO2 target velocity, RPDO1 controlword, an SDO request), drives on the
 * drive segment (TPDO2 position/velocity, TPDO1 statusword, heartbeats),
 * the monitor between them. Checks the forwarding rules, the clamp (the
 * drives never get more than the master asked, and less where the monitor
 * limits), and drive supervision: heartbeat loss, NMT change and the
 * statusword fault bit end in a category-0 stop, with the reaction time in
 * simulated time. Frames of the master and the drives are made from
 * CiA 301/402 layouts here (bytes), not with the project's encoders. */
#include "firmware/app/ig_app.h"
#include "firmware/app/ig_gateway.h"
#include "hal/sim/ig_sim_bus.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define N_J 6
#define RATE_HZ 250u
#define PERIOD_US 4000u
#define COUNTS 10000.0 /* the app's default scaling: 1e-4 rad per count and per unit */

static ig_sim_bus bus_ctl, bus_drv;
static ig_sim_node *mon_ctl, *mon_drv, *master, *drives;
static ig_hal h_ctl, h_drv, h_master, h_drives, h_app;
static ig_gateway gw;
static ig_app app;
static ig_app_config cfg;

typedef struct {
    double q[N_J], v[N_J], target[N_J];
    bool heartbeat_on[N_J];
    uint8_t nmt[N_J];
    uint16_t statusword[N_J];
    uint64_t last_hb_us[N_J];
    uint32_t rpdo2_seen, rpdo1_seen, sync_seen, sdo_seen, nmt_seen;
    double max_ratio; /* max |drive target| / |master request| */
} drive_set;
static drive_set ds;

typedef struct {
    double request[N_J];
    uint32_t tpdo2_seen, hb_seen, status_seen;
    uint8_t state; /* STATUS.State from the monitor */
} master_t;
static master_t ms;

static void put32(uint8_t *d, int32_t v)
{
    uint32_t u = (uint32_t)v;
    for (int k = 0; k < 4; k++) {
        d[k] = (uint8_t)(u >> (8 * k));
    }
}

static int32_t get32(const uint8_t *d)
{
    return (int32_t)((uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16) | ((uint32_t)d[3] << 24));
}

static void send(const ig_hal *h, uint32_t id, uint8_t len, const uint8_t *data)
{
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = len;
    if (len > 0) {
        memcpy(f.data, data, len);
    }
    IG_CHECK_EQ_INT(ig_hal_can_send(h, &f), IG_OK);
}

static void setup(void)
{
    ig_sim_bus_init(&bus_ctl, 0u, 0u);
    ig_sim_bus_init(&bus_drv, 0u, 0u);
    mon_ctl = ig_sim_bus_add_node(&bus_ctl);
    master = ig_sim_bus_add_node(&bus_ctl);
    mon_drv = ig_sim_bus_add_node(&bus_drv);
    drives = ig_sim_bus_add_node(&bus_drv);
    h_ctl = ig_sim_node_hal(mon_ctl);
    h_drv = ig_sim_node_hal(mon_drv);
    h_master = ig_sim_node_hal(master);
    h_drives = ig_sim_node_hal(drives);
    IG_CHECK_EQ_INT(ig_app_config_default(&cfg, ig_robot_find("ur5e"), IG_APP_PROFILE_CIA402, RATE_HZ), IG_OK);
    cfg.cia402_gateway = true;
    ig_cia402_config_supervise(&cfg.cia402);
    cfg.watchdog_timeout_ms = 0u;
    IG_CHECK_EQ_INT(ig_gateway_init(&gw, &h_ctl, &h_ctl, &h_drv, &cfg.cia402), IG_OK);
    h_app = ig_gateway_hal(&gw);
    IG_CHECK_EQ_INT(ig_app_init(&app, &cfg, &h_app), IG_OK);
    memset(&ds, 0, sizeof ds);
    memset(&ms, 0, sizeof ms);
    for (int j = 0; j < N_J; j++) {
        ds.heartbeat_on[j] = true;
        ds.nmt[j] = 0x05;          /* operational */
        ds.statusword[j] = 0x0027; /* operation enabled */
        ds.q[j] = 0.1 * j - 0.2;
    }
}

static void advance(uint64_t t)
{
    ig_sim_bus_advance_to(&bus_ctl, t);
    ig_sim_bus_advance_to(&bus_drv, t);
}

/* the drives: RPDO2 sets the target, SYNC applies it and answers */
static void drives_step(uint64_t t)
{
    ig_can_frame f;
    while (ig_hal_can_receive(&h_drives, &f) == IG_OK) {
        if (f.id >= 0x301 && f.id <= 0x300 + N_J && f.len == 4) {
            int j = (int)f.id - 0x301;
            ds.target[j] = get32(f.data) / COUNTS;
            double req = fabs(ms.request[j]);
            if (req > 1e-6 && fabs(ds.target[j]) / req > ds.max_ratio) {
                ds.max_ratio = fabs(ds.target[j]) / req;
            }
            ds.rpdo2_seen++;
        } else if (f.id >= 0x201 && f.id <= 0x200 + N_J) {
            ds.rpdo1_seen++;
        } else if (f.id == 0x000) {
            ds.nmt_seen++;
        } else if (f.id >= 0x601 && f.id <= 0x67F) {
            ds.sdo_seen++;
        } else if (f.id == 0x080 && f.len == 0) {
            ds.sync_seen++;
            for (int j = 0; j < N_J; j++) {
                if (ds.nmt[j] != 0x05) {
                    continue; /* only Operational sends PDOs */
                }
                ds.v[j] = ds.target[j];
                ds.q[j] += ds.v[j] * (PERIOD_US * 1e-6);
                uint8_t d[8];
                put32(d, (int32_t)lround(ds.q[j] * COUNTS));
                put32(d + 4, (int32_t)lround(ds.v[j] * COUNTS));
                send(&h_drives, 0x281u + (uint32_t)j, 8, d);
                uint8_t s[2] = {(uint8_t)(ds.statusword[j] & 0xFF), (uint8_t)(ds.statusword[j] >> 8)};
                send(&h_drives, 0x181u + (uint32_t)j, 2, s);
            }
        }
    }
    for (int j = 0; j < N_J; j++) {
        if (ds.heartbeat_on[j] && t >= ds.last_hb_us[j] + 10000u) { /* producer time 10 ms */
            uint8_t s = ds.nmt[j];
            send(&h_drives, 0x701u + (uint32_t)j, 1, &s);
            ds.last_hb_us[j] = t;
        }
    }
}

static void master_receive(void)
{
    ig_can_frame f;
    while (ig_hal_can_receive(&h_master, &f) == IG_OK) {
        if (f.id >= 0x281 && f.id <= 0x280 + N_J) {
            ms.tpdo2_seen++;
        } else if (f.id >= 0x701 && f.id <= 0x77F) {
            ms.hb_seen++;
        } else if (f.id == 0x100 && f.len == 8) { /* native STATUS: State in bits 16..19 */
            ms.state = f.data[2] & 0x0F;
            ms.status_seen++;
        }
    }
}

/* one SYNC period */
static void cycle(uint32_t k)
{
    const uint64_t t = (uint64_t)k * PERIOD_US;
    for (int j = 0; j < N_J; j++) {
        uint8_t d[4];
        put32(d, (int32_t)lround(ms.request[j] * COUNTS));
        send(&h_master, 0x301u + (uint32_t)j, 4, d);
        uint8_t cw[2] = {0x0F, 0x00}; /* enable operation */
        send(&h_master, 0x201u + (uint32_t)j, 2, cw);
    }
    send(&h_master, 0x080u, 0, NULL);
    advance(t + 10);
    ig_app_cycle(&app);
    ig_gateway_end_cycle(&gw);
    advance(t + 20);
    drives_step(t);
    advance(t + 30);
    ig_gateway_pump_drives(&gw);
    advance(t + 40);
    master_receive();
}

static uint32_t run_to_run_state(void)
{
    uint32_t k = 0;
    for (; k < 400 && ig_app_outputs(&app)->state != IG_MONITOR_RUN; k++) {
        cycle(k);
    }
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->state, IG_MONITOR_RUN);
    return k;
}

static void test_forwarding_and_clamp(void)
{
    setup();
    uint8_t nmt_start[2] = {0x01, 0x00}; /* NMT start all nodes */
    send(&h_master, 0x000, 2, nmt_start);
    uint8_t sdo[8] = {0x40, 0x41, 0x60, 0, 0, 0, 0, 0}; /* SDO upload 0x6041 from node 1 */
    send(&h_master, 0x601, 8, sdo);
    uint32_t k = run_to_run_state();
    IG_CHECK_GT(ds.sync_seen, 0u);
    IG_CHECK_EQ_U(ds.nmt_seen, 1u);
    IG_CHECK_EQ_U(ds.sdo_seen, 0u); /* SDO is not forwarded */
    IG_CHECK_GT(gw.counters.ctl_dropped, 0u);
    IG_CHECK_GT(ds.rpdo1_seen, 0u);
    IG_CHECK_GT(ms.tpdo2_seen, 0u);
    IG_CHECK_GT(ms.hb_seen, 0u);
    IG_CHECK_GT(ms.status_seen, 0u);
    /* a fast request: the monitor must limit it, and never pass more */
    for (int j = 0; j < N_J; j++) {
        ms.request[j] = (j < 3) ? 1.5 : 0.0;
    }
    float min_alpha = 1.0f;
    for (uint32_t e = k + 100; k < e; k++) {
        cycle(k);
        if (ig_app_outputs(&app)->alpha < min_alpha) {
            min_alpha = ig_app_outputs(&app)->alpha;
        }
    }
    IG_CHECK_EQ_INT(ig_app_outputs(&app)->state, IG_MONITOR_RUN);
    IG_CHECK_LE(ds.max_ratio, 1.0);
    IG_CHECK_LT(min_alpha, 1.0f);
    IG_CHECK_LT(fabs(ds.v[0]), 1.5);
    IG_CHECK_GT(fabs(ds.v[0]), 0.0);
    printf("  gateway: alpha %.3f, joint 0 request 1.5 rad/s, drive target %.3f rad/s\n", (double)min_alpha,
           ds.v[0]);
    IG_CHECK_EQ_U(gw.counters.drive_foreign, 0u);
    /* another node commanding a drive on the drive segment is counted */
    uint8_t d[4] = {0};
    send(&h_drives, 0x302, 4, d);
    advance((uint64_t)k * PERIOD_US + 50);
    ig_gateway_pump_drives(&gw);
    IG_CHECK_EQ_U(gw.counters.drive_foreign, 1u);
}

/* Runs until the stop output; returns the reaction in us from t_fault_us. */
static long reaction_us(uint32_t k, uint64_t t_fault_us, ig_monitor_fault want)
{
    for (uint32_t e = k + 200; k < e; k++) {
        cycle(k);
        if (ig_app_stop_asserted(&app)) {
            IG_CHECK_EQ_INT(ig_app_outputs(&app)->fault, want);
            IG_CHECK_EQ_INT(ig_app_outputs(&app)->stop_category, IG_MONITOR_STOP_CAT0);
            /* the stop output is set in the cycle at k * PERIOD (+10 us) */
            return (long)((uint64_t)k * PERIOD_US + 10u - t_fault_us);
        }
    }
    return -1;
}

static void test_heartbeat_loss_stops(void)
{
    setup();
    uint32_t k = run_to_run_state();
    for (int j = 0; j < N_J; j++) {
        ms.request[j] = 0.3;
    }
    for (uint32_t e = k + 20; k < e; k++) {
        cycle(k);
    }
    ds.heartbeat_on[2] = false; /* drive 3 (node 3) goes silent; its PDOs go on */
    const uint64_t last_hb = ds.last_hb_us[2];
    long r = reaction_us(k, last_hb, IG_MONITOR_FAULT_DRIVE_HEARTBEAT);
    IG_CHECK_GT(r, 0L);
    /* within the consumer time (25 ms) rounded to cycles plus two cycles */
    IG_CHECK_LE(r, 25000L + 2L * PERIOD_US);
    printf("  heartbeat loss: stop output %.1f ms after the last heartbeat (consumer time %u ms, %u Hz)\n", (double)r / 1000.0,
           (unsigned)cfg.cia402.heartbeat_consumer_ms, RATE_HZ);
    IG_CHECK(ig_sim_node_hal(mon_ctl).ctx != NULL && mon_ctl->stop_asserted);
}

static void test_drive_fault_and_nmt_stop(void)
{
    setup();
    uint32_t k = run_to_run_state();
    const uint64_t t = (uint64_t)k * PERIOD_US;
    ds.statusword[4] = 0x0008; /* FAULT */
    long r = reaction_us(k, t, IG_MONITOR_FAULT_DRIVE_FAULT);
    IG_CHECK_GT(r, 0L);
    IG_CHECK_LE(r, 2L * PERIOD_US + 10L);
    printf("  statusword fault bit: stop output %.1f ms after the drive reported it\n", (double)r / 1000.0);

    setup();
    k = run_to_run_state();
    ds.nmt[1] = 0x7F; /* pre-operational: the drive stops processing PDOs */
    const uint64_t t2 = (uint64_t)k * PERIOD_US;
    r = reaction_us(k, t2, IG_MONITOR_FAULT_DRIVE_NMT);
    IG_CHECK_GT(r, 0L);
    IG_CHECK_LE(r, 10000L + 2L * PERIOD_US + 10L); /* its next heartbeat (10 ms) */
    printf("  NMT pre-operational: stop output %.1f ms after the change\n", (double)r / 1000.0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_forwarding_and_clamp);
    IG_RUN(test_heartbeat_loss_stops);
    IG_RUN(test_drive_fault_and_nmt_stop);
    return ig_test_finish();
}
