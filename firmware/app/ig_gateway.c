/* ig_gateway: see the header. Freestanding. */
#include "firmware/app/ig_gateway.h"

#include "firmware/protocol/ig_native.h"

static bool plain(const ig_can_frame *f)
{
    return (f->flags & (uint8_t)(IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR | IG_CAN_FLAG_ERR)) == 0u;
}

static uint32_t gw_joint_count(const ig_gateway *gw)
{
    return (gw->cia->n_joints > IG_CIA402_MAX_JOINTS) ? IG_CIA402_MAX_JOINTS : (uint32_t)gw->cia->n_joints;
}

static bool is_rpdo2(const ig_gateway *gw, uint32_t id)
{
    for (uint32_t j = 0u; j < gw_joint_count(gw); j++) {
        if (id == (uint32_t)gw->cia->joint[j].rpdo_id) {
            return true;
        }
    }
    return false;
}

static bool is_control(const ig_gateway *gw, uint32_t id)
{
    for (uint32_t j = 0u; j < gw_joint_count(gw); j++) {
        if ((gw->cia->joint[j].control_rpdo_id != 0u) && (id == (uint32_t)gw->cia->joint[j].control_rpdo_id)) {
            return true;
        }
    }
    return false;
}

/* What the app reads from the drive segment. */
static bool for_app_from_drives(const ig_gateway *gw, uint32_t id)
{
    if ((id > IG_CIA402_HEARTBEAT_BASE) && (id <= (IG_CIA402_HEARTBEAT_BASE + 127u))) {
        return true;
    }
    for (uint32_t j = 0u; j < gw_joint_count(gw); j++) {
        const ig_cia402_joint_config *jc = &gw->cia->joint[j];
        if ((id == (uint32_t)jc->tpdo_id) || ((jc->status_tpdo_id != 0u) && (id == (uint32_t)jc->status_tpdo_id))) {
            return true;
        }
    }
    return false;
}

/* What the app reads from the controller segment. */
static bool for_app_from_controller(const ig_gateway *gw, uint32_t id)
{
    return is_rpdo2(gw, id) || (id == IG_NATIVE_ID_FAULT_RESET) || (id == IG_NATIVE_ID_CONFIG_REQUEST) ||
           (id == IG_NATIVE_ID_CONFIG_REQUEST_FD);
}

static void forward(ig_gateway *gw, const ig_hal *to, const ig_can_frame *f, uint32_t *count)
{
    if (ig_hal_can_send(to, f) == IG_OK) {
        (*count)++;
    } else {
        gw->counters.forward_failed++;
    }
}

static void queue_for_app(ig_gateway *gw, const ig_can_frame *f)
{
    if (gw->q_n >= IG_GATEWAY_QUEUE) {
        /* the oldest goes: a newer TPDO or heartbeat supersedes it */
        gw->counters.queue_full++;
        gw->q_rd = (gw->q_rd + 1u) % IG_GATEWAY_QUEUE;
        gw->q_n--;
    }
    gw->q[(gw->q_rd + gw->q_n) % IG_GATEWAY_QUEUE] = *f;
    gw->q_n++;
}

void ig_gateway_pump_drives(ig_gateway *gw)
{
    if ((gw == NULL) || (gw->cia == NULL)) {
        return;
    }
    for (uint32_t k = 0u; k < IG_GATEWAY_PUMP_MAX; k++) {
        ig_can_frame f;
        if (ig_hal_can_receive(&gw->drv, &f) != IG_OK) {
            break;
        }
        if (!plain(&f)) {
            if ((f.flags & IG_CAN_FLAG_ERR) != 0u) {
                queue_for_app(gw, &f); /* the drive segment's bus state is the app's concern */
            }
            continue;
        }
        if (is_rpdo2(gw, f.id) || is_control(gw, f.id) || (f.id == (uint32_t)gw->cia->sync_id) ||
            (f.id == IG_CIA402_NMT_ID)) {
            gw->counters.drive_foreign++; /* only the monitor/controller send these here */
            continue;
        }
        forward(gw, &gw->ctl_tx, &f, &gw->counters.up_forwarded);
        if (for_app_from_drives(gw, f.id)) {
            queue_for_app(gw, &f);
        }
    }
}

void ig_gateway_note_sync(ig_gateway *gw, const ig_can_frame *sync)
{
    if ((gw != NULL) && (sync != NULL)) {
        gw->sync = *sync;
        gw->sync_pending = true;
    }
}

void ig_gateway_end_cycle(ig_gateway *gw)
{
    if ((gw != NULL) && gw->sync_pending) {
        gw->sync_pending = false;
        forward(gw, &gw->drv, &gw->sync, &gw->counters.syncs);
    }
}

/* ---- the HAL the app sees ------------------------------------------------ */

/* The HAL hands each backend its own context as void * (hal/ig_hal.h). */
static ig_gateway *gw_of(void *ctx)
{
    return (ig_gateway *)ctx; // cppcheck-suppress misra-c2012-11.5 ; the HAL's context pointer (hal/ig_hal.h) is this gateway, set by ig_gateway_hal
}

static ig_status gw_can_send(void *ctx, const ig_can_frame *f)
{
    ig_gateway *gw = gw_of(ctx);
    if (f == NULL) {
        return IG_E_ARG;
    }
    if (plain(f) && is_rpdo2(gw, f->id)) {
        return ig_hal_can_send(&gw->drv, f);
    }
    return ig_hal_can_send(&gw->ctl, f);
}

