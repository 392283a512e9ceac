/* ig_hal: the wrappers and the backend-independent helpers. Freestanding. */
#include "hal/ig_hal.h"

ig_status ig_hal_can_send(const ig_hal *hal, const ig_can_frame *frame)
{
    if ((hal == NULL) || (hal->ops == NULL) || (frame == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->can_send == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->can_send(hal->ctx, frame);
}

ig_status ig_hal_can_receive(const ig_hal *hal, ig_can_frame *frame)
{
    if ((hal == NULL) || (hal->ops == NULL) || (frame == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->can_receive == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->can_receive(hal->ctx, frame);
}

ig_status ig_hal_can_set_filters(const ig_hal *hal, const ig_hal_can_filter *filters, uint8_t n)
{
    if ((hal == NULL) || (hal->ops == NULL) || (n > IG_HAL_MAX_FILTERS) || ((filters == NULL) && (n > 0u))) {
        return IG_E_ARG;
    }
    if (hal->ops->can_set_filters == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->can_set_filters(hal->ctx, filters, n);
}

ig_status ig_hal_can_get_status(const ig_hal *hal, ig_hal_can_status *status)
{
    if ((hal == NULL) || (hal->ops == NULL) || (status == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->can_get_status == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->can_get_status(hal->ctx, status);
}

uint64_t ig_hal_now_us(const ig_hal *hal)
{
    if ((hal == NULL) || (hal->ops == NULL) || (hal->ops->now_us == NULL)) {
        return 0u;
    }
    return hal->ops->now_us(hal->ctx);
}

ig_status ig_hal_tick_start(const ig_hal *hal, uint32_t period_us)
{
    if ((hal == NULL) || (hal->ops == NULL) || (period_us == 0u)) {
        return IG_E_ARG;
    }
    if (hal->ops->tick_start == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->tick_start(hal->ctx, period_us);
}

ig_status ig_hal_tick_wait(const ig_hal *hal, ig_hal_tick *tick)
{
    if ((hal == NULL) || (hal->ops == NULL) || (tick == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->tick_wait == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->tick_wait(hal->ctx, tick);
}

ig_status ig_hal_watchdog_start(const ig_hal *hal, uint32_t timeout_ms)
{
    if ((hal == NULL) || (hal->ops == NULL) || (timeout_ms == 0u)) {
        return IG_E_ARG;
    }
    if (hal->ops->watchdog_start == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->watchdog_start(hal->ctx, timeout_ms);
}

ig_status ig_hal_watchdog_kick(const ig_hal *hal)
{
    if ((hal == NULL) || (hal->ops == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->watchdog_kick == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->watchdog_kick(hal->ctx);
}

ig_status ig_hal_stop_output_set(const ig_hal *hal, bool asserted)
{
    if ((hal == NULL) || (hal->ops == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->stop_output_set == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->stop_output_set(hal->ctx, asserted);
}

ig_status ig_hal_stop_output_read(const ig_hal *hal, bool *asserted)
{
    if ((hal == NULL) || (hal->ops == NULL) || (asserted == NULL)) {
        return IG_E_ARG;
    }
    if (hal->ops->stop_output_read == NULL) {
        return IG_E_UNSUPPORTED;
    }
    return hal->ops->stop_output_read(hal->ctx, asserted);
}

bool ig_hal_can_len_valid(uint8_t len, bool fd)
{
    if (len <= 8u) {
        return true;
    }
    if (!fd) {
        return false;
    }
    /* CAN FD DLC 9..15 -> 12, 16, 20, 24, 32, 48, 64 (ISO 11898-1:2015). */
    return (len == 12u) || (len == 16u) || (len == 20u) || (len == 24u) || (len == 32u) || (len == 48u) ||
           (len == 64u);
}

uint8_t ig_hal_can_fd_len_round_up(uint8_t len)
{
    static const uint8_t fd_lens[7] = {12u, 16u, 20u, 24u, 32u, 48u, 64u};
    uint8_t out = 64u;
    if (len <= 8u) {
        out = len;
    } else {
        for (uint8_t i = 0u; i < 7u; i++) {
            if (fd_lens[i] >= len) {
                out = fd_lens[i];
                break;
            }
        }
    }
    return out;
}

bool ig_hal_can_filter_match(const ig_hal_can_filter *filter, const ig_can_frame *frame)
{
    if ((filter == NULL) || (frame == NULL)) {
        return false;
    }
    const bool frame_eff = (frame->flags & IG_CAN_FLAG_EFF) != 0u;
    if (frame_eff != filter->eff) {
        return false;
    }
    return (frame->id & filter->mask) == (filter->id & filter->mask);
}

ig_hal_bus_state ig_hal_bus_state_from_error_frame(const ig_can_frame *frame, ig_hal_bus_state prev)
{
    if ((frame == NULL) || ((frame->flags & IG_CAN_FLAG_ERR) == 0u)) {
        return prev;
    }
    ig_hal_bus_state st = prev;
    if ((frame->id & IG_CAN_ERR_BUSOFF) != 0u) {
        st = IG_HAL_BUS_OFF;
    } else if ((frame->id & IG_CAN_ERR_RESTARTED) != 0u) {
        st = IG_HAL_BUS_ACTIVE;
    } else if (((frame->id & IG_CAN_ERR_CRTL) != 0u) && (frame->len >= 2u)) {
        const uint8_t c = frame->data[1];
        if ((c & (IG_CAN_ERR_CRTL_RX_PASSIVE | IG_CAN_ERR_CRTL_TX_PASSIVE)) != 0u) {
            st = IG_HAL_BUS_PASSIVE;
        } else if ((c & (IG_CAN_ERR_CRTL_RX_WARNING | IG_CAN_ERR_CRTL_TX_WARNING)) != 0u) {
            st = IG_HAL_BUS_WARNING;
        } else if ((c & IG_CAN_ERR_CRTL_ACTIVE) != 0u) {
            st = IG_HAL_BUS_ACTIVE;
        } else {
            st = prev; /* overflow-only report: no state change */
        }
    } else {
        st = prev;
    }
    return st;
}

void ig_hal_make_error_frame(ig_can_frame *frame, uint32_t err_class, uint8_t crtl_status, uint8_t tec, uint8_t rec,
                             uint64_t time_us)
{
    if (frame == NULL) {
        return;
    }
    for (uint32_t i = 0u; i < IG_CAN_MAX_DATA; i++) {
        frame->data[i] = 0u;
    }
    frame->id = (err_class | IG_CAN_ERR_CNT) & IG_CAN_EFF_MASK;
    frame->len = (uint8_t)IG_CAN_ERR_LEN;
    frame->flags = (uint8_t)IG_CAN_FLAG_ERR;
    frame->reserved = 0u;
    frame->rx_time_us = time_us;
    frame->data[1] = crtl_status;
    frame->data[6] = tec;
    frame->data[7] = rec;
}
