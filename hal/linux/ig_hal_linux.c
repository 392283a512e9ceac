/* ig_hal_linux: SocketCAN + POSIX backend (host code). See the header. */
#include "hal/linux/ig_hal_linux.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/watchdog.h>
#include <net/if.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

static uint64_t mono_us(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

int64_t ig_hal_linux_realtime_offset_us(void)
{
    struct timespec m, r;
    (void)clock_gettime(CLOCK_MONOTONIC, &m);
    (void)clock_gettime(CLOCK_REALTIME, &r);
    const int64_t mu = (int64_t)m.tv_sec * 1000000 + (int64_t)m.tv_nsec / 1000;
    const int64_t ru = (int64_t)r.tv_sec * 1000000 + (int64_t)r.tv_nsec / 1000;
    return ru - mu;
}

static void set_err(char *err, size_t err_len, const char *fmt, const char *a, const char *b)
{
    if ((err != NULL) && (err_len > 0u)) {
        (void)snprintf(err, err_len, fmt, a, b);
    }
}

ig_status ig_hal_linux_open(ig_hal_linux *lx, const ig_hal_linux_config *cfg, char *err, size_t err_len)
{
    if ((lx == NULL) || (cfg == NULL) || (cfg->ifname == NULL)) {
        set_err(err, err_len, "%s%s", "internal: NULL argument", "");
        return IG_E_ARG;
    }
    memset(lx, 0, sizeof *lx);
    lx->fd = -1;
    lx->wd_fd = -1;
    lx->stop_fd = -1;
    if ((strlen(cfg->ifname) == 0u) || (strlen(cfg->ifname) >= IFNAMSIZ)) {
        set_err(err, err_len, "--can '%s': interface name must be 1..15 characters%s", cfg->ifname, "");
        return IG_E_ARG;
    }
    (void)snprintf(lx->ifname, sizeof lx->ifname, "%s", cfg->ifname);

    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) {
        set_err(err, err_len, "socket(AF_CAN): %s (this kernel has no SocketCAN)%s", strerror(errno), "");
        return IG_E_IO;
    }
    lx->fd = s;
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    (void)snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", cfg->ifname);
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
        set_err(err, err_len, "%s: no such CAN interface (%s)", cfg->ifname, strerror(errno));
        ig_hal_linux_close(lx, true);
        return IG_E_IO;
    }
    const int ifindex = ifr.ifr_ifindex;
    if ((ioctl(s, SIOCGIFFLAGS, &ifr) < 0) || ((ifr.ifr_flags & IFF_UP) == 0)) {
        set_err(err, err_len, "%s: interface is down%s", cfg->ifname, "");
        ig_hal_linux_close(lx, true);
        return IG_E_IO;
    }
    int mtu = 0;
    if (ioctl(s, SIOCGIFMTU, &ifr) == 0) {
        mtu = ifr.ifr_mtu;
    }
    if (cfg->want_fd && (mtu == (int)CANFD_MTU)) {
        const int on = 1;
        if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) == 0) {
            lx->fd_frames = true;
        }
    }
    const can_err_mask_t errmask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_BUSOFF |
                                   CAN_ERR_RESTARTED;
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errmask, sizeof errmask) != 0) {
        set_err(err, err_len, "%s: CAN_RAW_ERR_FILTER refused (%s)", cfg->ifname, strerror(errno));
        ig_hal_linux_close(lx, true);
        return IG_E_IO;
    }
    const int on = 1;
    if (setsockopt(s, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) {
        lx->warnings |= IG_LINUX_WARN_TIMESTAMP;
    }
    (void)setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    if (cfg->rcvbuf_bytes > 0) {
        if ((setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &cfg->rcvbuf_bytes, sizeof cfg->rcvbuf_bytes) != 0) &&
            (setsockopt(s, SOL_SOCKET, SO_RCVBUF, &cfg->rcvbuf_bytes, sizeof cfg->rcvbuf_bytes) != 0)) {
            lx->warnings |= IG_LINUX_WARN_RCVBUF;
        }
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) != 0) {
        set_err(err, err_len, "%s: bind failed (%s)", cfg->ifname, strerror(errno));
        ig_hal_linux_close(lx, true);
        return IG_E_IO;
    }
    const int fl = fcntl(s, F_GETFL, 0);
    if ((fl < 0) || (fcntl(s, F_SETFL, fl | O_NONBLOCK) != 0)) {
        set_err(err, err_len, "%s: cannot make the socket non-blocking (%s)", cfg->ifname, strerror(errno));
        ig_hal_linux_close(lx, true);
        return IG_E_IO;
    }
    lx->status.state = IG_HAL_BUS_ACTIVE;
    lx->status.fd_enabled = lx->fd_frames;

    lx->watchdog_path = cfg->watchdog_path;
    lx->stop_kind = cfg->stop_kind;
    lx->stop_can_id = cfg->stop_can_id;
    if (cfg->stop_kind == IG_LINUX_STOP_FILE) {
        if (cfg->stop_path == NULL) {
            set_err(err, err_len, "stop output: no path given%s%s", "", "");
            ig_hal_linux_close(lx, true);
            return IG_E_ARG;
        }
        lx->stop_fd = open(cfg->stop_path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (lx->stop_fd < 0) {
            set_err(err, err_len, "stop output %s: %s", cfg->stop_path, strerror(errno));
            ig_hal_linux_close(lx, true);
            return IG_E_IO;
        }
    } else if ((cfg->stop_kind == IG_LINUX_STOP_CAN) && (cfg->stop_can_id > CAN_SFF_MASK)) {
        set_err(err, err_len, "stop output: CAN id must be 11-bit%s%s", "", "");
        ig_hal_linux_close(lx, true);
        return IG_E_ARG;
    } else {
        /* NONE: nothing to open */
    }
    if (cfg->lock_memory && (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)) {
        lx->warnings |= IG_LINUX_WARN_MLOCK;
    }
    if (cfg->sched_fifo) {
        struct sched_param sp;
        memset(&sp, 0, sizeof sp);
        sp.sched_priority = cfg->fifo_priority;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
            lx->warnings |= IG_LINUX_WARN_SCHED;
        }
    }
    return IG_OK;
}

