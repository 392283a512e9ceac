#!/usr/bin/python3
"""What the CANopen master's bus carried, from a candump -L log of both
segments (kernel timestamps) and the master's timeline
(tests/hil/cia402_master_rt.py). Written from CiA 301/402 and
docs/protocol.md, not from the project's decoder: STATUS 0x100 (State bits
16..19, StopOutput bit 20, FaultCode bits 48..55, names from the DBC's value
table read with canmatrix), RPDO2 0x300+node (INTEGER32 LE, 1e-4 rad/s), TPDO2
0x280+node (0x6064 then 0x606C, INTEGER32 LE each), TPDO1 0x180+node
(statusword, bit 3 fault), heartbeat 0x700+node (1 byte NMT state, 0x05
operational, 0x7F pre-operational), SYNC 0x080.

usage: cia402_analyse.py CANDUMP.log TIMELINE.json CTL DRV N_JOINTS (prints JSON)
"""
import json
import struct
import sys

import canmatrix.formats

log_path, tl_path, ctl_if, drv_if, n = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5])
UNITS = 10000.0
tl = json.load(open(tl_path))
db = canmatrix.formats.loadp_flat("firmware/impactguard.dbc")
fault_names = {int(k): v for k, v in db.frame_by_id(canmatrix.ArbitrationId(0x100)).signal_by_name("FaultCode").values.items()}


# the master's request per joint as the bus carried it (its RPDO2 on the
# controller segment): value, previous value, time it changed
req_now = [[0.0, 0.0, 0.0] for _ in range(n)]


def request_at(t, j):
    """(request, previous request, time since it changed) of joint j at t"""
    cur, prev, since = req_now[j]
    return cur, prev, t - since


frames = []
for line in open(log_path):
    p = line.split()
    if len(p) != 3 or "#" not in p[2]:
        continue
    cid, data = p[2].split("#", 1)
    if data.startswith("#") or data.startswith("R"):
        continue
    frames.append((float(p[0].strip("()")), p[1], int(cid, 16), bytes.fromhex(data)))
frames.sort(key=lambda f: f[0])

r = {"frames": len(frames), "state_first_run_s": None, "stop_s": None, "fault": None, "max_ratio": 0.0,
     "ratio_fast_median": None, "ratio_fast_min": None, "ratio_fast_max": None, "rpdo2_seen": 0, "tpdo2_seen": 0,
     "tpdo1_seen": 0, "hb_seen": {}, "fwd_vel_match": 0, "fwd_vel_checked": 0, "syncs_ctl": 0, "syncs_drv": 0,
     "sync_period_ms": None, "last_hb_drv_s": {}, "first_fault_bit_s": {}, "first_preop_s": {}}
t0 = tl["start"]
fast = []
sync_t = []
for ts, iface, cid, d in frames:
    t = ts - t0
    if iface == ctl_if:
        if 0x301 <= cid <= 0x300 + n and len(d) == 4:
            j = cid - 0x301
            v = struct.unpack("<i", d)[0] / UNITS
            if v != req_now[j][0]:
                req_now[j] = [v, req_now[j][0], ts]
        elif cid == 0x100 and len(d) == 8:
            state, stop = d[2] & 0x0F, (d[2] >> 4) & 1
            if state == 1 and r["state_first_run_s"] is None:
                r["state_first_run_s"] = t
            # a stop after the master ended is the monitor's own shutdown, not a reaction
            if r["state_first_run_s"] is not None and stop and r["stop_s"] is None and ts <= tl["end"]:
                r["stop_s"] = t
                r["fault"] = fault_names.get(d[6], str(d[6]))
        elif cid == 0x080 and len(d) == 0:
            r["syncs_ctl"] += 1
            sync_t.append(ts)
        elif 0x281 <= cid <= 0x280 + n and len(d) == 8:
            r["tpdo2_seen"] += 1
            j = cid - 0x281
            vel = struct.unpack("<i", d[4:8])[0] / UNITS
            req, prev, _ = request_at(ts, j)
            r["fwd_vel_checked"] += 1
            if abs(vel) <= max(abs(req), abs(prev)) + 1e-3:
                r["fwd_vel_match"] += 1
        elif 0x181 <= cid <= 0x180 + n:
            r["tpdo1_seen"] += 1
        elif 0x701 <= cid <= 0x77F and len(d) == 1:
            node = str(cid - 0x700)
            r["hb_seen"][node] = r["hb_seen"].get(node, 0) + 1
    elif iface == drv_if:
        if 0x301 <= cid <= 0x300 + n and len(d) == 4:
            j = cid - 0x301
            v = struct.unpack("<i", d)[0] / UNITS
            r["rpdo2_seen"] += 1
            req, _, age = request_at(ts, j)
            if abs(req) > 1e-6 and age > 0.5 and r["stop_s"] is None:  # the steady answer to this request
                ratio = abs(v) / abs(req)
                r["max_ratio"] = max(r["max_ratio"], ratio)
                if abs(req) >= 0.25:
                    fast.append(ratio)
        elif cid == 0x080 and len(d) == 0:
            r["syncs_drv"] += 1
        elif 0x701 <= cid <= 0x77F and len(d) == 1 and r["stop_s"] is None:
            node = str(cid - 0x700)
            r["last_hb_drv_s"][node] = t
            if d[0] == 0x7F and node not in r["first_preop_s"] and r["state_first_run_s"] is not None:
                r["first_preop_s"][node] = t
        elif 0x181 <= cid <= 0x180 + n and len(d) >= 2 and r["stop_s"] is None:
            node = str(cid - 0x180)
            if ((struct.unpack("<H", d[0:2])[0] & 0x0008) and node not in r["first_fault_bit_s"]
                    and r["state_first_run_s"] is not None):
                r["first_fault_bit_s"][node] = t
if fast:
    fast.sort()
    r["ratio_fast_median"] = fast[len(fast) // 2]
    r["ratio_fast_min"], r["ratio_fast_max"] = fast[0], fast[-1]
    r["ratio_fast_n"] = len(fast)
if len(sync_t) > 10:
    iv = sorted((b - a) * 1000.0 for a, b in zip(sync_t, sync_t[1:]))
    r["sync_period_ms"] = {"median": round(iv[len(iv) // 2], 3), "p99": round(iv[int(len(iv) * 0.99)], 3),
                           "max": round(iv[-1], 3), "n": len(iv)}
print(json.dumps(r))
