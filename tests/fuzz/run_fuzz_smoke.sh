#!/bin/bash
# Runs fuzz target NAME for a fixed number of runs over its checked-in seed
# corpus (tests/fuzz/corpus/NAME), plus every crash reproducer in
# tests/fuzz/regressions/NAME. Every sanitizer finding is fatal (the target
# is built with -fno-sanitize-recover=all; halt_on_error=1 here). Prints
#   fuzz: NAME executions N findings K (corpus C inputs, T s)
# and "1 passed, 0 failed" when the target survives, "0 passed, 1 failed"
# otherwise. FUZZ_SMOKE_RUNS (default 20000), FUZZ_SMOKE_SECONDS (make fuzz).
set -uo pipefail
cd "$(dirname "$0")/../.."
name="$1"
bin="build/fuzz/bin/fuzz_$name"
runs="${FUZZ_SMOKE_RUNS:-20000}"
work="${FUZZ_SMOKE_WORK:-build/fuzz/smoke/$name}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
[ -n "${FUZZ_SMOKE_KEEP:-}" ] || rm -rf "$work"
mkdir -p "$work" "build/fuzz/artifacts/$name"
ok=1
execs=0
findings=0
if [ ! -x "$bin" ]; then
    echo "missing $bin"
    ok=0
    findings=1
else
    if [ -d "tests/fuzz/regressions/$name" ] && [ -n "$(ls -A "tests/fuzz/regressions/$name")" ]; then
        if ! "$bin" -runs=0 tests/fuzz/regressions/$name/* >"$work.regress.log" 2>&1; then
            ok=0
            findings=$((findings + 1))
            tail -n 30 "$work.regress.log"
        fi
        n=$(sed -n 's/^Executed .* in [0-9]* ms$/x/p' "$work.regress.log" | wc -l)
        execs=$((execs + n))
    fi
    if [ -n "${FUZZ_SMOKE_SECONDS:-}" ]; then limit=(-max_total_time="$FUZZ_SMOKE_SECONDS"); else limit=(-runs="$runs"); fi
    start=$(date +%s)
    "$bin" "${limit[@]}" -seed=1 -max_len=4096 -print_final_stats=1 \
        -artifact_prefix="build/fuzz/artifacts/$name/" "$work" "tests/fuzz/corpus/$name" >"$work.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
        ok=0
        findings=$((findings + 1))
        grep -m 5 -E 'runtime error|ERROR: |SUMMARY|Test unit written' "$work.log"
        tail -n 20 "$work.log"
    fi
    n=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$work.log" | tail -n 1)
    execs=$((execs + ${n:-0}))
    ncorp=$(ls -1 "$work" | wc -l)
    echo "fuzz: $name executions $execs findings $findings (corpus $ncorp inputs, $(( $(date +%s) - start )) s)"
fi
if [ "$ok" -eq 1 ] && [ "$execs" -gt 0 ]; then
    echo "1 passed, 0 failed"
else
    [ "$execs" -gt 0 ] || echo "fuzz: $name ran no input"
    echo "0 passed, 1 failed"
    exit 1
fi
