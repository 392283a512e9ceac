/* ig_sim_bus: deterministic in-memory CAN bus (see the header for the model).
 * Freestanding: fixed arrays only, every loop bounded by a queue size. */
#include "hal/sim/ig_sim_bus.h"

#include <stddef.h>

static void frame_copy(ig_can_frame *dst, const ig_can_frame *src)
{
    *dst = *src;
}

static bool queue_push(ig_sim_queue *q, const ig_can_frame *f)
{
    if (q->count >= IG_SIM_QUEUE_LEN) {
        return false;
    }
    const uint16_t tail = (uint16_t)((q->head + q->count) % IG_SIM_QUEUE_LEN);
    frame_copy(&q->frames[tail], f);
    q->count++;
    return true;
}

static bool queue_pop(ig_sim_queue *q, ig_can_frame *f)
{
    if (q->count == 0u) {
        return false;
    }
    if (f != NULL) {
        frame_copy(f, &q->frames[q->head]);
    }
    q->head = (uint16_t)((q->head + 1u) % IG_SIM_QUEUE_LEN);
    q->count--;
    return true;
}

static const ig_can_frame *queue_peek(const ig_sim_queue *q)
{
    return (q->count == 0u) ? NULL : &q->frames[q->head];
}

uint32_t ig_sim_frame_bits_worst(const ig_can_frame *frame)
{
    if (frame == NULL) {
        return 0u;
    }
    const bool eff = (frame->flags & IG_CAN_FLAG_EFF) != 0u;
    const uint32_t data_bits = ((frame->flags & IG_CAN_FLAG_RTR) != 0u) ? 0u : 8u * (uint32_t)frame->len;
    /* Tail after the CRC sequence: CRC delimiter 1, ACK slot+delimiter 2,
     * EOF 7, intermission 3 (ISO 11898-1 frame layout). */
    const uint32_t tail = 13u;
    uint32_t bits;
    if ((frame->flags & IG_CAN_FLAG_FD) != 0u) {
        /* FD: SOF, id, (SRR, IDE, id ext), r1/RRS, IDE, FDF, res, BRS, ESI, DLC */
        const uint32_t header = eff ? (uint32_t)41u : (uint32_t)22u;
        const uint32_t stuffed = header + data_bits;
        /* stuff count (4) + CRC17/21, with fixed stuff bits 1 + n/4 */
        const uint32_t crc = (frame->len > 16u) ? (uint32_t)21u : (uint32_t)17u;
        const uint32_t crc_field = 4u + crc + 1u + ((4u + crc) / 4u);
        bits = stuffed + ((stuffed - 1u) / 4u) + crc_field + tail;
    } else {
        /* classic: SOF, id, RTR/SRR, IDE, (id ext, RTR), r0/r1, DLC, CRC15 */
        const uint32_t stuffed = (eff ? 54u : 34u) + data_bits;
        bits = stuffed + ((stuffed - 1u) / 4u) + tail;
    }
    return bits;
}

void ig_sim_bus_init(ig_sim_bus *bus, uint32_t bitrate_bps, uint64_t start_us)
{
    if (bus == NULL) {
        return;
    }
    /* Zero everything field by field would be long; a struct assignment
     * from a zero object is the freestanding memset. */
    static const ig_sim_bus zero_bus;
    *bus = zero_bus;
    bus->now_us = start_us;
    bus->line_free_us = start_us;
    bus->bitrate_bps = bitrate_bps;
}

ig_sim_node *ig_sim_bus_add_node(ig_sim_bus *bus)
{
    if ((bus == NULL) || (bus->n_nodes >= IG_SIM_MAX_NODES)) {
        return NULL;
    }
    ig_sim_node *n = &bus->nodes[bus->n_nodes];
    n->bus = bus;
    n->index = bus->n_nodes;
    n->attached = true;
    n->error_reporting = true;
    n->fd_enabled = true;
    n->bus_state = IG_HAL_BUS_ACTIVE;
    n->status.state = IG_HAL_BUS_ACTIVE;
    n->status.fd_enabled = true;
    bus->n_nodes++;
    return n;
}

