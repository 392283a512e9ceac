/* ig_e2e: end-to-end protection in the style of AUTOSAR E2E profile 11
 * (the successor of profile 1; P11 and P01 produce identical frames).
 * Freestanding.
 *
 * Layout in a protected frame (P01/P11 defaults, torsko/autosar-e2e
 * E2E_P01.h; AUTOSARNexus/autosar-e2e src/e2e/p11.c):
 *   byte 0            CRC-8 SAE J1850 (see below)
 *   byte 1, bits 0..3 alive counter 0..14 (0xF is never sent and a
 *                     received 0xF is an error, P11)
 *   byte 1, bits 4..7 NIBBLE mode: low nibble of the data ID's high byte;
 *                     BOTH mode: free for the application (covered by the CRC)
 *   bytes 2..len-1    payload
 * CRC: the J1850 polynomial over the data ID (BOTH: low byte then high
 * byte; NIBBLE: low byte then a 0x00 byte), then bytes 1..len-1. The
 * AUTOSAR code chains Crc_CalculateCRC8 calls starting from 0xFF with
 * IsFirstCall = FALSE and XORs the result with 0xFF at the end, which is
 * the same as a register starting at 0x00 with no final XOR; that reading
 * reproduces the cross-profile vectors (8 zero bytes, data ID 0x123:
 * BOTH CC 00 / 91 01, NIBBLE 2A 10 / 77 11; AUTOSARNexus/autosar-e2e
 * test/test_p11.py), see tests/unit/test_proto_e2e.c.
 *
 * Receiver (P01 state machine without the SYNC phase):
 *   delta = (rx_counter - last_counter) mod 15
 *   CRC mismatch, counter 0xF, wrong nibble, length < 2  -> WRONGCRC
 *   first CRC-valid frame since init                      -> INITIAL
 *   delta 0                                               -> REPEATED
 *   delta 1                                               -> OK
 *   2 <= delta <= allowed                                 -> OKSOMELOST
 *   delta > allowed                                       -> WRONGSEQUENCE
 *   no frame this cycle (ig_e2e_rx_no_new_data)           -> NONEWDATA
 * allowed starts at max_delta_counter and grows by one per NONEWDATA
 * (capped at 14), as in P01, so a gap of missed cycles is not reported
 * as a wrong sequence; it is reset on every OK/OKSOMELOST. After INITIAL,
 * OKSOMELOST and WRONGSEQUENCE the received counter becomes the new
 * reference (so the next consecutive frame is OK again); REPEATED and
 * WRONGCRC leave the state unchanged.
 * Only OK and OKSOMELOST mean "fresh, correct data" (ig_e2e_is_fresh);
 * INITIAL is treated as not fresh: the first frame after start-up could
 * be a stale replay, it only synchronises the receiver. */
#ifndef IG_E2E_H
#define IG_E2E_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "models/core/ig_status.h"

#define IG_E2E_COUNTER_MAX 14u  /* alive counter runs 0..14 (P11) */
#define IG_E2E_COUNTER_MOD 15u
#define IG_E2E_MIN_LEN 2u       /* CRC byte + counter byte */

/* Our own enum (vendor headers disagree on the numeric value of NIBBLE). */
typedef enum {
    IG_E2E_ID_BOTH = 0,  /* both data ID bytes in the CRC (P01 variant 1A) */
    IG_E2E_ID_NIBBLE = 1 /* low byte in the CRC, high byte's low nibble sent in byte 1 (1C) */
} ig_e2e_id_mode;

/* Status codes: numeric values of E2E_P01 (torsko/autosar-e2e E2E_P01.h). */
typedef enum {
    IG_E2E_OK = 0x00,
    IG_E2E_NONEWDATA = 0x01,
    IG_E2E_WRONGCRC = 0x02,
    IG_E2E_INITIAL = 0x04,
    IG_E2E_REPEATED = 0x08,
    IG_E2E_OKSOMELOST = 0x20,
    IG_E2E_WRONGSEQUENCE = 0x40
} ig_e2e_status;

typedef struct {
    uint16_t data_id;          /* unique per frame type on the bus */
    ig_e2e_id_mode mode;
    uint8_t max_delta_counter; /* 1..14: largest accepted counter step */
} ig_e2e_config;

/* Receiver state, one per data ID. Initialise with ig_e2e_rx_init. */
typedef struct {
    uint8_t last_counter;  /* reference counter 0..14 */
    uint8_t allowed_delta; /* current max accepted step, 1..14 */
    bool synced;           /* a CRC-valid frame has been seen */
} ig_e2e_rx_state;

/* Checks a configuration: mode known, 1 <= max_delta_counter <= 14.
 * IG_E_ARG (NULL) or IG_E_CONFIG. */
ig_status ig_e2e_config_check(const ig_e2e_config *cfg);

/* The E2E CRC of a frame: data ID bytes as the mode says, then bytes
 * 1..len-1 of data. Needs len >= 2 and data != NULL (returns 0 otherwise;
 * callers check the length first). */
uint8_t ig_e2e_crc(const ig_e2e_config *cfg, const uint8_t *data, size_t len);

/* Protects data[0..len-1] in place: writes counter into byte 1 bits 0..3
 * (NIBBLE mode also bits 4..7; BOTH mode keeps the caller's bits 4..7),
 * then the CRC into byte 0. IG_E_ARG for NULL, len < 2, a bad config or
 * counter > 14; data untouched then. */
ig_status ig_e2e_protect(const ig_e2e_config *cfg, uint8_t counter, uint8_t *data, size_t len);

/* Next alive counter: 0..13 -> +1, 14 -> 0 (any value > 14 -> 0). */
uint8_t ig_e2e_next_counter(uint8_t counter);

/* Receiver reset: not synced, allowed = cfg->max_delta_counter (1 if cfg
 * is NULL or invalid). */
void ig_e2e_rx_init(ig_e2e_rx_state *st, const ig_e2e_config *cfg);

/* Classifies one received frame and updates st as described at the top.
 * data NULL means "no new data this cycle" (same as ig_e2e_rx_no_new_data).
 * A NULL or invalid cfg or NULL st returns WRONGCRC and changes nothing. */
ig_e2e_status ig_e2e_check(const ig_e2e_config *cfg, ig_e2e_rx_state *st, const uint8_t *data, size_t len);

/* A cycle passed without a frame: allowed_delta grows by one (max 14).
 * Returns IG_E2E_NONEWDATA. */
ig_e2e_status ig_e2e_rx_no_new_data(ig_e2e_rx_state *st);

/* True only for OK and OKSOMELOST: the data may be used. */
bool ig_e2e_is_fresh(ig_e2e_status s);

/* The received counter of a frame (byte 1 bits 0..3); 0xFF if len < 2. */
uint8_t ig_e2e_counter_of(const uint8_t *data, size_t len);

#endif
