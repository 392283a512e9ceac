#!/bin/bash
# HIL suite over vcan (make hil; part of make test through TEST_SCRIPTS):
# the real build/impactguard and build/ig-plant as separate processes on
# vcan0, recorded with candump -l, in ONE with_vcan.sh run (one user-mode
# Linux boot when the kernel has no CAN). Never skips: a missing binary,
# interface or tool is a failure. docs/simulator.md "HIL suite".
#
# Pacing (docs/simulator.md "Two pacing modes"):
#   host vcan  real time: the monitor on its 1 kHz timer (--tick timer), the
#              plant on absolute deadlines (--pace rt); jitter is checked;
#   UML        bus-synchronous: the plant is the time master (--pace sync),
#              the monitor runs one cycle per SYNC (--tick sync); one system
#              call costs 100-350 us there, so 1 kHz in real time is
#              impossible, and every figure is the measured wall clock in UML.
# HIL_PACE=rt|sync overrides the choice. Every run is bounded (timeout).
cd "$(dirname "$0")/../.."
if [ "${1:-}" != "--inner" ]; then
    WITH_VCAN_MEM=${WITH_VCAN_MEM:-512M} WITH_VCAN_TIMEOUT=${WITH_VCAN_TIMEOUT:-900} \
        exec tests/hil/with_vcan.sh tests/hil/hil_vcan.sh --inner
fi
set -u
pass=0
fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
W=$(mktemp -d /tmp/hil.XXXXXX)
# the logs of the last run stay in build/hil/last for inspection
keep_logs() { kill $(jobs -p) 2>/dev/null; mkdir -p build/hil; rm -rf build/hil/last; mv "$W" build/hil/last 2>/dev/null || rm -rf "$W"; }
trap keep_logs EXIT
T0=$(date +%s)
section() { echo "hil: [$(( $(date +%s) - T0 )) s] $*"; }
env_name="${WITH_VCAN_ENV:-?}"
pace="${HIL_PACE:-}"
if [ -z "$pace" ]; then
    if [ "$env_name" = uml ]; then pace=sync; else pace=rt; fi
fi
echo "hil: environment $env_name, pacing $pace ($([ "$pace" = sync ] && echo "bus-synchronous: figures are wall-clock in this environment, simulated time advances one period per answered cycle" || echo "real time, 1 kHz timers"))"
MON_BIN="${HIL_IMPACTGUARD:-build/impactguard}"
for b in "$MON_BIN" build/ig-plant build/hil/ig-hil-check; do
    [ -x "$b" ] || { bad "missing $b"; echo "$pass passed, $fail failed"; exit 1; }
done
for t in candump cansend; do
    command -v "$t" >/dev/null || { bad "missing $t (can-utils)"; echo "$pass passed, $fail failed"; exit 1; }
done
printf 'bus.fd = true\nbus.data_bitrate = 5000000\n' >"$W/fd.cfg"
if [ "$pace" = sync ]; then
    MON_TICK=(--tick sync --tick-timeout-ms 3000)
    PLANT_PACE=(--pace sync --answer-timeout-ms 3000)
else
    MON_TICK=(--tick timer)
    PLANT_PACE=(--pace rt)
fi
# SCHED_BATCH: a woken process does not preempt the running one, so a cycle's
# frames are sent and read in batches (fewer context switches: in UML each
# costs more than a system call); candump gets a larger share (nice -5) and a
# 32 MB socket buffer so it never drops while it lags.
# (set once for this shell: every process it starts inherits the policy,
# which saves an exec per process; an exec costs 0.1-0.3 s in UML)
batch="SCHED_OTHER"
command -v chrt >/dev/null && chrt -b -p 0 $$ >/dev/null 2>&1 && batch="SCHED_BATCH"
echo "hil: scheduling policy of the processes: $batch"
ALL_IDS="vcan0"
LONG_IDS="vcan0,11F:7FF,10F:7FF"

# run_pair NAME SCENARIO CANDUMP_SPEC LIMIT_S [PLANT_ARGS...]: monitor + plant
# + candump; log in $W/NAME.log, plant output in $W/NAME.out; returns the
# plant's exit status (124 when LIMIT_S of wall clock ran out).
run_pair() {
    local name="$1" scn="$2" spec="$3" limit="$4"
    shift 4
    nice -n -5 candump -r 33554432 -L "$spec" >"$W/$name.log" 2>/dev/null &
    local cd=$!
    "$MON_BIN" --can vcan0 --robot panda --rate 1000 --config "$W/fd.cfg" "${MON_TICK[@]}" \
        >"$W/$name.mon" 2>&1 &
    local mon=$!
    sleep 0.3
    timeout -s TERM "$limit" build/ig-plant --can vcan0 --fd --quiet "${PLANT_PACE[@]}" \
        --scenario "$scn" --monitor-pid "$mon" "$@" >"$W/$name.out" 2>&1
    local rc=$?
    kill -TERM "$mon" 2>/dev/null
    for _ in 1 2 3 4 5; do kill -0 "$mon" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$mon" 2>/dev/null
    wait "$mon" 2>/dev/null
    # candump lags behind under load: let it drain its queue (the log stops growing)
    local s1=-1 s2 i
    for ((i = 0; i < 100; i++)); do
        s2=$(stat -c %s "$W/$name.log")
        [ "$s1" = "$s2" ] && break
        s1=$s2
        sleep 0.2
    done
    kill -INT "$cd" 2>/dev/null
    wait "$cd" 2>/dev/null
    grep 'ig-plant: result' "$W/$name.out" | sed "s/^ig-plant: result /  $name: /"
    return $rc
}
field() { sed -n "s/.* $2=\([^ ]*\).*/\1/p" "$W/$1.out" | head -1; }

