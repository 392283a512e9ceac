/* ig_can_frame: one CAN or CAN FD frame as the HAL moves it and the
 * protocol layer encodes/decodes it. Freestanding; knows nothing of robots.
 * len is the payload length in bytes (0..8 classic, 0..64 FD, one of the
 * FD lengths 0..8, 12, 16, 20, 24, 32, 48, 64), never the raw DLC. */
#ifndef IG_CAN_FRAME_H
#define IG_CAN_FRAME_H

#include <stdint.h>

#define IG_CAN_MAX_DATA 64u
#define IG_CAN_SFF_MASK 0x7FFu
#define IG_CAN_EFF_MASK 0x1FFFFFFFu

/* flags */
#define IG_CAN_FLAG_EFF 0x01u /* 29-bit identifier */
#define IG_CAN_FLAG_RTR 0x02u /* remote request (classic only) */
#define IG_CAN_FLAG_FD 0x04u  /* CAN FD frame */
#define IG_CAN_FLAG_BRS 0x08u /* FD bit-rate switch */
#define IG_CAN_FLAG_ESI 0x10u /* FD error state indicator */
#define IG_CAN_FLAG_ERR 0x20u /* error frame (id carries the error class) */

typedef struct {
    uint32_t id;      /* 11- or 29-bit identifier, without flag bits */
    uint8_t len;      /* payload bytes */
    uint8_t flags;    /* IG_CAN_FLAG_* */
    uint16_t reserved;
    uint64_t rx_time_us; /* receive timestamp (monotonic us), 0 if unknown */
    uint8_t data[IG_CAN_MAX_DATA];
} ig_can_frame;

#endif
