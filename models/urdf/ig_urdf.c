/* ig_urdf: URDF subset -> ig_robot_desc (see the header for the rules).
 * Host code: libc and libm; the tree lives in heap arrays sized by the
 * parsed element count, so every walk below is bounded by that count. */
#include "models/urdf/ig_urdf.h"

#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_rbd_reflect.h"
#include "models/urdf/ig_urdf_collision.h"
#include "models/urdf/ig_urdf_xml.h"

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NONE UINT32_MAX

typedef enum { J_REVOLUTE, J_CONTINUOUS, J_PRISMATIC, J_FIXED } u_joint_type;

typedef struct {
    double r[9]; /* row-major rotation */
    double p[3];
} xform;

typedef struct {
    double m;
    double c[3];
    double i[9]; /* full tensor about the COM */
} body;

typedef struct {
    uint32_t el;
    const char *name;
    bool has_inertial;
    uint32_t inertial_el;
    body inertial;           /* in the link frame */
    uint32_t parent_joint;   /* NONE for a root */
    uint32_t first_child;    /* first child joint */
    uint32_t group;          /* moving joint index whose link it is rigid with; NONE: base */
    xform in_group;          /* this link's frame in the group's link frame */
    uint8_t state;           /* loop check: 0 new, 1 on the walk, 2 done */
    bool on_path;
} u_link;

typedef struct {
    uint32_t el;
    const char *name;
    u_joint_type type;
    uint32_t parent;
    uint32_t child;
    uint32_t parent_el;
    uint32_t child_el;
    uint32_t limit_el;
    double xyz[3];
    double rpy[3];
    double axis[3];
    double lower;
    double upper;
    double velocity;
    uint32_t next_sibling;   /* next child joint of the same parent link */
    bool moving_below;       /* this joint or one below it moves */
    bool on_path;
} u_joint;

typedef struct {
    const char *file;
    ig_urdf_error *err;
    ig_urdf_xml_doc doc;
    u_link *links;
    uint32_t n_links;
    u_joint *joints;
    uint32_t n_joints;
    uint32_t *sorted_links; /* link indices sorted by name */
    uint32_t robot_el;
} ctx;

/* ---- errors ------------------------------------------------------------ */

/* A bounded copy (truncating; cap > 0). A loop, not snprintf: the source
 * may lie in the same struct as dst (restrict). */
static void set_str(char *dst, size_t cap, const char *src)
{
    size_t k = 0u;
    if (src != NULL) {
        while (((k + 1u) < cap) && (src[k] != '\0')) {
            dst[k] = src[k];
            k++;
        }
    }
    dst[k] = '\0';
}

static ig_status verr(ctx *c, ig_status st, uint32_t el, const char *fmt, va_list ap)
{
    ig_urdf_error *e = c->err;
    set_str(e->file, sizeof e->file, c->file);
    if ((el != NONE) && (el < c->doc.n_elements)) {
        e->line = c->doc.elements[el].line;
        set_str(e->element, sizeof e->element, c->doc.elements[el].name);
    } else {
        e->line = 0u;
        set_str(e->element, sizeof e->element, "");
    }
    (void)vsnprintf(e->message, sizeof e->message, fmt, ap);
    return st;
}

static ig_status uerr(ctx *c, ig_status st, uint32_t el, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ig_status r = verr(c, st, el, fmt, ap);
    va_end(ap);
    return r;
}

void ig_urdf_error_format(const ig_urdf_error *e, char *buf, size_t cap)
{
    if ((buf == NULL) || (cap == 0u)) {
        return;
    }
    if (e == NULL) {
        buf[0] = '\0';
        return;
    }
    if (e->element[0] != '\0') {
        (void)snprintf(buf, cap, "%s:%u: <%s>: %s", e->file, (unsigned)e->line, e->element, e->message);
    } else {
        (void)snprintf(buf, cap, "%s:%u: %s", e->file, (unsigned)e->line, e->message);
    }
    /* one line: a newline could only come from a name in the file */
    for (char *q = buf; *q != '\0'; q++) {
        if ((*q == '\n') || (*q == '\r')) {
            *q = ' ';
        }
    }
}

/* ---- numbers ----------------------------------------------------------- */

/* One plain decimal number at *s (after optional whitespace): [+-]digits
 * [.digits][(e|E)[+-]digits]. Returns false when malformed or not finite. */
static bool parse_number(const char **s, double *out)
{
    const char *q = *s;
    while ((*q == ' ') || (*q == '\t') || (*q == '\n') || (*q == '\r')) {
        q++;
    }
    const char *start = q;
    if ((*q == '+') || (*q == '-')) {
        q++;
    }
    size_t digits = 0u;
    while ((*q >= '0') && (*q <= '9')) {
        q++;
        digits++;
    }
    if (*q == '.') {
        q++;
        while ((*q >= '0') && (*q <= '9')) {
            q++;
            digits++;
        }
    }
    if (digits == 0u) {
        return false;
    }
    if ((*q == 'e') || (*q == 'E')) {
        q++;
        if ((*q == '+') || (*q == '-')) {
            q++;
        }
        size_t ed = 0u;
        while ((*q >= '0') && (*q <= '9')) {
            q++;
            ed++;
        }
        if (ed == 0u) {
            return false;
        }
    }
    if ((*q != '\0') && (*q != ' ') && (*q != '\t') && (*q != '\n') && (*q != '\r') && (*q != ',')) {
        return false;
    }
    size_t len = (size_t)(q - start);
    char buf[96];
    if (len >= sizeof buf) {
        return false; /* no real number needs 95 characters */
    }
    memcpy(buf, start, len);
    buf[len] = '\0';
    char *end = NULL;
    double v = strtod(buf, &end);
    if ((end != (buf + len)) || !isfinite(v)) {
        return false;
    }
    *out = v;
    *s = q;
    return true;
}

/* Exactly n whitespace-separated numbers. */
static bool parse_vector(const char *s, double *out, size_t n)
{
    const char *q = s;
    for (size_t k = 0u; k < n; k++) {
        if (!parse_number(&q, &out[k]) || (*q == ',')) {
            return false;
        }
    }
    while ((*q == ' ') || (*q == '\t') || (*q == '\n') || (*q == '\r')) {
        q++;
    }
    return *q == '\0';
}

/* ---- small linear algebra (double, host) -------------------------------- */

/* rpy -> rotation: ig_rbd_rpy_to_rot_d (models/rbd), the kinematics' own
 * conversion, so import and kinematics share one convention. */

static void rpy_from_rot(const double r[9], double rpy[3])
{
    const double cp = sqrt((r[0] * r[0]) + (r[3] * r[3]));
    rpy[1] = atan2(-r[6], cp);
    if (cp < 1.0e-12) {
        /* pitch = +-pi/2: roll and yaw share one axis; put it all in yaw */
        rpy[0] = 0.0;
        rpy[2] = atan2(-r[1], r[4]);
    } else {
        rpy[0] = atan2(r[7], r[8]);
        rpy[2] = atan2(r[3], r[0]);
    }
}

static void mat_mul(const double a[9], const double b[9], double out[9])
{
    double t[9];
    for (size_t i = 0u; i < 3u; i++) {
        for (size_t j = 0u; j < 3u; j++) {
            t[(i * 3u) + j] = (a[i * 3u] * b[j]) + (a[(i * 3u) + 1u] * b[3u + j]) + (a[(i * 3u) + 2u] * b[6u + j]);
        }
    }
    memcpy(out, t, sizeof t);
}

static void mat_vec(const double a[9], const double v[3], double out[3])
{
    double t[3];
    for (size_t i = 0u; i < 3u; i++) {
        t[i] = (a[i * 3u] * v[0]) + (a[(i * 3u) + 1u] * v[1]) + (a[(i * 3u) + 2u] * v[2]);
    }
    memcpy(out, t, sizeof t);
}

static xform xform_identity(void)
{
    xform x = {{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}};
    return x;
}

static xform xform_from(const double xyz[3], const double rpy[3])
{
    xform x;
    ig_rbd_rpy_to_rot_d(rpy, x.r);
    memcpy(x.p, xyz, sizeof x.p);
    return x;
}

/* a * b: first a, then b in a's frame */
static xform xform_mul(const xform *a, const xform *b)
{
    xform x;
    mat_mul(a->r, b->r, x.r);
    mat_vec(a->r, b->p, x.p);
    for (size_t k = 0u; k < 3u; k++) {
        x.p[k] += a->p[k];
    }
    return x;
}

/* R I R^T */
static void rotate_tensor(const double r[9], const double in[9], double out[9])
{
    double t[9];
    double rt[9];
    for (size_t i = 0u; i < 3u; i++) {
        for (size_t j = 0u; j < 3u; j++) {
            rt[(i * 3u) + j] = r[(j * 3u) + i];
        }
    }
    mat_mul(r, in, t);
    mat_mul(t, rt, out);
}

/* A body given in a frame at x, re-expressed in the outer frame. */
static body body_transform(const body *b, const xform *x)
{
    body o;
    o.m = b->m;
    mat_vec(x->r, b->c, o.c);
    for (size_t k = 0u; k < 3u; k++) {
        o.c[k] += x->p[k];
    }
    rotate_tensor(x->r, b->i, o.i);
    return o;
}

/* m (|d|^2 E - d d^T): the parallel-axis term for a COM offset d. */
static void add_parallel_axis(double i[9], double m, const double d[3])
{
    const double d2 = (d[0] * d[0]) + (d[1] * d[1]) + (d[2] * d[2]);
    for (size_t r = 0u; r < 3u; r++) {
        for (size_t s = 0u; s < 3u; s++) {
            i[(r * 3u) + s] += m * (((r == s) ? d2 : 0.0) - (d[r] * d[s]));
        }
    }
}

