/* Fuzz target: the E2E receiver against arbitrary frames and configs.
 * Invariants: no crash or UB; a fresh (OK/OKSOMELOST) result only for a
 * frame whose CRC matches and whose counter is 0..14; the receiver state
 * stays in range. Input: [id lo, id hi, mode|maxdelta][records: len, data...]. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_e2e.h"

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    if (n < 3) {
        return 0;
    }
    ig_e2e_config c;
    c.data_id = (uint16_t)(d[0] | (d[1] << 8));
    c.mode = (d[2] & 0x80u) ? IG_E2E_ID_NIBBLE : IG_E2E_ID_BOTH;
    c.max_delta_counter = (uint8_t)(d[2] & 0x0Fu);
    ig_e2e_rx_state st;
    ig_e2e_rx_init(&st, &c);
    size_t i = 3;
    while (i < n) {
        uint8_t buf[64];
        const size_t len = d[i] % 65u;
        ++i;
        memset(buf, 0, sizeof buf);
        for (size_t k = 0; k < len && i < n; ++k) {
            buf[k] = d[i++];
        }
        if ((len >= 2) && (buf[1] == 0xEEu)) {
            /* let the fuzzer produce valid frames too */
            (void)ig_e2e_protect(&c, (uint8_t)(buf[2] % 15u), buf, len);
        }
        const ig_e2e_status s = ig_e2e_check(&c, &st, (len == 0) ? NULL : buf, len);
        if (ig_e2e_is_fresh(s)) {
            if (ig_e2e_config_check(&c) != IG_OK || len < 2 || buf[0] != ig_e2e_crc(&c, buf, len) ||
                (buf[1] & 0x0Fu) > 14u) {
                abort();
            }
        }
        if (st.last_counter > 14u || st.allowed_delta < 1u || st.allowed_delta > 14u) {
            abort();
        }
    }
    return 0;
}
