#!/bin/sh
# bench: the wall time of `ig-audit design` over 1,000,000 configurations
# of the Panda (sweep, fine curve of the collision model, design questions,
# report), 2 threads. Prints "bench: audit_design_1M_s VALUE s".
set -e
out=$(mktemp -d)
t0=$(date +%s.%N)
build/ig-audit design --robot panda --samples 1000000 --seed 1 --out "$out" --quiet >/dev/null
t1=$(date +%s.%N)
rm -rf "$out"
echo "bench: audit_design_1M_s $(echo "$t1 - $t0" | bc -l | awk '{printf "%.2f", $1}') s"
