#!/bin/bash
# The Linux SocketCAN backend and build/impactguard on a real vcan0
# (inside user-mode Linux when this kernel has no CAN; see with_vcan.sh),
# against can-utils (cansend, candump, canplayer) and build/hil/ig_vcan_peer
# (drives + motion controller through the same HAL).
#
# Checks: exit status 2 and one line for a missing or down interface, a bad
# robot, a bad configuration and a bus load that cannot fit; receive
# filters; native frames in -> clamped frames out (never above the
# request); CAN FD frames; an error frame (bus-off) asserting the stop
# output; receive timestamps from SO_TIMESTAMP; the --log file in candump
# format (exactly 6 decimals) replayed by canplayer; SIGTERM and SIGINT
# ending in a safe stop with the stop output asserted. Prints loop figures
# ("measure:" lines) and ends with "N passed, N failed". Never skips.
set -uo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD

if [ -z "${WITH_VCAN_ENV:-}" ]; then
    # outside: build what we need, then run this script with a vcan0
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

PEER=$ROOT/build/hil/ig_vcan_peer
T=$(mktemp -d "${TMPDIR:-/tmp}/ig_vcan.XXXXXX")
# These checks are about the SocketCAN HAL (filters, log, FD, error frames,
# signals), not about timing. An emulated guest (qemu TCG, UML) on a shared
# host stalls the monitor's timer by up to ~0.35 s (seen at host load 7),
# which the monitor rightly latches as cycle_break (stale_cycles periods
# late, docs/monitor.md) before the HAL event under test. So the runs here
# tolerate 50 periods (0.5 s at 100 Hz); real-time behaviour, including the
# cycle_break latch itself, is tested by hil_vcan.sh's real-time part.
HAL_TOL='stale_cycles = 50\n'
trap 'rm -rf "$T"' EXIT
# every run here with a fresh restart marker of its own (the default,
# /run/impactguard/IFACE.run, is the product's; a killed run must not latch
# the next case): the wrapper execs, so $! is the monitor's pid
IG=$T/impactguard
printf '#!/bin/sh\nrm -f "%s/run.marker"\nexec "%s" --run-marker "%s/run.marker" "$@"\n' "$T" "$ROOT/build/impactguard" "$T" >"$IG"
chmod +x "$IG"
pass=0
fail=0
ok() {
    echo "ok   $1"
    pass=$((pass + 1))
}
bad() {
    echo "FAIL $1"
    shift
    for l in "$@"; do echo "     $l"; done
    fail=$((fail + 1))
}
check() { # NAME CONDITION-RESULT(0 ok) DETAILS...
    local name="$1" r="$2"
    shift 2
    if [ "$r" -eq 0 ]; then ok "$name"; else bad "$name" "$@"; fi
}
echo "env: $WITH_VCAN_ENV, $(uname -r)"

# expect_exit2 NAME EXPECTED-SUBSTRING CMD...: exit 2, exactly one line on stderr containing it
expect_exit2() {
    local name="$1" want="$2"
    shift 2
    "$@" >"$T/o" 2>"$T/e"
    local rc=$? lines
    lines=$(wc -l <"$T/e")
    if [ "$rc" -eq 2 ] && [ "$lines" -eq 1 ] && grep -qF -- "$want" "$T/e"; then
        ok "$name"
    else
        bad "$name" "exit $rc, $lines stderr lines, want '$want':" "$(head -3 "$T/e")"
    fi
}

# ---- argument, interface and configuration errors ------------------------
expect_exit2 "missing interface: exit 2, one line" "vcan9: no such CAN interface" \
    "$IG" --can vcan9 --robot test_2link
ip link add dev vcan1 type vcan 2>/dev/null
expect_exit2 "interface down: exit 2, one line" "vcan1: interface is down" "$IG" --can vcan1 --robot test_2link
ip link del dev vcan1 2>/dev/null
expect_exit2 "unknown robot: exit 2, one line" "--robot 'nope': unknown robot" "$IG" --can vcan0 --robot nope
expect_exit2 "bad rate: exit 2, one line" "--rate '0'" "$IG" --can vcan0 --robot test_2link --rate 0
printf 'latency_s = 0.004\nbogus_key = 1\n' >"$T/bad1.conf"
expect_exit2 "config unknown key: file, line and key" "$T/bad1.conf:2: bogus_key: unknown key" \
    "$IG" --can vcan0 --robot test_2link --config "$T/bad1.conf"
