/* ig_canlog: candump-format logging HAL decorator (host code). */
#include "firmware/targets/linux/ig_canlog.h"

#include <string.h>

static const char hexd[] = "0123456789ABCDEF";

size_t ig_canlog_format(char *buf, size_t buf_len, uint64_t realtime_us, const char *iface, const ig_can_frame *f)
{
    if ((buf == NULL) || (f == NULL) || (iface == NULL)) {
        return 0u;
    }
    const bool fd = (f->flags & IG_CAN_FLAG_FD) != 0u;
    const bool err = (f->flags & IG_CAN_FLAG_ERR) != 0u;
    if ((f->len > IG_CAN_MAX_DATA) || (!fd && (f->len > 8u))) {
        return 0u;
    }
    char frame[160];
    size_t n = 0u;
    uint32_t id;
    int digits;
    if (err) {
        id = 0x20000000u | (f->id & IG_CAN_EFF_MASK); /* CAN_ERR_FLAG */
        digits = 8;
    } else if ((f->flags & IG_CAN_FLAG_EFF) != 0u) {
        id = f->id & IG_CAN_EFF_MASK;
        digits = 8;
    } else {
        id = f->id & IG_CAN_SFF_MASK;
        digits = 3;
    }
    for (int i = digits - 1; i >= 0; i--) {
        frame[n++] = hexd[(id >> (4 * i)) & 0xFu];
    }
    frame[n++] = '#';
    if (fd) {
        frame[n++] = '#';
        const unsigned fl = (((f->flags & IG_CAN_FLAG_BRS) != 0u) ? 1u : 0u) | (((f->flags & IG_CAN_FLAG_ESI) != 0u) ? 2u : 0u);
        frame[n++] = hexd[fl];
    } else if ((f->flags & IG_CAN_FLAG_RTR) != 0u) {
        frame[n++] = 'R';
    }
    if (fd || ((f->flags & IG_CAN_FLAG_RTR) == 0u)) {
        for (uint8_t i = 0u; i < f->len; i++) {
            frame[n++] = hexd[f->data[i] >> 4];
            frame[n++] = hexd[f->data[i] & 0xFu];
        }
    }
    frame[n] = '\0';
    const int w = snprintf(buf, buf_len, "(%010llu.%06llu) %s %s\n", (unsigned long long)(realtime_us / 1000000u),
                           (unsigned long long)(realtime_us % 1000000u), iface, frame);
    if ((w < 0) || ((size_t)w >= buf_len)) {
        return 0u;
    }
    return (size_t)w;
}

static void log_frame(ig_canlog *log, const ig_can_frame *f, uint64_t mono_us)
{
    char line[IG_CANLOG_LINE_MAX];
    if (mono_us < log->last_mono_us) {
        mono_us = log->last_mono_us; /* never backwards (see the header) */
        log->clamped_lines++;
    }
    log->last_mono_us = mono_us;
    const int64_t rt = (int64_t)mono_us + log->realtime_offset_us;
    const size_t n = ig_canlog_format(line, sizeof line, (rt > 0) ? (uint64_t)rt : 0u, log->iface, f);
    if ((n == 0u) || (fwrite(line, 1u, n, log->fp) != n)) {
        log->write_errors++;
        return;
    }
    log->lines++;
}

static ig_status cl_send(void *ctx, const ig_can_frame *f)
{
    ig_canlog *log = ctx;
    const ig_status st = ig_hal_can_send(&log->inner, f);
    if (st == IG_OK) {
        log_frame(log, f, ig_hal_now_us(&log->inner));
    }
    return st;
}

static ig_status cl_receive(void *ctx, ig_can_frame *f)
{
    ig_canlog *log = ctx;
    const ig_status st = ig_hal_can_receive(&log->inner, f);
    if (st == IG_OK) {
        log_frame(log, f, (f->rx_time_us != 0u) ? f->rx_time_us : ig_hal_now_us(&log->inner));
    }
    return st;
}

static ig_status cl_set_filters(void *ctx, const ig_hal_can_filter *flt, uint8_t n)
{
    return ig_hal_can_set_filters(&((ig_canlog *)ctx)->inner, flt, n);
}
static ig_status cl_get_status(void *ctx, ig_hal_can_status *st)
{
    return ig_hal_can_get_status(&((ig_canlog *)ctx)->inner, st);
}
static uint64_t cl_now(void *ctx)
{
    return ig_hal_now_us(&((ig_canlog *)ctx)->inner);
}
static ig_status cl_tick_start(void *ctx, uint32_t p)
{
    return ig_hal_tick_start(&((ig_canlog *)ctx)->inner, p);
}
static ig_status cl_tick_wait(void *ctx, ig_hal_tick *t)
{
    ig_canlog *log = ctx;
    (void)fflush(log->fp); /* flush while idle, not in the middle of a cycle */
    return ig_hal_tick_wait(&log->inner, t);
}
static ig_status cl_wd_start(void *ctx, uint32_t ms)
{
    return ig_hal_watchdog_start(&((ig_canlog *)ctx)->inner, ms);
}
static ig_status cl_wd_kick(void *ctx)
{
    return ig_hal_watchdog_kick(&((ig_canlog *)ctx)->inner);
}
static ig_status cl_stop_set(void *ctx, bool a)
{
    return ig_hal_stop_output_set(&((ig_canlog *)ctx)->inner, a);
}
static ig_status cl_stop_read(void *ctx, bool *a)
{
    return ig_hal_stop_output_read(&((ig_canlog *)ctx)->inner, a);
}

ig_hal ig_canlog_wrap(ig_canlog *log, const ig_hal *inner, FILE *fp, const char *iface, int64_t realtime_offset_us)
{
    ig_hal h = {NULL, NULL};
    if ((log == NULL) || (inner == NULL) || (fp == NULL) || (iface == NULL)) {
        return h;
    }
    memset(log, 0, sizeof *log);
    log->inner = *inner;
    log->fp = fp;
    (void)snprintf(log->iface, sizeof log->iface, "%s", iface);
    log->realtime_offset_us = realtime_offset_us;
    log->ops.can_send = cl_send;
    log->ops.can_receive = cl_receive;
    log->ops.can_set_filters = cl_set_filters;
    log->ops.can_get_status = cl_get_status;
    log->ops.now_us = cl_now;
    log->ops.tick_start = cl_tick_start;
    log->ops.tick_wait = cl_tick_wait;
    log->ops.watchdog_start = cl_wd_start;
    log->ops.watchdog_kick = cl_wd_kick;
    log->ops.stop_output_set = cl_stop_set;
    log->ops.stop_output_read = cl_stop_read;
    h.ops = &log->ops;
    h.ctx = log;
    return h;
}
