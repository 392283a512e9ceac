/* ig_cli_args: the strict parser (contracts in the header). */
#include "host_sim/common/ig_cli_args.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool is_digit(char c)
{
    return (c >= '0') && (c <= '9');
}

static bool is_hex_digit(char c)
{
    return is_digit(c) || ((c >= 'a') && (c <= 'f')) || ((c >= 'A') && (c <= 'F'));
}

bool ig_args_decimal_syntax(const char *s)
{
    if (s == NULL) {
        return false;
    }
    size_t i = 0u;
    if ((s[i] == '+') || (s[i] == '-')) {
        i++;
    }
    size_t digits = 0u;
    while (is_digit(s[i])) {
        i++;
        digits++;
    }
    if (s[i] == '.') {
        i++;
        while (is_digit(s[i])) {
            i++;
            digits++;
        }
    }
    if (digits == 0u) {
        return false;
    }
    if ((s[i] == 'e') || (s[i] == 'E')) {
        i++;
        if ((s[i] == '+') || (s[i] == '-')) {
            i++;
        }
        size_t exp_digits = 0u;
        while (is_digit(s[i])) {
            i++;
            exp_digits++;
        }
        if (exp_digits == 0u) {
            return false;
        }
    }
    return s[i] == '\0';
}

bool ig_args_decimal(const char *s, double lo, double hi, double *out)
{
    if (!ig_args_decimal_syntax(s)) {
        return false;
    }
    char *end = NULL;
    errno = 0;
    const double v = strtod(s, &end);
    if ((errno != 0) || (*end != '\0') || !isfinite(v) || !(v >= lo) || !(v <= hi)) {
        return false;
    }
    *out = v;
    return true;
}

int ig_args_decimal_list(const char *s, double *out, int max)
{
    if ((s == NULL) || (out == NULL) || (max < 1)) {
        return -1;
    }
    int n = 0;
    const char *p = s;
    for (;;) {
        char tok[64];
        const char *comma = strchr(p, ',');
        const size_t len = (comma != NULL) ? (size_t)(comma - p) : strlen(p);
        if ((len == 0u) || (len >= sizeof tok)) {
            return -1;
        }
        if (n >= max) {
            return max + 1;
        }
        memcpy(tok, p, len);
        tok[len] = '\0';
        double v = 0.0;
        if (!ig_args_decimal(tok, -HUGE_VAL, HUGE_VAL, &v)) {
            char *end = NULL;
            const double x = strtod(tok, &end);
            return ((*end == '\0') && !isfinite(x)) ? -2 : -1;
        }
        out[n++] = v;
        if (comma == NULL) {
            return n;
        }
        p = comma + 1;
    }
}

bool ig_args_uint(const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    if ((s == NULL) || (s[0] == '\0')) {
        return false;
    }
    for (size_t i = 0u; s[i] != '\0'; i++) {
        if (!is_digit(s[i])) {
            return false;
        }
    }
    char *end = NULL;
    errno = 0;
    const unsigned long long v = strtoull(s, &end, 10);
    if ((errno != 0) || (*end != '\0') || (v < lo) || (v > hi)) {
        return false;
    }
    *out = (uint64_t)v;
    return true;
}

bool ig_args_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out)
{
    uint64_t v = 0u;
    if (!ig_args_uint(s, lo, hi, &v)) {
        return false;
    }
    *out = (uint32_t)v;
    return true;
}

bool ig_args_integer(const char *s, int64_t lo, int64_t hi, int64_t *out)
{
    if ((s == NULL) || (s[0] == '\0')) {
        return false;
    }
    int64_t v = 0;
    if ((s[0] == '0') && ((s[1] == 'x') || (s[1] == 'X'))) {
        uint32_t h = 0u;
        if (!ig_args_hex(s, UINT32_MAX, &h)) {
            return false;
        }
        v = (int64_t)h;
    } else {
        const bool neg = s[0] == '-';
        uint64_t u = 0u;
        if (!ig_args_uint(s + (neg ? 1 : 0), 0u, (uint64_t)INT64_MAX, &u)) {
            return false;
        }
        v = neg ? -(int64_t)u : (int64_t)u;
    }
    if ((v < lo) || (v > hi)) {
        return false;
    }
    *out = v;
    return true;
}

bool ig_args_hex(const char *s, uint32_t hi, uint32_t *out)
{
    if (s == NULL) {
        return false;
    }
    const char *p = s;
    if ((p[0] == '0') && ((p[1] == 'x') || (p[1] == 'X'))) {
        p += 2;
    }
    if ((p[0] == '\0') || (strlen(p) > 8u)) {
        return false;
    }
    for (size_t i = 0u; p[i] != '\0'; i++) {
        if (!is_hex_digit(p[i])) {
            return false;
        }
    }
    const unsigned long long v = strtoull(p, NULL, 16);
    if (v > hi) {
        return false;
    }
    *out = (uint32_t)v;
    return true;
}

static bool in_list(const char *a, const char *const *list)
{
    for (size_t k = 0u; (list != NULL) && (list[k] != NULL); k++) {
        if (strcmp(a, list[k]) == 0) {
            return true;
        }
    }
    return false;
}

bool ig_args_check_repeats(int argc, char *const *argv, int first, const char *prog,
                           const char *const *repeatable, char *err, size_t err_len)
{
    for (int i = (first > 0) ? first : 0; i < argc; i++) {
        const char *a = argv[i];
        if ((a == NULL) || (strncmp(a, "--", 2) != 0) || (a[2] == '\0') || in_list(a, repeatable)) {
            continue;
        }
        for (int j = (first > 0) ? first : 0; j < i; j++) {
            if ((argv[j] != NULL) && (strcmp(argv[j], a) == 0)) {
                if ((err != NULL) && (err_len > 0u)) {
                    (void)snprintf(err, err_len,
                                   "%s: %s given twice (each option at most once; a second value is never "
                                   "silently taken)",
                                   (prog != NULL) ? prog : "?", a);
                }
                return false;
            }
        }
    }
    return true;
}
