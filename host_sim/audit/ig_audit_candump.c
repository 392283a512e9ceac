/* ig_audit_candump: strict candump log line parser (see the header). */
#include "host_sim/audit/ig_audit_candump.h"

#include <stdarg.h>
#include <string.h>

static ig_status fail(char *err, size_t err_len, const char *fmt, ...)
{
    if ((err != NULL) && (err_len > 0u)) {
        va_list ap;
        va_start(ap, fmt);
        (void)vsnprintf(err, err_len, fmt, ap);
        va_end(ap);
    }
    return IG_E_FORMAT;
}

static int hexval(char c)
{
    if ((c >= '0') && (c <= '9')) {
        return c - '0';
    }
    if ((c >= 'A') && (c <= 'F')) {
        return c - 'A' + 10;
    }
    if ((c >= 'a') && (c <= 'f')) {
        return c - 'a' + 10;
    }
    return -1;
}

static bool fd_len_ok(size_t n)
{
    return (n <= 8u) || (n == 12u) || (n == 16u) || (n == 20u) || (n == 24u) || (n == 32u) || (n == 48u) ||
           (n == 64u);
}

/* hex byte pairs from s[*i] up to end, '.' allowed between bytes */
static ig_status parse_data(const char *s, size_t *i, size_t end, size_t max, uint8_t *data, size_t *n, char *err,
                            size_t err_len)
{
    size_t k = 0u;
    while (*i < end) {
        if ((s[*i] == '.') && (k > 0u)) {
            (*i)++;
            continue;
        }
        int hi = hexval(s[*i]);
        if (hi < 0) {
            break;
        }
        if ((*i + 1u) >= end) {
            return fail(err, err_len, "odd number of hex digits in the data");
        }
        int lo = hexval(s[*i + 1u]);
        if (lo < 0) {
            return fail(err, err_len, "odd number of hex digits in the data");
        }
        if (k >= max) {
            return fail(err, err_len, "more than %zu data bytes", max);
        }
        data[k++] = (uint8_t)((hi << 4) | lo);
        *i += 2u;
    }
    *n = k;
    return IG_OK;
}

static bool is_blank(char c)
{
    return (c == ' ') || (c == '\t');
}

static bool is_hex(char c)
{
    return ((c >= '0') && (c <= '9')) || ((c >= 'a') && (c <= 'f')) || ((c >= 'A') && (c <= 'F'));
}

/* candump's default (and -t) screen output: [blanks] [(TIME) blanks] IFACE
 * blanks ID blanks [LEN] ..., e.g. "  vcan0  110   [8]  5A 03 ...". A
 * comment or another text does not have the bracketed length there. */
static bool looks_like_plain_candump(const char *line, size_t end)
{
    size_t i = 0u;
    while ((i < end) && is_blank(line[i])) {
        i++;
    }
    if ((i < end) && (line[i] == '(')) {
        while ((i < end) && (line[i] != ')')) {
            i++;
        }
        i++;
        while ((i < end) && is_blank(line[i])) {
            i++;
        }
    }
    size_t n = 0u;
    while ((i < end) && !is_blank(line[i])) { /* IFACE */
        i++;
        n++;
    }
    if ((n == 0u) || (n >= IG_AUDIT_CANDUMP_IFACE_MAX)) {
        return false;
    }
    while ((i < end) && is_blank(line[i])) {
        i++;
    }
    n = 0u;
    while ((i < end) && is_hex(line[i])) { /* ID */
        i++;
        n++;
    }
    if ((n != 3u) && (n != 8u)) {
        return false;
    }
    while ((i < end) && is_blank(line[i])) {
        i++;
    }
    if ((i >= end) || (line[i] != '[')) {
        return false;
    }
    i++;
    n = 0u;
    while ((i < end) && (line[i] >= '0') && (line[i] <= '9')) {
        i++;
        n++;
    }
    return (n >= 1u) && (n <= 2u) && (i < end) && (line[i] == ']');
}

