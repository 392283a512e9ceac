/* Fuzz target: a stream of frames into the native-profile decoders.
 * Input: records of [id lo, id hi|ctl, flags, len, data...]. ctl bit 3 maps
 * the id into the native range, bit 4 seals the frame with a valid E2E CRC
 * so the field checks are reached, bit 5 ends a cycle first. Invariants:
 * no crash or UB; IG_OK only for native ids; an accepted message re-encodes
 * to the same payload; on error the output is untouched. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "tests/fuzz/fuzz_proto_reencode.h"

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    ig_native_rx rx;
    if (n < 1) {
        return 0;
    }
    (void)ig_native_rx_init(&rx, (uint8_t)(1u + d[0] % 14u));
    size_t i = 1;
    uint8_t counter = 0;
    while (i + 4 <= n) {
        ig_can_frame f;
        memset(&f, 0, sizeof f);
        const uint8_t ctl = d[i + 1];
        uint32_t id = (uint32_t)d[i] | ((uint32_t)(ctl & 0x07u) << 8);
        if (ctl & 0x08u) {
            id = 0x100u + (d[i] % 0x80u);
        }
        f.id = id;
        f.flags = (uint8_t)(d[i + 2] & 0x3Fu);
        f.len = (uint8_t)(d[i + 3] % 65u);
        i += 4;
        for (unsigned k = 0; k < f.len && i < n; ++k) {
            f.data[k] = d[i++];
        }
        if ((ctl & 0x10u) && f.len >= 2 && ig_native_slot_of_id(f.id) >= 0) {
            ig_e2e_config c;
            (void)ig_native_e2e_config(f.id, 1u, &c);
            (void)ig_e2e_protect(&c, counter, f.data, f.len);
            counter = ig_e2e_next_counter(counter);
        }
        if (ctl & 0x20u) {
            ig_native_rx_cycle_end(&rx);
        }
        ig_native_msg m, before;
        memset(&m, 0x5A, sizeof m);
        before = m;
        const ig_status st = ig_native_decode(&rx, &f, &m);
        if (st == IG_OK) {
            if (ig_native_slot_of_id(f.id) < 0) {
                abort();
            }
            ig_can_frame g;
            if (proto_reencode(&m, &g) != IG_OK || !proto_same_payload(&f, &g)) {
                abort();
            }
        } else if (memcmp(&m, &before, sizeof m) != 0) {
            abort(); /* half-applied */
        }
    }
    return 0;
}
