# models/iso15066: ISO/TS 15066 Annex A two-body limits (freestanding).
FS_REAL_SRCS += models/iso15066/ig_iso15066.c
FS_SRCS      += models/iso15066/ig_iso15066_region.c
