#!/bin/bash
# The CiA 402 gateway end to end on two vcan interfaces (inside user-mode
# Linux when this kernel has no CAN; tests/hil/with_vcan.sh gives vcan0, this
# script adds vcan1): tests/hil/cia402_master.py, a CANopen master written
# from CiA 301/402 (python-can), drives build/ig-plant --drives-only on the
# drive segment through build/impactguard --profile cia402 --can-controller
# vcan0 --can-drives vcan1. Checks: start-up to RUN, the drives' targets
# never above the master's request and below it where the monitor limits,
# TPDOs and heartbeats forwarded to the master; a drive's heartbeat loss,
# its statusword fault bit and its drop to pre-operational each end in the
# stop output with the matching fault code (measured from the master's
# side: "measure:" lines). Ends with "N passed, N failed". Never skips.
set -uo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
if [ -z "${WITH_VCAN_ENV:-}" ]; then
    for b in build/impactguard build/ig-plant; do
        if [ ! -x "$b" ]; then
            echo "FAIL $b missing (make all)"
            echo "0 passed, 1 failed"
            exit 1
        fi
    done
    out=$(WITH_VCAN_TIMEOUT=${WITH_VCAN_TIMEOUT:-900} tests/hil/with_vcan.sh "$0" "$@" 2>&1)
    rc=$?
    echo "$out"
    if ! grep -qE '^[0-9]+ passed, [0-9]+ failed$' <<<"$out"; then
        echo "FAIL the suite did not run (with_vcan.sh exit $rc)"
        echo "0 passed, 1 failed"
        exit 1
    fi
    exit "$rc"
fi

pass=0
fail=0
check() { # NAME RESULT(0 ok) DETAIL
    if [ "$2" -eq 0 ]; then
        echo "ok   $1"
        pass=$((pass + 1))
    else
        echo "FAIL $1${3:+: $3}"
        fail=$((fail + 1))
    fi
}
T=$(mktemp -d "${TMPDIR:-/tmp}/ig_gw.XXXXXX")
trap 'rm -rf "$T"; ip link del dev vcan1 2>/dev/null' EXIT
ip link add dev vcan1 type vcan 2>/dev/null
ip link set up vcan1
ip link show dev vcan1 >/dev/null 2>&1
check "vcan1 created beside vcan0 ($WITH_VCAN_ENV)" $?

ROBOT=ur5e
RATE=10
# heartbeats every 100 ms, consumer time 1.5 s, 10 Hz, 15 stale cycles and a
# looser velocity cross-check: inside user-mode Linux system calls cost
# 100-350 us and whole processes stall for 0.3-0.9 s at a time (measured:
# heartbeat gaps of that length in the monitor's --log), so
# the defaults (10/25 ms, 1 kHz) are left to the simulated-time test
# (tests/integration/test_gateway_sim.c); the drives integrate over the
# nominal period (--sync-period-ms) for the same reason
cat >"$T/gw.conf" <<CONF
cia402.heartbeat_producer_ms = 100
cia402.heartbeat_consumer_ms = 1500
stale_cycles = 15
watchdog_timeout_ms = 1000
# a slow arm (the default 13 m/s2 over a 100 ms cycle leaves no speed at all)
cart_accel_max_m_s2 = 1
# two TPDO samples in one cycle after a stall look like a jump: tolerate one step
consistency_tol_rad = 0.05
cia402.xcheck.tol_rel = 0.5
CONF

