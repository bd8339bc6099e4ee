/*
 * dmm.h - the dynamic muscle model core: public runtime API.
 *
 * A muscle is a plane truss of fibre bundles, tendon sheaths and tendons
 * whose quadrilateral panels keep their volume through Lagrange multipliers
 * (SPEC.md sections 1-7).  The core advances it in time one step per call.
 *
 * Ownership (nothing is allocated, nothing is global):
 *   dmm_model     topology and derived constants; read-only, may live in
 *                 flash (generated tables) or be built on the host from files
 *                 with dmm_build() (dmm_build.h).
 *   dmm_settings  how it is stepped (time step, integrator, Newton count).
 *   dmm_inputs    what changes from step to step (activation, driven
 *                 displacements, loads); the caller's, read during a step.
 *   dmm_instance  one simulated muscle: settings and the constants derived
 *                 from them, and pointers into caller-owned storage
 *                 (dmm_storage): the state that persists between steps, the
 *                 scratch a step uses and may share with other instances,
 *                 and the index tables.  Their sizes come from
 *                 dmm_state_len(), dmm_work_len() and dmm_index_len().
 * Several instances, of the same or of different models, run side by side;
 * instances stepped one after another may share one work array.
 *
 * Units: mm, N, s, tonne (1 N = 1 t mm/s^2); stresses N/mm^2.
 * Precision: single (float) throughout; no double anywhere in the core.
 */
#ifndef DMM_H
#define DMM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Results                                                             */
/* ------------------------------------------------------------------ */

/* Was the call valid and did it do its job?  0 = yes. */
typedef enum {
    DMM_OK = 0,
    DMM_ERR_ARGUMENT,   /* NULL pointer, bad configuration value, or an
                           activation that is not finite or outside [0, 1] */
    DMM_ERR_MODEL,      /* the model fails dmm_model_check() */
    DMM_ERR_MEMORY,     /* caller storage shorter than dmm_*_len() */
    DMM_ERR_STEP_FAILED, /* the step ran but did not succeed: see
                           dmm_instance.info.outcome; state not committed */
    DMM_ERR_LATCHED     /* tick API (dmm_tick.h): a latched fault, until a
                           reset; one status enum for every layer */
} dmm_status;

/* What the last step concluded (dmm_instance.info.outcome). */
typedef enum {
    DMM_CONVERGED = 0,   /* residual and constraint within tolerance */
    DMM_INACCURATE,      /* within 10x tolerance: committed, but flagged */
    DMM_NOT_CONVERGED,   /* beyond 10x tolerance: committed after a fixed
                            count (real-time iteration), not after
                            converging Newton */
    DMM_SINGULAR,        /* a Jacobian pivot failed the scaled test */
    DMM_NONFINITE,       /* a NaN or Inf appeared in an iterate */
    DMM_COLLAPSED,       /* a bar length, panel edge or panel sine reached
                            zero (or the pinnation angle 90 degrees) */
    DMM_DIVERGED         /* a fixed count ended beyond the divergence bound
                            (DMM_DIVERGE_RESIDUAL, DMM_DIVERGE_CONSTRAINT):
                            not committed */
} dmm_outcome;

/* ------------------------------------------------------------------ */
/* Model (read-only at run time)                                       */
/* ------------------------------------------------------------------ */

typedef enum {
    DMM_BAR_FIBRE = 1,  /* active fibre bundle, A = pi D^2 / 4 */
    DMM_BAR_SHEATH = 2, /* tendon sheath (aponeurosis), A = D h */
    DMM_BAR_TENDON = 3  /* tendon, A = D h */
} dmm_bar_type;

/* The law of a sheath or tendon (SPEC.md s. 3). */
typedef enum {
    DMM_LAW_LINEAR = 0, /* N = E A e / l0, in tension and compression */
    DMM_LAW_TOE = 1     /* tension only: exponential toe up to the toe
                           strain, then linear; value and slope continuous */
} dmm_bar_law;

/* The fibres' passive law (SPEC.md s. 3). */
typedef enum {
    DMM_PASSIVE_THESIS = 0,      /* the formula, slightly negative below 1 */
    DMM_PASSIVE_TENSION_ONLY = 1 /* max(0, the formula) */
} dmm_passive;

