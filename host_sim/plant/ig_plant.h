/* ig_plant: the robot cell around the monitor, one cycle at a time (host).
 *
 * Owns the drives (one per joint), the motion controller playing the
 * scenario, the human and the contact evaluation, and the scenario's
 * fault schedule. It knows nothing of CAN: the wire layer
 * (ig_plant_wire.h) turns what the plant sends into frames and the
 * monitor's frames back into what it receives, and applies the frame-level
 * faults; harnesses (the in-process lockstep, build/ig-plant over SocketCAN)
 * move the frames.
 *
 * One cycle k (t = k / rate):
 *   ig_plant_cycle_begin: the drives' encoder readings (with the NaN and
 *     out-of-range faults applied) and the controller's requested velocities
 *     for this cycle, plus a payload request when due;
 *   ig_plant_cycle_end: the latest clamped command (if one arrived) goes to
 *     the drives (or the requested one, under the ignore_clamp fault), the
 *     stop output brakes them, the drives advance by one cycle, contacts
 *     are checked.
 * Deterministic: same robot, scenario, human and seed -> the same sequence
 * of values to the bit (ig_plant_trace_hash). */
#ifndef IG_PLANT_H
#define IG_PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "host_sim/plant/ig_plant_contact.h"
#include "host_sim/plant/ig_plant_drive.h"
#include "host_sim/plant/ig_plant_human.h"
#include "host_sim/plant/ig_plant_motion.h"
#include "host_sim/plant/ig_plant_rng.h"
#include "host_sim/plant/ig_plant_scenario.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"

/* What the plant puts on the bus in one cycle. */
typedef struct {
    double q_meas[IG_MAX_JOINTS];   /* encoder positions (may be NaN/out of range under faults) */
    double dq_meas[IG_MAX_JOINTS];
    double dq_req[IG_MAX_JOINTS];   /* motion controller's request */
    bool payload_request;
    double payload_kg;
    double payload_com_m[3];
} ig_plant_tx;

/* What reached the plant from the monitor in one cycle. */
typedef struct {
    bool have_clamped;                /* a valid clamped command arrived */
    double dq_clamped[IG_MAX_JOINTS];
    bool stop_output;                 /* the monitor's stop output (brakes) */
} ig_plant_rx;

typedef struct {
    const ig_robot_desc *robot;
    ig_scenario scn;
    bool has_human;
    ig_plant_human human;
    uint64_t seed;
    double dt_s;
    uint64_t cycle;
    double t_s;
    ig_rbd_model_d model;     /* with the payload as really mounted */
    ig_rbd_state_d st;        /* at the true q of the current cycle */
    ig_plant_drive drive[IG_MAX_JOINTS];
    ig_plant_rng noise_rng;
    ig_plant_motion motion;
    ig_plant_tx tx;           /* last cycle_begin output */
    ig_plant_contact_event contact;
    bool bypass_monitor;      /* counterfactual: drives follow the request */
    bool stop_output_seen;
    double first_fault_s;     /* start of the earliest fault, or -1 */
    uint64_t hash;            /* FNV-1a over the trace */
} ig_plant;

/* Prepares the plant: the robot's model (IG_E_CONFIG if ig_rbd refuses it),
 * start pose (the scenario's, clamped into the joint limits, else the
 * middle of each joint's range), drives from the scenario's drive model.
 * human may be NULL (no human). *p is large: give it static storage. */
ig_status ig_plant_init(ig_plant *p, const ig_robot_desc *robot, const ig_scenario *scn, const ig_plant_human *human,
                        uint64_t seed);

/* Whether a fault of kind `k` (for frames of msg m, or any msg when m is
 * IG_SCN_MSG_ANY) is active at time t_s; returns the fault or NULL. A
 * fault with for_s == 0 is active for one cycle. */
const ig_scn_fault *ig_plant_fault_active(const ig_plant *p, ig_scn_fault_kind k, ig_scn_msg m, double t_s);

void ig_plant_cycle_begin(ig_plant *p, ig_plant_tx *tx);
void ig_plant_cycle_end(ig_plant *p, const ig_plant_rx *rx);

/* True when the scenario's time is over. */
bool ig_plant_finished(const ig_plant *p);

/* Speed of point `pt` from the true joint velocities (m/s). */
double ig_plant_point_speed(const ig_plant *p, uint8_t pt);
/* Reflected mass of point pt along its true motion (kg). */
double ig_plant_point_mass(const ig_plant *p, uint8_t pt);

/* Mix values into a running FNV-1a hash (bit patterns of the doubles). */
uint64_t ig_plant_hash_doubles(uint64_t h, const double *v, unsigned n);
uint64_t ig_plant_hash_u64(uint64_t h, uint64_t v);

#endif
