/* ig_crc8: bitwise MSB-first CRC-8 (no table: 8 shifts per byte is cheap at
 * frame sizes and leaves nothing to get wrong in a typed-in table). */
#include "firmware/protocol/ig_crc8.h"

static uint8_t crc8_update(uint8_t reg, uint8_t poly, const uint8_t *data, size_t len)
{
    uint8_t r = reg;
    if (data == NULL) {
        return r;
    }
    for (size_t i = 0u; i < len; ++i) {
        r ^= data[i];
        for (uint8_t b = 0u; b < 8u; ++b) {
            if ((r & 0x80u) != 0u) {
                r = (uint8_t)((uint8_t)(r << 1u) ^ poly);
            } else {
                r = (uint8_t)(r << 1u);
            }
        }
    }
    return r;
}

uint8_t ig_crc8_j1850_update(uint8_t reg, const uint8_t *data, size_t len)
{
    return crc8_update(reg, (uint8_t)IG_CRC8_J1850_POLY, data, len);
}

uint8_t ig_crc8_j1850(const uint8_t *data, size_t len)
{
    return (uint8_t)(crc8_update((uint8_t)IG_CRC8_J1850_INIT, (uint8_t)IG_CRC8_J1850_POLY, data, len) ^
                     (uint8_t)IG_CRC8_J1850_XOROUT);
}

uint8_t ig_crc8_h2f_update(uint8_t reg, const uint8_t *data, size_t len)
{
    return crc8_update(reg, (uint8_t)IG_CRC8_H2F_POLY, data, len);
}

uint8_t ig_crc8_h2f(const uint8_t *data, size_t len)
{
    return (uint8_t)(crc8_update((uint8_t)IG_CRC8_H2F_INIT, (uint8_t)IG_CRC8_H2F_POLY, data, len) ^
                     (uint8_t)IG_CRC8_H2F_XOROUT);
}
