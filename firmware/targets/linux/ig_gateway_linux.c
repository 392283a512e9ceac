/* ig_gateway_linux: see the header. */
#define _GNU_SOURCE 1 /* ppoll */
#include "firmware/targets/linux/ig_gateway_linux.h"

#include <poll.h>
#include <string.h>
#include <time.h>

ig_status ig_gateway_linux_open(ig_gateway_linux *g, const char *ifname, bool want_fd, int rcvbuf_bytes, char *err,
                                size_t errlen)
{
    memset(g, 0, sizeof *g);
    ig_hal_linux_config lc;
    memset(&lc, 0, sizeof lc);
    lc.ifname = ifname;
    lc.want_fd = want_fd;
    lc.rcvbuf_bytes = rcvbuf_bytes;
    lc.stop_kind = IG_LINUX_STOP_NONE; /* the stop output is the controller side's */
    const ig_status st = ig_hal_linux_open(&g->drv_lx, &lc, err, errlen);
    if (st == IG_OK) {
        g->drv = ig_hal_linux_hal(&g->drv_lx);
    }
    return st;
}

static size_t gw_recv(void *ctx, ig_can_frame *f, size_t cap, uint32_t timeout_us)
{
    ig_gateway_linux *g = ctx;
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const uint64_t start = (uint64_t)t0.tv_sec * 1000000u + (uint64_t)t0.tv_nsec / 1000u;
    /* bounded: every pass either returns or lets time pass in ppoll */
    for (uint32_t pass = 0u; pass < 1000000u; pass++) {
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        const uint64_t el = (uint64_t)now.tv_sec * 1000000u + (uint64_t)now.tv_nsec / 1000u - start;
        if (el >= timeout_us) {
            return 0u;
        }
        const uint64_t left = timeout_us - el;
        struct timespec to = {(time_t)(left / 1000000u), (long)((left % 1000000u) * 1000u)};
        struct pollfd p[2] = {{g->ctl_fd, POLLIN, 0}, {g->drv_lx.fd, POLLIN, 0}};
        g->polls++;
        const int r = ppoll(p, 2, &to, NULL);
        if (r <= 0) {
            continue; /* timeout (checked above) or EINTR */
        }
        if ((p[1].revents & POLLIN) != 0) {
            ig_gateway_pump_drives(&g->gw);
        }
        if ((p[0].revents & POLLIN) != 0) {
            /* readable: the socket's own recv returns at once */
            return g->sock_io.recv(g->sock_io.ctx, f, cap, 1000u);
        }
    }
    return 0u;
}

static size_t gw_send(void *ctx, const ig_can_frame *f, size_t n)
{
    ig_gateway_linux *g = ctx;
    return g->sock_io.send(g->sock_io.ctx, f, n);
}

static uint64_t gw_now(void *ctx)
{
    ig_gateway_linux *g = ctx;
    return g->sock_io.now_us(g->sock_io.ctx);
}

static uint32_t gw_overflows(void *ctx)
{
    ig_gateway_linux *g = ctx;
    return (g->sock_io.overflows != NULL) ? g->sock_io.overflows(g->sock_io.ctx) : 0u;
}

ig_tick_sync_io ig_gateway_linux_io(ig_gateway_linux *g, int ctl_fd, const ig_tick_sync_io *sock_io)
{
    g->ctl_fd = ctl_fd;
    g->sock_io = *sock_io;
    ig_tick_sync_io io;
    io.recv = gw_recv;
    io.send = gw_send;
    io.now_us = gw_now;
    io.overflows = gw_overflows;
    io.ctx = g;
    return io;
}

ig_hal ig_gateway_linux_bind(ig_gateway_linux *g, const ig_hal *ctl_app, const ig_hal *ctl_tx,
                             const ig_cia402_config *cia)
{
    (void)ig_gateway_init(&g->gw, ctl_app, ctl_tx, &g->drv, cia);
    return ig_gateway_hal(&g->gw);
}

void ig_gateway_linux_close(ig_gateway_linux *g)
{
    ig_hal_linux_close(&g->drv_lx, false);
}
