#!/bin/bash
# The static gates of `make check` (also run first by `make test`):
#  1. the freestanding code compiled with -ffreestanding -nostdlib for the
#     host (-m64 and -m32) and for the Cortex-M4F (by make gate-objs);
#  2. no libc symbol (malloc, free, printf, ...) referenced by its objects:
#     every undefined symbol must be defined by another freestanding object,
#     or be a compiler-emitted memcpy/memset/memmove/memcmp or ARM EABI helper;
#  3. cppcheck with the MISRA C:2012 addon (deviations: tools/misra/);
#  4. clang-tidy with the checked-in .clang-tidy.
# Ends with "N passed, N failed".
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
fs_srcs="$FS_SRCS $FS_REAL_SRCS"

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

# 3. MISRA C:2012 (cppcheck addon) over the freestanding sources
mkdir -p build/misra
cppcheck --quiet --error-exitcode=1 --addon=misra --std=c99 --language=c \
    --platform=arm32-wchar_t4 -I. -DIG_REAL_FLOAT=1 --inline-suppr \
    --suppressions-list=tools/misra/suppressions.txt \
    --cppcheck-build-dir=build/misra $fs_srcs >build/misra.log 2>&1
rc=$?
[ $rc -eq 0 ] || head -n 40 build/misra.log
result "cppcheck MISRA C:2012 (deviations in tools/misra/suppressions.txt)" $rc

# 4. clang-tidy
clang-tidy --quiet $fs_srcs -- -std=c99 -I. -DIG_REAL_FLOAT=1 -ffreestanding >build/clang-tidy.log 2>&1
rc=$?
if grep -qE '(warning|error):' build/clang-tidy.log; then
    rc=1
    grep -E '(warning|error):' build/clang-tidy.log | head -n 40
fi
result "clang-tidy (.clang-tidy)" $rc

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
