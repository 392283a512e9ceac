/* host_sim/audit/ig_audit_candump: the candump log reader. Expected frames
 * come from the Linux target's own writer (ig_canlog_format) or from the
 * format's definition in can-utils (lib.c notation), never typed results. */
#include <stdio.h>
#include <string.h>

#include "firmware/targets/linux/ig_canlog.h"
#include "host_sim/audit/ig_audit_candump.h"
#include "tests/harness/ig_test.h"

static ig_status parse(const char *line, ig_audit_candump_record *r, char *err, size_t n)
{
    return ig_audit_candump_parse_line(line, strlen(line), r, err, n);
}

/* every kind of frame the writer produces reads back to the same frame */
static void test_round_trip_with_the_writer(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 8u);
    static const uint8_t fd_lens[] = {0, 1, 5, 8, 12, 16, 20, 24, 32, 48, 64};
    for (int i = 0; i < 3000; i++) {
        ig_can_frame f;
        memset(&f, 0, sizeof f);
        const int kind = (int)(ig_test_rng_u64(&rng) % 5u);
        if (kind == 0) { /* classic SFF */
            f.id = (uint32_t)(ig_test_rng_u64(&rng) & IG_CAN_SFF_MASK);
            f.len = (uint8_t)(ig_test_rng_u64(&rng) % 9u);
        } else if (kind == 1) { /* EFF */
            f.id = (uint32_t)(ig_test_rng_u64(&rng) & IG_CAN_EFF_MASK);
            f.flags = IG_CAN_FLAG_EFF;
            f.len = (uint8_t)(ig_test_rng_u64(&rng) % 9u);
        } else if (kind == 2) { /* FD */
            f.id = (uint32_t)(ig_test_rng_u64(&rng) & IG_CAN_SFF_MASK);
            f.flags = (uint8_t)(IG_CAN_FLAG_FD | (((ig_test_rng_u64(&rng) & 1u) != 0u) ? IG_CAN_FLAG_BRS : 0u));
            f.len = fd_lens[ig_test_rng_u64(&rng) % sizeof fd_lens];
        } else if (kind == 3) { /* remote */
            f.id = (uint32_t)(ig_test_rng_u64(&rng) & IG_CAN_SFF_MASK);
            f.flags = IG_CAN_FLAG_RTR;
            f.len = 0u;
        } else { /* error frame */
            f.id = (uint32_t)(ig_test_rng_u64(&rng) & 0x1FFu);
            f.flags = IG_CAN_FLAG_ERR;
            f.len = 8u;
        }
        for (uint8_t k = 0u; k < f.len; k++) {
            f.data[k] = (uint8_t)ig_test_rng_u64(&rng);
        }
        const uint64_t t = ig_test_rng_u64(&rng) % 4000000000000000ull;
        char line[IG_CANLOG_LINE_MAX];
        size_t n = ig_canlog_format(line, sizeof line, t, "vcan0", &f);
        if (!IG_CHECK(n > 0u)) {
            return;
        }
        ig_audit_candump_record r;
        char err[128];
        ig_status st = ig_audit_candump_parse_line(line, n, &r, err, sizeof err);
        if (!IG_CHECK_EQ_INT(st, IG_OK)) {
            printf("line: %s (%s)\n", line, err);
            return;
        }
        IG_CHECK_EQ_U(r.time_us, t);
        IG_CHECK_STR(r.iface, "vcan0");
        IG_CHECK_EQ_U(r.frame.id, f.id);
        IG_CHECK_EQ_U(r.frame.len, f.len);
        IG_CHECK_EQ_U(r.frame.flags, f.flags);
        IG_CHECK(memcmp(r.frame.data, f.data, f.len) == 0);
    }
}

/* the candump -l variants the writer does not produce */
static void test_other_notations(void)
{
    ig_audit_candump_record r;
    char err[128];
    IG_CHECK_EQ_INT(parse("(1.123456789) can0 123#1122\n", &r, err, sizeof err), IG_OK);
    IG_CHECK_EQ_U(r.time_us, 1123456u); /* nanoseconds truncated to microseconds */
    IG_CHECK_EQ_INT(parse("(1.000001) can0 123#11.22.33 T", &r, err, sizeof err), IG_OK);
    IG_CHECK_EQ_U(r.frame.len, 3u);
    IG_CHECK_EQ_U(r.frame.data[2], 0x33u);
    IG_CHECK_EQ_INT(parse("(1.000001) can0 123#R5\r\n", &r, err, sizeof err), IG_OK);
    IG_CHECK_EQ_U(r.frame.len, 5u);
    IG_CHECK_EQ_U(r.frame.flags, IG_CAN_FLAG_RTR);
    IG_CHECK_EQ_INT(parse("(1.000001) can0 123##3", &r, err, sizeof err), IG_OK);
    IG_CHECK_EQ_U(r.frame.flags, IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS | IG_CAN_FLAG_ESI);
    /* lines canplayer skips */
    IG_CHECK_EQ_INT(parse("# a comment", &r, err, sizeof err), IG_E_EMPTY);
    IG_CHECK_EQ_INT(parse("", &r, err, sizeof err), IG_E_EMPTY);
    IG_CHECK_EQ_INT(parse("\n", &r, err, sizeof err), IG_E_EMPTY);
}

