/* ig_urdf_write: the C writer for imported descriptions (see the header). */
#include "models/urdf/ig_urdf_write.h"

#include "models/rbd/ig_surface.h"

#include <errno.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A growing text buffer; `failed` sticks after the first allocation error. */
typedef struct {
    char *buf;
    size_t len;
    size_t cap;
    bool failed;
} text_buf;

static void tb_vprintf(text_buf *t, const char *fmt, va_list ap)
{
    if (t->failed) {
        return;
    }
    va_list ap2;
    va_copy(ap2, ap);
    const int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    if (n < 0) {
        t->failed = true;
        return;
    }
    const size_t need = t->len + (size_t)n + 1u;
    if (need > t->cap) {
        size_t cap = (t->cap == 0u) ? 4096u : t->cap;
        while (cap < need) {
            cap *= 2u;
        }
        char *nb = realloc(t->buf, cap);
        if (nb == NULL) {
            t->failed = true;
            return;
        }
        t->buf = nb;
        t->cap = cap;
    }
    (void)vsnprintf(t->buf + t->len, t->cap - t->len, fmt, ap);
    t->len += (size_t)n;
}

static void tb_printf(text_buf *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tb_vprintf(t, fmt, ap);
    va_end(ap);
}

/* A double literal that reads back to the same value. */
static void tb_num(text_buf *t, double v)
{
    char s[40];
    /* the shortest of 15..17 significant digits that reads back exactly */
    for (int digits = 15; digits <= 17; digits++) {
        (void)snprintf(s, sizeof s, "%.*g", digits, v);
        if (strtod(s, NULL) == v) {
            break;
        }
    }
    bool has_mark = false;
    for (const char *q = s; *q != '\0'; q++) {
        if ((*q == '.') || (*q == 'e') || (*q == 'E')) {
            has_mark = true;
        }
    }
    tb_printf(t, "%s%s", s, has_mark ? "" : ".0");
}

static void tb_vec(text_buf *t, const double *v, size_t n)
{
    tb_printf(t, "{");
    for (size_t k = 0u; k < n; k++) {
        if (k > 0u) {
            tb_printf(t, ", ");
        }
        tb_num(t, v[k]);
    }
    tb_printf(t, "}");
}

/* A C string literal of s. */
static void tb_cstr(text_buf *t, const char *s)
{
    tb_printf(t, "\"");
    for (const unsigned char *q = (const unsigned char *)s; *q != 0u; q++) {
        const unsigned char ch = *q;
        if ((ch == '"') || (ch == '\\') || (ch == '?')) {
            tb_printf(t, "\\%c", (char)ch);
        } else if ((ch < 0x20u) || (ch > 0x7Eu)) {
            tb_printf(t, "\\%03o", (unsigned)ch);
        } else {
            tb_printf(t, "%c", (char)ch);
        }
    }
    tb_printf(t, "\"");
}

/* s for a comment: only harmless characters survive. */
static void tb_comment_text(text_buf *t, const char *s)
{
    for (const char *q = s; *q != '\0'; q++) {
        const char ch = *q;
        const bool ok = ((ch >= 'a') && (ch <= 'z')) || ((ch >= 'A') && (ch <= 'Z')) || ((ch >= '0') && (ch <= '9')) ||
                        (strchr(" _.,:;()+=/-", ch) != NULL);
        tb_printf(t, "%c", ok ? ch : '_');
    }
}

static void tb_inertial(text_buf *t, const ig_inertial *in)
{
    tb_printf(t, "{");
    tb_num(t, in->mass_kg);
    tb_printf(t, ", ");
    tb_vec(t, in->com_m, 3u);
    tb_printf(t, ", ");
    tb_vec(t, in->inertia_kgm2, 6u);
    tb_printf(t, "}");
}

/* The arm's surface for the monitor (models/rbd/ig_surface.h): the capsules
 * the importer derived (ig_urdf.h: from <collision>, the skeleton default
 * where a link has none or a mesh), joint accelerations
 * IG_SURFACE_DEFAULT_ACCEL_RAD_S2 (URDF carries no acceleration limits). */
