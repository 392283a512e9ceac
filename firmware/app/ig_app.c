/* ig_app: one monitor cycle over the HAL (see the header). Freestanding. */
#include "firmware/app/ig_app.h"

#include "firmware/protocol/ig_busload.h"
#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"

/* the robot limits as unsigned constants (ig_robot.h defines them as int) */
#define IG_APP_MAX_JOINTS ((uint8_t)IG_MAX_JOINTS)
#define IG_APP_MAX_POINTS ((uint8_t)IG_MAX_POINTS)
#define IG_APP_RATE_MIN_HZ 10u
#define IG_APP_RATE_MAX_HZ 4000u
#define IG_APP_MAX_RX_BUDGET 256u
#define IG_APP_AGE_MAX ((uint16_t)(IG_MONITOR_AGE_NEVER - 1u)) /* ages saturate below NEVER */

/* ---- configuration ------------------------------------------------------ */

/* Zero an object byte by byte (a static zero object of the same type would
 * cost as much flash as the object has RAM). */
static void zero_bytes(unsigned char *p, size_t n)
{
    for (size_t i = 0u; i < n; i++) {
        p[i] = 0u;
    }
}

/* n cycles at 1 kHz -> the same duration at rate_hz, rounded up, >= 1. */
static uint16_t scale_cycles(uint16_t n_at_1khz, uint32_t rate_hz)
{
    const uint32_t v = (((uint32_t)n_at_1khz * rate_hz) + 999u) / 1000u;
    if (v == 0u) {
        return 1u;
    }
    return (v > 65534u) ? (uint16_t)65534u : (uint16_t)v;
}

ig_status ig_app_config_default(ig_app_config *cfg, const ig_robot_desc *robot, ig_app_profile profile,
                                uint32_t rate_hz)
{
    if ((cfg == NULL) || (robot == NULL) || (rate_hz < IG_APP_RATE_MIN_HZ) || (rate_hz > IG_APP_RATE_MAX_HZ) ||
        ((profile != IG_APP_PROFILE_NATIVE) && (profile != IG_APP_PROFILE_CIA402)) || (robot->n_joints == 0u) ||
        (robot->n_joints > IG_APP_MAX_JOINTS)) {
        return IG_E_ARG;
    }
    zero_bytes((unsigned char *)cfg, sizeof *cfg);
    cfg->profile = profile;
    cfg->cycle_us = 1000000u / rate_hz;
    cfg->bus.nominal_bps = 1000000u;
    cfg->bus.data_bps = 0u;
    cfg->bus.fd = false;
    cfg->max_rx_frames_per_cycle = 64u;
    cfg->diag_every_n_cycles = 10u;
    /* heartbeat at 10 Hz, at least every cycle at low rates */
    cfg->heartbeat_every_n_cycles = (uint16_t)((rate_hz >= 10u) ? (rate_hz / 10u) : 1u);
    /* a gap of up to 2 lost frames is still "OK, some lost" (P01 OKSOMELOST) */
    cfg->e2e_max_delta_counter = 3u;
    /* the monitor's own route to its safe stop (stale command, then its
     * ramp and timeout) must finish first; the app's limit is a backstop */
    cfg->safe_stop_timeout_cycles = 0u; /* set below from the monitor's */
    cfg->watchdog_timeout_ms = 100u;
    ig_monitor_config_default(&cfg->monitor, robot);
    cfg->monitor.cycle_s = 1.0f / (float)rate_hz;
    /* The monitor's defaults count cycles of its 1 kHz reference rate; the
     * durations (start-up, stop ramp, stop timeout) are kept in seconds at
     * other rates. Counts of missed frames (stale, input fault, overspeed)
     * stay counts. */
    cfg->monitor.startup_cycles = scale_cycles(cfg->monitor.startup_cycles, rate_hz);
    cfg->monitor.stop_ramp_cycles = scale_cycles(cfg->monitor.stop_ramp_cycles, rate_hz);
    cfg->monitor.stop_timeout_cycles = scale_cycles(cfg->monitor.stop_timeout_cycles, rate_hz);
    cfg->safe_stop_timeout_cycles = (uint32_t)cfg->monitor.stale_cycles + (uint32_t)cfg->monitor.input_fault_cycles +
                                    (uint32_t)cfg->monitor.stop_timeout_cycles + (rate_hz / 10u);
    /* CiA 402 defaults: nodes 1..n, 1 count per 1e-4 rad and 1 unit per
     * 1e-4 rad/s; real drives need their own scaling from the config file. */
    ig_status st = ig_cia402_config_default(&cfg->cia402, robot->n_joints, 1u, 10000.0, 10000.0);
    if (st != IG_OK) {
        return st;
    }
    cfg->cia402_xcheck.tol_abs_rad_s = 0.05f;
    cfg->cia402_xcheck.tol_rel = 0.1f;
    cfg->cia402_xcheck.dt_min_us = cfg->cycle_us / 2u;
    cfg->cycle_late_max_us = (uint32_t)cfg->monitor.stale_cycles * cfg->cycle_us;
    cfg->sync_rx = (profile == IG_APP_PROFILE_CIA402);
    cfg->sync_id = cfg->cia402.sync_id;
    cfg->cia402_xcheck.dt_max_us = 3u * cfg->cycle_us;
    return IG_OK;
}

static uint8_t div_ceil_u8(uint8_t a, uint8_t b)
{
    return (uint8_t)((a + b - 1u) / b);
}

/* Bus load of the whole cyclic traffic, against the 70 % guideline. */
static ig_status check_bus_load(const ig_app_config *cfg, ig_app_bus_load_result *res)
{
    if (ig_app_bus_load(cfg, res) != IG_OK) {
        return IG_E_CONFIG;
    }
    return (res->worst_ppm <= IG_BUSLOAD_GUIDELINE_PPM) ? IG_OK : IG_E_CONFIG;
}

/* One id (or an id range by mask): a filter and its guard. The last filter
 * slot is left to a wrapping HAL (the bus-synchronous tick adds its start
 * id); false if the list is full. */