/* How the activation follows the excitation (SPEC.md s. 6a). */
typedef enum {
    DMM_ACT_DIRECT = 0,     /* a = e */
    DMM_ACT_FIRST_ORDER = 1 /* da/dt = (e - a) / tau(e, a) (Thelen 2003) */
} dmm_act_dynamics;

typedef enum {
    DMM_FL_PARABOLA = 0, /* thesis ch. 7.3 (Woittiez), the default */
    DMM_FL_PIECEWISE = 1 /* thesis appendix A listing */
} dmm_force_length;

/* Layout version of dmm_model and its element structs: generated model
 * tables check it and refuse to compile against another. */
#define DMM_MODEL_FORMAT 4

/* The divergence bound of the real-time iteration (SPEC.md s. 7): after
 * its fixed count a step is refused when a panel's volume is off by more
 * than DMM_DIVERGE_CONSTRAINT, or when its residual exceeds
 * DMM_DIVERGE_RESIDUAL times the model's force scale (the largest fibre
 * force or 1 % strain of a tendon) and is not below where the step's
 * iterations started (they did not bring it down).  An input that jumps (a
 * muscle-tendon length 5 % off from one tick to the next) starts a step
 * far beyond the bound; iterations that bring it down are going the right
 * way, and the next steps go on from them.  Neither is reached by an
 * iterate that the next steps bring back (the worst measured on the
 * benchmark inputs: 1.9 force scales and 0.12 of volume, a random
 * activation every tick; docs/model.md), and both are by a run that runs
 * away. */
#define DMM_DIVERGE_RESIDUAL 10.0f
#define DMM_DIVERGE_CONSTRAINT 0.5f

/* After a refused step, a fixed count's next step limits its moves to
 * half the move the refused step's first iteration made (so each refusal
 * in a row at least halves the limit, and the retry is shorter even where
 * that move was well within max_step), never below max_step / 2^this, and
 * is back to max_step once a step commits: the retry of a refused step
 * with a shorter correction, at the same cost. */
#define DMM_RETRY_HALVINGS 16u

/* How the laws are applied (dmm_instance.laws), flags: DMM_LAWS_FV the
 * force-velocity law (f_V = 1 without it: velocity dependence off, or
 * static); DMM_LAWS_KINKS the fixed schedules' slopes beyond the laws'
 * kinks (core/dmm_law.h: DMM_FV_KINK_SLOPE, DMM_FL_KINK_SLOPE,
 * DMM_TOE_KINK_SLOPE) instead of 0; DMM_LAWS_PROJECT the fixed
 * schedules' force-velocity projection (core/dmm_bar.h), DMM_LAWS_PREDICT
 * their first iteration's prediction (core/dmm_newton.c).  Set by
 * dmm_init from the settings (the last three with a fixed count, the
 * prediction only for dt <= DMM_FV_PREDICT_MAX_DT); a test or an
 * experiment may clear one after init to measure what it does.
 * DMM_LAWS_SLACK, with DMM_LAWS_KINKS, only in dmm_reset_equilibrium's
 * static solve: a clipped tension-only passive fibre's slope
 * DMM_PASSIVE_SLACK_SLOPE instead of 0 (core/dmm_law.h). */
typedef enum {
    DMM_LAWS_FV = 1,
    DMM_LAWS_KINKS = 2,
    DMM_LAWS_PROJECT = 4,
    DMM_LAWS_PREDICT = 8,
    DMM_LAWS_SLACK = 16
} dmm_laws_flag;

/* How a fixed-schedule iteration evaluates each fibre's force-velocity
 * law (dmm_instance.fv_mode; core/dmm_bar.h): DMM_FVP_OFF the law at the
 * iterate (host convergence, outputs); DMM_FVP_START the same, keeping
 * the point and slope (a first iteration without the prediction, a
 * Broyden one before an iteration that projects); DMM_FVP_CHORD and
 * DMM_FVP_NEWTON project the iterate onto the law along the last
 * iteration's linear model, with that model's slope (chord) or the
 * projected point's (exact Newton); DMM_FVP_PREDICT (a step's first
 * iteration, exact Newton) takes the fibre about the point of the law
 * that keeps its active force through a change of activation. */
