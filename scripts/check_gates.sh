#!/bin/bash
# The static gates of `make check` (also run first by `make test`):
#  1. the freestanding code compiled with -ffreestanding -nostdlib for the
#     host (-m64 and -m32) and for the Cortex-M4F (by make gate-objs), and
#     the MCU-only sources (MCU_GATE_SRCS) for the Cortex-M4F;
#  2. no libc symbol (malloc, free, printf, ...) referenced by these objects:
#     every undefined symbol must be defined by another of them, or be a
#     compiler-emitted memcpy/memset/memmove/memcmp, a libgcc helper, or (on
#     the MCU) an address the linker script defines;
#  3. cppcheck with the MISRA C:2012 addon (deviations: tools/misra/,
#     docs/misra.md) over the freestanding library (FS_SRCS, FS_REAL_SRCS,
#     TABLE_SRCS) together with the MCU-only firmware sources (MCU_GATE_SRCS:
#     start-up, board, C runtime, target main), so rules across translation
#     units see the whole image;
#  4. clang-tidy with the checked-in .clang-tidy: the library as host C, the
#     MCU-only sources as Cortex-M4F C (--target=arm-none-eabi).
# Lists come from the Makefile (make check / make test); run by hand, the
# script asks make for them. Ends with "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
pass=0
fail=0
result() { # NAME OK
    if [ "$2" -eq 0 ]; then
        echo "ok   $1"
        pass=$((pass + 1))
    else
        echo "FAIL $1"
        fail=$((fail + 1))
    fi
}
FS_SRCS=${FS_SRCS:-$(make -s --no-print-directory print-fs-only)}
FS_REAL_SRCS=${FS_REAL_SRCS:-$(make -s --no-print-directory print-fs-real)}
# MCU_GATE_SRCS: set but empty means "none" (a tree without an MCU target)
MCU_GATE_SRCS=${MCU_GATE_SRCS-$(make -s --no-print-directory print-mcu-gate 2>/dev/null)}
fs_srcs="$FS_SRCS $FS_REAL_SRCS"
mcu_srcs="$MCU_GATE_SRCS"
# what the Cortex-M4F clang-tidy parse needs (the firmware's ARM_FLAGS, as
# far as clang takes them)
MCU_TIDY_FLAGS="--target=arm-none-eabi -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffreestanding"

# object files of the gates, named from the source lists (not found under
# build/, so stale objects of removed or MCU-test sources do not count)
fs_objs() { # ARCH (fs64, fs32, arm): what make gate-objs builds
    local s
    for s in $FS_SRCS; do echo "build/$1/obj/${s%.c}.o"; done
    for s in $FS_REAL_SRCS; do echo "build/$1/objf/${s%.c}.o" "build/$1/objd/${s%.c}.o"; done
}
mcu_objs() { # the MCU-only objects, Cortex-M4F (the firmware's own rules)
    local s
    for s in $mcu_srcs; do echo "build/arm/obj/${s%.c}.o"; done
}

# 1. the gate objects exist (make gate-objs built them with -Werror), and the
#    MCU-only objects with the firmware's flags
mkdir -p build
# shellcheck disable=SC2046
make -s --no-print-directory gate-objs $(mcu_objs) >build/gate-objs.log 2>&1
rc=$?
[ $rc -eq 0 ] || tail -n 20 build/gate-objs.log
result "freestanding build (-ffreestanding -nostdlib, x86-64, i386, cortex-m4f; MCU-only objects for cortex-m4f)" $rc