static bool add_id(ig_app *app, ig_hal_can_filter *f, uint32_t id, uint32_t mask, ig_app_id_role role)
{
    for (uint8_t i = 0u; i < app->n_guards; i++) {
        if ((app->guard[i].id == id) && (app->guard[i].mask == mask)) {
            return true; /* already watched (e.g. the SYNC id given twice) */
        }
    }
    if (app->n_guards >= (IG_HAL_MAX_FILTERS - 1u)) {
        return false;
    }
    const uint8_t n = app->n_guards;
    f[n].id = id;
    f[n].mask = mask;
    f[n].eff = false;
    app->guard[n].id = id;
    app->guard[n].mask = mask;
    app->guard[n].role = role;
    app->guard[n].err_bits = 0u;
    app->guard[n].last_hash = 0u;
    app->guard[n].have_hash = false;
    app->guard[n].last_sync = 0u;
    app->guard[n].have_sync = false;
    app->n_guards = (uint8_t)(n + 1u);
    return true;
}

/* The ids this app sends: a frame on one of them is another node's
 * (foreign). Watched as far as filter slots remain after the inputs
 * (app->unwatched_tx counts the rest; a 7-joint CiA 402 drive set with
 * statusword PDOs uses most slots for inputs). */
static void add_own_tx(ig_app *app, ig_hal_can_filter *f, uint32_t id, uint32_t mask)
{
    if (!add_id(app, f, id, mask, IG_APP_ROLE_OWN_TX)) {
        app->unwatched_tx++;
    }
}

/* Exactly the ids this app receives (all must fit), then the ids it sends.
 * False if the inputs do not fit. */
static bool build_filters(ig_app *app, const ig_app_config *cfg, uint8_t n_joints, ig_hal_can_filter *f)
{
    bool ok = true;
    const uint32_t sff = IG_CAN_SFF_MASK;
    const uint8_t n_groups = div_ceil_u8(n_joints, IG_NATIVE_JOINTS_PER_GROUP);
    if (cfg->profile == IG_APP_PROFILE_NATIVE) {
        for (uint8_t j = 0u; j < n_joints; j++) {
            ok = add_id(app, f, IG_NATIVE_ID_JOINT_STATE_BASE + j, sff, IG_APP_ROLE_MEAS) && ok;
        }
        if (cfg->bus.fd) {
            ok = add_id(app, f, IG_NATIVE_ID_JOINT_STATES_FD, sff, IG_APP_ROLE_MEAS) && ok;
        }
    } else {
        for (uint8_t j = 0u; j < n_joints; j++) {
            ok = add_id(app, f, cfg->cia402.joint[j].tpdo_id, sff, IG_APP_ROLE_MEAS) && ok;
            if (cfg->cia402.joint[j].status_tpdo_id != 0u) {
                ok = add_id(app, f, cfg->cia402.joint[j].status_tpdo_id, sff, IG_APP_ROLE_MEAS) && ok;
            }
            if (cfg->cia402_gateway) {
                /* the controller's command */
                ok = add_id(app, f, cfg->cia402.joint[j].rpdo_id, sff, IG_APP_ROLE_CMD) && ok;
            }
        }
        if (cfg->cia402.heartbeat_consumer_ms != 0u) {
            /* every CiA 301 heartbeat 0x700..0x77F in one filter */
            ok = add_id(app, f, IG_CIA402_HEARTBEAT_BASE, 0x780u, IG_APP_ROLE_MEAS) && ok;
        }
    }
    for (uint8_t g = 0u; g < n_groups; g++) {
        ok = add_id(app, f, IG_NATIVE_ID_VEL_REQUEST_BASE + g, sff, IG_APP_ROLE_CMD) && ok;
    }
    if (cfg->bus.fd) {
        ok = add_id(app, f, IG_NATIVE_ID_VEL_REQUEST_FD, sff, IG_APP_ROLE_CMD) && ok;
        ok = add_id(app, f, IG_NATIVE_ID_CONFIG_REQUEST_FD, sff, IG_APP_ROLE_EVENT) && ok;
    }
    ok = add_id(app, f, IG_NATIVE_ID_CONFIG_REQUEST, sff, IG_APP_ROLE_EVENT) && ok;
    ok = add_id(app, f, IG_NATIVE_ID_FAULT_RESET, sff, IG_APP_ROLE_EVENT) && ok;
    if (cfg->sync_rx) {
        ok = add_id(app, f, cfg->sync_id, sff, IG_APP_ROLE_SYNC) && ok;
    }
    /* own output ids: the command first (the drives follow it); every
     * native id only the monitor sends, whichever the bus mode (a drive
     * decoder may accept either kind) */
    if (cfg->profile == IG_APP_PROFILE_CIA402) {
        for (uint8_t j = 0u; (j < n_joints) && !cfg->cia402_gateway; j++) {
            add_own_tx(app, f, cfg->cia402.joint[j].rpdo_id, sff);
        }
    }
    for (uint8_t g = 0u; g < n_groups; g++) {
        add_own_tx(app, f, IG_NATIVE_ID_VEL_CLAMPED_BASE + g, sff);
    }
    add_own_tx(app, f, IG_NATIVE_ID_VEL_CLAMPED_FD, sff);
    add_own_tx(app, f, IG_NATIVE_ID_STATUS, sff);
    add_own_tx(app, f, IG_NATIVE_ID_HEARTBEAT_BASE, sff);
    add_own_tx(app, f, IG_NATIVE_ID_CONFIG_ACK, sff);
    add_own_tx(app, f, IG_NATIVE_ID_CONFIG_ACK_FD, sff);
    add_own_tx(app, f, IG_NATIVE_ID_DIAG_POINT_BASE, 0x7FCu); /* DIAG_POINT 0x140..0x143 in one filter */
    add_own_tx(app, f, IG_NATIVE_ID_DIAG_FORCES, sff);
    add_own_tx(app, f, IG_NATIVE_ID_DIAG_FD, sff);
    return ok;
}