typedef enum {
    DMM_FVP_OFF = 0,
    DMM_FVP_START = 1,
    DMM_FVP_CHORD = 2,
    DMM_FVP_NEWTON = 3,
    DMM_FVP_PREDICT = 4
} dmm_fvp_mode;

/* Unknown index of a DOF that is not an unknown (supported or driven). */
#define DMM_FIXED (-1)

typedef struct {
    uint16_t node[2];  /* node i, node j (0-based) */
    int16_t unk[4];    /* unknown index of u_ix, u_iy, u_jx, u_jy or DMM_FIXED */
    uint8_t type;      /* dmm_bar_type */
    uint8_t law;       /* sheath/tendon: dmm_bar_law; fibre: dmm_passive */
    float d0[2];       /* reference vector X_j - X_i (mm) */
    float len0;        /* reference length |d0| (mm) */
    float stiff;       /* sheath/tendon: E A / len0 (N/mm); fibre: sigma_max A (N) */
    float inv_lopt;    /* fibre: 1 / l_opt (1/mm); 0 otherwise */
    float inv_vmax;    /* fibre: 1 / (vmax l_opt) (s/mm); 0 otherwise */
    float toe;         /* toe law: elongation at the toe strain, e_t l0
                          (mm); 0 otherwise */
} dmm_bar;

/* An external load: FORCE.DAT's line (SPEC.md s. 1, 6a). */
typedef struct {
    uint16_t dof;      /* 2 node + dir (0-based) */
    float magnitude;   /* N, the constant value (held when no input) */
} dmm_load;

typedef struct {
    uint16_t node[4];  /* n1..n4: fibres n1-n2, n3-n4; sheaths n1-n3, n2-n4 */
    int16_t unk[8];    /* unknown index of x1,y1,..,x4,y4 or DMM_FIXED */
    int16_t lam;       /* unknown index of this panel's multiplier */
    float vol0;        /* reference volume V(0) (mm^3) */
    float orient;      /* +1 or -1: sign of the reference mean sine */
} dmm_panel;

/* The LU written out for a dense Jacobian of n unknowns, n from 1 to 6
 * (core/dmm_lu_small.c): the same factors as the general loops, without
 * their bookkeeping, for 120 bytes (1 unknown) to 2.4 KiB (6) of code on
 * the Cortex-M4F at -O3 (1.7 KiB for appendix B's 5).  A
 * model uses it when its table points at the one of its size
 * (dmm_model.lu_small = &dmm_lu_small_5, say: dmmgen and dmm_build set
 * it), so an image links the code of the sizes its tables name and no
 * other (with -ffunction-sections -fdata-sections -Wl,--gc-sections; the
 * file's object is not pulled from the archive at all when no table
 * names one).  Its fields are the core's: a table only takes an address. */
#define DMM_LU_SMALL_TAG 0x4C55534Du /* "LUSM": what dmm_model_check wants */
typedef struct dmm_lu_small {
    uint32_t tag;  /* DMM_LU_SMALL_TAG */
    uint32_t n;    /* the unknowns it is for */
    uint32_t (*factor)(float *a, uint16_t *piv); /* dmm_lu_factor's result */
    void (*solve)(const float *lu, const uint16_t *piv, float *b);
} dmm_lu_small;
extern const dmm_lu_small dmm_lu_small_1, dmm_lu_small_2, dmm_lu_small_3,
    dmm_lu_small_4, dmm_lu_small_5, dmm_lu_small_6;

/* &dmm_lu_small_n for n from 1 to 6, else NULL (and NULL for every n when
 * the core is built with -DDMM_LU_SMALL=0).  For a model built at run time
 * (dmm_build); it links all six sizes. */
const dmm_lu_small *dmm_lu_small_for(uint32_t n);

/* Ways of storing and factoring the Jacobian. */
typedef enum {
    DMM_JAC_DENSE = 0, /* n x n row-major, dense LU with partial pivoting */
    DMM_JAC_BAND = 1   /* band storage, band LU with partial pivoting */
} dmm_jac_kind;

