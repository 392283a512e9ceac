# models/core: status codes, the float/double template, freestanding math and assertions.
FS_REAL_SRCS += models/core/ig_math.c
FS_SRCS      += models/core/ig_assert.c models/core/ig_body.c
