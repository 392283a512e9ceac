/* ig_gateway_linux: the CiA 402 gateway (firmware/app/ig_gateway.h) on two
 * SocketCAN interfaces (`impactguard --profile cia402 --can-controller IF1
 * --can-drives IF2`). Host code, Linux.
 *
 * The controller segment is the monitor's usual interface: its socket is
 * the bus-synchronous tick source (one cycle per controller SYNC,
 * ig_tick_sync.h) and carries the stop output; the drive segment is a
 * second Linux HAL without stop output or watchdog. While the tick source
 * waits for the SYNC, the socket io polls both sockets (ppoll) and pumps the
 * drive segment (ig_gateway_pump_drives), so the drives' TPDOs and
 * heartbeats reach the controller as they arrive, not one cycle later. */
#ifndef IG_GATEWAY_LINUX_H
#define IG_GATEWAY_LINUX_H

#include <stddef.h>

#include "firmware/app/ig_gateway.h"
#include "firmware/targets/linux/ig_tick_sync.h"
#include "hal/linux/ig_hal_linux.h"

typedef struct {
    ig_hal_linux drv_lx;
    ig_hal drv;
    ig_gateway gw;
    ig_tick_sync_io sock_io; /* the controller socket's own io */
    int ctl_fd;
    uint64_t polls;
} ig_gateway_linux;

/* Opens the drive segment (ifname, FD as want_fd). err gets one line. */
ig_status ig_gateway_linux_open(ig_gateway_linux *g, const char *ifname, bool want_fd, int rcvbuf_bytes, char *err,
                                size_t errlen);
/* The io for ig_tick_sync_init on the controller socket ctl_fd: sock_io's
 * operations, with recv waiting on both sockets. */
ig_tick_sync_io ig_gateway_linux_io(ig_gateway_linux *g, int ctl_fd, const ig_tick_sync_io *sock_io);
/* After ig_tick_sync_init: ctl_app is the tick-sync HAL, ctl_tx the raw
 * controller HAL (immediate sends). Returns the HAL the app uses. */
ig_hal ig_gateway_linux_bind(ig_gateway_linux *g, const ig_hal *ctl_app, const ig_hal *ctl_tx,
                             const ig_cia402_config *cia);
void ig_gateway_linux_close(ig_gateway_linux *g);

#endif
