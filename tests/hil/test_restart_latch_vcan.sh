#!/bin/bash
# Restart latch of build/impactguard on vcan0 (issue 12; inside user-mode
# Linux when this kernel has no CAN, see with_vcan.sh), with
# build/hil/ig_vcan_peer (drives + controller at standstill) and an
# independent operator client (tests/hil/restart_client.py, python-can,
# written from docs/protocol.md):
#   1. a fresh start (no marker) reaches RUN; the marker exists while it runs;
#   2. after SIGKILL the marker is left: the next start is FAULT (restart, 27)
#      until ONE FAULT_RESET at standstill, then START_UP/RUN; SIGTERM -> exit 0,
#      marker removed;
#   3. the start after that clean stop is a normal one (never FAULT restart);
#   4. without --run-marker the default /run/impactguard/vcan0.run is used and
#      removed by a clean stop; a marker that cannot be written refuses the
#      start (exit 2, one line).
# Ends with "N passed, N failed". Never skips.
set -uo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD

if [ -z "${WITH_VCAN_ENV:-}" ]; then
    for b in build/impactguard build/hil/ig_vcan_peer; do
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

IG=$ROOT/build/impactguard
PEER=$ROOT/build/hil/ig_vcan_peer
T=$(mktemp -d "${TMPDIR:-/tmp}/ig_restart.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() {
    echo "FAIL $1"
    shift
    for l in "$@"; do echo "     $l"; done
    fail=$((fail + 1))
}
field() { sed -nE "s/.*[ ]$1=([^ ]*).*/\1/p" <<<"$2"; }
/usr/bin/python3 -c 'import can' 2>/dev/null || { bad "python-can missing"; echo "$pass passed, $fail failed"; exit 1; }
echo "env: $WITH_VCAN_ENV, $(uname -r)"
M=$T/run.marker
SECS=${RESTART_SECONDS:-8}
# 50 Hz, stale_cycles 50: the cycle-break bound (stale_cycles cycles, 1 s)
# holds under user-mode Linux, whose timer wakes up late by tens of ms
printf 'stale_cycles = 50\n' >"$T/uml.conf"

# run NAME RESET(0|1) [impactguard args...]: monitor + peer + client; leaves
# the monitor running, its pid in $mon, the client's line in $T/NAME.cl
run() {
    local name="$1" reset="$2"
    shift 2
    "$IG" --can vcan0 --robot test_2link --rate 50 --config "$T/uml.conf" "$@" >"$T/$name.out" 2>&1 &
    mon=$!
    sleep 0.5
    # the client first (python starts slowly under UML), then the peer, which
    # outlasts the client: every STATUS the client judges has data behind it
    rm -f "$T/$name.ready"
    /usr/bin/python3 tests/hil/restart_client.py vcan0 "$SECS" "$reset" "$T/$name.ready" >"$T/$name.cl" 2>&1 &
    local cl=$!
    for _ in $(seq 1 600); do [ -f "$T/$name.ready" ] && break; kill -0 $cl 2>/dev/null || break; sleep 0.1; done
    "$PEER" --can vcan0 --joints 2 --rate 50 --seconds $((SECS + 3)) --request 0 >"$T/$name.peer" 2>&1 &
    local pe=$!
    wait $cl
    wait $pe
}

# ---- 1. fresh start ---------------------------------------------------------
rm -f "$M"
run fresh 0 --run-marker "$M"
cl=$(cat "$T/fresh.cl")
if [ "$(field last_state "$cl")" = 1 ] && [ "$(field first_fault "$cl")" != 27 ] && [ -e "$M" ]; then
    ok "fresh start: RUN, marker present while running ($cl)"
else
    bad "fresh start: expected RUN and a marker" "$cl" "marker: $([ -e "$M" ] && echo present || echo absent)" "$(tail -2 "$T/fresh.out")"
fi
kill -KILL $mon 2>/dev/null
wait $mon 2>/dev/null
[ -e "$M" ] && ok "SIGKILL: the marker is left behind" || bad "SIGKILL: the marker is gone"

# ---- 2. restart after SIGKILL: latched until one reset ----------------------
run killed 1 --run-marker "$M"
cl=$(cat "$T/killed.cl")
after=$(field states_after "$cl")
if [ "$(field first_state "$cl")" = 3 ] && [ "$(field first_fault "$cl")" = 27 ] && [ "$(field reset_sent "$cl")" = 1 ] &&
    [ "$(field last_state "$cl")" = 1 ] && { [ "${after%%,*}" = 0 ] || [ "${after%%,*}" = 1 ]; } && grep -q "exists: restart" "$T/killed.out"; then
    ok "restart after SIGKILL: FAULT (restart, 27) from the first STATUS, one FAULT_RESET at standstill -> $after ($cl)"
else
    bad "restart after SIGKILL: expected FAULT 27, then after one reset START_UP/RUN" "$cl" "$(tail -3 "$T/killed.out")"
fi
kill -TERM $mon 2>/dev/null
rc=0
wait $mon || rc=$?
if [ $rc = 0 ] && [ ! -e "$M" ]; then
    ok "SIGTERM: exit 0 and the marker removed"
else
    bad "SIGTERM: exit $rc, marker $([ -e "$M" ] && echo left || echo removed)" "$(tail -2 "$T/killed.out")"
fi

# ---- 3. start after the clean stop: normal ------------------------------------
run clean 0 --run-marker "$M"
cl=$(cat "$T/clean.cl")
if [ "$(field first_fault "$cl")" != 27 ] && [ "$(field first_state "$cl")" != 3 ] && [ "$(field last_state "$cl")" = 1 ] &&
    ! grep -q "exists: restart" "$T/clean.out"; then
    ok "start after a clean SIGTERM exit: normal, RUN without a reset ($cl)"
else
    bad "start after a clean SIGTERM exit latched or did not reach RUN" "$cl" "$(tail -2 "$T/clean.out")"
fi
kill -TERM $mon 2>/dev/null
wait $mon 2>/dev/null

# ---- 4. the default marker and an unwritable one --------------------------------
D=/run/impactguard/vcan0.run
if [ -e "$D" ]; then
    bad "default marker $D exists before the run (another monitor on vcan0 or an unclean end): not touching it"
else
    "$IG" --can vcan0 --robot test_2link --rate 100 --quiet >"$T/def.out" 2>&1 &
    mon=$!
    sleep 1
    present=no
    [ -e "$D" ] && present=yes
    kill -TERM $mon 2>/dev/null
    rc=0
    wait $mon || rc=$?
    if [ $present = yes ] && [ ! -e "$D" ] && [ $rc = 0 ]; then
        ok "default marker: $D while running, removed by the clean stop"
    else
        bad "default marker: present while running: $present, after: $([ -e "$D" ] && echo left || echo removed), exit $rc" "$(cat "$T/def.out")"
    fi
fi
out=$("$IG" --can vcan0 --robot test_2link --rate 100 --run-marker "$T/no/such/dir/m" 2>&1)
rc=$?
if [ $rc = 2 ] && [ "$(wc -l <<<"$out")" = 1 ] && grep -q "run marker" <<<"$out"; then
    ok "unwritable marker: start refused, exit 2, one line ($out)"
else
    bad "unwritable marker: exit $rc" "$out"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