void ig_sim_bus_set_fault_hook(ig_sim_bus *bus, ig_sim_fault_hook hook, void *hook_ctx)
{
    if (bus != NULL) {
        bus->hook = hook;
        bus->hook_ctx = hook_ctx;
    }
}

static bool node_can_receive(const ig_sim_node *n)
{
    return n->attached && (n->bus_state != IG_HAL_BUS_OFF) && (n->bus_state != IG_HAL_BUS_STOPPED);
}

static bool node_accepts(const ig_sim_node *n, const ig_can_frame *f)
{
    if ((f->flags & IG_CAN_FLAG_FD) != 0u) {
        if (!n->fd_enabled) {
            return false; /* a classic-only controller sees an error, not the frame */
        }
    }
    if (!n->filters_set) {
        return true;
    }
    for (uint8_t i = 0u; i < n->n_filters; i++) {
        if (ig_hal_can_filter_match(&n->filters[i], f)) {
            return true;
        }
    }
    return false;
}

static void node_rx_push(ig_sim_node *n, const ig_can_frame *f)
{
    if (!queue_push(&n->rx, f)) {
        n->status.rx_overflows++;
    }
}

/* Deliver one frame (as it appears after the fault hook) to every node but
 * the sender. */
static void deliver_now(ig_sim_bus *bus, uint8_t src, const ig_can_frame *f, uint64_t t_us)
{
    ig_can_frame copy = *f;
    copy.rx_time_us = t_us;
    for (uint8_t i = 0u; i < bus->n_nodes; i++) {
        ig_sim_node *n = &bus->nodes[i];
        if ((i != src) && node_can_receive(n) && node_accepts(n, &copy)) {
            node_rx_push(n, &copy);
        }
    }
}

static void delay_insert(ig_sim_bus *bus, uint8_t src, const ig_can_frame *f, uint64_t release_us)
{
    if (bus->n_delayed >= IG_SIM_DELAY_SLOTS) {
        bus->frames_delay_overflow++;
        return;
    }
    ig_sim_delayed *d = &bus->delayed[bus->n_delayed];
    d->frame = *f;
    d->release_us = release_us;
    d->seq = bus->delay_seq;
    d->src = src;
    bus->delay_seq++;
    bus->n_delayed++;
}

/* Index of the delayed frame to release first (earliest release, then
 * earliest insertion), or -1 if none is due by t_us. */
static int delay_next_due(const ig_sim_bus *bus, uint64_t t_us)
{
    int best = -1;
    for (uint16_t i = 0u; i < bus->n_delayed; i++) {
        const ig_sim_delayed *d = &bus->delayed[i];
        if (d->release_us <= t_us) {
            if ((best < 0) || (d->release_us < bus->delayed[best].release_us) ||
                ((d->release_us == bus->delayed[best].release_us) && (d->seq < bus->delayed[best].seq))) {
                best = (int)i;
            }
        }
    }
    return best;
}

static void delay_remove(ig_sim_bus *bus, uint16_t idx)
{
    for (uint16_t i = idx; (i + 1u) < bus->n_delayed; i++) {
        bus->delayed[i] = bus->delayed[i + 1u];
    }
    bus->n_delayed--;
}