/* Two rigidly joined bodies in one frame -> one (parallel-axis theorem). */
static body body_combine(const body *a, const body *b)
{
    body o;
    o.m = a->m + b->m;
    if (b->m == 0.0) {
        o = *a;
        for (size_t k = 0u; k < 9u; k++) {
            o.i[k] += b->i[k];
        }
        return o;
    }
    if (a->m == 0.0) {
        o = *b;
        for (size_t k = 0u; k < 9u; k++) {
            o.i[k] += a->i[k];
        }
        return o;
    }
    for (size_t k = 0u; k < 3u; k++) {
        o.c[k] = ((a->m * a->c[k]) + (b->m * b->c[k])) / o.m;
    }
    double da[3];
    double db[3];
    for (size_t k = 0u; k < 3u; k++) {
        da[k] = a->c[k] - o.c[k];
        db[k] = b->c[k] - o.c[k];
    }
    for (size_t k = 0u; k < 9u; k++) {
        o.i[k] = a->i[k] + b->i[k];
    }
    add_parallel_axis(o.i, a->m, da);
    add_parallel_axis(o.i, b->m, db);
    return o;
}

/* Eigenvalues of a symmetric 3x3 matrix (closed form, Smith 1961), ascending. */
static void sym3_eigenvalues(const double a[9], double ev[3])
{
    const double p1 = (a[1] * a[1]) + (a[2] * a[2]) + (a[5] * a[5]);
    const double q = (a[0] + a[4] + a[8]) / 3.0;
    if (p1 == 0.0) {
        ev[0] = a[0];
        ev[1] = a[4];
        ev[2] = a[8];
    } else {
        const double p2 = ((a[0] - q) * (a[0] - q)) + ((a[4] - q) * (a[4] - q)) + ((a[8] - q) * (a[8] - q)) + (2.0 * p1);
        const double p = sqrt(p2 / 6.0);
        double b[9];
        for (size_t k = 0u; k < 9u; k++) {
            b[k] = (a[k] - (((k % 4u) == 0u) ? q : 0.0)) / p;
        }
        const double det = (b[0] * ((b[4] * b[8]) - (b[5] * b[7]))) - (b[1] * ((b[3] * b[8]) - (b[5] * b[6]))) +
                           (b[2] * ((b[3] * b[7]) - (b[4] * b[6])));
        double r = det / 2.0;
        r = (r < -1.0) ? -1.0 : ((r > 1.0) ? 1.0 : r);
        const double phi = acos(r) / 3.0;
        ev[2] = q + (2.0 * p * cos(phi));
        ev[0] = q + (2.0 * p * cos(phi + ((2.0 * 3.14159265358979323846) / 3.0)));
        ev[1] = (3.0 * q) - ev[0] - ev[2];
    }
    /* sort ascending */
    for (size_t i = 0u; i < 2u; i++) {
        for (size_t j = 0u; j < (2u - i); j++) {
            if (ev[j] > ev[j + 1u]) {
                const double t = ev[j];
                ev[j] = ev[j + 1u];
                ev[j + 1u] = t;
            }
        }
    }
}

/* ---- element helpers ---------------------------------------------------- */

static const ig_urdf_xml_element *elem(const ctx *c, uint32_t e)
{
    return &c->doc.elements[e];
}

static bool name_is(const ctx *c, uint32_t e, const char *name)
{
    return strcmp(elem(c, e)->name, name) == 0;
}

static bool in_list(const char *s, const char *const *list)
{
    for (size_t k = 0u; list[k] != NULL; k++) {
        if (strcmp(s, list[k]) == 0) {
            return true;
        }
    }
    return false;
}

static void join_list(const char *const *list, char *buf, size_t cap)
{
    buf[0] = '\0';
    size_t used = 0u;
    for (size_t k = 0u; list[k] != NULL; k++) {
        int n = snprintf(buf + used, cap - used, "%s%s", (k > 0u) ? ", " : "", list[k]);
        if ((n < 0) || ((size_t)n >= (cap - used))) {
            return;
        }
        used += (size_t)n;
    }
}

/* Every attribute of e must be in `allowed` (NULL-terminated). */
static ig_status check_attrs(ctx *c, uint32_t e, const char *const *allowed)
{
    const ig_urdf_xml_element *el = elem(c, e);
    for (uint32_t k = 0u; k < el->n_attrs; k++) {
        const char *an = c->doc.attrs[el->first_attr + k].name;
        if (!in_list(an, allowed)) {
            char list[160];
            join_list(allowed, list, sizeof list);
            return uerr(c, IG_E_FORMAT, e, "unknown attribute '%s' (accepted: %s)", an,
                        (list[0] != '\0') ? list : "none");
        }
    }
    return IG_OK;
}

static ig_status required_attr(ctx *c, uint32_t e, const char *name, const char **out)
{
    *out = ig_urdf_xml_attr_value(&c->doc, e, name);
    if (*out == NULL) {
        return uerr(c, IG_E_FORMAT, e, "missing attribute '%s'", name);
    }
    return IG_OK;
}

/* Children of e: each must be in `used` or `ignored` (NULL-terminated). */
static ig_status check_children(ctx *c, uint32_t e, const char *const *used, const char *const *ignored)
{
    for (uint32_t ch = elem(c, e)->first_child; ch != NONE; ch = elem(c, ch)->next_sibling) {
        const char *n = elem(c, ch)->name;
        if (!in_list(n, used) && !in_list(n, ignored)) {
            char list[200];
            join_list(used, list, sizeof list);
            return uerr(c, IG_E_FORMAT, ch, "unknown element inside <%s> (accepted: %s)", elem(c, e)->name,
                        (list[0] != '\0') ? list : "none");
        }
    }
    return IG_OK;
}

/* The single child named `name` of e: NONE if absent (an error when
 * required), an error when there are several. */
static ig_status single_child(ctx *c, uint32_t e, const char *name, bool required, uint32_t *out)
{
    *out = NONE;
    for (uint32_t ch = elem(c, e)->first_child; ch != NONE; ch = elem(c, ch)->next_sibling) {
        if (name_is(c, ch, name)) {
            if (*out != NONE) {
                return uerr(c, IG_E_FORMAT, ch, "more than one <%s> in <%s> (first at line %u)", name,
                            elem(c, e)->name, (unsigned)elem(c, *out)->line);
            }
            *out = ch;
        }
    }
    if (required && (*out == NONE)) {
        return uerr(c, IG_E_FORMAT, e, "missing <%s>", name);
    }
    return IG_OK;
}

static ig_status attr_vector(ctx *c, uint32_t e, const char *name, double *out, size_t n, bool required)
{
    const char *v = ig_urdf_xml_attr_value(&c->doc, e, name);
    if (v == NULL) {
        if (required) {
            return uerr(c, IG_E_FORMAT, e, "missing attribute '%s'", name);
        }
        return IG_OK; /* caller's default stays */
    }
    if (!parse_vector(v, out, n)) {
        return uerr(c, IG_E_FORMAT, e, "attribute %s=\"%.40s\": expected %u finite plain decimal number%s", name, v,
                    (unsigned)n, (n > 1u) ? "s separated by spaces" : "");
    }
    return IG_OK;
}

static ig_status parse_origin(ctx *c, uint32_t parent, double xyz[3], double rpy[3])
{
    static const char *const k_attrs[] = {"xyz", "rpy", NULL};
    static const char *const k_none[] = {NULL};
    uint32_t o;
    for (size_t k = 0u; k < 3u; k++) {
        xyz[k] = 0.0;
        rpy[k] = 0.0;
    }
    ig_status st = single_child(c, parent, "origin", false, &o);
    if ((st != IG_OK) || (o == NONE)) {
        return st;
    }
    st = check_attrs(c, o, k_attrs);
    if (st == IG_OK) {
        st = check_children(c, o, k_none, k_none);
    }
    if (st == IG_OK) {
        st = attr_vector(c, o, "xyz", xyz, 3u, false);
    }
    if (st == IG_OK) {
        st = attr_vector(c, o, "rpy", rpy, 3u, false);
    }
    return st;
}

static ig_status check_name_len(ctx *c, uint32_t e, const char *what, const char *name)
{
    if (strlen(name) >= IG_URDF_NAME_CAP) {
        return uerr(c, IG_E_RANGE, e, "%s name longer than %u characters", what, (unsigned)(IG_URDF_NAME_CAP - 1u));
    }
    if (name[0] == '\0') {
        return uerr(c, IG_E_FORMAT, e, "empty %s name", what);
    }
    return IG_OK;
}

/* ---- xacro, the document's root ----------------------------------------- */

static ig_status check_no_xacro(ctx *c)
{
    for (uint32_t e = 0u; e < c->doc.n_elements; e++) {
        const ig_urdf_xml_element *el = elem(c, e);
        if (strncmp(el->name, "xacro:", 6u) == 0) {
            return uerr(c, IG_E_FORMAT, e,
                        "xacro macro element: this is an unexpanded xacro file (run `xacro` on it first)");
        }
        for (uint32_t k = 0u; k < el->n_attrs; k++) {
            const ig_urdf_xml_attr *a = &c->doc.attrs[el->first_attr + k];
            const bool xacro_uri = (strncmp(a->name, "xmlns", 5u) == 0) && (strstr(a->value, "wiki/xacro") != NULL);
            if ((strcmp(a->name, "xmlns:xacro") == 0) || (strncmp(a->name, "xacro:", 6u) == 0) || xacro_uri) {
                return uerr(c, IG_E_FORMAT, e,
                            "xacro namespace attribute '%s': this is an unexpanded xacro file (run `xacro` on it first)",
                            a->name);
            }
            if ((strstr(a->value, "${") != NULL) || (strstr(a->value, "$(") != NULL)) {
                return uerr(c, IG_E_FORMAT, e,
                            "xacro expression in attribute %s=\"%.40s\" (run `xacro` on the file first)", a->name,
                            a->value);
            }
        }
    }
    return IG_OK;
}

