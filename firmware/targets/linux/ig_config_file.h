/* ig_config_file: the Linux target's configuration file (host code).
 *
 * A small "key = value" text format, documented in docs/configuration.md:
 * one setting per line, '#' starts a comment, blank lines are ignored,
 * keys are case-sensitive, every key at most once. Values: decimal or
 * 0x-hex integers, decimal floats (finite), yes/no (also true/false, 1/0),
 * names from a fixed list, or a path. The file is applied on top of
 * ig_app_config_default() for the robot, profile and rate of the command
 * line; what it does not set keeps its default.
 *
 * Every error is one line "FILE:LINE: KEY: what is wrong (accepted range)"
 * and nothing is applied (the settings are written only on IG_OK).
 * Cross-field checks (the monitor's ig_monitor_config_check, the CiA 402
 * configuration, the bus load) happen later in ig_app_init;
 * ig_config_describe_error names the key and the line that set it. */
#ifndef IG_CONFIG_FILE_H
#define IG_CONFIG_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/app/ig_app.h"
#include "hal/linux/ig_hal_linux.h"

#define IG_CONFIG_MAX_BYTES 65536u
#define IG_CONFIG_MAX_LINE 512u
#define IG_CONFIG_PATH_MAX 256u
#define IG_CONFIG_MAX_KEYS 256u /* distinct keys remembered for line lookup */
#define IG_CONFIG_MAX_WEAKENED 16u

/* A setting that weakens a default (docs/configuration.md, "Overrides"):
 * a force or deflection limit above the published tolerance, the model
 * uncertainty factor below its default, a region or contact case guarded
 * by default switched off. Accepted only with `override.KEY = REASON`. */
typedef struct {
    char key[48];        /* e.g. "force_limit_N.nasal" */
    char value[64];      /* as written */
    char reference[96];  /* what it weakens, e.g. "published tolerance 340 N (models/core/ig_body.h)" */
    char reason[160];    /* the override's text */
    uint32_t line;       /* of the key */
    uint32_t override_line;
} ig_config_weakened;

/* Everything the Linux target is configured with. */
typedef struct {
    ig_app_config app;
    /* Linux-only */
    ig_linux_stop_kind stop_kind;
    char stop_path[IG_CONFIG_PATH_MAX];
    uint32_t stop_can_id;
    char watchdog_path[IG_CONFIG_PATH_MAX]; /* "" = no watchdog */
    int sched_fifo_priority;                /* 0 = normal scheduling, 1..99 SCHED_FIFO */
    bool lock_memory;
    int rcvbuf_bytes;
    /* which key was set on which line (for later error messages) */
    char file_name[IG_CONFIG_PATH_MAX];
    uint16_t n_keys_set;
    char key_set[IG_CONFIG_MAX_KEYS][48];
    uint32_t key_line[IG_CONFIG_MAX_KEYS];
    /* settings weaker than the defaults, each with its override */
    uint16_t n_weakened;
    ig_config_weakened weakened[IG_CONFIG_MAX_WEAKENED];
} ig_target_settings;

/* Defaults of the Linux-only part (no stop output device, no watchdog,
 * normal scheduling, no mlock). s->app is left alone. */
void ig_target_settings_defaults(ig_target_settings *s);

/* Parses text (len bytes, need not be NUL-terminated) as the file fname
 * (used in messages) and applies it to *s. IG_OK, or IG_E_FORMAT (syntax),
 * IG_E_RANGE (value out of range), IG_E_CONFIG (unknown or repeated key)
 * with a one-line message in err; *s unchanged then. */
ig_status ig_config_parse(const char *text, size_t len, const char *fname, ig_target_settings *s, char *err,
                          size_t err_len);
/* ig_config_parse also refuses, with FILE:LINE: KEY:
 * - numbers other than the documented forms (floats decimal only, no hex
 *   floats; integers decimal or 0x hex, never octal);
 * - a setting weaker than the default without `override.KEY = REASON`,
 *   and an override of a key that does not weaken anything (s->weakened
 *   lists the accepted ones);
 * - a CAN id used twice across profiles and directions, or a CiA 402 node
 *   id used twice (ig_config_check_ids with no extra id). */

/* Every CAN id the configuration gives the monitor, once: the native
 * profile's ids (STATUS 0x100 .. HEARTBEAT 0x171, firmware/protocol/
 * ig_native.h), the CiA 402 SYNC, each joint's TPDO and RPDO and its
 * drive's heartbeat 0x700 + node id (CiA 301), and the CAN stop output;
 * CiA 402 node ids distinct. extra_id (< 0: none) is a command-line id
 * named extra_name (impactguard --sync-id), which may only equal the
 * CiA 402 SYNC id. IG_OK, or IG_E_CONFIG with "FILE:LINE: KEY: ..." (the
 * key set in the file, or the option) in err. */
ig_status ig_config_check_ids(const ig_target_settings *s, int32_t extra_id, const char *extra_name, char *err,
                              size_t err_len);

/* Reads the file at path (at most IG_CONFIG_MAX_BYTES) and parses it.
 * IG_E_IO with "PATH: cannot read (reason)" if it cannot be read. */
ig_status ig_config_load_file(const char *path, ig_target_settings *s, char *err, size_t err_len);

/* The configuration key a monitor configuration fault refers to ("" if
 * none), e.g. IG_MONITOR_FAULT_CFG_LATENCY -> "latency_s". */
const char *ig_config_key_for_monitor_fault(ig_monitor_fault f);

/* The line on which key was set, 0 if it kept its default. */
uint32_t ig_config_line_of(const ig_target_settings *s, const char *key);

#endif
