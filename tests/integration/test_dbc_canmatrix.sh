#!/bin/bash
# DBC suite: firmware/impactguard.dbc loads in canmatrix (Debian
# python3-canmatrix, /usr/bin/python3), matches its generator, and decodes
# frames made by the C codecs (build/ig-proto-encode, candump log read with
# python-can) to the values the C code meant; the E2E CRC of every native
# frame is recomputed here independently. Ends with "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/../.."
work=build/test-dbc
mkdir -p "$work"
if [ ! -x build/ig-proto-encode ] || [ ! -x build/ig-proto-dbcinfo ]; then
    make -s --no-print-directory build/ig-proto-encode build/ig-proto-dbcinfo >/dev/null 2>&1 || true
fi
if ! build/ig-proto-encode "$work/frames.log" "$work/frames.exp" 40 >"$work/encode.out" 2>&1; then
    cat "$work/encode.out"
    echo "0 passed, 1 failed"
    exit 1
fi
exec /usr/bin/python3 - "$work/frames.log" "$work/frames.exp" <<'PY' 2> >(grep -v "is not supported" >&2)
import io, math, subprocess, sys

passed = failed = 0
def result(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print("ok   " + name)
    else:
        failed += 1
        print("FAIL " + name + (": " + detail if detail else ""))

def finish():
    print("%d passed, %d failed" % (passed, failed))
    sys.exit(0 if failed == 0 else 1)

try:
    import can
    import canmatrix
    import canmatrix.formats
except Exception as e:  # noqa
    result("import python-can and canmatrix", False, str(e))
    finish()

DBC = "firmware/impactguard.dbc"
try:
    db = canmatrix.formats.loadp_flat(DBC)
    result("DBC loads in canmatrix %s" % getattr(canmatrix, "__version__", "?"), db is not None and len(db.frames) > 0)
except Exception as e:  # noqa
    result("DBC loads in canmatrix", False, repr(e))
    finish()

# the checked-in DBC is what the generator writes
gen = subprocess.run(["/usr/bin/python3", "firmware/protocol/gen_dbc.py"], capture_output=True, text=True)
with open(DBC) as fh:
    result("DBC equals firmware/protocol/gen_dbc.py output", gen.returncode == 0 and gen.stdout == fh.read())

# layout sanity: Intel byte order, signals inside the frame, no overlaps
bad = []
for fr in db.frames:
    used = set()
    for s in fr.signals:
        if not s.is_little_endian:
            bad.append("%s.%s big-endian" % (fr.name, s.name))
        bits = set(range(s.start_bit, s.start_bit + s.size))
        if max(bits) >= 8 * fr.size:
            bad.append("%s.%s beyond the frame" % (fr.name, s.name))
        if used & bits:
            bad.append("%s.%s overlaps" % (fr.name, s.name))
        used |= bits
result("every signal little-endian, inside its frame, no overlap (%d frames)" % len(db.frames), not bad, "; ".join(bad[:5]))

# cycle times, SYNC and value tables (docs/protocol.md: every frame with a
# cycle in the frame tables is cyclic; the CiA 402 PDOs and SYNC follow the cycle)
def cycle_ms(fr):
    try:
        return int(fr.attributes.get("GenMsgCycleTime", fr.cycle_time) or 0)
    except Exception:  # noqa
        return int(getattr(fr, "cycle_time", 0) or 0)
event = ("ConfigRequest", "ConfigAck", "FaultReset")
cyclic = [f for f in db.frames if not f.name.startswith(event)]
missing = [f.name for f in cyclic if cycle_ms(f) <= 0]
result("GenMsgCycleTime set on every cyclic frame (%d frames)" % len(cyclic), not missing and len(cyclic) > 40,
       ", ".join(missing[:6]))
result("event frames carry no cycle time", all(cycle_ms(f) == 0 for f in db.frames if f.name.startswith(event)))
sync = db.frame_by_id(canmatrix.ArbitrationId(0x080))
result("SYNC frame 0x080 (length 0) with a cycle time", sync is not None and sync.size == 0 and cycle_ms(sync) > 0)
st = db.frame_by_id(canmatrix.ArbitrationId(0x100))
def values(fr, sig):
    s = fr.signal_by_name(sig) if fr is not None else None
    return {int(k): v for k, v in (s.values.items() if s is not None else [])}
want_tables = ["State", "StopCategory", "FaultCode", "LimitingPoint", "LimitingRegion", "PayloadStatus"]
if st is not None and st.signal_by_name("WaitReason") is not None:
    want_tables.append("WaitReason")
for sig in want_tables:
    v = values(st, sig)
    result("STATUS.%s has a value table (%d values)" % (sig, len(v)), len(v) >= 3)
fc = values(st, "FaultCode")
result("fault codes 0 and the category-0 codes are named", 0 in fc and 16 in fc and 17 in fc, str(sorted(fc)[:8]))
result("LimitingRegion / LimitingPoint name 15 as none", values(st, "LimitingRegion").get(15) == "none" and
       values(st, "LimitingPoint").get(15) == "none")
result("the diagnostics' region fields share the table",
       values(db.frame_by_id(canmatrix.ArbitrationId(0x140)), "LimitingRegion") == values(st, "LimitingRegion"))
hb = values(db.frame_by_id(canmatrix.ArbitrationId(0x701)), "NmtState")
result("CiA 301 heartbeat NmtState table (5 = operational)", hb.get(5) == "operational" and 0x7F in hb)

log, exp = sys.argv[1], sys.argv[2]
msgs = list(can.CanutilsLogReader(log))
with open(exp) as fh:
    lines = [l.split() for l in fh if l.strip()]
result("candump log parses with python-can (%d frames)" % len(msgs), len(msgs) == len(lines) and len(msgs) > 0,
       "%d frames, %d expectations" % (len(msgs), len(lines)))

def crc_e2e(data_id, data):
    # independent reading of AUTOSAR P01/P11 BOTH: J1850 poly 0x1D, register from 0,
    # over data ID low, high, then bytes 1..n-1
    r = 0
    for b in [data_id & 0xFF, data_id >> 8] + list(data[1:]):
        r ^= b
        for _ in range(8):
            r = ((r << 1) ^ 0x1D) & 0xFF if r & 0x80 else (r << 1) & 0xFF
    return r

frame_fail = {}
frames_ok = 0
crc_fail = 0
range_fail = []
type_fail = []
names_seen = set()
for msg, ln in zip(msgs, lines):
    idx, name = ln[0], ln[1]
    want = dict((kv.split("=")[0], float(kv.split("=")[1])) for kv in ln[2:])
    fr = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id))
    if fr is None or fr.name != name:
        frame_fail.setdefault(name, []).append("frame %s: DBC has %s" % (idx, fr.name if fr else None))
        continue
    names_seen.add(name)
    if fr.size != len(msg.data) or bool(fr.is_fd) != bool(msg.is_fd):
        type_fail.append("%s: DBC %d B fd=%s, frame %d B fd=%s" % (name, fr.size, fr.is_fd, len(msg.data), msg.is_fd))
    dec = fr.decode(bytes(msg.data))
    errs = []
    for sig, v in want.items():
        if sig not in dec:
            errs.append("%s missing in DBC" % sig)
            continue
        got = float(dec[sig].phys_value)
        s = fr.signal_by_name(sig)
        # the C value is a float32 of raw x factor: agree to float precision
        if abs(got - v) > 1e-6 * max(1.0, abs(v)) + 0.5 * float(s.factor) * 1e-3:
            errs.append("%s dbc %r c %r" % (sig, got, v))
        tol = 1e-6 * max(1.0, abs(v))  # float32 of the limit
        if not (float(s.min) - tol <= v <= float(s.max) + tol):
            range_fail.append("%s.%s=%r outside [%s, %s]" % (name, sig, v, s.min, s.max))
    # every DBC signal of the frame was checked
    for s in fr.signals:
        if s.name not in want:
            errs.append("%s not covered" % s.name)
    if not name.startswith("CiA"):
        if crc_e2e(0x4000 + msg.arbitration_id, msg.data) != msg.data[0]:
            crc_fail += 1
    if errs:
        frame_fail.setdefault(name, []).append("frame %s: %s" % (idx, "; ".join(errs[:4])))
    else:
        frames_ok += 1

for name in sorted(set(l[1] for l in lines)):
    fails = frame_fail.get(name, [])
    n = sum(1 for l in lines if l[1] == name)
    result("%-22s %3d frames decode through the DBC to the C values" % (name, n), not fails, "; ".join(fails[:2]))
result("every DBC message was exercised (%d of %d)" % (len(names_seen), len(db.frames)),
       names_seen == set(f.name for f in db.frames), str(sorted(set(f.name for f in db.frames) - names_seen)))
result("DBC frame length and FD flag match the C frames", not type_fail, "; ".join(type_fail[:3]))
result("C values within the DBC [min|max] of every signal", not range_fail, "; ".join(range_fail[:3]))
result("E2E CRC of every native frame recomputed independently", crc_fail == 0, "%d mismatches" % crc_fail)

finish()
PY
