/* ig_test_proc: running a program of the build from a test (host only),
 * for the tests of the command-line tools (ig-sim, ig-audit, scripts).
 *
 * Contract:
 * - cmd is a /bin/sh command line run from the current directory (the
 *   tests run from the repository root, as `make test` does).
 * - The captured text is NUL-terminated and cut at cap - 1 bytes; the rest
 *   is read and dropped (the child is never killed by a closed pipe), and
 *   a cut is reported on the test's stderr.
 * - The return value is the command's exit status (0..255), or -1 if it
 *   could not be started or did not exit normally (killed by a signal).
 */
#ifndef IG_TEST_PROC_H
#define IG_TEST_PROC_H

#include <stddef.h>

typedef enum {
    IG_TEST_PROC_MERGE = 0, /* stderr captured with stdout, in order (2>&1) */
    IG_TEST_PROC_DROP = 1,  /* stderr discarded (2>/dev/null) */
    IG_TEST_PROC_PASS = 2   /* stderr left on the test's own stderr */
} ig_test_proc_stderr;

/* Runs cmd and captures its stdout (and stderr as mode says) into out
 * (cap >= 1). */
int ig_test_proc_run(const char *cmd, ig_test_proc_stderr mode, char *out, size_t cap);

/* Runs cmd and captures stdout into out and stderr into err, apart (stderr
 * goes through a temporary file, so both are complete when it returns). */
int ig_test_proc_run_split(const char *cmd, char *out, size_t out_cap, char *err, size_t err_cap);

/* Reads the file a command wrote into buf (cap >= 1), NUL-terminated, cut
 * at cap - 1 bytes; "" if it cannot be opened. Returns the bytes read. */
size_t ig_test_proc_read_file(const char *path, char *buf, size_t cap);

/* Number of '\n' in s (a one-line message has 1). */
int ig_test_proc_lines(const char *s);

#endif
