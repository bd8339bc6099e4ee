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
 *  - inputs are checked before any arithmetic: an activation that is not
 *    finite or outside [0, 1], a configuration changed since init;
 *  - a tick's fixed iterations are committed whenever their iterate
 *    evaluates, converged or not (real-time iteration, SPEC.md s. 7: the
 *    next tick goes on from it; the fault bits say how far it was); only
 *    a singular, non-finite or collapsed iterate fails: a failed tick holds
 *    the last good outputs (DMM_FAULT_HELD) and the next tick starts again
 *    from the last committed state;
 *  - after fault_after consecutive failed ticks the fault latches: the
 *    outputs go to the safe values (no force, the muscle at rest) and stay
 *    there, and the ticks do nothing, until dmm_tick_reset();
 *  - a failed or latched tick costs no more than a good one.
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
} dmm_tick_config;

#define DMM_TICK_FAULT_AFTER 10u

/* Newton iterations per tick that the generator writes when nothing else
 * is said (see docs/benchmarks.md for how it was chosen). */
#define DMM_TICK_ITERATIONS 3u

/* Fault bits: of this tick (dmm_tick_outputs.faults) and of every tick
 * since the last reset (.fault_history). */
#define DMM_FAULT_INPUT 0x0001u         /* activation not finite or outside
                                           [0, 1], or the configuration
                                           changed since init: nothing done */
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
#define DMM_FAULT_HELD 0x0040u          /* outputs are the last good tick's */
#define DMM_FAULT_LATCHED 0x0080u       /* outputs are the safe values until
                                           dmm_tick_reset() */

/* What a controller reads after each tick. */
typedef struct {
    float muscle_force;        /* N, positive pulling insertion to origin */
    float muscle_length;       /* current / reference length */
    const float *bar_force;    /* [n_bars] N (fibres: bars of type 1) */
    const float *bar_length;   /* [n_bars] mm: each fibre's length */
    const float *bar_rate;     /* [n_bars] mm/s: each fibre's velocity */
    const float *panel_alpha;  /* [n_panels] pinnation angle (deg) */
    const float *panel_volume; /* [n_panels] V / V0 */
    const float *lambda;       /* [n_panels] multipliers (N/mm^2) */
    float residual;            /* max |R| (N) of the last step attempted */
    float constraint;          /* max |V/V0 - 1| of the last step attempted */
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

/* A configuration with the defaults for period dt and iterations. */
dmm_tick_config dmm_tick_config_default(float dt, uint16_t iterations);

/* Initialises the instance at rest.  mem: arrays of at least the
 * generated NAME_STATE_LEN, NAME_WORK_LEN and NAME_INDEX_LEN (the core's
 * dmm_state_len() and friends).  Returns DMM_OK, DMM_ERR_ARGUMENT (bad
 * config: iterations 0 included), DMM_ERR_MODEL or DMM_ERR_MEMORY. */
dmm_status dmm_tick_init(dmm_tick *t, const dmm_model *model,
                         const dmm_tick_config *cfg, const dmm_storage *mem);

/* Back to rest with activation a0 in [0, 1]; clears a latched fault, the
 * fault bits and the counters. */
dmm_status dmm_tick_reset(dmm_tick *t, float a0);

/* One control period with the inputs in (dmm_inputs: the activation, and
 * the driven displacements in the model's order).
 *  DMM_OK               outputs are those of the new state (faults may
 *                       still say DMM_FAULT_INACCURATE);
 *  DMM_ERR_STEP_FAILED  the step failed: outputs held (faults say why);
 *  DMM_ERR_ARGUMENT     an invalid input or a changed configuration:
 *                       nothing computed, outputs held, DMM_FAULT_INPUT;
 *  DMM_ERR_LATCHED      the fault is latched: safe outputs, nothing done.
 * Every failure counts towards the latch. */
dmm_status dmm_tick_step_inputs(dmm_tick *t, const dmm_inputs *in);

/* dmm_tick_step_inputs with the activation only. */
dmm_status dmm_tick_step(dmm_tick *t, float activation);

/* The outputs, in place. */
const dmm_tick_outputs *dmm_tick_output(const dmm_tick *t);

#ifdef __cplusplus
}
#endif

#endif /* DMM_TICK_H */
