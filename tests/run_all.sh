#!/bin/bash
# Runs every suite of `make test` and prints one summary line at the end:
# "N passed, N failed[, N skipped]". Each suite is a program or script whose
# last line of that form is added up; a suite that ends without one (crash,
# timeout) counts as one failure. Logs: build/test-logs/.
# Environment (from the Makefile): TEST_SCRIPTS, FUZZ_TARGETS, FS_SRCS.
set -uo pipefail
cd "$(dirname "$0")/.."
# every sanitizer finding ends the run that made it (the builds also use
# -fno-sanitize-recover=all); the options reach every suite and its children
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
LOGDIR=build/test-logs
rm -rf "$LOGDIR"
mkdir -p "$LOGDIR"
total_pass=0
total_fail=0
total_skip=0
failed_suites=()

# run_suite NAME TIMEOUT_S CMD...
run_suite() {
    local name="$1" tmo="$2"
    shift 2
    local log="$LOGDIR/${name//\//_}.log"
    local start end rc line p f s
    start=$(date +%s.%N)
    timeout --kill-after=10 "$tmo" "$@" >"$log" 2>&1
    rc=$?
    end=$(date +%s.%N)
    line=$(grep -E '^([A-Za-z_-]+: )?[0-9]+ passed, [0-9]+ failed(, [0-9]+ skipped)?$' "$log" | tail -n 1 || true)
    if [ -z "$line" ]; then
        p=0
        f=1
        s=0
        line="no summary line (exit $rc)"
    else
        p=$(sed -E 's/^([A-Za-z_-]+: )?([0-9]+) passed.*/\2/' <<<"$line")
        f=$(sed -E 's/.* ([0-9]+) failed.*/\1/' <<<"$line")
        s=$(sed -nE 's/.* ([0-9]+) skipped.*/\1/p' <<<"$line")
        s=${s:-0}
        if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
            f=1
            line="$line (but exit $rc)"
        fi
    fi
    total_pass=$((total_pass + p))
    total_fail=$((total_fail + f))
    total_skip=$((total_skip + s))
    printf '%-48s %s  [%.1fs]\n' "$name" "$line" "$(echo "$end - $start" | bc 2>/dev/null || echo 0)"
    if [ "$f" -ne 0 ]; then
        failed_suites+=("$name")
        echo "---- $log (last 40 lines) ----"
        tail -n 40 "$log"
        echo "----"
    fi
}

echo "== static gates"
run_suite gates 900 scripts/check_gates.sh

echo "== unit, property and integration tests (gcc -O2)"
for t in $(find build/host/tests -type f -perm -u+x 2>/dev/null | sort); do
    run_suite "${t#build/host/}" 900 "$t"
done

echo "== the same under AddressSanitizer + UBSan"
find build/asan -name '*.gcda' -delete 2>/dev/null || true
for t in $(find build/asan/tests -type f -perm -u+x 2>/dev/null | sort); do
    run_suite "asan/${t#build/asan/}" 1800 "$t"
done

echo "== fuzz targets (short fixed runs on the checked-in corpus)"
for f in ${FUZZ_TARGETS:-}; do
    run_suite "fuzz/$f" 600 tests/fuzz/run_fuzz_smoke.sh "$f"
done

echo "== suites run as scripts (target, HIL, tools)"
for s in ${TEST_SCRIPTS:-}; do
    run_suite "${s#tests/}" 1800 "$s"
done

echo "== coverage of the freestanding code (asan run, gcovr)"
scripts/coverage.sh || echo "coverage: report failed"

if [ ${#failed_suites[@]} -gt 0 ]; then
    echo "failed suites: ${failed_suites[*]}"
fi
if [ "$total_skip" -gt 0 ]; then
    echo "$total_pass passed, $total_fail failed, $total_skip skipped"
else
    echo "$total_pass passed, $total_fail failed"
fi
[ "$total_fail" -eq 0 ]
