/* ig_config_checks: the whole-file checks of the configuration file
 * (host code, used by ig_config_file.c): settings that weaken a default
 * and their overrides, and the CAN id / node id uniqueness
 * (ig_config_check_ids, declared in ig_config_file.h). */
#ifndef IG_CONFIG_CHECKS_H
#define IG_CONFIG_CHECKS_H

#include "firmware/targets/linux/ig_config_file.h"

#define IG_CONFIG_OVERRIDE_PREFIX "override."

/* One `override.KEY = REASON` line. */
typedef struct {
    char key[48]; /* KEY, without the prefix */
    char reason[160];
    uint32_t line;
} ig_config_override;

/* Compares the parsed settings `now` with `before` (the defaults the file
 * was applied to) and the published tolerances: every key set in the file
 * that weakens a default needs an override, every override must name such
 * a key. On IG_OK now->weakened lists them; else IG_E_CONFIG with
 * "FILE:LINE: KEY: ..." in err. */
ig_status ig_config_check_weakened(ig_target_settings *now, const ig_target_settings *before,
                                   const ig_config_override *ov, size_t n_ov, char *err, size_t err_len);

#endif