static void write_surface(text_buf *t, const ig_urdf_robot *r)
{
    const ig_robot_desc *d = &r->desc;
    static const double k_zero3[3] = {0.0, 0.0, 0.0};
    uint8_t n_default = 0u;
    for (uint8_t k = 0u; k < r->n_capsules; k++) {
        n_default = (uint8_t)(n_default + ((r->capsule_lines[k] == 0u) ? 1u : 0u));
    }
    tb_printf(t, "\n/* The surface the monitor bounds (models/rbd/ig_surface.h), %u capsule(s):\n"
                 " * %u from the URDF's <collision> shapes, each a capsule containing its shape\n"
                 " * (cylinder: its axis and radius; sphere: zero length; box: its longest side,\n"
                 " * half the diagonal of the other two; radii rounded up), and %u skeleton\n"
                 " * default(s) for links with no <collision> or a <mesh> (not read: it needs the\n"
                 " * mesh file): joint origin to the next joint origin (the last link: to the\n"
                 " * flange), radius %g m [U: a project default]. Joint accelerations %g rad/s^2\n"
                 " * [U]: URDF has none; replace them by the drives' limits. Give it to the\n"
                 " * monitor as ig_monitor_config.surface = &ig_surface_desc_%s. */\n",
              (unsigned)r->n_capsules, (unsigned)(r->n_capsules - n_default), (unsigned)n_default,
              IG_SURFACE_DEFAULT_RADIUS_M, IG_SURFACE_DEFAULT_ACCEL_RAD_S2, r->name);
    tb_printf(t, "extern const ig_surface_desc ig_surface_desc_%s;\n\n", r->name);
    tb_printf(t, "const ig_surface_desc ig_surface_desc_%s = {\n    ", r->name);
    tb_cstr(t, d->name);
    if (n_default == r->n_capsules) {
        tb_printf(t, ",\n    \"default along the skeleton (ig-sim urdf2c): radius and accelerations assumed\",\n");
    } else {
        tb_printf(t, ",\n    \"URDF <collision> shapes as containing capsules (ig-sim urdf2c), skeleton default "
                     "elsewhere; accelerations assumed\",\n");
    }
    tb_printf(t, "    %uu,\n    {\n", (unsigned)r->n_capsules);
    for (uint8_t k = 0u; k < IG_MAX_CAPSULES; k++) {
        if (k < r->n_capsules) {
            const ig_capsule_desc *cd = &r->capsules[k];
            tb_printf(t, "        {");
            tb_cstr(t, r->capsule_names[k]);
            tb_printf(t, ", %uu, ", (unsigned)cd->link);
            tb_vec(t, cd->a_m, 3u);
            tb_printf(t, ", ");
            tb_vec(t, cd->b_m, 3u);
            tb_printf(t, ", ");
            tb_num(t, cd->radius_m);
            tb_printf(t, "}, /* link '");
            tb_comment_text(t, r->capsule_links[k]);
            if (r->capsule_lines[k] != 0u) {
                tb_printf(t, "': <%s>, <collision> at line %u */\n", r->capsule_shapes[k], (unsigned)r->capsule_lines[k]);
            } else {
                tb_printf(t, "': skeleton default */\n");
            }
        } else {
            tb_printf(t, "        {NULL, 0u, ");
            tb_vec(t, k_zero3, 3u);
            tb_printf(t, ", ");
            tb_vec(t, k_zero3, 3u);
            tb_printf(t, ", 0.0}, /* unused */\n");
        }
    }
    tb_printf(t, "    },\n    {");
    for (uint8_t k = 0u; k < IG_MAX_JOINTS; k++) {
        tb_printf(t, "%s", (k > 0u) ? ", " : "");
        tb_num(t, (k < d->n_joints) ? IG_SURFACE_DEFAULT_ACCEL_RAD_S2 : 0.0);
    }
    tb_printf(t, "},\n};\n");
}