typedef struct {
    uint16_t n_nodes;
    uint16_t n_bars;
    uint16_t n_panels;
    uint16_t n_unknowns; /* free DOFs + panels */
    uint16_t origin;     /* origin node (0-based) */
    uint16_t insertion;  /* insertion node (0-based) */
    uint8_t force_length;  /* dmm_force_length */
    uint8_t act_dynamics;  /* dmm_act_dynamics */
    uint8_t jac_kind;      /* dmm_jac_kind */
    uint16_t band;         /* Jacobian half-bandwidth (band storage): the
                              structure is symmetric, so lower = upper */
    uint16_t n_driven;     /* DOFs driven in time (SPEC.md s. 6a) */
    uint16_t n_loads;      /* external loads (FORCE.DAT lines) */
    int16_t tendon;        /* the one tendon bar ending at the insertion,
                              or -1 (none, or more than one) */
    uint32_t jac_len;      /* floats of Jacobian storage */
    float muscle_len0;     /* reference insertion-origin x distance (mm) */
    float lambda0;         /* reference fibre length / optimum length */
    float force_scale;     /* N: scale of the residual tolerance */
    float tau_act;         /* activation time constant (s) */
    float tau_deact;       /* deactivation time constant (s) */
    const float *x0;       /* [2 n_nodes] reference coordinates (mm) */
    const int16_t *unk;    /* [2 n_nodes] unknown index of each DOF, or
                              DMM_FIXED (a supported or a driven DOF) */
    const uint16_t *driven;/* [n_driven] the driven DOFs (2 node + dir), in
                              the order of their inputs; NULL when none */
    const float *mass;     /* [n_nodes] lumped nodal mass (t) */
    const dmm_load *load;  /* [n_loads] in FORCE.DAT order; NULL when none */
    const dmm_bar *bar;    /* [n_bars] */
    const dmm_panel *panel;/* [n_panels] */
    const dmm_lu_small *lu_small; /* &dmm_lu_small_<n_unknowns>: the LU
                              written out for its size (a dense Jacobian of
                              at most 6 unknowns); NULL: the general loops */
} dmm_model;

/* Checks counts, indices and values of a model (a cheap, arithmetic-free
 * audit for tables of unknown origin).  Returns DMM_OK or DMM_ERR_MODEL. */
dmm_status dmm_model_check(const dmm_model *model);

/* ------------------------------------------------------------------ */
/* Settings and inputs                                                 */
/* ------------------------------------------------------------------ */

typedef enum {
    DMM_WILSON = 0,  /* Wilson-theta, solve at t + theta dt (the default) */
    DMM_NEWMARK = 1, /* Newmark (beta, gamma), solve at t + dt */
    DMM_VELOCITY = 2,/* no inertia, v = (u - u_t) / dt */
    DMM_STATIC = 3,  /* no inertia, v = 0, f_V = 1 */
    DMM_BDF2 = 4     /* BDF2, solve at t + dt, L-stable (backward Euler on
                        the first step after init or reset) */
} dmm_integrator;

/* How an instance is stepped: one struct for the host and the device (the
 * tick API embeds it).  The commit rule follows from iterations alone
 * (dmm_step): a fixed count commits every step whose iterate evaluates
 * (SPEC.md s. 7, real-time iteration), converging Newton only a converged
 * one. */
typedef struct {
    float dt;                /* time step (s), > 0 */
    float theta;             /* Wilson theta, >= 1 (1.4) */
    float beta;              /* Newmark beta, > 0 (0.25) */
    float gamma;             /* Newmark gamma, >= 0 (0.5) */
    uint8_t integrator;      /* dmm_integrator */
    uint8_t velocity_dependence; /* 1: apply f_V; 0: f_V = 1 */
    uint16_t iterations;     /* Newton iterations per step, exactly; 0 = to
                                convergence (with a backtracking line
                                search), at most max_iterations */
    uint16_t max_iterations; /* cap when iterations == 0 (0 -> 100) */
    float tol_residual;      /* N; 0 -> 1e-5 * model force_scale */
    float tol_constraint;    /* max |V/V0 - 1|; 0 -> 2e-6 */
    float max_step;          /* mm: largest displacement change of one
                                Newton update; 0 -> 0.1 x the mean bar
                                length (see docs/model.md) */
    uint32_t schedule;       /* a fixed count's schedule (SPEC.md s. 7):
                                what iteration k (0-based) does, in bits
                                2k and 2k + 1 (DMM_ITER_*); iterations past
                                DMM_SCHEDULE_LEN are exact Newton.  0:
                                exact Newton every iteration */
} dmm_settings;

