/* ig_audit_candump: reader of candump log files (host).
 *
 * The format (can-utils candump -l, as written by `impactguard --log`,
 * firmware/targets/linux/ig_canlog.h, and read by canplayer):
 *     (SECONDS.FRACTION) IFACE FRAME [R|T]
 *  - SECONDS: 1..12 decimal digits; FRACTION: exactly 6 (microseconds) or
 *    exactly 9 (nanoseconds, truncated to microseconds) decimal digits;
 *  - IFACE: 1..15 characters, no blanks (Linux IFNAMSIZ - 1);
 *  - FRAME, can-utils' text notation:
 *      classic  ID#DATA     ID = 3 hex digits (11-bit, <= 7FF) or 8 hex
 *                           digits (29-bit, EFF); DATA 0..8 bytes as hex
 *                           pairs, optionally separated by '.';
 *      remote   ID#R[DLC]   optional length digit 0..8;
 *      CAN FD   ID##F DATA  F one hex flags digit (bit 0 BRS, bit 1 ESI,
 *                           bit 2 FDF: ignored), DATA 0..64 bytes, a valid
 *                           FD length (0..8, 12, 16, 20, 24, 32, 48, 64);
 *      error    8-digit ID with CAN_ERR_FLAG (0x20000000) set, 8 data bytes.
 *  - an optional direction token "R" or "T" after the frame (newer
 *    candump), ignored; trailing blanks and a CR are allowed.
 * Lines that do not start with '(' are skipped, as canplayer skips them
 * (comments, blank lines), except candump's plain screen output
 * ("  vcan0  110   [8]  5A 03 ...", also with -t timestamps): that is an
 * error saying to record with `candump -L`, so such a file is not taken
 * for one without frames. Anything else that does not match is an error
 * naming the line and what was wrong: the audit never guesses. */
#ifndef IG_AUDIT_CANDUMP_H
#define IG_AUDIT_CANDUMP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hal/ig_can_frame.h"
#include "models/core/ig_status.h"

#define IG_AUDIT_CANDUMP_LINE_MAX 512u /* longer lines are refused */
#define IG_AUDIT_CANDUMP_IFACE_MAX 16u /* incl. the terminating NUL */

typedef struct {
    uint64_t time_us;                      /* timestamp, microseconds */
    char iface[IG_AUDIT_CANDUMP_IFACE_MAX];
    ig_can_frame frame;                    /* rx_time_us = time_us */
} ig_audit_candump_record;

/* Parses one line (len bytes, need not be NUL-terminated; a trailing '\n'
 * is allowed). Returns IG_OK with *rec filled, IG_E_EMPTY for a line that
 * is skipped (does not start with '('), IG_E_FORMAT with a short reason
 * (no file or line; at most err_len bytes, NUL-terminated) otherwise, or
 * IG_E_ARG for NULL pointers. *rec is written only on IG_OK. */
ig_status ig_audit_candump_parse_line(const char *line, size_t len, ig_audit_candump_record *rec, char *err,
                                      size_t err_len);

/* A reader over a FILE. */
typedef struct {
    FILE *fp;
    const char *file_name;  /* for messages */
    uint64_t line_no;       /* number of the last line read (1-based) */
    uint64_t records;       /* records returned */
    uint64_t skipped;       /* lines skipped */
} ig_audit_candump_reader;

void ig_audit_candump_reader_init(ig_audit_candump_reader *r, FILE *fp, const char *file_name);

/* Next record. IG_OK, IG_E_EMPTY at the end of the file, IG_E_FORMAT with
 * "FILE:LINE: reason" in err (also for a line longer than
 * IG_AUDIT_CANDUMP_LINE_MAX or containing a NUL byte), IG_E_IO with
 * "FILE: read error". */
ig_status ig_audit_candump_next(ig_audit_candump_reader *r, ig_audit_candump_record *rec, char *err, size_t err_len);

#endif
