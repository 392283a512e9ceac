/* ig_crc8: the two 8-bit CRCs of the AUTOSAR CRC library. Freestanding.
 *
 *   CRC-8 SAE J1850: poly 0x1D, init 0xFF, xorout 0xFF, not reflected,
 *                    check ("123456789") 0x4B.
 *   CRC-8H2F:        poly 0x2F, init 0xFF, xorout 0xFF, not reflected,
 *                    check 0xDF.
 * Parameters and check values: AUTOSAR CRC library as implemented in
 * torsko/autosar-e2e (crc/include/Crc.h); tested with every vector of its
 * crc/test/test_data.h (tests/unit/test_proto_crc8.c).
 *
 * Two forms per CRC: the complete CRC (init, data, xorout) and the raw
 * register update (no init, no xorout) for chained computations such as
 * the E2E profile-11 CRC over the data ID and then the payload. */
#ifndef IG_CRC8_H
#define IG_CRC8_H

#include <stddef.h>
#include <stdint.h>

#define IG_CRC8_J1850_POLY 0x1Du
#define IG_CRC8_J1850_INIT 0xFFu
#define IG_CRC8_J1850_XOROUT 0xFFu
#define IG_CRC8_H2F_POLY 0x2Fu
#define IG_CRC8_H2F_INIT 0xFFu
#define IG_CRC8_H2F_XOROUT 0xFFu

/* Complete CRC-8 SAE J1850 of len bytes at data (data may be NULL only
 * when len is 0). Returns the CRC (init 0xFF, xorout 0xFF). */
uint8_t ig_crc8_j1850(const uint8_t *data, size_t len);

/* Raw register update: feeds len bytes into the shift register reg
 * (poly 0x1D, MSB first) and returns the new register; applies neither
 * the init value nor the final XOR. data NULL or len 0: returns reg. */
uint8_t ig_crc8_j1850_update(uint8_t reg, const uint8_t *data, size_t len);

/* Complete CRC-8H2F (init 0xFF, xorout 0xFF). */
uint8_t ig_crc8_h2f(const uint8_t *data, size_t len);

/* Raw register update for CRC-8H2F (poly 0x2F). */
uint8_t ig_crc8_h2f_update(uint8_t reg, const uint8_t *data, size_t len);

#endif
