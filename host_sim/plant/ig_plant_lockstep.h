/* ig_plant_lockstep: the plant and the monitor in one process, in lockstep
 * on the simulated bus (hal/sim), deterministic to the bit (host).
 *
 * One cycle k at t_k = k / rate, everything on the sim bus's virtual clock:
 *   1. the plant's encoders and the controller's request (ig_plant_cycle_begin),
 *      encoded by the wire layer (frame faults applied), sent by the plant node;
 *   2. the bus advances to t_k + T/4: the frames reach the monitor node;
 *   3. the monitor runs one ig_app_cycle (not during a stall_monitor fault;
 *      during a bus_off fault the monitor's node is bus-off);
 *   4. the bus advances to t_k + T/2: the clamped command and status reach
 *      the plant node; the plant decodes them;
 *   5. the drives get the clamped command and the stop output (the monitor
 *      node's stop line, as wired on a real cell) and advance by T;
 *   6. the bus advances to t_{k+1}.
 * With the monitor left out (with_monitor false) the drives follow the
 * controller's request: the counterfactual "what would have happened".
 * The trace hash covers the plant's values and the monitor's outputs of
 * every cycle. */
#ifndef IG_PLANT_LOCKSTEP_H
#define IG_PLANT_LOCKSTEP_H

#include <stdbool.h>
#include <stdint.h>

#include "firmware/app/ig_app.h"
#include "hal/sim/ig_sim_bus.h"
#include "host_sim/plant/ig_plant.h"
#include "host_sim/plant/ig_plant_faultwatch.h"
#include "host_sim/plant/ig_plant_wire.h"

typedef struct {
    ig_sim_bus bus;
    ig_sim_node *mon_node;
    ig_sim_node *plant_node;
    ig_hal mon_hal;
    ig_hal plant_hal;
    bool with_monitor;
    ig_app_config cfg;
    ig_app app;
    ig_plant plant;
    ig_plant_wire wire;
    uint64_t period_us;
    uint64_t hash;
    /* safe-stop timing, from the earliest fault's start (s; -1 = never) */
    double t_stop_state_s;   /* monitor left RUN for SAFE_STOP or FAULT */
    double t_stop_output_s;  /* stop output asserted */
    double t_standstill_s;   /* every joint below 1e-3 rad/s after the fault */
    bool was_running;        /* the monitor reached RUN before the first fault */
    ig_plant_faultwatch watch; /* precondition at the fault and reaction times (the verdict) */
    uint32_t max_unanswered_run;  /* longest run of cycles without a complete clamped command (after RUN) */
    uint32_t clamped_cycles;      /* cycles with a complete clamped command */
    uint32_t unanswered_run;
} ig_plant_lockstep;

/* Sets up bus, monitor (ig_app_config_default for the robot at the
 * scenario's rate, FD when fd) and plant. The profile is the scenario's
 * (scn->profile: CIA402 gives both the app and the wire layer the CiA 402
 * profile, with the app's CiA 402 configuration copied to the wire layer;
 * NATIVE or UNSET the native one). IG_E_CONFIG if
 * the app or the plant refuse. *ls is large: give it static storage. */
ig_status ig_plant_lockstep_init(ig_plant_lockstep *ls, const ig_robot_desc *robot, const ig_scenario *scn,
                                 const ig_plant_human *human, uint64_t seed, bool with_monitor, bool fd);

/* One cycle; returns false once the scenario's duration is over. */
bool ig_plant_lockstep_cycle(ig_plant_lockstep *ls);

/* The monitor's outputs of the last cycle (NULL without a monitor). */
const ig_monitor_outputs *ig_plant_lockstep_outputs(const ig_plant_lockstep *ls);

#endif
