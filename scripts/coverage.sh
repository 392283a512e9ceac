#!/bin/bash
# Line and branch coverage of the freestanding code (firmware/, the
# freestanding part of models/, hal/ sim and FDCAN backends), from the gcov
# data the ASan test run leaves in build/asan. Prints the per-file table to
# build/coverage.txt and a summary per folder (goal: >= 90 % of lines in
# firmware/ and in models/). Generated tables and bench helpers are left out.
# Environment: FS_SRCS, FS_REAL_SRCS (from the Makefile).
set -uo pipefail
cd "$(dirname "$0")/.."
if ! command -v gcovr >/dev/null; then
    echo "coverage: gcovr not installed"
    exit 1
fi
filters=()
for f in ${FS_SRCS:-} ${FS_REAL_SRCS:-}; do
    case "$f" in models/generated/* | */bench/*) continue ;; esac
    filters+=(--filter "$f")
done
# gcovr 5.2 stops at a negative branch count that gcov can print for code run
# by several processes at once; skip such lines rather than lose the report.
if ! gcovr --root . --gcov-ignore-parse-errors "${filters[@]}" build/asan >build/coverage.txt 2>build/coverage.err; then
    echo "coverage: gcovr failed (build/coverage.err)"
    exit 1
fi
gcovr --root . --gcov-ignore-parse-errors "${filters[@]}" --branches build/asan >build/coverage-branches.txt 2>/dev/null
for dir in firmware models hal; do
    awk -v d="$dir/" 'index($1, d) == 1 && NF >= 4 && $2 ~ /^[0-9]+$/ { t += $2; c += $3 }
        END { if (t > 0) printf "coverage: %-9s lines %5.1f %% (%d of %d)\n", d, 100.0 * c / t, c, t }' build/coverage.txt
done
grep -E '^TOTAL' build/coverage.txt | awk '{ printf "coverage: all       lines %s (%d of %d)\n", $4, $3, $2 }'
grep -E '^TOTAL' build/coverage-branches.txt | awk '{ printf "coverage: all       branches %s (%d of %d)\n", $4, $3, $2 }'