ig_status ig_app_init(ig_app *app, const ig_app_config *cfg, const ig_hal *hal)
{
    if (app == NULL) {
        return IG_E_ARG;
    }
    if ((cfg == NULL) || (hal == NULL) || (cfg->monitor.robot == NULL)) {
        app->init_error = IG_APP_INIT_ARG;
        return IG_E_ARG;
    }
    zero_bytes((unsigned char *)app, sizeof *app);
    app->init_error = IG_APP_INIT_PARAM;
    const ig_robot_desc *robot = cfg->monitor.robot;
    if ((robot->n_joints == 0u) || (robot->n_joints > IG_APP_MAX_JOINTS) || (robot->n_points > IG_APP_MAX_POINTS) ||
        ((cfg->profile != IG_APP_PROFILE_NATIVE) && (cfg->profile != IG_APP_PROFILE_CIA402)) ||
        (cfg->cycle_us < 250u) || (cfg->cycle_us > 100000u) || (cfg->max_rx_frames_per_cycle == 0u) ||
        (cfg->max_rx_frames_per_cycle > IG_APP_MAX_RX_BUDGET) || (cfg->e2e_max_delta_counter == 0u) ||
        (cfg->e2e_max_delta_counter > IG_E2E_COUNTER_MAX) || (cfg->safe_stop_timeout_cycles == 0u) ||
        ((cfg->watchdog_timeout_ms != 0u) && ((cfg->watchdog_timeout_ms * 1000u) <= cfg->cycle_us)) ||
        (cfg->bus.fd && (cfg->bus.data_bps < cfg->bus.nominal_bps))) {
        return IG_E_CONFIG;
    }
    /* the monitor's cycle must be the loop's: its latency allowance and
     * consistency checks integrate over it */
    const float cycle_s = (float)cfg->cycle_us * 1e-6f;
    if (ig_fabs_f(cfg->monitor.cycle_s - cycle_s) > (1e-3f * cycle_s)) {
        app->init_error = IG_APP_INIT_CYCLE_MISMATCH;
        return IG_E_CONFIG;
    }
    if (cfg->profile == IG_APP_PROFILE_CIA402) {
        if ((ig_cia402_config_check(&cfg->cia402) != IG_OK) || (cfg->cia402.n_joints != robot->n_joints) ||
            (cfg->cia402_xcheck.dt_min_us == 0u) || (cfg->cia402_xcheck.dt_max_us < cfg->cia402_xcheck.dt_min_us) ||
            !(cfg->cia402_xcheck.tol_abs_rad_s >= 0.0f) || !(cfg->cia402_xcheck.tol_rel >= 0.0f)) {
            app->init_error = IG_APP_INIT_CIA402;
            return IG_E_CONFIG;
        }
    }
    app->n_joints = robot->n_joints;
    app->n_points = robot->n_points;
    /* the monitor first: a refused field is named before the bus load is
     * judged (the load depends on the point mask) */
    ig_status st = ig_monitor_init(&app->monitor, &cfg->monitor);
    if (st != IG_OK) {
        app->init_error = IG_APP_INIT_MONITOR;
        return st;
    }
    ig_app_bus_load_result load;
    load.worst_ppm = 0u;
    const ig_status lst = check_bus_load(cfg, &load);
    app->bus_load_ppm = load.worst_ppm;
    if (lst != IG_OK) {
        app->init_error = IG_APP_INIT_BUS_LOAD;
        return IG_E_CONFIG;
    }
    ig_native_tx_init(&app->native_tx);
    if (ig_native_rx_init(&app->native_rx, cfg->e2e_max_delta_counter) != IG_OK) {
        return IG_E_CONFIG;
    }
    for (uint8_t j = 0u; j < IG_APP_MAX_JOINTS; j++) {
        ig_cia402_xcheck_init(&app->xcheck[j]);
    }
    ig_drive_sup_init(&app->drive_sup, (cfg->profile == IG_APP_PROFILE_CIA402) ? &cfg->cia402 : NULL, cfg->cycle_us,
                      cfg->monitor.stale_cycles);
    ig_monitor_inputs_clear(&app->in);
    app->cfg = cfg;
    app->hal = hal;
    app->bus_state = IG_HAL_BUS_ACTIVE;
    app->last_config_result = IG_NATIVE_CFG_NONE;
    if (robot->has_tool) {
        app->applied_payload.mass_kg = (float)robot->tool.mass_kg;
    }
    ig_hal_can_filter filters[IG_HAL_MAX_FILTERS];
    if (!build_filters(app, cfg, app->n_joints, filters) || (cfg->sync_rx && (cfg->sync_id > IG_CAN_SFF_MASK))) {
        app->init_error = IG_APP_INIT_HAL;
        return IG_E_CONFIG;
    }
    st = ig_hal_can_set_filters(hal, filters, app->n_guards);
    if ((st != IG_OK) && (st != IG_E_UNSUPPORTED)) {
        app->init_error = IG_APP_INIT_HAL;
        return IG_E_IO;
    }
    ig_hal_can_status cs;
    if (ig_hal_can_get_status(hal, &cs) == IG_OK) {
        if (cfg->bus.fd && !cs.fd_enabled) {
            app->init_error = IG_APP_INIT_FD_UNAVAILABLE;
            return IG_E_CONFIG;
        }
        app->bus_state = cs.state;
        app->hal_rx_overflows_seen = cs.rx_overflows;
    }
    if (cfg->watchdog_timeout_ms != 0u) {
        st = ig_hal_watchdog_start(hal, cfg->watchdog_timeout_ms);
        if (st == IG_OK) {
            app->watchdog_running = true;
        } else if (st != IG_E_UNSUPPORTED) {
            app->init_error = IG_APP_INIT_HAL;
            return IG_E_IO;
        } else {
            /* no watchdog on this backend: recorded by watchdog_running */
        }
    }
    app->stop_asserted = true;
    (void)ig_hal_stop_output_set(hal, true);
    app->init_error = IG_APP_INIT_OK;
    return IG_OK;
}

static void note_lateness(ig_app *app, uint64_t late_us)
{
    const uint32_t late = (late_us > (uint64_t)UINT32_MAX) ? UINT32_MAX : (uint32_t)late_us;
    if (late > app->counters.max_late_us) {
        app->counters.max_late_us = late;
    }
    if ((app->cfg->cycle_late_max_us != 0u) && (late > app->cfg->cycle_late_max_us)) {
        app->cycle_break_pending = true;
        app->counters.cycle_breaks++;
    }
}

