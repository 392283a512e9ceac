/* ig-proto-encode: frames made by the C codecs, for checking the DBC.
 *
 *   ig-proto-encode LOG EXPECT [N]
 *
 * LOG gets a candump log ("(sec.usec) vcan0 ID#DATA", FD as "ID##1DATA") of
 * N (default 40) frames per native message kind (edge values first, then
 * seeded random ones) and of the default CiA 402 PDOs; EXPECT gets one line
 * per frame: "index NAME Sig=value ...", the values the C code meant (its
 * own decode of the frame, in DBC raw-equivalent physical units: "none"
 * indices as 15, booleans as 0/1). Host tool (stdio). Exit 2 on bad
 * arguments, 1 if a codec refused a value it should accept. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_cia402.h"
#include "firmware/protocol/ig_native.h"

static FILE *g_log;
static FILE *g_exp;
static unsigned g_index;
static uint64_t g_rng = 0x9E3779B97F4A7C15ull;
static int g_fail;

static uint64_t rnd(void)
{
    g_rng ^= g_rng >> 12;
    g_rng ^= g_rng << 25;
    g_rng ^= g_rng >> 27;
    return g_rng * 2685821657736338717ull;
}

static double uni(double lo, double hi)
{
    return lo + (hi - lo) * ((double)(rnd() >> 11) / 9007199254740992.0);
}

static void log_frame(const ig_can_frame *f)
{
    fprintf(g_log, "(%010u.%06u) vcan0 %03X%s", 1700000000u + g_index / 1000u, (g_index % 1000u) * 1000u,
            (unsigned)f->id, (f->flags & IG_CAN_FLAG_FD) ? "##" : "#");
    if (f->flags & IG_CAN_FLAG_FD) {
        fprintf(g_log, "%X", (f->flags & IG_CAN_FLAG_BRS) ? 1u : 0u);
    }
    for (unsigned i = 0; i < f->len; ++i) {
        fprintf(g_log, "%02X", f->data[i]);
    }
    fprintf(g_log, "\n");
}

/* Start an expectation line for f (after it was logged). */
static void exp_begin(const ig_can_frame *f, const char *name)
{
    log_frame(f);
    fprintf(g_exp, "%u %s CRC=%u Counter=%u", g_index, name, f->data[0], f->data[1] & 0x0Fu);
    ++g_index;
}

static void ev(const char *sig, double v)
{
    fprintf(g_exp, " %s=%.9g", sig, v);
}

static void exp_end(void)
{
    fprintf(g_exp, "\n");
}

static int nib(int8_t idx)
{
    return idx < 0 ? 15 : idx;
}

/* Decode our own frame: make the receiver accept it as the next in sequence. */
static ig_status decode_own(const ig_can_frame *f, ig_native_msg *m)
{
    static ig_native_rx rx;
    static int init;
    if (!init) {
        (void)ig_native_rx_init(&rx, 1u);
        init = 1;
    }
    const int s = ig_native_slot_of_id(f->id);
    if (s < 0) {
        return IG_E_ARG;
    }
    rx.e2e[s].synced = true;
    rx.e2e[s].last_counter = (uint8_t)(((f->data[1] & 0x0Fu) + 14u) % 15u);
    return ig_native_decode(&rx, f, m);
}

static ig_native_tx g_tx;

static void check(ig_status st, const char *what)
{
    if (st != IG_OK) {
        fprintf(stderr, "ig-proto-encode: %s failed (%d)\n", what, (int)st);
        g_fail = 1;
    }
}

static int edge(unsigned i, unsigned n)
{
    return i < n;
}

static void gen_status(unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        ig_native_status s;
        memset(&s, 0, sizeof s);
        s.state = (uint8_t)(rnd() % 4u);
        s.stop_output = rnd() & 1u;
        s.stop_category = (uint8_t)(rnd() % 3u);
        s.standstill = rnd() & 1u;
        s.alpha = edge(i, 2) ? (float)i : (float)uni(0, 1);
        s.limiting_point = (int8_t)((int)(rnd() % 5u) - 1);
        s.limiting_region = (int8_t)((int)(rnd() % 5u) - 1);
        s.fault_code = (uint8_t)rnd();
        s.inputs_valid = rnd() & 1u;
        s.payload_status = (uint8_t)(rnd() % 4u);
        s.startup_reason = (uint8_t)(rnd() % 6u);
        ig_can_frame f;
        ig_native_msg m;
        check(ig_native_encode_status(&g_tx, &s, &f), "status");
        check(decode_own(&f, &m), "status decode");
        const ig_native_status *d = &m.status;
        exp_begin(&f, "Status");
        ev("State", d->state);
        ev("StopOutput", d->stop_output);
        ev("StopCategory", d->stop_category);
        ev("Standstill", d->standstill);
        ev("Alpha", d->alpha);
        ev("LimitingPoint", nib(d->limiting_point));
        ev("LimitingRegion", nib(d->limiting_region));
        ev("FaultCode", d->fault_code);
        ev("InputsValid", d->inputs_valid);
        ev("PayloadStatus", d->payload_status);
        ev("WaitReason", d->startup_reason);
        exp_end();
    }
}

