/* ig_plant_drives: simulated CiA 402 drives on their own CAN segment, for
 * the CiA 402 gateway (`ig-plant --drives-only --can IF2 --robot R`; the
 * monitor runs with --can-drives IF2 and the motion controller is a
 * CANopen master on the other segment). Host code.
 *
 * Each joint j is a CANopen slave with node id cfg->joint[j].node_id:
 *  - NMT (COB-ID 0x000, byte 0 command, byte 1 node or 0 = all; CiA 301):
 *    0x01 start -> Operational, 0x02 stop -> Stopped, 0x80 -> Pre-operational,
 *    0x81/0x82 reset -> boot-up message, then Pre-operational; the slave
 *    starts in Pre-operational after its boot-up message;
 *  - heartbeat producer (0x700 + node, one byte: the NMT state) every
 *    producer_ms;
 *  - in Operational only: RPDO2 (0x60FF target velocity) sets the target,
 *    RPDO1 (0x6040 controlword) drives a reduced CiA 402 power state machine
 *    (shutdown 0x06 -> READY TO SWITCH ON 0x21, switch on 0x07 -> SWITCHED
 *    ON 0x23, enable 0x0F -> OPERATION ENABLED 0x27, fault reset bit 7 from
 *    FAULT -> SWITCH ON DISABLED 0x40; python-canopen p402 state values);
 *    on SYNC the drive applies its target (velocity = target in OPERATION
 *    ENABLED, else 0; position integrates over the SYNC interval) and sends
 *    TPDO2 (0x6064, 0x606C) and TPDO1 (statusword);
 *  - faults for the tests, from t_s after the first SYNC on, one joint: "heartbeat" (the
 *    heartbeat stops, PDOs go on), "fault" (statusword FAULT 0x08, velocity 0),
 *    "preop" (the drive drops to Pre-operational by itself). */
#ifndef IG_PLANT_DRIVES_H
#define IG_PLANT_DRIVES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/protocol/ig_cia402.h"
#include "hal/ig_can_frame.h"
#include "models/rbd/ig_robot.h"

typedef enum { IG_DRIVES_FAULT_NONE = 0, IG_DRIVES_FAULT_HEARTBEAT, IG_DRIVES_FAULT_STATUS, IG_DRIVES_FAULT_PREOP } ig_drives_fault;

typedef struct {
    ig_cia402_config cfg;
    uint8_t n;
    uint32_t producer_ms;
    double q[IG_CIA402_MAX_JOINTS], v[IG_CIA402_MAX_JOINTS], target[IG_CIA402_MAX_JOINTS];
    uint8_t nmt[IG_CIA402_MAX_JOINTS];
    uint16_t sw[IG_CIA402_MAX_JOINTS];
    uint64_t last_hb_us;
    uint64_t last_sync_us;
    uint64_t first_sync_us;
    uint32_t sync_period_us; /* 0: integrate over the measured SYNC interval; else this nominal one */
    bool booted;
    ig_drives_fault fault;
    uint8_t fault_joint;
    uint64_t fault_at_us;
    bool fault_active;
    /* figures */
    uint32_t syncs, rpdo2, rpdo1, nmt_cmds, foreign;
    double max_abs_target_rad_s;
} ig_plant_drives;

/* robot's joints at the middle of their range; default CiA 402 ids and the
 * plant's scaling (as the monitor's defaults). */
void ig_plant_drives_init(ig_plant_drives *d, const ig_robot_desc *robot, uint32_t producer_ms);
/* One received frame at now_us; frames to send are appended to out (cap). */
size_t ig_plant_drives_frame(ig_plant_drives *d, const ig_can_frame *f, uint64_t now_us, ig_can_frame *out, size_t cap);
/* Time passes: boot-up messages, heartbeats, fault onset. */
size_t ig_plant_drives_tick(ig_plant_drives *d, uint64_t now_us, ig_can_frame *out, size_t cap);

/* `ig-plant --drives-only ...` (called by ig-plant's main). */
int ig_plant_drives_main(int argc, char **argv);

#endif