/* Hand a transmitted frame to the fault hook and deliver accordingly. */
static void transmit_done(ig_sim_bus *bus, uint8_t src, const ig_can_frame *sent, uint64_t t_us)
{
    ig_can_frame f = *sent;
    ig_sim_fault_action act = IG_SIM_FAULT_PASS;
    uint32_t delay_us = 0u;
    bus->frames_transmitted++;
    if (bus->hook != NULL) {
        act = bus->hook(bus->hook_ctx, src, &f, &delay_us);
    }
    ig_sim_node *sender = &bus->nodes[src];
    switch (act) {
    case IG_SIM_FAULT_DROP:
        bus->frames_dropped_by_fault++;
        break;
    case IG_SIM_FAULT_DELAY:
        delay_insert(bus, src, &f, t_us + (uint64_t)delay_us);
        break;
    case IG_SIM_FAULT_DUPLICATE:
        deliver_now(bus, src, &f, t_us);
        deliver_now(bus, src, &f, t_us);
        break;
    case IG_SIM_FAULT_HOLD:
        if (sender->hold_valid) {
            /* already holding one: release the old one first, keep the new */
            deliver_now(bus, src, &sender->hold_frame, t_us);
        }
        sender->hold_frame = f;
        sender->hold_valid = true;
        break;
    case IG_SIM_FAULT_PASS:
    default:
        deliver_now(bus, src, &f, t_us);
        break;
    }
    if ((act != IG_SIM_FAULT_HOLD) && sender->hold_valid) {
        deliver_now(bus, src, &sender->hold_frame, t_us);
        sender->hold_valid = false;
    }
}

/* Arbitration key: lower wins. SFF id 0x123 competes as base id 0x123 with
 * the extension bits recessive, so it beats an EFF frame of the same base. */
static uint32_t arbitration_key(const ig_can_frame *f)
{
    if ((f->flags & IG_CAN_FLAG_EFF) != 0u) {
        return ((f->id & IG_CAN_EFF_MASK) << 1) | 1u;
    }
    return ((f->id & IG_CAN_SFF_MASK) << 19);
}

/* Sender with the winning head frame, or -1 when every TX queue is empty. */
static int arbitration_winner(const ig_sim_bus *bus)
{
    int best = -1;
    uint32_t best_key = 0u;
    for (uint8_t i = 0u; i < bus->n_nodes; i++) {
        const ig_can_frame *h = queue_peek(&bus->nodes[i].tx);
        if (h != NULL) {
            const uint32_t k = arbitration_key(h);
            if ((best < 0) || (k < best_key)) {
                best = (int)i;
                best_key = k;
            }
        }
    }
    return best;
}

static uint64_t frame_time_us(const ig_sim_bus *bus, const ig_can_frame *f)
{
    if (bus->bitrate_bps == 0u) {
        return 0u;
    }
    /* 32-bit arithmetic (no 64-bit division helper in freestanding
     * builds): bits <= 736, so bits * 1e6 < 2^30. Rounded up: a frame never
     * takes less line time than it would. */
    const uint32_t bits = ig_sim_frame_bits_worst(f);
    if (bus->bitrate_bps >= 1000000000u) {
        return 1u;
    }
    return (uint64_t)(((bits * 1000000u) + bus->bitrate_bps - 1u) / bus->bitrate_bps);
}

void ig_sim_bus_advance_to(ig_sim_bus *bus, uint64_t to_us)
{
    if (bus == NULL) {
        return;
    }
    const uint64_t t_us = (to_us < bus->now_us) ? bus->now_us : to_us;
    /* Every iteration removes one frame from a TX queue or the delay list,
     * so the total is bounded by their capacities. */
    const uint32_t max_steps = (IG_SIM_MAX_NODES * IG_SIM_QUEUE_LEN) + IG_SIM_DELAY_SLOTS + 1u;
    bool done = false;
    for (uint32_t step = 0u; (step < max_steps) && !done; step++) {
        const int w = arbitration_winner(bus);
        uint64_t tx_end = UINT64_MAX;
        if (w >= 0) {
            const ig_can_frame *h = queue_peek(&bus->nodes[w].tx);
            /* queued frames carry their enqueue time in rx_time_us */
            uint64_t start = bus->line_free_us;
            if (h->rx_time_us > start) {
                start = h->rx_time_us;
            }
            tx_end = start + frame_time_us(bus, h);
        }
        const int d = delay_next_due(bus, t_us);
        const uint64_t d_time = (d >= 0) ? bus->delayed[d].release_us : UINT64_MAX;
        ig_can_frame f;
        if ((d >= 0) && (d_time <= tx_end)) {
            const ig_sim_delayed rel = bus->delayed[d];
            delay_remove(bus, (uint16_t)d);
            deliver_now(bus, rel.src, &rel.frame, rel.release_us);
        } else if ((w >= 0) && (tx_end <= t_us) && queue_pop(&bus->nodes[w].tx, &f)) {
            bus->busy_us += tx_end - ((f.rx_time_us > bus->line_free_us) ? f.rx_time_us : bus->line_free_us);
            bus->line_free_us = tx_end;
            transmit_done(bus, (uint8_t)w, &f, tx_end);
        } else {
            done = true; /* nothing more finishes by t_us */
        }
    }
    /* line_free_us stays at the end of the last frame: a frame in flight
     * keeps the line busy across calls; idle time is covered by the
     * enqueue time of the next frame. */
    bus->now_us = t_us;
}

