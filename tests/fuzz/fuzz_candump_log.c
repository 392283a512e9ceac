/* fuzz: the candump log reader (host_sim/audit/ig_audit_candump.h): any
 * input is either parsed into a valid frame or refused with a message;
 * never a crash, never a frame longer than its kind allows. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/audit/ig_audit_candump.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ig_audit_candump_record rec;
    char err[200];
    /* one line as given */
    ig_status st = ig_audit_candump_parse_line((const char *)data, size, &rec, err, sizeof err);
    if (st == IG_OK) {
        const int fd = (rec.frame.flags & IG_CAN_FLAG_FD) != 0u;
        if ((rec.frame.len > 64u) || (!fd && (rec.frame.len > 8u))) {
            __builtin_trap();
        }
    } else if ((st == IG_E_FORMAT) && (memchr(err, '\0', sizeof err) == NULL)) {
        __builtin_trap();
    }
    /* the whole input as a file */
    FILE *fp = fmemopen((void *)(uintptr_t)data, size, "r");
    if ((fp != NULL) && (size > 0u)) {
        ig_audit_candump_reader r;
        ig_audit_candump_reader_init(&r, fp, "fuzz.log");
        for (int i = 0; i < 100000; i++) {
            st = ig_audit_candump_next(&r, &rec, err, sizeof err);
            if (st != IG_OK) {
                break;
            }
        }
    }
    if (fp != NULL) {
        (void)fclose(fp);
    }
    return 0;
}