void ig_hal_linux_close(ig_hal_linux *lx, bool clean)
{
    if (lx == NULL) {
        return;
    }
    if (lx->wd_fd >= 0) {
        if (clean) {
            (void)!write(lx->wd_fd, "V", 1); /* magic close: disarm */
        }
        (void)close(lx->wd_fd);
        lx->wd_fd = -1;
    }
    if (lx->stop_fd >= 0) {
        (void)close(lx->stop_fd);
        lx->stop_fd = -1;
    }
    if (lx->fd >= 0) {
        (void)close(lx->fd);
        lx->fd = -1;
    }
}

uint32_t ig_hal_linux_warnings(const ig_hal_linux *lx)
{
    return (lx == NULL) ? 0u : lx->warnings;
}

/* ---- ops -------------------------------------------------------------- */

static ig_status lx_can_send(void *ctx, const ig_can_frame *f)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (f == NULL) || (lx->fd < 0)) {
        return IG_E_ARG;
    }
    const bool fd = (f->flags & IG_CAN_FLAG_FD) != 0u;
    const bool eff = (f->flags & IG_CAN_FLAG_EFF) != 0u;
    if (((f->flags & IG_CAN_FLAG_ERR) != 0u) || (fd && !lx->fd_frames) || !ig_hal_can_len_valid(f->len, fd) ||
        (f->id > (eff ? IG_CAN_EFF_MASK : IG_CAN_SFF_MASK)) || (fd && ((f->flags & IG_CAN_FLAG_RTR) != 0u))) {
        return IG_E_ARG;
    }
    struct canfd_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id | (eff ? CAN_EFF_FLAG : 0u) | (((f->flags & IG_CAN_FLAG_RTR) != 0u) ? CAN_RTR_FLAG : 0u);
    cf.len = f->len;
    if (fd) {
        cf.flags = (uint8_t)((((f->flags & IG_CAN_FLAG_BRS) != 0u) ? CANFD_BRS : 0u) |
                             (((f->flags & IG_CAN_FLAG_ESI) != 0u) ? CANFD_ESI : 0u));
    }
    memcpy(cf.data, f->data, f->len);
    const size_t n = fd ? CANFD_MTU : CAN_MTU;
    const ssize_t w = write(lx->fd, &cf, n);
    if (w == (ssize_t)n) {
        if (lx->status.state == IG_HAL_BUS_STOPPED) {
            lx->status.state = IG_HAL_BUS_ACTIVE; /* the interface is up again */
        }
        return IG_OK;
    }
    if ((w < 0) && ((errno == ENOBUFS) || (errno == EAGAIN))) {
        lx->status.tx_full++;
        return IG_E_FULL;
    }
    if ((w < 0) && ((errno == ENETDOWN) || (errno == ENODEV) || (errno == ENXIO))) {
        lx->status.state = IG_HAL_BUS_STOPPED;
    }
    return IG_E_IO;
}

