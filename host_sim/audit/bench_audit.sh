#!/bin/sh
# `make bench` figure: the wall time of `ig-audit design` over 1,000,000 configurations
# of the Panda (sweep, fine curve of the collision model, design questions,
# report), 2 threads. Prints "bench: audit_design_1M_s VALUE s".
set -e
out=$(mktemp -d)
t0=$(date +%s.%N)
build/ig-audit design --robot panda --samples 1000000 --seed 1 --out "$out" --quiet >/dev/null
t1=$(date +%s.%N)
rm -rf "$out"
# awk, not bc (bc may be missing, which printed a line without a value)
v=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
case "$v" in
'' | *[!0-9.]*) echo "bench_audit.sh: no wall time ('$t0' .. '$t1')" >&2; exit 1 ;;
esac
echo "bench: audit_design_1M_s $v s"
