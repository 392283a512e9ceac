/* Fuzz target: CiA 402 decoders and the cross-check with arbitrary frames,
 * scalings and limits. Invariants: no crash or UB; an accepted TPDO has
 * finite values within the configured velocity bound and re-encodes to the
 * same bytes. Input: [scale bytes 8][frames: id lo, id hi, flags, len, data 8]. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_cia402.h"

int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n)
{
    if (n < 8) {
        return 0;
    }
    ig_cia402_config cfg;
    const double cpr = 1.0 + (double)((uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16));
    const double vpr = (d[3] & 1u) ? -cpr : cpr;
    if (ig_cia402_config_default(&cfg, (uint8_t)(1u + d[4] % 7u), (uint8_t)(1u + d[5] % 100u), cpr, vpr) != IG_OK) {
        return 0;
    }
    cfg.joint[0].vel_abs_max_rad_s = 0.5f + (float)d[6];
    if (ig_cia402_config_check(&cfg) != IG_OK) {
        abort();
    }
    ig_cia402_xcheck_state xs;
    ig_cia402_xcheck_init(&xs);
    const ig_cia402_xcheck_limits lim = {0.01f, 0.05f, 100u, 100000u};
    size_t i = 8;
    uint64_t t = 0;
    while (i + 12 <= n) {
        ig_can_frame f;
        memset(&f, 0, sizeof f);
        f.id = (d[i + 1] & 0x80u) ? (0x280u + (d[i] % 0x100u)) : ((uint32_t)d[i] | ((uint32_t)(d[i + 1] & 7u) << 8));
        f.flags = (uint8_t)(d[i + 2] & 0x3Fu);
        f.len = (uint8_t)(d[i + 3] % 10u);
        memcpy(f.data, &d[i + 4], 8);
        t += 1 + d[i + 4];
        f.rx_time_us = t;
        i += 12;
        ig_cia402_joint_sample s;
        const ig_status st = ig_cia402_decode_tpdo(&cfg, &f, &s);
        if (st == IG_OK) {
            if (!isfinite(s.q_rad) || !isfinite(s.dq_rad_s) ||
                fabsf(s.dq_rad_s) > cfg.joint[s.joint].vel_abs_max_rad_s * 1.0001f) {
                abort();
            }
            ig_can_frame g;
            if (ig_cia402_encode_tpdo(&cfg, s.joint, s.position_counts, s.velocity_units, &g) != IG_OK ||
                memcmp(g.data, f.data, 8) != 0) {
                abort();
            }
            float resid;
            (void)ig_cia402_xcheck_update(&xs, &cfg.joint[s.joint], &lim, &s, &resid);
        }
        uint8_t j;
        float dq;
        if (ig_cia402_decode_target_velocity(&cfg, &f, &j, &dq) == IG_OK && j >= cfg.n_joints) {
            abort();
        }
        (void)ig_cia402_is_sync(&cfg, &f);
    }
    return 0;
}
