#!/usr/bin/python3
"""The operator's side of a restart (issue 12), written from docs/protocol.md
only (not from the project's encoder):

  restart_client.py IFACE SECONDS RESET(0|1) [READY_FILE]

Once its socket is open it creates READY_FILE (if given), then reads the monitor's STATUS (0x100: byte 2 bits 0..3 state 0 START_UP,
1 RUN, 2 SAFE_STOP, 3 FAULT; byte 6 fault code) for SECONDS. With RESET=1,
once STATUS has said FAULT for 0.5 s it sends ONE FAULT_RESET (0x160,
8 bytes: byte 0 CRC-8 SAE J1850, poly 0x1D, register 0x00, no final XOR,
over the data ID 0x4000 + 0x160 (low byte, high byte) and bytes 1..7;
byte 1 bits 0..3 alive counter 0; bits 16..31 key 0xC1EA little-endian;
bits 32..47 fault code 0 = whatever is latched; bytes 6..7 zero).
Prints one line:
  restart: first_state=S first_fault=F reset_sent=0|1 states_after=S,S.. last_state=S last_fault=F
(states_after: the distinct states after the reset, in order of first
appearance; '-' without a reset). Exit 0, 2 on a setup error."""
import sys
import time

import can

STATUS_ID = 0x100
RESET_ID = 0x160


def crc8_j1850(data_id, body):
    reg = 0x00
    for b in [data_id & 0xFF, (data_id >> 8) & 0xFF] + list(body):
        reg ^= b
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg


def fault_reset(counter):
    body = [counter & 0x0F, 0xEA, 0xC1, 0x00, 0x00, 0x00, 0x00]
    return bytes([crc8_j1850(0x4000 + RESET_ID, body)] + body)


def main():
    if len(sys.argv) not in (4, 5):
        print(__doc__)
        return 2
    iface, seconds, do_reset = sys.argv[1], float(sys.argv[2]), sys.argv[3] == "1"
    bus = can.interface.Bus(channel=iface, interface="socketcan", fd=True,
                            can_filters=[{"can_id": STATUS_ID, "can_mask": 0x7FF}])
    if len(sys.argv) == 5:
        open(sys.argv[4], "w").close()
    first = None
    last = None
    fault_since = None
    sent = False
    after = []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        m = bus.recv(timeout=0.5)
        if m is None or len(m.data) < 8:
            continue
        state, fault = m.data[2] & 0x0F, m.data[6]
        if first is None:
            first = (state, fault)
        last = (state, fault)
        now = time.monotonic()
        if sent:
            if not after or after[-1] != state:
                if state not in after:
                    after.append(state)
        elif do_reset and state == 3:
            fault_since = now if fault_since is None else fault_since
            if now - fault_since >= 0.5:
                bus.send(can.Message(arbitration_id=RESET_ID, data=fault_reset(0), is_extended_id=False))
                sent = True
    bus.shutdown()
    if first is None:
        print("restart: no STATUS frame")
        return 0
    print("restart: first_state=%d first_fault=%d reset_sent=%d states_after=%s last_state=%d last_fault=%d"
          % (first[0], first[1], 1 if sent else 0, ",".join(str(s) for s in after) if after else "-",
             last[0], last[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