/* What one iteration of a fixed count does (dmm_settings.schedule).
 * Every kind solves with the residual at the iterate, so the fixed point
 * is the converged solution whatever the schedule; they differ in the
 * matrix it is solved with.  Within the iterations that follow one
 * exact-Newton iteration, all are chord or all are Broyden, and the first
 * iteration of a step is exact Newton (the factors are scratch, not kept
 * from the step before). */
#define DMM_ITER_NEWTON 0u  /* assemble the exact Jacobian, factor it, solve */
#define DMM_ITER_CHORD 1u   /* solve with the last factorisation */
#define DMM_ITER_BROYDEN 2u /* solve with the last factorisation and the
                               Broyden ("good") rank-one updates of it made
                               by the iterations since, one more each */
#define DMM_SCHEDULE_LEN 16u   /* iterations a schedule describes */
#define DMM_BROYDEN_MAX 3u     /* Broyden updates of one factorisation */
/* The kind of iteration k of schedule sc. */
#define DMM_SCHEDULE_KIND(sc, k)                                               \
    ((k) < DMM_SCHEDULE_LEN ? (((uint32_t)(sc) >> (2u * (k))) & 3u) : DMM_ITER_NEWTON)

/* The bounds dmm_init (and so dmm_tick_init) holds every setting to: a
 * step of at least a microsecond (below that the integrators' 1/dt^2
 * leave float's range for a muscle's masses and stiffnesses: at
 * dt = 1e-19 every residual was NaN) and at most 10^7 s (a static
 * equilibrium's "step" is long on purpose: dmm_reset_equilibrium), Wilson's theta and Newmark's beta
 * and gamma well beyond any stable choice, up to 1000 fixed iterations
 * (10000 to convergence), tolerances and the step limit finite.  Outside
 * them: DMM_ERR_ARGUMENT, nothing set up. */
#define DMM_DT_MIN 1.0e-6f
#define DMM_DT_MAX 1.0e7f
#define DMM_THETA_MAX 10.0f
#define DMM_NEWMARK_MAX 10.0f     /* beta and gamma */
#define DMM_ITERATIONS_MAX 1000u
#define DMM_MAX_ITERATIONS_MAX 10000u
#define DMM_TOL_RESIDUAL_MAX 1.0e9f  /* N */
#define DMM_TOL_CONSTRAINT_MAX 0.5f
#define DMM_MAX_STEP_MAX 1.0e6f      /* mm */

/* The SPEC.md defaults for time step dt (converging Newton). */
dmm_settings dmm_settings_default(float dt);

/* What one step is given, at its end time t + dt.  A NULL array means
 * "as at the last step" (held). */
typedef struct {
    float excitation;  /* e(t + dt) in [0, 1]: the activation itself
                          unless the model has activation dynamics */
    const float *drive;/* [n_driven] displacement of each driven DOF (mm),
                          in model->driven order */
    const float *load; /* [n_loads] magnitude of each load (N), in
                          model->load order */
} dmm_inputs;

/* Caller-owned storage of one instance (sizes from the functions below). */
typedef struct {
    float *state;      /* dmm_state_len() floats: kept between steps */
    uint32_t state_len;
    float *work;       /* dmm_work_len() floats: scratch of one step */
    uint32_t work_len;
    uint16_t *index;   /* dmm_index_len() entries: pivots, DOF lists */
    uint32_t index_len;
} dmm_storage;

/* A dmm_storage initialiser for three arrays (not pointers) declared with
 * their lengths: static float st[NAME_STATE_LEN], wk[NAME_WORK_LEN];
 * static uint16_t ix[NAME_INDEX_LEN]; dmm_storage m = DMM_STORAGE(st, wk, ix); */
#define DMM_STORAGE(state, work, index)                                        \
    {(state), (uint32_t)(sizeof(state) / sizeof((state)[0])), (work),          \
     (uint32_t)(sizeof(work) / sizeof((work)[0])), (index),                    \
     (uint32_t)(sizeof(index) / sizeof((index)[0]))}