/* ---- links and joints --------------------------------------------------- */

static ig_status parse_inertial(ctx *c, uint32_t ie, body *out)
{
    static const char *const k_no_attrs[] = {NULL};
    static const char *const k_children[] = {"origin", "mass", "inertia", NULL};
    static const char *const k_mass_attrs[] = {"value", NULL};
    static const char *const k_inertia_attrs[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz", NULL};
    ig_status st = check_attrs(c, ie, k_no_attrs);
    if (st == IG_OK) {
        st = check_children(c, ie, k_children, k_no_attrs);
    }
    double xyz[3];
    double rpy[3];
    if (st == IG_OK) {
        st = parse_origin(c, ie, xyz, rpy);
    }
    uint32_t me = NONE;
    uint32_t ine = NONE;
    if (st == IG_OK) {
        st = single_child(c, ie, "mass", true, &me);
    }
    if (st == IG_OK) {
        st = single_child(c, ie, "inertia", true, &ine);
    }
    if (st == IG_OK) {
        st = check_attrs(c, me, k_mass_attrs);
    }
    if (st == IG_OK) {
        st = check_children(c, me, k_no_attrs, k_no_attrs);
    }
    double mass = 0.0;
    if (st == IG_OK) {
        st = attr_vector(c, me, "value", &mass, 1u, true);
    }
    if ((st == IG_OK) && !(mass >= 0.0)) {
        st = uerr(c, IG_E_FORMAT, me, "mass %g kg is negative", mass);
    }
    if (st == IG_OK) {
        st = check_attrs(c, ine, k_inertia_attrs);
    }
    if (st == IG_OK) {
        st = check_children(c, ine, k_no_attrs, k_no_attrs);
    }
    double v[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (size_t k = 0u; (st == IG_OK) && (k < 6u); k++) {
        st = attr_vector(c, ine, k_inertia_attrs[k], &v[k], 1u, true);
    }
    if (st != IG_OK) {
        return st;
    }
    /* v: ixx ixy ixz iyy iyz izz (URDF order) */
    body b;
    b.m = mass;
    const double t[9] = {v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]};
    /* A massless link has no inertia: mass 0 with a non-zero tensor is a typo
     * that makes inertia appear from nowhere (checked first: the clearer
     * message). */
    if ((mass == 0.0) && ((v[0] != 0.0) || (v[1] != 0.0) || (v[2] != 0.0) || (v[3] != 0.0) || (v[4] != 0.0) ||
                          (v[5] != 0.0))) {
        return uerr(c, IG_E_FORMAT, ine,
                    "inertia tensor is not consistent with the mass: mass 0 kg but a non-zero inertia (trace %g kg "
                    "m^2); a massless link has all six entries 0",
                    v[0] + v[3] + v[5]);
    }
    /* Physical: the second moment S = tr(I)/2 E - I = sum m r r^T must be
     * positive semi-definite (implies I >= 0 and the triangle inequality);
     * the tolerance is ig_rbd_model_init's, so what passes here passes there. */
    const double tr = v[0] + v[3] + v[5];
    double s[9];
    for (size_t k = 0u; k < 9u; k++) {
        s[k] = (((k % 4u) == 0u) ? (0.5 * tr) : 0.0) - t[k];
    }
    double ev[3];
    sym3_eigenvalues(s, ev);
    const double tol = 1.0e-9 + (1.0e-6 * fabs(tr));
    if (!(ev[0] >= -tol)) {
        return uerr(c, IG_E_FORMAT, ine,
                    "inertia tensor is not physical (its principal moments break the triangle inequality or are "
                    "negative; smallest eigenvalue of tr(I)/2 - I is %g kg m^2)",
                    ev[0]);
    }
    /* Consistent with the mass: the largest principal moment I = m k^2 must
     * not need a radius of gyration k beyond IG_URDF_GYRATION_MAX_M (the same
     * 10 m bound as a monitored point's offset: no arm link is that big). */
    double moments[3];
    sym3_eigenvalues(t, moments); /* ascending */
    const double i_big = moments[2];
    if ((mass > 0.0) && (i_big > mass * IG_URDF_GYRATION_MAX_M * IG_URDF_GYRATION_MAX_M)) {
        return uerr(c, IG_E_FORMAT, ine,
                    "inertia tensor is not consistent with the mass: a principal moment of %g kg m^2 for %g kg needs "
                    "a radius of gyration of %g m (at most %g m)",
                    i_big, mass, sqrt(i_big / mass), IG_URDF_GYRATION_MAX_M);
    }
    double r[9];
    ig_rbd_rpy_to_rot_d(rpy, r);
    rotate_tensor(r, t, b.i);
    memcpy(b.c, xyz, sizeof b.c);
    *out = b;
    return IG_OK;
}

/* ---- <collision> ---------------------------------------------------------- */

typedef enum { C_CYLINDER, C_SPHERE, C_BOX, C_MESH } u_shape;

typedef struct {
    u_shape shape;
    double size[3]; /* cylinder: radius, length; sphere: radius; box: x y z */
    double xyz[3];
    double rpy[3];
    uint32_t el;    /* the <collision> */
} u_collision;

/* n sizes of attribute `name` of e: finite (parse_vector) and >= 0. */
static ig_status attr_sizes(ctx *c, uint32_t e, const char *name, double *out, size_t n)
{
    ig_status st = attr_vector(c, e, name, out, n, true);
    for (size_t k = 0u; (k < n) && (st == IG_OK); k++) {
        if (!(out[k] >= 0.0)) {
            st = uerr(c, IG_E_FORMAT, e, "attribute %s: a negative size (%g): sizes are >= 0", name, out[k]);
        }
    }
    return st;
}

static ig_status parse_shape(ctx *c, uint32_t g, u_collision *out)
{
    static const char *const k_shapes[] = {"cylinder", "sphere", "box", "mesh", NULL};
    static const char *const k_cyl[] = {"radius", "length", NULL};
    static const char *const k_sph[] = {"radius", NULL};
    static const char *const k_box[] = {"size", NULL};
    static const char *const k_mesh[] = {"filename", "scale", NULL};
    static const char *const k_none[] = {NULL};
    uint32_t sh = NONE;
    ig_status st = check_children(c, g, k_shapes, k_none);
    for (uint32_t ch = elem(c, g)->first_child; (ch != NONE) && (st == IG_OK); ch = elem(c, ch)->next_sibling) {
        if (sh != NONE) {
            st = uerr(c, IG_E_FORMAT, ch, "a second shape in <geometry> (the first at line %u)",
                      (unsigned)elem(c, sh)->line);
        }
        sh = ch;
    }
    if ((st == IG_OK) && (sh == NONE)) {
        st = uerr(c, IG_E_FORMAT, g, "no shape in <geometry> (accepted: cylinder, sphere, box, mesh)");
    }
    if (st == IG_OK) {
        st = check_children(c, sh, k_none, k_none);
    }
    if (st != IG_OK) {
        return st;
    }
    if (name_is(c, sh, "cylinder")) {
        out->shape = C_CYLINDER;
        st = check_attrs(c, sh, k_cyl);
        st = (st == IG_OK) ? attr_sizes(c, sh, "radius", &out->size[0], 1u) : st;
        st = (st == IG_OK) ? attr_sizes(c, sh, "length", &out->size[1], 1u) : st;
    } else if (name_is(c, sh, "sphere")) {
        out->shape = C_SPHERE;
        st = check_attrs(c, sh, k_sph);
        st = (st == IG_OK) ? attr_sizes(c, sh, "radius", &out->size[0], 1u) : st;
    } else if (name_is(c, sh, "box")) {
        out->shape = C_BOX;
        st = check_attrs(c, sh, k_box);
        st = (st == IG_OK) ? attr_sizes(c, sh, "size", out->size, 3u) : st;
    } else {
        const char *fn = NULL;
        double scale[3] = {1.0, 1.0, 1.0};
        out->shape = C_MESH;
        st = check_attrs(c, sh, k_mesh);
        st = (st == IG_OK) ? required_attr(c, sh, "filename", &fn) : st;
        st = (st == IG_OK) ? attr_vector(c, sh, "scale", scale, 3u, false) : st;
    }
    return st;
}

/* One <collision> element ce, validated. */
static ig_status parse_collision(ctx *c, uint32_t ce, u_collision *out)
{
    static const char *const k_attrs[] = {"name", NULL};
    static const char *const k_children[] = {"origin", "geometry", NULL};
    static const char *const k_none[] = {NULL};
    uint32_t g = NONE;
    memset(out, 0, sizeof *out);
    out->el = ce;
    ig_status st = check_attrs(c, ce, k_attrs);
    st = (st == IG_OK) ? check_children(c, ce, k_children, k_none) : st;
    st = (st == IG_OK) ? parse_origin(c, ce, out->xyz, out->rpy) : st;
    st = (st == IG_OK) ? single_child(c, ce, "geometry", true, &g) : st;
    st = (st == IG_OK) ? check_attrs(c, g, k_none) : st;
    return (st == IG_OK) ? parse_shape(c, g, out) : st;
}

static ig_status parse_link(ctx *c, uint32_t e, u_link *l)
{
    static const char *const k_attrs[] = {"name", NULL};
    static const char *const k_used[] = {"inertial", "collision", NULL};
    static const char *const k_ignored[] = {"visual", NULL};
    memset(l, 0, sizeof *l);
    l->el = e;
    l->parent_joint = NONE;
    l->first_child = NONE;
    l->group = NONE;
    l->inertial_el = NONE;
    ig_status st = check_attrs(c, e, k_attrs);
    if (st == IG_OK) {
        st = required_attr(c, e, "name", &l->name);
    }
    if (st == IG_OK) {
        st = check_name_len(c, e, "link", l->name);
    }
    if (st == IG_OK) {
        st = check_children(c, e, k_used, k_ignored);
    }
    if (st == IG_OK) {
        st = single_child(c, e, "inertial", false, &l->inertial_el);
    }
    if ((st == IG_OK) && (l->inertial_el != NONE)) {
        l->has_inertial = true;
        st = parse_inertial(c, l->inertial_el, &l->inertial);
    }
    /* every <collision> validated here, in document order (used in build) */
    for (uint32_t ch = elem(c, e)->first_child; (ch != NONE) && (st == IG_OK); ch = elem(c, ch)->next_sibling) {
        if (name_is(c, ch, "collision")) {
            u_collision col;
            st = parse_collision(c, ch, &col);
        }
    }
    return st;
}

static ig_status parse_link_ref(ctx *c, uint32_t je, const char *which, uint32_t *el_out, const char **name_out)
{
    static const char *const k_attrs[] = {"link", NULL};
    static const char *const k_none[] = {NULL};
    ig_status st = single_child(c, je, which, true, el_out);
    if (st == IG_OK) {
        st = check_attrs(c, *el_out, k_attrs);
    }
    if (st == IG_OK) {
        st = check_children(c, *el_out, k_none, k_none);
    }
    if (st == IG_OK) {
        st = required_attr(c, *el_out, "link", name_out);
    }
    return st;
}

static ig_status parse_limit(ctx *c, u_joint *j)
{
    static const char *const k_attrs[] = {"lower", "upper", "velocity", "effort", NULL};
    static const char *const k_none[] = {NULL};
    ig_status st = single_child(c, j->el, "limit", false, &j->limit_el);
    if (st != IG_OK) {
        return st;
    }
    const uint32_t le = j->limit_el;
    if (le == NONE) {
        if (j->type == J_FIXED) {
            return IG_OK;
        }
        return uerr(c, IG_E_FORMAT, j->el, "%s joint '%s' needs a <limit>%s", (j->type == J_CONTINUOUS) ? "continuous" : ((j->type == J_PRISMATIC) ? "prismatic" : "revolute"), j->name,
                    (j->type == J_CONTINUOUS) ? " with velocity and effort" : " with lower, upper, velocity and effort");
    }
    st = check_attrs(c, le, k_attrs);
    if (st == IG_OK) {
        st = check_children(c, le, k_none, k_none);
    }
    if ((st != IG_OK) || (j->type == J_FIXED)) {
        return st; /* a fixed joint's limit is not used */
    }
    const bool bounded = (j->type != J_CONTINUOUS);
    double effort = 0.0;
    st = attr_vector(c, le, "velocity", &j->velocity, 1u, true);
    if (st == IG_OK) {
        st = attr_vector(c, le, "effort", &effort, 1u, true);
    }
    if (st == IG_OK) {
        st = attr_vector(c, le, "lower", &j->lower, 1u, bounded);
    }
    if (st == IG_OK) {
        st = attr_vector(c, le, "upper", &j->upper, 1u, bounded);
    }
    if (st != IG_OK) {
        return st;
    }
    if (!(j->velocity > 0.0)) {
        return uerr(c, IG_E_FORMAT, le, "velocity %g must be > 0 (the monitor needs the speed limit)", j->velocity);
    }
    if (!(effort >= 0.0)) {
        return uerr(c, IG_E_FORMAT, le, "effort %g must be >= 0", effort);
    }
    if (bounded && !(j->lower < j->upper)) {
        return uerr(c, IG_E_FORMAT, le, "lower %g must be below upper %g", j->lower, j->upper);
    }
    if (!bounded) {
        j->lower = -IG_URDF_CONTINUOUS_LIMIT_RAD;
        j->upper = IG_URDF_CONTINUOUS_LIMIT_RAD;
    }
    return IG_OK;
}

static ig_status parse_joint(ctx *c, uint32_t e, u_joint *j, const char **parent_name, const char **child_name)
{
    static const char *const k_attrs[] = {"name", "type", NULL};
    static const char *const k_used[] = {"origin", "parent", "child", "axis", "limit", "mimic", NULL};
    static const char *const k_ignored[] = {"dynamics", "calibration", "safety_controller", NULL};
    static const char *const k_axis_attrs[] = {"xyz", NULL};
    static const char *const k_none[] = {NULL};
    memset(j, 0, sizeof *j);
    j->el = e;
    j->parent = NONE;
    j->child = NONE;
    j->next_sibling = NONE;
    j->limit_el = NONE;
    j->axis[0] = 1.0; /* URDF default axis */
    const char *type = NULL;
    ig_status st = check_attrs(c, e, k_attrs);
    if (st == IG_OK) {
        st = required_attr(c, e, "name", &j->name);
    }
    if (st == IG_OK) {
        st = check_name_len(c, e, "joint", j->name);
    }
    if (st == IG_OK) {
        st = required_attr(c, e, "type", &type);
    }
    if (st != IG_OK) {
        return st;
    }
    if (strcmp(type, "revolute") == 0) {
        j->type = J_REVOLUTE;
    } else if (strcmp(type, "continuous") == 0) {
        j->type = J_CONTINUOUS;
    } else if (strcmp(type, "prismatic") == 0) {
        j->type = J_PRISMATIC;
    } else if (strcmp(type, "fixed") == 0) {
        j->type = J_FIXED;
    } else if ((strcmp(type, "floating") == 0) || (strcmp(type, "planar") == 0)) {
        return uerr(c, IG_E_UNSUPPORTED, e,
                    "joint '%s' of type '%s' is not supported (accepted: revolute, continuous, prismatic, fixed)",
                    j->name, type);
    } else {
        return uerr(c, IG_E_FORMAT, e,
                    "joint '%s' has the unknown type '%.40s' (accepted: revolute, continuous, prismatic, fixed)",
                    j->name, type);
    }
    st = check_children(c, e, k_used, k_ignored);
    if (st != IG_OK) {
        return st;
    }
    uint32_t mimic = NONE;
    st = single_child(c, e, "mimic", false, &mimic);
    if (st != IG_OK) {
        return st;
    }
    if (mimic != NONE) {
        return uerr(c, IG_E_UNSUPPORTED, mimic,
                    "joint '%s' mimics another joint: mimic joints are not supported (its motion is not measured)",
                    j->name);
    }
    st = parse_origin(c, e, j->xyz, j->rpy);
    if (st == IG_OK) {
        st = parse_link_ref(c, e, "parent", &j->parent_el, parent_name);
    }
    if (st == IG_OK) {
        st = parse_link_ref(c, e, "child", &j->child_el, child_name);
    }
    uint32_t ae = NONE;
    if (st == IG_OK) {
        st = single_child(c, e, "axis", false, &ae);
    }
    if ((st == IG_OK) && (ae != NONE)) {
        st = check_attrs(c, ae, k_axis_attrs);
        if (st == IG_OK) {
            st = check_children(c, ae, k_none, k_none);
        }
        if (st == IG_OK) {
            st = attr_vector(c, ae, "xyz", j->axis, 3u, true);
        }
        if ((st == IG_OK) && (j->type != J_FIXED)) {
            const double n = sqrt((j->axis[0] * j->axis[0]) + (j->axis[1] * j->axis[1]) + (j->axis[2] * j->axis[2]));
            if (!(n > 1.0e-9) || !isfinite(n)) {
                st = uerr(c, IG_E_FORMAT, ae, "joint '%s' has a zero axis", j->name);
            } else {
                for (size_t k = 0u; k < 3u; k++) {
                    j->axis[k] /= n;
                }
            }
        }
    }
    if (st == IG_OK) {
        st = parse_limit(c, j);
    }
    return st;
}

/* ---- name lookup --------------------------------------------------------- */

static const ctx *g_sort_ctx; /* qsort has no context argument in C99 */

static int cmp_link_names(const void *a, const void *b)
{
    const uint32_t ia = *(const uint32_t *)a;
    const uint32_t ib = *(const uint32_t *)b;
    int r = strcmp(g_sort_ctx->links[ia].name, g_sort_ctx->links[ib].name);
    if (r == 0) {
        r = (ia < ib) ? -1 : ((ia > ib) ? 1 : 0);
    }
    return r;
}

static int cmp_joint_names(const void *a, const void *b)
{
    const uint32_t ia = *(const uint32_t *)a;
    const uint32_t ib = *(const uint32_t *)b;
    int r = strcmp(g_sort_ctx->joints[ia].name, g_sort_ctx->joints[ib].name);
    if (r == 0) {
        r = (ia < ib) ? -1 : ((ia > ib) ? 1 : 0);
    }
    return r;
}

static uint32_t find_link(const ctx *c, const char *name)
{
    size_t lo = 0u;
    size_t hi = c->n_links;
    while (lo < hi) {
        const size_t mid = lo + ((hi - lo) / 2u);
        const int r = strcmp(c->links[c->sorted_links[mid]].name, name);
        if (r == 0) {
            return c->sorted_links[mid];
        }
        if (r < 0) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return NONE;
}

static ig_status check_unique_names(ctx *c)
{
    for (uint32_t k = 0u; k < c->n_links; k++) {
        c->sorted_links[k] = k;
    }
    g_sort_ctx = c;
    qsort(c->sorted_links, c->n_links, sizeof c->sorted_links[0], cmp_link_names);
    for (uint32_t k = 1u; k < c->n_links; k++) {
        const u_link *a = &c->links[c->sorted_links[k - 1u]];
        const u_link *b = &c->links[c->sorted_links[k]];
        if (strcmp(a->name, b->name) == 0) {
            return uerr(c, IG_E_FORMAT, b->el, "duplicate link name '%s' (first at line %u)", b->name,
                        (unsigned)elem(c, a->el)->line);
        }
    }
    uint32_t *sj = malloc(((size_t)c->n_joints + 1u) * sizeof *sj);
    if (sj == NULL) {
        return uerr(c, IG_E_IO, NONE, "out of memory");
    }
    for (uint32_t k = 0u; k < c->n_joints; k++) {
        sj[k] = k;
    }
    qsort(sj, c->n_joints, sizeof sj[0], cmp_joint_names);
    ig_status st = IG_OK;
    for (uint32_t k = 1u; (k < c->n_joints) && (st == IG_OK); k++) {
        const u_joint *a = &c->joints[sj[k - 1u]];
        const u_joint *b = &c->joints[sj[k]];
        if (strcmp(a->name, b->name) == 0) {
            st = uerr(c, IG_E_FORMAT, b->el, "duplicate joint name '%s' (first at line %u)", b->name,
                      (unsigned)elem(c, a->el)->line);
        }
    }
    free(sj);
    g_sort_ctx = NULL;
    return st;
}

/* ---- the tree ------------------------------------------------------------ */

static bool is_moving(const u_joint *j)
{
    return j->type != J_FIXED;
}

static ig_status link_tree(ctx *c, const char **parent_names, const char **child_names, uint32_t *root_out)
{
    for (uint32_t k = 0u; k < c->n_joints; k++) {
        u_joint *j = &c->joints[k];
        j->parent = find_link(c, parent_names[k]);
        if (j->parent == NONE) {
            return uerr(c, IG_E_FORMAT, j->parent_el, "joint '%s' names the unknown parent link '%s'", j->name,
                        parent_names[k]);
        }
        j->child = find_link(c, child_names[k]);
        if (j->child == NONE) {
            return uerr(c, IG_E_FORMAT, j->child_el, "joint '%s' names the unknown child link '%s'", j->name,
                        child_names[k]);
        }
        if (j->parent == j->child) {
            return uerr(c, IG_E_FORMAT, j->el, "joint '%s' joins link '%s' to itself: a loop in the tree", j->name,
                        c->links[j->child].name);
        }
        u_link *ch = &c->links[j->child];
        if (ch->parent_joint != NONE) {
            const u_joint *other = &c->joints[ch->parent_joint];
            return uerr(c, IG_E_FORMAT, j->el,
                        "link '%s' is the child of joint '%s' (line %u) and of joint '%s': a loop (a URDF is a tree)",
                        ch->name, other->name, (unsigned)elem(c, other->el)->line, j->name);
        }
        ch->parent_joint = k;
    }
    /* child lists, in document order */
    for (uint32_t k = c->n_joints; k > 0u; k--) {
        u_joint *j = &c->joints[k - 1u];
        j->next_sibling = c->links[j->parent].first_child;
        c->links[j->parent].first_child = k - 1u;
    }
    /* roots */
    uint32_t root = NONE;
    for (uint32_t k = 0u; k < c->n_links; k++) {
        if (c->links[k].parent_joint == NONE) {
            if (root != NONE) {
                return uerr(c, IG_E_FORMAT, c->links[k].el,
                            "link '%s' is a second root (the first is '%s', line %u): the links are not one tree",
                            c->links[k].name, c->links[root].name, (unsigned)elem(c, c->links[root].el)->line);
            }
            root = k;
        }
    }
    if (root == NONE) {
        return uerr(c, IG_E_FORMAT, c->robot_el, "no root link (every link is some joint's child): a loop");
    }
    /* cycles off the root: walk up from each link; a link met twice on one
     * walk closes a loop. Each link is walked over once in all (state 2). */
    uint32_t *walk = malloc(((size_t)c->n_links + 1u) * sizeof *walk);
    if (walk == NULL) {
        return uerr(c, IG_E_IO, NONE, "out of memory");
    }
    ig_status st = IG_OK;
    c->links[root].state = 2u;
    for (uint32_t k = 0u; (k < c->n_links) && (st == IG_OK); k++) {
        uint32_t n = 0u;
        uint32_t l = k;
        while ((c->links[l].state == 0u) && (n < c->n_links)) {
            c->links[l].state = 1u;
            walk[n] = l;
            n++;
            l = c->joints[c->links[l].parent_joint].parent;
        }
        if (c->links[l].state == 1u) {
            const u_joint *j = &c->joints[c->links[l].parent_joint];
            st = uerr(c, IG_E_FORMAT, j->el, "joint '%s' closes a loop through link '%s' (a URDF is a tree)",
                      j->name, c->links[l].name);
        }
        for (uint32_t m = 0u; m < n; m++) {
            c->links[walk[m]].state = 2u;
        }
    }
    free(walk);
    *root_out = root;
    return st;
}

/* Marks every joint with a moving joint at or below it. */
static void mark_moving_below(ctx *c)
{
    for (uint32_t k = 0u; k < c->n_joints; k++) {
        if (!is_moving(&c->joints[k])) {
            continue;
        }
        uint32_t jk = k;
        /* each joint is marked once; a walk stops at the first marked one */
        while ((jk != NONE) && !c->joints[jk].moving_below) {
            c->joints[jk].moving_below = true;
            jk = c->links[c->joints[jk].parent].parent_joint;
        }
    }
}

static ig_status default_tip(ctx *c, uint32_t root, uint32_t *tip)
{
    uint32_t l = root;
    for (uint32_t steps = 0u; steps <= c->n_links; steps++) {
        uint32_t moving = NONE;
        uint32_t n_children = 0u;
        uint32_t only = NONE;
        for (uint32_t jk = c->links[l].first_child; jk != NONE; jk = c->joints[jk].next_sibling) {
            n_children++;
            only = jk;
            if (c->joints[jk].moving_below) {
                if (moving != NONE) {
                    return uerr(c, IG_E_UNSUPPORTED, c->joints[jk].el,
                                "link '%s' branches into joints '%s' (line %u) and '%s' that both lead to moving "
                                "joints: a branch on the chain (name its end with --tip)",
                                c->links[l].name, c->joints[moving].name, (unsigned)elem(c, c->joints[moving].el)->line,
                                c->joints[jk].name);
                }
                moving = jk;
            }
        }
        if (moving != NONE) {
            l = c->joints[moving].child;
        } else if (n_children == 1u) {
            l = c->joints[only].child;
        } else {
            *tip = l;
            return IG_OK;
        }
    }
    *tip = l; /* not reached: the tree has no cycle, so the descent ends */
    return IG_OK;
}

/* ---- building the description -------------------------------------------- */

static bool is_identifier(const char *s, bool lower_only)
{
    if ((s == NULL) || (s[0] == '\0') || (strlen(s) >= IG_URDF_NAME_CAP)) {
        return false;
    }
    for (size_t k = 0u; s[k] != '\0'; k++) {
        const char ch = s[k];
        const bool alpha = ((ch >= 'a') && (ch <= 'z')) || (!lower_only && (ch >= 'A') && (ch <= 'Z')) || (ch == '_');
        const bool digit = (ch >= '0') && (ch <= '9');
        if (!(alpha || ((k > 0u) && digit))) {
            return false;
        }
    }
    return true;
}

static void to_inertial(const body *b, ig_inertial *out)
{
    out->mass_kg = b->m;
    memcpy(out->com_m, b->c, sizeof out->com_m);
    out->inertia_kgm2[0] = b->i[0];
    out->inertia_kgm2[1] = b->i[4];
    out->inertia_kgm2[2] = b->i[8];
    /* symmetric by construction up to rounding: average the pair */
    out->inertia_kgm2[3] = 0.5 * (b->i[1] + b->i[3]);
    out->inertia_kgm2[4] = 0.5 * (b->i[2] + b->i[6]);
    out->inertia_kgm2[5] = 0.5 * (b->i[5] + b->i[7]);
}

/* Walks the links rigidly attached to link `start` (fixed joints only),
 * assigning them to group g with their frame in start's frame, and merges
 * their inertials into *acc. stack holds up to n_links entries. */
static uint32_t merge_rigid_group(ctx *c, uint32_t start, uint32_t g, body *acc, uint32_t *stack)
{
    uint32_t merged = 0u;
    uint32_t n = 0u;
    c->links[start].group = g;
    c->links[start].in_group = xform_identity();
    stack[n] = start;
    n++;
    while (n > 0u) {
        n--;
        const uint32_t l = stack[n];
        for (uint32_t jk = c->links[l].first_child; jk != NONE; jk = c->joints[jk].next_sibling) {
            const u_joint *j = &c->joints[jk];
            if (is_moving(j)) {
                continue; /* the next chain joint (others were refused) */
            }
            u_link *ch = &c->links[j->child];
            const xform tj = xform_from(j->xyz, j->rpy);
            ch->group = g;
            ch->in_group = xform_mul(&c->links[l].in_group, &tj);
            if ((acc != NULL) && ch->has_inertial) {
                const body b = body_transform(&ch->inertial, &ch->in_group);
                *acc = body_combine(acc, &b);
                merged++;
            }
            if (n < c->n_links) {
                stack[n] = j->child;
                n++;
            }
        }
    }
    return merged;
}

/* Whether link l is tip or below it (a walk up, bounded by the link count). */
static bool in_subtree(const ctx *c, uint32_t l, uint32_t tip)
{
    uint32_t k = l;
    for (uint32_t steps = 0u; steps <= c->n_links; steps++) {
        if (k == tip) {
            return true;
        }
        if (c->links[k].parent_joint == NONE) {
            return false;
        }
        k = c->joints[c->links[k].parent_joint].parent;
    }
    return false;
}

/* ---- the surface ---------------------------------------------------------- */

static ig_status add_capsule(ctx *c, ig_urdf_robot *r, uint32_t el, const char *link, uint8_t group, const char *shape)
{
    if (r->n_capsules >= IG_MAX_CAPSULES) {
        return uerr(c, IG_E_RANGE, el,
                    "link '%s': capsule %u of the robot, but a surface holds at most %u (IG_MAX_CAPSULES, "
                    "models/rbd/ig_surface.h): merge <collision> elements",
                    link, (unsigned)r->n_capsules + 1u, (unsigned)IG_MAX_CAPSULES);
    }
    const uint8_t k = r->n_capsules;
    r->capsules[k].link = group;
    set_str(r->capsule_links[k], sizeof r->capsule_links[k], link);
    r->capsule_shapes[k] = shape;
    r->capsule_lines[k] = (el != NONE) ? elem(c, el)->line : 0u;
    r->n_capsules++;
    return IG_OK;
}

/* One collision of link l (group g) as a capsule in the moving link's frame. */
static ig_status collision_capsule(ctx *c, ig_urdf_robot *r, const u_collision *col, uint32_t l, uint32_t k_in_link)
{
    static const char *const k_names[] = {"cylinder", "sphere", "box"};
    const u_link *lk = &c->links[l];
    ig_status st = add_capsule(c, r, col->el, lk->name, (uint8_t)lk->group, k_names[col->shape]);
    if (st != IG_OK) {
        return st;
    }
    ig_capsule_desc *cd = &r->capsules[r->n_capsules - 1u];
    char *name = r->capsule_names[r->n_capsules - 1u];
    if ((strlen(lk->name) + 12u) < IG_URDF_NAME_CAP) {
        (void)snprintf(name, IG_URDF_NAME_CAP, "%s:%u", lk->name, (unsigned)k_in_link);
    } else {
        (void)snprintf(name, IG_URDF_NAME_CAP, "capsule%u", (unsigned)r->n_capsules);
    }
    const xform xc = xform_from(col->xyz, col->rpy);
    const xform x = xform_mul(&lk->in_group, &xc);
    if (col->shape == C_CYLINDER) {
        ig_urdf_capsule_of_cylinder(col->size[0], col->size[1], x.r, x.p, cd->a_m, cd->b_m, &cd->radius_m);
    } else if (col->shape == C_SPHERE) {
        ig_urdf_capsule_of_sphere(col->size[0], x.r, x.p, cd->a_m, cd->b_m, &cd->radius_m);
    } else {
        ig_urdf_capsule_of_box(col->size, x.r, x.p, cd->a_m, cd->b_m, &cd->radius_m);
    }
    if (cd->radius_m > IG_URDF_CAPSULE_RADIUS_MAX_M) {
        return uerr(c, IG_E_RANGE, col->el,
                    "link '%s': the capsule containing this <%s> has radius %.9g m, but the monitor accepts at most "
                    "%g m: split the shape into several <collision> elements",
                    lk->name, k_names[col->shape], cd->radius_m, IG_URDF_CAPSULE_RADIUS_MAX_M);
    }
    return IG_OK;
}

/* Every moving link's capsules (rules in the header); needs the groups
 * (merge_rigid_group), the joints and the flange of r->desc. */
static ig_status derive_surface(ctx *c, ig_urdf_robot *r)
{
    const ig_robot_desc *d = &r->desc;
    ig_status st = IG_OK;
    for (uint8_t g = 0u; (g < d->n_joints) && (st == IG_OK); g++) {
        bool any = false;
        bool mesh = false;
        uint32_t moving_link = NONE; /* the moving joint's child link */
        for (uint32_t l = 0u; (l < c->n_links) && (st == IG_OK); l++) {
            if (c->links[l].group != (uint32_t)g) {
                continue;
            }
            const uint32_t pj = c->links[l].parent_joint;
            if ((pj != NONE) && is_moving(&c->joints[pj])) {
                moving_link = l;
            }
            uint32_t k_in_link = 0u;
            for (uint32_t ch = elem(c, c->links[l].el)->first_child; (ch != NONE) && (st == IG_OK);
                 ch = elem(c, ch)->next_sibling) {
                u_collision col;
                if (!name_is(c, ch, "collision") || (parse_collision(c, ch, &col) != IG_OK)) {
                    continue; /* validated in parse_link */
                }
                any = true;
                if (col.shape == C_MESH) {
                    mesh = true;
                    if (r->n_mesh_links < IG_URDF_MAX_MESH_NOTES) {
                        set_str(r->mesh_links[r->n_mesh_links], sizeof r->mesh_links[0], c->links[l].name);
                        r->mesh_lines[r->n_mesh_links] = elem(c, ch)->line;
                    }
                    r->n_mesh_links++;
                } else {
                    st = collision_capsule(c, r, &col, l, k_in_link);
                }
                k_in_link++;
            }
        }
        if ((st == IG_OK) && (!any || mesh)) {
            /* the skeleton default: joint origin -> next joint origin (or flange) */
            const uint32_t ml = (moving_link != NONE) ? moving_link : 0u;
            st = add_capsule(c, r, c->links[ml].el, c->links[ml].name, g, "skeleton default");
            if (st == IG_OK) {
                ig_capsule_desc *cd = &r->capsules[r->n_capsules - 1u];
                const double *next = ((g + 1u) < d->n_joints) ? d->joints[g + 1u].origin_xyz_m : d->flange_xyz_m;
                set_str(r->capsule_names[r->n_capsules - 1u], IG_URDF_NAME_CAP, r->joint_names[g]);
                r->capsule_lines[r->n_capsules - 1u] = 0u;
                memcpy(cd->b_m, next, sizeof cd->b_m);
                cd->radius_m = IG_SURFACE_DEFAULT_RADIUS_M;
            }
        }
    }
    for (uint8_t i = 0u; (i < r->n_capsules) && (st == IG_OK); i++) {
        r->capsules[i].name = r->capsule_names[i];
        for (uint8_t k = 0u; k < i; k++) {
            if (strcmp(r->capsule_names[k], r->capsule_names[i]) == 0) {
                st = uerr(c, IG_E_FORMAT, c->robot_el,
                          "two surface capsules named '%s' (links '%s' and '%s'): rename a link or joint",
                          r->capsule_names[i], r->capsule_links[k], r->capsule_links[i]);
                break;
            }
        }
    }
    return st;
}

/* The surface as the monitor will take it: the same validation
 * (ig_rbd_surface_init), so a generated file never fails at start-up. */
static ig_status check_surface(ctx *c, const ig_urdf_robot *r)
{
    ig_surface_desc *sd = calloc(1u, sizeof *sd);
    ig_rbd_surface_d *sf = malloc(sizeof *sf);
    ig_status st = IG_OK;
    if ((sd == NULL) || (sf == NULL)) {
        st = uerr(c, IG_E_IO, NONE, "out of memory");
    } else {
        sd->robot = r->desc.name;
        sd->source = "ig-sim urdf2c";
        sd->n_capsules = r->n_capsules;
        memcpy(sd->capsules, r->capsules, sizeof sd->capsules);
        for (uint8_t k = 0u; k < r->desc.n_joints; k++) {
            sd->joint_accel_max_rad_s2[k] = IG_SURFACE_DEFAULT_ACCEL_RAD_S2;
        }
        const ig_status vs = ig_rbd_surface_init_d(sf, &r->desc, sd);
        if (vs != IG_OK) {
            st = uerr(c, IG_E_CONFIG, c->robot_el, "the derived surface is refused by ig_rbd_surface_init (status %d)",
                      (int)vs);
        }
    }
    free(sd);
    free(sf);
    return st;
}

static ig_status build(ctx *c, uint32_t root, uint32_t tip, const ig_urdf_options *opt, ig_urdf_robot *r)
{
    /* the path, root -> tip */
    uint32_t *path = malloc(((size_t)c->n_joints + 1u) * sizeof *path);
    uint32_t *stack = malloc(((size_t)c->n_links + 1u) * sizeof *stack);
    ig_status st = IG_OK;
    if ((path == NULL) || (stack == NULL)) {
        free(path);
        free(stack);
        return uerr(c, IG_E_IO, NONE, "out of memory");
    }
    uint32_t n_path = 0u;
    for (uint32_t l = tip; (c->links[l].parent_joint != NONE) && (n_path < c->n_joints);
         l = c->joints[c->links[l].parent_joint].parent) {
        path[n_path] = c->links[l].parent_joint;
        n_path++;
    }
    for (uint32_t k = 0u; k < (n_path / 2u); k++) {
        const uint32_t t = path[k];
        path[k] = path[n_path - 1u - k];
        path[n_path - 1u - k] = t;
    }
    c->links[root].on_path = true;
    uint32_t n_moving = 0u;
    for (uint32_t k = 0u; (k < n_path) && (st == IG_OK); k++) {
        u_joint *j = &c->joints[path[k]];
        j->on_path = true;
        c->links[j->child].on_path = true;
        if (is_moving(j)) {
            n_moving++;
            if (n_moving > IG_MAX_JOINTS) {
                st = uerr(c, IG_E_UNSUPPORTED, j->el,
                          "joint '%s' is moving joint %u on the chain to '%s': at most %u are supported", j->name,
                          (unsigned)n_moving, c->links[tip].name, (unsigned)IG_MAX_JOINTS);
            }
        }
    }
    if ((st == IG_OK) && (n_moving == 0u)) {
        st = uerr(c, IG_E_FORMAT, c->links[tip].el, "no moving joint between the root '%s' and the tip '%s'",
                  c->links[root].name, c->links[tip].name);
    }
    /* moving joints off the chain: branches (first in document order) */
    for (uint32_t k = 0u; (k < c->n_joints) && (st == IG_OK); k++) {
        const u_joint *j = &c->joints[k];
        if (is_moving(j) && !j->on_path) {
            const bool beyond = in_subtree(c, j->parent, tip);
            st = uerr(c, IG_E_UNSUPPORTED, j->el,
                      "joint '%s' moves but is not on the chain from '%s' to the tip '%s': %s (make it fixed, or "
                      "choose another --tip)",
                      j->name, c->links[root].name, c->links[tip].name,
                      beyond ? "a moving joint beyond the tip" : "a branch on the path");
        }
    }
    if (st != IG_OK) {
        free(path);
        free(stack);
        return st;
    }

    memset(r, 0, sizeof *r);
    ig_robot_desc *d = &r->desc;
    /* base group: links before the first moving joint (fixed base) */
    (void)merge_rigid_group(c, root, NONE, NULL, stack);
    xform acc = xform_identity();
    uint32_t acc_count = 0u;
    uint32_t acc_joint = NONE;
    uint32_t mi = 0u;
    for (uint32_t k = 0u; k < n_path; k++) {
        const u_joint *j = &c->joints[path[k]];
        if (!is_moving(j)) {
            const xform tj = xform_from(j->xyz, j->rpy);
            acc = xform_mul(&acc, &tj);
            acc_count++;
            acc_joint = path[k];
            r->n_fixed_on_path++;
            continue;
        }
        ig_joint_desc *jd = &d->joints[mi];
        set_str(r->joint_names[mi], sizeof r->joint_names[mi], j->name);
        set_str(r->child_links[mi], sizeof r->child_links[mi], c->links[j->child].name);
        r->joint_lines[mi] = elem(c, j->el)->line;
        jd->name = r->joint_names[mi];
        jd->type = (j->type == J_PRISMATIC) ? IG_JOINT_PRISMATIC : IG_JOINT_REVOLUTE;
        if (acc_count == 0u) {
            memcpy(jd->origin_xyz_m, j->xyz, sizeof jd->origin_xyz_m); /* verbatim: no rounding */
            memcpy(jd->origin_rpy_rad, j->rpy, sizeof jd->origin_rpy_rad);
        } else {
            const xform tj = xform_from(j->xyz, j->rpy);
            const xform o = xform_mul(&acc, &tj);
            memcpy(jd->origin_xyz_m, o.p, sizeof jd->origin_xyz_m);
            rpy_from_rot(o.r, jd->origin_rpy_rad);
        }
        acc = xform_identity();
        acc_count = 0u;
        memcpy(jd->axis, j->axis, sizeof jd->axis);
        jd->pos_min = j->lower;
        jd->pos_max = j->upper;
        jd->vel_max = j->velocity;
        jd->rotor_inertia_kgm2 = 0.0; /* not in URDF: see the header */
        if (j->type == J_CONTINUOUS) {
            r->n_continuous++;
        }
        const u_link *ch = &c->links[j->child];
        if (!ch->has_inertial) {
            st = uerr(c, IG_E_FORMAT, ch->el, "link '%s' is moved by joint '%s' (line %u) but has no <inertial>",
                      ch->name, j->name, (unsigned)elem(c, j->el)->line);
            break;
        }
        body b = ch->inertial;
        r->n_merged_links += merge_rigid_group(c, j->child, mi, &b, stack);
        to_inertial(&b, &jd->link);
        mi++;
    }
    free(path);
    free(stack);
    if (st != IG_OK) {
        return st;
    }
    d->n_joints = (uint8_t)mi;
    /* flange = tip frame */
    if (acc_count == 1u) {
        memcpy(d->flange_xyz_m, c->joints[acc_joint].xyz, sizeof d->flange_xyz_m);
        memcpy(d->flange_rpy_rad, c->joints[acc_joint].rpy, sizeof d->flange_rpy_rad);
    } else if (acc_count > 1u) {
        memcpy(d->flange_xyz_m, acc.p, sizeof d->flange_xyz_m);
        rpy_from_rot(acc.r, d->flange_rpy_rad);
    } else {
        /* tip = the last moving link: zeros */
    }
    st = derive_surface(c, r);
    if (st != IG_OK) {
        return st;
    }

    /* monitored points */
    const uint8_t n = d->n_joints;
    if (opt->n_points == 0u) {
        r->default_points = true;
        uint8_t np = 0u;
        set_str(r->point_names[np], sizeof r->point_names[np], "flange");
        set_str(r->point_links[np], sizeof r->point_links[np], c->links[tip].name);
        d->points[np].link = IG_LINK_FLANGE;
        np++;
        if (n >= 3u) {
            const uint8_t w = (uint8_t)(n - 2u);
            set_str(r->point_names[np], sizeof r->point_names[np], "wrist");
            set_str(r->point_links[np], sizeof r->point_links[np], r->child_links[w]);
            d->points[np].link = w;
            np++;
        }
        if (n >= 4u) {
            const uint8_t eidx = (uint8_t)((n - 1u) / 2u);
            set_str(r->point_names[np], sizeof r->point_names[np], "elbow");
            set_str(r->point_links[np], sizeof r->point_links[np], r->child_links[eidx]);
            d->points[np].link = eidx;
            np++;
        }
        for (uint8_t k = 0u; k < np; k++) {
            d->points[k].radius_m = IG_URDF_DEFAULT_RADIUS_M;
        }
        d->n_points = np;
    } else {
        for (uint8_t k = 0u; k < opt->n_points; k++) {
            const ig_urdf_point_option *po = &opt->points[k];
            for (uint8_t m = 0u; m < k; m++) {
                if (strcmp(opt->points[m].name, po->name) == 0) {
                    return uerr(c, IG_E_ARG, c->robot_el, "--point: the name '%s' is given twice", po->name);
                }
            }
            const uint32_t l = find_link(c, po->link);
            if (l == NONE) {
                return uerr(c, IG_E_ARG, c->robot_el, "--point %s: no link named '%s' in this robot", po->name,
                            po->link);
            }
            const u_link *lk = &c->links[l];
            if (lk->group == NONE) {
                return uerr(c, IG_E_ARG, lk->el,
                            "--point %s: link '%s' does not move with the chain from '%s' to '%s' (fixed base or "
                            "another branch)",
                            po->name, po->link, c->links[root].name, c->links[tip].name);
            }
            ig_point_desc *pd = &d->points[k];
            if (l == tip) {
                pd->link = IG_LINK_FLANGE;
                memcpy(pd->offset_m, po->offset_m, sizeof pd->offset_m);
            } else {
                pd->link = (uint8_t)lk->group;
                mat_vec(lk->in_group.r, po->offset_m, pd->offset_m);
                for (size_t q = 0u; q < 3u; q++) {
                    pd->offset_m[q] += lk->in_group.p[q];
                }
            }
            pd->radius_m = po->radius_m;
            set_str(r->point_names[k], sizeof r->point_names[k], po->name);
            set_str(r->point_links[k], sizeof r->point_links[k], po->link);
        }
        d->n_points = opt->n_points;
    }
    for (uint8_t k = 0u; k < d->n_points; k++) {
        d->points[k].name = r->point_names[k];
    }

    set_str(r->name, sizeof r->name, opt->name);
    set_str(r->file, sizeof r->file, c->file);
    set_str(r->robot_name, sizeof r->robot_name, ig_urdf_xml_attr_value(&c->doc, c->robot_el, "name"));
    set_str(r->root_link, sizeof r->root_link, c->links[root].name);
    set_str(r->tip_link, sizeof r->tip_link, c->links[tip].name);
    (void)snprintf(r->source, sizeof r->source, "URDF %s (robot '%s', chain %s -> %s), imported by ig-sim urdf2c",
                   r->file, r->robot_name, r->root_link, r->tip_link);
    d->name = r->name;
    d->source = r->source;
    d->has_tool = false;

    /* the same validation the firmware's model applies, plus M > 0 */
    ig_rbd_model_d m;
    st = ig_rbd_model_init_d(&m, d);
    if (st != IG_OK) {
        return uerr(c, IG_E_CONFIG, c->robot_el, "the imported description is refused by ig_rbd_model_init (status %d)",
                    (int)st);
    }
    double q[IG_MAX_JOINTS];
    for (uint8_t k = 0u; k < n; k++) {
        q[k] = 0.5 * (d->joints[k].pos_min + d->joints[k].pos_max);
    }
    ig_rbd_state_d s;
    st = ig_rbd_update_d(&m, q, &s);
    if (st != IG_OK) {
        return uerr(c, IG_E_CONFIG, c->robot_el,
                    "the mass matrix of the imported chain is not positive definite at mid-range (status %d): a "
                    "moving link without mass or inertia about its axis",
                    (int)st);
    }
    return check_surface(c, r);
}

/* ---- entry points --------------------------------------------------------- */

ig_status ig_urdf_parse_point_option(const char *text, ig_urdf_point_option *out)
{
    if ((text == NULL) || (out == NULL)) {
        return IG_E_ARG;
    }
    const char *first = strchr(text, ':');
    const char *last = strrchr(text, ':');
    if ((first == NULL) || (last == first)) {
        return IG_E_FORMAT;
    }
    const char *second_last = NULL;
    for (const char *q = last - 1; q > first; q--) {
        if (*q == ':') {
            second_last = q;
            break;
        }
    }
    if (second_last == NULL) {
        return IG_E_FORMAT;
    }
    ig_urdf_point_option po;
    memset(&po, 0, sizeof po);
    const size_t name_len = (size_t)(first - text);
    const size_t link_len = (size_t)(second_last - first - 1);
    if ((name_len == 0u) || (name_len >= IG_URDF_NAME_CAP) || (link_len == 0u) || (link_len >= IG_URDF_NAME_CAP)) {
        return IG_E_FORMAT;
    }
    memcpy(po.name, text, name_len);
    memcpy(po.link, first + 1, link_len);
    for (size_t k = 0u; k < name_len; k++) {
        const char ch = po.name[k];
        if (!(((ch >= 'a') && (ch <= 'z')) || ((ch >= 'A') && (ch <= 'Z')) || ((ch >= '0') && (ch <= '9')) ||
              (ch == '_') || (ch == '-'))) {
            return IG_E_FORMAT;
        }
    }
    /* x,y,z between the last two colons */
    char xyz[128];
    const size_t xyz_len = (size_t)(last - second_last - 1);
    if (xyz_len >= sizeof xyz) {
        return IG_E_FORMAT;
    }
    memcpy(xyz, second_last + 1, xyz_len);
    xyz[xyz_len] = '\0';
    const char *q = xyz;
    for (size_t k = 0u; k < 3u; k++) {
        if (!parse_number(&q, &po.offset_m[k])) {
            return IG_E_FORMAT;
        }
        if (k < 2u) {
            if (*q != ',') {
                return IG_E_FORMAT;
            }
            q++;
        }
    }
    if (*q != '\0') {
        return IG_E_FORMAT;
    }
    const char *rq = last + 1;
    if (!parse_number(&rq, &po.radius_m) || (*rq != '\0')) {
        return IG_E_FORMAT;
    }
    for (size_t k = 0u; k < 3u; k++) {
        if (fabs(po.offset_m[k]) > 10.0) {
            return IG_E_RANGE;
        }
    }
    if (!(po.radius_m > 0.0) || (po.radius_m > 10.0)) {
        return IG_E_RANGE;
    }
    *out = po;
    return IG_OK;
}

static void ctx_free(ctx *c)
{
    free(c->links);
    free(c->joints);
    free(c->sorted_links);
    ig_urdf_xml_free(&c->doc);
}

static ig_status parse_doc(ctx *c, const ig_urdf_options *opt, ig_urdf_robot *out)
{
    static const char *const k_robot_used[] = {"link", "joint", NULL};
    static const char *const k_robot_ignored[] = {"material", "gazebo", "transmission", "ros2_control", NULL};
    c->robot_el = 0u;
    if (!name_is(c, 0u, "robot")) {
        return uerr(c, IG_E_FORMAT, 0u, "the root element must be <robot>");
    }
    ig_status st = check_no_xacro(c);
    if (st != IG_OK) {
        return st;
    }
    const ig_urdf_xml_element *rob = elem(c, 0u);
    for (uint32_t k = 0u; k < rob->n_attrs; k++) {
        const char *an = c->doc.attrs[rob->first_attr + k].name;
        if ((strcmp(an, "name") != 0) && (strcmp(an, "version") != 0) && (strcmp(an, "xmlns") != 0) &&
            (strncmp(an, "xmlns:", 6u) != 0)) {
            return uerr(c, IG_E_FORMAT, 0u, "unknown attribute '%s' (accepted: name, version, xmlns*)", an);
        }
    }
    const char *rname = NULL;
    st = required_attr(c, 0u, "name", &rname);
    if (st == IG_OK) {
        st = check_name_len(c, 0u, "robot", rname);
    }
    if (st == IG_OK) {
        st = check_children(c, 0u, k_robot_used, k_robot_ignored);
    }
    if (st != IG_OK) {
        return st;
    }
    uint32_t nl = 0u;
    uint32_t nj = 0u;
    for (uint32_t ch = rob->first_child; ch != NONE; ch = elem(c, ch)->next_sibling) {
        nl += name_is(c, ch, "link") ? 1u : 0u;
        nj += name_is(c, ch, "joint") ? 1u : 0u;
    }
    if (nl == 0u) {
        return uerr(c, IG_E_FORMAT, 0u, "no <link> in the robot");
    }
    c->links = calloc(nl, sizeof *c->links);
    c->joints = calloc((size_t)nj + 1u, sizeof *c->joints);
    c->sorted_links = calloc(nl, sizeof *c->sorted_links);
    const char **pn = calloc((size_t)nj + 1u, sizeof *pn);
    const char **cn = calloc((size_t)nj + 1u, sizeof *cn);
    if ((c->links == NULL) || (c->joints == NULL) || (c->sorted_links == NULL) || (pn == NULL) || (cn == NULL)) {
        free(pn);
        free(cn);
        return uerr(c, IG_E_IO, NONE, "out of memory");
    }
    for (uint32_t ch = rob->first_child; (ch != NONE) && (st == IG_OK); ch = elem(c, ch)->next_sibling) {
        if (name_is(c, ch, "link")) {
            st = parse_link(c, ch, &c->links[c->n_links]);
            c->n_links++;
        } else if (name_is(c, ch, "joint")) {
            st = parse_joint(c, ch, &c->joints[c->n_joints], &pn[c->n_joints], &cn[c->n_joints]);
            c->n_joints++;
        } else {
            /* ignored element */
        }
    }
    if (st == IG_OK) {
        st = check_unique_names(c);
    }
    uint32_t root = NONE;
    if (st == IG_OK) {
        st = link_tree(c, pn, cn, &root);
    }
    free(pn);
    free(cn);
    if (st != IG_OK) {
        return st;
    }
    mark_moving_below(c);
    uint32_t tip = NONE;
    if (opt->tip_link != NULL) {
        tip = find_link(c, opt->tip_link);
        if (tip == NONE) {
            return uerr(c, IG_E_ARG, 0u, "--tip: no link named '%.63s' in this robot", opt->tip_link);
        }
    } else {
        st = default_tip(c, root, &tip);
        if (st != IG_OK) {
            return st;
        }
    }
    return build(c, root, tip, opt, out);
}

ig_status ig_urdf_parse_mem(const char *text, size_t len, const char *file_label, const ig_urdf_options *opt,
                            ig_urdf_robot *out, ig_urdf_error *err)
{
    if (err == NULL) {
        return IG_E_ARG;
    }
    memset(err, 0, sizeof *err);
    set_str(err->file, sizeof err->file, (file_label != NULL) ? file_label : "(null)");
    if ((file_label == NULL) || (opt == NULL) || (out == NULL) || ((text == NULL) && (len > 0u))) {
        set_str(err->message, sizeof err->message, "NULL argument");
        return IG_E_ARG;
    }
    if (!is_identifier(opt->name, true)) {
        set_str(err->message, sizeof err->message,
                "--name must be a lower-case C identifier ([a-z_][a-z0-9_]*, at most 63 characters)");
        return IG_E_ARG;
    }
    if (opt->n_points > IG_MAX_POINTS) {
        (void)snprintf(err->message, sizeof err->message, "at most %u --point options", (unsigned)IG_MAX_POINTS);
        return IG_E_ARG;
    }
    ctx c;
    memset(&c, 0, sizeof c);
    c.file = file_label;
    c.err = err;
    uint32_t line = 0u;
    ig_status st = ig_urdf_xml_parse(text, len, &c.doc, &line, err->element, sizeof err->element, err->message,
                                     sizeof err->message);
    if (st != IG_OK) {
        err->line = line;
        return st;
    }
    /* build into a scratch copy: *out is written only on success */
    ig_urdf_robot *tmp = malloc(sizeof *tmp);
    if (tmp == NULL) {
        ctx_free(&c);
        return uerr(&c, IG_E_IO, NONE, "out of memory");
    }
    st = parse_doc(&c, opt, tmp);
    ctx_free(&c);
    if (st == IG_OK) {
        /* desc points into the struct: re-point after the copy */
        *out = *tmp;
        out->desc.name = out->name;
        out->desc.source = out->source;
        for (uint8_t k = 0u; k < out->desc.n_joints; k++) {
            out->desc.joints[k].name = out->joint_names[k];
        }
        for (uint8_t k = 0u; k < out->desc.n_points; k++) {
            out->desc.points[k].name = out->point_names[k];
        }
        for (uint8_t k = 0u; k < out->n_capsules; k++) {
            out->capsules[k].name = out->capsule_names[k];
        }
    }
    free(tmp);
    return st;
}

ig_status ig_urdf_load_file(const char *path, const ig_urdf_options *opt, ig_urdf_robot *out, ig_urdf_error *err)
{
    if (err == NULL) {
        return IG_E_ARG;
    }
    memset(err, 0, sizeof *err);
    if (path == NULL) {
        set_str(err->message, sizeof err->message, "NULL path");
        return IG_E_ARG;
    }
    set_str(err->file, sizeof err->file, path);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        (void)snprintf(err->message, sizeof err->message, "cannot open the file");
        return IG_E_IO;
    }
    char *buf = malloc((size_t)IG_URDF_MAX_BYTES + 1u);
    if (buf == NULL) {
        (void)fclose(f);
        set_str(err->message, sizeof err->message, "out of memory");
        return IG_E_IO;
    }
    const size_t n = fread(buf, 1u, (size_t)IG_URDF_MAX_BYTES + 1u, f);
    const bool read_error = ferror(f) != 0;
    (void)fclose(f);
    if (read_error) {
        free(buf);
        set_str(err->message, sizeof err->message, "read error");
        return IG_E_IO;
    }
    if (n > (size_t)IG_URDF_MAX_BYTES) {
        free(buf);
        (void)snprintf(err->message, sizeof err->message, "file larger than %u bytes", (unsigned)IG_URDF_MAX_BYTES);
        return IG_E_RANGE;
    }
    const ig_status st = ig_urdf_parse_mem(buf, n, path, opt, out, err);
    free(buf);
    return st;
}
