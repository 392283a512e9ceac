#!/bin/bash
# make bench: the monitor step's time (build/bench-monitor) and its
# instruction count per step under callgrind (whole step, and the models
# part alone), for each shipped robot with 3 monitored points.
set -euo pipefail
cd "$(dirname "$0")/../../.."
build/bench-monitor
if ! command -v valgrind >/dev/null 2>&1; then
    echo "bench_monitor.sh: valgrind not found" >&2
    exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
n=2000
instr() { # MODE ROBOT FUNCTION -> instructions per call of FUNCTION
    valgrind --tool=callgrind --callgrind-out-file="$out/cg" --toggle-collect="$3" \
        build/bench-monitor "$1" "$2" $n >/dev/null 2>&1
    local total
    total=$(awk '/^(summary|totals):/ {print $2; exit}' "$out/cg")
    echo $(( total / n ))
}
for r in panda panda_hand iiwa14 ur5e; do
    echo "bench: monitor_step_${r}_instr $(instr --steps $r ig_monitor_step) instr"
    echo "bench: monitor_step_${r}_models_instr $(instr --models $r models_part) instr"
done