static ig_status lx_can_receive(void *ctx, ig_can_frame *f)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (f == NULL) || (lx->fd < 0)) {
        return IG_E_ARG;
    }
    struct canfd_frame cf;
    struct iovec iov = {.iov_base = &cf, .iov_len = sizeof cf};
    union {
        char buf[CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } ctrl;
    struct msghdr msg;
    memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl.buf;
    msg.msg_controllen = sizeof ctrl.buf;
    const ssize_t r = recvmsg(lx->fd, &msg, MSG_DONTWAIT);
    if (r < 0) {
        if ((errno == EAGAIN) || (errno == EWOULDBLOCK) || (errno == EINTR)) {
            return IG_E_EMPTY;
        }
        if ((errno == ENETDOWN) || (errno == ENODEV)) {
            lx->status.state = IG_HAL_BUS_STOPPED;
        }
        return IG_E_IO;
    }
    const uint64_t now = mono_us();
    uint64_t t = now;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c != NULL; c = CMSG_NXTHDR(&msg, c)) {
        if ((c->cmsg_level == SOL_SOCKET) && (c->cmsg_type == SO_TIMESTAMP)) {
            struct timeval tv;
            memcpy(&tv, CMSG_DATA(c), sizeof tv);
            /* kernel time is CLOCK_REALTIME: map onto the monotonic clock */
            const int64_t rt = (int64_t)tv.tv_sec * 1000000 + (int64_t)tv.tv_usec;
            const int64_t mono = rt - ig_hal_linux_realtime_offset_us();
            if ((mono > 0) && ((uint64_t)mono <= now)) {
                t = (uint64_t)mono;
            }
        } else if ((c->cmsg_level == SOL_SOCKET) && (c->cmsg_type == SO_RXQ_OVFL)) {
            uint32_t drops;
            memcpy(&drops, CMSG_DATA(c), sizeof drops);
            lx->kernel_drops = drops;
            lx->status.rx_overflows = drops;
        } else {
            /* other control messages: ignored */
        }
    }
    if ((r != (ssize_t)CAN_MTU) && (r != (ssize_t)CANFD_MTU)) {
        return IG_E_IO; /* not a CAN frame: never happens on a raw CAN socket */
    }
    memset(f, 0, sizeof *f);
    f->rx_time_us = t;
    if ((cf.can_id & CAN_ERR_FLAG) != 0u) {
        f->flags = IG_CAN_FLAG_ERR;
        f->id = cf.can_id & CAN_ERR_MASK;
        f->len = (uint8_t)IG_CAN_ERR_LEN;
        memcpy(f->data, cf.data, CAN_ERR_DLC);
        lx->status.error_frames++;
        const ig_hal_bus_state before = lx->status.state;
        lx->status.state = ig_hal_bus_state_from_error_frame(f, before);
        if ((lx->status.state == IG_HAL_BUS_OFF) && (before != IG_HAL_BUS_OFF)) {
            lx->status.bus_off_events++;
        }
        if ((f->id & IG_CAN_ERR_CNT) != 0u) {
            lx->status.tx_error_count = f->data[6];
            lx->status.rx_error_count = f->data[7];
        }
        return IG_OK;
    }
    const bool eff = (cf.can_id & CAN_EFF_FLAG) != 0u;
    f->id = cf.can_id & (eff ? CAN_EFF_MASK : CAN_SFF_MASK);
    f->flags = (uint8_t)((eff ? IG_CAN_FLAG_EFF : 0u) | (((cf.can_id & CAN_RTR_FLAG) != 0u) ? IG_CAN_FLAG_RTR : 0u));
    if (r == (ssize_t)CANFD_MTU) {
        f->flags |= IG_CAN_FLAG_FD;
        f->flags |= (uint8_t)((((cf.flags & CANFD_BRS) != 0u) ? IG_CAN_FLAG_BRS : 0u) |
                              (((cf.flags & CANFD_ESI) != 0u) ? IG_CAN_FLAG_ESI : 0u));
    }
    const uint8_t max_len = (uint8_t)((r == (ssize_t)CANFD_MTU) ? CANFD_MAX_DLEN : CAN_MAX_DLEN);
    f->len = (cf.len > max_len) ? max_len : cf.len;
    memcpy(f->data, cf.data, f->len);
    return IG_OK;
}

