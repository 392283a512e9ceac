#!/bin/bash
# HIL suite over vcan (make hil; part of make test through TEST_SCRIPTS):
# the real build/impactguard and build/ig-plant as separate processes on
# vcan0, recorded with candump -l, in ONE with_vcan.sh run (one qemu or
# user-mode Linux boot when the machine's kernel has no CAN). Never skips: a
# missing binary, interface or tool is a failure. docs/simulator.md "HIL suite".
#
# Pacings (docs/simulator.md "Two pacing modes"), HIL_PACE="sync rt" etc.
# overrides the default per environment:
#   host vcan  rt: the monitor on its timer (--tick timer), the plant on
#              absolute deadlines (--pace rt);
#   qemu       (Debian's kernel under TCG) both: bus-synchronous first, then
#              real time at the highest rate of 1000 500 250 200 125 100 Hz
#              that a 3 s probe keeps without an overrun of the monitor or the
#              plant (HIL_RT_RATE forces one);
#   UML        sync: the plant is the time master (--pace sync), the monitor
#              runs one cycle per SYNC (--tick sync); one system call costs
#              100-350 us there, so real time is impossible.
# Every fault check first requires the monitor in RUN, answering and the arm
# moving when the fault began (ig_plant_faultwatch.h); a deliberately broken
# case (the monitor stopped before the fault) must make that check fail.
# In real time the monitor at a rate it cannot keep must end in FAULT and stay
# there (latched). Every run is bounded (timeout).
cd "$(dirname "$0")/../.."
if [ "${1:-}" != "--inner" ]; then
    export WITH_VCAN_MEM=${WITH_VCAN_MEM:-512M} WITH_VCAN_TIMEOUT=${WITH_VCAN_TIMEOUT:-900}
    # in qemu each pacing gets its own boot: the real-time one with the
    # guest at a higher priority (nice -10 relative, root only), which a
    # real-time rig gives its controller; the bus-synchronous one at the
    # caller's. Elsewhere one run. The summary line is the sum.
    if [ -n "${HIL_PACE:-}" ] || [ "$(tests/hil/with_vcan.sh --which)" != qemu ]; then
        exec tests/hil/with_vcan.sh tests/hil/hil_vcan.sh --inner
    fi
    tp=0
    tf=0
    # HIL_PACES: which pacings get a boot (`make hil`: both; `make test`: sync
    # only, see docs/simulator.md "Real time in make test")
    for p in ${HIL_PACES:-sync rt}; do
        nice_arg=""
        [ "$p" = rt ] && [ "$(id -u)" = 0 ] && nice_arg=-10
        out=$(mktemp)
        HIL_PACE=$p WITH_VCAN_NICE=$nice_arg tests/hil/with_vcan.sh tests/hil/hil_vcan.sh --inner | tee "$out"
        line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$out" | tail -n 1)
        rm -f "$out"
        if [ -z "$line" ]; then
            echo "FAIL hil ($p): the guest run ended without a summary line"
            tf=$((tf + 1))
            continue
        fi
        set -- $line
        tp=$((tp + $1))
        tf=$((tf + $3))
    done
    echo "$tp passed, $tf failed"
    [ "$tf" -eq 0 ]
    exit
fi
set -u
ENV_NAME="${WITH_VCAN_ENV:-?}"
PACES="${HIL_PACE:-}"
if [ -z "$PACES" ]; then
    case "$ENV_NAME" in uml) PACES=sync ;; qemu) PACES="sync rt" ;; *) PACES=rt ;; esac
fi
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
env_name="$ENV_NAME"
echo "hil: environment $env_name, pacings: $PACES; host load at boot: ${WITH_VCAN_HOST_LOAD:-$(cut -d' ' -f1-3 /proc/loadavg)}, guest load $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs"
MON_BIN="${HIL_IMPACTGUARD:-build/impactguard}"
for b in "$MON_BIN" build/ig-plant build/hil/ig-hil-check; do
    [ -x "$b" ] || { bad "missing $b"; echo "$pass passed, $fail failed"; exit 1; }
