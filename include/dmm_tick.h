/*
 * dmm_tick.h - the bare-metal tick API: one call per control period.
 *
 * A controller owns one dmm_tick per muscle (statically allocated, with the
 * storage sizes its generated model header gives), initialises it once from
 * a const model and a configuration, then calls dmm_tick_step() once per
 * period with that period's activation.  Every call does at most the same
 * work: a fixed number of Newton iterations, no allocation, no stdio, no
 * global state, so it is safe in an interrupt handler as long as each
 * instance is touched by one context at a time.
 *
 * The fault contract (docs/porting.md):
 *  - the call's validity (dmm_status) and what the step concluded
 *    (dmm_outcome, fault bits, counters) are reported apart;
 *  - inputs are checked before any arithmetic: an excitation (activation)
 *    that is not finite, a drive or load not finite or beyond the core's
 *    bounds, a muscle-tendon length not finite, <= 0 or beyond three times
 *    its reference (DMM_TICK_MTU_MAX_STRETCH), a configuration
 *    changed since init; a step's finite excitation outside [0, 1] is
 *    taken at the nearer end and flagged (DMM_FAULT_CLAMPED), not refused
 *    (the resets still refuse it);
 *  - a tick's fixed iterations are committed whenever their iterate
 *    evaluates, converged or not (real-time iteration, SPEC.md s. 7: the
 *    next tick goes on from it; the fault bits say how far it was; a
 *    later iterate that does not evaluate sends the count back to the one
 *    before it); only a singular Jacobian, a start or final iterate that
 *    does not evaluate, or a final one beyond the divergence bound fails: a failed
 *    tick holds the last good outputs (DMM_FAULT_HELD) and the next tick
 *    starts again from the last committed state;
 *  - after fault_after consecutive failed ticks the fault latches: the
 *    outputs go to the safe values (no force, the muscle at rest) and stay
 *    there, and the ticks do nothing, until dmm_tick_reset() or
 *    dmm_tick_reset_inputs();
 *  - a failed or latched tick costs no more than a good one, but for the
 *    one tick that latches: it also writes the safe values (the panels'
 *    rest pinnation evaluated again), about 3,500 instructions at 8
 *    panels, measured 1.4 % above the dearest good tick of a Hill muscle
 *    (docs/porting.md, "What a tick costs").
 *
 * Outputs are read in place through dmm_tick_output() (no copy is made):
 * the pointers it holds are valid until the next call on the instance.
 */
#ifndef DMM_TICK_H
#define DMM_TICK_H

#include "dmm.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dmm_settings core;        /* the core's settings: core.dt is the control
                                 period (s); core.iterations >= 1 (a fixed
                                 count: the same work every tick) */
    uint16_t fault_after;     /* consecutive failed ticks that latch the
                                 fault; 0 -> DMM_TICK_FAULT_AFTER */
    uint32_t model_hash;      /* dmm_tick_model_hash() of the one model this
                                 configuration is for (a generated config
                                 carries its model's, NAME_MODEL_HASH):
                                 dmm_tick_init refuses another model with
                                 DMM_ERR_ARGUMENT; 0: any model */
} dmm_tick_config;

#define DMM_TICK_FAULT_AFTER 10u

/* Newton iterations per tick that the generator writes when nothing else
 * is said (see docs/benchmarks.md for how it was chosen). */
#define DMM_TICK_ITERATIONS 3u

/* Fault bits: of this tick (dmm_tick_outputs.faults) and of every tick
 * since the last reset (.fault_history). */
#define DMM_FAULT_INPUT 0x0001u         /* an input not finite or out of
                                           range (a reset's excitation
                                           outside [0, 1], a drive or load
                                           beyond the core's
                                           bounds, a muscle-tendon length
                                           <= 0 or beyond three reference
                                           lengths or for a model without one
                                           driven insertion x), or the
                                           configuration changed since init:
                                           nothing done */
#define DMM_FAULT_INACCURATE 0x0002u    /* committed, but only within 10x
                                           tolerance */
#define DMM_FAULT_NOT_CONVERGED 0x0004u /* beyond 10x tolerance: committed
                                           all the same (real-time
                                           iteration, SPEC.md s. 7) */
#define DMM_FAULT_SINGULAR 0x0008u      /* a Jacobian pivot failed */
#define DMM_FAULT_NONFINITE 0x0010u     /* an iterate was NaN or Inf */
#define DMM_FAULT_COLLAPSED 0x0020u     /* a bar or panel collapsed, or a
                                           pinnation angle reached 0 or 90 */
#define DMM_FAULT_DIVERGED 0x0100u       /* beyond the divergence bound after
                                           the fixed iterations: not
                                           committed */
#define DMM_FAULT_LAGGING 0x0200u       /* committed with a driven DOF short
                                           of its input: after refused
                                           ticks the drive catches up over
                                           the next ones (drive_lag) */
