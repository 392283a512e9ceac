/* Tests of the candump-format logger (firmware/targets/linux/ig_canlog.c):
 * the published examples of the format, exactly 6 decimals, FD/RTR/error
 * notation, and the logging HAL wrapper over the simulated bus. */
#include "firmware/targets/linux/ig_canlog.h"
#include "hal/sim/ig_sim_bus.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <string.h>

#define EXPECT_ST(call, want)              \
    do {                                   \
        const int st_ = (int)(call);       \
        IG_CHECK_EQ_INT(st_, (int)(want)); \
    } while (0)

static ig_can_frame mk(uint32_t id, uint8_t flags, const char *hex)
{
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.flags = flags;
    size_t n = strlen(hex) / 2;
    for (size_t i = 0; i < n; i++) {
        unsigned b = 0;
        sscanf(hex + 2 * i, "%2x", &b);
        f.data[i] = (uint8_t)b;
    }
    f.len = (uint8_t)n;
    return f;
}

static void expect_line(uint64_t t_us, const char *iface, const ig_can_frame *f, const char *want)
{
    char buf[IG_CANLOG_LINE_MAX];
    const size_t n = ig_canlog_format(buf, sizeof buf, t_us, iface, f);
    IG_CHECK_EQ_U(n, strlen(want));
    IG_CHECK_STR(buf, want);
}

/* The example line of the candump log format, cantools README.rst l.129-140
 * (quoted in the project's CAN notes): (1609779922.655421) vcan0 00000343#B204B9049C049C04 */
static void test_published_example(void)
{
    ig_can_frame f = mk(0x343, IG_CAN_FLAG_EFF, "B204B9049C049C04");
    expect_line(1609779922655421ull, "vcan0", &f, "(1609779922.655421) vcan0 00000343#B204B9049C049C04\n");
}

/* can-utils text notation (lib.h parse_canframe docs, cansend usage):
 * 123##0112233 is FD, flags 0, data 11 22 33; 213##311223344 flags 3 (BRS|ESI). */
static void test_fd_rtr_error_notation(void)
{
    ig_can_frame fd0 = mk(0x123, IG_CAN_FLAG_FD, "112233");
    expect_line(5, "can0", &fd0, "(0000000000.000005) can0 123##0112233\n");
    ig_can_frame fd3 = mk(0x213, IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS | IG_CAN_FLAG_ESI, "11223344");
    expect_line(5, "can0", &fd3, "(0000000000.000005) can0 213##311223344\n");
    ig_can_frame rtr = mk(0x123, IG_CAN_FLAG_RTR, "");
    expect_line(1000000, "vcan0", &rtr, "(0000000001.000000) vcan0 123#R\n");
    ig_can_frame empty = mk(0x7FF, 0, "");
    expect_line(999999, "vcan0", &empty, "(0000000000.999999) vcan0 7FF#\n");
    /* error frame: CAN_ERR_FLAG 0x20000000 | class, 8 data bytes */
    ig_can_frame err;
    ig_hal_make_error_frame(&err, IG_CAN_ERR_BUSOFF, 0, 255, 0, 0);
    expect_line(1, "vcan0", &err, "(0000000000.000001) vcan0 20000240#000000000000FF00\n");
    /* a 64-byte FD frame fits the line buffer */
    ig_can_frame big = mk(0x10F, IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS, "");
    big.len = 64;
    char buf[IG_CANLOG_LINE_MAX];
    IG_CHECK(ig_canlog_format(buf, sizeof buf, 1, "vcan0", &big) > 128u + 20u);
    /* invalid: classic with 9 bytes; buffer too small */
    ig_can_frame bad = mk(0x100, 0, "");
    bad.len = 9;
    IG_CHECK_EQ_U(ig_canlog_format(buf, sizeof buf, 1, "vcan0", &bad), 0u);
    IG_CHECK_EQ_U(ig_canlog_format(buf, 10, 1, "vcan0", &fd0), 0u);
}

/* canplayer reads "(%llu.%llu) %21s %6299s" and requires exactly 6 (or 9)
 * fractional digits (can-utils canplayer.c l.438-470). */
static void test_six_decimals_for_all_times(void)
{
    const uint64_t times[] = {0, 1, 999999, 1000000, 1000001, 1765620000123456ull, 18446744073709ull};
    ig_can_frame f = mk(0x100, 0, "01");
    for (size_t i = 0; i < sizeof times / sizeof times[0]; i++) {
        char buf[IG_CANLOG_LINE_MAX];
        IG_CHECK(ig_canlog_format(buf, sizeof buf, times[i], "vcan0", &f) > 0u);
        const char *dot = strchr(buf, '.');
        const char *close = strchr(buf, ')');
        IG_CHECK(dot != NULL && close != NULL);
        if (dot == NULL || close == NULL) {
            continue;
        }
        IG_CHECK_EQ_INT(close - dot - 1, 6);
        unsigned long long sec = 0, usec = 0;
        char iface[22], frame[6300];
        IG_CHECK_EQ_INT(sscanf(buf, "(%llu.%llu) %21s %6299s", &sec, &usec, iface, frame), 4);
        IG_CHECK_EQ_U(sec * 1000000ull + usec, times[i]);
        IG_CHECK_STR(frame, "100#01");
    }
}

