/* ig_drive_supervision: watches the CiA 402 drives the monitor depends on.
 * Freestanding.
 *
 * Per drive (joint j of an ig_cia402_config):
 *  - CiA 301 heartbeat (COB-ID 0x700 + node, one byte: the NMT state),
 *    supervised when cfg->heartbeat_consumer_ms > 0: a heartbeat older than
 *    the consumer time is a loss (CiA 301 heartbeat consumer);
 *  - the NMT state it reports: only Operational (0x05) processes PDOs;
 *  - the statusword (0x6041) from the joint's status PDO (status_tpdo_id,
 *    0 = not supervised): bit 3 "fault"; a statusword older than
 *    status_stale_cycles is as bad as a fault (its state is unknown).
 * A drive is READY when every supervised item is fresh and good
 * (heartbeat seen, Operational, statusword seen without the fault bit).
 * The app uses a joint's measured data only while its drive is READY, so
 * the monitor's start-up waits for every drive. Once a drive has been
 * READY, losing any item is a fault (ig_drive_sup_fault), which the
 * monitor turns into a category-0 stop in RUN and SAFE_STOP: a drive that
 * no longer processes PDOs, or has faulted, cannot be trusted to follow
 * the controlled stop. It stays a fault until the drive is READY again
 * (and the monitor then still needs its reset).
 * Detection time: heartbeat loss in the first cycle more than the consumer
 * time after the cycle that received the last heartbeat (consumer time in
 * whole cycles, rounded down, + 1); an NMT change or the fault bit in the
 * cycle its frame arrives; the stop output in the same cycle. */
#ifndef IG_DRIVE_SUPERVISION_H
#define IG_DRIVE_SUPERVISION_H

#include <stdbool.h>
#include <stdint.h>

#include "firmware/monitor/ig_monitor.h"
#include "firmware/protocol/ig_cia402.h"
#include "hal/ig_can_frame.h"

typedef struct {
    bool hb_seen;
    uint8_t nmt_state;
    uint32_t hb_age_cycles;
    bool sw_seen;
    uint16_t statusword;
    uint32_t sw_age_cycles;
    bool was_ready;
} ig_drive_sup_joint;

typedef struct {
    const ig_cia402_config *cfg;
    uint32_t hb_timeout_cycles;  /* 0 = heartbeats not supervised */
    uint32_t sw_timeout_cycles;
    ig_drive_sup_joint j[IG_CIA402_MAX_JOINTS];
    ig_monitor_fault fault;      /* current condition, NONE if none */
    uint8_t fault_joint;         /* the first joint with it */
    uint32_t heartbeats;         /* heartbeats received (all nodes) */
    uint32_t statuswords;
} ig_drive_sup;

/* Needs cfg checked (ig_cia402_config_check) and outliving sup; cycle_us
 * > 0; status_stale_cycles >= 1. The heartbeat timeout in cycles is the
 * consumer time in whole cycles, rounded down (at least 1). */
void ig_drive_sup_init(ig_drive_sup *sup, const ig_cia402_config *cfg, uint32_t cycle_us,
                       uint32_t status_stale_cycles);

/* Takes a received frame; true if it was a configured drive's heartbeat or
 * statusword PDO (consumed), false otherwise. A heartbeat of a configured
 * node with a wrong length counts as no heartbeat. */
bool ig_drive_sup_frame(ig_drive_sup *sup, const ig_can_frame *f);

/* Once per cycle, after the frames: ages the items and updates the fault. */
void ig_drive_sup_cycle(ig_drive_sup *sup);

/* Whether joint j's data may be used now (true for joints beyond the
 * configuration: nothing to supervise there). */
bool ig_drive_sup_ready(const ig_drive_sup *sup, uint8_t j);

/* Current fault (IG_MONITOR_FAULT_DRIVE_*) or NONE. */
ig_monitor_fault ig_drive_sup_fault(const ig_drive_sup *sup);

#endif
