/* ig_plant_drives: see the header. */
#include "host_sim/plant/ig_plant_drives.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "host_sim/common/ig_cli_args.h"
#include "host_sim/plant/ig_plant_canio.h"
#include "host_sim/plant/ig_plant_wire.h"

#define SW_SWITCH_ON_DISABLED 0x0040u
#define SW_READY 0x0021u
#define SW_SWITCHED_ON 0x0023u
#define SW_OP_ENABLED 0x0027u
#define SW_FAULT 0x0008u

void ig_plant_drives_init(ig_plant_drives *d, const ig_robot_desc *robot, uint32_t producer_ms)
{
    memset(d, 0, sizeof *d);
    d->n = robot->n_joints;
    (void)ig_cia402_config_default(&d->cfg, d->n, IG_PLANT_WIRE_CIA402_FIRST_NODE, IG_PLANT_WIRE_CIA402_COUNTS_PER_RAD,
                                   IG_PLANT_WIRE_CIA402_VEL_UNITS_PER_RAD_S);
    ig_cia402_config_supervise(&d->cfg);
    d->producer_ms = producer_ms;
    for (uint8_t j = 0; j < d->n; j++) {
        d->q[j] = 0.5 * (robot->joints[j].pos_min + robot->joints[j].pos_max);
        d->nmt[j] = IG_CIA402_NMT_BOOTUP;
        d->sw[j] = SW_SWITCH_ON_DISABLED;
    }
}

static size_t put(ig_can_frame *out, size_t n, size_t cap, const ig_can_frame *f)
{
    if (n < cap) {
        out[n] = *f;
        return n + 1u;
    }
    return n;
}

static void nmt_command(ig_plant_drives *d, uint8_t j, uint8_t cmd)
{
    switch (cmd) {
    case 0x01: d->nmt[j] = IG_CIA402_NMT_OPERATIONAL; break;
    case 0x02: d->nmt[j] = IG_CIA402_NMT_STOPPED; break;
    case 0x80: d->nmt[j] = IG_CIA402_NMT_PREOPERATIONAL; break;
    case 0x81:
    case 0x82:
        d->nmt[j] = IG_CIA402_NMT_BOOTUP;
        d->booted = false;
        break;
    default: break;
    }
}

static void controlword(ig_plant_drives *d, uint8_t j, uint16_t cw)
{
    if ((d->sw[j] & 0x004Fu) == SW_FAULT) {
        if ((cw & 0x0080u) != 0u && !(d->fault_active && d->fault == IG_DRIVES_FAULT_STATUS && d->fault_joint == j)) {
            d->sw[j] = SW_SWITCH_ON_DISABLED;
        }
        return;
    }
    if ((cw & 0x008Fu) == 0x000Fu) {
        d->sw[j] = SW_OP_ENABLED;
    } else if ((cw & 0x008Fu) == 0x0007u) {
        d->sw[j] = SW_SWITCHED_ON;
    } else if ((cw & 0x0087u) == 0x0006u) {
        d->sw[j] = SW_READY;
    } else if ((cw & 0x0002u) == 0u) {
        d->sw[j] = SW_SWITCH_ON_DISABLED; /* disable voltage */
    }
}

static size_t on_sync(ig_plant_drives *d, uint64_t now_us, ig_can_frame *out, size_t n, size_t cap)
{
    double dt = (d->last_sync_us == 0u) ? 0.0 : (double)(now_us - d->last_sync_us) * 1e-6;
    if (d->sync_period_us != 0u) {
        dt = (d->last_sync_us == 0u) ? 0.0 : (double)d->sync_period_us * 1e-6; /* the nominal cycle */
    }
    d->last_sync_us = now_us;
    if (d->syncs == 0u) {
        d->first_sync_us = now_us;
    }
    d->syncs++;
    for (uint8_t j = 0; j < d->n; j++) {
        if (d->nmt[j] != IG_CIA402_NMT_OPERATIONAL) {
            continue;
        }
        d->v[j] = (d->sw[j] == SW_OP_ENABLED) ? d->target[j] : 0.0;
        d->q[j] += d->v[j] * ((dt > 0.1) ? 0.1 : dt);
        int32_t pc = 0, vu = 0;
        ig_can_frame f;
        if (ig_cia402_to_counts(&d->cfg.joint[j], d->q[j], d->v[j], &pc, &vu) == IG_OK &&
            ig_cia402_encode_tpdo(&d->cfg, j, pc, vu, &f) == IG_OK) {
            n = put(out, n, cap, &f);
        }
        if (ig_cia402_encode_statusword(&d->cfg, j, d->sw[j], &f) == IG_OK) {
            n = put(out, n, cap, &f);
        }
    }
    return n;
}

