/* ig_urdf_write: writes an imported description (ig_urdf.h) as C source, a
 * definition `const ig_robot_desc ig_robot_desc_NAME` that compiles under
 * the project's warning flags (-std=c99 -Wall -Wextra -Wpedantic
 * -Wconversion ... -Werror) and in freestanding builds (it includes only
 * models/rbd/ig_robot.h and models/rbd/ig_surface.h). After the
 * description it writes `const ig_surface_desc ig_surface_desc_NAME`, the
 * arm's surface for the monitor: the capsules derived from the URDF's
 * <collision> shapes (ig_urdf.h), the documented default along the
 * skeleton for links without (or with a <mesh>), joint accelerations
 * IG_SURFACE_DEFAULT_ACCEL_RAD_S2. Each capsule notes its link and the line
 * of its <collision>. Host only.
 *
 * The file opens with a citation comment naming the URDF file, the robot,
 * the chain and what the importer derived (merged links, composed fixed
 * joints, continuous-joint limits, zero rotor inertia, the point rule), and
 * notes the URDF line of every joint. Numbers are printed with 17
 * significant digits, so the compiled description equals the in-memory one
 * bit for bit. Strings are escaped (quotes, backslashes, '?' against
 * trigraphs, non-printable bytes as octal); comments carry names with every
 * character outside [A-Za-z0-9 _.,:;()+=/-] replaced by '_'. Unused joint and
 * point entries are written out as zeros (name NULL), so no array is
 * partially initialised (MISRA C:2012 rule 9.3) and the file passes the
 * project's cppcheck MISRA gate without a deviation. */
#ifndef IG_URDF_WRITE_H
#define IG_URDF_WRITE_H

#include "models/core/ig_status.h"
#include "models/urdf/ig_urdf.h"

#include <stddef.h>

/* Renders r as C into a heap buffer (*text, NUL-terminated, *len bytes
 * without the NUL; release with free()). Returns IG_OK, IG_E_ARG (NULL) or
 * IG_E_IO (out of memory); on error *text is NULL. */
ig_status ig_urdf_write_c_text(const ig_urdf_robot *r, char **text, size_t *len);

/* Writes the C text to path without ever leaving a partial file: the text
 * is rendered in memory, written to a temporary file in the same directory
 * (mkstemp), flushed and closed, then renamed over path. On any failure the
 * temporary file is removed, an existing file at path is left unchanged,
 * and msg (one line) says why. Returns IG_OK, IG_E_ARG or IG_E_IO. */
ig_status ig_urdf_write_c_file(const ig_urdf_robot *r, const char *path, char *msg, size_t msg_cap);

#endif
