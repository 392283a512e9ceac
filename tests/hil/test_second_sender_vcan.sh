#!/bin/bash
# Second sender over vcan (issue 12; make test through TEST_SCRIPTS): the
# real build/impactguard and build/ig-plant on vcan0 and an independent
# sender written from docs/protocol.md (tests/hil/second_sender.py,
# python-can, its own valid CRC and alive counter) on
#   0x120 (VEL_REQUEST) every 2 ms and every 30 ms,
#   0x108 (VEL_CLAMPED, the monitor's own output id) every 2 ms;
# at 1 kHz on CAN FD (7 classic joint states at 1 kHz do not fit a classic
# bus: the genuine controller then sends VEL_REQUEST_FD 0x12F) and at
# 250 Hz on classic CAN (the controller on 0x120 itself; one SYNC = 4 ms,
# so 'every 2 ms' is every SYNC there). Each must stop the arm (STATUS
# SAFE_STOP or FAULT) within 50 ms of the first injected frame, counted on
# the bus (the sender's own frames read back in bus order; python in UML
# lags, so its spacing on the bus is reported as measured). About 4 min in
# UML. One with_vcan.sh run (UML when
# the kernel has no vcan: bus-synchronous pacing, one SYNC = one 1 ms
# cycle; on a host vcan: real time). Never skips.
cd "$(dirname "$0")/../.."
if [ "${1:-}" != "--inner" ]; then
    WITH_VCAN_MEM=${WITH_VCAN_MEM:-512M} WITH_VCAN_TIMEOUT=${WITH_VCAN_TIMEOUT:-900} \
        exec tests/hil/with_vcan.sh tests/hil/test_second_sender_vcan.sh --inner
fi
set -u
pass=0
fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
W=$(mktemp -d /tmp/ss.XXXXXX)
keep_logs() { kill $(jobs -p) 2>/dev/null; mkdir -p build/hil; rm -rf build/hil/second_sender; mv "$W" build/hil/second_sender 2>/dev/null || rm -rf "$W"; }
trap keep_logs EXIT
env_name="${WITH_VCAN_ENV:-?}"
# UML and the qemu guest: bus-synchronous (real time in qemu is measured by
# hil_vcan.sh's real-time part, at the rate the guest keeps)
if [ "$env_name" = uml ] || [ "$env_name" = qemu ]; then
    MON_TICK=(--tick sync --tick-timeout-ms 3000)
    PLANT_PACE=(--pace sync --answer-timeout-ms 3000)
else
    MON_TICK=(--tick timer)
    PLANT_PACE=(--pace rt)
fi
for b in build/impactguard build/ig-plant; do
    [ -x "$b" ] || { bad "missing $b"; echo "$pass passed, $fail failed"; exit 1; }
done
/usr/bin/python3 -c 'import can' 2>/dev/null || { bad "python-can missing"; echo "$pass passed, $fail failed"; exit 1; }
command -v chrt >/dev/null && chrt -b -p 0 $$ >/dev/null 2>&1

printf 'bus.fd = true\nbus.data_bitrate = 5000000\n' >"$W/fd.cfg"
: >"$W/classic.cfg"
sed 's/^rate_hz 1000/rate_hz 250/' host_sim/scenarios/hil_second_sender.scn >"$W/classic250.scn"