printf '# ramp longer than the timeout\nstop_ramp_cycles = 300\nstop_timeout_cycles = 10\n' >"$T/bad2.conf"
expect_exit2 "config refused by the monitor: file, line and key" "$T/bad2.conf:3: stop_timeout_cycles: refused" \
    "$IG" --can vcan0 --robot test_2link --rate 100 --config "$T/bad2.conf"
expect_exit2 "bus load above 70 %: refused" "is above the 70 % guideline" \
    "$IG" --can vcan0 --robot panda --rate 1000
expect_exit2 "missing config file: one line" "$T/none.conf: cannot read" \
    "$IG" --can vcan0 --robot test_2link --config "$T/none.conf"

# ---- filters ----------------------------------------------------------------
"$IG" --can vcan0 --robot test_2link --rate 100 --log "$T/f.log" >"$T/f.out" 2>&1 &
igp=$!
sleep 0.3
cansend vcan0 7FF#0011223344556677
cansend vcan0 300#00
cansend vcan0 12345678#0011
cansend vcan0 110#0102           # known id (joint state 0), wrong length
cansend vcan0 111#R              # known id as a remote frame: filtered (RTR never matches)
sleep 0.5
kill -TERM $igp
wait $igp
rc=$?
n_foreign=$(grep -cE ' (7FF|300|12345678)#' "$T/f.log")
n_known=$(grep -cE ' 110#0102$' "$T/f.log")
n_rtr=$(grep -cE ' 111#R' "$T/f.log")
grep -q 'bad_len=1 ' "$T/f.out"
badlen=$?
check "filters: only the monitor's ids reach it" $((rc != 0 || n_foreign != 0 || n_known != 1 || n_rtr != 0 || badlen != 0)) \
    "exit $rc, foreign $n_foreign, 110#0102 $n_known, rtr $n_rtr, bad_len counted $((badlen == 0))" "$(tail -2 "$T/f.out")"

# ---- native run with the peer ---------------------------------------------
candump -L -r 4194304 -T 3000 vcan0 >"$T/n.cd" 2>/dev/null &
cdp=$!
sleep 1 # candump must be listening before the first frame (UML starts processes slowly)
printf "${HAL_TOL}stop_output = file:%s\n" "$T/stop_value" >"$T/n.conf"
"$IG" --can vcan0 --robot test_2link --rate 100 --config "$T/n.conf" --log "$T/n.log" >"$T/n.out" 2>&1 &
igp=$!
sleep 0.3
"$PEER" --can vcan0 --joints 2 --rate 100 --seconds 3 --request 0.5 >"$T/n.peer" 2>&1
kill -TERM $igp
wait $igp
rc=$?
wait $cdp 2>/dev/null # candump -T: ends 3 s after the last frame, all drained
peer=$(cat "$T/n.peer")
val() { sed -nE "s/.* $1=([^ ]+).*/\1/p" <<<"$2"; }
run_seen=$(val run_seen "$peer")
excess=$(val max_excess "$peer")
clamped=$(val clamped "$peer")
check "native: monitor reaches RUN and answers with clamped frames" \
    $((rc != 0 || run_seen != 1 || clamped < 30)) "$peer" "$(tail -2 "$T/n.out")"
awk -v e="$excess" 'BEGIN { exit !(e <= 1e-6) }'
check "native: no clamped velocity above the request (max |clamped|-|req| = $excess)" $? "$peer"
# every frame the monitor sent is in its log and in candump's
tx_ig=$(grep -cE ' (100|108|140|141|148|170)#' "$T/n.log")
tx_cd=$(grep -cE ' (100|108|140|141|148|170)#' "$T/n.cd")
check "log: every frame sent is logged ($tx_ig, candump $tx_cd)" $((tx_ig == 0 || tx_ig != tx_cd)) ""
rx_ig=$(grep -cE ' (110|111|120)#' "$T/n.log")
rx_cd=$(grep -cE ' (110|111|120)#' "$T/n.cd")
check "log: frames received are logged ($rx_ig of $rx_cd on the bus)" \
    $((rx_ig == 0 || rx_ig > rx_cd || rx_cd - rx_ig > 5)) ""