void ig_app_note_tick(ig_app *app, const ig_hal_tick *tick)
{
    if ((app == NULL) || (tick == NULL) || (app->cfg == NULL)) {
        return;
    }
    app->counters.overruns += tick->missed;
    app->tick_noted = true;
    /* the deadline this cycle belongs to vs when it started */
    note_lateness(app, (tick->woke_us > tick->deadline_us) ? (tick->woke_us - tick->deadline_us) : 0u);
}

void ig_app_note_restart(ig_app *app)
{
    if ((app != NULL) && (app->init_error == IG_APP_INIT_OK)) {
        ig_monitor_note_restart(&app->monitor);
    }
}

/* Callers that do not report ticks: the gap between two cycles on the HAL
 * clock (lockstep: the simulated bus clock; a stalled monitor misses its
 * cycles and the gap shows it). */
static void check_cycle_gap(ig_app *app)
{
    const uint64_t now = ig_hal_now_us(app->hal);
    if (!app->tick_noted && (now != 0u)) {
        if (app->have_last_cycle_us && (now > app->last_cycle_us)) {
            const uint64_t gap = now - app->last_cycle_us;
            note_lateness(app, (gap > (uint64_t)app->cfg->cycle_us) ? (gap - (uint64_t)app->cfg->cycle_us) : 0u);
        }
        app->last_cycle_us = now;
        app->have_last_cycle_us = true;
    }
}

/* ---- receive ------------------------------------------------------------ */

static void age_inputs(ig_app *app)
{
    for (uint8_t j = 0u; j < IG_APP_MAX_JOINTS; j++) {
        if ((app->in.meas_age_cycles[j] != IG_MONITOR_AGE_NEVER) && (app->in.meas_age_cycles[j] < IG_APP_AGE_MAX)) {
            app->in.meas_age_cycles[j]++;
        }
        if ((app->in.cmd_age_cycles[j] != IG_MONITOR_AGE_NEVER) && (app->in.cmd_age_cycles[j] < IG_APP_AGE_MAX)) {
            app->in.cmd_age_cycles[j]++;
        }
    }
    app->in.payload_request = false;
    app->in.fault_reset_request = false;
    app->in.cycle_break = false;
    app->in.cmd_second_sender = false;
    app->in.meas_second_sender = false;
    app->in.foreign_tx = false;
}

/* ---- integrity (see the header) ------------------------------------------ */

static uint32_t frame_hash(const ig_can_frame *f)
{
    uint32_t h = 2166136261u;
    for (uint8_t i = 0u; (i < f->len) && (i < IG_CAN_MAX_DATA); i++) {
        h = (h ^ (uint32_t)f->data[i]) * 16777619u;
    }
    return (h ^ f->len) * 16777619u;
}

static uint32_t popcount32(uint32_t x)
{
    uint32_t c = 0u;
    for (uint32_t k = 0u; k < 32u; k++) {
        c += (x >> k) & 1u;
    }
    return c;
}

static ig_app_id_guard *guard_of(ig_app *app, uint32_t id)
{
    for (uint8_t i = 0u; i < app->n_guards; i++) {
        if ((id & app->guard[i].mask) == (app->guard[i].id & app->guard[i].mask)) {
            return &app->guard[i];
        }
    }
    return NULL;
}

static void second_sender(ig_app *app, const ig_app_id_guard *g)
{
    app->counters.rx_second_sender++;
    if (g->role == IG_APP_ROLE_MEAS) {
        app->in.meas_second_sender = true;
    } else {
        app->in.cmd_second_sender = true;
    }
}

/* One decoded native frame's E2E verdict (st, e2e) on its id's guard. */
static void integrity_note(ig_app *app, const ig_can_frame *f, ig_status st, ig_e2e_status e2e)
{
    ig_app_id_guard *g = guard_of(app, f->id);
    if ((g == NULL) || (g->role == IG_APP_ROLE_OWN_TX) || (g->role == IG_APP_ROLE_SYNC)) {
        return;
    }
    const bool accepted = (st == IG_OK) || ((st == IG_E_SEQUENCE) && (e2e == IG_E2E_INITIAL));
    if (accepted) {
        g->err_bits <<= 1u;
        g->last_hash = frame_hash(f);
        g->have_hash = true;
    } else if ((st == IG_E_SEQUENCE) && (e2e == IG_E2E_REPEATED)) {
        /* same counter: an identical frame is CAN's double reception; other
         * bytes under the same counter come from another sender */
        if (g->have_hash && (frame_hash(f) != g->last_hash)) {
            second_sender(app, g);
        }
        g->err_bits <<= 1u;
    } else if ((st == IG_E_SEQUENCE) && (e2e == IG_E2E_WRONGSEQUENCE)) {
        g->err_bits = (g->err_bits << 1u) | 1u;
        if (popcount32(g->err_bits) > IG_APP_SEQ_ERRORS_MAX) {
            second_sender(app, g);
        }
    } else {
        /* CRC, length, range: counted by the caller; not a sender's signature */
    }
    /* the window is the 32 bits of err_bits: the last
     * IG_APP_SEQ_WINDOW_FRAMES (= 32) frames of this id */
}

static void count_decode_error(ig_app *app, ig_status st)
{
    switch (st) {
    case IG_E_FORMAT:
        app->counters.rx_bad_length++;
        break;
    case IG_E_CRC:
        app->counters.rx_bad_crc++;
        break;
    case IG_E_SEQUENCE:
        app->counters.rx_bad_sequence++;
        break;
    case IG_E_RANGE:
    case IG_E_NONFINITE:
        app->counters.rx_out_of_range++;
        break;
    case IG_NATIVE_NOT_MINE:
        app->counters.rx_unknown_id++;
        break;
    default:
        app->counters.rx_out_of_range++;
        break;
    }
}

static void apply_payload_request(ig_app *app, const ig_native_config_request *req, bool fd)
{
    app->config_request_seen = true;
    app->config_request_fd = fd;
    app->config_request = *req;
    app->in.payload_request = true;
    app->in.payload.mass_kg = req->payload.mass_kg;
    for (uint8_t k = 0u; k < 3u; k++) {
        app->in.payload.com_m[k] = req->payload.com_m[k];
    }
    for (uint8_t k = 0u; k < 6u; k++) {
        app->in.payload.inertia_kgm2[k] = req->payload.has_inertia ? req->payload.inertia_kgm2[k] : 0.0f;
    }
}

