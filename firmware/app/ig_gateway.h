/* ig_gateway: the monitor between two CAN segments of a CiA 402 cell.
 * Freestanding.
 *
 *   motion controller (CANopen master)            drives (CiA 402 slaves)
 *        |  controller segment                     |  drive segment
 *        +---------------- impactguard ------------+
 *
 * An existing cell gains the monitor by splitting its bus in two. The
 * controller keeps talking CANopen to "its drives"; what crosses:
 *   controller -> drives
 *     SYNC            handed to the app (its SYNC checks) and forwarded after
 *                     the monitor's cycle (ig_gateway_end_cycle),
 *                     so the drives apply the clamped RPDOs at the same SYNC
 *                     as they would have applied the controller's
 *     RPDO2 0x60FF    NOT forwarded: the app takes it as the command
 *                     (ig_app_config.cia402_gateway) and sends the clamped
 *                     velocity under the same COB-ID
 *     RPDO1 0x6040    forwarded unchanged (the drives' power state machine
 *                     stays the controller's)
 *     NMT 0x000       forwarded unchanged
 *     anything else   dropped and counted (SDO, other PDOs, TIME, ...): a
 *                     remapped PDO or an SDO write could bypass the clamp
 *   drives -> controller
 *     every frame     forwarded unchanged (TPDOs, heartbeats, EMCY, SDO
 *                     responses), and TPDO2/TPDO1/heartbeats also handed to
 *                     the app (joint data, drive supervision), except
 *     frames on ids only the monitor or the controller send (RPDO1/RPDO2,
 *                     SYNC, NMT): another sender on the drive segment;
 *                     counted (drive_foreign), not forwarded, not applied
 *   native frames     the monitor's STATUS, diagnostics, heartbeat and
 *                     config acks go to the controller segment; the
 *                     controller's FAULT_RESET and CONFIG_REQUEST are the
 *                     app's; native VEL_REQUEST is not accepted in gateway
 *                     mode (the command is the RPDO).
 * The gateway is an ig_hal for the app (ig_gateway_hal): can_send routes
 * by id (RPDO2 ids to the drive segment, everything else to the controller
 * segment); can_receive serves the drive segment first, then the
 * controller's; time, tick, watchdog and stop output are the controller
 * side HAL's; can_get_status reports the worse segment. Frames forwarded
 * up go through ctl_tx at once (not queued with the app's own sends).
 * Every loop is bounded (IG_GATEWAY_PUMP_MAX per call). */
#ifndef IG_GATEWAY_H
#define IG_GATEWAY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/protocol/ig_cia402.h"
#include "hal/ig_hal.h"

#define IG_GATEWAY_QUEUE 24u      /* drive-side frames waiting for the app (2 per drive per cycle + heartbeats) */
#define IG_GATEWAY_PUMP_MAX 128u  /* frames taken from a segment per call */

typedef struct {
    uint32_t up_forwarded;    /* drive -> controller */
    uint32_t down_forwarded;  /* controller -> drive: NMT, controlwords, SYNC */
    uint32_t ctl_dropped;     /* controller frames neither forwarded nor the app's */
    uint32_t drive_foreign;   /* drive-segment frames on ids only the monitor/controller send */
    uint32_t forward_failed;  /* forwards the target HAL refused */
    uint32_t queue_full;      /* oldest drive frames dropped for the app (the queue was full; still forwarded) */
    uint32_t syncs;           /* SYNCs forwarded */
} ig_gateway_counters;

typedef struct {
    ig_hal ctl;     /* controller segment, as the app uses it (receive, tick, stop output) */
    ig_hal ctl_tx;  /* controller segment, immediate sends (may equal ctl) */
    ig_hal drv;     /* drive segment */
    ig_hal_ops ops;
    const ig_cia402_config *cia;
    ig_can_frame q[IG_GATEWAY_QUEUE];
    uint32_t q_rd;
    uint32_t q_n;
    bool sync_pending;
    ig_can_frame sync;
    ig_gateway_counters counters;
} ig_gateway;

/* cia must be checked (ig_cia402_config_check) and outlive gw, as must the
 * HALs' contexts. IG_E_ARG for NULL. */
ig_status ig_gateway_init(ig_gateway *gw, const ig_hal *ctl, const ig_hal *ctl_tx, const ig_hal *drv,
                          const ig_cia402_config *cia);
ig_hal ig_gateway_hal(ig_gateway *gw);

/* Takes what the drive segment has received (at most IG_GATEWAY_PUMP_MAX
 * frames), forwards it up and queues the app's share. Call it whenever the
 * drive segment may have frames (the Linux target does while it waits for
 * the SYNC, so TPDOs reach the controller without waiting for a cycle). */
void ig_gateway_pump_drives(ig_gateway *gw);

/* The SYNC that started this cycle, if it did not come through can_receive
 * (a tick source that consumes it hands it over here). */
void ig_gateway_note_sync(ig_gateway *gw, const ig_can_frame *sync);

/* After the app's cycle: forwards the cycle's SYNC to the drives (after the
 * clamped RPDOs the cycle sent), if there was one. */
void ig_gateway_end_cycle(ig_gateway *gw);

#endif
