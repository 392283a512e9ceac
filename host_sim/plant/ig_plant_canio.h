/* ig_plant_canio: the plant's own SocketCAN raw socket, batched (host, Linux).
 *
 * Why not the Linux HAL: the plant is a test tool that must cost as few
 * system calls per cycle as possible (inside user-mode Linux one system call
 * costs 100-350 us, docs/simulator.md), so it sends a whole cycle with one
 * sendmmsg(2) and takes everything pending with one recvmmsg(2), and it can
 * send error frames (the bus_off fault) which the HAL refuses.
 *
 *  - CAN_RAW_FD_FRAMES when fd is asked for and the interface MTU allows;
 *  - CAN_RAW_ERR_FILTER off (the plant reads no error frames);
 *  - SO_TIMESTAMP: rx_time_us of a received frame is the kernel's receive
 *    time (CLOCK_REALTIME, us), 0 when the kernel gave none;
 *  - a blocking receive is bounded by SO_RCVTIMEO (set only when the bound
 *    changes, so a steady bound costs no extra call). */
#ifndef IG_PLANT_CANIO_H
#define IG_PLANT_CANIO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/ig_can_frame.h"
#include "models/core/ig_status.h"

#define IG_PLANT_CANIO_BATCH 64u

typedef struct {
    int fd;
    bool fd_frames;     /* FD frames can be sent/received */
    uint32_t timeout_us_set; /* SO_RCVTIMEO currently installed (0 = none) */
    uint64_t syscalls;  /* send/receive calls made (for the figures) */
    uint64_t tx_frames, rx_frames, tx_failed;
} ig_plant_canio;

/* Opens a raw socket on ifname. IG_E_IO with a one-line reason in err
 * (e.g. "vcan0: no such CAN interface") when it cannot. */
ig_status ig_plant_canio_open(ig_plant_canio *io, const char *ifname, bool want_fd, char *err, size_t err_len);
void ig_plant_canio_close(ig_plant_canio *io);

/* Sends f[0..n) in order with one sendmmsg (frames flagged IG_CAN_FLAG_ERR
 * are sent as SocketCAN error frames). Returns how many were sent; the rest
 * are counted in tx_failed. */
size_t ig_plant_canio_send(ig_plant_canio *io, const ig_can_frame *f, size_t n);

/* Receives up to cap frames. timeout_us == 0: only what is pending (never
 * blocks); otherwise blocks until at least one frame arrived or timeout_us
 * passed, then takes whatever else is pending. Returns the count (0 on
 * timeout or nothing pending). Frames that are not CAN/CAN FD frames are
 * skipped. */
size_t ig_plant_canio_receive(ig_plant_canio *io, ig_can_frame *f, size_t cap, uint32_t timeout_us);

#endif