# case NAME ID EVERY_MS fd|classic
run_case() {
    local name="$1" id="$2" every="$3" bus="$4"
    local rate=1000 cyc=1 scn=host_sim/scenarios/hil_second_sender.scn plant_fd=(--fd)
    if [ "$bus" = classic ]; then rate=250; cyc=4; scn="$W/classic250.scn"; plant_fd=(); fi
    rm -f "$W/$name.ready"
    /usr/bin/python3 tests/hil/second_sender.py vcan0 "$id" "$every" "$W/$name.ready" 50 "$cyc" >"$W/$name.py" 2>&1 &
    local py=$!
    for _ in $(seq 1 1200); do [ -f "$W/$name.ready" ] && break; kill -0 $py 2>/dev/null || break; sleep 0.1; done
    # its own restart marker: the monitor may end by SIGKILL below
    build/impactguard --can vcan0 --robot panda --rate "$rate" --config "$W/$bus.cfg" --log "$W/$name.log" \
        --run-marker "$W/$name.marker" \
        "${MON_TICK[@]}" >"$W/$name.mon" 2>&1 &
    local mon=$!
    sleep 0.3
    timeout -s TERM 300 build/ig-plant --can vcan0 --quiet "${plant_fd[@]}" "${PLANT_PACE[@]}" \
        --scenario "$scn" >"$W/$name.out" 2>&1
    local py_rc=0
    wait $py || py_rc=$?
    kill -TERM "$mon" 2>/dev/null
    for _ in 1 2 3 4 5; do kill -0 "$mon" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$mon" 2>/dev/null
    wait "$mon" 2>/dev/null
    local line
    line=$(grep 'second-sender:' "$W/$name.py" | head -1)
    local mline
    mline=$(grep -E 'second_sender=|foreign=' "$W/$name.mon" | tail -1 | sed -E 's/.*(state=[a-z_]+).*(fault=[a-z_]+).*(second_sender=[0-9]+ foreign=[0-9]+).*/\1 \2 \3/')
    if [ $py_rc -eq 0 ] && [ -n "$line" ]; then
        ok "$name: ${line#second-sender: } (monitor: $mline)"
    else
        bad "$name: ${line:-no result} (exit $py_rc; monitor: $mline) $(tail -n 2 "$W/$name.py" | tr '\n' ' ')"
    fi
}

run_case fd1k_0x120_2ms 120 2 fd
run_case fd1k_0x120_30ms 120 30 fd
run_case fd1k_0x108_2ms 108 2 fd
run_case classic250_0x120_30ms 120 30 classic
# SS_ALL=1: also every SYNC on 0x120 and 0x108 at 250 Hz classic
if [ "${SS_ALL:-0}" = 1 ]; then
    run_case classic250_0x120_4ms 120 4 classic
    run_case classic250_0x108_4ms 108 4 classic
fi
# --run-marker: a marker left by a run that did not end cleanly latches
# FAULT (restart, code 27) at start-up; a clean safe stop removes it.
touch "$W/marker"
candump -L vcan0,100:7FF >"$W/marker.cd" 2>/dev/null &
cdp=$!
build/impactguard --can vcan0 --robot panda --rate 250 --config "$W/classic.cfg" --run-marker "$W/marker" \
    "${MON_TICK[@]}" >"$W/marker.mon" 2>&1 &
mon=$!
sleep 0.3
timeout -s TERM 300 build/ig-plant --can vcan0 --quiet "${PLANT_PACE[@]}" \
    --scenario "$W/classic250.scn" >"$W/marker.out" 2>&1
kill -TERM "$mon" 2>/dev/null
mon_rc=0
for _ in $(seq 1 50); do kill -0 "$mon" 2>/dev/null || break; sleep 0.2; done
wait "$mon" || mon_rc=$?
sleep 1
kill -INT "$cdp" 2>/dev/null
wait "$cdp" 2>/dev/null
# STATUS (classic frame at 250 Hz): byte 2 bits 0..3 state, byte 6 fault code (docs/protocol.md)
n_run=$(sed -n 's/.* 100#\(..\)\(..\)\(..\).*/\3/p' "$W/marker.cd" | grep -ciE '^.1$')
last=$(grep ' 100#' "$W/marker.cd" | tail -1 | sed 's/.*#//')
st=$(( 16#${last:5:1} ))
fc=$(( 16#${last:12:2} ))
if [ -n "$last" ] && [ "$st" = 3 ] && [ "$fc" = 27 ] && [ "$n_run" = 0 ] && [ ! -e "$W/marker" ] && [ $mon_rc = 0 ]; then
    ok "run marker: FAULT (restart, code $fc) held for the whole run, never RUN; marker removed after the clean stop"
else
    bad "run marker: last STATUS $last (state $st, fault $fc), RUN frames $n_run, marker $( [ -e "$W/marker" ] && echo left || echo removed ), exit $mon_rc"
fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
