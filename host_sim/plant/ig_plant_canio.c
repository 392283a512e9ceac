/* ig_plant_canio: see the header. */
#define _GNU_SOURCE 1 /* sendmmsg, recvmmsg */
#include "host_sim/plant/ig_plant_canio.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

ig_status ig_plant_canio_open(ig_plant_canio *io, const char *ifname, bool want_fd, char *err, size_t err_len)
{
    memset(io, 0, sizeof *io);
    io->fd = -1;
    if (ifname == NULL || strlen(ifname) >= IFNAMSIZ) {
        snprintf(err, err_len, "interface name missing or too long");
        return IG_E_ARG;
    }
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) {
        snprintf(err, err_len, "socket(AF_CAN): %s", strerror(errno));
        return IG_E_IO;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
    if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(err, err_len, "%s: no such CAN interface", ifname);
        close(s);
        return IG_E_IO;
    }
    int ifindex = ifr.ifr_ifindex;
    if (want_fd && ioctl(s, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == (int)CANFD_MTU) {
        int on = 1;
        io->fd_frames = setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) == 0;
    }
    int on = 1;
    (void)setsockopt(s, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
    int rcv = 1 << 20;
    (void)setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rcv, sizeof rcv);
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(err, err_len, "%s: bind: %s", ifname, strerror(errno));
        close(s);
        return IG_E_IO;
    }
    io->fd = s;
    return IG_OK;
}

void ig_plant_canio_close(ig_plant_canio *io)
{
    if (io->fd >= 0) {
        close(io->fd);
    }
    io->fd = -1;
}

static size_t to_kernel(const ig_plant_canio *io, const ig_can_frame *f, struct canfd_frame *cf)
{
    memset(cf, 0, sizeof *cf);
    if ((f->flags & IG_CAN_FLAG_ERR) != 0u) {
        cf->can_id = (f->id & CAN_ERR_MASK) | CAN_ERR_FLAG;
        cf->len = CAN_ERR_DLC;
        memcpy(cf->data, f->data, CAN_ERR_DLC);
        return CAN_MTU;
    }
    bool eff = (f->flags & IG_CAN_FLAG_EFF) != 0u;
    cf->can_id = f->id | (eff ? CAN_EFF_FLAG : 0u);
    bool fd = (f->flags & IG_CAN_FLAG_FD) != 0u && io->fd_frames;
    uint8_t max = fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
    cf->len = f->len > max ? max : f->len;
    if (fd) {
        cf->flags = (uint8_t)(((f->flags & IG_CAN_FLAG_BRS) != 0u ? CANFD_BRS : 0u));
    }
    memcpy(cf->data, f->data, cf->len);
    return fd ? CANFD_MTU : CAN_MTU;
}

size_t ig_plant_canio_send(ig_plant_canio *io, const ig_can_frame *f, size_t n)
{
    struct canfd_frame cf[IG_PLANT_CANIO_BATCH];
    struct iovec iov[IG_PLANT_CANIO_BATCH];
    struct mmsghdr mh[IG_PLANT_CANIO_BATCH];
    size_t sent_total = 0;
    while (sent_total < n) {
        size_t k = n - sent_total;
        if (k > IG_PLANT_CANIO_BATCH) {
            k = IG_PLANT_CANIO_BATCH;
        }
        memset(mh, 0, sizeof(mh[0]) * k);
        for (size_t i = 0; i < k; i++) {
            iov[i].iov_base = &cf[i];
            iov[i].iov_len = to_kernel(io, &f[sent_total + i], &cf[i]);
            mh[i].msg_hdr.msg_iov = &iov[i];
            mh[i].msg_hdr.msg_iovlen = 1;
        }
        io->syscalls++;
        int r = sendmmsg(io->fd, mh, (unsigned)k, 0);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            /* queue full or interface down: the rest of this cycle is lost */
            io->tx_failed += (uint64_t)(n - sent_total);
            break;
        }
        sent_total += (size_t)r;
        if ((size_t)r < k) {
            io->tx_failed += (uint64_t)(n - sent_total);
            break;
        }
    }
    io->tx_frames += sent_total;
    return sent_total;
}

