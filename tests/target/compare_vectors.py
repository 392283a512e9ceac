#!/usr/bin/env python3
"""compare_vectors.py HOST_OUT TARGET_OUT [--ulp-bound N]

Compares the vector lines ("TAG INDEX f|u 0xBITS") the host and the
Cortex-M4F image printed (tests/target/ig_vec.h). u lines must be equal;
f lines must be bit-identical, or within N units in the last place (default
0: bit-exact; see ig_vec.h for why that is expected). NaNs compare equal to
NaNs whatever their payload (x86 and ARM make different default NaNs).
Prints one line per tag (count, max ulp difference), then "OK" or the first
differences, and exits 0 when everything is within the bound."""
import re
import struct
import sys

LINE = re.compile(r"^(\S+) (\d+) ([fu]) 0x([0-9a-f]{8})$")


def parse(path):
    rows = []
    with open(path, encoding="ascii", errors="replace") as f:
        for raw in f:
            m = LINE.match(raw.strip())
            if m:
                rows.append((m.group(1), int(m.group(2)), m.group(3), int(m.group(4), 16)))
    return rows


def is_nan(bits):
    return (bits & 0x7F800000) == 0x7F800000 and (bits & 0x007FFFFF) != 0


def ordered(bits):
    """Maps float bits to integers whose difference counts ulps."""
    return bits if bits < 0x80000000 else 0x80000000 - bits


def to_float(bits):
    return struct.unpack("<f", struct.pack("<I", bits))[0]


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    bound = 0
    for i, a in enumerate(argv):
        if a == "--ulp-bound" and i + 1 < len(argv):
            bound = int(argv[i + 1])
            args = [x for x in args if x != argv[i + 1]]
    if len(args) != 2:
        print(__doc__)
        return 2
    host, target = parse(args[0]), parse(args[1])
    ok = True
    if len(host) == 0:
        print("no vector lines from the host")
        return 1
    if [(t, i, k) for t, i, k, _ in host] != [(t, i, k) for t, i, k, _ in target]:
        print(f"the vector lists differ: host {len(host)} lines, target {len(target)} lines")
        hs = {(t, i, k) for t, i, k, _ in host}
        ts = {(t, i, k) for t, i, k, _ in target}
        for x in sorted(hs - ts)[:5]:
            print("  only on the host:", x)
        for x in sorted(ts - hs)[:5]:
            print("  only on the target:", x)
        return 1
    stats = {}
    bad = []
    for (tag, idx, kind, hb), (_, _, _, tb) in zip(host, target):
        s = stats.setdefault(tag, [0, 0, 0.0])
        s[0] += 1
        if kind == "u":
            d = 0 if hb == tb else None
        elif is_nan(hb) or is_nan(tb):
            d = 0 if (is_nan(hb) and is_nan(tb)) else None
        else:
            d = abs(ordered(hb) - ordered(tb))
            hv, tv = to_float(hb), to_float(tb)
            if d and hv != 0.0:
                s[2] = max(s[2], abs(hv - tv) / abs(hv))
        if d is None or d > bound:
            bad.append((tag, idx, kind, hb, tb, d))
            s[1] = max(s[1], 1 << 30 if d is None else d)
        elif d > s[1]:
            s[1] = d
    for tag, (n, maxulp, rel) in stats.items():
        print(f"  {tag:24s} {n:6d} values  max {maxulp} ulp  max rel {rel:.3g}")
    if bad:
        ok = False
        print(f"{len(bad)} values beyond {bound} ulp, first ones:")
        for tag, idx, kind, hb, tb, d in bad[:10]:
            extra = f" ({to_float(hb)!r} vs {to_float(tb)!r})" if kind == "f" else ""
            print(f"  {tag} {idx}: host 0x{hb:08x} target 0x{tb:08x}{extra}")
    else:
        print(f"OK: {len(host)} values within {bound} ulp")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
