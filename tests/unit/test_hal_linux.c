/* Tests of the Linux backend's parts that need no CAN kernel support:
 * open errors (one line), the absolute-deadline tick and its overrun
 * count, the stop output file with read-back, the watchdog's magic close.
 * The CAN paths are tested on vcan by tests/hil/test_hal_linux_vcan.sh. */
#include "hal/linux/ig_hal_linux.h"
#include "tests/harness/ig_test.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define EXPECT_ST(call, want)              \
    do {                                   \
        const int st_ = (int)(call);       \
        IG_CHECK_EQ_INT(st_, (int)(want)); \
    } while (0)

static ig_hal_linux lx;

static void bare(void)
{
    memset(&lx, 0, sizeof lx);
    lx.fd = -1;
    lx.wd_fd = -1;
    lx.stop_fd = -1;
}

static void test_open_errors_are_one_line(void)
{
    ig_hal_linux_config c;
    memset(&c, 0, sizeof c);
    char err[256];
    c.ifname = "an_interface_name_too_long";
    EXPECT_ST(ig_hal_linux_open(&lx, &c, err, sizeof err), IG_E_ARG);
    IG_CHECK(strstr(err, "1..15 characters") != NULL);
    c.ifname = "ignosuch0";
    err[0] = '\0';
    EXPECT_ST(ig_hal_linux_open(&lx, &c, err, sizeof err), IG_E_IO);
    /* without SocketCAN the socket fails, with it the interface is unknown */
    IG_CHECK_MSG(strstr(err, "socket(AF_CAN)") != NULL || strstr(err, "ignosuch0: no such CAN interface") != NULL, err);
    IG_CHECK(strchr(err, '\n') == NULL);
    EXPECT_ST(ig_hal_linux_open(&lx, NULL, err, sizeof err), IG_E_ARG);
}

static void sleep_us(long us)
{
    struct timespec ts = {us / 1000000, (us % 1000000) * 1000};
    while (nanosleep(&ts, &ts) != 0) {
    }
}

static void test_tick_absolute_deadlines_and_overruns(void)
{
    bare();
    ig_hal h = ig_hal_linux_hal(&lx);
    ig_hal_tick t;
    EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_E_ARG); /* not started */
    const uint32_t period = 2000u;
    const uint64_t t0 = ig_hal_now_us(&h);
    EXPECT_ST(ig_hal_tick_start(&h, period), IG_OK);
    uint64_t first = 0;
    for (int k = 0; k < 5; k++) {
        EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_OK);
        if (k == 0) {
            first = t.deadline_us;
            IG_CHECK_GE(first, t0 + period);
        }
        /* deadlines are start + k * period: no drift whatever the wake-up */
        IG_CHECK_EQ_U((t.deadline_us - first) % period, 0u);
        IG_CHECK_GE(t.woke_us, t.deadline_us);
    }
    /* a cycle that takes 4.5 periods after a wake-up at (or after) deadline
     * d: the next deadline d + 1 period is passed by at least 3.5 periods,
     * so missed = 1 + floor(late / period) >= 4, and the wait returns at once */
    const uint32_t before = t.overruns_total;
    sleep_us(9000);
    EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_OK);
    IG_CHECK_GE(t.missed, 4u);
    IG_CHECK_EQ_U(t.overruns_total - before, t.missed);
    /* the next deadline is ahead again and on the grid */
    const uint64_t last = t.deadline_us;
    EXPECT_ST(ig_hal_tick_wait(&h, &t), IG_OK);
    IG_CHECK_EQ_U((t.deadline_us - first) % period, 0u);
    IG_CHECK_GE(t.deadline_us, last + (uint64_t)period * t.missed);
}

static void test_stop_output_file_and_readback(void)
{
    bare();
    char path[] = "/tmp/ig_stop_XXXXXX";
    lx.stop_fd = mkstemp(path);
    IG_CHECK(lx.stop_fd >= 0);
    lx.stop_kind = IG_LINUX_STOP_FILE;
    ig_hal h = ig_hal_linux_hal(&lx);
    bool v = false;
    EXPECT_ST(ig_hal_stop_output_set(&h, true), IG_OK);
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_OK);
    IG_CHECK(v);
    char buf[4] = {0};
    FILE *fp = fopen(path, "r");
    IG_CHECK(fp != NULL);
    if (fp != NULL) {
        IG_CHECK(fgets(buf, sizeof buf, fp) != NULL);
        fclose(fp);
    }
    IG_CHECK_STR(buf, "1\n");
    EXPECT_ST(ig_hal_stop_output_set(&h, false), IG_OK);
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_OK);
    IG_CHECK(!v);
    /* something else writes the output: the read-back shows it */
    int fd = open(path, O_WRONLY);
    IG_CHECK(fd >= 0);
    IG_CHECK_EQ_INT(write(fd, "1", 1), 1);
    close(fd);
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_OK);
    IG_CHECK(v);
    ig_hal_linux_close(&lx, true);
    remove(path);
    /* no stop device: set succeeds (the status frame carries it), no read-back */
    bare();
    h = ig_hal_linux_hal(&lx);
    EXPECT_ST(ig_hal_stop_output_set(&h, true), IG_OK);
    EXPECT_ST(ig_hal_stop_output_read(&h, &v), IG_E_UNSUPPORTED);
}

static void test_watchdog_opt_in_and_magic_close(void)
{
    bare();
    ig_hal h = ig_hal_linux_hal(&lx);
    EXPECT_ST(ig_hal_watchdog_start(&h, 100), IG_E_UNSUPPORTED); /* no device configured */
    EXPECT_ST(ig_hal_watchdog_kick(&h), IG_E_UNSUPPORTED);
    /* a regular file stands in for /dev/watchdog: opened, kicks fail (no
     * ioctl), a clean close writes the magic 'V' */
    char path[] = "/tmp/ig_wd_XXXXXX";
    int fd = mkstemp(path);
    IG_CHECK(fd >= 0);
    close(fd);
    lx.watchdog_path = path;
    EXPECT_ST(ig_hal_watchdog_start(&h, 100), IG_OK);
    EXPECT_ST(ig_hal_watchdog_kick(&h), IG_E_IO);
    ig_hal_linux_close(&lx, true);
    char buf[4] = {0};
    FILE *fp = fopen(path, "r");
    IG_CHECK(fp != NULL);
    if (fp != NULL) {
        IG_CHECK(fgets(buf, sizeof buf, fp) != NULL);
        fclose(fp);
    }
    IG_CHECK_STR(buf, "V");
    remove(path);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_open_errors_are_one_line);
    IG_RUN(test_tick_absolute_deadlines_and_overruns);
    IG_RUN(test_stop_output_file_and_readback);
    IG_RUN(test_watchdog_opt_in_and_magic_close);
    return ig_test_finish();
}
