/* Types and declarations of ig_rbd_reflect for one precision; included
 * twice by ig_rbd_reflect.h. No include guard on purpose. */

/* A surface turned into the model's aligned link frames (init time). */
typedef struct {
    uint8_t n_capsules;
    uint8_t n_joints;
    uint8_t link[IG_MAX_CAPSULES];            /* joint index (flange capsules: the last joint) */
    IG_TMPL_REAL a_m[IG_MAX_CAPSULES][3];     /* ends in the aligned link frame */
    IG_TMPL_REAL b_m[IG_MAX_CAPSULES][3];
    IG_TMPL_REAL radius_m[IG_MAX_CAPSULES];
    IG_TMPL_REAL accel_max[IG_MAX_JOINTS];    /* joint acceleration limits (0 beyond n_joints) */
    const char *name[IG_MAX_CAPSULES];        /* for reports ("link3" when from the skeleton) */
    bool from_skeleton;                        /* the default surface (no description given) */
} IG_TMPL_SFX(ig_rbd_surface);

/* The twist of every link for one joint velocity: the velocity of any
 * point p (base frame) of link k is w[k] x p + n[k]. */
typedef struct {
    IG_TMPL_REAL w[IG_MAX_JOINTS][3];
    IG_TMPL_REAL n[IG_MAX_JOINTS][3];
} IG_TMPL_SFX(ig_rbd_twists);

/* Builds the surface of robot d from sd, or the default along the
 * skeleton when sd is NULL (ig_surface.h). Validates: d accepted by
 * ig_rbd_model_init (checked here again), 1..IG_MAX_CAPSULES capsules,
 * each link < n_joints or IG_LINK_FLANGE, finite ends, 0 <= radius <= 1 m,
 * accelerations finite and > 0 for every joint. Returns IG_OK, IG_E_ARG
 * (NULL), IG_E_NONFINITE or IG_E_CONFIG; *sf written only on IG_OK. */
ig_status IG_TMPL_SFX(ig_rbd_surface_init)(IG_TMPL_SFX(ig_rbd_surface) *sf, const ig_robot_desc *d,
                                           const ig_surface_desc *sd_or_NULL);

/* u^T A u with A stored as xx yy zz xy xz yz. */
IG_TMPL_REAL IG_TMPL_SFX(ig_rbd_quad_form)(const IG_TMPL_REAL a[6], const IG_TMPL_REAL u[3]);

/* The reflected mass for a quadratic form q = u^T Lambda_v^-1 u (1/kg):
 * 1/q, heavy side: float shrinks q by IG_RBD_REFLECT_MARGIN_REL and
 * IG_RBD_FLOAT_ABS_MARGIN_PER_KG; q floored at 1/IG_RBD_MASS_CAP_KG (NaN:
 * the cap). */
IG_TMPL_REAL IG_TMPL_SFX(ig_rbd_mass_from_quad)(IG_TMPL_REAL q);

/* The heaviest reflected mass over the directions of the plane arc between
 * unit vectors u1 and u2 (the shorter arc: the directions a linear
 * transition from one velocity to the other passes through), given
 * Lambda_v^-1 (xx yy zz xy xz yz); the minimum of the form on the arc in
 * closed form (the smaller eigenvalue of the 2x2 form in the plane, if its
 * eigenvector lies inside the arc). *m_u1, *m_u2: the masses along u1 and
 * u2 alone. Every mass through ig_rbd_mass_from_quad (heavy side). */
IG_TMPL_REAL IG_TMPL_SFX(ig_rbd_arc_masses)(const IG_TMPL_REAL lambda_inv[6], const IG_TMPL_REAL u1[3],
                                            const IG_TMPL_REAL u2[3], IG_TMPL_REAL *m_u1, IG_TMPL_REAL *m_u2);

/* va = J_v dq_a and vb = J_v dq_b of named point p in one pass (the same
 * sums in the same order as ig_rbd_point_velocity, so the same values). An
 * invalid state or point: IG_ASSERT fails, zeros. */
void IG_TMPL_SFX(ig_rbd_point_velocities)(const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t p, const IG_TMPL_REAL dq_a[],
                                          const IG_TMPL_REAL dq_b[], IG_TMPL_REAL va[3], IG_TMPL_REAL vb[3]);

