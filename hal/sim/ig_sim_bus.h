/* ig_sim_bus: a deterministic in-memory CAN bus with a virtual clock, the
 * simulated HAL backend for unit tests and the in-process simulator.
 *
 * Model:
 * - One bus object holds up to IG_SIM_MAX_NODES nodes and the virtual clock
 *   (bus->now_us). Only the caller moves the clock: ig_sim_bus_advance_to()
 *   (or a node's tick_wait, see below). Nothing depends on the host clock,
 *   so a run is reproducible to the bit.
 * - can_send puts the frame in the sender's TX queue (IG_SIM_QUEUE_LEN
 *   frames; IG_E_FULL beyond). Advancing the clock transmits queued frames
 *   in arbitration order (lowest identifier first, SFF before EFF of the
 *   same base id): with bitrate_bps == 0 instantly, otherwise each frame
 *   occupies the line for its worst-case stuffed length (classic: 135 bits
 *   SFF / 160 EFF for 8 bytes, Linux can_frame_bits(), see
 *   ig_sim_frame_bits_worst), so an overloaded bus backs the queues up the
 *   way a real one does. Simplification: a frame queued later than the
 *   moment the line became free can still win arbitration over it (the
 *   model picks among all queued frames); it never makes a frame earlier
 *   than a real bus would by more than one frame time.
 * - A transmitted frame is delivered to every other node that is not
 *   bus-off/stopped and whose filters accept it (no loopback to the
 *   sender, like SocketCAN's default), with rx_time_us = end of
 *   transmission. A full RX queue drops the new frame and counts an
 *   rx overflow on that node.
 * - Fault hook: before delivery, the bus asks the hook (if any) what to do
 *   with each transmitted frame: pass, drop, delay by N us, duplicate,
 *   hold (reorder: the frame is delivered right after the next frame from
 *   the same sender). The hook may also modify the frame (corrupt a byte).
 * - Bus state per node (ig_sim_node_set_bus_state): entering WARNING,
 *   PASSIVE or OFF queues a SocketCAN-layout error frame to that node (if
 *   its error reporting is on). A bus-off node can neither send (IG_E_IO)
 *   nor receive; its TX queue is flushed, like a controller that went
 *   bus-off. Going back to ACTIVE queues an IG_CAN_ERR_RESTARTED frame.
 * - tick_wait on a node advances the bus clock to that node's next
 *   deadline if it lies ahead (transmitting and delivering on the way) and
 *   counts an overrun if it has passed. With several nodes in one bus only
 *   one of them should drive the clock this way; a lockstep harness
 *   instead calls ig_sim_bus_advance_to() itself.
 * - Watchdog: kicks are counted; ig_sim_node_watchdog_expired() tells
 *   whether the node's timeout has elapsed since the last kick (or start).
 * - Stop output: a stored bool; read-back returns it unless the test made
 *   the output "stuck" (ig_sim_node_set_stop_stuck), modelling a failed
 *   output stage.
 * Every loop is bounded by the fixed queue sizes. Freestanding. */
#ifndef IG_SIM_BUS_H
#define IG_SIM_BUS_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/ig_hal.h"

#define IG_SIM_MAX_NODES 8u
#define IG_SIM_QUEUE_LEN 64u   /* per node, TX and RX each */
#define IG_SIM_DELAY_SLOTS 64u /* frames delayed by the fault hook, bus-wide */

typedef enum {
    IG_SIM_FAULT_PASS = 0,
    IG_SIM_FAULT_DROP,      /* the frame is lost on the wire */
    IG_SIM_FAULT_DELAY,     /* delivered *delay_us later (order among delayed
                               frames: by release time, then by send order) */
    IG_SIM_FAULT_DUPLICATE, /* delivered twice, back to back */
    IG_SIM_FAULT_HOLD       /* delivered right after the sender's next frame */
} ig_sim_fault_action;

/* Fault hook: called once per transmitted frame, in transmission order,
 * with the sender's node index. May modify *frame (the modified frame is
 * what the receivers see) and must set *delay_us for IG_SIM_FAULT_DELAY.
 * Must not call back into the bus. */
typedef ig_sim_fault_action (*ig_sim_fault_hook)(void *hook_ctx, uint8_t src_node, ig_can_frame *frame,
                                                 uint32_t *delay_us);

typedef struct {
    ig_can_frame frames[IG_SIM_QUEUE_LEN];
    uint16_t head;
    uint16_t count;
} ig_sim_queue;

struct ig_sim_bus;