# receive timestamps: the same frame in candump's log and ours (kernel time)
python3 - "$T/n.cd" "$T/n.log" >"$T/ts" <<'EOF'
import sys
def load(p):
    d = {}
    for l in open(p):
        t, i, f = l.split()
        if f[:3] in ("110", "111", "120"):
            d.setdefault(f, float(t[1:-1]))
    return d
a, b = load(sys.argv[1]), load(sys.argv[2])
common = [k for k in a if k in b]
diffs = sorted(abs(a[k] - b[k]) * 1e6 for k in common)
med = diffs[len(diffs) // 2] if diffs else 1e9
print(len(common), int(med), int(diffs[-1]) if diffs else 0)
EOF
read -r n_common med_us max_us <"$T/ts"
check "timestamps: receive times are kernel times (median |dt| vs candump ${med_us} us over $n_common frames)" \
    $((n_common < 50 || med_us > 500)) "max ${max_us} us"
# the log format: exactly 6 decimals, can-utils notation, one interface
nbad=$(grep -cvE '^\([0-9]{10}\.[0-9]{6}\) vcan0 ([0-9A-F]{3}|[0-9A-F]{8})(#[0-9A-F]*|#R|##[0-9A-F][0-9A-F]*)$' "$T/n.log")
check "log format: (sec.usec) iface ID#DATA, 6 decimals ($(wc -l <"$T/n.log") lines)" $((nbad != 0)) \
    "$(grep -vE '^\([0-9]{10}\.[0-9]{6}\) ' "$T/n.log" | head -2)"
# canplayer reads it back: replay without timing, count what arrives
candump -L -r 4194304 -T 3000 vcan0 >"$T/replay.cd" 2>/dev/null &
cdp=$!
sleep 1
# -t: ignore the timestamps, -g 2: 2 ms between frames (no queue overflow)
canplayer -t -g 2 -I "$T/n.log" 2>"$T/cp.err"
cprc=$?
sleep 1
wait $cdp 2>/dev/null # candump -T: ends 3 s after the last frame, all drained
n_log=$(wc -l <"$T/n.log")
n_rep=$(wc -l <"$T/replay.cd")
check "canplayer replays the log ($n_rep of $n_log frames)" $((cprc != 0 || n_rep != n_log)) "$(head -2 "$T/cp.err")"
# SIGTERM: safe stop, stop output asserted
grep -q 'signal: safe stop' "$T/n.out" && grep -q 'stop output asserted' "$T/n.out"
s1=$?
stopv=$(cat "$T/stop_value" 2>/dev/null | head -c1)
last_status=$(grep -E ' 100#' "$T/n.cd" | tail -1 | sed -E 's/.*#//')
stopbit=$(((0x${last_status:4:2} >> 4) & 1))
check "SIGTERM: exit 0, stop output asserted (file '$stopv', status bit $stopbit)" \
    $((rc != 0 || s1 != 0 || stopbit != 1)) "$(tail -3 "$T/n.out")"
[ "$stopv" = 1 ]
check "stop output file holds 1 (asserted) after the stop" $? ""

# ---- CAN FD ---------------------------------------------------------------------
printf "${HAL_TOL}bus.fd = yes\nbus.data_bitrate = 5000000\n" >"$T/fd.conf"
candump -L -r 4194304 -T 3000 vcan0 >"$T/fd.cd" 2>/dev/null &
cdp=$!
sleep 1
"$IG" --can vcan0 --robot test_2link --rate 100 --config "$T/fd.conf" --log "$T/fd.log" >"$T/fd.out" 2>&1 &
igp=$!
sleep 0.3
"$PEER" --can vcan0 --joints 2 --rate 100 --seconds 2 --request 0.3 --fd >"$T/fd.peer" 2>&1
kill -TERM $igp
wait $igp
rc=$?
wait $cdp 2>/dev/null # candump -T: ends 3 s after the last frame, all drained
peer=$(cat "$T/fd.peer")
n_fd_out=$(grep -cE ' 10F##1[0-9A-F]{40}$' "$T/fd.log")
n_fd_in=$(grep -cE ' 11F##' "$T/fd.log")
n_fd_cd=$(grep -cE ' 10F##' "$T/fd.cd")
check "FD: packed frames in (11F, $n_fd_in) and out (10F with BRS, 20 bytes, $n_fd_out)" \
    $((rc != 0 || n_fd_out < 30 || n_fd_in < 30 || n_fd_cd != n_fd_out || $(val run_seen "$peer") != 1)) \
    "candump saw $n_fd_cd 10F frames" "$peer" "$(tail -2 "$T/fd.out")"

# ---- error frames: bus-off -------------------------------------------------
printf "$HAL_TOL" >"$T/e.conf"
"$IG" --can vcan0 --robot test_2link --rate 100 --config "$T/e.conf" --log "$T/e.log" >"$T/e.out" 2>&1 &
igp=$!
sleep 0.3
"$PEER" --can vcan0 --joints 2 --rate 100 --seconds 3 --request 0.2 >"$T/e.peer" 2>&1 &
pp=$!
sleep 1.5
cansend vcan0 20000040#0000000000000000 # CAN_ERR_FLAG | CAN_ERR_BUSOFF
wait $pp
kill -TERM $igp
wait $igp
rc=$?
peer=$(cat "$T/e.peer")
grep -qE 'bus_off=1 err_frames=1 ' "$T/e.out"
c1=$?
n_err=$(grep -cE ' 20000040#0000000000000000$' "$T/e.log")
check "error frame: bus-off counted, logged, stop output asserted (peer last_stop=$(val last_stop "$peer"))" \
    $((rc != 0 || c1 != 0 || n_err != 1 || $(val last_stop "$peer") != 1 || $(val run_seen "$peer") != 1)) \
    "$peer" "$(tail -2 "$T/e.out")"

# ---- the interface goes down while running ---------------------------------
# input checks relaxed for the scheduling jitter of user-mode Linux, so the
# monitor is still in RUN (output released) when the interface goes away
printf 'stop_output = file:%s\nconsistency_tol_rad = 0.5\nstale_cycles = 50\ninput_fault_cycles = 100\n' \
    "$T/down_value" >"$T/d.conf"
"$IG" --can vcan0 --robot test_2link --rate 100 --config "$T/d.conf" >"$T/d.out" 2>&1 &
igp=$!
sleep 0.3
"$PEER" --can vcan0 --joints 2 --rate 100 --seconds 1.5 --request 0.2 >"$T/d.peer" 2>&1
was=$(cat "$T/down_value" 2>/dev/null | head -c1)
ip link set dev vcan0 down
sleep 1.5
now=$(cat "$T/down_value" 2>/dev/null | head -c1)
ip link set dev vcan0 up
kill -TERM $igp
wait $igp
rc=$?
grep -qE 'bus_off=1 ' "$T/d.out"
g=$?
[ "$now" = 1 ]
n1=$?
check "interface down while running: counted, stop output file asserted (was $was, now $now)" \
    $((rc != 0 || g != 0 || n1 != 0)) "$(cat "$T/d.peer")" "$(tail -2 "$T/d.out")"

# ---- SIGINT ---------------------------------------------------------------------
"$IG" --can vcan0 --robot test_2link --rate 100 >"$T/i.out" 2>&1 &
igp=$!
sleep 0.5
kill -INT $igp
wait $igp
rc=$?
grep -q 'stop output asserted' "$T/i.out"
g=$?
check "SIGINT: exit 0 with the stop output asserted" $((rc != 0 || g != 0)) "$(tail -2 "$T/i.out")"

# ---- --cycles and the loop at 1 kHz: figures -------------------------------
"$IG" --can vcan0 --robot test_2link --rate 1000 --cycles 5000 --config "$T/fd.conf" >"$T/k.out" 2>&1 &
igp=$!
sleep 0.2
"$PEER" --can vcan0 --joints 2 --rate 1000 --seconds 5 --request 0.2 --fd >"$T/k.peer" 2>&1
wait $igp
rc=$?
peer=$(cat "$T/k.peer")
last=$(grep 'stopped after' "$T/k.out")
echo "measure: impactguard 1 kHz, 5000 cycles ($WITH_VCAN_ENV): $last"
echo "measure: peer frame-out to clamped-frame-in: $(sed -E 's/.*(lat_n=.*)/\1/' <<<"$peer")"
check "1 kHz run with --cycles ends by itself (exit 0) and answers" $((rc != 0 || $(val clamped "$peer") < 30)) \
    "$peer" "$last"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