static float cmd_val(unsigned i)
{
    return i == 0 ? 30.0f : i == 1 ? -30.0f : (float)uni(-30, 30);
}

static void gen_vel(unsigned n, int clamped)
{
    char name[32];
    for (unsigned i = 0; i < n; ++i) {
        for (uint8_t g = 0; g < 3; ++g) {
            ig_native_vel_group v;
            memset(&v, 0, sizeof v);
            v.group = g;
            v.cycle_tag = (uint8_t)(rnd() % 16u);
            for (unsigned k = 0; k < 3; ++k) {
                v.dq_rad_s[k] = (g * 3u + k < 7u) ? cmd_val(i) : 0.0f;
            }
            ig_can_frame f;
            ig_native_msg m;
            check(clamped ? ig_native_encode_vel_clamped(&g_tx, &v, &f) : ig_native_encode_vel_request(&g_tx, &v, &f),
                  "vel");
            check(decode_own(&f, &m), "vel decode");
            snprintf(name, sizeof name, "%s_G%u", clamped ? "VelClamped" : "VelRequest", g);
            exp_begin(&f, name);
            ev("CycleTag", m.vel_group.cycle_tag);
            for (unsigned k = 0; k < 3; ++k) {
                if (g * 3u + k < 7u) {
                    char sig[16];
                    snprintf(sig, sizeof sig, "Vel_J%u", g * 3u + k);
                    ev(sig, m.vel_group.dq_rad_s[k]);
                }
            }
            exp_end();
        }
        ig_native_vel_all a;
        memset(&a, 0, sizeof a);
        a.n_joints = (uint8_t)(1u + rnd() % 7u);
        a.cycle_tag = (uint8_t)(rnd() % 16u);
        for (unsigned j = 0; j < a.n_joints; ++j) {
            a.dq_rad_s[j] = cmd_val(i);
        }
        ig_can_frame f;
        ig_native_msg m;
        check(clamped ? ig_native_encode_vel_clamped_fd(&g_tx, &a, &f) : ig_native_encode_vel_request_fd(&g_tx, &a, &f),
              "vel fd");
        check(decode_own(&f, &m), "vel fd decode");
        exp_begin(&f, clamped ? "VelClampedFD" : "VelRequestFD");
        ev("CycleTag", m.vel_all.cycle_tag);
        ev("NJoints", m.vel_all.n_joints);
        for (unsigned j = 0; j < 7; ++j) {
            char sig[16];
            snprintf(sig, sizeof sig, "Vel_J%u", j);
            ev(sig, m.vel_all.dq_rad_s[j]);
        }
        exp_end();
    }
}