static void test_wrapper_logs_in_and_out(void)
{
    static ig_sim_bus bus;
    ig_sim_bus_init(&bus, 0, 5000000);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    FILE *fp = tmpfile();
    IG_CHECK(fp != NULL);
    if (fp == NULL) {
        return;
    }
    static ig_canlog log;
    /* realtime = monotonic + 1000 s */
    ig_hal lh = ig_canlog_wrap(&log, &ha, fp, "vcan0", 1000000000);
    ig_can_frame out = mk(0x108, 0, "AABB"), in = mk(0x110, IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS, "0102030405060708090A0B0C"), r;
    EXPECT_ST(ig_hal_can_send(&lh, &out), IG_OK);
    EXPECT_ST(ig_hal_can_send(&hb, &in), IG_OK);
    ig_sim_bus_advance(&bus, 250);
    EXPECT_ST(ig_hal_can_receive(&lh, &r), IG_OK);
    EXPECT_ST(ig_hal_can_receive(&lh, &r), IG_E_EMPTY); /* nothing logged for an empty read */
    /* a refused send is not logged */
    ig_can_frame badlen = mk(0x108, 0, "");
    badlen.len = 9;
    EXPECT_ST(ig_hal_can_send(&lh, &badlen), IG_E_ARG);
    IG_CHECK_EQ_U(log.lines, 2u);
    fflush(fp);
    rewind(fp);
    char l1[256] = "", l2[256] = "";
    IG_CHECK(fgets(l1, sizeof l1, fp) != NULL);
    IG_CHECK(fgets(l2, sizeof l2, fp) != NULL);
    IG_CHECK_STR(l1, "(0000001005.000000) vcan0 108#AABB\n");
    /* received at the end of its transmission: instant on an ideal bus */
    IG_CHECK_STR(l2, "(0000001005.000000) vcan0 110##10102030405060708090A0B0C\n");
    fclose(fp);
    /* the wrapper forwards the other ops */
    IG_CHECK_EQ_U(ig_hal_now_us(&lh), 5000250u);
    EXPECT_ST(ig_hal_stop_output_set(&lh, true), IG_OK);
    IG_CHECK(a->stop_asserted);
}

/* A frame received before the monitor's last send but read after it keeps
 * the log monotonic (issue 12: timestamps went backwards 1-60 times per
 * log): it is written with the previous line's time. */
static void test_timestamps_never_go_backwards(void)
{
    static ig_sim_bus bus;
    ig_sim_bus_init(&bus, 0, 5000000);
    ig_sim_node *a = ig_sim_bus_add_node(&bus), *b = ig_sim_bus_add_node(&bus);
    ig_hal ha = ig_sim_node_hal(a), hb = ig_sim_node_hal(b);
    FILE *fp = tmpfile();
    IG_CHECK(fp != NULL);
    if (fp == NULL) {
        return;
    }
    static ig_canlog log;
    ig_hal lh = ig_canlog_wrap(&log, &ha, fp, "vcan0", 1000000000);
    ig_can_frame in = mk(0x110, 0, "01"), out = mk(0x108, 0, "AA"), r;
    EXPECT_ST(ig_hal_can_send(&hb, &in), IG_OK);
    ig_sim_bus_advance(&bus, 250);            /* received at 5.000000 s */
    EXPECT_ST(ig_hal_can_send(&lh, &out), IG_OK); /* sent (logged) at 5.000250 s */
    EXPECT_ST(ig_hal_can_receive(&lh, &r), IG_OK); /* read after the send */
    IG_CHECK_EQ_U(r.rx_time_us, 5000000u);
    IG_CHECK_EQ_U(log.lines, 2u);
    IG_CHECK_EQ_U(log.clamped_lines, 1u);
    fflush(fp);
    rewind(fp);
    char l1[256] = "", l2[256] = "";
    IG_CHECK(fgets(l1, sizeof l1, fp) != NULL);
    IG_CHECK(fgets(l2, sizeof l2, fp) != NULL);
    IG_CHECK_STR(l1, "(0000001005.000250) vcan0 108#AA\n");
    IG_CHECK_STR(l2, "(0000001005.000250) vcan0 110#01\n");
    fclose(fp);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_published_example);
    IG_RUN(test_fd_rtr_error_notation);
    IG_RUN(test_six_decimals_for_all_times);
    IG_RUN(test_wrapper_logs_in_and_out);
    IG_RUN(test_timestamps_never_go_backwards);
    return ig_test_finish();
}
