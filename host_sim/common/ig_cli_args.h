/* ig_cli_args: one strict parser of numbers and options for every host
 * program (impactguard's options and configuration file, ig-sim, ig-plant,
 * ig-demo, ig-audit). Host code.
 *
 * Why strict: strtod/strtoul accept more than the documents promise
 * ("0x10" is 16 kg, "0x1p4" a hex float, "inf", " 5", "1e3kg" cut short,
 * "010" octal with base 0), and option loops that let the last of two
 * values win hide a typo in a long command line. Every program therefore
 * reads numbers with these functions and refuses a repeated option. */
#ifndef IG_CLI_ARGS_H
#define IG_CLI_ARGS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* true if s is a decimal number: [+-]? digits [. digits] [e [+-] digits],
 * with at least one digit before or after the point ("5", "-0.25", ".5",
 * "1e-3"); no hex, no inf/nan, no spaces, nothing after it. */
bool ig_args_decimal_syntax(const char *s);

/* Reads a decimal number (ig_args_decimal_syntax) that is finite and in
 * [lo, hi] into *out. false (and *out untouched) otherwise or for NULL. */
bool ig_args_decimal(const char *s, double lo, double hi, double *out);

/* Reads "a,b,c" (no spaces) of at most max decimal numbers
 * (ig_args_decimal_syntax, finite) into out. Returns the count, -1 for a
 * malformed list or number (also hex), -2 for "nan"/"inf" (finite numbers
 * only), max + 1 for too many. */
int ig_args_decimal_list(const char *s, double *out, int max);

/* Reads a whole number written in decimal digits only (no sign, no
 * spaces, no hex) in [lo, hi]. false (*out untouched) otherwise. */
bool ig_args_uint(const char *s, uint64_t lo, uint64_t hi, uint64_t *out);

/* Like ig_args_uint for 32-bit results. */
bool ig_args_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out);

/* Reads a whole number in decimal (optionally with a leading '-') or in
 * 0x hexadecimal (no sign) in [lo, hi]; a leading zero is read as decimal
 * ("010" = 10, never octal). false (*out untouched) otherwise. For the
 * configuration file, whose integers may be hex (docs/configuration.md). */
bool ig_args_integer(const char *s, int64_t lo, int64_t hi, int64_t *out);

/* Reads hex digits with an optional 0x prefix (a CAN id: "080", "0x80")
 * in [0, hi]. false (*out untouched) otherwise. */
bool ig_args_hex(const char *s, uint32_t hi, uint32_t *out);

/* Refuses a repeated option: every argument argv[first..argc-1] that
 * starts with "--" may appear once, except those in `repeatable` (a
 * NULL-terminated list, may be NULL). On a repeat writes
 * "PROG: OPTION given twice (each option once: ...)" into err and returns
 * false. The value of an option is never mistaken for an option unless it
 * itself starts with "--". */
bool ig_args_check_repeats(int argc, char *const *argv, int first, const char *prog,
                           const char *const *repeatable, char *err, size_t err_len);

#endif