static ig_status lx_can_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (lx->fd < 0) || (n > IG_HAL_MAX_FILTERS) || ((filters == NULL) && (n > 0u))) {
        return IG_E_ARG;
    }
    struct can_filter kf[IG_HAL_MAX_FILTERS];
    for (uint8_t i = 0u; i < n; i++) {
        const bool eff = filters[i].eff;
        const uint32_t m = eff ? CAN_EFF_MASK : CAN_SFF_MASK;
        kf[i].can_id = (filters[i].id & m) | (eff ? CAN_EFF_FLAG : 0u);
        /* EFF and RTR bits in the mask: SFF/EFF must match, RTR never passes */
        kf[i].can_mask = (filters[i].mask & m) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    const int rc = setsockopt(lx->fd, SOL_CAN_RAW, CAN_RAW_FILTER, (n > 0u) ? kf : NULL,
                              (socklen_t)(n * sizeof(struct can_filter)));
    return (rc == 0) ? IG_OK : IG_E_IO;
}

static ig_status lx_can_get_status(void *ctx, ig_hal_can_status *st)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (st == NULL)) {
        return IG_E_ARG;
    }
    *st = lx->status;
    return IG_OK;
}

static uint64_t lx_now_us(void *ctx)
{
    (void)ctx;
    return mono_us();
}

static ig_status lx_tick_start(void *ctx, uint32_t period_us)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (period_us == 0u)) {
        return IG_E_ARG;
    }
    lx->period_us = period_us;
    lx->next_deadline_us = mono_us() + period_us;
    lx->overruns_total = 0u;
    lx->tick_started = true;
    return IG_OK;
}

static ig_status lx_tick_wait(void *ctx, ig_hal_tick *tick)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (tick == NULL) || !lx->tick_started) {
        return IG_E_ARG;
    }
    const uint64_t deadline = lx->next_deadline_us;
    uint64_t now = mono_us();
    uint32_t missed = 0u;
    if (now > deadline) {
        const uint64_t k = 1u + (now - deadline) / lx->period_us;
        missed = (k > UINT32_MAX) ? UINT32_MAX : (uint32_t)k;
        lx->next_deadline_us = deadline + k * lx->period_us;
    } else {
        struct timespec ts;
        ts.tv_sec = (time_t)(deadline / 1000000u);
        ts.tv_nsec = (long)((deadline % 1000000u) * 1000u);
        /* EINTR (a signal): sleep again to the same absolute deadline; the
         * signal's flag is looked at by the next cycle */
        for (int i = 0; i < 1000; i++) {
            const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
            if (rc != EINTR) {
                break;
            }
        }
        lx->next_deadline_us = deadline + lx->period_us;
        now = mono_us();
    }
    lx->overruns_total += missed;
    tick->deadline_us = deadline;
    tick->woke_us = now;
    tick->missed = missed;
    tick->overruns_total = lx->overruns_total;
    return IG_OK;
}

