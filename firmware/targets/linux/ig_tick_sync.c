/* ig_tick_sync: see the header. */
#define _GNU_SOURCE 1 /* sendmmsg, recvmmsg */
#include "firmware/targets/linux/ig_tick_sync.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>

static uint64_t ig_max_u64(uint64_t a, uint64_t b)
{
    return (a > b) ? a : b;
}

/* ---- the HAL ops ----------------------------------------------------- */

static ig_status ts_can_send(void *ctx, const ig_can_frame *f)
{
    ig_tick_sync *s = ctx;
    if (f == NULL) {
        return IG_E_ARG;
    }
    if (s->tx_n >= IG_TICK_SYNC_TX_MAX) {
        s->tx_full++;
        return IG_E_FULL;
    }
    s->tx[s->tx_n++] = *f;
    return IG_OK;
}

static ig_status ts_can_receive(void *ctx, ig_can_frame *f)
{
    ig_tick_sync *s = ctx;
    if (f == NULL) {
        return IG_E_ARG;
    }
    if (s->rx_rd >= s->rx_end) {
        return IG_E_EMPTY;
    }
    *f = s->rx[s->rx_rd++];
    f->reserved = 0u; /* the start-frame mark is this source's own */
    return IG_OK;
}

static ig_status ts_can_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n)
{
    ig_tick_sync *s = ctx;
    if ((n > 0u && filters == NULL) || n > IG_HAL_MAX_FILTERS) {
        return IG_E_ARG;
    }
    if (n >= IG_HAL_MAX_FILTERS) {
        return IG_E_FULL;
    }
    ig_hal_can_filter all[IG_HAL_MAX_FILTERS];
    for (uint8_t i = 0; i < n; i++) {
        all[i] = filters[i];
    }
    all[n].id = s->start_id;
    all[n].mask = IG_CAN_SFF_MASK;
    all[n].eff = false;
    return ig_hal_can_set_filters(&s->inner, all, (uint8_t)(n + 1u));
}

static ig_status ts_can_get_status(void *ctx, ig_hal_can_status *st)
{
    ig_tick_sync *s = ctx;
    if (st == NULL) {
        return IG_E_ARG;
    }
    ig_status r = ig_hal_can_get_status(&s->inner, st);
    if (r != IG_OK) {
        memset(st, 0, sizeof *st);
    }
    /* this source reads the socket, so the inner HAL saw none of it */
    if (s->bus_state > st->state) {
        st->state = s->bus_state;
    }
    st->error_frames += s->error_frames;
    st->bus_off_events += s->bus_off_events;
    st->tx_full += s->tx_full;
    if (s->io.overflows != NULL) {
        st->rx_overflows += s->io.overflows(s->io.ctx);
    }
    return IG_OK;
}

static uint64_t ts_now_us(void *ctx)
{
    ig_tick_sync *s = ctx;
    return s->io.now_us(s->io.ctx);
}

static ig_status ts_tick_start(void *ctx, uint32_t period_us)
{
    ig_tick_sync *s = ctx;
    if (period_us == 0u) {
        return IG_E_ARG;
    }
    s->period_us = period_us;
    s->started = true;
    s->last_start_us = s->io.now_us(s->io.ctx);
    return IG_OK;
}

void ig_tick_sync_flush(ig_tick_sync *s)
{
    if (s->tx_n > 0u) {
        size_t sent = s->io.send(s->io.ctx, s->tx, s->tx_n);
        if (sent < s->tx_n) {
            s->tx_lost += (uint32_t)(s->tx_n - sent);
        }
        s->tx_n = 0;
    }
}

/* Marks a start frame already used (ig_can_frame.reserved, cleared when
 * handed out), so a cycle's start frame left unread is not a second start. */
#define START_USED 0xA5u

/* Frames [from, rx_n): error frames update the bus state; the first start
 * frame ends the cycle. A start frame is a classic 11-bit data frame on
 * start_id with 0 or 1 data byte (CiA 301 SYNC); any other frame on that id
 * is handed to the application like any frame (which counts it as
 * malformed). The start frame stays the cycle's last frame, so the
 * application (and the log) see it. True if found. */
static bool scan_for_start(ig_tick_sync *s, size_t from, uint64_t *start_time_us)
{
    for (size_t i = from; i < s->rx_n; i++) {
        ig_can_frame *f = &s->rx[i];
        if (((f->flags & (IG_CAN_FLAG_ERR | IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR | IG_CAN_FLAG_FD)) == 0u) &&
            (f->id == s->start_id) && (f->len <= 1u) && (f->reserved != START_USED)) {
            *start_time_us = f->rx_time_us;
            f->reserved = START_USED;
            s->rx_end = i + 1u;
            return true;
        }
    }
    return false;
}