# 2. symbol check per architecture. Allowed besides what the objects define:
#    the four functions GCC requires of a freestanding environment (defined
#    on the MCU by hal/stm32g4/ig_rt.c), the compiler's support helpers in
#    libgcc (ARM EABI __aeabi_*, the i386 64-bit division __[u]divdi3,
#    __[u]moddi3, __[u]divmoddi4; the images link -lgcc), the stack protector
#    and PIC symbols of the host toolchain, and per architecture EXTRA.
check_syms() { # NAME NM EXTRA_REGEX OBJECTS...
    local name="$1" nm="$2" extra="$3" objs defined undefined bad missing=""
    shift 3
    objs="$*"
    [ -n "$objs" ] || return 1
    local o
    for o in $objs; do [ -f "$o" ] || missing="$missing $o"; done
    if [ -n "$missing" ]; then
        echo "  $name: missing objects:$missing"
        return 1
    fi
    # shellcheck disable=SC2086
    defined=$($nm --defined-only $objs 2>/dev/null | awk 'NF==3{print $3}' | sort -u)
    # shellcheck disable=SC2086
    undefined=$($nm -u $objs 2>/dev/null | awk 'NF>=2{print $2}' | sort -u)
    bad=$(comm -23 <(echo "$undefined") <(echo "$defined") |
        grep -vE '^(memcpy|memset|memmove|memcmp|__aeabi_[a-z0-9_]+|__u?(div|mod)di3|__u?divmoddi4|__stack_chk_fail|_GLOBAL_OFFSET_TABLE_|__x86\.get_pc_thunk\.[a-z]+)$' |
        grep -vE "^(${extra})$" || true)
    if [ -n "$bad" ]; then
        echo "  $name references symbols outside the freestanding code: $(echo $bad)"
        return 1
    fi
    return 0
}
# shellcheck disable=SC2046
check_syms build/fs64 nm '' $(fs_objs fs64)
result "no libc symbols in freestanding objects (x86-64)" $?
# shellcheck disable=SC2046
check_syms build/fs32 nm '' $(fs_objs fs32)
result "no libc symbols in freestanding objects (i386)" $?
# on the MCU the linker scripts define the ig_ld_* addresses (ig_crt0.h)
# shellcheck disable=SC2046
check_syms build/arm arm-none-eabi-nm 'ig_ld_[a-z_]+' $(fs_objs arm) $(mcu_objs)
result "no libc symbols in freestanding and MCU-only objects (cortex-m4f)" $?

# 3. MISRA C:2012 (cppcheck addon) over the freestanding and MCU-only sources
# build/misra caches the analysis per file. Engineers share the tree, so one
# run at a time (flock). A cache in which one file's cross-file data holds the
# addon's identifier summary twice (found in this tree; cause not known: an
# overlapping or interrupted run is likely) makes cppcheck report every
# static of that file under rule 5.9, so such a cache is started afresh.
mkdir -p build/misra
exec 9>build/misra.lock
flock 9
for f in build/misra/*.ctu-info; do
    if [ -f "$f" ] && [ "$(grep -c MisraInternalIdentifiers "$f")" -gt 1 ]; then
        echo "  build/misra: $f holds a duplicated summary, cache cleared"
        rm -rf build/misra
        mkdir -p build/misra
        break
    fi
done
# shellcheck disable=SC2086
cppcheck --quiet --error-exitcode=1 --addon=misra --std=c99 --language=c \
    --platform=arm32-wchar_t4 -I. -DIG_REAL_FLOAT=1 --inline-suppr \
    --suppressions-list=tools/misra/suppressions.txt \
    --cppcheck-build-dir=build/misra $fs_srcs $mcu_srcs >build/misra.log 2>&1
rc=$?
flock -u 9
exec 9>&-
[ $rc -eq 0 ] || head -n 40 build/misra.log
result "cppcheck MISRA C:2012, freestanding + $(echo $mcu_srcs | wc -w) MCU-only sources (deviations: tools/misra/suppressions.txt, docs/misra.md)" $rc

# 4. clang-tidy (a finding in any printed line fails the gate)
tidy() { # LOG FLAGS SOURCES...
    local log="$1" flags="$2"
    shift 2
    # shellcheck disable=SC2086
    clang-tidy --quiet "$@" -- -std=c99 -I. -DIG_REAL_FLOAT=1 $flags >"$log" 2>&1
    local rc=$?
    if grep -qE '(warning|error):' "$log"; then
        rc=1
        grep -E '(warning|error):' "$log" | head -n 40
    fi
    return $rc
}
# shellcheck disable=SC2086
tidy build/clang-tidy.log "-ffreestanding" $fs_srcs
result "clang-tidy (.clang-tidy), freestanding library" $?
if [ -n "${mcu_srcs// /}" ]; then
    # shellcheck disable=SC2086
    tidy build/clang-tidy-mcu.log "$MCU_TIDY_FLAGS" $mcu_srcs
    result "clang-tidy (.clang-tidy), MCU-only sources as Cortex-M4F C" $?
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
