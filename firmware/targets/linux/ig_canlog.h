/* ig_canlog: every frame in and out in candump's log format (host code).
 *
 * Line format (can-utils candump -l, read back by canplayer, cantools and
 * the audit):  (SECONDS.MICROSECONDS) IFACE FRAME
 *  - the timestamp has 10 integer digits (zero-padded, as candump's
 *    "%010llu.%06llu") and exactly 6 decimals (canplayer refuses any other
 *    count);
 *  - FRAME is can-utils' text notation: SFF ids as 3 hex digits, EFF as 8,
 *    uppercase data bytes without separators: 123#11223344; remote frames
 *    123#R; CAN FD frames 123##<flags><data> with one hex flags digit
 *    (BRS = 1, ESI = 2); error frames with the CAN_ERR_FLAG id
 *    2000xxxx#<8 bytes>.
 * Times are wall-clock (CLOCK_REALTIME) microseconds: received frames
 * carry their kernel timestamp (SO_TIMESTAMP), sent frames the time the
 * send returned, both on the monotonic HAL clock (CLOCK_MONOTONIC) and
 * mapped to wall-clock with one offset taken at start-up. Lines are written
 * in the order the monitor handled the frames; a frame whose time is
 * earlier than the previous line's (a frame received before the previous
 * cycle's send but read after it) is written with the previous line's
 * time, so the timestamps never decrease (clamped_lines counts these).
 * Every frame the monitor receives is logged, the SYNC included.
 *
 * ig_canlog_wrap() makes a HAL that forwards every op to an inner HAL and
 * logs each frame received (data and error frames) and each frame sent
 * successfully. */
#ifndef IG_CANLOG_H
#define IG_CANLOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hal/ig_hal.h"

#define IG_CANLOG_LINE_MAX 200u /* longest line: 64-byte FD frame + iface */

/* Formats one line (with '\n') into buf; returns its length, or 0 if buf
 * is too small or the frame is invalid (len beyond its kind). */
size_t ig_canlog_format(char *buf, size_t buf_len, uint64_t realtime_us, const char *iface, const ig_can_frame *f);

typedef struct {
    ig_hal inner;
    FILE *fp;
    char iface[32];
    int64_t realtime_offset_us; /* realtime = monotonic + offset */
    uint64_t lines;
    uint64_t write_errors;
    uint64_t last_mono_us;  /* time of the last line (monotonic) */
    uint64_t clamped_lines; /* lines written with the previous line's time */
    ig_hal_ops ops;
} ig_canlog;

/* Sets up log to write to fp (not closed by the logger) and returns the
 * wrapping HAL. */
ig_hal ig_canlog_wrap(ig_canlog *log, const ig_hal *inner, FILE *fp, const char *iface, int64_t realtime_offset_us);

#endif
