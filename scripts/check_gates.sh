#!/bin/bash
# The static gates of `make check` (also run first by `make test`):
#  1. the freestanding code compiled with -ffreestanding -nostdlib for the
#     host (-m64 and -m32) and for the Cortex-M4F (by make gate-objs);
#  2. no libc symbol (malloc, free, printf, ...) referenced by its objects:
#     every undefined symbol must be defined by another freestanding object,
#     or be a compiler-emitted memcpy/memset/memmove/memcmp or ARM EABI helper;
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

# 1. the gate objects exist (make gate-objs built them with -Werror)
make -s --no-print-directory gate-objs >build/gate-objs.log 2>&1
result "freestanding build (-ffreestanding -nostdlib, x86-64, i386, cortex-m4f)" $?

# 2. symbol check per architecture
check_syms() { # DIR NM
    local dir="$1" nm="$2" objs
    objs=$(find "$dir" -name '*.o' 2>/dev/null | sort)
    [ -n "$objs" ] || return 1
    local defined undefined bad
    defined=$($nm --defined-only $objs 2>/dev/null | awk 'NF==3{print $3}' | sort -u)
    undefined=$($nm -u $objs 2>/dev/null | awk 'NF>=2{print $2}' | sort -u)
    bad=$(comm -23 <(echo "$undefined") <(echo "$defined") |
        grep -vE '^(memcpy|memset|memmove|memcmp|__aeabi_[a-z0-9_]+|__stack_chk_fail|_GLOBAL_OFFSET_TABLE_|__x86\.get_pc_thunk\.[a-z]+)$' || true)
    if [ -n "$bad" ]; then
        echo "  $dir references symbols outside the freestanding code: $(echo $bad)"
        return 1
    fi
    return 0
}
check_syms build/fs64 nm
result "no libc symbols in freestanding objects (x86-64)" $?
check_syms build/fs32 nm
result "no libc symbols in freestanding objects (i386)" $?
check_syms build/arm arm-none-eabi-nm
result "no libc symbols in freestanding objects (cortex-m4f)" $?

# 3. MISRA C:2012 (cppcheck addon) over the freestanding and MCU-only sources
mkdir -p build/misra
cppcheck --quiet --error-exitcode=1 --addon=misra --std=c99 --language=c \
    --platform=arm32-wchar_t4 -I. -DIG_REAL_FLOAT=1 --inline-suppr \
    --suppressions-list=tools/misra/suppressions.txt \
    --cppcheck-build-dir=build/misra $fs_srcs $mcu_srcs >build/misra.log 2>&1
rc=$?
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