static void gen_joints(unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        for (uint8_t j = 0; j < 7; ++j) {
            ig_native_joint_state s;
            s.joint = j;
            s.cycle_tag = (uint8_t)(rnd() % 16u);
            s.q_rad = i == 0 ? 100.0f : i == 1 ? -100.0f : (float)uni(-100, 100);
            s.dq_rad_s = i == 0 ? -50.0f : i == 1 ? 50.0f : (float)uni(-50, 50);
            ig_can_frame f;
            ig_native_msg m;
            check(ig_native_encode_joint_state(&g_tx, &s, &f), "joint");
            check(decode_own(&f, &m), "joint decode");
            char name[24];
            snprintf(name, sizeof name, "JointState_J%u", j);
            exp_begin(&f, name);
            ev("CycleTag", m.joint_state.cycle_tag);
            ev("Position", m.joint_state.q_rad);
            ev("Velocity", m.joint_state.dq_rad_s);
            exp_end();
        }
        ig_native_joint_states a;
        memset(&a, 0, sizeof a);
        a.n_joints = (uint8_t)(1u + rnd() % 7u);
        a.cycle_tag = (uint8_t)(rnd() % 16u);
        for (unsigned j = 0; j < a.n_joints; ++j) {
            a.q_rad[j] = (float)uni(-100, 100);
            a.dq_rad_s[j] = (float)uni(-50, 50);
        }
        ig_can_frame f;
        ig_native_msg m;
        check(ig_native_encode_joint_states_fd(&g_tx, &a, &f), "joints fd");
        check(decode_own(&f, &m), "joints fd decode");
        exp_begin(&f, "JointStatesFD");
        ev("CycleTag", m.joint_states.cycle_tag);
        ev("NJoints", m.joint_states.n_joints);
        for (unsigned j = 0; j < 7; ++j) {
            char sig[16];
            snprintf(sig, sizeof sig, "Pos_J%u", j);
            ev(sig, m.joint_states.q_rad[j]);
            snprintf(sig, sizeof sig, "Vel_J%u", j);
            ev(sig, m.joint_states.dq_rad_s[j]);
        }
        exp_end();
    }
}

static const char *const k_reg[4] = {"Frontal", "Nasal", "Larynx", "Chest"};

static void gen_diag(unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        for (uint8_t p = 0; p < 4; ++p) {
            ig_native_diag_point d;
            d.point = p;
            d.limiting_region = (int8_t)((int)(rnd() % 5u) - 1);
            d.reflected_mass_kg = i == 0 ? 655.35f : (float)uni(0, 700);
            d.speed_m_s = (float)uni(0, 7);
            d.allowed_speed_m_s = (float)uni(0, 7);
            ig_can_frame f;
            ig_native_msg m;
            check(ig_native_encode_diag_point(&g_tx, &d, &f), "diag point");
            check(decode_own(&f, &m), "diag point decode");
            char name[24];
            snprintf(name, sizeof name, "DiagPoint_P%u", p);
            exp_begin(&f, name);
            ev("LimitingRegion", nib(m.diag_point.limiting_region));
            ev("ReflectedMass", m.diag_point.reflected_mass_kg);
            ev("Speed", m.diag_point.speed_m_s);
            ev("AllowedSpeed", m.diag_point.allowed_speed_m_s);
            exp_end();
        }
        ig_native_diag_forces fo;
        for (unsigned r = 0; r < 4; ++r) {
            fo.force_N[r] = (float)uni(0, 9000);
        }
        ig_can_frame f;
        ig_native_msg m;
        check(ig_native_encode_diag_forces(&g_tx, &fo, &f), "diag forces");
        check(decode_own(&f, &m), "diag forces decode");
        exp_begin(&f, "DiagForces");
        for (unsigned r = 0; r < 4; ++r) {
            char sig[24];
            snprintf(sig, sizeof sig, "Force_%s", k_reg[r]);
            ev(sig, m.diag_forces.force_N[r]);
        }
        exp_end();
        ig_native_diag_all a;
        memset(&a, 0, sizeof a);
        a.n_points = (uint8_t)(rnd() % 5u);
        for (unsigned p = 0; p < 4; ++p) {
            a.limiting_region[p] = (int8_t)((int)(rnd() % 5u) - 1);
            a.reflected_mass_kg[p] = (float)uni(0, 700);
            a.speed_m_s[p] = (float)uni(0, 7);
            a.allowed_speed_m_s[p] = (float)uni(0, 7);
        }
        for (unsigned r = 0; r < 4; ++r) {
            a.force_N[r] = (float)uni(0, 7000);
        }
        check(ig_native_encode_diag_fd(&g_tx, &a, &f), "diag fd");
        check(decode_own(&f, &m), "diag fd decode");
        exp_begin(&f, "DiagFD");
        ev("NPoints", m.diag_all.n_points);
        for (unsigned p = 0; p < 4; ++p) {
            char sig[24];
            snprintf(sig, sizeof sig, "Mass_P%u", p);
            ev(sig, m.diag_all.reflected_mass_kg[p]);
            snprintf(sig, sizeof sig, "Speed_P%u", p);
            ev(sig, m.diag_all.speed_m_s[p]);
            snprintf(sig, sizeof sig, "Allowed_P%u", p);
            ev(sig, m.diag_all.allowed_speed_m_s[p]);
            snprintf(sig, sizeof sig, "Region_P%u", p);
            ev(sig, nib(m.diag_all.limiting_region[p]));
        }
        for (unsigned r = 0; r < 4; ++r) {
            char sig[24];
            snprintf(sig, sizeof sig, "Force_%s", k_reg[r]);
            ev(sig, m.diag_all.force_N[r]);
        }
        exp_end();
    }
}

