/* Drive supervision (firmware/app/ig_drive_supervision.h): heartbeat
 * consumer, NMT state and statusword fault bit, and the monitor's reaction
 * to the fault it reports (category 0 in RUN, nothing in START_UP). */
#include "firmware/app/ig_drive_supervision.h"
#include "firmware/protocol/ig_cia402.h"
#include "tests/harness/ig_test.h"

static ig_cia402_config cfg;
static ig_drive_sup sup;

static void feed(uint8_t joint, uint8_t nmt, uint16_t sw)
{
    ig_can_frame f;
    IG_CHECK_EQ_INT(ig_cia402_encode_heartbeat(cfg.joint[joint].node_id, nmt, &f), IG_OK);
    IG_CHECK(ig_drive_sup_frame(&sup, &f));
    IG_CHECK_EQ_INT(ig_cia402_encode_statusword(&cfg, joint, sw, &f), IG_OK);
    IG_CHECK(ig_drive_sup_frame(&sup, &f));
}

static void all_good_cycle(void)
{
    for (uint8_t j = 0; j < cfg.n_joints; j++) {
        feed(j, IG_CIA402_NMT_OPERATIONAL, 0x0027u); /* operation enabled */
    }
    ig_drive_sup_cycle(&sup);
}

/* 1 kHz cycle, consumer 25 ms */
static void setup(void)
{
    IG_CHECK_EQ_INT(ig_cia402_config_default(&cfg, 3, 1, 1e4, 1e4), IG_OK);
    ig_cia402_config_supervise(&cfg);
    IG_CHECK_EQ_INT(ig_cia402_config_check(&cfg), IG_OK);
    ig_drive_sup_init(&sup, &cfg, 1000u, 3u);
}

static void test_start_up_waits_for_every_drive(void)
{
    setup();
    for (int k = 0; k < 5; k++) {
        ig_drive_sup_cycle(&sup);
        IG_CHECK(!ig_drive_sup_ready(&sup, 0));
        IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_NONE); /* never ready: no fault, a wait */
    }
    /* pre-operational: still waiting */
    feed(0, IG_CIA402_NMT_PREOPERATIONAL, 0x0027u);
    ig_drive_sup_cycle(&sup);
    IG_CHECK(!ig_drive_sup_ready(&sup, 0));
    all_good_cycle();
    IG_CHECK(ig_drive_sup_ready(&sup, 0) && ig_drive_sup_ready(&sup, 1) && ig_drive_sup_ready(&sup, 2));
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_NONE);
    IG_CHECK(ig_drive_sup_ready(&sup, 5)); /* not configured: nothing to supervise */
}

static void test_heartbeat_loss_after_consumer_time(void)
{
    setup();
    all_good_cycle();
    /* drive 1 stops its heartbeat; its statusword keeps coming */
    uint32_t cycles = 0;
    while (ig_drive_sup_fault(&sup) == IG_MONITOR_FAULT_NONE && cycles < 100) {
        feed(0, IG_CIA402_NMT_OPERATIONAL, 0x27);
        feed(2, IG_CIA402_NMT_OPERATIONAL, 0x27);
        ig_can_frame f;
        IG_CHECK_EQ_INT(ig_cia402_encode_statusword(&cfg, 1, 0x27, &f), IG_OK);
        (void)ig_drive_sup_frame(&sup, &f);
        ig_drive_sup_cycle(&sup);
        cycles++;
    }
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_DRIVE_HEARTBEAT);
    IG_CHECK_EQ_U(sup.fault_joint, 1u);
    /* 25 ms consumer time at 1 kHz: lost in the 26th cycle without one */
    IG_CHECK_EQ_U(cycles, 26u);
    /* at 250 Hz (4 ms): 25 ms is 6 whole cycles; lost in the 7th (28 ms > 25) */
    setup();
    ig_drive_sup_init(&sup, &cfg, 4000u, 3u);
    all_good_cycle();
    cycles = 0;
    while (ig_drive_sup_fault(&sup) == IG_MONITOR_FAULT_NONE && cycles < 100) {
        for (uint8_t j = 0; j < 3; j++) {
            ig_can_frame f;
            IG_CHECK_EQ_INT(ig_cia402_encode_statusword(&cfg, j, 0x27, &f), IG_OK);
            (void)ig_drive_sup_frame(&sup, &f);
        }
        ig_drive_sup_cycle(&sup);
        cycles++;
    }
    IG_CHECK_EQ_U(cycles, 7u);
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_DRIVE_HEARTBEAT);
    IG_CHECK(!ig_drive_sup_ready(&sup, 1));
    /* a single missed heartbeat of a 10 ms producer (a 20 ms gap) is not a loss */
    setup();
    all_good_cycle();
    for (int k = 0; k < 20; k++) {
        for (uint8_t j = 0; j < 3; j++) {
            ig_can_frame f;
            IG_CHECK_EQ_INT(ig_cia402_encode_statusword(&cfg, j, 0x27, &f), IG_OK);
            (void)ig_drive_sup_frame(&sup, &f);
        }
        ig_drive_sup_cycle(&sup);
    }
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_NONE);
}

