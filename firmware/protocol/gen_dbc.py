#!/usr/bin/python3
"""Writes firmware/impactguard.dbc from the native-profile layout table below
and the code's own definitions.

The layout mirrors firmware/protocol/ig_native.h (and the CiA 402 defaults of
ig_cia402.h). The value tables (fault codes, states, stop categories,
regions, limiting points, payload/config results, NMT states) and the cycle
times come from the C code: build/ig-proto-dbcinfo prints them (from
ig_monitor_fault_name, ig_monitor_state_name, the enums and
ig_app_config_default), so a new fault code or a renamed region reaches the
DBC when it is regenerated; tests/integration/test_dbc_canmatrix.sh checks
that the DBC decodes frames made by the C codecs to the values the C code
meant, and that the checked-in DBC equals this script's output.
Usage: gen_dbc.py [OUT] [--dbcinfo PROGRAM]   (default: stdout, build/ig-proto-dbcinfo)"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def load_info(prog):
    out = subprocess.run([prog], capture_output=True, text=True, check=True).stdout
    return json.loads(out)

S, U = "-", "+"  # signed, unsigned


def e2e():
    return [("CRC", 0, 8, U, 1, 0, 0, 255, ""), ("Counter", 8, 4, U, 1, 0, 0, 14, "")]


def tag():
    return [("CycleTag", 12, 4, U, 1, 0, 0, 15, "")]


msgs = []  # (id, name, len, fd, sender, comment, signals)


def add(i, name, ln, fd, sender, comment, sigs):
    msgs.append((i, name, ln, fd, sender, comment, e2e() + sigs))


add(0x100, "Status", 8, False, "Monitor", "Monitor status every cycle. LimitingPoint/Region 15 = none.", [
    ("State", 16, 4, U, 1, 0, 0, 15, ""), ("StopOutput", 20, 1, U, 1, 0, 0, 1, ""),
    ("StopCategory", 21, 2, U, 1, 0, 0, 2, ""), ("Standstill", 23, 1, U, 1, 0, 0, 1, ""),
    ("Alpha", 24, 16, U, 0.0001, 0, 0, 1, ""), ("LimitingPoint", 40, 4, U, 1, 0, 0, 15, ""),
    ("LimitingRegion", 44, 4, U, 1, 0, 0, 15, ""), ("FaultCode", 48, 8, U, 1, 0, 0, 255, ""),
    ("InputsValid", 56, 1, U, 1, 0, 0, 1, ""), ("WaitReason", 57, 3, U, 1, 0, 0, 5, ""),
    ("PayloadStatus", 60, 4, U, 1, 0, 0, 3, "")])


def vel_group(base, name, sender, comment):
    for g in range(3):
        sigs = tag()
        for k in range(3):
            j = 3 * g + k
            if j < 7:
                sigs.append(("Vel_J%d" % j, 16 + 16 * k, 16, S, 0.001, 0, -30, 30, "rad/s"))
        add(base + g, "%s_G%d" % (name, g), 8, False, sender, comment + " Joints %d..%d." % (3 * g, min(3 * g + 2, 6)), sigs)


def vel_fd(i, name, sender, comment):
    sigs = tag() + [("NJoints", 16, 8, U, 1, 0, 1, 7, "")]
    for j in range(7):
        sigs.append(("Vel_J%d" % j, 24 + 16 * j, 16, S, 0.001, 0, -30, 30, "rad/s"))
    add(i, name, 20, True, sender, comment, sigs)


vel_group(0x108, "VelClamped", "Monitor", "Clamped joint velocities (rounded toward zero).")
vel_fd(0x10F, "VelClampedFD", "Monitor", "Clamped joint velocities, all joints (rounded toward zero).")
for j in range(7):
    add(0x110 + j, "JointState_J%d" % j, 8, False, "Drives", "Measured state of joint %d." % j, tag() + [
        ("Position", 16, 24, S, 0.0001, 0, -100, 100, "rad"),
        ("Velocity", 40, 24, S, 0.0001, 0, -50, 50, "rad/s")])
sigs = tag() + [("NJoints", 16, 8, U, 1, 0, 1, 7, "")]
for j in range(7):
    sigs.append(("Pos_J%d" % j, 24 + 48 * j, 24, S, 0.0001, 0, -100, 100, "rad"))
    sigs.append(("Vel_J%d" % j, 48 + 48 * j, 24, S, 0.0001, 0, -50, 50, "rad/s"))
add(0x11F, "JointStatesFD", 48, True, "Drives", "Measured state of all joints of one sample.", sigs)
vel_group(0x120, "VelRequest", "Controller", "Requested joint velocities.")
vel_fd(0x12F, "VelRequestFD", "Controller", "Requested joint velocities, all joints.")
for p in range(4):
    add(0x140 + p, "DiagPoint_P%d" % p, 8, False, "Monitor", "Diagnostics of monitored point %d. LimitingRegion 15 = none." % p, [
        ("LimitingRegion", 12, 4, U, 1, 0, 0, 15, ""),
        ("ReflectedMass", 16, 16, U, 0.01, 0, 0, 655.35, "kg"),
        ("Speed", 32, 16, U, 0.0001, 0, 0, 6.5535, "m/s"),
        ("AllowedSpeed", 48, 16, U, 0.0001, 0, 0, 6.5535, "m/s")])
REG = ["Frontal", "Nasal", "Larynx", "Chest"]
add(0x148, "DiagForces", 8, False, "Monitor", "Predicted force per region (worst over points, rounded up).",
    [("Force_%s" % REG[r], 16 + 12 * r, 12, U, 2, 0, 0, 8190, "N") for r in range(4)])
sigs = [("NPoints", 16, 8, U, 1, 0, 0, 4, "")]
for p in range(4):
    sigs += [("Mass_P%d" % p, 24 + 48 * p, 16, U, 0.01, 0, 0, 655.35, "kg"),
             ("Speed_P%d" % p, 40 + 48 * p, 16, U, 0.0001, 0, 0, 6.5535, "m/s"),
             ("Allowed_P%d" % p, 56 + 48 * p, 16, U, 0.0001, 0, 0, 6.5535, "m/s"),
             ("Region_P%d" % p, 280 + 4 * p, 4, U, 1, 0, 0, 15, "")]
sigs += [("Force_%s" % REG[r], 216 + 16 * r, 16, U, 0.1, 0, 0, 6553.5, "N") for r in range(4)]
add(0x14F, "DiagFD", 48, True, "Monitor", "All diagnostics in one frame.", sigs)


def cfg_classic(result):
    s = [("Result", 12, 4, U, 1, 0, 0, 3, "")] if result else []
    return s + [("Mass", 16, 12, U, 0.01, 0, 0, 40.95, "kg")] + [
        ("Com%s" % a, 28 + 12 * k, 12, S, 0.001, 0, -2.047, 2.047, "m") for k, a in enumerate("XYZ")]


def cfg_fd(result):
    s = [("Tag", 16, 8, U, 1, 0, 0, 255, ""), ("HasInertia", 24, 1, U, 1, 0, 0, 1, "")]
    if result:
        s.append(("Result", 28, 4, U, 1, 0, 0, 3, ""))
    s.append(("Mass", 32, 16, U, 0.001, 0, 0, 65.535, "kg"))
    s += [("Com%s" % a, 48 + 16 * k, 16, S, 0.0001, 0, -3.2767, 3.2767, "m") for k, a in enumerate("XYZ")]
    s += [("I%s" % a, 96 + 16 * k, 16, U, 0.0001, 0, 0, 6.5535, "kg.m2") for k, a in enumerate(["xx", "yy", "zz"])]
    s += [("I%s" % a, 144 + 16 * k, 16, S, 0.0001, 0, -3.2767, 3.2767, "kg.m2") for k, a in enumerate(["xy", "xz", "yz"])]
    return s


add(0x150, "ConfigRequest", 8, False, "Controller", "Payload (point mass) in the flange frame; mass rounded up.", cfg_classic(False))
add(0x151, "ConfigAck", 8, False, "Monitor", "Payload in force after the last request; Result 0 none, 1 applied, 2 refused (moving), 3 refused (range).", cfg_classic(True))
add(0x158, "ConfigRequestFD", 24, True, "Controller", "Payload with inertia about the COM, flange frame.", cfg_fd(False))
add(0x159, "ConfigAckFD", 24, True, "Monitor", "Payload in force; echoes Tag; Result as ConfigAck.", cfg_fd(True))
add(0x160, "FaultReset", 8, False, "Controller", "Fault reset request; Key must be 0xC1EA.", [
    ("Key", 16, 16, U, 1, 0, 49642, 49642, ""), ("FaultCode", 32, 16, U, 1, 0, 0, 65535, "")])
for node, name, sender in ((0, "Heartbeat_Monitor", "Monitor"), (1, "Heartbeat_Controller", "Controller")):
    add(0x170 + node, name, 8, False, sender, "Heartbeat of node %d." % node, [
        ("NodeState", 16, 8, U, 1, 0, 0, 255, ""), ("Uptime", 24, 32, U, 1, 0, 0, 4294967295, "ms"),
        ("ProtocolVersion", 56, 8, U, 1, 0, 1, 1, "")])
cia = []  # (id, name, len, fd, sender, comment, signals, cycle kind)
for n in range(1, 8):
    cia.append((0x280 + n, "CiA402_TPDO2_Node%d" % n, 8, False, "Drives",
                "CiA 402 TPDO2 of node %d (default mapping); raw drive units, scaling per joint." % n,
                [("PositionActual_6064", 0, 32, S, 1, 0, -2147483648, 2147483647, "counts"),
                 ("VelocityActual_606C", 32, 32, S, 1, 0, -2147483648, 2147483647, "vel.units")], "cycle"))
    cia.append((0x300 + n, "CiA402_RPDO2_Node%d" % n, 4, False, "Monitor",
                "CiA 402 RPDO2 of node %d: target velocity (clamped command; in gateway mode the controller's request on the controller segment), raw drive units." % n,
                [("TargetVelocity_60FF", 0, 32, S, 1, 0, -2147483648, 2147483647, "vel.units")], "cycle"))
    cia.append((0x180 + n, "CiA402_TPDO1_Node%d" % n, 2, False, "Drives",
                "CiA 402 TPDO1 of node %d (gateway defaults): statusword; bit 3 = fault (drive supervision)." % n,
                [("Statusword_6041", 0, 16, U, 1, 0, 0, 65535, "")], "cycle"))
    cia.append((0x200 + n, "CiA402_RPDO1_Node%d" % n, 2, False, "Controller",
                "CiA 402 RPDO1 of node %d (gateway defaults): controlword, forwarded unchanged to the drive segment." % n,
                [("Controlword_6040", 0, 16, U, 1, 0, 0, 65535, "")], "cycle"))
    cia.append((0x700 + n, "CiA301_Heartbeat_Node%d" % n, 1, False, "Drives",
                "CiA 301 heartbeat of node %d: NMT state; supervised against the consumer heartbeat time." % n,
                [("NmtState", 0, 7, U, 1, 0, 0, 127, "")], "drive_heartbeat"))
cia.append((0x080, "CiA301_SYNC", 0, False, "Controller",
            "CiA 301 SYNC (length 0): starts each cycle; in gateway mode forwarded to the drive segment after the clamped RPDOs.",
            [], "cycle"))

# cycle kind of each native message (by name prefix); None = event frame
CYCLE_OF = [("Status", "cycle"), ("VelClamped", "cycle"), ("JointState", "cycle"), ("VelRequest", "cycle"),
            ("Diag", "diag"), ("Heartbeat_", "heartbeat")]


def cycle_kind(name):
    for prefix, kind in CYCLE_OF:
        if name.startswith(prefix):
            return kind
    return None


def num(v):
    if isinstance(v, float):
        s = ("%.6f" % v).rstrip("0").rstrip(".")
        return s if s not in ("", "-0") else "0"
    return str(v)


def render(info):
    out = ['VERSION "impactguard native profile 1"', "", "", "NS_ :",
           "\tNS_DESC_", "\tCM_", "\tBA_DEF_", "\tBA_", "\tVAL_", "\tCAT_DEF_", "\tCAT_", "\tFILTER", "\tBA_DEF_DEF_",
           "\tEV_DATA_", "\tENVVAR_DATA_", "\tSGTYPE_", "\tSGTYPE_VAL_", "\tBA_DEF_SGTYPE_", "\tBA_SGTYPE_",
           "\tSIG_TYPE_REF_", "\tVAL_TABLE_", "\tSIG_GROUP_", "\tSIG_VALTYPE_", "\tSIGTYPE_VALTYPE_",
           "\tBO_TX_BU_", "\tBA_DEF_REL_", "\tBA_REL_", "\tBA_DEF_DEF_REL_", "\tBU_SG_REL_", "\tBU_EV_REL_",
           "\tBU_BO_REL_", "\tSG_MUL_VAL_", "", "BS_:", "", "BU_: Monitor Controller Drives", "", ""]
    allm = [m + (cycle_kind(m[1]),) for m in msgs] + cia
    recv = {"Monitor": "Controller,Drives", "Controller": "Monitor", "Drives": "Monitor"}
    for (i, name, ln, fd, sender, comment, sigs, kind) in allm:
        out.append("BO_ %d %s: %d %s" % (i, name, ln, sender))
        for (sn, start, length, sign, f, o, lo, hi, unit) in sigs:
            out.append(' SG_ %s : %d|%d@1%s (%s,%s) [%s|%s] "%s" %s' %
                       (sn, start, length, sign, num(f), num(o), num(lo), num(hi), unit, recv[sender]))
        out.append("")
    out.append("")
    period = {"cycle": info["cycle_ms"], "diag": info["diag_ms"], "heartbeat": info["heartbeat_ms"],
              "drive_heartbeat": info["drive_heartbeat_ms"]}
    for (i, name, ln, fd, sender, comment, sigs, kind) in allm:
        when = (" Cycle time %d ms at the default %d Hz (scales with --rate)." % (period[kind], info["rate_hz"])
                if kind in ("cycle", "diag", "heartbeat") else
                " Every %d ms (the drives' producer heartbeat time, gateway default)." % period[kind]
                if kind else " Event frame.")
        out.append('CM_ BO_ %d "%s%s";' % (i, comment, when))
    for (i, name, ln, fd, sender, comment, sigs) in msgs:
        out.append('CM_ SG_ %d CRC "E2E profile-11 style CRC-8 SAE J1850 over data ID 0x%04X (both bytes, low first) and bytes 1..%d";'
                   % (i, 0x4000 + i, ln - 1))
        out.append('CM_ SG_ %d Counter "E2E alive counter 0..14";' % i)
    out.append('BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","reserved","reserved","reserved","reserved",'
               '"reserved","reserved","reserved","reserved","reserved","reserved","reserved","reserved","StandardCAN_FD","ExtendedCAN_FD";')
    out.append('BA_DEF_ BO_ "CANFD_BRS" ENUM "0","1";')
    out.append('BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;')
    out.append('BA_DEF_DEF_ "VFrameFormat" "StandardCAN";')
    out.append('BA_DEF_DEF_ "CANFD_BRS" "0";')
    out.append('BA_DEF_DEF_ "GenMsgCycleTime" 0;')
    for (i, name, ln, fd, sender, comment, sigs, kind) in allm:
        if kind:
            out.append('BA_ "GenMsgCycleTime" BO_ %d %d;' % (i, period[kind]))
    for (i, name, ln, fd, sender, comment, sigs, kind) in allm:
        if fd:
            out.append('BA_ "VFrameFormat" BO_ %d 14;' % i)
            out.append('BA_ "CANFD_BRS" BO_ %d 1;' % i)
    def val(i, sig, table):
        out.append("VAL_ %d %s %s ;" % (i, sig, " ".join('%d "%s"' % (v, n) for v, n in table)))
    val(0x100, "State", info["State"])
    val(0x100, "StopCategory", info["StopCategory"])
    val(0x100, "LimitingPoint", info["LimitingPoint"])
    val(0x100, "LimitingRegion", info["LimitingRegion"])
    val(0x100, "FaultCode", info["FaultCode"])
    val(0x100, "PayloadStatus", info["PayloadStatus"])
    if "WaitReason" in info:
        val(0x100, "WaitReason", info["WaitReason"])
    for p in range(4):
        val(0x140 + p, "LimitingRegion", info["LimitingRegion"])
        val(0x14F, "Region_P%d" % p, info["LimitingRegion"])
    val(0x151, "Result", info["ConfigResult"])
    val(0x159, "Result", info["ConfigResult"])
    val(0x160, "FaultCode", info["FaultCode"])
    for n in range(1, 8):
        val(0x700 + n, "NmtState", info["NmtState"])
    out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    args = sys.argv[1:]
    prog = os.path.join(ROOT, "build", "ig-proto-dbcinfo")
    if "--dbcinfo" in args:
        k = args.index("--dbcinfo")
        prog = args[k + 1]
        del args[k:k + 2]
    text = render(load_info(prog))
    if args:
        with open(args[0], "w") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
