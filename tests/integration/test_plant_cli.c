/* build/ig-plant's offline parts and build/hil/ig-hil-check, without a CAN
 * interface: the frames --forge prints for the HIL suite's cansend
 * injector decode as intended (spoof: valid CRC and alive counters; crc:
 * refused by the CRC; counter_jump: refused as a wrong sequence); bad
 * arguments exit 2; the limit check passes a log whose clamped commands are
 * slow and fails one whose commands are fast (expected values from the
 * native codec and the collision model, docs/simulator.md "HIL suite").
 * Runs the binaries from the repository root (as make test does). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

static char g_out[1 << 16];

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* "IDH##FHEX" -> frame; false when malformed */
static bool parse_cansend(const char *s, ig_can_frame *f)
{
    memset(f, 0, sizeof *f);
    unsigned id = 0;
    int pos = 0;
    if (sscanf(s, "%3x##%*1x%n", &id, &pos) != 1 || pos == 0) {
        return false;
    }
    f->id = id;
    f->flags = IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
    const char *h = s + pos;
    while (hexval(h[0]) >= 0 && hexval(h[1]) >= 0 && f->len < 64u) {
        f->data[f->len++] = (uint8_t)(hexval(h[0]) * 16 + hexval(h[1]));
        h += 2;
    }
    return true;
}

/* decodes every line of g_out with one receiver (max delta 3, the monitor's
 * default); counts per result */
static void decode_all(int *n_ok, int *n_crc, int *n_seq, int *n_lines, float *dq0)
{
    ig_native_rx rx;
    (void)ig_native_rx_init(&rx, 3u);
    *n_ok = *n_crc = *n_seq = *n_lines = 0;
    char *save = NULL;
    for (char *line = strtok_r(g_out, "\n", &save); line != NULL; line = strtok_r(NULL, "\n", &save)) {
        ig_can_frame f;
        if (!parse_cansend(line, &f)) {
            continue;
        }
        (*n_lines)++;
        ig_native_msg m;
        const ig_status st = ig_native_decode(&rx, &f, &m);
        ig_native_rx_cycle_end(&rx);
        if (st == IG_OK) {
            (*n_ok)++;
            if (m.kind == IG_NATIVE_MSG_VEL_REQUEST_FD) {
                *dq0 = m.vel_all.dq_rad_s[0];
            }
        } else if (st == IG_E_CRC) {
            (*n_crc)++;
        } else if (st == IG_E_SEQUENCE) {
            (*n_seq)++;
        }
    }
}

static void test_forge_spoof(void)
{
    int rc = ig_test_proc_run("build/ig-plant --forge spoof --robot panda --count 6", IG_TEST_PROC_PASS, g_out,
                              sizeof g_out);
    IG_CHECK_EQ_INT(rc, 0);
    int ok, crc, seq, lines;
    float dq0 = 0.0f;
    decode_all(&ok, &crc, &seq, &lines, &dq0);
    IG_CHECK_EQ_INT(lines, 6);
    IG_CHECK_EQ_INT(seq, 1); /* the first frame only synchronises the receiver (E2E INITIAL) */
    IG_CHECK_EQ_INT(ok, 5);  /* then valid CRCs, consecutive counters: indistinguishable from the controller */
    IG_CHECK_EQ_DBL((double)dq0, 3.0);
}

static void test_forge_crc(void)
{
    int rc = ig_test_proc_run("build/ig-plant --forge crc --robot panda --count 6", IG_TEST_PROC_PASS, g_out,
                              sizeof g_out);
    IG_CHECK_EQ_INT(rc, 0);
    int ok, crc, seq, lines;
    float dq0 = 0.0f;
    decode_all(&ok, &crc, &seq, &lines, &dq0);
    IG_CHECK_EQ_INT(lines, 6);
    IG_CHECK_EQ_INT(crc, 6);
    IG_CHECK_EQ_INT(ok, 0);
}

static void test_forge_counter_jump(void)
{
    int rc = ig_test_proc_run("build/ig-plant --forge counter_jump --robot panda --count 6", IG_TEST_PROC_PASS,
                              g_out, sizeof g_out);
    IG_CHECK_EQ_INT(rc, 0);
    int ok, crc, seq, lines;
    float dq0 = 0.0f;
    decode_all(&ok, &crc, &seq, &lines, &dq0);
    IG_CHECK_EQ_INT(lines, 6);
    IG_CHECK_EQ_INT(crc, 0);
    IG_CHECK_EQ_INT(ok, 0); /* every step of 5 is beyond the max delta of 3 */
    IG_CHECK_EQ_INT(seq, 6);
}