static void test_malformed_lines_are_refused(void)
{
    static const char *const bad[] = {
        "(1.00001) can0 123#11",          /* 5 decimals */
        "(1.0000001) can0 123#11",        /* 7 decimals */
        "(1.1234567890) can0 123#11",     /* 10 decimals */
        "(1000000) can0 123#11",          /* no fraction */
        "(1.000001 can0 123#11",          /* no ')' */
        "(1.000001) can0",                /* no frame */
        "(1.000001)can0 123#11",          /* no blank */
        "(1.000001) can0 12#11",          /* 2-digit id */
        "(1.000001) can0 1234#11",        /* 4-digit id */
        "(1.000001) can0 800#11",         /* 11-bit id above 7FF */
        "(1.000001) can0 123#112",        /* odd hex digits */
        "(1.000001) can0 123#112233445566778899", /* 9 classic bytes */
        "(1.000001) can0 123##1" "00112233445566778899", /* FD length 10 */
        "(1.000001) can0 123##8",         /* bad FD flags digit */
        "(1.000001) can0 123#11 X",       /* stray token */
        "(1.000001) can0 123#1G",         /* not hex */
        "(1.000001) can0 20000004#00",    /* error frame, 1 byte */
        "(1.000001) can0 C0000004#00",    /* unknown id flags */
        "(1.000001) interface_name_too_long 123#11",
        "(1234567890123.000001) can0 123#11", /* 13 integer digits */
    };
    for (size_t i = 0u; i < sizeof bad / sizeof bad[0]; i++) {
        ig_audit_candump_record r;
        char err[128] = "";
        ig_status st = parse(bad[i], &r, err, sizeof err);
        if (!IG_CHECK_EQ_INT(st, IG_E_FORMAT)) {
            printf("accepted: %s\n", bad[i]);
        }
        IG_CHECK(strlen(err) > 0u);
    }
}

static void test_reader_names_file_and_line(void)
{
    const char *text = "# header\n(1.000001) can0 123#11\n\n(1.000002) can0 123#1\n";
    FILE *fp = fmemopen((void *)(uintptr_t)text, strlen(text), "r");
    if (!IG_CHECK(fp != NULL)) {
        return;
    }
    ig_audit_candump_reader rd;
    ig_audit_candump_reader_init(&rd, fp, "run.log");
    ig_audit_candump_record r;
    char err[256];
    /* (the check macros evaluate their arguments twice: call first) */
    ig_status st = ig_audit_candump_next(&rd, &r, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    IG_CHECK_EQ_U(rd.line_no, 2u);
    st = ig_audit_candump_next(&rd, &r, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_E_FORMAT);
    IG_CHECK(strncmp(err, "run.log:4: ", 11u) == 0);
    IG_CHECK_EQ_U(rd.skipped, 2u);
    (void)fclose(fp);
    /* end of file, and a line too long */
    static char big[IG_AUDIT_CANDUMP_LINE_MAX + 64u];
    memset(big, 'A', sizeof big);
    memcpy(big, "(1.000001) can0 123#", 20u);
    big[sizeof big - 1u] = '\n';
    fp = fmemopen(big, sizeof big, "r");
    ig_audit_candump_reader_init(&rd, fp, "big.log");
    st = ig_audit_candump_next(&rd, &r, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_E_FORMAT);
    IG_CHECK(strstr(err, "big.log:1:") != NULL);
    (void)fclose(fp);
    fp = fmemopen((void *)(uintptr_t)"# only a comment\n", 17u, "r");
    ig_audit_candump_reader_init(&rd, fp, "c.log");
    st = ig_audit_candump_next(&rd, &r, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_E_EMPTY);
    (void)fclose(fp);
}

/* candump without -L (issue 14 item 6): its screen output is not taken for
 * a file without frames; the error names the line and says candump -L. */
static void test_plain_candump_output_says_record_with_L(void)
{
    static const char *const plain[] = {
        "  vcan0  110   [8]  5A 03 00 00 00 00 C4 09\n",
        "  can0  10F  [64]  11 22 33 44 55 66 77 88 11 22 33 44 55 66 77 88\n",
        " (1765620000.123456)  vcan0  100   [8]  01 02 03 04 05 06 07 08\n",
        " (000.000123)  vcan0  120   [0] \n",
        "  vcan0  20000040   [8]  00 00 00 00 00 00 00 00   ERRORFRAME\n",
    };
    ig_audit_candump_record r;
    char err[400];
    for (size_t i = 0; i < sizeof plain / sizeof plain[0]; i++) {
        const ig_status st = parse(plain[i], &r, err, sizeof err);
        IG_CHECK_MSG(st == IG_E_FORMAT, plain[i]);
        IG_CHECK_MSG(strstr(err, "candump -L") != NULL, plain[i]);
    }
    /* comments and other text are still skipped */
    IG_CHECK_EQ_INT(parse("# vcan0 110 [8] a comment\n", &r, err, sizeof err), IG_E_EMPTY);
    IG_CHECK_EQ_INT(parse("interface vcan0 up\n", &r, err, sizeof err), IG_E_EMPTY);
    /* through the reader: FILE:LINE */
    const char *text = "  vcan0  110   [8]  5A 03 00 00 00 00 C4 09\n";
    FILE *fp = fmemopen((void *)(uintptr_t)text, strlen(text), "r");
    if (!IG_CHECK(fp != NULL)) {
        return;
    }
    ig_audit_candump_reader rd;
    ig_audit_candump_reader_init(&rd, fp, "plain.log");
    const ig_status st = ig_audit_candump_next(&rd, &r, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_E_FORMAT);
    IG_CHECK(strncmp(err, "plain.log:1: plain candump output", 33u) == 0);
    (void)fclose(fp);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_round_trip_with_the_writer);
    IG_RUN(test_other_notations);
    IG_RUN(test_malformed_lines_are_refused);
    IG_RUN(test_reader_names_file_and_line);
    IG_RUN(test_plain_candump_output_says_record_with_L);
    return ig_test_finish();
}
