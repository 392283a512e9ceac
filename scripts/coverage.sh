#!/bin/bash
# Line and branch coverage of the freestanding code (firmware/, models/
# freestanding part, hal sim backend) from the asan test run's gcov data.
set -uo pipefail
cd "$(dirname "$0")/.."
if ! command -v gcovr >/dev/null; then
    echo "coverage: gcovr not installed"
    exit 1
fi
filters=()
for f in ${FS_SRCS:-} ${FS_REAL_SRCS:-}; do
    case "$f" in models/generated/*) continue ;; esac
    filters+=(--filter "$f")
done
gcovr --root . --object-directory build/asan "${filters[@]}" --txt-metric branch --print-summary \
    --gcov-ignore-errors=no_working_dir_found -s 2>/dev/null | tail -n 3 ||
    gcovr --root . "${filters[@]}" -s build/asan 2>/dev/null | tail -n 3
