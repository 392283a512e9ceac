/* ig_audit_report: shared report helpers (see the header). */
#include "host_sim/audit/ig_audit_report.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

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

/* the files open for an atomic write: temporary and final name */
typedef struct {
    FILE *f;
    char tmp[1100];
    char final[1024];
} atomic_file;
static atomic_file g_open[IG_AUDIT_MAX_OPEN];

FILE *ig_audit_open_path(const char *path)
{
    atomic_file *slot = NULL;
    for (size_t i = 0u; (i < IG_AUDIT_MAX_OPEN) && (slot == NULL); i++) {
        if (g_open[i].f == NULL) {
            slot = &g_open[i];
        }
    }
    int n = snprintf(slot != NULL ? slot->final : NULL, slot != NULL ? sizeof slot->final : 0u, "%s", path);
    if ((slot == NULL) || (n < 0) || ((size_t)n >= sizeof slot->final)) {
        return NULL;
    }
    /* the temporary: same directory (rename stays within one file system),
     * hidden, unique per process */
    const char *base = strrchr(path, '/');
    int dlen = (base != NULL) ? (int)(base - path + 1) : 0;
    n = snprintf(slot->tmp, sizeof slot->tmp, "%.*s.%s.tmp.%ld", dlen, path, (base != NULL) ? base + 1 : path,
                 (long)getpid());
    if ((n < 0) || ((size_t)n >= sizeof slot->tmp)) {
        return NULL;
    }
    slot->f = fopen(slot->tmp, "w");
    return slot->f;
}

FILE *ig_audit_open_in(const char *dir, const char *name, char *err, size_t err_len)
{
    char path[1024];
    if (!ig_audit_path(path, sizeof path, dir, name)) {
        (void)snprintf(err, err_len, "--out: path too long");
        return NULL;
    }
    FILE *f = ig_audit_open_path(path);
    if (f == NULL) {
        (void)snprintf(err, err_len, "--out: cannot write %s", path);
    }
    return f;
}

bool ig_audit_close_ok(FILE *f, bool ok)
{
    atomic_file *slot = NULL;
    for (size_t i = 0u; (i < IG_AUDIT_MAX_OPEN) && (slot == NULL); i++) {
        if ((f != NULL) && (g_open[i].f == f)) {
            slot = &g_open[i];
        }
    }
    ok = (ferror(f) == 0) && ok;
    ok = (fclose(f) == 0) && ok;
    if (slot != NULL) {
        slot->f = NULL;
        if (ok && (rename(slot->tmp, slot->final) != 0)) {
            ok = false;
        }
        if (!ok) {
            (void)remove(slot->tmp);
        }
    }
    return ok;
}

bool ig_audit_withdraw(const char *dir, const char *tool, const char *why)
{
    struct stat st;
    if ((dir == NULL) || (stat(dir, &st) != 0) || !S_ISDIR(st.st_mode)) {
        return true; /* nothing earlier to withdraw */
    }
    static const char *const verdicts[] = {"findings.json", "results.json"};
    char path[1024];
    for (size_t i = 0u; i < sizeof verdicts / sizeof verdicts[0]; i++) {
        if (ig_audit_path(path, sizeof path, dir, verdicts[i])) {
            (void)remove(path);
        }
    }
    char err[64];
    FILE *f = ig_audit_open_in(dir, "report.md", err, sizeof err);
    if (f == NULL) {
        return false;
    }
    char when[40];
    ig_audit_now_utc(when, sizeof when);
    fprintf(f, "# %s: no result\n\n**Result: NONE: the audit did not complete (%s).** Any earlier result in this "
               "directory was withdrawn at %s; the other files here are from an earlier run and are not a verdict.\n",
            tool, why, when);
    return ig_audit_close_ok(f, true);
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
