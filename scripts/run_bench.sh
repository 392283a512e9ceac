#!/bin/bash
# Runs the benchmark commands of `make bench` (BENCH_CMDS) one after the
# other. Each command starts with a path (a word containing '/'); the words
# after it up to the next path are its arguments. Every command prints lines
# "bench: NAME VALUE UNIT". Stops at the first command that fails.
set -uo pipefail
cd "$(dirname "$0")/.."
cmds=()
cur=""
for w in "$@"; do
    if [[ "$w" == */* ]] && [ -n "$cur" ]; then
        cmds+=("$cur")
        cur=""
    fi
    cur="${cur:+$cur }$w"
done
[ -n "$cur" ] && cmds+=("$cur")
echo "bench: machine_load_avg_1min $(cut -d' ' -f1 /proc/loadavg) load"
for c in "${cmds[@]}"; do
    # shellcheck disable=SC2086
    $c || { echo "bench command failed: $c" >&2; exit 1; }
done