void ig_sim_bus_advance(ig_sim_bus *bus, uint32_t dt_us)
{
    if (bus != NULL) {
        ig_sim_bus_advance_to(bus, bus->now_us + (uint64_t)dt_us);
    }
}

/* ---- HAL ops ------------------------------------------------------------ */

static ig_status sim_can_send(void *ctx, const ig_can_frame *frame)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (frame == NULL)) {
        return IG_E_ARG;
    }
    const bool fd = (frame->flags & IG_CAN_FLAG_FD) != 0u;
    const bool eff = (frame->flags & IG_CAN_FLAG_EFF) != 0u;
    if ((frame->flags & IG_CAN_FLAG_ERR) != 0u) {
        return IG_E_ARG;
    }
    if ((fd && !n->fd_enabled) || !ig_hal_can_len_valid(frame->len, fd) ||
        (frame->id > (eff ? IG_CAN_EFF_MASK : IG_CAN_SFF_MASK)) || (fd && ((frame->flags & IG_CAN_FLAG_RTR) != 0u))) {
        return IG_E_ARG;
    }
    if ((n->bus_state == IG_HAL_BUS_OFF) || (n->bus_state == IG_HAL_BUS_STOPPED)) {
        return IG_E_IO;
    }
    ig_can_frame q = *frame;
    q.rx_time_us = n->bus->now_us; /* enqueue time, see ig_sim_bus_advance_to */
    if (!queue_push(&n->tx, &q)) {
        n->status.tx_full++;
        return IG_E_FULL;
    }
    return IG_OK;
}

static ig_status sim_can_receive(void *ctx, ig_can_frame *frame)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (frame == NULL)) {
        return IG_E_ARG;
    }
    return queue_pop(&n->rx, frame) ? IG_OK : IG_E_EMPTY;
}

static ig_status sim_can_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n_filters)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (n_filters > IG_HAL_MAX_FILTERS) || ((filters == NULL) && (n_filters > 0u))) {
        return IG_E_ARG;
    }
    for (uint8_t i = 0u; i < n_filters; i++) {
        n->filters[i] = filters[i];
    }
    n->n_filters = n_filters;
    n->filters_set = true;
    return IG_OK;
}

static ig_status sim_can_get_status(void *ctx, ig_hal_can_status *status)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (status == NULL)) {
        return IG_E_ARG;
    }
    n->status.state = n->bus_state;
    n->status.fd_enabled = n->fd_enabled;
    *status = n->status;
    return IG_OK;
}

static uint64_t sim_now_us(void *ctx)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    const ig_sim_node *n = (const ig_sim_node *)ctx;
    return (n == NULL) ? 0u : n->bus->now_us;
}

static ig_status sim_tick_start(void *ctx, uint32_t period_us)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (period_us == 0u)) {
        return IG_E_ARG;
    }
    n->period_us = period_us;
    n->next_deadline_us = n->bus->now_us + (uint64_t)period_us;
    n->overruns_total = 0u;
    n->tick_started = true;
    return IG_OK;
}