done
for t in candump cansend; do
    command -v "$t" >/dev/null || { bad "missing $t (can-utils)"; echo "$pass passed, $fail failed"; exit 1; }
done
printf 'bus.fd = true\nbus.data_bitrate = 5000000\n' >"$W/fd.cfg"
RATE=1000
# set_pace sync|rt: the monitor's tick and the plant's pacing
set_pace() {
    pace="$1"
    if [ "$pace" = sync ]; then
        MON_TICK=(--tick sync --tick-timeout-ms 3000)
        PLANT_PACE=(--pace sync --answer-timeout-ms 3000)
    else
        MON_TICK=(--tick timer)
        PLANT_PACE=(--pace rt)
    fi
}
# at_rate FILE: the scenario at $RATE (its bounds count cycles, ig_plant_faultwatch.h)
at_rate() {
    # (a fault's delay_ms scales too: the delay that makes frames stale at
    # 1 kHz, 30 ms = 30 periods, is 30 periods at the rate)
    # (a human file named relative to the scenario stays the same file)
    local out="$W/rate$RATE.$(basename "$1")" dir
    dir=$(cd "$(dirname "$1")" && pwd)
    { echo "rate_hz $RATE"; sed '/^rate_hz/d' "$1" |
        awk -v k="$((1000 / RATE))" -v d="$dir" '{ for (i = 1; i < NF; i++) if ($i == "delay_ms") $(i + 1) = $(i + 1) * k
            if ($1 == "human" && NF == 2 && $2 != "default" && $2 != "none" && substr($2, 1, 1) != "/") $2 = d "/" $2
            print }'; } >"$out"
    echo "$out"
}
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
    # each run its own restart marker (the default, /run/impactguard/vcan0.run,
    # would latch the next run after a killed or stalled one)
    rm -f "$W/$name.marker"
    "$MON_BIN" --can vcan0 --robot panda --rate "$RATE" --config "$W/fd.cfg" --run-marker "$W/$name.marker" \
        "${MON_TICK[@]}" ${MON_EXTRA:-} \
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

# how many clamped commands ig-hil-check checked against the full model
checked() { sed -n 's/^hil-check: [0-9]* clamped commands, \([0-9]*\) checked.*/\1/p' "$1" | head -1 | grep . || echo 0; }
check_line() { sed -n 's/^ig-plant: fault check //p' "$W/$1.out" | head -1; }

# 1. every fault scenario of the plant: the monitor working when the fault
#    began, then the state change and the stop output within their bounds
#    (or the faulty frames rejected without a stop); ig-plant decides
sec_faults() {
    section "1. fault scenarios of the plant ($pace, $RATE Hz)"
    local s n
    for s in host_sim/scenarios/fault_*.scn; do
        n=$(basename "$s" .scn).$pace
        if run_pair "$n" "$(at_rate "$s")" "$ALL_IDS" 120 --end-after-stop-ms 300; then
            ok "$n: $(check_line "$n")"
        else
            bad "$n (exit $?): $(check_line "$n")"
            tail -n 2 "$W/$n.mon"
        fi
    done
}

# 1b. the check cannot pass by accident: the monitor made to stop 0.5 s
#     before the fault (--cycles: a safe stop after that many cycles) must
#     make the fault check fail, naming the reason
sec_broken() {
    section "1b. deliberately broken case: the monitor stopped before the fault ($pace)"
    local n=broken_stopped.$pace rc
    MON_EXTRA="--cycles $((RATE * 3 / 2))" run_pair "$n" "$(at_rate host_sim/scenarios/fault_crc.scn)" "$ALL_IDS" 120 \
        --end-after-stop-ms 300
    rc=$?
    if [ $rc -eq 1 ] && grep -q 'precondition=fail.*monitor not working when the fault began' "$W/$n.out"; then
        ok "broken case fails as it must: $(check_line "$n")"
    else
        bad "broken case (monitor stopped 0.5 s before the fault) passed or failed for another reason (exit $rc): $(check_line "$n")"
    fi
}

