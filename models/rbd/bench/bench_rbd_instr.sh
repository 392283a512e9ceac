#!/bin/bash
# Instructions per full reflected-mass evaluation (host x86-64, gcc -O2),
# counted by valgrind's callgrind: the total Ir of a run with N2 evaluations
# minus one with N1, over N2 - N1 (so start-up and model init cancel).
# Prints "bench: rbd_eval_ROBOT_{f,d}_instr VALUE instr".
set -euo pipefail
cd "$(dirname "$0")/../../.."
bin=build/bench_rbd
n1=2000
n2=12000
ir() { # ROBOT PREC N
    local out
    out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" --robot "$1" --prec "$2" --iters "$3" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    [ -n "$out" ] || { echo "bench_rbd_instr: callgrind gave no count for $1 $2" >&2; exit 1; }
    echo "$out"
}
for robot in panda panda_hand iiwa14 ur5e; do
    for prec in f d; do
        a=$(ir "$robot" "$prec" "$n1")
        b=$(ir "$robot" "$prec" "$n2")
        echo "bench: rbd_eval_${robot}_${prec}_instr $(( (b - a) / (n2 - n1) )) instr"
    done
done