#define DMM_FAULT_CLAMPED 0x0400u       /* the excitation (activation) was
                                           finite but outside [0, 1]: the
                                           tick took the nearer end */
#define DMM_FAULT_HELD 0x0040u          /* outputs are the last good tick's */
#define DMM_FAULT_LATCHED 0x0080u       /* outputs are the safe values until
                                           dmm_tick_reset() */

/* What a controller reads after each tick: the values of the committed
 * state (SPEC.md s. 8; those of the last good tick while held, the safe
 * values while latched), then what the last step attempted and the fault
 * bookkeeping.  Arrays are the model's, in file order. */
typedef struct {
    float muscle_force;        /* N, positive pulling insertion to origin */
    float muscle_length;       /* current / reference length */
    float activation;          /* a(t) the force used */
    float excitation;          /* e(t) as given (= activation unless the
                                  model has activation dynamics) */
    const float *reaction;     /* [n_driven] N: force the driver applies to
                                  each driven DOF, model->driven order
                                  (driving the insertion in x, it equals
                                  muscle_force) */
    float fibre_length;        /* mm: mean over the fibre bars (0: none) */
    float fibre_velocity;      /* mm/s: mean elongation rate of the fibres */
    float fibre_length_norm;   /* mean l / l_opt */
    float fibre_velocity_norm; /* mean rate / (vmax l_opt) */
    float tendon_force;        /* N: the one tendon bar ending at the
                                  insertion (model->tendon); 0 if none */
    float tendon_length;       /* mm; 0 if none */
    float tendon_strain;       /* (l - l0) / l0; 0 if none */
    float committed_constraint;/* max |V/V0 - 1| of the committed state (the
                                  CSV's constraint column) */
    const float *bar_force;    /* [n_bars] N (fibres: bars of type 1) */
    const float *bar_length;   /* [n_bars] mm: each bar's length */
    const float *bar_rate;     /* [n_bars] mm/s: each bar's elongation rate */
    const float *bar_length_norm; /* [n_bars] fibres l / l_opt; others 0 */
    const float *bar_rate_norm;   /* [n_bars] fibres rate / (vmax l_opt);
                                     others 0 */
    const float *panel_alpha;  /* [n_panels] pinnation angle (deg) */
    const float *panel_volume; /* [n_panels] V / V0 */
    const float *lambda;       /* [n_panels] multipliers (N/mm^2) */
    float residual;            /* max |R| (N) of the last step attempted */
    float constraint;          /* max |V/V0 - 1| at the solve point of the
                                  last step attempted */
    float drive_lag;           /* mm: how far the committed driven DOFs are
                                  from their inputs (0 but after refused
                                  ticks; DMM_FAULT_LAGGING) */
    uint8_t outcome;           /* dmm_outcome of the last step attempted */
    uint16_t faults;           /* DMM_FAULT_* of this tick */
    uint16_t fault_history;    /* DMM_FAULT_* since init or reset */
    uint32_t ticks;            /* calls since init or reset */
    uint32_t committed;        /* ticks that advanced the muscle */
    uint32_t failed;           /* ticks that held the outputs */
    uint32_t inaccurate;       /* committed ticks flagged inaccurate */
    uint32_t consecutive;      /* failed ticks in a row, now */
} dmm_tick_outputs;

typedef struct {
    dmm_instance core;
    dmm_tick_config cfg;       /* as given to init */
    dmm_tick_outputs out;
    uint8_t latched;
} dmm_tick;

/* A configuration with the defaults for period dt and iterations (for any
 * model: model_hash 0). */
dmm_tick_config dmm_tick_config_default(float dt, uint16_t iterations);

/* A hash of every value of a model (counts, indices, floats by their
 * bits), never 0; what dmmgen writes as NAME_MODEL_HASH into the model's
 * config.  The model must pass dmm_model_check(); 0 for NULL. */
uint32_t dmm_tick_model_hash(const dmm_model *model);

/* Initialises the instance at rest.  mem: arrays of at least the
 * generated NAME_STATE_LEN, NAME_WORK_LEN and NAME_INDEX_LEN (the core's
 * dmm_state_len() and friends).  Returns DMM_OK, DMM_ERR_ARGUMENT (bad
 * config: iterations 0 included; or cfg->model_hash is not 0 and not this
 * model's: a generated config used with another model), DMM_ERR_MODEL or
 * DMM_ERR_MEMORY. */
dmm_status dmm_tick_init(dmm_tick *t, const dmm_model *model,
                         const dmm_tick_config *cfg, const dmm_storage *mem);

/* Back to rest with activation a0 in [0, 1]: dmm_tick_reset_inputs with
 * excitation a0, the driven DOFs at 0 and the model's loads. */
dmm_status dmm_tick_reset(dmm_tick *t, float a0);