static void note_error_frames(ig_tick_sync *s, size_t from)
{
    for (size_t i = from; i < s->rx_n; i++) {
        if ((s->rx[i].flags & IG_CAN_FLAG_ERR) != 0u) {
            const ig_hal_bus_state before = s->bus_state;
            s->error_frames++;
            s->bus_state = ig_hal_bus_state_from_error_frame(&s->rx[i], before);
            if (s->bus_state == IG_HAL_BUS_OFF && before != IG_HAL_BUS_OFF) {
                s->bus_off_events++;
            }
        }
    }
}

static ig_status ts_tick_wait(void *ctx, ig_hal_tick *tick)
{
    ig_tick_sync *s = ctx;
    if (!s->started || tick == NULL) {
        return IG_E_ARG;
    }
    ig_tick_sync_flush(s);
    /* drop what the last cycle consumed; keep what arrived after its start */
    if (s->rx_rd > 0u) {
        memmove(&s->rx[0], &s->rx[s->rx_rd], (s->rx_n - s->rx_rd) * sizeof s->rx[0]);
        s->rx_n -= s->rx_rd;
        s->rx_rd = 0;
    }
    s->rx_end = 0;
    memset(tick, 0, sizeof *tick);
    uint64_t t_start = 0;
    bool found = scan_for_start(s, 0u, &t_start); /* a backlog: the next cycle is already here */
    const bool backlog = found;
    /* bounded: each pass finds the start, fills the buffer or times out;
     * frames without a start frame cost one clock read */
    for (uint32_t pass = 0u; !found && pass < 100000u; pass++) {
        uint32_t wait_us = s->fallback ? s->period_us : s->timeout_us;
        if (!s->fallback && pass > 0u) {
            const uint64_t el = s->io.now_us(s->io.ctx) - s->last_start_us;
            wait_us = (el >= s->timeout_us) ? 0u : (uint32_t)(s->timeout_us - el);
        }
        const size_t before = s->rx_n;
        size_t got = 0;
        if ((wait_us > 0u) && (s->rx_n < IG_TICK_SYNC_RX_MAX)) {
            got = s->io.recv(s->io.ctx, &s->rx[s->rx_n], IG_TICK_SYNC_RX_MAX - s->rx_n, wait_us);
            s->rx_n += got;
        }
        note_error_frames(s, before);
        found = (got > 0u) && scan_for_start(s, before, &t_start);
        if (!found && ((got == 0u) || s->fallback || (s->rx_n >= IG_TICK_SYNC_RX_MAX))) {
            /* no cycle start within the bound (or, in the fallback, within
             * one period; or a full buffer): a cycle on the own timer */
            tick->missed = s->fallback ? 0u : 1u;
            if (!s->fallback) {
                s->timeouts++;
            }
            s->fallback = true;
            s->fallback_ticks++;
            s->rx_end = s->rx_n;
            tick->woke_us = s->io.now_us(s->io.ctx);
            tick->deadline_us = tick->woke_us;
            tick->overruns_total = s->timeouts;
            return IG_OK;
        }
    }
    if (!found) {
        return IG_E_IO;
    }
    if (t_start == 0u) {
        t_start = s->io.now_us(s->io.ctx); /* no kernel timestamp */
    }
    s->fallback = false;
    s->cycles++;
    s->last_start_us = t_start;
    tick->deadline_us = t_start;
    /* a start frame that was already waiting: this cycle is late by the time
     * since it arrived (one clock read, only then; a start frame received
     * while waiting has just arrived) */
    tick->woke_us = backlog ? ig_max_u64(s->io.now_us(s->io.ctx), t_start) : t_start;
    if (backlog) {
        s->backlog_cycles++;
    }
    tick->overruns_total = s->timeouts;
    return IG_OK;
}

static ig_status ts_wd_start(void *ctx, uint32_t ms)
{
    return ig_hal_watchdog_start(&((ig_tick_sync *)ctx)->inner, ms);
}
static ig_status ts_wd_kick(void *ctx)
{
    return ig_hal_watchdog_kick(&((ig_tick_sync *)ctx)->inner);
}
static ig_status ts_stop_set(void *ctx, bool a)
{
    return ig_hal_stop_output_set(&((ig_tick_sync *)ctx)->inner, a);
}
static ig_status ts_stop_read(void *ctx, bool *a)
{
    return ig_hal_stop_output_read(&((ig_tick_sync *)ctx)->inner, a);
}

