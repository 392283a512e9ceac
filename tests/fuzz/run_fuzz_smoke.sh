#!/bin/bash
# Runs fuzz target NAME for a fixed number of runs over its checked-in seed
# corpus (tests/fuzz/corpus/NAME), plus every crash reproducer in
# tests/fuzz/regressions/NAME. Prints "1 passed, 0 failed" when the target
# survives, "0 passed, 1 failed" otherwise.
set -uo pipefail
cd "$(dirname "$0")/../.."
name="$1"
bin="build/fuzz/bin/fuzz_$name"
runs="${FUZZ_SMOKE_RUNS:-20000}"
work="build/fuzz/smoke/$name"
rm -rf "$work"
mkdir -p "$work"
ok=1
if [ ! -x "$bin" ]; then
    echo "missing $bin"
    ok=0
else
    if [ -d "tests/fuzz/regressions/$name" ] && [ -n "$(ls -A "tests/fuzz/regressions/$name")" ]; then
        "$bin" -runs=0 tests/fuzz/regressions/$name/* || ok=0
    fi
    "$bin" -runs="$runs" -seed=1 -max_len=4096 "$work" "tests/fuzz/corpus/$name" || ok=0
fi
if [ "$ok" -eq 1 ]; then
    echo "1 passed, 0 failed"
else
    echo "0 passed, 1 failed"
    exit 1
fi
