#!/bin/bash
# Suite: the firmware's numeric core on the target instruction set.
# Runs the same test vectors (tests/target/vec_*.c: models/core math, the rbd
# evaluation and the monitor step when those modules are in the build) on the
# host (gcc -O2, x86-64) and on a Cortex-M4F image under qemu-system-arm -M
# mps2-an386, compares them bit for bit (tests/target/compare_vectors.py; the
# bound and why it holds: tests/target/ig_vec.h), and reports the Cortex-M
# instruction counts (method: tests/target/ig_target.h) as bench lines.
#   test_target_vectors.sh          the suite, ends with "N passed, N failed"
#   test_target_vectors.sh --bench  only the bench lines on stdout (diagnostics on
#                                   stderr; exit 1 without figures if the vectors fail)
set -uo pipefail
cd "$(dirname "$0")/../.."
bench_only=0
[ "${1:-}" = "--bench" ] && bench_only=1
pass=0
fail=0
result() { # NAME OK
    if [ "$2" -eq 0 ]; then echo "ok   $1"; pass=$((pass + 1)); else echo "FAIL $1"; fail=$((fail + 1)); fi
}
say() { [ $bench_only -eq 1 ] || echo "$@"; }
out=build/target/vectors
mkdir -p "$out"
make -s --no-print-directory build/target/target_vectors.elf build/target/vectors_host >"$out/make.log" 2>&1
rc=$?
# diagnostics: on stdout in the suite, on stderr with --bench (whose stdout
# carries only "bench: NAME VALUE UNIT" lines)
diag() { if [ $bench_only -eq 1 ]; then "$@" >&2; else "$@"; fi; }
if [ $rc -ne 0 ]; then
    diag tail -n 30 "$out/make.log"
fi
[ $bench_only -eq 1 ] || result "vectors build for the host and for the Cortex-M4F" $rc
if [ $rc -ne 0 ]; then
    [ $bench_only -eq 1 ] && exit 1
    echo "$pass passed, $((fail)) failed"
    exit 1
fi

make -s --no-print-directory print-vec-have >"$out/have.txt" 2>/dev/null
build/target/vectors_host >"$out/host.txt" 2>&1
rc=$?
rc_host=$rc
[ $bench_only -eq 1 ] || result "host run (exit $rc)" $rc
tests/target/run_qemu.sh build/target/target_vectors.elf "${IG_QEMU_TIMEOUT:-300}" >"$out/target.txt" 2>&1
rc=$?
[ $rc -eq 0 ] && grep -q '^vectors done$' "$out/target.txt"
rc2=$?
[ $bench_only -eq 1 ] || result "target run under qemu (exit $rc)" $rc2
[ $rc2 -eq 0 ] || diag tail -n 5 "$out/target.txt"
if [ $bench_only -eq 1 ] && { [ $rc_host -ne 0 ] || [ $rc2 -ne 0 ]; }; then
    echo "test_target_vectors.sh: the vectors did not run (host exit $rc_host, target exit $rc): no figures" >&2
    exit 1
fi

if [ $bench_only -eq 0 ]; then
    tags=$(awk '$3=="f"||$3=="u"{print $1}' "$out/host.txt" | sort -u | tr '\n' ' ')
    say "suites in this build: $tags"
    cmp=$(python3 tests/target/compare_vectors.py "$out/host.txt" "$out/target.txt" --ulp-bound 0)
    rc=$?
    echo "$cmp"
    result "host and Cortex-M4F results bit-identical (0 ulp)" $rc
    # the comparison can fail: one value moved by 1 ulp must be caught
    python3 -c 'import sys,re
done=False
for l in open(sys.argv[1]):
    m=re.match(r"^(\S+ \d+ f 0x)([0-9a-f]{8})$", l.strip())
    if m and not done:
        l="%s%08x\n" % (m.group(1), int(m.group(2),16) ^ 1); done=True
    sys.stdout.write(l)' "$out/target.txt" >"$out/target_1ulp.txt"
    python3 tests/target/compare_vectors.py "$out/host.txt" "$out/target_1ulp.txt" --ulp-bound 0 >/dev/null
    [ $? -eq 1 ]
    result "the comparison catches a 1-ulp difference" $?
    # each module's suite, when built, must be present in the output
    for want in core_sin rbd_mass_matrix monitor_checksum; do
        mod=${want%%_*}
        case $mod in
        rbd) grep -q '^VEC_HAVE_RBD=1' "$out/have.txt" 2>/dev/null || continue ;;
        monitor) grep -q '^VEC_HAVE_MONITOR=1' "$out/have.txt" 2>/dev/null || continue ;;
        esac
        grep -q "^$want " "$out/host.txt"
        result "suite $mod ran ($want present)" $?
    done
fi

# instruction counts -> bench lines
count() { awk -v k="$1" '$1=="icount" && $2==k {print $3}' "$out/target.txt"; }
emit() { # NAME KEY
    local v
    v=$(count "$2")
    if [ -n "$v" ] && [ "$v" != "unavailable" ]; then
        echo "bench: $1 $v instr"
    fi
}
emit core_sincos_f_m4_instr core_sincos_f
emit rbd_eval_panda_m4_instr rbd_eval_panda
emit monitor_step_panda_m4_instr monitor_step_panda
v=$(awk '$1=="stack_used_bytes"{print $2}' "$out/target.txt")
[ -n "$v" ] && echo "bench: target_vectors_stack_high_water_bytes $v bytes"
if [ $bench_only -eq 0 ]; then
    st=$(awk '$1=="monitor_state_after"{print $2}' "$out/target.txt")
    if [ -n "$st" ]; then
        [ "$st" = "1" ]
        result "monitor step counted in RUN (state $st)" $?
    fi
    echo "$pass passed, $fail failed"
fi
[ "$fail" -eq 0 ]
