/* ig_audit_report: small helpers both audits use to write their reports
 * (host): the output directory, numbers in text that never print "nan"
 * where a reader expects a value, and JSON strings. */
#ifndef IG_AUDIT_REPORT_H
#define IG_AUDIT_REPORT_H

/* a double NaN (NAN is a float constant) */
#define IG_AUDIT_NAN ((double)NAN)

#include <stdbool.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>

/* Creates dir (one level, mode 0755) if it does not exist. false with a
 * message in err if it cannot. */
bool ig_audit_mkdir(const char *dir, char *err, size_t err_len);

/* dir + "/" + name into buf; false if it does not fit. */
bool ig_audit_path(char *buf, size_t len, const char *dir, const char *name);

/* Opens dir/name for writing, atomically: the text goes to a temporary
 * file beside it (dir/.name.tmp.PID) that ig_audit_close_ok renames over
 * dir/name, so a reader never sees a half-written report and a failed write
 * never replaces an earlier file with a partial one. NULL with "--out: ..."
 * in err if the path does not fit or the file cannot be created. At most
 * IG_AUDIT_MAX_OPEN files are open this way at once. */
#define IG_AUDIT_MAX_OPEN 8
FILE *ig_audit_open_in(const char *dir, const char *name, char *err, size_t err_len);
/* The same for a whole path (path + ".tmp.PID" is the temporary). */
FILE *ig_audit_open_path(const char *path);

/* Closes f; true only if ok, f had no write error, fclose succeeded and
 * (for a file of ig_audit_open_in/_path) the rename to its final name did;
 * otherwise the temporary is removed and the final name left as it was
 * (so a full disk is not reported as a written report). */
bool ig_audit_close_ok(FILE *f, bool ok);

/* A run that ends without a result: if dir exists, its earlier verdict is
 * withdrawn: report.md is replaced (atomically) by one saying
 * "Result: NONE: the audit did not complete (why)", and the machine-readable
 * verdicts (findings.json, results.json) are removed. Returns false if dir
 * exists but the report could not be replaced. */
bool ig_audit_withdraw(const char *dir, const char *tool, const char *why);

/* A number for Markdown/CSV: "%.*f", or "-" when not finite. */
const char *ig_audit_num(char *buf, size_t len, double x, int decimals);

/* A number for JSON: %.9g, or null when not finite. */
void ig_audit_json_num(FILE *f, double x);
/* A JSON string literal (quotes and escapes). */
void ig_audit_json_str(FILE *f, const char *s);
/* A further member of a JSON object: `, "key": ` then the value as
 * ig_audit_json_num / ig_audit_json_str write it. key is written as is. */
void ig_audit_json_key_num(FILE *f, const char *key, double x);
void ig_audit_json_key_str(FILE *f, const char *key, const char *s);

/* The configuration's settings weaker than the defaults, each accepted
 * with an override (firmware/targets/linux/ig_config_file.h); what both
 * audits flag. config_file NULL/"" = the defaults were used. */
typedef struct {
    char config_file[256];
    size_t n;
    char key[16][48];
    char value[16][64];
    char reference[16][96];
    char reason[16][160];
    unsigned line[16];
    unsigned override_line[16];
} ig_audit_weakened;

/* Writes the "## Settings weaker than the defaults" section (a "none"
 * line when there are none). */
void ig_audit_report_weakened(FILE *f, const ig_audit_weakened *w);

/* One line per weakened setting on stdout-like f, prefixed with prog. */
void ig_audit_print_weakened(FILE *f, const char *prog, const ig_audit_weakened *w);

/* Writes one report file's content; ctx is the audit's result. */
typedef void (*ig_audit_write_fn)(FILE *f, const void *ctx);

/* Creates dir/name, fills it with write(f, ctx) and closes it. false with
 * a message in err only if the file cannot be created (the caller stops);
 * a write or close error clears *ok instead, so the caller can go on with
 * its other files and still report the failure. */
bool ig_audit_write_file(const char *dir, const char *name, ig_audit_write_fn write, const void *ctx, bool *ok,
                         char *err, size_t err_len);

/* The UTC time now, ISO 8601, for the report header. */
void ig_audit_now_utc(char *buf, size_t len);

#endif
