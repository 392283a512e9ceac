/* Types and declarations of ig_rbd for one precision; included twice by
 * ig_rbd.h. Expects IG_TMPL_REAL (float/double) and IG_TMPL_SFX(name).
 * No include guard on purpose. */

/* A model: a description turned into the precomputed form one evaluation
 * needs, plus the current payload. Fields are private to ig_rbd.c except
 * `desc` and the counts; build it with ig_rbd_model_init.
 *
 * Internally every link frame is re-oriented at init so that its joint axis
 * is the local z axis ("axis-aligned frame": same origin, rotated by a
 * constant); the fixed transforms, centres of mass, inertias and point
 * offsets are re-expressed in those frames once, so one cycle needs no
 * trigonometry of constants and only rotations about z. Where a fixed
 * rotation is a signed permutation (joint frames turned by multiples of
 * 90 degrees, as in every shipped arm) it is stored exactly as one and a
 * cycle applies it by re-indexing (no products); any other rotation takes
 * the general 3x3 path. The mass matrix is built from each link's inertia
 * about its joint origin (precomputed) by the composite rigid body
 * algorithm in the link frames. */
typedef struct {
    const ig_robot_desc *desc;
    uint8_t n_joints;
    uint8_t n_points;
    bool has_payload;
    bool joint_is_prismatic[IG_MAX_JOINTS];
    IG_TMPL_REAL fixed_rot[IG_MAX_JOINTS][9];  /* aligned parent -> aligned child at q = 0, row-major */
    IG_TMPL_REAL fixed_pos_m[IG_MAX_JOINTS][3];
    bool fixed_is_perm[IG_MAX_JOINTS];             /* fixed_rot is exactly a signed permutation */
    uint8_t perm_col[IG_MAX_JOINTS][3];            /* column c of fixed_rot: its nonzero row */
    IG_TMPL_REAL perm_col_sign[IG_MAX_JOINTS][3];  /* and that entry (+1 or -1) */
    uint8_t perm_row[IG_MAX_JOINTS][3];            /* row a of fixed_rot: its nonzero column */
    IG_TMPL_REAL perm_row_sign[IG_MAX_JOINTS][3];  /* and that entry (+1 or -1) */
    uint8_t perm_sym_src[IG_MAX_JOINTS][6];        /* F S F^T of a symmetric S (xx yy zz xy xz yz): */
    IG_TMPL_REAL perm_sym_sign[IG_MAX_JOINTS][6];  /* entry e = sign[e] * S[src[e]] */
    IG_TMPL_REAL link_mass_kg[IG_MAX_JOINTS];      /* the last link includes tool + payload */
    IG_TMPL_REAL link_com_m[IG_MAX_JOINTS][3];     /* in the aligned link frame */
    IG_TMPL_REAL link_inertia_kgm2[IG_MAX_JOINTS][6]; /* about the COM, aligned frame, xx yy zz xy xz yz */
    IG_TMPL_REAL link_inertia_o_kgm2[IG_MAX_JOINTS][6]; /* about the joint origin o_i, aligned frame */
    IG_TMPL_REAL link_moment_kgm[IG_MAX_JOINTS][3];     /* first moment m * com about o_i, aligned frame */
    IG_TMPL_REAL rotor_inertia_kgm2[IG_MAX_JOINTS];
    IG_TMPL_REAL pos_min[IG_MAX_JOINTS];
    IG_TMPL_REAL pos_max[IG_MAX_JOINTS];
    uint8_t point_link[IG_MAX_POINTS];             /* joint index (flange points: the last joint) */
    IG_TMPL_REAL point_offset_m[IG_MAX_POINTS][3]; /* in the aligned link frame */
    IG_TMPL_REAL flange_rot[9];                    /* aligned last link -> flange, row-major */
    IG_TMPL_REAL flange_pos_m[3];
    ig_inertial payload;                           /* as set, in the flange frame (double) */
} IG_TMPL_SFX(ig_rbd_model);

/* One evaluation at a configuration q (written by ig_rbd_update). All
 * positions and directions are in the base frame; matrices row-major. */
