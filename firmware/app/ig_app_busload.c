/* ig_app_bus_load: the cyclic traffic an app configuration puts on the
 * bus, in the terms of ig_busload (see ig_app.h). One source for the
 * binary's refusal, build/ig-proto-busload and the docs' tables.
 * Freestanding. */
#include "firmware/app/ig_app.h"

#include <stddef.h>

static uint8_t monitored_points(const ig_app_config *cfg)
{
    const uint8_t n_points = (cfg->monitor.robot == NULL) ? 0u : cfg->monitor.robot->n_points;
    uint8_t c = 0u;
    for (uint8_t p = 0u; p < (uint8_t)IG_MAX_POINTS; p++) {
        if ((p < n_points) && ((cfg->monitor.point_mask & (uint8_t)(1u << p)) != 0u)) {
            c++;
        }
    }
    return c;
}

ig_status ig_app_bus_load(const ig_app_config *cfg, ig_app_bus_load_result *r)
{
    if ((cfg == NULL) || (r == NULL) || (cfg->monitor.robot == NULL) || (cfg->cycle_us == 0u)) {
        return IG_E_ARG;
    }
    const uint32_t rate_hz = 1000000u / cfg->cycle_us;
    ig_busload_bus bus;
    bus.nominal_bps = cfg->bus.nominal_bps;
    bus.data_bps = cfg->bus.fd ? cfg->bus.data_bps : 0u;
    ig_status st;
    r->segments = 1u;
    if (cfg->profile == IG_APP_PROFILE_NATIVE) {
        ig_busload_native_config nc;
        nc.bus = bus;
        nc.fd = cfg->bus.fd;
        nc.n_joints = cfg->monitor.robot->n_joints;
        nc.n_points = monitored_points(cfg);
        nc.cycle_hz = rate_hz;
        nc.diag_every_n_cycles = cfg->diag_every_n_cycles;
        nc.heartbeat_every_n_cycles = cfg->heartbeat_every_n_cycles;
        st = ig_busload_native(&nc, &r->ctl);
        r->drv = r->ctl;
    } else {
        /* CiA 402 frames are classic only (the monitor's native frames
         * too in this profile: FD would need FD-capable drives) */
        ig_busload_cia402_config cc;
        cc.bus = bus;
        cc.n_joints = cfg->monitor.robot->n_joints;
        cc.cycle_hz = rate_hz;
        cc.with_native_status = true;
        cc.heartbeat_every_n_cycles = cfg->heartbeat_every_n_cycles;
        cc.native_requests = !cfg->cia402_gateway;
        cc.n_points = monitored_points(cfg);
        cc.diag_every_n_cycles = cfg->diag_every_n_cycles;
        cc.statusword_tpdo = false;
        cc.controlword_rpdo = false;
        for (uint8_t j = 0u; (j < cfg->cia402.n_joints) && (j < IG_CIA402_MAX_JOINTS); j++) {
            cc.statusword_tpdo = cc.statusword_tpdo || (cfg->cia402.joint[j].status_tpdo_id != 0u);
            /* only the gateway forwards controlwords; on one bus they are
             * the controller's traffic alone, which the monitor does not
             * shape (counted too: they share the bus) */
            cc.controlword_rpdo = cc.controlword_rpdo || (cfg->cia402.joint[j].control_rpdo_id != 0u);
        }
        cc.drive_heartbeat_ms = cfg->cia402.heartbeat_producer_ms;
        if (cfg->cia402_gateway) {
            st = ig_busload_cia402_gateway(&cc, &r->ctl, &r->drv);
            r->segments = 2u;
        } else {
            st = ig_busload_cia402(&cc, &r->ctl);
            r->drv = r->ctl;
        }
    }
    if (st != IG_OK) {
        return st;
    }
    r->worst_ppm = (r->drv.load_ppm > r->ctl.load_ppm) ? r->drv.load_ppm : r->ctl.load_ppm;
    return IG_OK;
}