static ig_status sim_tick_wait(void *ctx, ig_hal_tick *tick)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (tick == NULL) || !n->tick_started) {
        return IG_E_ARG;
    }
    const uint64_t now = n->bus->now_us;
    const uint64_t deadline = n->next_deadline_us;
    uint32_t missed = 0u;
    if (now > deadline) {
        const uint64_t late = now - deadline;
        if (late <= (uint64_t)UINT32_MAX) {
            /* 32-bit division: no 64-bit helper in freestanding builds */
            const uint32_t k = 1u + ((uint32_t)late / n->period_us);
            missed = k;
            n->next_deadline_us = deadline + ((uint64_t)k * (uint64_t)n->period_us);
        } else {
            /* more than 71 minutes late: the phase is given up */
            missed = UINT32_MAX;
            n->next_deadline_us = now + (uint64_t)n->period_us;
        }
    } else {
        ig_sim_bus_advance_to(n->bus, deadline);
        n->next_deadline_us = deadline + (uint64_t)n->period_us;
    }
    n->overruns_total = ((UINT32_MAX - n->overruns_total) < missed) ? UINT32_MAX : (n->overruns_total + missed);
    tick->deadline_us = deadline;
    tick->woke_us = n->bus->now_us;
    tick->missed = missed;
    tick->overruns_total = n->overruns_total;
    return IG_OK;
}

static ig_status sim_watchdog_start(void *ctx, uint32_t timeout_ms)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if ((n == NULL) || (timeout_ms == 0u)) {
        return IG_E_ARG;
    }
    n->watchdog_started = true;
    n->watchdog_timeout_ms = timeout_ms;
    n->last_kick_us = n->bus->now_us;
    return IG_OK;
}

static ig_status sim_watchdog_kick(void *ctx)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if (n == NULL) {
        return IG_E_ARG;
    }
    if (!n->watchdog_started) {
        return IG_E_UNSUPPORTED;
    }
    n->last_kick_us = n->bus->now_us;
    n->watchdog_kicks++;
    return IG_OK;
}

static ig_status sim_stop_output_set(void *ctx, bool asserted)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    ig_sim_node *n = (ig_sim_node *)ctx;
    if (n == NULL) {
        return IG_E_ARG;
    }
    n->stop_asserted = asserted;
    n->stop_set_calls++;
    return IG_OK;
}

static ig_status sim_stop_output_read(void *ctx, bool *asserted)
{
    // cppcheck-suppress misra-c2012-11.5 ; the HAL hands each backend its own context as void *
    const ig_sim_node *n = (const ig_sim_node *)ctx;
    if ((n == NULL) || (asserted == NULL)) {
        return IG_E_ARG;
    }
    *asserted = n->stop_stuck ? n->stop_stuck_value : n->stop_asserted;
    return IG_OK;
}



ig_hal ig_sim_node_hal(ig_sim_node *node)
{
    static const ig_hal_ops sim_ops = {
        .can_send = sim_can_send,
        .can_receive = sim_can_receive,
        .can_set_filters = sim_can_set_filters,
        .can_get_status = sim_can_get_status,
        .now_us = sim_now_us,
        .tick_start = sim_tick_start,
        .tick_wait = sim_tick_wait,
        .watchdog_start = sim_watchdog_start,
        .watchdog_kick = sim_watchdog_kick,
        .stop_output_set = sim_stop_output_set,
        .stop_output_read = sim_stop_output_read,
    };
    ig_hal h;
    h.ops = &sim_ops;
    h.ctx = node;
    return h;
}

/* ---- controls ----------------------------------------------------------- */

