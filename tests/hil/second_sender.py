#!/usr/bin/python3
"""An independent second sender on vcan (issue 12), written from
docs/protocol.md only (not from the project's encoder):

  second_sender.py IFACE CAN_ID EVERY_MS READY_FILE [LIMIT_MS [CYCLE_MS]]

Waits until the monitor's STATUS (0x100, byte 2 bits 0..3 = state) has said
RUN (1) for 300 ms, then sends frames on CAN_ID (0x120 VEL_REQUEST group 0,
or 0x108 VEL_CLAMPED group 0: 8 bytes, joint 0 = 1.000 rad/s as int16 x
1e-3 at bits 16..31) every EVERY_MS with its own alive counter (byte 1 bits
0..3, 0..14, starting at 7) and its own valid E2E CRC: CRC-8 SAE J1850
(poly 0x1D, register 0x00, no final XOR) over the data ID 0x4000 + CAN_ID
(low byte, high byte) and bytes 1..7, in byte 0.

Time: the bus's own. With a time master sending SYNC (0x080, 0 or 1 byte:
bus-synchronous pacing) one SYNC is one cycle of CYCLE_MS (default 1), and EVERY_MS is
rounded to whole SYNCs; without SYNCs, the wall clock. The frames are read back in bus order
(receive_own_messages), so the reaction is counted from the first injected
frame's place on the bus to the first STATUS saying SAFE_STOP (2) or FAULT
(3). Prints one line 'second-sender: ...' and exits 0 if the monitor left
RUN within LIMIT_MS (default 50), 1 if not, 2 on a setup error."""
import sys
import time

import can

SYNC_ID = 0x080
STATUS_ID = 0x100


def crc8_j1850(data_id, body):
    reg = 0x00
    for b in [data_id & 0xFF, (data_id >> 8) & 0xFF] + list(body):
        reg ^= b
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg


def frame(can_id, counter, dq0_rad_s):
    raw = int(round(dq0_rad_s * 1000.0)) & 0xFFFF
    body = [counter & 0x0F, raw & 0xFF, (raw >> 8) & 0xFF, 0, 0, 0, 0]  # bytes 1..7, cycle tag 0
    return bytes([crc8_j1850(0x4000 + can_id, body)] + body)


def main():
    if len(sys.argv) < 5:
        print(__doc__)
        return 2
    iface, can_id, every_ms, ready = sys.argv[1], int(sys.argv[2], 16), int(sys.argv[3]), sys.argv[4]
    limit_ms = float(sys.argv[5]) if len(sys.argv) > 5 else 50.0
    cycle_ms = float(sys.argv[6]) if len(sys.argv) > 6 else 1.0
    bus = can.interface.Bus(channel=iface, interface="socketcan", receive_own_messages=True, fd=True,
                            can_filters=[{"can_id": SYNC_ID, "can_mask": 0x7FF},
                                         {"can_id": STATUS_ID, "can_mask": 0x7FF},
                                         {"can_id": can_id, "can_mask": 0x7FF}])
    open(ready, "w").close()
    syncs = 0
    run_since = None      # bus time (ms) since STATUS says RUN
    t0 = time.monotonic()
    counter = 7
    sent = []             # payloads sent, to find them in bus order
    first_ms = None       # bus time of the first injected frame on the bus
    inj_ms = []           # bus times of the injected frames seen
    next_send = None
    stop_ms = None
    fault = None
    use_sync = False
    deadline = time.monotonic() + 300.0
    waited = 0.0
    while time.monotonic() < deadline:
        m = bus.recv(timeout=5.0)
        if m is None:
            waited += 5.0
            if run_since is None and waited < 120.0:
                continue  # the plant and the monitor may take a while to start (UML)
            break
        now_ms = syncs * cycle_ms if use_sync else (time.monotonic() - t0) * 1e3
        if m.arbitration_id == SYNC_ID and not m.is_fd and len(m.data) <= 1:
            use_sync = True
            syncs += 1
            now_ms = syncs * cycle_ms
        elif m.arbitration_id == STATUS_ID and len(m.data) == 8:
            state = m.data[2] & 0x0F
            if state == 1 and run_since is None:
                run_since = now_ms
            if first_ms is not None and stop_ms is None and state in (2, 3):
                stop_ms = now_ms
                fault = m.data[6]
        elif m.arbitration_id == can_id and bytes(m.data) in sent:
            if first_ms is None:
                first_ms = now_ms
            inj_ms.append(now_ms)
        if stop_ms is not None:
            break
        if run_since is not None and now_ms - run_since >= 300.0:
            if next_send is None:
                next_send = now_ms
            if now_ms >= next_send and len(sent) < 1000:
                d = frame(can_id, counter, 1.0)
                counter = (counter + 1) % 15
                sent.append(d)
                bus.send(can.Message(arbitration_id=can_id, data=d, is_extended_id=False))
                next_send += every_ms
            if first_ms is not None and now_ms - first_ms > 500.0:
                break
    bus.shutdown()
    gaps = [b - a for a, b in zip(inj_ms, inj_ms[1:])]
    clock = ("SYNC = %g ms, bus-synchronous" % cycle_ms) if use_sync else "wall clock"
    if first_ms is None or stop_ms is None:
        print("second-sender: 0x%03X every %d ms: monitor did not leave RUN (frames sent %d, on the bus %d, run %s)"
              % (can_id, every_ms, len(sent), len(inj_ms), run_since is not None))
        return 1
    react = stop_ms - first_ms
    print("second-sender: 0x%03X every %d ms (%s): stop %.1f ms after the first injected frame, fault code %d, "
          "%d frames injected before it, spacing on the bus %s..%s ms"
          % (can_id, every_ms, clock, react, fault, len(inj_ms),
             ("%.0f" % min(gaps)) if gaps else "-", ("%.0f" % max(gaps)) if gaps else "-"))
    return 0 if react <= limit_ms else 1


if __name__ == "__main__":
    sys.exit(main())