/* The twists of links 0..n_joints-1 for dq (rad/s, m/s for prismatic
 * joints); entries beyond n_joints zero. Needs a valid state (else zeros
 * and IG_ASSERT fails). O(n). */
void IG_TMPL_SFX(ig_rbd_link_twists)(const IG_TMPL_SFX(ig_rbd_model) *m, const IG_TMPL_SFX(ig_rbd_state) *s,
                                     const IG_TMPL_REAL dq[], IG_TMPL_SFX(ig_rbd_twists) *t);

/* The ends of capsule c in the base frame at the state's configuration. */
void IG_TMPL_SFX(ig_rbd_capsule_ends)(const IG_TMPL_SFX(ig_rbd_surface) *sf, const IG_TMPL_SFX(ig_rbd_state) *s,
                                      uint8_t c, IG_TMPL_REAL a[3], IG_TMPL_REAL b[3]);

/* An upper bound on the speed of every point of capsule c's surface for
 * the twists t: the velocity along the segment is affine, so its norm is
 * largest at an end; a point at distance <= r from the axis adds at most
 * |w| r. Float: inflated by IG_RBD_REFLECT_MARGIN_REL. *fast_end (may be
 * NULL): 0 if end a is the faster, 1 if end b. a, b: the capsule's ends
 * (ig_rbd_capsule_ends). */
IG_TMPL_REAL IG_TMPL_SFX(ig_rbd_capsule_speed_bound)(const IG_TMPL_SFX(ig_rbd_surface) *sf, uint8_t c,
                                                     const IG_TMPL_REAL a[3], const IG_TMPL_REAL b[3],
                                                     const IG_TMPL_SFX(ig_rbd_twists) *t, uint8_t *fast_end);

/* The speed bounds of capsule c for two twists at once (the measured and
 * the commanded motion), with the same bound as ig_rbd_capsule_speed_bound
 * (the ends computed once; one square root per twist; |w| of each link
 * given: ig_rbd_twist_norms). *fast_end_b: the faster end for twists b. */
void IG_TMPL_SFX(ig_rbd_capsule_speed_bounds)(const IG_TMPL_SFX(ig_rbd_surface) *sf,
                                              const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t c,
                                              const IG_TMPL_SFX(ig_rbd_twists) *ta, const IG_TMPL_REAL wn_a[],
                                              const IG_TMPL_SFX(ig_rbd_twists) *tb, const IG_TMPL_REAL wn_b[],
                                              IG_TMPL_REAL *speed_a, IG_TMPL_REAL *speed_b, uint8_t *fast_end_b);

/* |w| of every link's twist (zeros beyond n_joints). */
void IG_TMPL_SFX(ig_rbd_twist_norms)(const IG_TMPL_SFX(ig_rbd_twists) *t, IG_TMPL_REAL wn[IG_MAX_JOINTS]);

/* root_e[k] >= sqrt(E_k(dq)) for every link k < n_joints: E_k = the least
 * dq'^T M dq' over joint velocities dq' equal to dq on joints 0..k, which
 * bounds m_u |v|^2 for every point of link k (Cauchy-Schwarz, see above).
 * Float: inflated by IG_RBD_REFLECT_MARGIN_REL. Entries beyond n_joints
 * zero. Needs a valid state (else zeros and IG_ASSERT fails). */
void IG_TMPL_SFX(ig_rbd_link_energy_roots)(const IG_TMPL_SFX(ig_rbd_state) *s, const IG_TMPL_REAL dq[],
                                           IG_TMPL_REAL root_e[IG_MAX_JOINTS]);

/* root_e[k] >= sqrt(E_k(delta)) for every delta with |delta_j| <=
 * accel_max_j * window_s: the energy root a change of joint velocity
 * within the window can add (sqrt(E_k) is a norm, so sqrt(E_k(dq + delta))
 * <= sqrt(E_k(dq)) + root_e[k]). Bounded by |U| (elementwise) times the
 * box half-widths. Float: inflated. */
void IG_TMPL_SFX(ig_rbd_accel_energy_roots)(const IG_TMPL_SFX(ig_rbd_surface) *sf,
                                            const IG_TMPL_SFX(ig_rbd_state) *s, IG_TMPL_REAL window_s,
                                            IG_TMPL_REAL root_e[IG_MAX_JOINTS]);