size_t ig_plant_drives_frame(ig_plant_drives *d, const ig_can_frame *f, uint64_t now_us, ig_can_frame *out, size_t cap)
{
    if ((f->flags & (IG_CAN_FLAG_ERR | IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR)) != 0u) {
        return 0u;
    }
    if (f->id == IG_CIA402_NMT_ID && f->len == 2u) {
        d->nmt_cmds++;
        for (uint8_t j = 0; j < d->n; j++) {
            if (f->data[1] == 0u || f->data[1] == d->cfg.joint[j].node_id) {
                nmt_command(d, j, f->data[0]);
            }
        }
        return 0u;
    }
    if (ig_cia402_is_sync(&d->cfg, f)) {
        return on_sync(d, now_us, out, 0u, cap);
    }
    uint8_t j = 0;
    float dq = 0.0f;
    if (ig_cia402_decode_target_velocity(&d->cfg, f, &j, &dq) == IG_OK) {
        d->rpdo2++;
        if (d->nmt[j] == IG_CIA402_NMT_OPERATIONAL) {
            d->target[j] = (double)dq;
            if (fabs((double)dq) > d->max_abs_target_rad_s) {
                d->max_abs_target_rad_s = fabs((double)dq);
            }
        }
        return 0u;
    }
    for (uint8_t k = 0; k < d->n; k++) {
        if (f->id == d->cfg.joint[k].control_rpdo_id && f->len >= 2u) {
            d->rpdo1++;
            if (d->nmt[k] == IG_CIA402_NMT_OPERATIONAL) {
                controlword(d, k, (uint16_t)(f->data[0] | (f->data[1] << 8)));
            }
            return 0u;
        }
    }
    d->foreign++;
    return 0u;
}

size_t ig_plant_drives_tick(ig_plant_drives *d, uint64_t now_us, ig_can_frame *out, size_t cap)
{
    size_t n = 0;
    ig_can_frame f;
    if (!d->booted) {
        /* boot-up message (heartbeat with state 0), then pre-operational */
        for (uint8_t j = 0; j < d->n; j++) {
            if (d->nmt[j] == IG_CIA402_NMT_BOOTUP && ig_cia402_encode_heartbeat(d->cfg.joint[j].node_id, 0u, &f) == IG_OK) {
                n = put(out, n, cap, &f);
                d->nmt[j] = IG_CIA402_NMT_PREOPERATIONAL;
            }
        }
        d->booted = true;
    }
    if (d->fault != IG_DRIVES_FAULT_NONE && !d->fault_active && d->syncs > 0u &&
        now_us >= d->first_sync_us + d->fault_at_us) {
        d->fault_active = true;
        if (d->fault == IG_DRIVES_FAULT_STATUS) {
            d->sw[d->fault_joint] = SW_FAULT;
            d->target[d->fault_joint] = 0.0;
        } else if (d->fault == IG_DRIVES_FAULT_PREOP) {
            d->nmt[d->fault_joint] = IG_CIA402_NMT_PREOPERATIONAL;
        }
    }
    if (d->producer_ms != 0u && now_us >= d->last_hb_us + 1000u * (uint64_t)d->producer_ms) {
        d->last_hb_us = now_us;
        for (uint8_t j = 0; j < d->n; j++) {
            const bool silent = d->fault_active && d->fault == IG_DRIVES_FAULT_HEARTBEAT && d->fault_joint == j;
            if (!silent && ig_cia402_encode_heartbeat(d->cfg.joint[j].node_id, d->nmt[j], &f) == IG_OK) {
                n = put(out, n, cap, &f);
            }
        }
    }
    return n;
}

/* ---- `ig-plant --drives-only` --------------------------------------------- */

static volatile sig_atomic_t g_drives_stop;
static void on_term(int sig)
{
    (void)sig;
    g_drives_stop = 1;
}

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static int drives_usage(const char *msg)
{
    if (msg != NULL) {
        fprintf(stderr, "ig-plant: %s\n", msg);
    }
    fprintf(stderr, "usage: ig-plant --drives-only --can IFACE --robot R [--duration-s S] [--heartbeat-ms N]\n"
                    "                [--sync-period-ms N] [--drive-fault heartbeat|fault|preop:J@T]\n");
    return 2;
}

static ig_plant_drives g_drives;
static ig_plant_canio g_dio;