# run FAULT PHASES...: plant, monitor and master; the master's JSON in $T/res.json
run() {
    local fault="$1"
    shift
    build/ig-plant --drives-only --can vcan1 --robot $ROBOT --duration-s 300 --heartbeat-ms 100 --sync-period-ms $((1000 / RATE)) \
        ${fault:+--drive-fault "$fault"} >"$T/plant.out" 2>&1 &
    local pp=$!
    build/impactguard --profile cia402 --can-controller vcan0 --can-drives vcan1 --robot $ROBOT --rate $RATE \
        --config "$T/gw.conf" --quiet >"$T/mon.out" 2>&1 &
    local mp=$!
    sleep 1
    timeout 240 /usr/bin/python3 tests/hil/cia402_master.py vcan0 vcan1 6 $((1000 / RATE)) "$@" >"$T/res.json" 2>"$T/master.err"
    kill -TERM $mp 2>/dev/null
    wait $mp
    echo "monitor exit $?" >>"$T/mon.out"
    kill -TERM $pp 2>/dev/null
    wait $pp
}
j() { /usr/bin/python3 -c "import json,sys; r=json.load(open('$T/res.json')); print($1)" 2>/dev/null; }

run "" run:3:0 run:5:0.4
if [ ! -s "$T/res.json" ]; then cat "$T/master.err" "$T/mon.out" "$T/plant.out"; fi
[ "$(j 'r["state_first_run_s"] is not None')" = True ]
check "the master's SYNC, NMT and controlwords bring the monitor to RUN" $? "$(cat "$T/mon.out" "$T/plant.out" | tail -4)"
[ "$(j 'r["rpdo2_seen"] > 50 and r["max_ratio"] <= 1.0 + 1e-4')" = True ]
check "the drives' targets never exceed the master's request" $? "$(j 'r["rpdo2_seen"], r["max_ratio"]')"
# at 10 Hz the latency allowance of one 100 ms cycle may leave no speed at
# all (ratio 0); that the limited arm still moves is test_gateway_sim's (250 Hz)
[ "$(j 'r["min_ratio_fast"] is not None and r["min_ratio_fast"] < 0.99')" = True ]
check "a 0.4 rad/s request is limited by the monitor" $? "$(j 'r["min_ratio_fast"]')"
echo "measure: gateway clamp: drive target / request at 0.4 rad/s (median, steady): $(j 'round(r["min_ratio_fast"], 3) if r["min_ratio_fast"] is not None else None'), mean SYNC period $(j 'r["period_ms_mean"]') ms"
[ "$(j 'r["tpdo2_seen"] > 50 and r["fwd_vel_match"] == r["fwd_vel_checked"] and r["tpdo1_seen"] > 50')" = True ]
check "TPDO2/TPDO1 forwarded to the master, velocities never above the request" $? "$(j 'r["tpdo2_seen"], r["fwd_vel_match"], r["fwd_vel_checked"]')"
[ "$(j 'len(r["hb_seen"]) == 6')" = True ]
check "every drive's heartbeat forwarded to the master" $? "$(j 'r["hb_seen"]')"
[ "$(j 'r["stop_s"] is None')" = True ]
check "no stop without a fault" $? "$(j 'r["stop_s"], r["fault"]')"
grep -q "drives result.*operational=6/6" "$T/plant.out"
check "every drive operational after the master's NMT start" $? "$(tail -1 "$T/plant.out")"

for f in heartbeat:2:drive_heartbeat fault:1:drive_fault preop:0:drive_nmt; do
    kind=${f%%:*}
    rest=${f#*:}
    joint=${rest%%:*}
    want=${rest#*:}
    run "$kind:$joint@5" run:3:0 run:6:0.3
    [ "$(j 'r["stop_s"] is not None and r["fault"] == "'"$want"'"')" = True ]
    check "drive $joint $kind: stop output, fault $want" $? "$(j 'r["stop_s"], r["fault"], r["state"]')"
    if [ "$kind" = heartbeat ]; then
        node=$((joint + 1))
        echo "measure: gateway heartbeat loss: stop output seen $(j 'round((r["stop_s"] - r["last_hb_s"]["'$node'"]) * 1000, 1)') ms after the last heartbeat of node $node (consumer 1500 ms, producer 100 ms, $RATE Hz, $WITH_VCAN_ENV)"
    fi
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