ig_status ig_audit_candump_parse_line(const char *line, size_t len, ig_audit_candump_record *rec, char *err,
                                      size_t err_len)
{
    if ((line == NULL) || (rec == NULL)) {
        return IG_E_ARG;
    }
    if (err != NULL && err_len > 0u) {
        err[0] = '\0';
    }
    /* strip the line end and trailing blanks */
    size_t end = len;
    while ((end > 0u) && ((line[end - 1u] == '\n') || (line[end - 1u] == '\r') || (line[end - 1u] == ' ') ||
                          (line[end - 1u] == '\t'))) {
        end--;
    }
    if ((end == 0u) || (line[0] != '(')) {
        if (looks_like_plain_candump(line, end)) {
            return fail(err, err_len,
                        "plain candump output ('IFACE ID [LEN] DATA', as `candump IFACE` prints it) has no "
                        "absolute timestamps and is not read: record with `candump -L IFACE` (or -l), the format "
                        "impactguard --log writes");
        }
        return IG_E_EMPTY;
    }
    for (size_t k = 0u; k < end; k++) {
        if (line[k] == '\0') {
            return fail(err, err_len, "NUL byte in the line");
        }
    }
    size_t i = 1u;
    /* seconds */
    uint64_t sec = 0u;
    size_t nd = 0u;
    while ((i < end) && (line[i] >= '0') && (line[i] <= '9')) {
        if (nd >= 12u) {
            return fail(err, err_len, "timestamp: more than 12 integer digits");
        }
        sec = (sec * 10u) + (uint64_t)(line[i] - '0');
        nd++;
        i++;
    }
    if (nd == 0u) {
        return fail(err, err_len, "timestamp: no digits after '('");
    }
    if ((i >= end) || (line[i] != '.')) {
        return fail(err, err_len, "timestamp: '.' expected after the seconds");
    }
    i++;
    uint64_t frac = 0u;
    size_t nf = 0u;
    while ((i < end) && (line[i] >= '0') && (line[i] <= '9')) {
        if (nf >= 9u) {
            return fail(err, err_len, "timestamp: more than 9 decimals (6 or 9 expected)");
        }
        frac = (frac * 10u) + (uint64_t)(line[i] - '0');
        nf++;
        i++;
    }
    if ((nf != 6u) && (nf != 9u)) {
        return fail(err, err_len, "timestamp: %zu decimals (exactly 6 or 9 expected)", nf);
    }
    if ((i >= end) || (line[i] != ')')) {
        return fail(err, err_len, "timestamp: ')' expected");
    }
    i++;
    const uint64_t usec = (nf == 9u) ? (frac / 1000u) : frac;
    if ((i >= end) || (line[i] != ' ')) {
        return fail(err, err_len, "a blank expected after the timestamp");
    }
    while ((i < end) && (line[i] == ' ')) {
        i++;
    }
    /* interface */
    char iface[IG_AUDIT_CANDUMP_IFACE_MAX];
    size_t ni = 0u;
    while ((i < end) && (line[i] != ' ') && (line[i] != '\t')) {
        if (ni >= (IG_AUDIT_CANDUMP_IFACE_MAX - 1u)) {
            return fail(err, err_len, "interface name longer than %u characters", IG_AUDIT_CANDUMP_IFACE_MAX - 1u);
        }
        iface[ni++] = line[i++];
    }
    iface[ni] = '\0';
    if (ni == 0u) {
        return fail(err, err_len, "interface name missing");
    }
    while ((i < end) && (line[i] == ' ')) {
        i++;
    }
    if (i >= end) {
        return fail(err, err_len, "frame missing after the interface");
    }
    /* identifier */
    size_t id_start = i;
    uint32_t id = 0u;
    while ((i < end) && (hexval(line[i]) >= 0)) {
        if ((i - id_start) >= 8u) {
            return fail(err, err_len, "identifier longer than 8 hex digits");
        }
        id = (id << 4) | (uint32_t)hexval(line[i]);
        i++;
    }
    const size_t id_digits = i - id_start;
    if ((i >= end) || (line[i] != '#')) {
        return fail(err, err_len, "'#' expected after the identifier");
    }
    if ((id_digits != 3u) && (id_digits != 8u)) {
        return fail(err, err_len, "identifier of %zu hex digits (3 or 8 expected)", id_digits);
    }
    i++;
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    if (id_digits == 3u) {
        if (id > IG_CAN_SFF_MASK) {
            return fail(err, err_len, "11-bit identifier %03X above 7FF", (unsigned)id);
        }
        f.id = id;
    } else if ((id & 0x20000000u) != 0u) {
        f.flags |= IG_CAN_FLAG_ERR;
        f.id = id & IG_CAN_EFF_MASK;
        if ((id & 0xC0000000u) != 0u) {
            return fail(err, err_len, "identifier %08X: unknown flag bits", (unsigned)id);
        }
    } else {
        if ((id & 0xC0000000u) != 0u) {
            return fail(err, err_len, "identifier %08X: unknown flag bits", (unsigned)id);
        }
        f.flags |= IG_CAN_FLAG_EFF;
        f.id = id;
    }
    size_t n = 0u;
    if ((i < end) && (line[i] == '#')) {
        /* CAN FD */
        i++;
        if ((f.flags & IG_CAN_FLAG_ERR) != 0u) {
            return fail(err, err_len, "error frame written as CAN FD");
        }
        if (i >= end) {
            return fail(err, err_len, "CAN FD flags digit missing after '##'");
        }
        int fl = hexval(line[i]);
        if ((fl < 0) || (fl > 7)) {
            return fail(err, err_len, "CAN FD flags digit '%c' (0..7 expected)", line[i]);
        }
        i++;
        f.flags |= IG_CAN_FLAG_FD;
        if ((fl & 1) != 0) {
            f.flags |= IG_CAN_FLAG_BRS;
        }
        if ((fl & 2) != 0) {
            f.flags |= IG_CAN_FLAG_ESI;
        }
        ig_status st = parse_data(line, &i, end, 64u, f.data, &n, err, err_len);
        if (st != IG_OK) {
            return st;
        }
        if (!fd_len_ok(n)) {
            return fail(err, err_len, "CAN FD frame of %zu bytes (not a valid FD length)", n);
        }
    } else if ((i < end) && ((line[i] == 'R') || (line[i] == 'r'))) {
        i++;
        if ((f.flags & IG_CAN_FLAG_ERR) != 0u) {
            return fail(err, err_len, "error frame written as a remote frame");
        }
        f.flags |= IG_CAN_FLAG_RTR;
        if ((i < end) && (line[i] >= '0') && (line[i] <= '8')) {
            n = (size_t)(line[i] - '0');
            i++;
        }
    } else {
        ig_status st = parse_data(line, &i, end, 8u, f.data, &n, err, err_len);
        if (st != IG_OK) {
            return st;
        }
        if (((f.flags & IG_CAN_FLAG_ERR) != 0u) && (n != 8u)) {
            return fail(err, err_len, "error frame with %zu data bytes (8 expected)", n);
        }
    }
    /* optional direction token */
    if ((i < end) && (line[i] == ' ')) {
        while ((i < end) && (line[i] == ' ')) {
            i++;
        }
        if ((i < end) && ((line[i] == 'R') || (line[i] == 'T')) && ((i + 1u) == end)) {
            i++;
        } else {
            return fail(err, err_len, "unexpected text after the frame");
        }
    }
    if (i != end) {
        return fail(err, err_len, "unexpected character '%c' in the frame", line[i]);
    }
    f.len = (uint8_t)n;
    f.rx_time_us = (sec * 1000000u) + usec;
    rec->time_us = f.rx_time_us;
    memcpy(rec->iface, iface, sizeof iface);
    rec->frame = f;
    return IG_OK;
}