ig_status ig_sim_node_inject_error(ig_sim_node *node, uint32_t err_class, uint8_t crtl_status)
{
    if (node == NULL) {
        return IG_E_ARG;
    }
    node->status.error_frames++;
    if (!node->error_reporting) {
        return IG_OK;
    }
    ig_can_frame f;
    ig_hal_make_error_frame(&f, err_class, crtl_status, node->status.tx_error_count, node->status.rx_error_count,
                            node->bus->now_us);
    if (!queue_push(&node->rx, &f)) {
        node->status.rx_overflows++;
        return IG_E_FULL;
    }
    return IG_OK;
}

void ig_sim_node_set_bus_state(ig_sim_node *node, ig_hal_bus_state state)
{
    if ((node == NULL) || (state == node->bus_state)) {
        return;
    }
    const ig_hal_bus_state prev = node->bus_state;
    node->bus_state = state;
    node->status.state = state;
    switch (state) {
    case IG_HAL_BUS_WARNING:
        node->status.tx_error_count = 96u; /* warning limit, ISO 11898-1 */
        (void)ig_sim_node_inject_error(node, IG_CAN_ERR_CRTL, IG_CAN_ERR_CRTL_TX_WARNING);
        break;
    case IG_HAL_BUS_PASSIVE:
        node->status.tx_error_count = 128u;
        (void)ig_sim_node_inject_error(node, IG_CAN_ERR_CRTL, IG_CAN_ERR_CRTL_TX_PASSIVE);
        break;
    case IG_HAL_BUS_OFF:
        node->status.tx_error_count = 255u;
        node->status.bus_off_events++;
        /* the controller abandons its pending transmissions */
        node->tx.head = 0u;
        node->tx.count = 0u;
        /* the error frame is the last thing the node sees until restart:
         * push it after the state change so the receive path delivers it */
        node->status.error_frames++;
        if (node->error_reporting) {
            ig_can_frame f;
            ig_hal_make_error_frame(&f, IG_CAN_ERR_BUSOFF, 0u, 255u, node->status.rx_error_count, node->bus->now_us);
            if (!queue_push(&node->rx, &f)) {
                node->status.rx_overflows++;
            }
        }
        break;
    case IG_HAL_BUS_ACTIVE:
        node->status.tx_error_count = 0u;
        node->status.rx_error_count = 0u;
        (void)ig_sim_node_inject_error(node, (prev >= IG_HAL_BUS_OFF) ? IG_CAN_ERR_RESTARTED : IG_CAN_ERR_CRTL,
                                       (prev >= IG_HAL_BUS_OFF) ? 0u : IG_CAN_ERR_CRTL_ACTIVE);
        break;
    case IG_HAL_BUS_STOPPED:
    default:
        node->tx.head = 0u;
        node->tx.count = 0u;
        break;
    }
}

void ig_sim_node_set_fd(ig_sim_node *node, bool fd_enabled)
{
    if (node != NULL) {
        node->fd_enabled = fd_enabled;
        node->status.fd_enabled = fd_enabled;
    }
}

void ig_sim_node_set_error_reporting(ig_sim_node *node, bool on)
{
    if (node != NULL) {
        node->error_reporting = on;
    }
}

void ig_sim_node_set_stop_stuck(ig_sim_node *node, bool stuck, bool stuck_value)
{
    if (node != NULL) {
        node->stop_stuck = stuck;
        node->stop_stuck_value = stuck_value;
    }
}

bool ig_sim_node_watchdog_expired(const ig_sim_node *node)
{
    if ((node == NULL) || !node->watchdog_started) {
        return false;
    }
    const uint64_t now = node->bus->now_us;
    return (now - node->last_kick_us) > ((uint64_t)node->watchdog_timeout_ms * 1000u);
}

uint16_t ig_sim_node_rx_pending(const ig_sim_node *node)
{
    return (node == NULL) ? 0u : node->rx.count;
}

uint16_t ig_sim_node_tx_pending(const ig_sim_node *node)
{
    return (node == NULL) ? 0u : node->tx.count;
}