int ig_plant_drives_main(int argc, char **argv)
{
    const char *ifname = NULL, *robot_name = NULL, *fault = NULL;
    uint64_t sync_period_ms = 0u;
    uint64_t duration_s = 60u, hb_ms = IG_CIA402_HEARTBEAT_PRODUCER_MS_DEFAULT;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--drives-only") == 0) {
            continue;
        }
        if (v == NULL) {
            return drives_usage("an option is missing its value");
        }
        i++;
        if (strcmp(a, "--can") == 0) {
            ifname = v;
        } else if (strcmp(a, "--robot") == 0) {
            robot_name = v;
        } else if (strcmp(a, "--profile") == 0) {
            if (strcmp(v, "cia402") != 0) {
                return drives_usage("--drives-only: the drives are CiA 402 (--profile cia402)");
            }
        } else if (strcmp(a, "--duration-s") == 0) {
            if (!ig_args_uint(v, 1u, 3600u, &duration_s)) {
                return drives_usage("--duration-s: expected 1..3600");
            }
        } else if (strcmp(a, "--heartbeat-ms") == 0) {
            if (!ig_args_uint(v, 0u, 10000u, &hb_ms)) {
                return drives_usage("--heartbeat-ms: expected 0..10000");
            }
        } else if (strcmp(a, "--sync-period-ms") == 0) {
            uint64_t p = 0;
            if (!ig_args_uint(v, 1u, 1000u, &p)) {
                return drives_usage("--sync-period-ms: expected 1..1000");
            }
            sync_period_ms = p;
        } else if (strcmp(a, "--drive-fault") == 0) {
            fault = v;
        } else {
            char m[128];
            snprintf(m, sizeof m, "--drives-only: unknown option '%s'", a);
            return drives_usage(m);
        }
    }
    const ig_robot_desc *robot = (robot_name != NULL) ? ig_robot_find(robot_name) : NULL;
    if (ifname == NULL || robot == NULL) {
        return drives_usage("--drives-only needs --can IFACE and --robot R (a known robot)");
    }
    ig_plant_drives_init(&g_drives, robot, (uint32_t)hb_ms);
    g_drives.sync_period_us = (uint32_t)(sync_period_ms * 1000u);
    if (fault != NULL) {
        char kind[16];
        unsigned j = 0;
        double t = 0.0;
        int nc = 0;
        if (sscanf(fault, "%15[a-z]:%u@%lf%n", kind, &j, &t, &nc) != 3 || fault[nc] != '\0' || j >= g_drives.n ||
            !(t >= 0.0) || t > 3600.0) {
            return drives_usage("--drive-fault: expected heartbeat|fault|preop:J@T (joint index, seconds)");
        }
        if (strcmp(kind, "heartbeat") == 0) {
            g_drives.fault = IG_DRIVES_FAULT_HEARTBEAT;
        } else if (strcmp(kind, "fault") == 0) {
            g_drives.fault = IG_DRIVES_FAULT_STATUS;
        } else if (strcmp(kind, "preop") == 0) {
            g_drives.fault = IG_DRIVES_FAULT_PREOP;
        } else {
            return drives_usage("--drive-fault: kind must be heartbeat, fault or preop");
        }
        g_drives.fault_joint = (uint8_t)j;
        g_drives.fault_at_us = (uint64_t)(t * 1e6);
    }
    char err[256];
    if (ig_plant_canio_open(&g_dio, ifname, false, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-plant: %s\n", err);
        return 2;
    }
    signal(SIGTERM, on_term);
    signal(SIGINT, on_term);
    const uint64_t t0 = mono_us();
    ig_can_frame rx[IG_PLANT_CANIO_BATCH], tx[IG_PLANT_CANIO_BATCH];
    while (!g_drives_stop) {
        const uint64_t now = mono_us() - t0;
        if (now >= duration_s * 1000000u) {
            break;
        }
        size_t nt = ig_plant_drives_tick(&g_drives, now, tx, IG_PLANT_CANIO_BATCH);
        const size_t nr = ig_plant_canio_receive(&g_dio, rx, IG_PLANT_CANIO_BATCH, 1000u);
        for (size_t i = 0; i < nr; i++) {
            nt += ig_plant_drives_frame(&g_drives, &rx[i], mono_us() - t0, tx + nt, IG_PLANT_CANIO_BATCH - nt);
        }
        if (nt > 0u) {
            (void)ig_plant_canio_send(&g_dio, tx, nt);
        }
    }
    unsigned op = 0;
    for (uint8_t j = 0; j < g_drives.n; j++) {
        op += (g_drives.nmt[j] == IG_CIA402_NMT_OPERATIONAL) ? 1u : 0u;
    }
    printf("ig-plant: drives result syncs=%u rpdo2=%u rpdo1=%u nmt=%u foreign=%u operational=%u/%u "
           "max_target_rad_s=%.4f fault=%s\n",
           g_drives.syncs, g_drives.rpdo2, g_drives.rpdo1, g_drives.nmt_cmds, g_drives.foreign, op, (unsigned)g_drives.n,
           g_drives.max_abs_target_rad_s, g_drives.fault_active ? "active" : "none");
    ig_plant_canio_close(&g_dio);
    return 0;
}