static ig_status gw_can_receive(void *ctx, ig_can_frame *f)
{
    ig_gateway *gw = gw_of(ctx);
    if (f == NULL) {
        return IG_E_ARG;
    }
    ig_gateway_pump_drives(gw);
    if (gw->q_n > 0u) {
        *f = gw->q[gw->q_rd];
        gw->q_rd = (gw->q_rd + 1u) % IG_GATEWAY_QUEUE;
        gw->q_n--;
        return IG_OK;
    }
    for (uint32_t k = 0u; k < IG_GATEWAY_PUMP_MAX; k++) {
        ig_can_frame c;
        const ig_status st = ig_hal_can_receive(&gw->ctl, &c);
        if (st != IG_OK) {
            return st;
        }
        if (!plain(&c)) {
            if ((c.flags & IG_CAN_FLAG_ERR) != 0u) {
                *f = c;
                return IG_OK;
            }
            gw->counters.ctl_dropped++;
        } else if (c.id == (uint32_t)gw->cia->sync_id) {
            ig_gateway_note_sync(gw, &c); /* forwarded after the cycle */
            *f = c;                       /* and the app's too (SYNC checks, --log) */
            return IG_OK;
        } else if ((c.id == IG_CIA402_NMT_ID) || is_control(gw, c.id)) {
            forward(gw, &gw->drv, &c, &gw->counters.down_forwarded);
        } else if (for_app_from_controller(gw, c.id)) {
            *f = c;
            return IG_OK;
        } else {
            gw->counters.ctl_dropped++;
        }
    }
    return IG_E_EMPTY;
}

static ig_status gw_can_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n)
{
    /* both segments receive everything: forwarding needs every frame */
    (void)ctx;
    (void)filters;
    (void)n;
    return IG_OK;
}

static ig_status gw_can_get_status(void *ctx, ig_hal_can_status *st)
{
    ig_gateway *gw = gw_of(ctx);
    if (st == NULL) {
        return IG_E_ARG;
    }
    ig_hal_can_status a;
    ig_hal_can_status b;
    const ig_status sa = ig_hal_can_get_status(&gw->ctl, &a);
    const ig_status sb = ig_hal_can_get_status(&gw->drv, &b);
    if ((sa != IG_OK) || (sb != IG_OK)) {
        return (sa != IG_OK) ? sa : sb;
    }
    *st = a;
    if (b.state > st->state) {
        st->state = b.state;
    }
    st->fd_enabled = a.fd_enabled && b.fd_enabled;
    st->rx_overflows = a.rx_overflows + b.rx_overflows + gw->counters.queue_full;
    st->tx_full = a.tx_full + b.tx_full;
    st->error_frames = a.error_frames + b.error_frames;
    st->bus_off_events = a.bus_off_events + b.bus_off_events;
    return IG_OK;
}

static uint64_t gw_now_us(void *ctx)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_now_us(&gw->ctl);
}

static ig_status gw_tick_start(void *ctx, uint32_t period_us)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_tick_start(&gw->ctl, period_us);
}

static ig_status gw_tick_wait(void *ctx, ig_hal_tick *tick)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_tick_wait(&gw->ctl, tick);
}

static ig_status gw_watchdog_start(void *ctx, uint32_t timeout_ms)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_watchdog_start(&gw->ctl, timeout_ms);
}

static ig_status gw_watchdog_kick(void *ctx)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_watchdog_kick(&gw->ctl);
}

static ig_status gw_stop_output_set(void *ctx, bool asserted)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_stop_output_set(&gw->ctl, asserted);
}

static ig_status gw_stop_output_read(void *ctx, bool *asserted)
{
    ig_gateway *gw = gw_of(ctx);
    return ig_hal_stop_output_read(&gw->ctl, asserted);
}

ig_status ig_gateway_init(ig_gateway *gw, const ig_hal *ctl, const ig_hal *ctl_tx, const ig_hal *drv,
                          const ig_cia402_config *cia)
{
    if ((gw == NULL) || (ctl == NULL) || (ctl_tx == NULL) || (drv == NULL) || (cia == NULL)) {
        return IG_E_ARG;
    }
    gw->ctl = *ctl;
    gw->ctl_tx = *ctl_tx;
    gw->drv = *drv;
    gw->cia = cia;
    gw->q_rd = 0u;
    gw->q_n = 0u;
    gw->sync_pending = false;
    gw->counters.up_forwarded = 0u;
    gw->counters.down_forwarded = 0u;
    gw->counters.ctl_dropped = 0u;
    gw->counters.drive_foreign = 0u;
    gw->counters.forward_failed = 0u;
    gw->counters.queue_full = 0u;
    gw->counters.syncs = 0u;
    gw->ops.can_send = gw_can_send;
    gw->ops.can_receive = gw_can_receive;
    gw->ops.can_set_filters = gw_can_set_filters;
    gw->ops.can_get_status = gw_can_get_status;
    gw->ops.now_us = gw_now_us;
    gw->ops.tick_start = gw_tick_start;
    gw->ops.tick_wait = gw_tick_wait;
    gw->ops.watchdog_start = gw_watchdog_start;
    gw->ops.watchdog_kick = gw_watchdog_kick;
    gw->ops.stop_output_set = gw_stop_output_set;
    gw->ops.stop_output_read = gw_stop_output_read;
    return IG_OK;
}

ig_hal ig_gateway_hal(ig_gateway *gw)
{
    ig_hal h;
    h.ops = (gw == NULL) ? NULL : &gw->ops;
    h.ctx = gw;
    return h;
}
