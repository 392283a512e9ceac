#!/bin/bash
# demo_bus.sh OUTDIR sync|rt: the demo's run with the monitor over vcan0
# (started by build/ig-demo through tests/hil/with_vcan.sh): the real
# build/impactguard and build/ig-plant as separate processes, the plant
# printing the live view and writing OUTDIR/trace.csv. sync = bus-
# synchronous pacing (user-mode Linux), rt = real time (host vcan).
cd "$(dirname "$0")/../.."
out="$1"
pace="${2:-sync}"
mkdir -p "$out"
printf 'bus.fd = true\nbus.data_bitrate = 5000000\n' >"$out/fd.cfg"
# SCHED_BATCH for this shell and its children: fewer context switches (docs/simulator.md)
command -v chrt >/dev/null && chrt -b -p 0 $$ >/dev/null 2>&1
if [ "$pace" = sync ]; then tick=sync; else tick=timer; fi
# the demo is a fresh start of a bench: its own restart marker, none left over
rm -f "$out/monitor.marker"
build/impactguard --can vcan0 --robot panda --rate 1000 --config "$out/fd.cfg" --tick "$tick" \
    --run-marker "$out/monitor.marker" \
    --quiet >"$out/monitor.out" 2>&1 &
mon=$!
sleep 0.3
timeout -s TERM 100 build/ig-plant --can vcan0 --fd --pace "$pace" --answer-timeout-ms 3000 \
    --scenario host_sim/scenarios/demo_face.scn --view --trace "$out/trace.csv" --monitor-pid "$mon"
rc=$?
kill -TERM "$mon" 2>/dev/null
for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$mon" 2>/dev/null || break; sleep 0.2; done
kill -KILL "$mon" 2>/dev/null
exit "$rc"