/* Floats of state, floats of scratch, and index entries that an instance
 * of the model needs (0 for a NULL model).  The generator writes them into
 * a model's header as NAME_STATE_LEN, NAME_WORK_LEN and NAME_INDEX_LEN. */
uint32_t dmm_state_len(const dmm_model *model);
uint32_t dmm_work_len(const dmm_model *model);
uint32_t dmm_index_len(const dmm_model *model);

/* ------------------------------------------------------------------ */
/* Instance                                                            */
/* ------------------------------------------------------------------ */

/* Values at the committed state, recomputed after every successful step.
 * They are double-buffered: read them through dmm_instance.out after each
 * step (the arrays swap), never through a pointer kept from before. */
typedef struct {
    float muscle_force;   /* N, positive when pulling insertion to origin */
    float muscle_length;  /* current / reference insertion-origin x distance */
    float fibre_length;   /* mean fibre length (mm); 0 without fibres */
    float fibre_velocity; /* mean fibre elongation rate (mm/s) */
    float fibre_length_norm;   /* mean l / l_opt */
    float fibre_velocity_norm; /* mean rate / (vmax l_opt) */
    float tendon_force;   /* model->tendon's axial force (N); 0 if none */
    float tendon_length;  /* its length (mm) */
    float tendon_strain;  /* (l - l0) / l0 */
    float constraint;     /* max |V/V0 - 1| over the panels */
    float *bar_force;     /* [n_bars] axial force, tension positive (N) */
    float *bar_length;    /* [n_bars] current length (mm) */
    float *bar_rate;      /* [n_bars] elongation rate (mm/s) */
    float *bar_length_norm; /* [n_bars] fibres: l / l_opt; others 0 */
    float *bar_rate_norm;   /* [n_bars] fibres: rate / (vmax l_opt); others 0 */
    float *panel_alpha;   /* [n_panels] pinnation angle asin(mean sine) (deg) */
    float *panel_volume;  /* [n_panels] V / V0 */
    float *reaction;      /* [n_driven] force the driver applies to each
                             driven DOF (N) */
} dmm_outputs;

/* What the last step did. */
typedef struct {
    uint8_t outcome;         /* dmm_outcome */
    uint16_t iterations;     /* Newton updates made */
    int16_t failed_unknown;  /* DMM_SINGULAR: the unknown whose pivot failed,
                                else -1 */
    float residual;          /* max |R| (N) at the solve point after the step */
    float start_residual;    /* max |R| (N) where a fixed count started */
    float constraint;        /* max |V/V0 - 1| at the solve point */
    uint32_t steps;          /* steps committed since init/reset */
    uint32_t failed_steps;   /* steps that failed since init/reset */
    uint16_t refused_run;    /* steps refused in a row, now */
    float drive_lag;         /* mm: after the last commit, the largest
                                |input - committed| of the driven DOFs (0:
                                every drive is its input; more after
                                refusals, dmm_instance.drive_frac) */
} dmm_step_info;

/* The integrator's coefficients (SPEC.md s. 6; core/dmm_integ.c): at the
 * solve point t + h, with du = u_s - u(t),
 *   v_s = c_v du + hv,  a_s = c_a du + ha,
 * where the history terms hv, ha of each free DOF are set once a step from
 * the committed state (kv_*, ka_* for Wilson and Newmark; bdf2 takes them
 * from the two last states); an input x at the solve point is
 * x(t) + w (x(t + dt) - x(t)). */
typedef struct {
    float h;              /* solve point offset (s): theta dt or dt */
    float w;              /* input weight at the solve point: h / dt */
    float c_v, kv_v, kv_a;/* hv = kv_v v + kv_a a */
    float c_a, ka_v, ka_a;/* ha = ka_v v + ka_a a */
} dmm_integ_coef;