typedef struct {
    struct ig_sim_bus *bus;
    uint8_t index;
    bool attached;
    ig_sim_queue tx;
    ig_sim_queue rx;
    ig_hal_can_filter filters[IG_HAL_MAX_FILTERS];
    uint8_t n_filters;
    bool filters_set;          /* false: accept every frame (SocketCAN default) */
    bool error_reporting;      /* deliver error frames (default true) */
    bool fd_enabled;           /* default true */
    ig_hal_bus_state bus_state;
    ig_hal_can_status status;  /* counters (state mirrors bus_state) */
    /* tick */
    uint32_t period_us;
    uint64_t next_deadline_us;
    uint32_t overruns_total;
    bool tick_started;
    /* watchdog */
    bool watchdog_started;
    uint32_t watchdog_timeout_ms;
    uint64_t last_kick_us;
    uint32_t watchdog_kicks;
    /* stop output */
    bool stop_asserted;
    bool stop_stuck;
    bool stop_stuck_value;
    uint32_t stop_set_calls;
    /* HOLD fault: frame waiting for this node's next transmitted frame */
    bool hold_valid;
    ig_can_frame hold_frame;
} ig_sim_node;

typedef struct {
    ig_can_frame frame;
    uint64_t release_us;
    uint32_t seq;
    uint8_t src;
} ig_sim_delayed;

typedef struct ig_sim_bus {
    uint64_t now_us;
    uint64_t line_free_us; /* end of the frame on the wire */
    uint32_t bitrate_bps;  /* 0: frames take no time */
    ig_sim_node nodes[IG_SIM_MAX_NODES];
    uint8_t n_nodes;
    ig_sim_fault_hook hook;
    void *hook_ctx;
    ig_sim_delayed delayed[IG_SIM_DELAY_SLOTS];
    uint16_t n_delayed;
    uint32_t delay_seq;
    /* bus-wide counters */
    uint32_t frames_transmitted;
    uint32_t frames_dropped_by_fault;
    uint32_t frames_delay_overflow; /* delayed frames lost: delay slots full */
    uint64_t busy_us;               /* line time used, for bus-load figures */
} ig_sim_bus;

/* Empty bus at time start_us with the given bitrate (0 = ideal). */
void ig_sim_bus_init(ig_sim_bus *bus, uint32_t bitrate_bps, uint64_t start_us);
/* Add a node; returns it, or NULL when IG_SIM_MAX_NODES are in use. */
ig_sim_node *ig_sim_bus_add_node(ig_sim_bus *bus);
/* Install (or clear, with NULL) the fault hook. */
void ig_sim_bus_set_fault_hook(ig_sim_bus *bus, ig_sim_fault_hook hook, void *hook_ctx);
/* Move the clock forward to t_us (a t_us in the past is ignored), doing all
 * transmissions and delayed deliveries that finish by then, in time order.
 * Deterministic; bounded by the queue sizes. */
void ig_sim_bus_advance_to(ig_sim_bus *bus, uint64_t t_us);
void ig_sim_bus_advance(ig_sim_bus *bus, uint32_t dt_us);

/* The HAL of one node (ops shared by all sim nodes, ctx = the node). */
ig_hal ig_sim_node_hal(ig_sim_node *node);

/* Test and simulator controls. */
void ig_sim_node_set_bus_state(ig_sim_node *node, ig_hal_bus_state state);
void ig_sim_node_set_fd(ig_sim_node *node, bool fd_enabled);
void ig_sim_node_set_error_reporting(ig_sim_node *node, bool on);
void ig_sim_node_set_stop_stuck(ig_sim_node *node, bool stuck, bool stuck_value);
/* Queue an error frame to this node as its controller would report it. */
ig_status ig_sim_node_inject_error(ig_sim_node *node, uint32_t err_class, uint8_t crtl_status);
/* True when the watchdog was started and timeout_ms has passed since the
 * last kick (or the start) on the bus clock. */
bool ig_sim_node_watchdog_expired(const ig_sim_node *node);
/* Frames waiting in this node's queues. */
uint16_t ig_sim_node_rx_pending(const ig_sim_node *node);
uint16_t ig_sim_node_tx_pending(const ig_sim_node *node);

/* Worst-case bit length of a frame on the wire, including stuff bits and
 * the 3-bit intermission (ISO 11898-1 frame layout; stuffing n + (n-1)/4
 * over the stuffed part, as in Linux can_frame_bits(); for 8-byte SFF this
 * gives 135 bits, EFF 160). FD frames count all bits at the nominal rate,
 * which overstates their time (errs toward a busier bus). */
uint32_t ig_sim_frame_bits_worst(const ig_can_frame *frame);

#endif