size_t ig_plant_canio_receive(ig_plant_canio *io, ig_can_frame *f, size_t cap, uint32_t timeout_us)
{
    if (cap > IG_PLANT_CANIO_BATCH) {
        cap = IG_PLANT_CANIO_BATCH;
    }
    if (cap == 0u) {
        return 0;
    }
    if (timeout_us != 0u && timeout_us != io->timeout_us_set) {
        struct timeval tv = {.tv_sec = (time_t)(timeout_us / 1000000u), .tv_usec = (suseconds_t)(timeout_us % 1000000u)};
        (void)setsockopt(io->fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        io->timeout_us_set = timeout_us;
    }
    struct canfd_frame cf[IG_PLANT_CANIO_BATCH];
    struct iovec iov[IG_PLANT_CANIO_BATCH];
    struct mmsghdr mh[IG_PLANT_CANIO_BATCH];
    /* control buffers, 8-byte aligned as cmsghdr needs */
    uint64_t ctrl[IG_PLANT_CANIO_BATCH][(CMSG_SPACE(sizeof(struct timeval)) + 7u) / 8u];
    memset(mh, 0, sizeof(mh[0]) * cap);
    for (size_t i = 0; i < cap; i++) {
        iov[i].iov_base = &cf[i];
        iov[i].iov_len = sizeof cf[i];
        mh[i].msg_hdr.msg_iov = &iov[i];
        mh[i].msg_hdr.msg_iovlen = 1;
        mh[i].msg_hdr.msg_control = ctrl[i];
        mh[i].msg_hdr.msg_controllen = sizeof ctrl[i];
    }
    int r;
    do {
        io->syscalls++;
        r = recvmmsg(io->fd, mh, (unsigned)cap, timeout_us != 0u ? MSG_WAITFORONE : MSG_DONTWAIT, NULL);
    } while (r < 0 && errno == EINTR && timeout_us == 0u);
    if (r <= 0) {
        return 0;
    }
    size_t n = 0;
    for (int i = 0; i < r; i++) {
        size_t len = mh[i].msg_len;
        if (len != CAN_MTU && len != CANFD_MTU) {
            continue;
        }
        ig_can_frame *o = &f[n];
        memset(o, 0, sizeof *o);
        for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh[i].msg_hdr); c != NULL; c = CMSG_NXTHDR(&mh[i].msg_hdr, c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
                struct timeval tv;
                memcpy(&tv, CMSG_DATA(c), sizeof tv);
                o->rx_time_us = (uint64_t)tv.tv_sec * 1000000u + (uint64_t)tv.tv_usec;
            }
        }
        if ((cf[i].can_id & CAN_ERR_FLAG) != 0u) {
            o->flags = IG_CAN_FLAG_ERR;
            o->id = cf[i].can_id & CAN_ERR_MASK;
            o->len = CAN_ERR_DLC;
            memcpy(o->data, cf[i].data, CAN_ERR_DLC);
            n++;
            continue;
        }
        bool eff = (cf[i].can_id & CAN_EFF_FLAG) != 0u;
        o->id = cf[i].can_id & (eff ? CAN_EFF_MASK : CAN_SFF_MASK);
        o->flags = (uint8_t)((eff ? IG_CAN_FLAG_EFF : 0u) | ((cf[i].can_id & CAN_RTR_FLAG) != 0u ? IG_CAN_FLAG_RTR : 0u));
        uint8_t max = CAN_MAX_DLEN;
        if (len == CANFD_MTU) {
            o->flags |= IG_CAN_FLAG_FD;
            if ((cf[i].flags & CANFD_BRS) != 0u) {
                o->flags |= IG_CAN_FLAG_BRS;
            }
            max = CANFD_MAX_DLEN;
        }
        o->len = cf[i].len > max ? max : cf[i].len;
        memcpy(o->data, cf[i].data, o->len);
        n++;
    }
    io->rx_frames += n;
    return n;
}
