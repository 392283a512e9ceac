/* ig_drive_supervision: see the header. Freestanding. */
#include "firmware/app/ig_drive_supervision.h"

#include <stddef.h>

#define AGE_MAX 0x7FFFFFFFu

void ig_drive_sup_init(ig_drive_sup *sup, const ig_cia402_config *cfg, uint32_t cycle_us,
                       uint32_t status_stale_cycles)
{
    if (sup == NULL) {
        return;
    }
    sup->cfg = cfg;
    sup->hb_timeout_cycles = 0u;
    if ((cfg != NULL) && (cfg->heartbeat_consumer_ms != 0u) && (cycle_us != 0u)) {
        const uint32_t us = (uint32_t)cfg->heartbeat_consumer_ms * 1000u;
        /* rounded down: the loss is found in the first cycle more than the
         * consumer time after the last heartbeat (never later) */
        sup->hb_timeout_cycles = us / cycle_us;
        if (sup->hb_timeout_cycles == 0u) {
            sup->hb_timeout_cycles = 1u;
        }
    }
    sup->sw_timeout_cycles = (status_stale_cycles == 0u) ? 1u : status_stale_cycles;
    for (uint32_t j = 0u; j < IG_CIA402_MAX_JOINTS; j++) {
        ig_drive_sup_joint *d = &sup->j[j];
        d->hb_seen = false;
        d->nmt_state = IG_CIA402_NMT_BOOTUP;
        d->hb_age_cycles = AGE_MAX;
        d->sw_seen = false;
        d->statusword = 0u;
        d->sw_age_cycles = AGE_MAX;
        d->was_ready = false;
    }
    sup->fault = IG_MONITOR_FAULT_NONE;
    sup->fault_joint = 0u;
    sup->heartbeats = 0u;
    sup->statuswords = 0u;
}

static uint32_t sup_joint_count(const ig_drive_sup *sup)
{
    if ((sup == NULL) || (sup->cfg == NULL)) {
        return 0u;
    }
    return (sup->cfg->n_joints > IG_CIA402_MAX_JOINTS) ? IG_CIA402_MAX_JOINTS : (uint32_t)sup->cfg->n_joints;
}

bool ig_drive_sup_frame(ig_drive_sup *sup, const ig_can_frame *f)
{
    const uint32_t n = sup_joint_count(sup);
    if ((n == 0u) || (f == NULL)) {
        return false;
    }
    uint8_t node = 0u;
    uint8_t state = 0u;
    const ig_status hs = ig_cia402_decode_heartbeat(f, &node, &state);
    if (hs != IG_E_UNSUPPORTED) {
        node = (uint8_t)(f->id - IG_CIA402_HEARTBEAT_BASE); /* also for a malformed one */
        for (uint32_t j = 0u; j < n; j++) {
            if (sup->cfg->joint[j].node_id == node) {
                if (hs == IG_OK) {
                    sup->j[j].hb_seen = true;
                    sup->j[j].nmt_state = state;
                    sup->j[j].hb_age_cycles = 0u;
                    sup->heartbeats++;
                }
                return true;
            }
        }
        return false; /* another node's heartbeat */
    }
    uint8_t joint = 0u;
    uint16_t sw = 0u;
    const ig_status ss = ig_cia402_decode_statusword(sup->cfg, f, &joint, &sw);
    if (ss == IG_E_UNSUPPORTED) {
        return false;
    }
    if ((ss == IG_OK) && (joint < n)) {
        sup->j[joint].sw_seen = true;
        sup->j[joint].statusword = sw;
        sup->j[joint].sw_age_cycles = 0u;
        sup->statuswords++;
    }
    return true; /* a status PDO id: never joint data */
}

/* The fault of drive j now, NONE if every supervised item is good. */
static ig_monitor_fault joint_condition(const ig_drive_sup *sup, uint32_t j)
{
    const ig_drive_sup_joint *d = &sup->j[j];
    if (sup->hb_timeout_cycles != 0u) {
        if (!d->hb_seen || (d->hb_age_cycles > sup->hb_timeout_cycles)) {
            return IG_MONITOR_FAULT_DRIVE_HEARTBEAT;
        }
        if (d->nmt_state != IG_CIA402_NMT_OPERATIONAL) {
            return IG_MONITOR_FAULT_DRIVE_NMT;
        }
    }
    if (sup->cfg->joint[j].status_tpdo_id != 0u) {
        if (!d->sw_seen || (d->sw_age_cycles > sup->sw_timeout_cycles) ||
            ((d->statusword & IG_CIA402_STATUSWORD_FAULT) != 0u)) {
            return IG_MONITOR_FAULT_DRIVE_FAULT;
        }
    }
    return IG_MONITOR_FAULT_NONE;
}

void ig_drive_sup_cycle(ig_drive_sup *sup)
{
    const uint32_t n = sup_joint_count(sup);
    if (n == 0u) {
        return;
    }
    sup->fault = IG_MONITOR_FAULT_NONE;
    for (uint32_t j = 0u; j < n; j++) {
        ig_drive_sup_joint *d = &sup->j[j];
        const ig_monitor_fault c = joint_condition(sup, j);
        if (c == IG_MONITOR_FAULT_NONE) {
            d->was_ready = true;
        } else if (d->was_ready && (sup->fault == IG_MONITOR_FAULT_NONE)) {
            sup->fault = c;
            sup->fault_joint = (uint8_t)j;
        } else {
            /* not yet ready (start-up waits), or a later joint's fault */
        }
        /* age for the next cycle: a frame of the next cycle resets it */
        if (d->hb_age_cycles < AGE_MAX) {
            d->hb_age_cycles++;
        }
        if (d->sw_age_cycles < AGE_MAX) {
            d->sw_age_cycles++;
        }
    }
}

bool ig_drive_sup_ready(const ig_drive_sup *sup, uint8_t j)
{
    if ((uint32_t)j >= sup_joint_count(sup)) {
        return true;
    }
    return joint_condition(sup, j) == IG_MONITOR_FAULT_NONE;
}

ig_monitor_fault ig_drive_sup_fault(const ig_drive_sup *sup)
{
    return (sup == NULL) ? IG_MONITOR_FAULT_NONE : sup->fault;
}