static void test_nmt_and_fault_bit(void)
{
    setup();
    all_good_cycle();
    feed(0, IG_CIA402_NMT_OPERATIONAL, 0x27);
    feed(1, IG_CIA402_NMT_PREOPERATIONAL, 0x27);
    feed(2, IG_CIA402_NMT_OPERATIONAL, 0x27);
    ig_drive_sup_cycle(&sup);
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_DRIVE_NMT);
    setup();
    all_good_cycle();
    feed(0, IG_CIA402_NMT_OPERATIONAL, 0x27);
    feed(1, IG_CIA402_NMT_OPERATIONAL, 0x27);
    feed(2, IG_CIA402_NMT_OPERATIONAL, 0x0008u); /* FAULT */
    ig_drive_sup_cycle(&sup);
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_DRIVE_FAULT);
    IG_CHECK_EQ_U(sup.fault_joint, 2u);
    /* recovered drive: the condition clears */
    all_good_cycle();
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_NONE);
    /* statusword PDO stopped (heartbeats go on): state unknown = fault */
    for (int k = 0; k < 5; k++) {
        for (uint8_t j = 0; j < 3; j++) {
            ig_can_frame f;
            IG_CHECK_EQ_INT(ig_cia402_encode_heartbeat(cfg.joint[j].node_id, IG_CIA402_NMT_OPERATIONAL, &f), IG_OK);
            (void)ig_drive_sup_frame(&sup, &f);
        }
        ig_drive_sup_cycle(&sup);
    }
    IG_CHECK_EQ_INT(ig_drive_sup_fault(&sup), IG_MONITOR_FAULT_DRIVE_FAULT);
}

static void test_frames_and_config(void)
{
    setup();
    ig_can_frame f;
    /* another node's heartbeat, a wrong length, a TPDO: not consumed / not counted */
    IG_CHECK_EQ_INT(ig_cia402_encode_heartbeat(99, IG_CIA402_NMT_OPERATIONAL, &f), IG_OK);
    IG_CHECK(!ig_drive_sup_frame(&sup, &f));
    IG_CHECK_EQ_INT(ig_cia402_encode_heartbeat(1, IG_CIA402_NMT_OPERATIONAL, &f), IG_OK);
    f.len = 2;
    IG_CHECK(ig_drive_sup_frame(&sup, &f));
    IG_CHECK_EQ_U(sup.heartbeats, 0u);
    IG_CHECK_EQ_INT(ig_cia402_encode_tpdo(&cfg, 0, 1, 2, &f), IG_OK);
    IG_CHECK(!ig_drive_sup_frame(&sup, &f));
    /* the consumer time must exceed the producer's (CiA 301) */
    cfg.heartbeat_consumer_ms = cfg.heartbeat_producer_ms;
    IG_CHECK_EQ_INT(ig_cia402_config_check(&cfg), IG_E_CONFIG);
    setup();
    cfg.joint[1].status_tpdo_id = cfg.joint[0].tpdo_id; /* duplicate COB-ID */
    IG_CHECK_EQ_INT(ig_cia402_config_check(&cfg), IG_E_CONFIG);
    setup();
    cfg.joint[1].node_id = cfg.joint[0].node_id;
    IG_CHECK_EQ_INT(ig_cia402_config_check(&cfg), IG_E_CONFIG);
    setup();
    cfg.joint[0].control_rpdo_id = 0x701; /* a heartbeat id */
    IG_CHECK_EQ_INT(ig_cia402_config_check(&cfg), IG_E_CONFIG);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_start_up_waits_for_every_drive);
    IG_RUN(test_heartbeat_loss_after_consumer_time);
    IG_RUN(test_nmt_and_fault_bit);
    IG_RUN(test_frames_and_config);
    return ig_test_finish();
}
