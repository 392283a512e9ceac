#!/bin/bash
# HIL suite over vcan (make hil; part of make test through TEST_SCRIPTS):
# build/impactguard and build/ig-plant as separate processes on vcan0, in one
# with_vcan.sh run (one user-mode Linux boot when the kernel has no vcan).
# Never skips: a missing binary, interface or tool is a failure.
cd "$(dirname "$0")/../.."
if [ "${1:-}" != "--inner" ]; then
    WITH_VCAN_TIMEOUT=${WITH_VCAN_TIMEOUT:-1500} exec tests/hil/with_vcan.sh tests/hil/hil_vcan.sh --inner
fi
set -u
pass=0
fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
W=$(mktemp -d /tmp/hil.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$W"' EXIT
echo "hil: environment ${WITH_VCAN_ENV:-?}"
for b in build/impactguard build/ig-plant; do
    [ -x "$b" ] || { bad "missing $b"; echo "$pass passed, $fail failed"; exit 1; }
done
printf 'bus.fd = true\nbus.data_bitrate = 5000000\n' >"$W/fd.cfg"

# run_pair NAME SCENARIO [PLANT_ARGS...]: monitor + plant, candump log in $W/NAME.log
run_pair() {
    local name="$1" scn="$2"
    shift 2
    candump -L vcan0 >"$W/$name.log" 2>/dev/null &
    local cd=$!
    build/impactguard --can vcan0 --robot panda --rate 1000 --config "$W/fd.cfg" --quiet >"$W/$name.mon" 2>&1 &
    local mon=$!
    sleep 0.3
    # bounded: a plant that cannot keep its rate (e.g. under user-mode Linux)
    # is stopped after 2x its scenario's duration + 5 s, and then fails
    local dur
    dur=$(sed -n 's/^duration_s *\([0-9.]*\).*/\1/p' "$scn" | tail -1)
    timeout -s TERM "$(echo "${dur:-10} * 2 + 5" | bc)" \
        build/ig-plant --can vcan0 --fd --quiet --scenario "$scn" --monitor-pid "$mon" "$@" >"$W/$name.out" 2>&1
    local rc=$?
    kill -TERM "$mon" 2>/dev/null
    wait "$mon" 2>/dev/null
    sleep 0.1
    kill "$cd" 2>/dev/null
    wait "$cd" 2>/dev/null
    grep 'ig-plant: result' "$W/$name.out" | sed "s/^/  $name: /"
    return $rc
}

# 1. every fault scenario reaches the safe stop in time (or is rejected)
for s in host_sim/scenarios/fault_*.scn; do
    n=$(basename "$s" .scn)
    if run_pair "$n" "$s"; then ok "$n"; else bad "$n"; tail -3 "$W/$n.out" "$W/$n.mon"; fi
done

# 2. the demo sweep over vcan: contact within tolerance
if run_pair demo host_sim/scenarios/demo_face.scn && grep -q 'within_tolerance=1' "$W/demo.out"; then
    ok "demo_face over vcan: contact within tolerance"
else
    bad "demo_face over vcan"
fi

# 3. faults injected from outside with cansend: bad-CRC joint states
cat >"$W/ext.scn" <<'SCN'
robot panda
duration_s 3
start 0 -0.3 0 -2.2 0 2.0 0.8
move_cart 0.6 -0.4 0.45 speed 0.3 accel 2
SCN
( sleep 2.0; for i in $(seq 1 200); do cansend vcan0 11F##1$(printf '%096d' 0) 2>/dev/null; done ) &
inj=$!
run_pair ext "$W/ext.scn"
wait $inj 2>/dev/null
if grep -q 'stop_state_ms=-1' "$W/ext.out" && grep -qE '^\([0-9.]+\) vcan0 100#' "$W/ext.log"; then
    # the plant's result has no fault time; read the monitor's STATUS frames instead
    st=$(/usr/bin/python3 - "$W/ext.log" <<'PY'
import sys
last=None
for line in open(sys.argv[1]):
    p=line.split()
    if len(p)==3 and p[2].startswith('100#'):
        last=int(p[2][4:][4:6],16)&0x0F
print(last)
PY
)
    if [ "$st" = 2 ] || [ "$st" = 3 ]; then ok "cansend bad-CRC injection -> monitor state $st (safe stop/fault)"; else bad "cansend injection: final monitor state $st"; fi
else
    bad "cansend injection: no status frames"
fi

# 4. python-can client reading STATUS through the DBC (canmatrix)
if [ -f firmware/impactguard.dbc ]; then
    if /usr/bin/python3 - "$W/demo.log" 2>"$W/dbc.err" <<'PY'
import sys, canmatrix.formats
db = canmatrix.formats.loadp_flat("firmware/impactguard.dbc")
fr = db.frame_by_id(canmatrix.ArbitrationId(0x100))
n = 0
for line in open(sys.argv[1]):
    p = line.split()
    if len(p) == 3 and p[2].startswith('100#'):
        data = bytes.fromhex(p[2][4:])
        sig = fr.decode(data)
        n += 1
print("decoded", n, "STATUS frames;", {k: v.raw_value for k, v in list(sig.items())[:4]})
sys.exit(0 if n > 100 else 1)
PY
    then ok "STATUS frames decode through the DBC"; else bad "DBC decode"; cat "$W/dbc.err" | tail -3; fi
else
    bad "firmware/impactguard.dbc missing: cannot decode the status frames through the DBC"
fi

# 5. 60 s at 1 kHz, 7 joints: no lost answer; jitter, latency, overruns
cat >"$W/long.scn" <<'SCN'
robot panda
duration_s 60
start 0 -0.3 0 -2.2 0 2.0 0.8
SCN
for i in $(seq 1 30); do
    echo "move_joint 0.5 -0.2 0.3 -2.0 0.2 2.1 0.9 speed 0.4 timeout_s 3" >>"$W/long.scn"
    echo "move_joint -0.5 -0.4 -0.3 -2.3 -0.2 1.9 0.7 speed 0.4 timeout_s 3" >>"$W/long.scn"
done
run_pair long "$W/long.scn"
/usr/bin/python3 - "$W/long.log" "$W/long.out" >"$W/long.fig" <<'PY'
import sys, re
st=[]; cl=[]
for line in open(sys.argv[1]):
    p=line.split()
    if len(p)!=3: continue
    t=float(p[0][1:-1]); fid=p[2].split('#')[0]
    if fid=='11F': st.append(t)
    elif fid=='10F': cl.append(t)
lat=[]; lost=0; j=0
for i,t in enumerate(st):
    nxt = st[i+1] if i+1<len(st) else 1e30
    while j<len(cl) and cl[j]<t: j+=1
    if j<len(cl) and cl[j]<nxt: lat.append(cl[j]-t)
    else: lost+=1
def pct(a,q): a=sorted(a); return a[min(len(a)-1,int(q*len(a)))] if a else float('nan')
per=[b-a for a,b in zip(cl,cl[1:])]
jit=[abs(x-0.001) for x in per]
res=open(sys.argv[2]).read()
m=re.search(r'overruns=(\d+)',res)
print("hil: frames state %d clamped %d; unanswered %d" % (len(st),len(cl),lost))
print("hil: latency state->clamped median %.1f us, p99 %.1f us, max %.1f us" % (pct(lat,.5)*1e6,pct(lat,.99)*1e6,max(lat)*1e6 if lat else -1))
print("hil: clamped-frame period jitter median %.1f us, p99 %.1f us, max %.1f us" % (pct(jit,.5)*1e6,pct(jit,.99)*1e6,max(jit)*1e6 if jit else -1))
print("hil: plant overruns %s" % (m.group(1) if m else "?"))
print("bench: hil_latency_median %.1f us" % (pct(lat,.5)*1e6))
print("bench: hil_latency_p99 %.1f us" % (pct(lat,.99)*1e6))
print("UNANSWERED %d of %d" % (lost, len(st)))
PY
cat "$W/long.fig"
un=$(sed -n 's/^UNANSWERED \([0-9]*\) of \([0-9]*\)/\1 \2/p' "$W/long.fig")
set -- $un
if [ "${2:-0}" -gt 50000 ] && [ "${1:-1}" -eq 0 ]; then ok "60 s at 1 kHz: every state frame answered"; else bad "60 s at 1 kHz: ${1:-?} of ${2:-?} state frames unanswered"; fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