static void apply_vel_group(ig_app *app, const ig_native_vel_group *g)
{
    for (uint8_t k = 0u; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
        const uint32_t j = ((uint32_t)g->group * IG_NATIVE_JOINTS_PER_GROUP) + k;
        if (j < app->n_joints) {
            app->in.dq_cmd_rad_s[j] = g->dq_rad_s[k];
            app->in.cmd_age_cycles[j] = 0u;
        }
    }
}

/* One value with two native frame kinds (classic per joint/group and FD
 * for all joints): a correct sender uses one. Both accepted within
 * stale_cycles of each other means two senders. which: 0 measured data,
 * 1 command; fd: the kind just accepted. */
static void note_source(ig_app *app, uint8_t which, bool fd)
{
    ig_app_source *src = &app->source[which];
    const uint32_t win = (uint32_t)app->cfg->monitor.stale_cycles;
    if (fd) {
        src->fd_cycle = app->cycle;
        src->have_fd = true;
    } else {
        src->classic_cycle = app->cycle;
        src->have_classic = true;
    }
    if (src->have_fd && src->have_classic) {
        const uint32_t d = fd ? (app->cycle - src->classic_cycle) : (app->cycle - src->fd_cycle);
        if (d <= win) {
            app->counters.rx_second_sender++;
            if (which == 0u) {
                app->in.meas_second_sender = true;
            } else {
                app->in.cmd_second_sender = true;
            }
        }
    }
}

static void handle_native(ig_app *app, const ig_can_frame *f)
{
    ig_native_msg m;
    const ig_status st = ig_native_decode(&app->native_rx, f, &m);
    integrity_note(app, f, st, app->native_rx.last_e2e);
    if ((st == IG_OK) && (app->native_rx.last_e2e == IG_E2E_INITIAL)) {
        app->counters.rx_first_used++; /* an event id's first frame (ig_native.h) */
    }
    if (st != IG_OK) {
        count_decode_error(app, st);
        return;
    }
    switch (m.kind) {
    case IG_NATIVE_MSG_JOINT_STATE:
        note_source(app, 0u, false);
        if ((app->cfg->profile == IG_APP_PROFILE_NATIVE) && (m.joint_state.joint < app->n_joints)) {
            app->in.q_rad[m.joint_state.joint] = m.joint_state.q_rad;
            app->in.dq_rad_s[m.joint_state.joint] = m.joint_state.dq_rad_s;
            app->in.meas_age_cycles[m.joint_state.joint] = 0u;
        } else {
            app->counters.rx_unknown_id++;
        }
        break;
    case IG_NATIVE_MSG_JOINT_STATES_FD:
        note_source(app, 0u, true);
        if ((app->cfg->profile == IG_APP_PROFILE_NATIVE) && (m.joint_states.n_joints == app->n_joints)) {
            for (uint8_t j = 0u; j < app->n_joints; j++) {
                app->in.q_rad[j] = m.joint_states.q_rad[j];
                app->in.dq_rad_s[j] = m.joint_states.dq_rad_s[j];
                app->in.meas_age_cycles[j] = 0u;
            }
        } else {
            app->counters.rx_out_of_range++; /* joint count does not match the robot */
        }
        break;
    case IG_NATIVE_MSG_VEL_REQUEST:
        note_source(app, 1u, false);
        if (!app->forced_stop) {
            apply_vel_group(app, &m.vel_group);
        }
        break;
    case IG_NATIVE_MSG_VEL_REQUEST_FD:
        note_source(app, 1u, true);
        if (m.vel_all.n_joints != app->n_joints) {
            app->counters.rx_out_of_range++;
        } else if (!app->forced_stop) {
            for (uint8_t j = 0u; j < app->n_joints; j++) {
                app->in.dq_cmd_rad_s[j] = m.vel_all.dq_rad_s[j];
                app->in.cmd_age_cycles[j] = 0u;
            }
        } else {
            /* forced stop: requests are no longer applied */
        }
        break;
    case IG_NATIVE_MSG_CONFIG_REQUEST:
        apply_payload_request(app, &m.config_request, false);
        break;
    case IG_NATIVE_MSG_CONFIG_REQUEST_FD:
        apply_payload_request(app, &m.config_request, true);
        break;
    case IG_NATIVE_MSG_FAULT_RESET:
        app->in.fault_reset_request = true;
        break;
    default:
        /* a native frame the monitor only sends (status, clamped, diag,
         * acks, heartbeats): not an input, ignored like an unknown id */
        app->counters.rx_unknown_id++;
        break;
    }
}

/* Gateway: the controller's target-velocity RPDO is the command (drive
 * units -> rad/s with the joint's scaling). True if f was one. */
static bool handle_gateway_command(ig_app *app, const ig_can_frame *f)
{
    uint8_t j = 0u;
    float dq = 0.0f;
    const ig_status st = ig_cia402_decode_target_velocity(&app->cfg->cia402, f, &j, &dq);
    if (st == IG_E_UNSUPPORTED) {
        return false;
    }
    if ((st != IG_OK) || (j >= app->n_joints)) {
        count_decode_error(app, (st == IG_OK) ? IG_E_RANGE : st);
    } else if (!app->forced_stop) {
        app->in.dq_cmd_rad_s[j] = dq;
        app->in.cmd_age_cycles[j] = 0u;
    } else {
        /* forced stop: requests are no longer applied */
    }
    return true;
}

