/* ig_vcan_peer: the other side of build/impactguard on a (v)CAN interface,
 * for tests/hil/test_hal_linux_vcan.sh (host code).
 *
 *   ig_vcan_peer --can IFACE --joints N [--rate HZ] [--seconds S]
 *                [--request RAD_S] [--fd]
 *
 * Every cycle it plays the drives and the motion controller of the native
 * profile: one JOINT_STATE frame per joint (positions integrate the last
 * clamped velocity received, trapezoid rule, so they stay consistent for
 * the monitor's check) and the VEL_REQUEST frames asking RAD_S on every
 * joint (--fd: one JOINT_STATES_FD + VEL_REQUEST_FD instead). It decodes
 * what the monitor sends back and prints one line at the end:
 *   peer: cycles=.. status=.. run_seen=0|1 clamped=.. max_excess=.. last_state=..
 *         last_stop=0|1 last_clamped=.. lat_med_us=.. lat_p99_us=.. lat_max_us=..
 * max_excess = max over clamped values of |clamped| - |requested| (must be
 * <= 0); lat_* = time from sending a cycle's joint states to receiving the
 * first clamped frame after them (kernel receive timestamps). Exit 0, or 2
 * for bad arguments / interface. Uses the project's Linux HAL. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "hal/linux/ig_hal_linux.h"

#define MAX_LAT 200000

static int cmp_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

static uint64_t lat[MAX_LAT];

int main(int argc, char **argv)
{
    const char *iface = NULL;
    unsigned joints = 0, rate = 100;
    double seconds = 3.0, request = 0.0;
    bool fd = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--can") && i + 1 < argc) {
            iface = argv[++i];
        } else if (!strcmp(argv[i], "--joints") && i + 1 < argc) {
            joints = (unsigned)atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--rate") && i + 1 < argc) {
            rate = (unsigned)atoi(argv[++i]);
        } else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) {
            seconds = atof(argv[++i]);
        } else if (!strcmp(argv[i], "--request") && i + 1 < argc) {
            request = atof(argv[++i]);
        } else if (!strcmp(argv[i], "--fd")) {
            fd = true;
        } else {
            fprintf(stderr, "ig_vcan_peer: bad argument %s\n", argv[i]);
            return 2;
        }
    }
    if (!iface || joints < 1 || joints > IG_NATIVE_MAX_JOINTS || rate < 10 || rate > 4000 || seconds <= 0) {
        fprintf(stderr, "ig_vcan_peer: need --can IFACE --joints 1..7 [--rate 10..4000] [--seconds S>0]\n");
        return 2;
    }
    signal(SIGPIPE, SIG_IGN);
    static ig_hal_linux lx;
    ig_hal_linux_config lc;
    memset(&lc, 0, sizeof lc);
    lc.ifname = iface;
    lc.want_fd = true;
    char err[256];
    if (ig_hal_linux_open(&lx, &lc, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig_vcan_peer: %s\n", err);
        return 2;
    }
    ig_hal hal = ig_hal_linux_hal(&lx);
    ig_native_tx tx;
    ig_native_rx rx;
    ig_native_tx_init(&tx);
    (void)ig_native_rx_init(&rx, 14u);
    double q[IG_NATIVE_MAX_JOINTS] = {0}, dq[IG_NATIVE_MAX_JOINTS] = {0};
    float clamped[IG_NATIVE_MAX_JOINTS] = {0};
    const double dt = 1.0 / rate;
    const unsigned cycles = (unsigned)(seconds * rate);
    unsigned n_status = 0, n_clamped = 0, n_lat = 0;
    int run_seen = 0, last_state = -1, last_stop = -1;
    double max_excess = -1e9;
    uint8_t tag = 0;
    (void)ig_hal_tick_start(&hal, 1000000u / rate);
    uint64_t sent_at = 0;
    bool waiting_reply = false;
    for (unsigned c = 0; c < cycles; c++) {
        ig_hal_tick t;
        (void)ig_hal_tick_wait(&hal, &t);
        /* read what the monitor sent since the last cycle */
        ig_can_frame f;
        while (ig_hal_can_receive(&hal, &f) == IG_OK) {
            if (f.flags & IG_CAN_FLAG_ERR) {
                continue;
            }
            ig_native_msg m;
            if (ig_native_decode(&rx, &f, &m) != IG_OK) {
                continue;
            }
            bool is_cmd = false;
            if (m.kind == IG_NATIVE_MSG_VEL_CLAMPED) {
                for (unsigned k = 0; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
                    unsigned j = m.vel_group.group * IG_NATIVE_JOINTS_PER_GROUP + k;
                    if (j < joints) {
                        clamped[j] = m.vel_group.dq_rad_s[k];
                    }
                }
                is_cmd = true;
            } else if (m.kind == IG_NATIVE_MSG_VEL_CLAMPED_FD) {
                for (unsigned j = 0; j < joints; j++) {
                    clamped[j] = m.vel_all.dq_rad_s[j];
                }
                is_cmd = true;
            } else if (m.kind == IG_NATIVE_MSG_STATUS) {
                n_status++;
                last_state = m.status.state;
                last_stop = m.status.stop_output ? 1 : 0;
                if (m.status.state == 1) {
                    run_seen = 1;
                }
            }
            if (is_cmd) {
                n_clamped++;
                for (unsigned j = 0; j < joints; j++) {
                    const double ex = fabs((double)clamped[j]) - fabs(request);
                    if (ex > max_excess) {
                        max_excess = ex;
                    }
                }
                if (waiting_reply && f.rx_time_us >= sent_at && n_lat < MAX_LAT) {
                    lat[n_lat++] = f.rx_time_us - sent_at;
                    waiting_reply = false;
                }
            }
        }
        for (unsigned j = 0; j < joints; j++) {
            q[j] += 0.5 * (dq[j] + (double)clamped[j]) * dt;
            dq[j] = (double)clamped[j];
        }
        sent_at = ig_hal_now_us(&hal);
        waiting_reply = true;
        if (fd) {
            ig_native_joint_states js;
            memset(&js, 0, sizeof js);
            js.cycle_tag = tag;
            js.n_joints = (uint8_t)joints;
            for (unsigned j = 0; j < joints; j++) {
                js.q_rad[j] = (float)q[j];
                js.dq_rad_s[j] = (float)dq[j];
            }
            if (ig_native_encode_joint_states_fd(&tx, &js, &f) == IG_OK) {
                f.flags |= IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
                (void)ig_hal_can_send(&hal, &f);
            }
            ig_native_vel_all va;
            memset(&va, 0, sizeof va);
            va.cycle_tag = tag;
            va.n_joints = (uint8_t)joints;
            for (unsigned j = 0; j < joints; j++) {
                va.dq_rad_s[j] = (float)request;
            }
            if (ig_native_encode_vel_request_fd(&tx, &va, &f) == IG_OK) {
                f.flags |= IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
                (void)ig_hal_can_send(&hal, &f);
            }
        } else {
            for (unsigned j = 0; j < joints; j++) {
                ig_native_joint_state js = {(uint8_t)j, tag, (float)q[j], (float)dq[j]};
                if (ig_native_encode_joint_state(&tx, &js, &f) == IG_OK) {
                    (void)ig_hal_can_send(&hal, &f);
                }
            }
            for (unsigned g = 0; g * IG_NATIVE_JOINTS_PER_GROUP < joints; g++) {
                ig_native_vel_group vg;
                memset(&vg, 0, sizeof vg);
                vg.group = (uint8_t)g;
                vg.cycle_tag = tag;
                for (unsigned k = 0; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
                    if (g * IG_NATIVE_JOINTS_PER_GROUP + k < joints) {
                        vg.dq_rad_s[k] = (float)request;
                    }
                }
                if (ig_native_encode_vel_request(&tx, &vg, &f) == IG_OK) {
                    (void)ig_hal_can_send(&hal, &f);
                }
            }
        }
        tag = (uint8_t)((tag + 1u) & 0xFu);
        ig_native_rx_cycle_end(&rx);
    }
    qsort(lat, n_lat, sizeof lat[0], cmp_u64);
    const uint64_t med = n_lat ? lat[n_lat / 2] : 0, p99 = n_lat ? lat[(n_lat * 99) / 100] : 0,
                   mx = n_lat ? lat[n_lat - 1] : 0;
    printf("peer: cycles=%u status=%u run_seen=%d clamped=%u max_excess=%.6f last_state=%d last_stop=%d "
           "last_clamped=%.4f lat_n=%u lat_med_us=%llu lat_p99_us=%llu lat_max_us=%llu overruns=%u\n",
           cycles, n_status, run_seen, n_clamped, n_clamped ? max_excess : 0.0, last_state, last_stop,
           (double)clamped[0], n_lat, (unsigned long long)med, (unsigned long long)p99, (unsigned long long)mx,
           lx.overruns_total);
    ig_hal_linux_close(&lx, true);
    return 0;
}