typedef struct {
    const dmm_model *model;
    dmm_settings cfg;
    /* derived from cfg and the model at init */
    dmm_integ_coef ic;
    float tol_r, tol_g;   /* tolerances in use (N, -) */
    float max_step;       /* step limit in use (mm) */
    float step_limit;     /* the step's: max_step, less after refusals */
    float first_move;     /* mm: the largest displacement change the step's
                             first iteration made (its step limit until it
                             moves); after a refusal the next step's limit
                             is half of it (dmm_step.c, dmm_step_limit) */
    float drive_frac;     /* the part of the way from the committed drives to
                             the inputs' that a step on a fixed count takes:
                             1, halved by each refusal, doubled back by each
                             commit (dmm_step.c, dmm_step_drive_frac) */
    uint32_t jac_row;     /* Jacobian entry (r, c) is jac[r jac_row + c + jac_off] */
    uint32_t jac_off;
    uint8_t laws;         /* how the laws apply: dmm_laws_flag bits */
    uint8_t fv_mode;      /* the iteration's dmm_fvp_mode (scratch) */
    float fv_ratio;       /* the step's a_t / act, for DMM_FVP_PREDICT */
    uint8_t relaxed;      /* 1 from a reset at rest until a step commits:
                             the fibres carry no active force yet, whatever
                             the activation (core/dmm_newton.c) */
    /* state (dmm_storage.state): the committed state at time t ... */
    float t;              /* time of the committed state: steps x dt (s) */
    float activation;     /* a(t) */
    float excitation;     /* e(t) */
    float *u, *v, *a;     /* [2 n_nodes] displacement, velocity, accel. */
    float *up, *vp;       /* [2 n_nodes] u, v of the step before (bdf2) */
    float *lambda;        /* [n_panels] multipliers, thesis units N/mm^2 */
    float *drive;         /* [n_driven] driven displacements at t (mm) */
    float *load;          /* [n_loads] load magnitudes at t (N) */
    float *fs;            /* [2 n_nodes] load at the solve point (N) */
    /* ... and the candidate of the step under way, swapped in when it
       succeeds (lams is also the Newton iterate of the multipliers) */
    float *un, *vn, *an;  /* [2 n_nodes] */
    float *lams;          /* [n_panels] */
    dmm_outputs out;      /* published outputs */
    dmm_outputs next;     /* candidate outputs */
    /* ... and the solve-point iterate.  The increment dus from the
       committed state is the Newton unknown (velocities and accelerations
       are affine in it, so they resolve to ulps of the increment, not of
       u); us = u + dus and vs follow from it.  Kept with the state for
       the fixed DOFs' zeros, which no step writes */
    float *dus;           /* [2 n_nodes] */
    float *us, *vs;       /* [2 n_nodes] */
    float *fmass;         /* [n_free] each free DOF's lumped mass (t), set
                             at init */
    /* scratch (dmm_storage.work), written in a step before it is read */
    float *hv, *ha;       /* [2 n_nodes] history terms of the step, by the
                             free DOFs' order (hv[k] is free_dof[k]'s) */
    float *rc;            /* [n_driven] the constraints' share of the
                             reactions (outputs) */
    float *jac;           /* [model->jac_len] */
    float *rhs;           /* [n_unknowns] */
    float *dz;            /* [n_unknowns] Newton correction */
    float *fv_point;      /* [3 n_bars] a fibre's f_V linearisation of the
                             last iteration: r, f_V(r), slope (core/dmm_bar.h) */
    float *inv_diag;      /* [n_unknowns] 1 / U's diagonal (dmm_lu.h) */
    float jac_scale;      /* the assembled Jacobian's pivot scale: max |a_ii|
                             and |grad V| (scratch of an iteration) */
    float jac_kscale, jac_gscale; /* those two apart: max |a_ii| (N/mm),
                             max |grad V| (mm^2), the pivot test's second
                             look (core/dmm_lu.h, dmm_lu_units) */
    float *bro;           /* [(2 DMM_BROYDEN_MAX + 1) n_unknowns] Broyden
                             updates: the directions since the last
                             factorisation, then the update vectors */
    float bro_alpha[DMM_BROYDEN_MAX + 1u]; /* those directions' fractions */
    /* index tables (dmm_storage.index) */
    uint16_t *piv;        /* [n_unknowns] LU pivots (scratch) */
    uint16_t *free_dof;   /* [n_free] the free DOFs, in unknown order */
    uint16_t *free_unk;   /* [n_free] their unknowns, unk[free_dof[k]] */
    uint32_t n_free;
    uint16_t *reach;      /* [3 n_unknowns] where each LU step can find
                             nonzeros, from the Jacobian's sparsity
                             pattern (core/dmm_lu.h; set up by dmm_init) */
    dmm_step_info info;
} dmm_instance;