static void ev_payload(const ig_native_payload *p, int fd)
{
    ev("Mass", p->mass_kg);
    ev("ComX", p->com_m[0]);
    ev("ComY", p->com_m[1]);
    ev("ComZ", p->com_m[2]);
    if (fd) {
        static const char *const in[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
        ev("HasInertia", p->has_inertia);
        for (unsigned k = 0; k < 6; ++k) {
            ev(in[k], p->inertia_kgm2[k]);
        }
    }
}

static void gen_config(unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        for (int fd = 0; fd < 2; ++fd) {
            ig_native_config_request rq;
            memset(&rq, 0, sizeof rq);
            rq.tag = fd ? (uint8_t)rnd() : 0u;
            const double cm = fd ? 3.2767 : 2.047;
            rq.payload.mass_kg = i == 0 ? (fd ? 65.535f : 40.95f) : (float)uni(0, fd ? 65.5 : 40.9);
            for (unsigned k = 0; k < 3; ++k) {
                rq.payload.com_m[k] = i == 0 ? (float)-cm : (float)uni(-cm, cm);
            }
            rq.payload.has_inertia = fd && (rnd() & 1u);
            if (rq.payload.has_inertia) {
                for (unsigned k = 0; k < 3; ++k) {
                    rq.payload.inertia_kgm2[k] = (float)uni(0, 6.55);
                    rq.payload.inertia_kgm2[3 + k] = (float)uni(-3.27, 3.27);
                }
            }
            ig_can_frame f;
            ig_native_msg m;
            check(ig_native_encode_config_request(&g_tx, &rq, fd, &f), "config request");
            check(decode_own(&f, &m), "config request decode");
            exp_begin(&f, fd ? "ConfigRequestFD" : "ConfigRequest");
            if (fd) {
                ev("Tag", m.config_request.tag);
            }
            ev_payload(&m.config_request.payload, fd);
            exp_end();
            ig_native_config_ack ack;
            ack.tag = rq.tag;
            ack.result = (ig_native_config_result)(rnd() % 4u);
            ack.applied = m.config_request.payload;
            check(ig_native_encode_config_ack(&g_tx, &ack, fd, &f), "config ack");
            check(decode_own(&f, &m), "config ack decode");
            exp_begin(&f, fd ? "ConfigAckFD" : "ConfigAck");
            if (fd) {
                ev("Tag", m.config_ack.tag);
            }
            ev("Result", m.config_ack.result);
            ev_payload(&m.config_ack.applied, fd);
            exp_end();
        }
    }
}

static void gen_misc(unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        ig_native_fault_reset r = {(uint16_t)rnd()};
        ig_can_frame f;
        ig_native_msg m;
        check(ig_native_encode_fault_reset(&g_tx, &r, &f), "fault reset");
        check(decode_own(&f, &m), "fault reset decode");
        exp_begin(&f, "FaultReset");
        ev("Key", IG_NATIVE_FAULT_RESET_KEY);
        ev("FaultCode", m.fault_reset.fault_code);
        exp_end();
        for (uint8_t node = 0; node < 2; ++node) {
            ig_native_heartbeat h = {node, (uint8_t)rnd(), i == 0 ? 0xFFFFFFFFu : (uint32_t)rnd()};
            check(ig_native_encode_heartbeat(&g_tx, &h, &f), "heartbeat");
            check(decode_own(&f, &m), "heartbeat decode");
            exp_begin(&f, node ? "Heartbeat_Controller" : "Heartbeat_Monitor");
            ev("NodeState", m.heartbeat.node_state);
            ev("Uptime", m.heartbeat.uptime_ms);
            ev("ProtocolVersion", IG_NATIVE_PROTOCOL_VERSION);
            exp_end();
        }
    }
}