/* Back to t = 0 with the inputs at t = 0 (the core's dmm_reset_inputs:
 * a(0) = e(0) = in->excitation; in->drive NULL: 0, the muscle at rest in
 * its reference geometry; in->load NULL: the model's magnitudes); clears a
 * latched fault, the fault bits and the counters.  DMM_ERR_ARGUMENT: an
 * input not finite or out of range, nothing changed (a latch stays);
 * DMM_ERR_STEP_FAILED: inputs whose geometry does not evaluate (a drive
 * that brings a bar to length 0), the muscle at rest with the excitation
 * and loads of in, its driven DOFs at 0 (a latch cleared). */
dmm_status dmm_tick_reset_inputs(dmm_tick *t, const dmm_inputs *in);

/* Back to t = 0 in the static equilibrium of the inputs in (the core's
 * dmm_reset_equilibrium, solved to convergence: a few static steps, at
 * init time, not a tick's fixed cost), so that a muscle starts active or
 * stretched without the transient of dmm_tick_reset_inputs; clears a
 * latch, the fault bits and the counters.  DMM_ERR_ARGUMENT: an input not
 * finite or out of range, nothing changed; DMM_ERR_STEP_FAILED: no
 * equilibrium found, the muscle left at rest as dmm_tick_reset(t, 0)
 * leaves it. */
dmm_status dmm_tick_reset_equilibrium(dmm_tick *t, const dmm_inputs *in);

/* The same for the muscle-tendon unit's length (dmm_tick_mtu_drive) and
 * an excitation, loads at the model's magnitudes; DMM_ERR_ARGUMENT also
 * for a model dmm_tick_mtu_drive refuses or a length not finite and > 0. */
dmm_status dmm_tick_reset_mtu(dmm_tick *t, float excitation, float mtu_length_mm);

/* One control period with the inputs in at its end (dmm_inputs: the
 * excitation, the driven displacements in model->driven order, the load
 * magnitudes in model->load order; a NULL array holds them).  A finite
 * excitation outside [0, 1] is taken as 0 or 1 (DMM_FAULT_CLAMPED).
 *  DMM_OK               outputs are those of the new state (faults may
 *                       still say DMM_FAULT_INACCURATE);
 *  DMM_ERR_STEP_FAILED  the step failed: outputs held (faults say why);
 *  DMM_ERR_ARGUMENT     an invalid input or a changed configuration:
 *                       nothing computed, outputs held, DMM_FAULT_INPUT;
 *  DMM_ERR_LATCHED      the fault is latched: safe outputs, nothing done.
 * Every failure counts towards the latch. */
dmm_status dmm_tick_step_inputs(dmm_tick *t, const dmm_inputs *in);

/* dmm_tick_step_inputs with the activation (excitation) only. */
dmm_status dmm_tick_step(dmm_tick *t, float activation);

/* 1 when dmm_tick_step_mtu() can drive the model: its one driven DOF is
 * the insertion's x and the origin is fixed in x (the generated header's
 * NAME_MTU_DRIVEN says the same); else 0. */
int dmm_tick_mtu_model(const dmm_model *model);

/* The muscle-tendon unit's length, for the common model whose one driven
 * DOF is the insertion's x, with the origin fixed in x: its length L (mm)
 * is the insertion-origin distance along x, |model->muscle_len0| at rest,
 * so the insertion's drive is u = L - |muscle_len0| (negated for a
 * mirrored muscle, muscle_len0 < 0, whose insertion lies at smaller x).
 * DMM_OK and *drive = u; DMM_ERR_ARGUMENT for another model (driven DOFs
 * not exactly the insertion's x, or the origin free in x) or a length that
 * is not > 0 and at most DMM_TICK_MTU_MAX_STRETCH times |muscle_len0|.
 * Books nothing: for dmm_tick_reset_inputs, or a step that also has
 * loads. */
dmm_status dmm_tick_mtu_drive(const dmm_tick *t, float mtu_length_mm, float *drive);

/* The longest muscle-tendon length dmm_tick_mtu_drive takes, in reference
 * lengths: no muscle-tendon unit stretches to three times its length, so
 * a longer one is a sensor's fault, refused as an input (DMM_FAULT_INPUT)
 * instead of a muscle torn apart committed (a length 1e6 mm beyond the
 * reference was: 7e8 N). */
#define DMM_TICK_MTU_MAX_STRETCH 3.0f

/* One control period from an excitation and the muscle-tendon length at
 * its end (dmm_tick_mtu_drive; loads held): as dmm_tick_step_inputs.  A
 * model dmm_tick_mtu_drive refuses, or a length it refuses (not finite,
 * <= 0, beyond DMM_TICK_MTU_MAX_STRETCH reference lengths), is an invalid
 * input: DMM_ERR_ARGUMENT, DMM_FAULT_INPUT, outputs held. */
dmm_status dmm_tick_step_mtu(dmm_tick *t, float excitation, float mtu_length_mm);

/* The outputs, in place. */
const dmm_tick_outputs *dmm_tick_output(const dmm_tick *t);

#ifdef __cplusplus
}
#endif

#endif /* DMM_TICK_H */
