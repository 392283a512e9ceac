/* ig_status: the one error-return type of the project.
 * Functions that can fail return ig_status; IG_OK is 0, every error is
 * non-zero and names what was wrong. Outputs are written only on IG_OK
 * unless the function's contract says otherwise. Freestanding. */
#ifndef IG_STATUS_H
#define IG_STATUS_H

typedef enum {
    IG_OK = 0,
    IG_E_ARG = 1,        /* null pointer, index out of range, bad enum */
    IG_E_RANGE = 2,      /* value outside its documented range */
    IG_E_NONFINITE = 3,  /* NaN or infinity in an input */
    IG_E_NOT_PD = 4,     /* matrix not positive definite */
    IG_E_CONFIG = 5,     /* inconsistent configuration or description */
    IG_E_FORMAT = 6,     /* malformed external input (frame, file) */
    IG_E_CRC = 7,        /* end-to-end protection failed */
    IG_E_SEQUENCE = 8,   /* alive counter repeated or jumped */
    IG_E_IO = 9,         /* host I/O error */
    IG_E_TIMEOUT = 10,   /* data older than allowed */
    IG_E_FULL = 11,      /* fixed-size buffer or queue full */
    IG_E_EMPTY = 12,     /* nothing to read */
    IG_E_UNSUPPORTED = 13 /* valid but not handled by this build */
} ig_status;

#endif