static void gen_cia402(unsigned n)
{
    ig_cia402_config cfg;
    check(ig_cia402_config_default(&cfg, 7, 1, 166886.05, 166886.05), "cia402 config");
    ig_cia402_config_supervise(&cfg); /* status and control PDOs of the gateway */
    for (unsigned i = 0; i < n; ++i) {
        for (uint8_t j = 0; j < 7; ++j) {
            const int32_t p = i == 0 ? INT32_MIN : i == 1 ? INT32_MAX : (int32_t)(uint32_t)rnd();
            const int32_t v = (int32_t)uni(-8e6, 8e6);
            ig_can_frame f;
            check(ig_cia402_encode_tpdo(&cfg, j, p, v, &f), "tpdo");
            ig_cia402_joint_sample s;
            check(ig_cia402_decode_tpdo(&cfg, &f, &s), "tpdo decode");
            log_frame(&f);
            fprintf(g_exp, "%u CiA402_TPDO2_Node%u", g_index++, j + 1u);
            ev("PositionActual_6064", s.position_counts);
            ev("VelocityActual_606C", s.velocity_units);
            exp_end();
            check(ig_cia402_encode_target_velocity(&cfg, j, (float)uni(-50, 50), &f), "rpdo");
            log_frame(&f);
            const int32_t raw = (int32_t)((uint32_t)f.data[0] | ((uint32_t)f.data[1] << 8) |
                                          ((uint32_t)f.data[2] << 16) | ((uint32_t)f.data[3] << 24));
            fprintf(g_exp, "%u CiA402_RPDO2_Node%u", g_index++, j + 1u);
            ev("TargetVelocity_60FF", raw);
            exp_end();
            const uint16_t sw = (uint16_t)rnd(), cw = (uint16_t)rnd();
            check(ig_cia402_encode_statusword(&cfg, j, sw, &f), "statusword");
            uint8_t jj = 0;
            uint16_t sw_back = 0;
            check(ig_cia402_decode_statusword(&cfg, &f, &jj, &sw_back), "statusword decode");
            log_frame(&f);
            fprintf(g_exp, "%u CiA402_TPDO1_Node%u", g_index++, j + 1u);
            ev("Statusword_6041", sw_back);
            exp_end();
            check(ig_cia402_encode_controlword(&cfg, j, cw, &f), "controlword");
            log_frame(&f);
            fprintf(g_exp, "%u CiA402_RPDO1_Node%u", g_index++, j + 1u);
            ev("Controlword_6040", cw);
            exp_end();
            const uint8_t states[] = {IG_CIA402_NMT_BOOTUP, IG_CIA402_NMT_STOPPED, IG_CIA402_NMT_OPERATIONAL,
                                      IG_CIA402_NMT_PREOPERATIONAL};
            check(ig_cia402_encode_heartbeat(cfg.joint[j].node_id, states[(i + j) % 4u], &f), "heartbeat");
            uint8_t node = 0, st = 0;
            check(ig_cia402_decode_heartbeat(&f, &node, &st), "heartbeat decode");
            log_frame(&f);
            fprintf(g_exp, "%u CiA301_Heartbeat_Node%u", g_index++, node);
            ev("NmtState", st);
            exp_end();
        }
        ig_can_frame sy;
        check(ig_cia402_encode_sync(&cfg, 0, &sy), "sync");
        log_frame(&sy);
        fprintf(g_exp, "%u CiA301_SYNC", g_index++);
        exp_end();
    }
}

int main(int argc, char **argv)
{
    if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        printf("usage: ig-proto-encode LOG EXPECT [N 1..1000]\n");
        return 0;
    }
    if (argc < 3 || argc > 4) {
        fprintf(stderr, "usage: ig-proto-encode LOG EXPECT [N 1..1000]\n");
        return 2;
    }
    unsigned n = 40;
    if (argc == 4) {
        char *end = NULL;
        const long v = strtol(argv[3], &end, 10);
        if (end == argv[3] || *end != '\0' || v < 1 || v > 1000) {
            fprintf(stderr, "ig-proto-encode: N must be 1..1000, got '%s'\n", argv[3]);
            return 2;
        }
        n = (unsigned)v;
    }
    g_log = fopen(argv[1], "w");
    g_exp = fopen(argv[2], "w");
    if (!g_log || !g_exp) {
        fprintf(stderr, "ig-proto-encode: cannot write %s / %s\n", argv[1], argv[2]);
        return 2;
    }
    ig_native_tx_init(&g_tx);
    gen_status(n);
    gen_vel(n, 0);
    gen_vel(n, 1);
    gen_joints(n);
    gen_diag(n);
    gen_config(n);
    gen_misc(n);
    gen_cia402(n);
    fclose(g_log);
    fclose(g_exp);
    printf("ig-proto-encode: %u frames\n", g_index);
    return g_fail ? 1 : 0;
}