ig_status ig_tick_sync_init(ig_tick_sync *s, const ig_hal *inner, const ig_tick_sync_io *io, uint32_t start_id,
                            uint32_t timeout_us)
{
    if (s == NULL || inner == NULL || io == NULL || io->recv == NULL || io->send == NULL || io->now_us == NULL ||
        start_id > IG_CAN_SFF_MASK || timeout_us == 0u) {
        return IG_E_ARG;
    }
    memset(s, 0, sizeof *s);
    s->inner = *inner;
    s->io = *io;
    s->start_id = start_id;
    s->timeout_us = timeout_us;
    s->ops.can_send = ts_can_send;
    s->ops.can_receive = ts_can_receive;
    s->ops.can_set_filters = ts_can_set_filters;
    s->ops.can_get_status = ts_can_get_status;
    s->ops.now_us = ts_now_us;
    s->ops.tick_start = ts_tick_start;
    s->ops.tick_wait = ts_tick_wait;
    s->ops.watchdog_start = ts_wd_start;
    s->ops.watchdog_kick = ts_wd_kick;
    s->ops.stop_output_set = ts_stop_set;
    s->ops.stop_output_read = ts_stop_read;
    return IG_OK;
}

ig_hal ig_tick_sync_hal(ig_tick_sync *s)
{
    ig_hal h;
    h.ops = &s->ops;
    h.ctx = s;
    return h;
}

/* ---- the socket -------------------------------------------------------- */

static uint64_t sk_now_us(void *ctx)
{
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static uint32_t sk_overflows(void *ctx)
{
    return ((ig_tick_sync_socket *)ctx)->overflows;
}

#define SK_BATCH 64u

static size_t sk_send(void *ctx, const ig_can_frame *f, size_t n)
{
    ig_tick_sync_socket *sk = ctx;
    struct canfd_frame cf[SK_BATCH];
    struct iovec iov[SK_BATCH];
    struct mmsghdr mh[SK_BATCH];
    if (n > SK_BATCH) {
        n = SK_BATCH;
    }
    memset(mh, 0, sizeof(mh[0]) * n);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        const bool fd = (f[i].flags & IG_CAN_FLAG_FD) != 0u;
        const bool eff = (f[i].flags & IG_CAN_FLAG_EFF) != 0u;
        if ((f[i].flags & IG_CAN_FLAG_ERR) != 0u || !ig_hal_can_len_valid(f[i].len, fd)) {
            continue; /* the HAL refuses these too */
        }
        memset(&cf[k], 0, sizeof cf[k]);
        cf[k].can_id = f[i].id | (eff ? CAN_EFF_FLAG : 0u) | ((f[i].flags & IG_CAN_FLAG_RTR) != 0u ? CAN_RTR_FLAG : 0u);
        cf[k].len = f[i].len;
        if (fd) {
            cf[k].flags = (uint8_t)(((f[i].flags & IG_CAN_FLAG_BRS) != 0u ? CANFD_BRS : 0u) |
                                    ((f[i].flags & IG_CAN_FLAG_ESI) != 0u ? CANFD_ESI : 0u));
        }
        memcpy(cf[k].data, f[i].data, f[i].len);
        iov[k].iov_base = &cf[k];
        iov[k].iov_len = fd ? CANFD_MTU : CAN_MTU;
        mh[k].msg_hdr.msg_iov = &iov[k];
        mh[k].msg_hdr.msg_iovlen = 1;
        k++;
    }
    size_t done = 0;
    for (int tries = 0; done < k && tries < 4; tries++) {
        sk->syscalls++;
        int r = sendmmsg(sk->fd, &mh[done], (unsigned)(k - done), MSG_DONTWAIT);
        if (r > 0) {
            done += (size_t)r;
        } else if (r < 0 && errno != EINTR) {
            break;
        }
    }
    return done;
}

