#!/usr/bin/python3
"""A CANopen master (CiA 301/402) for the gateway test, written from the
standards' frame layouts and docs/protocol.md, not from the project's
encoder: NMT start, SYNC every period, per drive the RPDO1 controlword
(0x200 + node: shutdown 0x06, switch on 0x07, enable operation 0x0F) and the
RPDO2 target velocity (0x300 + node, INTEGER32 little-endian, the documented
default scaling of 1 unit per 1e-4 rad/s); it reads the forwarded TPDO2
(0x280 + node: 0x6064, 0x606C), TPDO1 statusword (0x180 + node), heartbeats
(0x700 + node) and the monitor's STATUS (0x100; State bits 16..19,
StopOutput bit 20, FaultCode bits 48..55, names from the DBC's value table
read with canmatrix). A second socket on the drive segment is only a bus
monitor: it sees the clamped RPDO2 the drives get.

usage: cia402_master.py CTL DRV N_JOINTS PERIOD_MS PHASE... (prints JSON)
phases: run:SECONDS:V  request V rad/s on joints 0..2 for SECONDS
"""
import json
import struct
import sys
import time

import can
import canmatrix.formats

ctl_if, drv_if, n, period_ms = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
phases = sys.argv[5:]
UNITS = 10000.0  # 1 unit per 1e-4 rad/s (docs/configuration.md, CiA 402 defaults)

db = canmatrix.formats.loadp_flat("firmware/impactguard.dbc")
fault_names = {int(k): v for k, v in db.frame_by_id(canmatrix.ArbitrationId(0x100)).signal_by_name("FaultCode").values.items()}

# kernel filters: only what the master reads (TPDO1/TPDO2, heartbeats,
# STATUS) and, on the drive segment, the RPDO2 the drives get
ctl = can.Bus(interface="socketcan", channel=ctl_if, receive_own_messages=False,
              can_filters=[{"can_id": 0x180, "can_mask": 0x780}, {"can_id": 0x280, "can_mask": 0x780},
                           {"can_id": 0x700, "can_mask": 0x780}, {"can_id": 0x100, "can_mask": 0x7FF}])
drv = can.Bus(interface="socketcan", channel=drv_if, receive_own_messages=False,
              can_filters=[{"can_id": 0x300, "can_mask": 0x780}])


def send(bus, cid, data):
    bus.send(can.Message(arbitration_id=cid, data=bytes(data), is_extended_id=False))


res = {"state_first_run_s": None, "max_ratio": 0.0, "min_ratio_fast": None, "rpdo2_seen": 0, "tpdo2_seen": 0,
       "tpdo1_seen": 0, "hb_seen": {}, "last_hb_s": {}, "stop_s": None, "fault": None, "stop_output": 0,
       "state": None, "syncs": 0, "fwd_vel_max": 0.0, "fwd_vel_match": 0, "fwd_vel_checked": 0}
t0 = time.monotonic()
send(ctl, 0x000, [0x01, 0x00])  # NMT: start all nodes
cw_seq = [0x06, 0x07, 0x0F]
req = [0.0] * n
req_since = [0.0] * n
fast = []
prev_req = [0.0] * n  # the drives may still move at the previous request
last_clamped = [0.0] * n


def drain(deadline):
    while True:
        left = deadline - time.monotonic()
        m = ctl.recv(timeout=max(0.0, min(left, 0.002)))
        while m is not None:
            now = time.monotonic() - t0
            i = m.arbitration_id
            if 0x281 <= i <= 0x280 + n and len(m.data) == 8:
                res["tpdo2_seen"] += 1
                vel = struct.unpack("<i", bytes(m.data[4:8]))[0] / UNITS
                res["fwd_vel_max"] = max(res["fwd_vel_max"], abs(vel))
                j = i - 0x281
                res["fwd_vel_checked"] += 1
                if abs(vel) <= max(abs(req[j]), prev_req[j]) + 1e-3:
                    res["fwd_vel_match"] += 1
            elif 0x181 <= i <= 0x180 + n:
                res["tpdo1_seen"] += 1
            elif 0x701 <= i <= 0x77F and len(m.data) == 1:
                node = str(i - 0x700)
                res["hb_seen"][node] = res["hb_seen"].get(node, 0) + 1
                res["last_hb_s"][node] = now
            elif i == 0x100 and len(m.data) == 8:
                state = m.data[2] & 0x0F
                stop = (m.data[2] >> 4) & 1
                res["state"] = state
                if state == 1 and res["state_first_run_s"] is None:
                    res["state_first_run_s"] = now
                if res["state_first_run_s"] is not None and stop and res["stop_s"] is None:
                    res["stop_s"] = now
                    res["fault"] = fault_names.get(m.data[6], str(m.data[6]))
                    res["stop_output"] = stop
            m = ctl.recv(timeout=0)
        d = drv.recv(timeout=0)
        while d is not None:
            if 0x301 <= d.arbitration_id <= 0x300 + n and len(d.data) == 4:
                j = d.arbitration_id - 0x301
                v = struct.unpack("<i", bytes(d.data))[0] / UNITS
                last_clamped[j] = v
                res["rpdo2_seen"] += 1
                steady = time.monotonic() - req_since[j] > 0.5  # the answer to this request, not the last one
                if abs(req[j]) > 1e-6 and steady:
                    r = abs(v) / abs(req[j])
                    res["max_ratio"] = max(res["max_ratio"], r)
                    if abs(req[j]) >= 0.35:
                        fast.append(r)
            d = drv.recv(timeout=0)
        if time.monotonic() >= deadline:
            return


k = 0
tick = time.monotonic()
for ph in phases:
    kind, secs, v = ph.split(":")
    end = time.monotonic() + float(secs)
    while time.monotonic() < end:
        tick = max(tick + period_ms / 1000.0, time.monotonic() - period_ms / 1000.0)  # a fixed schedule
        for j in range(n):
            send(ctl, 0x201 + j, struct.pack("<H", cw_seq[min(k, 2)]))
            want = float(v) if (j < 3 and k > 3) else 0.0
            if want != req[j]:
                prev_req[j] = abs(req[j])
                req[j] = want
                req_since[j] = time.monotonic()
            send(ctl, 0x301 + j, struct.pack("<i", int(round(req[j] * UNITS))))
        send(ctl, 0x080, b"")  # SYNC, length 0
        res["syncs"] += 1
        k += 1
        drain(tick + period_ms / 1000.0)
if fast:
    fast.sort()
    res["min_ratio_fast"] = fast[len(fast) // 2]  # median of the steady answers
res["period_ms_mean"] = round((time.monotonic() - t0) * 1000.0 / max(1, res["syncs"]), 1)
print(json.dumps(res))