# 2. faults injected from outside with cansend (the plant holds each cycle
#    of the window until an injected frame arrived: one per cycle)
sec_cansend() {
    section "2. faults from outside (cansend, $pace)"
    cat >"$W/ext.scn" <<'SCN'
robot panda
duration_s 2.0
start 0 -0.3 0 -2.2 0 2.0 0.8
move_cart 0.6 -0.4 0.45 speed 0.3 accel 2
move_cart 0.6 0.0 0.45 speed 0.2 accel 2
SCN
    local kind k extra name inj
    for kind in crc:--ext-replace-state counter_jump:--ext-replace-state spoof:; do
        k=${kind%%:*}
        extra=${kind#*:}
        name="cansend_$k.$pace"
        # documented reaction (docs/monitor.md): input faults -> SAFE_STOP on the
        # 6th faulty cycle; missing valid joint states -> data_loss after 3 stale
        # cycles (category 0). 10 cycles cover both with the status one cycle late.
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
            ok "$name: $(check_line "$name")"
        else
            bad "$name: $(check_line "$name")"
        fi
        rm -f "$W/ext.go"
        wait "$inj" 2>/dev/null
    done
}

# 3. the demo sweep over vcan: the arm must reach the face (a contact), within
#    tolerance; the independent limit check, and that it can fail
sec_demo() {
    section "3. demo sweep and the independent limit check ($pace, $RATE Hz)"
    local n=demo.$pace c
    run_pair "$n" "$(at_rate host_sim/scenarios/demo_face.scn)" "$ALL_IDS" 240
    c=$(field "$n" contact)
    if [ -n "$c" ] && [ "$c" != none ] && grep -q 'within_tolerance=1' "$W/$n.out"; then
        ok "demo_face over vcan ($pace): contact $c at $(field "$n" speed_m_s) m/s, $(field "$n" peak_force_N) N, within tolerance"
    else
        bad "demo_face over vcan ($pace): contact ${c:-?} (the arm must reach the face), $(grep -o 'within_tolerance=[0-9]' "$W/$n.out")"
    fi
    # the check must have checked commands: at least one per cycle of 1 s
    if build/hil/ig-hil-check --robot panda --rate "$RATE" "$W/$n.log" >"$W/$n.chk" &&
        [ "$(checked "$W/$n.chk")" -ge "$RATE" ]; then
        ok "limit check (demo log, $pace): $(sed -n 's/^hil-check: //p' "$W/$n.chk" | head -1)"
    else
        bad "limit check (demo log, $pace)"
        cat "$W/$n.chk"
    fi
    # the check can fail: the same log with every clamped command x3 must violate
    if ! build/hil/ig-hil-check --robot panda --rate "$RATE" --scale 3 --quiet "$W/$n.log" >"$W/$n.3.chk" &&
        grep -q 'violations [1-9]' "$W/$n.3.chk"; then
        ok "limit check detects commands 3x the clamp ($(grep -o 'violations [0-9]*' "$W/$n.3.chk"))"
    else
        bad "limit check did not detect commands 3x the clamp"
    fi
}

# 4. python-can client reading STATUS frames from vcan0, decoded through the
#    DBC (canmatrix); it must see the monitor in RUN (state 1), not only START_UP
sec_python() {
    section "4. python-can client and the DBC"
    cat >"$W/ext2.scn" <<'SCN'
robot panda
duration_s 1.5
start 0 -0.3 0 -2.2 0 2.0 0.8
move_cart 0.6 -0.4 0.45 speed 0.3 accel 2
SCN
    if [ ! -f firmware/impactguard.dbc ]; then
        bad "firmware/impactguard.dbc missing: cannot decode the status frames through the DBC"
        return
    fi
    /usr/bin/python3 - "$W/py.ready" >"$W/pycan.out" 2>"$W/pycan.err" <<'PY' &
import sys, can, canmatrix.formats
db = canmatrix.formats.loadp_flat("firmware/impactguard.dbc")
fr = db.frame_by_id(canmatrix.ArbitrationId(0x100))
bus = can.interface.Bus(channel="vcan0", interface="socketcan", fd=True,
                        can_filters=[{"can_id": 0x100, "can_mask": 0x7FF}])
open(sys.argv[1], "w").close()
n = 0; states = set(); sig = {}
# STATUS "State" (docs/protocol.md): 0 START_UP, 1 RUN, 2 SAFE_STOP, 3 FAULT
while n < 200 or "1" not in states:
    m = bus.recv(timeout=60.0)
    if m is None or n > 20000:
        break
    sig = fr.decode(bytes(m.data))
    n += 1
    for k, v in sig.items():
        if k.lower() == "state":
            states.add(str(v.raw_value))
bus.shutdown()
print("python-can read %d STATUS frames from vcan0; decoded signals %s; states seen %s"
      % (n, sorted(sig.keys())[:6], sorted(states)))
sys.exit(0 if n >= 200 and "1" in states else 1)
PY
    local py=$!
    for _ in $(seq 1 1200); do [ -f "$W/py.ready" ] && break; kill -0 $py 2>/dev/null || break; sleep 0.1; done
    section "   python-can ready"
    run_pair dbc "$(at_rate "$W/ext2.scn")" "vcan0,100:7FF" 120 >/dev/null
    if wait $py; then ok "$(cat "$W/pycan.out") (RUN seen)"; else bad "python-can + DBC decode (must see RUN): $(tail -n 2 "$W/pycan.err") $(cat "$W/pycan.out")"; fi
}

# 5. a long run, 7 joints: every cycle answered; latency, cycle time, overruns
sec_long() {
    local secs="$1" n=long.$pace
    section "5. $secs s at $RATE Hz ($pace)"
    { echo "robot panda"; echo "rate_hz $RATE"; echo "duration_s $secs"; echo "start 0 -0.3 0 -2.2 0 2.0 0.8"; } >"$W/$n.scn"
    for i in $(seq 1 $(( (secs + 5) / 6 ))); do
        echo "move_joint 0.5 -0.2 0.3 -2.0 0.2 2.1 0.9 speed 0.4 timeout_s 3" >>"$W/$n.scn"
        echo "move_joint -0.5 -0.4 -0.3 -2.3 -0.2 1.9 0.7 speed 0.4 timeout_s 3" >>"$W/$n.scn"
    done
    run_pair "$n" "$W/$n.scn" "$LONG_IDS" $((secs * 8 + 60))
    build/hil/ig-hil-check --robot panda --rate "$RATE" "$W/$n.log" >"$W/$n.chk"
    local chk=$? want=$((secs * RATE)) un
    sed 's/^/  /' "$W/$n.chk"
    echo "  plant: $(field "$n" cycles) cycles in $(field "$n" wall_s) s wall clock, plant overruns $(field "$n" overruns), answer timeouts $(field "$n" timeouts)"
    echo "  monitor: $(grep '^impactguard: stopped' "$W/$n.mon" | tail -1)"
    echo "  machine: guest load $(cut -d' ' -f1-3 /proc/loadavg)"
    [ "$pace" = sync ] && echo "  (bus-synchronous pacing in $env_name: the times above are measured wall clock there; a cycle longer than the period is not an overrun of the monitor, simulated time waits for it)"
    un=$(sed -n 's/^hil-figures: unanswered \([0-9]*\) of \([0-9]*\)/\1 \2/p' "$W/$n.chk")
    set -- $un
    if [ "$(field "$n" cycles)" = "$want" ] && [ "${2:-0}" -ge $((want - 1)) ] && [ "${1:-1}" -eq 0 ] && [ "$(field "$n" timeouts)" = 0 ]; then
        ok "$secs s at $RATE Hz ($pace), 7 joints: ${2} state frames, every one answered"
    else
        bad "$secs s at $RATE Hz ($pace): ${1:-?} of ${2:-?} state frames unanswered, $(field "$n" cycles) of $want cycles, $(field "$n" timeouts) timeouts"
    fi
    if [ $chk -eq 0 ] && [ "$(checked "$W/$n.chk")" -ge $((want / 2)) ]; then
        ok "limit check ($secs s log, $pace): $(checked "$W/$n.chk") commands checked"
    else
        bad "limit check ($secs s log, $pace): exit $chk, $(checked "$W/$n.chk") commands checked (at least $((want / 2)) needed)"
    fi
    if [ "$pace" = rt ]; then
        # real time: the monitor's own timer overruns (its last status line) must stay rare
        local ov lim=$((want / 1000))
        ov=$(sed -n 's/.*overruns \([0-9]*\), max wake-up.*/\1/p' "$W/$n.mon" | tail -1)
        if [ -n "$ov" ] && [ "$ov" -le "$lim" ] && [ "$(field "$n" overruns)" -le "$lim" ]; then
            ok "real-time at $RATE Hz: monitor overruns $ov, plant overruns $(field "$n" overruns) in $want cycles (<= 0.1 %)"
        else
            bad "real-time at $RATE Hz: monitor overruns ${ov:-?}, plant overruns $(field "$n" overruns) in $want cycles (> 0.1 %)"
        fi
        echo "bench: hil_rt_rate $RATE Hz"
        echo "bench: hil_rt_latency_median $(sed -n 's/.*median \([0-9.]*\) us, p99.*(.*cycles)/\1/p' "$W/$n.chk") us"
        echo "bench: hil_rt_max_wakeup_lateness $(sed -n 's/.*max wake-up lateness \([0-9]*\) us.*/\1/p' "$W/$n.mon" | tail -1) us"
    else
        echo "bench: hil_latency_median $(sed -n 's/.*median \([0-9.]*\) us, p99.*(.*cycles)/\1/p' "$W/$n.chk") us"
    fi
}

# real time: the highest rate a 3 s probe (monitor + plant, moving arm, no
# fault) keeps without a single overrun of either
probe_rate() {
    local r n ov pov
    for r in ${HIL_RT_RATE:-1000 500 250 200 125 100}; do
        RATE=$r
        n=probe$r
        { echo "robot panda"; echo "rate_hz $r"; echo "duration_s 3"; echo "start 0 -0.3 0 -2.2 0 2.0 0.8";
          echo "move_joint 0.5 -0.2 0.3 -2.0 0.2 2.1 0.9 speed 0.4 timeout_s 3"; } >"$W/$n.scn"
        run_pair "$n" "$W/$n.scn" "$ALL_IDS" 60 >/dev/null
        ov=$(sed -n 's/.*overruns \([0-9]*\), max wake-up.*/\1/p' "$W/$n.mon" | tail -1)
        pov=$(field "$n" overruns)
        echo "hil: real-time probe at $r Hz: monitor overruns ${ov:-?}, plant overruns ${pov:-?}, $(grep -o 'max wake-up lateness [0-9]* us' "$W/$n.mon" | tail -1)"
        if [ "${ov:-1}" = 0 ] && [ "${pov:-1}" = 0 ]; then
            [ "$r" != 1000 ] && echo "hil: NOTE: this machine does not keep 1 kHz in real time here; the real-time part runs at $r Hz (the highest rate without overruns)"
            return 0
        fi
    done
    return 1
}

# the monitor when it cannot keep its rate: in RUN at $RATE, then for 1 s
# CPU hogs at a higher priority than the monitor on every CPU (it misses its
# deadlines), then the hogs end. It must go to FAULT cycle_break with the stop
# output asserted and stay in FAULT to the end (latched: only a reset request
# at standstill leaves FAULT, docs/monitor.md), the plant seeing it.
sec_overload() {
    local n=overload.$RATE i
    section "6. overload: the monitor kept from running on time for 1 s ($RATE Hz)"
    { echo "robot panda"; echo "rate_hz $RATE"; echo "duration_s 5"; echo "start 0 -0.3 0 -2.2 0 2.0 0.8";
      echo "move_joint 0.5 -0.2 0.3 -2.0 0.2 2.1 0.9 speed 0.4 timeout_s 5"; } >"$W/$n.scn"
    ( sleep 2.3
      hogs=""
      for i in $(seq 1 $(( $(nproc) + 1 ))); do
          nice -n -15 chrt -o 0 bash -c 'end=$((SECONDS + 1)); while [ $SECONDS -le $end ]; do :; done' &
          hogs="$hogs $!"
      done
      sleep 1.0
      kill $hogs 2>/dev/null
      wait ) &
    local hog=$!
    run_pair "$n" "$W/$n.scn" "$ALL_IDS" 120 --trace "$W/$n.csv" >/dev/null
    wait $hog 2>/dev/null
    local last first_fault rerun ov run_before
    last=$(grep '^t=' "$W/$n.mon" | tail -1)
    ov=$(sed -n 's/.*overruns \([0-9]*\), max wake-up.*/\1/p' "$W/$n.mon" | tail -1)
    # plant trace: t_s first, state last; RUN before the hogs, then after the
    # first FAULT (3) no other state to the end
    run_before=$(awk -F, 'NR>1 && $1<2.2 && $NF==1 {c++} END {print c+0}' "$W/$n.csv")
    first_fault=$(awk -F, 'NR>1 && $NF==3 {print NR; exit}' "$W/$n.csv")
    rerun=$(awk -F, -v f="${first_fault:-0}" 'f>0 && NR>f && $NF!=3 {c++} END {print c+0}' "$W/$n.csv")
    echo "  overload: monitor overruns ${ov:-?}, $(grep -o 'max wake-up lateness [0-9]* us' "$W/$n.mon" | tail -1); last status: $last"
    # documented (firmware/app/ig_app.h cycle_late_max_us): a cycle later than
    # stale_cycles periods after its deadline is a cycle break, latched category 0
    if [ "$run_before" -gt 0 ] && [ "${ov:-0}" -gt 0 ] && echo "$last" | grep -q 'state=fault fault=cycle_break\|state=fault .*fault=cycle_break' &&
        echo "$last" | grep -q 'stop=1' && [ -n "$first_fault" ] && [ "$rerun" = 0 ]; then
        ok "overload at $RATE Hz: RUN, then $ov overruns -> FAULT ($(echo "$last" | grep -o 'fault=[a-z_]*')), stop output asserted, latched to the end ($(($(wc -l <"$W/$n.csv") - first_fault)) plant cycles after it)"
    else
        bad "overload at $RATE Hz: RUN cycles before ${run_before:-0}, overruns ${ov:-?}, last status '$last', first FAULT at trace line ${first_fault:-never}, $rerun cycles in another state after it"
    fi
}

t_suite=$(date +%s)
for P in $PACES; do
    set_pace "$P"
    RATE=1000
    if [ "$P" = rt ]; then
        if ! probe_rate; then
            bad "real time: no rate of ${HIL_RT_RATE:-1000 500 250 200 125 100} Hz kept without overruns here"
            RATE=100
        fi
        sec_faults
        sec_broken
        sec_demo
        sec_long "${HIL_RT_SECONDS:-30}"
        sec_overload
    else
        sec_faults
        sec_broken
        sec_cansend
        sec_demo
        sec_python
        sec_long "${HIL_SYNC_SECONDS:-$([ "$ENV_NAME" = qemu ] && echo 20 || echo 60)}"
    fi
done
echo "hil: suite wall time $(( $(date +%s) - t_suite )) s in $env_name (host load at boot ${WITH_VCAN_HOST_LOAD:-?}, guest load now $(cut -d' ' -f1-3 /proc/loadavg))"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