static size_t sk_recv(void *ctx, ig_can_frame *f, size_t cap, uint32_t timeout_us)
{
    ig_tick_sync_socket *sk = ctx;
    if (cap > SK_BATCH) {
        cap = SK_BATCH;
    }
    if (timeout_us != sk->timeout_set_us) {
        struct timeval tv;
        tv.tv_sec = (time_t)(timeout_us / 1000000u);
        tv.tv_usec = (suseconds_t)(timeout_us % 1000000u);
        (void)setsockopt(sk->fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        sk->timeout_set_us = timeout_us;
    }
    struct canfd_frame cf[SK_BATCH];
    struct iovec iov[SK_BATCH];
    struct mmsghdr mh[SK_BATCH];
    uint64_t ctrl[SK_BATCH][(CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t)) + 7u) / 8u];
    memset(mh, 0, sizeof(mh[0]) * cap);
    for (size_t i = 0; i < cap; i++) {
        iov[i].iov_base = &cf[i];
        iov[i].iov_len = sizeof cf[i];
        mh[i].msg_hdr.msg_iov = &iov[i];
        mh[i].msg_hdr.msg_iovlen = 1;
        mh[i].msg_hdr.msg_control = ctrl[i];
        mh[i].msg_hdr.msg_controllen = sizeof ctrl[i];
    }
    sk->syscalls++;
    /* MSG_WAITFORONE: block (SO_RCVTIMEO bounds it) for the first frame,
     * then take what else is pending without blocking */
    int r = recvmmsg(sk->fd, mh, (unsigned)cap, MSG_WAITFORONE, NULL);
    if (r <= 0) {
        return 0;
    }
    size_t n = 0;
    for (int i = 0; i < r; i++) {
        const size_t len = mh[i].msg_len;
        if (len != CAN_MTU && len != CANFD_MTU) {
            continue;
        }
        ig_can_frame *o = &f[n];
        memset(o, 0, sizeof *o);
        for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh[i].msg_hdr); c != NULL; c = CMSG_NXTHDR(&mh[i].msg_hdr, c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
                struct timeval tv;
                memcpy(&tv, CMSG_DATA(c), sizeof tv);
                const int64_t rt = (int64_t)tv.tv_sec * 1000000 + (int64_t)tv.tv_usec;
                const int64_t mono = rt - sk->realtime_offset_us;
                o->rx_time_us = mono > 0 ? (uint64_t)mono : 0u;
            } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
                uint32_t d;
                memcpy(&d, CMSG_DATA(c), sizeof d);
                sk->overflows = d;
            }
        }
        if ((cf[i].can_id & CAN_ERR_FLAG) != 0u) {
            o->flags = IG_CAN_FLAG_ERR;
            o->id = cf[i].can_id & CAN_ERR_MASK;
            o->len = (uint8_t)IG_CAN_ERR_LEN;
            memcpy(o->data, cf[i].data, CAN_ERR_DLC);
            n++;
            continue;
        }
        const bool eff = (cf[i].can_id & CAN_EFF_FLAG) != 0u;
        o->id = cf[i].can_id & (eff ? CAN_EFF_MASK : CAN_SFF_MASK);
        o->flags = (uint8_t)((eff ? IG_CAN_FLAG_EFF : 0u) | ((cf[i].can_id & CAN_RTR_FLAG) != 0u ? IG_CAN_FLAG_RTR : 0u));
        uint8_t max = CAN_MAX_DLEN;
        if (len == CANFD_MTU) {
            o->flags |= IG_CAN_FLAG_FD;
            o->flags |= (uint8_t)(((cf[i].flags & CANFD_BRS) != 0u ? IG_CAN_FLAG_BRS : 0u) |
                                  ((cf[i].flags & CANFD_ESI) != 0u ? IG_CAN_FLAG_ESI : 0u));
            max = CANFD_MAX_DLEN;
        }
        o->len = cf[i].len > max ? max : cf[i].len;
        memcpy(o->data, cf[i].data, o->len);
        n++;
    }
    return n;
}

ig_tick_sync_io ig_tick_sync_socket_io(ig_tick_sync_socket *sk, int fd, int64_t realtime_offset_us)
{
    memset(sk, 0, sizeof *sk);
    sk->fd = fd;
    sk->realtime_offset_us = realtime_offset_us;
    /* the Linux HAL opens its socket non-blocking; this source blocks in
     * recvmmsg (bounded by SO_RCVTIMEO), the HAL's own calls keep
     * MSG_DONTWAIT and this source sends with MSG_DONTWAIT */
    const int fl = fcntl(fd, F_GETFL);
    if (fl >= 0) {
        (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    }
    ig_tick_sync_io io;
    io.recv = sk_recv;
    io.send = sk_send;
    io.now_us = sk_now_us;
    io.overflows = sk_overflows;
    io.ctx = sk;
    return io;
}
