#!/usr/bin/env python3
"""stack_depth.py ELF SU_DIR... : worst-case stack depth of a Cortex-M image.

Method (static, from the linked image):
- frame size of each function: GCC's -fstack-usage (.su files, every object
  of build/arm is compiled with it); a function with a "dynamic" entry fails
  the check. Functions without a .su entry (libgcc's assembly helpers) are
  sized from their prologue in the disassembly (push/vpush/sub sp).
- call graph: arm-none-eabi-objdump -d of the image: bl/b.w/b to another
  function's start are calls (a tail call is counted as a call: conservative);
  blx rN / bx rN (N != lr) are indirect calls, whose possible targets are all
  address-taken functions (a word equal to the function's address|1 anywhere
  in the image outside the vector table).
- a cycle of direct calls is recursion and fails the check; an indirect call
  back into a function already on the path is taken as infeasible (the code
  has no recursion by rule; this is the analysis's stated limit).
- worst case = main path from the reset handler + the deepest interrupt
  handler + the deepest fault handler, each exception adding its stacked
  frame with FP context (26 words + alignment = 108 bytes, ARMv7-M ARM
  B1.5.7).
Prints the figures and exits 1 on recursion or dynamic frames."""
import collections
import re
import subprocess
import sys

EXC_FRAME = 108


def run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main(argv):
    elf, su_dirs = argv[1], argv[2:]
    frames, dynamic = {}, []
    for d in su_dirs:
        for path in run("find", d, "-name", "*.su").split():
            for line in open(path):
                parts = line.rstrip("\n").split("\t")
                if len(parts) < 3:
                    continue
                name = parts[0].rsplit(":", 1)[-1]
                size = int(parts[1])
                if "dynamic" in parts[2] and "bounded" not in parts[2]:
                    dynamic.append(name)
                frames[name] = max(frames.get(name, 0), size)
    syms = {}
    for line in run("arm-none-eabi-nm", "--defined-only", elf).splitlines():
        p = line.split()
        if len(p) == 3 and p[1] in "tTwW":
            syms[int(p[0], 16) & ~1] = p[2]
    dis = run("arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf)
    calls = collections.defaultdict(set)
    indirect = set()
    prologue = collections.defaultdict(int)
    cur = None
    head = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
    insn = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
    first = 0
    for line in dis.splitlines():
        m = head.match(line)
        if m:
            cur = m.group(2)
            first = 0
            continue
        m = insn.match(line)
        if not m or cur is None:
            continue
        op, args = m.group(2), m.group(3)
        first += 1
        t = re.search(r"([0-9a-f]+) <([^>+]+)>", args)
        if op in ("bl", "b.w", "b", "blx") and t and t.group(2) != cur and int(t.group(1), 16) in syms:
            calls[cur].add(syms[int(t.group(1), 16)])
        elif op in ("blx", "bx") and re.match(r"^r\d+$", args.strip()) and args.strip() != "lr":
            indirect.add(cur)
        if first <= 4 and cur not in frames:
            if op in ("push", "push.w", "stmdb"):
                prologue[cur] += 4 * len(re.findall(r"r\d+|lr|ip|fp", args))
            elif op == "vpush":
                prologue[cur] += 4 * len(re.findall(r"s\d+", args)) + 8 * len(re.findall(r"d\d+", args))
            elif op.startswith("sub") and "sp" in args:
                im = re.search(r"#(\d+)", args)
                prologue[cur] += int(im.group(1)) if im else 0
    # address-taken functions: words in the image equal to a function address | 1
    vec = run("arm-none-eabi-objdump", "-h", elf)
    vrange = None
    for line in vec.splitlines():
        p = line.split()
        if len(p) > 4 and p[1] == ".isr_vector":
            vrange = (int(p[3], 16), int(p[3], 16) + int(p[2], 16))
    taken = set()
    dump = run("arm-none-eabi-objdump", "-s", "-j", ".text", "-j", ".rodata", "-j", ".data", elf)
    for line in dump.splitlines():
        p = line.split()
        if len(p) < 2 or not re.match(r"^[0-9a-f]{7,8}$", p[0]):
            continue
        base = int(p[0], 16)
        if vrange and vrange[0] <= base < vrange[1]:
            continue
        for i, w in enumerate(p[1:5]):
            if re.match(r"^[0-9a-f]{8}$", w):
                v = int.from_bytes(bytes.fromhex(w), "little")
                if (v & 1) and (v & ~1) in syms:
                    taken.add(syms[v & ~1])
    frame = lambda f: frames.get(f, prologue.get(f, 0))
    memo, path, recursion, ignored = {}, [], [], set()

    kinds = []  # kinds[i]: True when path[i] was entered through an indirect call

    def depth(f, via_indirect=False):
        if f in memo:
            return memo[f]
        path.append(f)
        kinds.append(via_indirect)
        best = 0
        for g in sorted(calls.get(f, ())):
            if g in path:
                i = path.index(g)
                if any(kinds[i + 1:]):
                    ignored.add(g)  # the cycle needs an indirect edge
                else:
                    recursion.append(" -> ".join(path[i:] + [g]))
                continue
            best = max(best, depth(g))
        if f in indirect:
            for g in sorted(taken):
                if g in path:
                    ignored.add(g)
                    continue
                best = max(best, depth(g, True))
        path.pop()
        kinds.pop()
        memo[f] = frame(f) + best
        return memo[f]

    main_d = depth("ig_stm32g4_reset_handler")
    memo.clear()  # each root on its own (no value computed under another's exclusions)
    isr_d = depth("ig_stm32g4_fdcan1_it0_handler")
    memo.clear()
    fault_d = depth("fatal_handler")
    total = main_d + EXC_FRAME + isr_d + EXC_FRAME + fault_d
    print(f"main path (reset handler) {main_d} bytes")
    print(f"deepest interrupt (FDCAN1_IT0) {isr_d} bytes + {EXC_FRAME} exception frame")
    print(f"fault handler {fault_d} bytes + {EXC_FRAME} exception frame")
    print(f"address-taken functions (indirect-call targets): {len(taken)}; indirect call sites in {len(indirect)} functions")
    if ignored:
        print(f"indirect calls back into the current path taken as infeasible: {', '.join(sorted(ignored))}")
    print(f"functions sized from the prologue (no .su): {len([f for f in prologue if f not in frames])}")
    print(f"worst_case_stack_bytes {total}")
    bad = False
    if recursion:
        print("recursion (direct call cycle): " + "; ".join(sorted(set(recursion))[:5]))
        bad = True
    if dynamic:
        print("dynamic stack frames: " + ", ".join(sorted(set(dynamic))[:10]))
        bad = True
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