static ig_status lx_watchdog_start(void *ctx, uint32_t timeout_ms)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (timeout_ms == 0u)) {
        return IG_E_ARG;
    }
    if (lx->watchdog_path == NULL) {
        return IG_E_UNSUPPORTED;
    }
    lx->wd_fd = open(lx->watchdog_path, O_WRONLY | O_CLOEXEC);
    if (lx->wd_fd < 0) {
        return IG_E_IO;
    }
    int secs = (int)((timeout_ms + 999u) / 1000u); /* the driver counts whole seconds */
    (void)ioctl(lx->wd_fd, WDIOC_SETTIMEOUT, &secs);
    return IG_OK;
}

static ig_status lx_watchdog_kick(void *ctx)
{
    ig_hal_linux *lx = ctx;
    if (lx == NULL) {
        return IG_E_ARG;
    }
    if (lx->wd_fd < 0) {
        return IG_E_UNSUPPORTED;
    }
    int dummy = 0;
    return (ioctl(lx->wd_fd, WDIOC_KEEPALIVE, &dummy) == 0) ? IG_OK : IG_E_IO;
}

static ig_status lx_stop_output_set(void *ctx, bool asserted)
{
    ig_hal_linux *lx = ctx;
    if (lx == NULL) {
        return IG_E_ARG;
    }
    ig_status st = IG_OK;
    if (lx->stop_kind == IG_LINUX_STOP_FILE) {
        if (!lx->stop_known || (lx->stop_asserted != asserted)) {
            const char *v = asserted ? "1\n" : "0\n";
            if (pwrite(lx->stop_fd, v, 2, 0) != 2) {
                st = IG_E_IO;
            }
        }
    } else if (lx->stop_kind == IG_LINUX_STOP_CAN) {
        ig_can_frame f;
        memset(&f, 0, sizeof f);
        f.id = lx->stop_can_id;
        f.len = 1u;
        f.data[0] = asserted ? 1u : 0u;
        st = lx_can_send(lx, &f);
    } else {
        /* NONE: the status frame carries the request */
    }
    if (st == IG_OK) {
        lx->stop_known = true;
        lx->stop_asserted = asserted;
    }
    return st;
}

static ig_status lx_stop_output_read(void *ctx, bool *asserted)
{
    ig_hal_linux *lx = ctx;
    if ((lx == NULL) || (asserted == NULL)) {
        return IG_E_ARG;
    }
    if (lx->stop_kind != IG_LINUX_STOP_FILE) {
        return IG_E_UNSUPPORTED;
    }
    char c = 0;
    if (pread(lx->stop_fd, &c, 1, 0) != 1) {
        return IG_E_IO;
    }
    *asserted = (c != '0'); /* anything but a clear "0" reads as asserted */
    return IG_OK;
}

static const ig_hal_ops lx_ops = {
    .can_send = lx_can_send,
    .can_receive = lx_can_receive,
    .can_set_filters = lx_can_set_filters,
    .can_get_status = lx_can_get_status,
    .now_us = lx_now_us,
    .tick_start = lx_tick_start,
    .tick_wait = lx_tick_wait,
    .watchdog_start = lx_watchdog_start,
    .watchdog_kick = lx_watchdog_kick,
    .stop_output_set = lx_stop_output_set,
    .stop_output_read = lx_stop_output_read,
};

ig_hal ig_hal_linux_hal(ig_hal_linux *lx)
{
    ig_hal h;
    h.ops = &lx_ops;
    h.ctx = lx;
    return h;
}