typedef struct {
    bool valid;          /* true only after an ig_rbd_update that returned IG_OK */
    uint8_t n_joints;
    uint8_t n_points;
    uint8_t point_link[IG_MAX_POINTS];         /* joint index whose link carries each point */
    IG_TMPL_REAL link_pos_m[IG_MAX_JOINTS][3]; /* origin of each link frame (on its joint axis) */
    IG_TMPL_REAL link_rot[IG_MAX_JOINTS][9];   /* rotation of each axis-aligned link frame
                                                  (third column = the joint axis) */
    IG_TMPL_REAL joint_axis[IG_MAX_JOINTS][3]; /* unit joint axis */
    IG_TMPL_REAL flange_pos_m[3];              /* flange frame origin */
    IG_TMPL_REAL point_pos_m[IG_MAX_POINTS][3];
    IG_TMPL_REAL point_jv[IG_MAX_POINTS][3][IG_MAX_JOINTS]; /* d(point_pos)/dq, m/rad or m/m;
                                                               0 for joints beyond the point */
    IG_TMPL_REAL mass_matrix[IG_MAX_JOINTS][IG_MAX_JOINTS]; /* M(q) incl. rotor inertia, full */
    IG_TMPL_REAL chol_u[IG_MAX_JOINTS][IG_MAX_JOINTS];      /* M = U U^T, U upper triangular
                                                               (factored from the last joint) */
    IG_TMPL_REAL lambda_inv[IG_MAX_POINTS][6];  /* J_v M^-1 J_v^T, 1/kg: xx yy zz xy xz yz */
} IG_TMPL_SFX(ig_rbd_state);

/* Builds a model from a description, with no payload (the fixed tool of the
 * description is included). Validates the description: non-NULL, 1..7
 * joints, 1..4 points, known joint types, every number finite, masses >= 0
 * with a positive total, physical inertia tensors (positive semi-definite
 * and satisfying the triangle inequality, to 1e-9 kg m^2 + 1e-6 of the
 * trace), unit axes (to 1e-3; renormalised), pos_min < pos_max, vel_max > 0,
 * rotor inertia >= 0, radius > 0, point links < n_joints or IG_LINK_FLANGE.
 * Returns IG_OK, IG_E_ARG (NULL), IG_E_NONFINITE, or IG_E_CONFIG (anything
 * else); *m is written only on IG_OK. Uses double internally (init time).
 * The model keeps a pointer to d (for ig_rbd_set_payload): d must outlive it
 * (the shipped descriptions are static). */
ig_status IG_TMPL_SFX(ig_rbd_model_init)(IG_TMPL_SFX(ig_rbd_model) *m, const ig_robot_desc *d);

/* Sets (replaces) the payload: a rigid body fixed to the flange, given in
 * the flange frame; NULL removes it. Validated like a link inertial, mass
 * 0..IG_RBD_PAYLOAD_MAX_KG. Returns IG_OK, IG_E_ARG (m NULL or not
 * initialised), IG_E_NONFINITE or IG_E_RANGE; the model is unchanged on
 * error. A heavier payload never lowers any reflected mass (tested). */
ig_status IG_TMPL_SFX(ig_rbd_set_payload)(IG_TMPL_SFX(ig_rbd_model) *m, const ig_inertial *payload_or_NULL);

/* One evaluation at joint positions q[0..n_joints-1] (rad or m): forward
 * kinematics of every link, the flange and every monitored point, each
 * point's linear Jacobian, M(q) by the composite rigid body algorithm plus
 * the rotor inertias, its Cholesky factor (M = U U^T), and Lambda_v^-1 per
 * point.
 * Fixed cost: every loop runs over the model's joint and point counts only.
 * Returns IG_OK; IG_E_ARG (NULL), IG_E_NONFINITE (a q not finite),
 * IG_E_RANGE (a q outside [pos_min, pos_max]) - these before any work;
 * IG_E_NOT_PD when a Cholesky pivot is not above 1e-5 (float) / 1e-12
 * (double) of its diagonal entry (M numerically not positive definite: a
 * description error). On any error s->valid is false and the queries below
 * return their heavy-side fallback. */
ig_status IG_TMPL_SFX(ig_rbd_update)(const IG_TMPL_SFX(ig_rbd_model) *m, const IG_TMPL_REAL q[],
                                     IG_TMPL_SFX(ig_rbd_state) *s);