/* Wires an instance to its model, settings and storage and puts it at
 * rest (u = v = a = 0, lambda = 0, t = 0, activation = 0).
 * Returns DMM_OK, DMM_ERR_ARGUMENT (NULL, or a settings value out of
 * range: dt <= 0, theta < 1, beta <= 0, gamma < 0), DMM_ERR_MODEL or
 * DMM_ERR_MEMORY (an array shorter than its dmm_*_len()). */
dmm_status dmm_init(dmm_instance *inst, const dmm_model *model,
                    const dmm_settings *cfg, const dmm_storage *mem);

/* Back to rest at t = 0 with the given activation a(0) in [0, 1]. */
dmm_status dmm_reset(dmm_instance *inst, float activation);

/* Back to rest at t = 0 with the inputs at t = 0: a(0) = e(0) =
 * in->excitation, the loads in->load (NULL: the model's magnitudes), the
 * driven DOFs at in->drive (NULL: 0; the model is at rest in its
 * reference geometry only when they are 0). */
dmm_status dmm_reset_inputs(dmm_instance *inst, const dmm_inputs *in);

/* Advances from t to t + dt with the inputs at t + dt (SPEC.md s. 6a).
 * DMM_OK: committed (info.outcome says how well it converged), outputs
 * updated.  DMM_ERR_STEP_FAILED: state, time and outputs are those before
 * the call.  DMM_ERR_ARGUMENT: an input not finite or out of range
 * (activation outside [0, 1]); nothing done. */
dmm_status dmm_step_inputs(dmm_instance *inst, const dmm_inputs *in);

/* At t = 0 in the static equilibrium of the inputs in (activation,
 * driven displacements, loads), at rest (v = a = 0): solved to
 * convergence (static steps ramping the activation up in 10 parts, the
 * drives and loads applied from the first; where that finds none, again
 * from rest with the drives and loads in the same 10 parts: a load near
 * what the full activation holds), so that a muscle can start
 * active or at another length without a transient.  Costs far more than a
 * step: call it at start-up, not in a control period.  DMM_OK; or
 * DMM_ERR_STEP_FAILED (no equilibrium found: the instance is left at rest
 * as dmm_reset_inputs leaves it), DMM_ERR_ARGUMENT. */
dmm_status dmm_reset_equilibrium(dmm_instance *inst, const dmm_inputs *in);

/* dmm_step_inputs with the activation only (every other input held). */
dmm_status dmm_step(dmm_instance *inst, float activation);

/* The outputs of the muscle at rest in its reference geometry (no force,
 * reference lengths and angles) into o, whose arrays the caller provides
 * (sized as dmm_outputs'): what a controller shows when it has stopped
 * the muscle. */
void dmm_outputs_rest(const dmm_model *model, dmm_outputs *o);

/* Is the structure a mechanism?  Assembles and factors its rigidity
 * matrix at the committed state (each bar a spring of its axial stiffness,
 * the panel constraint gradients; no mass, stress or velocity terms) without
 * changing the state.  DMM_OK: rigid.  DMM_ERR_STEP_FAILED with
 * info.outcome DMM_SINGULAR and info.failed_unknown naming an unrestrained
 * unknown (see dmm_unknown_describe), or DMM_COLLAPSED. */
dmm_status dmm_probe_mechanism(dmm_instance *inst);

/* The gradient of panel k's volume (mm^2) with respect to its corners'
 * coordinates x1, y1, ..., x4, y4 at the reference configuration, as the
 * constraint rows use it.  0, or -1 for a panel out of range or one whose
 * reference does not evaluate.  (For the host's double-precision second
 * look at the mechanism probe, port/host/dmm_diag.c.) */
int dmm_panel_reference_gradient(const dmm_model *model, uint32_t k, float grad[8]);

/* Unknown index -> what it is: sets *node (0-based) and *dir (0 = x,
 * 1 = y) for a displacement DOF and returns 0; sets *node to the panel
 * (0-based) and returns 1 for a multiplier; returns -1 if out of range. */
int dmm_unknown_describe(const dmm_model *model, int unknown, int *node,
                         int *dir);

#ifdef __cplusplus
}
#endif

#endif /* DMM_H */
