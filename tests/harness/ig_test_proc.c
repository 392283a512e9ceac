/* ig_test_proc: see the header. */
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* Reads all of f into out (cut at cap - 1, the rest dropped); true if cut. */
static int read_all(FILE *f, char *out, size_t cap)
{
    size_t n = fread(out, 1u, cap - 1u, f);
    out[n] = '\0';
    int cut = 0;
    char sink[4096];
    size_t k;
    while ((k = fread(sink, 1u, sizeof sink, f)) > 0u) {
        cut = 1;
    }
    return cut;
}

/* "{ CMD\n} SUFFIX": the redirection applies to the whole command line,
 * also to one with ';' or a pipeline. Caller frees. */
static char *wrap(const char *cmd, const char *suffix)
{
    size_t len = strlen(cmd) + strlen(suffix) + 8u;
    char *full = malloc(len);
    if (full != NULL) {
        (void)snprintf(full, len, "{ %s\n} %s", cmd, suffix);
    }
    return full;
}

static int finish(FILE *p, const char *cmd, int cut, size_t cap)
{
    int st = pclose(p);
    if (cut) {
        fprintf(stderr, "ig_test_proc: output of '%s' cut at %zu bytes\n", cmd, cap - 1u);
    }
    return ((st != -1) && WIFEXITED(st)) ? WEXITSTATUS(st) : -1;
}

int ig_test_proc_run(const char *cmd, ig_test_proc_stderr mode, char *out, size_t cap)
{
    if ((out == NULL) || (cap == 0u)) {
        return -1;
    }
    out[0] = '\0';
    const char *suffix = (mode == IG_TEST_PROC_MERGE) ? "2>&1" : ((mode == IG_TEST_PROC_DROP) ? "2>/dev/null" : "");
    char *full = wrap(cmd, suffix);
    if (full == NULL) {
        return -1;
    }
    FILE *p = popen(full, "r");
    free(full);
    if (p == NULL) {
        return -1;
    }
    int cut = read_all(p, out, cap);
    return finish(p, cmd, cut, cap);
}

int ig_test_proc_run_split(const char *cmd, char *out, size_t out_cap, char *err, size_t err_cap)
{
    if ((out == NULL) || (out_cap == 0u) || (err == NULL) || (err_cap == 0u)) {
        return -1;
    }
    out[0] = '\0';
    err[0] = '\0';
    char path[] = "/tmp/ig_test_proc_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) {
        return -1;
    }
    (void)close(fd);
    char suffix[sizeof path + 8u];
    (void)snprintf(suffix, sizeof suffix, "2>%s", path);
    char *full = wrap(cmd, suffix);
    FILE *p = (full != NULL) ? popen(full, "r") : NULL;
    free(full);
    if (p == NULL) {
        (void)unlink(path);
        return -1;
    }
    int cut = read_all(p, out, out_cap);
    int st = finish(p, cmd, cut, out_cap);
    FILE *e = fopen(path, "r");
    if (e != NULL) {
        if (read_all(e, err, err_cap)) {
            fprintf(stderr, "ig_test_proc: stderr of '%s' cut at %zu bytes\n", cmd, err_cap - 1u);
        }
        (void)fclose(e);
    }
    (void)unlink(path);
    return st;
}

size_t ig_test_proc_read_file(const char *path, char *buf, size_t cap)
{
    if ((buf == NULL) || (cap == 0u)) {
        return 0u;
    }
    buf[0] = '\0';
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return 0u;
    }
    size_t n = fread(buf, 1u, cap - 1u, f);
    buf[n] = '\0';
    (void)fclose(f);
    return n;
}

int ig_test_proc_lines(const char *s)
{
    int n = 0;
    for (; (s != NULL) && (*s != '\0'); s++) {
        n += (*s == '\n') ? 1 : 0;
    }
    return n;
}
