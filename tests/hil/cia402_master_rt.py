#!/usr/bin/python3
"""A CANopen master (CiA 301/402) at a real rate, for the gateway test on a
real kernel (tests/hil/test_cia402_gateway.sh, qemu path). Written from the
standards' frame layouts and docs/protocol.md, not from the project's
encoder. Python cannot send 2 frames per drive plus a SYNC every 4 ms inside
an emulated guest, so the periodic frames are the kernel's: python-can's
socketcan send_periodic (CAN_BCM TX_SETUP), one task per frame, the SYNC
task started last (each period the SYNC follows that period's RPDOs).

  NMT 0x000 [0x01, 0x00]            start all nodes
  RPDO1 0x200+node  UNSIGNED16 LE   controlword: 0x06 shutdown, 0x07 switch
                                    on (once each, with a SYNC), then 0x0F
                                    enable operation, periodic
  RPDO2 0x300+node  INTEGER32 LE    target velocity, 1 unit per 1e-4 rad/s
                                    (the documented default scaling), periodic;
                                    changed per phase (BCM update)
  SYNC  0x080, length 0             periodic, PERIOD_MS

What the bus carried is read afterwards from a candump -L log of both
segments (tests/hil/cia402_analyse.py), with kernel timestamps.

usage: cia402_master_rt.py CTL N_JOINTS PERIOD_MS TIMELINE.json READY GO PHASE...
READY: a file it creates once its bus is open (python starts slowly in an
emulated guest); it then waits up to 60 s for the file GO (the monitor is up)
phases: run:SECONDS:V  request V rad/s on joints 0..2 for SECONDS
TIMELINE.json: wall-clock (time.time(), the clock of candump's timestamps)
start of every phase and its request.
"""
import json
import os
import struct
import sys
import time

import can

ctl_if, n, period_ms, timeline_path = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
ready_path, go_path = sys.argv[5], sys.argv[6]
phases = sys.argv[7:]
UNITS = 10000.0  # 1 unit per 1e-4 rad/s (docs/configuration.md, CiA 402 defaults)
period = period_ms / 1000.0

bus = can.Bus(interface="socketcan", channel=ctl_if, receive_own_messages=False,
              can_filters=[{"can_id": 0x7FF, "can_mask": 0x7FF, "extended": True}])  # reads nothing


def msg(cid, data):
    return can.Message(arbitration_id=cid, data=bytes(data), is_extended_id=False)


def rpdo2(j, v):
    return msg(0x301 + j, struct.pack("<i", int(round(v * UNITS))))


open(ready_path, "w").close()
for _ in range(600):
    if os.path.exists(go_path):
        break
    time.sleep(0.1)
timeline = {"period_ms": period_ms, "start": time.time(), "phases": []}
bus.send(msg(0x000, [0x01, 0x00]))  # NMT: start all nodes
time.sleep(0.05)
for cw in (0x06, 0x07):
    for j in range(n):
        bus.send(msg(0x201 + j, struct.pack("<H", cw)))
        bus.send(rpdo2(j, 0.0))
    bus.send(msg(0x080, b""))
    time.sleep(0.05)
tasks_v = []
tasks = []
for j in range(n):
    tasks.append(bus.send_periodic(msg(0x201 + j, struct.pack("<H", 0x0F)), period))
    tasks_v.append(bus.send_periodic(rpdo2(j, 0.0), period))
sync = bus.send_periodic(msg(0x080, b""), period)
timeline["sync_start"] = time.time()
time.sleep(4 * period)
for ph in phases:
    kind, secs, v = ph.split(":")
    want = float(v)
    for j in range(min(3, n)):
        tasks_v[j].modify_data(rpdo2(j, want))
    timeline["phases"].append({"t": time.time(), "v": want, "joints": [0, 1, 2][:n]})
    time.sleep(float(secs))
timeline["end"] = time.time()
sync.stop()
for t in tasks + tasks_v:
    t.stop()
bus.shutdown()
with open(timeline_path, "w") as f:
    json.dump(timeline, f)
print(json.dumps(timeline))
