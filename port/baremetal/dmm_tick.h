/*
 * dmm_tick.h - the bare-metal tick API: one call per control period.
 *
 * A controller owns one dmm_tick per muscle (statically allocated, with the
 * storage sizes its generated model header gives), initialises it once from
 * a const model and a configuration, then calls dmm_tick_step() once per
 * period with that period's activation.  Every call does the same work:
 * a fixed number of Newton iterations, no allocation, no stdio, no global
 * state, so it is safe in an interrupt handler as long as each instance is
 * touched by one context at a time.
 *
 * Outputs are read in place through dmm_tick_output() (no copy is made):
 * the pointers it holds are valid until the next call on the instance.
 */
#ifndef DMM_TICK_H
#define DMM_TICK_H

#include "dmm.h"

typedef struct {
    float dt;                 /* control period (s), > 0 */
    uint8_t integrator;       /* dmm_integrator (DMM_WILSON) */
    float theta;              /* Wilson theta (1.4) */
    float beta, gamma;        /* Newmark (0.25, 0.5) */
    uint8_t velocity_dependence; /* 1 (default) or 0 */
    uint16_t iterations;      /* Newton iterations per tick, >= 1 */
} dmm_tick_config;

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
    float residual;            /* max |R| (N) after the last step */
    float constraint;          /* max |V/V0 - 1| after the last step */
    uint8_t outcome;           /* dmm_outcome of the last step */
    uint32_t ticks;            /* ticks since init */
} dmm_tick_output_t;

typedef struct {
    dmm_instance core;
    dmm_tick_output_t out;
} dmm_tick;

/* A configuration with the defaults for period dt and iterations. */
dmm_tick_config dmm_tick_config_default(float dt, uint16_t iterations);

/* Initialises the instance at rest.  mem/piv: DMM_MEM_LEN / DMM_PIV_LEN
 * of the model (the generated NAME_MEM_LEN / NAME_PIV_LEN).
 * Returns DMM_OK, DMM_ERR_ARGUMENT (bad config: iterations 0 included),
 * DMM_ERR_MODEL or DMM_ERR_MEMORY. */
dmm_status dmm_tick_init(dmm_tick *t, const dmm_model *model,
                         const dmm_tick_config *cfg, float *mem,
                         uint32_t mem_len, uint16_t *piv, uint32_t piv_len);

/* One control period with activation in [0, 1].  DMM_OK: outputs are
 * those of the new state.  DMM_ERR_STEP_FAILED: the step failed, the state
 * and outputs are those of the last good tick (outcome says why).
 * DMM_ERR_ARGUMENT: activation not finite or outside [0, 1]; nothing done. */
dmm_status dmm_tick_step(dmm_tick *t, float activation);

/* The outputs, in place. */
const dmm_tick_output_t *dmm_tick_output(const dmm_tick *t);

#endif /* DMM_TICK_H */