void ig_audit_candump_reader_init(ig_audit_candump_reader *r, FILE *fp, const char *file_name)
{
    memset(r, 0, sizeof *r);
    r->fp = fp;
    r->file_name = (file_name != NULL) ? file_name : "(log)";
}

ig_status ig_audit_candump_next(ig_audit_candump_reader *r, ig_audit_candump_record *rec, char *err, size_t err_len)
{
    char buf[IG_AUDIT_CANDUMP_LINE_MAX + 2u];
    for (;;) {
        size_t n = 0u;
        int c = 0;
        bool too_long = false;
        bool any = false;
        while ((c = fgetc(r->fp)) != EOF) {
            any = true;
            if (n < sizeof buf) {
                buf[n] = (char)c;
            }
            n++;
            if (c == '\n') {
                break;
            }
        }
        if (!any) {
            if (ferror(r->fp)) {
                (void)snprintf(err, err_len, "%s: read error", r->file_name);
                return IG_E_IO;
            }
            return IG_E_EMPTY;
        }
        r->line_no++;
        if (n > (IG_AUDIT_CANDUMP_LINE_MAX + 1u)) {
            too_long = true;
        }
        if (too_long) {
            (void)snprintf(err, err_len, "%s:%llu: line longer than %u characters", r->file_name,
                           (unsigned long long)r->line_no, IG_AUDIT_CANDUMP_LINE_MAX);
            return IG_E_FORMAT;
        }
        char why[160];
        ig_status st = ig_audit_candump_parse_line(buf, n, rec, why, sizeof why);
        if (st == IG_E_EMPTY) {
            r->skipped++;
            continue;
        }
        if (st != IG_OK) {
            (void)snprintf(err, err_len, "%s:%llu: %s", r->file_name, (unsigned long long)r->line_no, why);
            return IG_E_FORMAT;
        }
        r->records++;
        return IG_OK;
    }
}