/* v = J_v(point) dq (m/s), dq[0..n_joints-1] in rad/s or m/s (the caller
 * validates dq). A point index >= n_points or an invalid state is a
 * programming error: IG_ASSERT fails (the monitor stops) and v is zero. */
void IG_TMPL_SFX(ig_rbd_point_velocity)(const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t point,
                                        const IG_TMPL_REAL dq[], IG_TMPL_REAL v_m_s[3]);

/* Reflected mass of the point along u (kg): 1 / (u^T Lambda_v^-1 u) with u
 * normalised here (any non-zero length). Heavy side: the quadratic form is
 * floored at 1/IG_RBD_MASS_CAP_KG (result <= the cap); the float version
 * also applies the float margins (never lighter than the double value).
 * A zero, tiny (|u| < 1e-9) or non-finite u returns IG_RBD_MASS_CAP_KG (no
 * direction known: assume the heaviest). A bad point index or an invalid
 * state: IG_ASSERT fails and the cap is returned. */
IG_TMPL_REAL IG_TMPL_SFX(ig_rbd_reflected_mass_along)(const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t point,
                                                      const IG_TMPL_REAL u[3]);

/* The full reflected mass matrix M_c = (J_v M^-1 J_v^T)^-1 (eq. 3), kg,
 * row-major 3x3, symmetric. Computed from the eigen-decomposition of
 * Lambda_v^-1 (Jacobi rotations, fixed count) with each eigenvalue floored
 * at 1/IG_RBD_MASS_CAP_KG (float: also the float margins), so M_c is finite
 * and, in every direction where it is not capped, equals the exact inverse.
 * Not needed per cycle (ig_rbd_reflected_mass_along is the hot path); its
 * cost is bounded (8 sweeps) but rotations already converged are skipped.
 * Returns IG_OK, IG_E_ARG (NULL, bad point, invalid state). */
ig_status IG_TMPL_SFX(ig_rbd_reflected_mass_matrix)(const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t point,
                                                    IG_TMPL_REAL mc[9]);

/* The eigenvalues of M_c in ascending order (kg, each capped as above) and
 * the matching unit eigenvectors as the columns of vec (row-major 3x3).
 * Returns IG_OK, IG_E_ARG (NULL, bad point, invalid state). */
ig_status IG_TMPL_SFX(ig_rbd_reflected_mass_eig)(const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t point,
                                                 IG_TMPL_REAL eig_kg[3], IG_TMPL_REAL vec[9]);

/* The largest reflected mass of the point over all directions (kg), i.e.
 * 1 / lambda_min(Lambda_v^-1). lambda_min is found by Newton's method on the
 * characteristic cubic from 0, a fixed 18 steps; in exact arithmetic the
 * iterates rise monotonically toward lambda_min and never pass it (the cubic
 * is concave and increasing below its smallest root), and each step at
 * least cuts the distance to it by 1/3 (worst: a triple root), so 18 steps
 * leave it within 6.8e-4 relative (proof at NEWTON_STEPS in ig_rbd.c). Because rounding can
 * break that argument for (nearly) rank-deficient matrices, the estimate is
 * shrunk (float margins; 1e-9 relative in double) and accepted only if
 * Lambda_v^-1 - x I is verified positive definite by an LDL^T whose pivots
 * exceed 8 eps trace; otherwise the cap is returned. So the result is never
 * below the true worst-direction mass, capped as
 * ig_rbd_reflected_mass_along. How much heavier: in double at most 6.8e-4
 * relative plus the 1e-9 shrink (tests/unit/test_rbd_worst_steps.c, at
 * triple, double and random smallest eigenvalues); in float the margins,
 * and where the eigenvalues nearly coincide the rounding of the cubic's
 * coefficients (about FLT_EPSILON^(1/3) relative and more: measured up to
 * several times heavier, or the cap, for nearly isotropic matrices) -
 * always on the heavy side. Fixed cost. Bad point or invalid state:
 * IG_ASSERT fails and the cap is returned. */
IG_TMPL_REAL IG_TMPL_SFX(ig_rbd_worst_reflected_mass)(const IG_TMPL_SFX(ig_rbd_state) *s, uint8_t point);