static void handle_cia402(ig_app *app, const ig_can_frame *f)
{
    if (ig_drive_sup_frame(&app->drive_sup, f)) {
        return; /* heartbeat or statusword: supervision only */
    }
    ig_cia402_joint_sample s;
    const ig_status st = ig_cia402_decode_tpdo(&app->cfg->cia402, f, &s);
    if ((st == IG_E_UNSUPPORTED) && app->cfg->cia402_gateway && handle_gateway_command(app, f)) {
        return;
    }
    if (st == IG_E_UNSUPPORTED) {
        handle_native(app, f); /* requests, config and resets are native */
        return;
    }
    if ((st != IG_OK) || (s.joint >= app->n_joints)) {
        count_decode_error(app, (st == IG_OK) ? IG_E_RANGE : st);
        return;
    }
    ig_app_id_guard *g = guard_of(app, f->id);
    if ((g != NULL) && (app->sync_count > 0u)) {
        /* one TPDO per drive per SYNC: a second one in the same SYNC period
         * with other bytes is another sender (an identical one: a double
         * reception, ignored) */
        const uint32_t h = frame_hash(f);
        if (g->have_sync && (g->last_sync == app->sync_count)) {
            if (g->have_hash && (h != g->last_hash)) {
                second_sender(app, g);
            }
            return; /* not a new sample */
        }
        g->have_sync = true;
        g->last_sync = app->sync_count;
        g->last_hash = h;
        g->have_hash = true;
    }
    /* The sample's time is the SYNC it answers, not its reception: the
     * drives sample at the SYNC; wall-clock arrival (bursts on a fast host,
     * UML's scheduling with bus-synchronous pacing) says nothing about the
     * interval between two samples. Without SYNCs seen: the app's cycle. */
    s.rx_time_us = (uint64_t)((app->sync_count > 0u) ? app->sync_count : app->cycle) * (uint64_t)app->cfg->cycle_us;
    app->counters.xcheck_done++;
    const ig_status xc = ig_cia402_xcheck_update(&app->xcheck[s.joint], &app->cfg->cia402.joint[s.joint],
                                                 &app->cfg->cia402_xcheck, &s, NULL);
    if (xc == IG_E_RANGE) {
        /* velocity disagrees with the change of position: not applied */
        app->counters.rx_out_of_range++;
        return;
    }
    if (!ig_drive_sup_ready(&app->drive_sup, s.joint)) {
        /* a drive not Operational, faulted or silent: its data is not used */
        app->counters.rx_drive_not_ready++;
        return;
    }
    app->in.q_rad[s.joint] = s.q_rad;
    app->in.dq_rad_s[s.joint] = s.dq_rad_s;
    app->in.meas_age_cycles[s.joint] = 0u;
}

static void handle_error_frame(ig_app *app, const ig_can_frame *f)
{
    app->counters.rx_error_frames++;
    const ig_hal_bus_state before = app->bus_state;
    app->bus_state = ig_hal_bus_state_from_error_frame(f, before);
    if ((app->bus_state == IG_HAL_BUS_OFF) && (before != IG_HAL_BUS_OFF)) {
        app->counters.bus_off_events++;
        app->bus_off_latched = true;
    }
}

static void receive_all(ig_app *app)
{
    uint16_t n = 0u;
    for (; n < app->cfg->max_rx_frames_per_cycle; n++) {
        ig_can_frame f;
        const ig_status st = ig_hal_can_receive(app->hal, &f);
        if (st != IG_OK) {
            break;
        }
        const ig_app_id_guard *g = guard_of(app, f.id);
        const bool sff = (f.flags & (IG_CAN_FLAG_ERR | IG_CAN_FLAG_EFF)) == 0u;
        if ((f.flags & IG_CAN_FLAG_ERR) != 0u) {
            handle_error_frame(app, &f);
        } else if (sff && (g != NULL) && (g->role == IG_APP_ROLE_OWN_TX)) {
            /* another node on an id only this node sends */
            app->counters.rx_frames++;
            app->counters.rx_foreign_tx++;
            app->in.foreign_tx = true;
        } else if (sff && (g != NULL) && (g->role == IG_APP_ROLE_SYNC)) {
            app->counters.rx_frames++;
            if ((f.len <= 1u) && ((f.flags & (IG_CAN_FLAG_FD | IG_CAN_FLAG_RTR)) == 0u)) {
                app->counters.rx_sync++;
                app->sync_count++;
            } else {
                /* CiA 301: a SYNC has 0 or 1 data byte; anything else on
                 * the id is malformed, counted and never acted on */
                app->counters.rx_bad_sync++;
                app->counters.rx_bad_length++;
            }
        } else {
            app->counters.rx_frames++;
            if (app->cfg->profile == IG_APP_PROFILE_CIA402) {
                handle_cia402(app, &f);
            } else {
                handle_native(app, &f);
            }
        }
    }
    if (n >= app->cfg->max_rx_frames_per_cycle) {
        app->counters.rx_budget_hits++;
    }
    ig_native_rx_cycle_end(&app->native_rx);
    ig_hal_can_status cs;
    if (ig_hal_can_get_status(app->hal, &cs) == IG_OK) {
        /* the backend tracks the controller (from the same error frames on
         * Linux, from its registers on an MCU): its state is the current one */
        app->bus_state = cs.state;
        if ((cs.state >= IG_HAL_BUS_OFF) && !app->bus_off_latched) {
            app->bus_off_latched = true;
            app->counters.bus_off_events++;
        }
        app->counters.rx_overflows += cs.rx_overflows - app->hal_rx_overflows_seen;
        app->hal_rx_overflows_seen = cs.rx_overflows;
    }
}

/* ---- transmit ----------------------------------------------------------- */

