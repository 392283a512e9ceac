/* ig_audit_report: shared report helpers (see the header). */
#include "host_sim/audit/ig_audit_report.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

bool ig_audit_mkdir(const char *dir, char *err, size_t err_len)
{
    struct stat st;
    if (stat(dir, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            return true;
        }
        (void)snprintf(err, err_len, "--out: %s exists and is not a directory", dir);
        return false;
    }
    if (mkdir(dir, 0755) != 0) {
        (void)snprintf(err, err_len, "--out: cannot create %s (%s)", dir, strerror(errno));
        return false;
    }
    return true;
}

bool ig_audit_path(char *buf, size_t len, const char *dir, const char *name)
{
    int n = snprintf(buf, len, "%s/%s", dir, name);
    return (n > 0) && ((size_t)n < len);
}

FILE *ig_audit_open_in(const char *dir, const char *name, char *err, size_t err_len)
{
    char path[1024];
    if (!ig_audit_path(path, sizeof path, dir, name)) {
        (void)snprintf(err, err_len, "--out: path too long");
        return NULL;
    }
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        (void)snprintf(err, err_len, "--out: cannot write %s", path);
    }
    return f;
}

bool ig_audit_close_ok(FILE *f, bool ok)
{
    ok = (ferror(f) == 0) && ok;
    return (fclose(f) == 0) && ok;
}

const char *ig_audit_num(char *buf, size_t len, double x, int decimals)
{
    if (!isfinite(x)) {
        (void)snprintf(buf, len, "-");
    } else {
        (void)snprintf(buf, len, "%.*f", decimals, x);
    }
    return buf;
}

void ig_audit_json_num(FILE *f, double x)
{
    if (isfinite(x)) {
        fprintf(f, "%.9g", x);
    } else {
        fputs("null", f);
    }
}

void ig_audit_json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; (s != NULL) && (*s != '\0'); s++) {
        unsigned char c = (unsigned char)*s;
        if ((c == '"') || (c == '\\')) {
            fputc('\\', f);
            fputc((int)c, f);
        } else if (c < 0x20u) {
            fprintf(f, "\\u%04x", (unsigned)c);
        } else {
            fputc((int)c, f);
        }
    }
    fputc('"', f);
}

void ig_audit_json_key_num(FILE *f, const char *key, double x)
{
    fprintf(f, ", \"%s\": ", key);
    ig_audit_json_num(f, x);
}

void ig_audit_json_key_str(FILE *f, const char *key, const char *s)
{
    fprintf(f, ", \"%s\": ", key);
    ig_audit_json_str(f, s);
}

bool ig_audit_write_file(const char *dir, const char *name, ig_audit_write_fn write, const void *ctx, bool *ok,
                         char *err, size_t err_len)
{
    FILE *f = ig_audit_open_in(dir, name, err, err_len);
    if (f == NULL) {
        return false;
    }
    write(f, ctx);
    *ok = ig_audit_close_ok(f, *ok);
    return true;
}

void ig_audit_now_utc(char *buf, size_t len)
{
    time_t t = time(NULL);
    struct tm tmv;
    if (gmtime_r(&t, &tmv) == NULL) {
        (void)snprintf(buf, len, "unknown");
        return;
    }
    (void)strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tmv);
}

void ig_audit_report_weakened(FILE *f, const ig_audit_weakened *w)
{
    fprintf(f, "## Settings weaker than the defaults\n\n");
    if ((w == NULL) || (w->config_file[0] == '\0')) {
        fprintf(f, "None: the defaults were used (no configuration file given).\n\n");
        return;
    }
    if (w->n == 0u) {
        fprintf(f, "None in `%s`: every setting is at or stricter than its default and the published "
                   "tolerances.\n\n",
                w->config_file);
        return;
    }
    fprintf(f, "**%zu setting(s) in `%s` weaken the defaults**, each accepted only with its override "
               "(docs/configuration.md, Overrides); the results are for these settings.\n\n"
               "| key | value | weaker than | override reason | lines |\n|---|---|---|---|---|\n",
            w->n, w->config_file);
    for (size_t i = 0u; i < w->n; i++) {
        fprintf(f, "| `%s` | %s | %s | %s | %u, override %u |\n", w->key[i], w->value[i], w->reference[i],
                w->reason[i], w->line[i], w->override_line[i]);
    }
    fprintf(f, "\n");
}

void ig_audit_print_weakened(FILE *f, const char *prog, const ig_audit_weakened *w)
{
    if (w == NULL) {
        return;
    }
    for (size_t i = 0u; i < w->n; i++) {
        fprintf(f, "%s: WEAKENED %s = %s (%s), override at %s:%u: %s\n", prog, w->key[i], w->value[i],
                w->reference[i], w->config_file, w->override_line[i], w->reason[i]);
    }
}
