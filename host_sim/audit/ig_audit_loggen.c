/* ig_audit_loggen: a monitor run on the simulated bus, logged (see the header). */
#include "host_sim/audit/ig_audit_loggen.h"

#include <math.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "firmware/targets/linux/ig_canlog.h"
#include "hal/sim/ig_sim_bus.h"

void ig_audit_loggen_defaults(ig_audit_loggen_opts *o, const ig_robot_desc *robot)
{
    memset(o, 0, sizeof *o);
    o->robot = robot;
    o->rate_hz = 1000u;
    o->cycles = 400u;
    if (robot != NULL) {
        for (uint8_t j = 0u; j < robot->n_joints; j++) {
            o->q0[j] = 0.5 * (robot->joints[j].pos_min + robot->joints[j].pos_max);
            o->dq_req[j] = 0.8;
        }
    }
}

ig_status ig_audit_loggen_run(const ig_audit_loggen_opts *o, FILE *fp, ig_app_config *cfg_out)
{
    static ig_sim_bus bus;
    static ig_app app;
    static ig_app_config cfg;
    static ig_canlog log;
    const ig_robot_desc *d = o->robot;
    ig_status st = ig_app_config_default(&cfg, d, IG_APP_PROFILE_NATIVE, o->rate_hz);
    if (st != IG_OK) {
        return st;
    }
    /* CAN FD at 1/5 Mbit/s: a 7-joint arm at 1 kHz does not fit the 70 %
     * guideline on classic CAN (docs/protocol.md, bus load table) */
    cfg.bus.fd = true;
    cfg.bus.data_bps = 5000000u;
    if (cfg_out != NULL) {
        *cfg_out = cfg;
    }
    /* the simulated bus runs every bit at 8 Mbit/s: it models no FD data
     * phase, and at the nominal rate the frames of one 1 kHz cycle would not
     * fit (only the order of the frames matters to the log) */
    ig_sim_bus_init(&bus, 8000000u, 1000000u);
    ig_sim_node *mon = ig_sim_bus_add_node(&bus);
    ig_sim_node *plant = ig_sim_bus_add_node(&bus);
    if ((mon == NULL) || (plant == NULL)) {
        return IG_E_FULL;
    }
    ig_sim_node_set_fd(mon, true);
    ig_sim_node_set_fd(plant, true);
    ig_hal mon_inner = ig_sim_node_hal(mon);
    ig_hal plant_hal = ig_sim_node_hal(plant);
    /* a fixed realtime offset: the log's times start at 1700000000 s */
    static ig_hal mon_hal;
    mon_hal = ig_canlog_wrap(&log, &mon_inner, fp, "vcan0", (int64_t)1700000000000000LL);
    st = ig_app_init(&app, &cfg, &mon_hal);
    if (st != IG_OK) {
        return st;
    }
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_rx rx;
    (void)ig_native_rx_init(&rx, cfg.e2e_max_delta_counter);
    double q[IG_MAX_JOINTS];
    double dq[IG_MAX_JOINTS] = {0.0};
    memcpy(q, o->q0, sizeof q);
    const uint64_t period = cfg.cycle_us;
    uint64_t t = 1000000u;
    for (uint32_t k = 0u; k < o->cycles; k++) {
        /* drives and controller, packed FD frames (one each per cycle) */
        ig_native_joint_states js;
        memset(&js, 0, sizeof js);
        js.cycle_tag = (uint8_t)(k & 0xFu);
        js.n_joints = d->n_joints;
        for (uint8_t j = 0u; j < d->n_joints; j++) {
            js.q_rad[j] = (float)q[j];
            js.dq_rad_s[j] = (float)dq[j];
        }
        ig_can_frame f;
        if (ig_native_encode_joint_states_fd(&tx, &js, &f) == IG_OK) {
            f.flags |= (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
            (void)ig_hal_can_send(&plant_hal, &f);
        }
        if ((o->stop_requests_at == 0u) || (k < o->stop_requests_at)) {
            ig_native_vel_all va;
            memset(&va, 0, sizeof va);
            va.cycle_tag = (uint8_t)(k & 0xFu);
            va.n_joints = d->n_joints;
            for (uint8_t j = 0u; j < d->n_joints; j++) {
                va.dq_rad_s[j] = (float)o->dq_req[j];
            }
            if (ig_native_encode_vel_request_fd(&tx, &va, &f) == IG_OK) {
                f.flags |= (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
                (void)ig_hal_can_send(&plant_hal, &f);
            }
        }
        ig_sim_bus_advance_to(&bus, t + (period / 4u));
        ig_app_cycle(&app);
        ig_sim_bus_advance_to(&bus, t + (period / 2u));
        /* the drives take the clamped command */
        const ig_monitor_outputs *out = ig_app_outputs(&app);
        while (ig_hal_can_receive(&plant_hal, &f) == IG_OK) {
            /* drain (the command is read from the outputs: same values) */
        }
        for (uint8_t j = 0u; j < d->n_joints; j++) {
            double v = (double)out->dq_out_rad_s[j];
            if (ig_app_stop_asserted(&app)) {
                v = 0.0;
            }
            q[j] += v * ((double)period * 1e-6);
            q[j] = fmin(fmax(q[j], d->joints[j].pos_min), d->joints[j].pos_max);
            dq[j] = v;
        }
        t += period;
        ig_sim_bus_advance_to(&bus, t);
    }
    return (fflush(fp) == 0) ? IG_OK : IG_E_IO;
}