ig_status ig_urdf_write_c_text(const ig_urdf_robot *r, char **text, size_t *len)
{
    if ((r == NULL) || (text == NULL) || (len == NULL)) {
        return IG_E_ARG;
    }
    *text = NULL;
    *len = 0u;
    const ig_robot_desc *d = &r->desc;
    text_buf t = {NULL, 0u, 0u, false};

    tb_printf(&t, "/* Robot description \"");
    tb_comment_text(&t, r->name);
    tb_printf(&t, "\", generated by `ig-sim urdf2c` (impactguard) from the URDF file\n *   ");
    tb_comment_text(&t, r->file);
    tb_printf(&t, "\n * (robot '");
    tb_comment_text(&t, r->robot_name);
    tb_printf(&t, "'), the serial chain from link '");
    tb_comment_text(&t, r->root_link);
    tb_printf(&t, "' to the tip link '");
    tb_comment_text(&t, r->tip_link);
    tb_printf(&t, "'.\n *\n");
    tb_printf(&t,
              " * Source of every number: that URDF file (joint origins, axes and limits,\n"
              " * link inertials); each joint notes the line of its <joint> element. What\n"
              " * the importer derived (rules in models/urdf/ig_urdf.h):\n");
    tb_printf(&t, " *   - %u fixed joint(s) on the chain composed into the next joint's origin or\n"
                  " *     the flange (flange frame = the tip link's frame);\n",
              (unsigned)r->n_fixed_on_path);
    tb_printf(&t, " *   - %u link(s) attached by fixed joints merged into their moving link's\n"
                  " *     inertial (rotated into its frame, parallel-axis theorem);\n",
              (unsigned)r->n_merged_links);
    if (r->n_continuous > 0u) {
        tb_printf(&t, " *   - %u continuous joint(s) given the range +-%g rad [U: a project\n"
                      " *     choice; beyond it the monitor stops];\n",
                  (unsigned)r->n_continuous, IG_URDF_CONTINUOUS_LIMIT_RAD);
    }
    tb_printf(&t, " *   - rotor inertia 0 for every joint: URDF does not carry it. [U] Not\n"
                  " *     conservative for geared arms: enter J_rotor * N^2 when known;\n");
    if (r->default_points) {
        tb_printf(&t, " *   - monitored points by the default rule (flange at the tip; wrist at the\n"
                      " *     child link of joint n-2; elbow at that of joint (n-1)/2), radius %g m\n"
                      " *     [U: a project default, no source].\n",
                  IG_URDF_DEFAULT_RADIUS_M);
    } else {
        tb_printf(&t, " *   - monitored points as given with --point (offsets re-expressed in the\n"
                      " *     frame of the moving link that carries them).\n");
    }
    tb_printf(&t, " * Generated file: regenerate rather than edit, or note every edit here. */\n");
    tb_printf(&t, "#include \"models/rbd/ig_robot.h\"\n#include \"models/rbd/ig_surface.h\"\n\n");
    tb_printf(&t, "extern const ig_robot_desc ig_robot_desc_%s;\n\n", r->name);
    tb_printf(&t, "const ig_robot_desc ig_robot_desc_%s = {\n    ", r->name);
    tb_cstr(&t, d->name);
    tb_printf(&t, ",\n    ");
    tb_cstr(&t, d->source);
    tb_printf(&t, ",\n    %uu,\n    {\n", (unsigned)d->n_joints);
    for (uint8_t k = 0u; k < d->n_joints; k++) {
        const ig_joint_desc *j = &d->joints[k];
        tb_printf(&t, "        /* joint %u: URDF joint '", (unsigned)k);
        tb_comment_text(&t, j->name);
        tb_printf(&t, "' (line %u), child link '", (unsigned)r->joint_lines[k]);
        tb_comment_text(&t, r->child_links[k]);
        tb_printf(&t, "' */\n        {");
        tb_cstr(&t, j->name);
        tb_printf(&t, ", %s, ", (j->type == IG_JOINT_PRISMATIC) ? "IG_JOINT_PRISMATIC" : "IG_JOINT_REVOLUTE");
        tb_vec(&t, j->origin_xyz_m, 3u);
        tb_printf(&t, ", ");
        tb_vec(&t, j->origin_rpy_rad, 3u);
        tb_printf(&t, ", ");
        tb_vec(&t, j->axis, 3u);
        tb_printf(&t, ",\n         ");
        tb_num(&t, j->pos_min);
        tb_printf(&t, ", ");
        tb_num(&t, j->pos_max);
        tb_printf(&t, ", ");
        tb_num(&t, j->vel_max);
        tb_printf(&t, ", ");
        tb_num(&t, j->rotor_inertia_kgm2);
        tb_printf(&t, ",\n         ");
        tb_inertial(&t, &j->link);
        tb_printf(&t, "},\n");
    }
    /* unused entries spelled out: no partially initialised array (MISRA C:2012 9.3) */
    static const ig_inertial k_zero_inertial = {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
    static const double k_zero3[3] = {0.0, 0.0, 0.0};
    for (uint8_t k = d->n_joints; k < IG_MAX_JOINTS; k++) {
        tb_printf(&t, "        {NULL, IG_JOINT_REVOLUTE, ");
        tb_vec(&t, k_zero3, 3u);
        tb_printf(&t, ", ");
        tb_vec(&t, k_zero3, 3u);
        tb_printf(&t, ", ");
        tb_vec(&t, k_zero3, 3u);
        tb_printf(&t, ", 0.0, 0.0, 0.0, 0.0, ");
        tb_inertial(&t, &k_zero_inertial);
        tb_printf(&t, "}, /* unused (n_joints = %u) */\n", (unsigned)d->n_joints);
    }
    tb_printf(&t, "    },\n    ");
    tb_vec(&t, d->flange_xyz_m, 3u);
    tb_printf(&t, ", /* flange: the frame of link '");
    tb_comment_text(&t, r->tip_link);
    tb_printf(&t, "' */\n    ");
    tb_vec(&t, d->flange_rpy_rad, 3u);
    tb_printf(&t, ",\n    %uu,\n    {\n", (unsigned)d->n_points);
    for (uint8_t k = 0u; k < d->n_points; k++) {
        const ig_point_desc *p = &d->points[k];
        tb_printf(&t, "        {");
        tb_cstr(&t, p->name);
        if (p->link == IG_LINK_FLANGE) {
            tb_printf(&t, ", IG_LINK_FLANGE, ");
        } else {
            tb_printf(&t, ", %uu, ", (unsigned)p->link);
        }
        tb_vec(&t, p->offset_m, 3u);
        tb_printf(&t, ", ");
        tb_num(&t, p->radius_m);
        tb_printf(&t, "}, /* on URDF link '");
        tb_comment_text(&t, r->point_links[k]);
        tb_printf(&t, "' */\n");
    }
    for (uint8_t k = d->n_points; k < IG_MAX_POINTS; k++) {
        tb_printf(&t, "        {NULL, 0u, ");
        tb_vec(&t, k_zero3, 3u);
        tb_printf(&t, ", 0.0}, /* unused (n_points = %u) */\n", (unsigned)d->n_points);
    }
    tb_printf(&t, "    },\n    %s,\n    ", d->has_tool ? "true" : "false");
    tb_inertial(&t, &d->tool);
    tb_printf(&t, ",\n};\n");
    write_surface(&t, r);
    if (t.failed) {
        free(t.buf);
        return IG_E_IO;
    }
    *text = t.buf;
    *len = t.len;
    return IG_OK;
}

static void set_msg(char *msg, size_t cap, const char *fmt, ...)
{
    if ((msg == NULL) || (cap == 0u)) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(msg, cap, fmt, ap);
    va_end(ap);
}

ig_status ig_urdf_write_c_file(const ig_urdf_robot *r, const char *path, char *msg, size_t msg_cap)
{
    set_msg(msg, msg_cap, "%s", "");
    if ((r == NULL) || (path == NULL) || (path[0] == '\0')) {
        set_msg(msg, msg_cap, "no output path");
        return IG_E_ARG;
    }
    char *text = NULL;
    size_t len = 0u;
    if (ig_urdf_write_c_text(r, &text, &len) != IG_OK) {
        set_msg(msg, msg_cap, "%s: out of memory", path);
        return IG_E_IO;
    }
    const size_t plen = strlen(path);
    char *tmp = malloc(plen + 16u);
    if (tmp == NULL) {
        free(text);
        set_msg(msg, msg_cap, "%s: out of memory", path);
        return IG_E_IO;
    }
    (void)snprintf(tmp, plen + 16u, "%s.tmpXXXXXX", path);
    const int fd = mkstemp(tmp);
    if (fd < 0) {
        set_msg(msg, msg_cap, "%s: cannot create a temporary file next to it (%s)", path, strerror(errno));
        free(tmp);
        free(text);
        return IG_E_IO;
    }
    /* mkstemp makes the file 0600; a source file is world-readable */
    (void)fchmod(fd, (mode_t)0644);
    FILE *f = fdopen(fd, "wb");
    bool ok = (f != NULL);
    if (!ok) {
        (void)close(fd);
    } else {
        ok = (fwrite(text, 1u, len, f) == len);
        ok = (fflush(f) == 0) && ok;
        ok = (fsync(fileno(f)) == 0) && ok;
        ok = (fclose(f) == 0) && ok;
    }
    if (ok && (rename(tmp, path) != 0)) {
        ok = false;
    }
    if (!ok) {
        set_msg(msg, msg_cap, "%s: write failed (%s); nothing was written", path, strerror(errno));
        (void)unlink(tmp);
    }
    free(tmp);
    free(text);
    return ok ? IG_OK : IG_E_IO;
}