static bool send_frame(ig_app *app, ig_can_frame *f, bool as_fd)
{
    if (as_fd) {
        f->flags |= (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
    }
    const ig_status st = ig_hal_can_send(app->hal, f);
    if (st == IG_OK) {
        app->counters.tx_frames++;
        return true;
    }
    if (st == IG_E_FULL) {
        app->counters.tx_full++;
    } else {
        app->counters.tx_errors++;
    }
    return false;
}

/* The clamped command; true if every frame of it was queued. */
static bool send_command(ig_app *app)
{
    bool ok = true;
    const uint8_t n = app->n_joints;
    ig_can_frame f;
    if (app->cfg->profile == IG_APP_PROFILE_CIA402) {
        for (uint8_t j = 0u; j < n; j++) {
            if (ig_cia402_encode_target_velocity(&app->cfg->cia402, j, app->out.dq_out_rad_s[j], &f) == IG_OK) {
                ok = send_frame(app, &f, false) && ok;
            } else {
                ok = false;
                app->counters.tx_errors++;
            }
        }
    } else if (app->cfg->bus.fd) {
        ig_native_vel_all v;
        v.cycle_tag = app->cmd_cycle_tag;
        v.n_joints = n;
        for (uint8_t j = 0u; j < IG_NATIVE_MAX_JOINTS; j++) {
            v.dq_rad_s[j] = (j < n) ? app->out.dq_out_rad_s[j] : 0.0f;
        }
        if (ig_native_encode_vel_clamped_fd(&app->native_tx, &v, &f) == IG_OK) {
            ok = send_frame(app, &f, true);
        } else {
            ok = false;
            app->counters.tx_errors++;
        }
    } else {
        for (uint8_t g = 0u; g < div_ceil_u8(n, IG_NATIVE_JOINTS_PER_GROUP); g++) {
            ig_native_vel_group v;
            v.group = g;
            v.cycle_tag = app->cmd_cycle_tag;
            for (uint8_t k = 0u; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
                const uint32_t j = ((uint32_t)g * IG_NATIVE_JOINTS_PER_GROUP) + k;
                v.dq_rad_s[k] = (j < n) ? app->out.dq_out_rad_s[j] : 0.0f;
            }
            if (ig_native_encode_vel_clamped(&app->native_tx, &v, &f) == IG_OK) {
                ok = send_frame(app, &f, false) && ok;
            } else {
                ok = false;
                app->counters.tx_errors++;
            }
        }
    }
    app->cmd_cycle_tag = (uint8_t)((app->cmd_cycle_tag + 1u) & 0x0Fu);
    return ok;
}

static void send_status(ig_app *app)
{
    ig_native_status s;
    s.state = (uint8_t)app->out.state;
    s.stop_output = app->stop_asserted;
    s.stop_category = (uint8_t)app->out.stop_category;
    s.standstill = app->out.standstill;
    s.alpha = ig_fmin_f(ig_fmax_f(app->out.alpha, 0.0f), 1.0f);
    s.limiting_point = app->out.limiting_point;
    s.limiting_region = app->out.limiting_region;
    s.fault_code = (uint8_t)app->out.fault;
    s.inputs_valid = app->out.inputs_valid;
    s.payload_status = (uint8_t)app->out.payload_status;
    s.startup_reason = (uint8_t)app->out.startup_reason;
    ig_can_frame f;
    if (ig_native_encode_status(&app->native_tx, &s, &f) == IG_OK) {
        (void)send_frame(app, &f, app->cfg->bus.fd);
    } else {
        app->counters.tx_errors++;
    }
}

static float nonneg_finite(float v)
{
    return (ig_isfinite_f(v) && (v > 0.0f)) ? v : 0.0f;
}

static void send_diagnostics(ig_app *app)
{
    ig_can_frame f;
    if (app->cfg->bus.fd) {
        ig_native_diag_all d;
        d.n_points = app->n_points;
        for (uint8_t p = 0u; p < IG_NATIVE_MAX_POINTS; p++) {
            const ig_monitor_point_out *po = &app->out.point[p];
            const bool on = (p < app->n_points) && po->monitored;
            d.limiting_region[p] = (int8_t)(on ? po->limiting_region : -1);
            d.reflected_mass_kg[p] = on ? nonneg_finite(po->reflected_mass_kg) : 0.0f;
            d.speed_m_s[p] = on ? nonneg_finite(po->impact_speed_m_s) : 0.0f;
            d.allowed_speed_m_s[p] = on ? nonneg_finite(po->v_allowed_m_s) : 0.0f;
        }
        for (uint8_t r = 0u; r < IG_NATIVE_REGIONS; r++) {
            d.force_N[r] = nonneg_finite(app->out.predicted_force_N[r]);
        }
        if (ig_native_encode_diag_fd(&app->native_tx, &d, &f) == IG_OK) {
            (void)send_frame(app, &f, true);
        } else {
            app->counters.tx_errors++;
        }
        return;
    }
    for (uint8_t p = 0u; p < app->n_points; p++) {
        const ig_monitor_point_out *po = &app->out.point[p];
        if (!po->monitored) {
            continue;
        }
        ig_native_diag_point d;
        d.point = p;
        d.limiting_region = po->limiting_region;
        d.reflected_mass_kg = nonneg_finite(po->reflected_mass_kg);
        d.speed_m_s = nonneg_finite(po->impact_speed_m_s);
        d.allowed_speed_m_s = nonneg_finite(po->v_allowed_m_s);
        if (ig_native_encode_diag_point(&app->native_tx, &d, &f) == IG_OK) {
            (void)send_frame(app, &f, false);
        } else {
            app->counters.tx_errors++;
        }
    }
    ig_native_diag_forces df;
    for (uint8_t r = 0u; r < IG_NATIVE_REGIONS; r++) {
        df.force_N[r] = nonneg_finite(app->out.predicted_force_N[r]);
    }
    if (ig_native_encode_diag_forces(&app->native_tx, &df, &f) == IG_OK) {
        (void)send_frame(app, &f, false);
    } else {
        app->counters.tx_errors++;
    }
}

static void send_heartbeat(ig_app *app)
{
    ig_native_heartbeat hb;
    hb.node = 0u;
    hb.node_state = (uint8_t)app->out.state;
    hb.uptime_ms = app->uptime_ms;
    ig_can_frame f;
    if (ig_native_encode_heartbeat(&app->native_tx, &hb, &f) == IG_OK) {
        (void)send_frame(app, &f, app->cfg->bus.fd);
    } else {
        app->counters.tx_errors++;
    }
}

static void send_config_ack(ig_app *app)
{
    ig_native_config_result res = IG_NATIVE_CFG_REFUSED_RANGE;
    switch (app->out.payload_status) {
    case IG_MONITOR_PAYLOAD_APPLIED:
        res = IG_NATIVE_CFG_APPLIED;
        app->applied_payload = app->config_request.payload;
        break;
    case IG_MONITOR_PAYLOAD_REFUSED_MOVING:
        res = IG_NATIVE_CFG_REFUSED_MOVING;
        break;
    default:
        /* REFUSED_RANGE, or no verdict at all: report a refusal */
        res = IG_NATIVE_CFG_REFUSED_RANGE;
        break;
    }
    app->last_config_result = res;
    ig_native_config_ack ack;
    ack.tag = app->config_request_fd ? app->config_request.tag : 0u;
    ack.result = res;
    ack.applied = app->applied_payload;
    if (!app->config_request_fd) {
        /* classic acks carry a point mass only */
        ack.applied.has_inertia = false;
        for (uint8_t k = 0u; k < 6u; k++) {
            ack.applied.inertia_kgm2[k] = 0.0f;
        }
    }
    ig_can_frame f;
    if (ig_native_encode_config_ack(&app->native_tx, &ack, app->config_request_fd, &f) == IG_OK) {
        (void)send_frame(app, &f, app->config_request_fd);
    } else {
        app->counters.tx_errors++;
    }
}

/* ---- the cycle ------------------------------------------------------------ */

void ig_app_cycle(ig_app *app)
{
    if ((app == NULL) || (app->cfg == NULL) || (app->init_error != IG_APP_INIT_OK)) {
        return;
    }
    const ig_app_config *cfg = app->cfg;
    app->cycle++;
    app->counters.cycles++;
    /* uptime in 32-bit steps (no 64-bit division in freestanding builds) */
    app->uptime_rem_us += cfg->cycle_us;
    if (app->uptime_ms <= (UINT32_MAX - (app->uptime_rem_us / 1000u))) {
        app->uptime_ms += app->uptime_rem_us / 1000u;
    } else {
        app->uptime_ms = UINT32_MAX;
    }
    app->uptime_rem_us %= 1000u;
    app->config_request_seen = false;

    age_inputs(app);
    check_cycle_gap(app);
    if (app->cycle_break_pending) {
        app->in.cycle_break = true;
        app->cycle_break_pending = false;
    }
    receive_all(app);
    if (cfg->profile == IG_APP_PROFILE_CIA402) {
        ig_drive_sup_cycle(&app->drive_sup);
        app->in.external_fault = ig_drive_sup_fault(&app->drive_sup);
    }

    /* a fault reset at an active bus clears the app's own latches */
    if (app->in.fault_reset_request && (app->bus_state < IG_HAL_BUS_OFF) && !app->forced_stop) {
        app->bus_off_latched = false;
        app->stop_mismatch_latched = false;
    }
    if (app->forced_stop) {
        app->forced_stop_cycles++;
    }
    /* Forced stop, bus-off and a failed stop output: the command is
     * withdrawn, so the monitor sees it go stale, ramps the output to zero
     * and ends in its safe stop (CMD_STALE) by its own rules. */
    if (app->forced_stop || app->bus_off_latched || app->stop_mismatch_latched) {
        for (uint8_t j = 0u; j < IG_APP_MAX_JOINTS; j++) {
            app->in.dq_cmd_rad_s[j] = 0.0f;
            app->in.cmd_age_cycles[j] = IG_APP_AGE_MAX;
        }
        app->in.payload_request = false;
    }

    ig_monitor_step(&app->monitor, &app->in, &app->out);

    bool stop = app->out.stop_output || app->bus_off_latched || app->stop_mismatch_latched || ig_assert_failed();
    if (app->forced_stop && (app->out.standstill || (app->forced_stop_cycles >= cfg->safe_stop_timeout_cycles))) {
        stop = true; /* a forced stop ends with the output asserted */
    }
    app->stop_asserted = stop;
    (void)ig_hal_stop_output_set(app->hal, stop);
    bool read_back = false;
    if (ig_hal_stop_output_read(app->hal, &read_back) == IG_OK) {
        if (read_back != stop) {
            /* the output stage does not do what it is told: assert it
             * (again) now and withdraw the command from the next cycle */
            app->counters.stop_output_mismatch++;
            app->stop_mismatch_latched = true;
            app->stop_asserted = true;
            (void)ig_hal_stop_output_set(app->hal, true);
        }
    }

    bool complete = send_command(app);
    send_status(app);
    if (app->config_request_seen) {
        send_config_ack(app);
    }
    if ((cfg->heartbeat_every_n_cycles != 0u) && ((app->cycle % cfg->heartbeat_every_n_cycles) == 0u)) {
        send_heartbeat(app);
    }
    if ((cfg->diag_every_n_cycles != 0u) && ((app->cycle % cfg->diag_every_n_cycles) == 0u)) {
        send_diagnostics(app);
    }

    /* complete: the step ran and the command went out (or cannot, the bus
     * being off, which the stop output already covers) */
    complete = (complete || app->bus_off_latched) && !ig_assert_failed();
    if (complete && app->watchdog_running) {
        if (ig_hal_watchdog_kick(app->hal) == IG_OK) {
            app->counters.watchdog_kicks++;
        }
    }
}

void ig_app_request_safe_stop(ig_app *app)
{
    if (app != NULL) {
        app->forced_stop = true;
    }
}

bool ig_app_safe_stop_complete(const ig_app *app)
{
    if ((app == NULL) || !app->forced_stop || !app->stop_asserted) {
        return false;
    }
    /* START_UP and FAULT keep the stop output asserted and command zero:
     * nothing is moving under the monitor's control any more */
    const bool held = (app->out.state == IG_MONITOR_START_UP) || (app->out.state == IG_MONITOR_FAULT);
    return app->out.standstill || held || (app->forced_stop_cycles >= app->cfg->safe_stop_timeout_cycles);
}

bool ig_app_at_standstill(const ig_app *app)
{
    return (app != NULL) && app->out.standstill;
}

const ig_monitor_outputs *ig_app_outputs(const ig_app *app)
{
    return (app == NULL) ? NULL : &app->out;
}

const ig_monitor_inputs *ig_app_inputs(const ig_app *app)
{
    return (app == NULL) ? NULL : &app->in;
}

const ig_app_counters *ig_app_get_counters(const ig_app *app)
{
    return (app == NULL) ? NULL : &app->counters;
}

bool ig_app_stop_asserted(const ig_app *app)
{
    return (app == NULL) || app->stop_asserted;
}
