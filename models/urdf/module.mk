# models/urdf: strict URDF reader (host), URDF -> ig_robot_desc loader, C writer.
# Used by `ig-sim urdf2c` (host_sim/ig_sim/cmd_urdf2c.c) and the audit tool.
HOST_SRCS    += models/urdf/ig_urdf_xml.c models/urdf/ig_urdf.c models/urdf/ig_urdf_write.c \
                models/urdf/ig_urdf_collision.c
FUZZ_TARGETS += urdf