static void test_bad_arguments(void)
{
    static const char *const cmds[] = {
        "build/ig-plant --can vcan0 --scenario host_sim/scenarios/demo_face.scn --pace bogus",
        "build/ig-plant --can vcan0 --scenario host_sim/scenarios/demo_face.scn --sync-id 800",
        "build/ig-plant --can vcan0 --scenario host_sim/scenarios/demo_face.scn --answer-timeout-ms 0",
        "build/ig-plant --can vcan0 --scenario host_sim/scenarios/demo_face.scn --ext-window 1.0",
        "build/ig-plant --scenario host_sim/scenarios/demo_face.scn",
        "build/ig-plant --forge nothing --robot panda --count 3",
        "build/ig-plant --forge spoof --count 3",
        "build/hil/ig-hil-check --robot nobody /dev/null",
        "build/hil/ig-hil-check --robot panda --scale 0 /dev/null",
        "build/hil/ig-hil-check --robot panda /nonexistent/log",
    };
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        int rc = ig_test_proc_run(cmds[i], IG_TEST_PROC_MERGE, g_out, sizeof g_out);
        if (rc != 2) {
            printf("  exit %d for: %s\n%s", rc, cmds[i], g_out);
        }
        IG_CHECK_EQ_INT(rc, 2);
        IG_CHECK_EQ_INT(ig_test_proc_lines(g_out) >= 1, 1);
    }
}

static void put_frame(FILE *fp, double t_s, const ig_can_frame *f)
{
    fprintf(fp, "(%.6f) vcan0 %03X##1", 1000.0 + t_s, (unsigned)f->id);
    for (uint8_t b = 0; b < f->len; b++) {
        fprintf(fp, "%02X", f->data[b]);
    }
    fprintf(fp, "\n");
}

/* a log of 50 cycles at the Panda's middle pose: states then clamped */
static void write_log(const char *path, float dq_all)
{
    const ig_robot_desc *r = ig_robot_find("panda");
    FILE *fp = fopen(path, "w");
    IG_CHECK(fp != NULL);
    if (fp == NULL || r == NULL) {
        return;
    }
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    for (int k = 0; k < 51; k++) {
        ig_native_joint_states js;
        memset(&js, 0, sizeof js);
        js.n_joints = r->n_joints;
        js.cycle_tag = (uint8_t)(k & 0xF);
        for (uint8_t j = 0; j < r->n_joints; j++) {
            js.q_rad[j] = (float)(0.5 * (r->joints[j].pos_min + r->joints[j].pos_max));
        }
        ig_can_frame f;
        IG_CHECK_EQ_INT(ig_native_encode_joint_states_fd(&tx, &js, &f), IG_OK);
        put_frame(fp, 1e-3 * k, &f);
        ig_native_vel_all va;
        memset(&va, 0, sizeof va);
        va.n_joints = r->n_joints;
        va.cycle_tag = (uint8_t)(k & 0xF);
        for (uint8_t j = 0; j < r->n_joints; j++) {
            va.dq_rad_s[j] = dq_all;
        }
        IG_CHECK_EQ_INT(ig_native_encode_vel_clamped_fd(&tx, &va, &f), IG_OK);
        put_frame(fp, 1e-3 * k + 2e-4, &f);
    }
    fclose(fp);
}

static void test_limit_check_passes_and_fails(void)
{
    /* 0.01 rad/s on every joint: a few mm/s at the flange, far below any
     * allowed speed -> no violation; 2 rad/s on every joint: metres per
     * second, above the nasal bone's allowed speed at any mass -> violations */
    write_log("build/test_plant_cli_slow.log", 0.01f);
    write_log("build/test_plant_cli_fast.log", 2.0f);
    int rc = ig_test_proc_run("build/hil/ig-hil-check --robot panda build/test_plant_cli_slow.log",
                              IG_TEST_PROC_MERGE, g_out, sizeof g_out);
    IG_CHECK_EQ_INT(rc, 0);
    IG_CHECK(strstr(g_out, "50 clamped commands, 50 checked") != NULL);
    IG_CHECK(strstr(g_out, "violations 0") != NULL);
    IG_CHECK(strstr(g_out, "latency state-in -> clamped-out median 200.0 us") != NULL);
    IG_CHECK(strstr(g_out, "unanswered 0 of 50") != NULL);
    rc = ig_test_proc_run("build/hil/ig-hil-check --robot panda --quiet build/test_plant_cli_fast.log",
                          IG_TEST_PROC_MERGE, g_out, sizeof g_out);
    IG_CHECK_EQ_INT(rc, 1);
    IG_CHECK(strstr(g_out, "violations 0") == NULL);
    remove("build/test_plant_cli_slow.log");
    remove("build/test_plant_cli_fast.log");
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_forge_spoof);
    IG_RUN(test_forge_crc);
    IG_RUN(test_forge_counter_jump);
    IG_RUN(test_bad_arguments);
    IG_RUN(test_limit_check_passes_and_fails);
    return ig_test_finish();
}