t_suite=$(date +%s)
section "1. fault scenarios of the plant"
# 1. every fault scenario of the plant reaches the safe stop in time (or is rejected)
for s in host_sim/scenarios/fault_*.scn; do
    n=$(basename "$s" .scn)
    within=$(sed -n 's/^expect safe_stop within_ms *\([0-9.]*\).*/\1/p' "$s")
    if run_pair "$n" "$s" "$ALL_IDS" 120 --end-after-stop-ms 300; then
        ok "$n: $( [ -n "$within" ] && echo "safe stop $(field "$n" stop_state_ms) ms after the fault (documented limit ${within} ms)" || echo "faulty frames rejected, no stop needed")"
    else
        bad "$n (exit $?)"
        tail -n 3 "$W/$n.out" "$W/$n.mon"
    fi
done

section "2. faults from outside (cansend)"
# 2. faults injected from outside with cansend (the plant holds each cycle
#    of the window until an injected frame arrived: one per cycle)
cat >"$W/ext.scn" <<'SCN'
robot panda
duration_s 2.0
start 0 -0.3 0 -2.2 0 2.0 0.8
move_cart 0.6 -0.4 0.45 speed 0.3 accel 2
move_cart 0.6 0.0 0.45 speed 0.2 accel 2
SCN
for kind in crc:--ext-replace-state counter_jump:--ext-replace-state spoof:; do
    k=${kind%%:*}
    extra=${kind#*:}
    name="cansend_$k"
    # documented reaction (docs/monitor.md): input faults -> SAFE_STOP on the
    # 6th faulty cycle; missing valid joint states -> data_loss after 3 stale
    # cycles (category 0). 10 ms covers both with the status one cycle late.
    rm -f "$W/ext.go"
    build/ig-plant --forge "$k" --robot panda --count 400 >"$W/forge.$k"
    ( for _ in $(seq 1 1200); do [ -f "$W/ext.go" ] && break; sleep 0.1; done
      while read -r f; do
          [ -f "$W/ext.go" ] || break
          cansend vcan0 "$f" 2>/dev/null
      done <"$W/forge.$k" ) &
    inj=$!
    if run_pair "$name" "$W/ext.scn" "$ALL_IDS" 180 --ext-window 1.2,0.012 $extra --ext-signal "$W/ext.go" \
        --expect-stop-ms 10 --end-after-stop-ms 200; then
        ok "$name: safe stop $(field "$name" stop_state_ms) ms after the first injected frame (limit 10 ms)"
    else
        bad "$name: $(grep 'ig-plant: result' "$W/$name.out" | cut -c1-200)"
    fi
    rm -f "$W/ext.go"
    wait "$inj" 2>/dev/null
done

section "3. demo sweep and the independent limit check"
# 3. the demo sweep over vcan: contact within tolerance; independent limit check
if run_pair demo host_sim/scenarios/demo_face.scn "$ALL_IDS" 240 && grep -q 'within_tolerance=1' "$W/demo.out"; then
    ok "demo_face over vcan: contact $(field demo contact) at $(field demo speed_m_s) m/s, $(field demo peak_force_N) N, within tolerance"
else
    bad "demo_face over vcan"
fi
if build/hil/ig-hil-check --robot panda "$W/demo.log" >"$W/demo.chk"; then
    ok "limit check (demo log): $(sed -n 's/^hil-check: //p' "$W/demo.chk" | head -1)"
else
    bad "limit check (demo log)"
    cat "$W/demo.chk"
fi
# the check can fail: the same log with every clamped command x3 must violate
if ! build/hil/ig-hil-check --robot panda --scale 3 --quiet "$W/demo.log" >"$W/demo3.chk" &&
    grep -q 'violations [1-9]' "$W/demo3.chk"; then
    ok "limit check detects commands 3x the clamp ($(grep -o 'violations [0-9]*' "$W/demo3.chk"))"
else
    bad "limit check did not detect commands 3x the clamp"
fi

section "4. python-can client and the DBC"
# 4. python-can client reading STATUS frames from vcan0, decoded through the DBC (canmatrix)
cat >"$W/ext2.scn" <<'SCN'
robot panda
duration_s 1.5
start 0 -0.3 0 -2.2 0 2.0 0.8
move_cart 0.6 -0.4 0.45 speed 0.3 accel 2
SCN
if [ -f firmware/impactguard.dbc ]; then
    /usr/bin/python3 - "$W/py.ready" >"$W/pycan.out" 2>"$W/pycan.err" <<'PY' &
import sys, can, canmatrix.formats
db = canmatrix.formats.loadp_flat("firmware/impactguard.dbc")
fr = db.frame_by_id(canmatrix.ArbitrationId(0x100))
bus = can.interface.Bus(channel="vcan0", interface="socketcan", fd=True,
                        can_filters=[{"can_id": 0x100, "can_mask": 0x7FF}])
open(sys.argv[1], "w").close()
n = 0; states = set(); sig = {}
while n < 200:
    m = bus.recv(timeout=60.0)
    if m is None:
        break
    sig = fr.decode(bytes(m.data))
    n += 1
    for k, v in sig.items():
        if k.lower().endswith("state") and "stop" not in k.lower():
            states.add(str(v.raw_value))
bus.shutdown()
print("python-can read %d STATUS frames from vcan0; decoded signals %s; states seen %s"
      % (n, sorted(sig.keys())[:6], sorted(states)))
sys.exit(0 if n >= 200 else 1)
PY
    py=$!
    for _ in $(seq 1 1200); do [ -f "$W/py.ready" ] && break; kill -0 $py 2>/dev/null || break; sleep 0.1; done
    section "   python-can ready"
    run_pair dbc "$W/ext2.scn" "vcan0,100:7FF" 120 >/dev/null
    if wait $py; then ok "$(cat "$W/pycan.out")"; else bad "python-can + DBC decode: $(tail -n 2 "$W/pycan.err") $(cat "$W/pycan.out")"; fi
    else
    bad "firmware/impactguard.dbc missing: cannot decode the status frames through the DBC"
fi

section "5. 60 s at 1 kHz"
# 5. 60 s at 1 kHz, 7 joints: every cycle answered; latency, cycle time, overruns
cat >"$W/long.scn" <<'SCN'
robot panda
duration_s 60
start 0 -0.3 0 -2.2 0 2.0 0.8
SCN
for i in $(seq 1 30); do
    echo "move_joint 0.5 -0.2 0.3 -2.0 0.2 2.1 0.9 speed 0.4 timeout_s 3" >>"$W/long.scn"
    echo "move_joint -0.5 -0.4 -0.3 -2.3 -0.2 1.9 0.7 speed 0.4 timeout_s 3" >>"$W/long.scn"
done
run_pair long "$W/long.scn" "$LONG_IDS" 400
build/hil/ig-hil-check --robot panda "$W/long.log" >"$W/long.chk"
chk=$?
sed 's/^/  /' "$W/long.chk"
echo "  plant: $(field long cycles) cycles in $(field long wall_s) s wall clock, overruns $(field long overruns), answer timeouts $(field long timeouts)"
[ "$pace" = sync ] && echo "  (bus-synchronous pacing in $env_name: the times above are measured wall clock there; a cycle longer than 1 ms is not an overrun of the monitor, simulated time waits for it)"
un=$(sed -n 's/^hil-figures: unanswered \([0-9]*\) of \([0-9]*\)/\1 \2/p' "$W/long.chk")
set -- $un
if [ "$(field long cycles)" = 60000 ] && [ "${2:-0}" -ge 59999 ] && [ "${1:-1}" -eq 0 ] && [ "$(field long timeouts)" = 0 ]; then
    ok "60 s at 1 kHz, 7 joints: ${2} state frames, every one answered"
else
    bad "60 s at 1 kHz: ${1:-?} of ${2:-?} state frames unanswered, $(field long cycles) cycles, $(field long timeouts) timeouts"
fi
if [ $chk -eq 0 ]; then ok "limit check (60 s log)"; else bad "limit check (60 s log)"; fi
if [ "$pace" = rt ]; then
    # real time: the monitor's own timer overruns (its last status line) must stay rare
    ov=$(sed -n 's/.*overruns \([0-9]*\), max wake-up.*/\1/p' "$W/long.mon" | tail -1)
    if [ -n "$ov" ] && [ "$ov" -le 60 ]; then ok "real-time: monitor overruns $ov in 60,000 cycles (<= 0.1 %)"; else bad "real-time: monitor overruns ${ov:-?}"; fi
fi
sed -n 's/^impactguard: bus-synchronous/  monitor: bus-synchronous/p' "$W/long.mon"
echo "bench: hil_latency_median $(sed -n 's/.*median \([0-9.]*\) us, p99.*(.*cycles)/\1/p' "$W/long.chk") us"
echo "hil: suite wall time $(( $(date +%s) - t_suite )) s in $env_name"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
