/*
 * soak.c - a million ticks of the appendix-B muscle at 1 kHz through the
 * tick API, driven by a random but physiologically bounded activation:
 * random excitation levels through first-order activation dynamics
 * (60 ms), so a(t) stays in [0, 1] with a rate below 17 per second; every
 * 50 s it returns to 0 and rests for 2 s.  Checks every tick: no fault, no NaN out,
 * the panel volume within bounds; at the end of every rest, the muscle is
 * back at rest (as a fresh instance at activation 0).  Prints TAP and the
 * measured figures (docs/validation.md records them).
 *
 *   soak [TICKS]      (default 1000000)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "appendix_b_model.h"
#include "dmm_tick.h"

#define SOAK_DT 0.001f
#define SOAK_VOL_BOUND 1.0e-4 /* |V/V0 - 1| of Wilson's committed state */
#define SOAK_REST_U 1.0e-4    /* mm from rest after a 2 s rest */

static float soak_state[APPENDIX_B_STATE_LEN];
static float soak_work[APPENDIX_B_WORK_LEN];
static uint16_t soak_index[APPENDIX_B_INDEX_LEN];
static const dmm_storage soak_mem = DMM_STORAGE(soak_state, soak_work, soak_index);
static dmm_tick soak_tick;

/* The drive: a random neural excitation (a new level in [0, 1] every 20
 * to 500 ms) through first-order activation dynamics with a 60 ms time
 * constant, as muscle activation follows its excitation; so a(t) stays in
 * [0, 1] and its rate within 1/60 ms = 17 per second, the envelope that
 * three iterations at 1 kHz follow (a 40 ms constant needs four: see
 * docs/benchmarks.md).  Every 50 s the excitation drops to 0 for 2 s. */
typedef struct {
    uint32_t seed;
    float a, target; /* activation, excitation */
    uint32_t hold;   /* ticks until the next excitation level */
} soak_drive;

#define SOAK_TAU 0.060f

static float soak_uniform(soak_drive *d, float lo, float hi)
{
    d->seed = d->seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(d->seed >> 8) * (1.0f / 16777216.0f);
}

/* The activation of tick k. */
static float soak_next(soak_drive *d, uint32_t k)
{
    uint32_t in_cycle = k % 50000u; /* 50 s cycles: the last 2 s rest */
    if (in_cycle >= 48000u) {
        d->target = 0.0f;
    } else if (d->hold == 0u) {
        d->target = soak_uniform(d, 0.0f, 1.0f);
        d->hold = (uint32_t)soak_uniform(d, 20.0f, 500.0f);
    } else {
        d->hold--;
    }
    d->a += (d->target - d->a) * (SOAK_DT / SOAK_TAU);
    if (d->a < 1.0e-7f) {
        d->a = 0.0f; /* the exponential tail, rounded off */
    }
    return d->a;
}

typedef struct {
    uint32_t faults, inaccurate, nonfinite, vol_bad, rests, rest_bad;
    double vol_max, res_max, rest_u_max, force_max;
} soak_stats;

static int soak_finite(const dmm_tick_outputs *o)
{
    uint32_t k;
    int ok = isfinite(o->muscle_force) && isfinite(o->muscle_length);
    for (k = 0; k < APPENDIX_B_N_BARS; k++) {
        ok = ok && isfinite(o->bar_force[k]) && isfinite(o->bar_length[k]) &&
             isfinite(o->bar_rate[k]);
    }
    for (k = 0; k < APPENDIX_B_N_PANELS; k++) {
        ok = ok && isfinite(o->panel_alpha[k]) && isfinite(o->panel_volume[k]) &&
             isfinite(o->lambda[k]);
    }
    return ok;
}

static void soak_tick_checks(const dmm_tick_outputs *o, dmm_status st, soak_stats *s)
{
    double vol = fabs((double)o->panel_volume[0] - 1.0);
    if (st != DMM_OK || (o->faults & (uint16_t)~DMM_FAULT_INACCURATE) != 0u) {
        s->faults++;
    }
    s->inaccurate += (o->faults & DMM_FAULT_INACCURATE) != 0u;
    s->nonfinite += !soak_finite(o);
    s->vol_bad += vol > SOAK_VOL_BOUND;
    s->vol_max = vol > s->vol_max ? vol : s->vol_max;
    s->res_max = (double)o->residual > s->res_max ? (double)o->residual : s->res_max;
    s->force_max =
        (double)o->muscle_force > s->force_max ? (double)o->muscle_force : s->force_max;
}

/* At the end of a rest the state should be that of a fresh muscle. */
static void soak_rest_check(soak_stats *s)
{
    double worst = 0.0;
    uint32_t q;
    for (q = 0; q < 2u * APPENDIX_B_N_NODES; q++) {
        double x = fabs((double)soak_tick.core.u[q]);
        worst = x > worst ? x : worst;
    }
    s->rests++;
    s->rest_bad += worst > SOAK_REST_U;
    s->rest_u_max = worst > s->rest_u_max ? worst : s->rest_u_max;
}

int main(int argc, char **argv)
{
    uint32_t ticks = argc > 1 ? (uint32_t)strtoul(argv[1], NULL, 10) : 1000000u;
    dmm_tick_config c = dmm_tick_config_default(SOAK_DT, (uint16_t)DMM_TICK_ITERATIONS);
    soak_drive d = {12345u, 0.0f, 0.0f, 0u};
    soak_stats s = {0, 0, 0, 0, 0, 0, 0.0, 0.0, 0.0, 0.0};
    uint32_t k;
    if (dmm_tick_init(&soak_tick, &appendix_b_model, &c, &soak_mem) != DMM_OK) {
        printf("not ok 1 - init\n1..1\n");
        return 1;
    }
    for (k = 1; k <= ticks; k++) {
        dmm_status st = dmm_tick_step(&soak_tick, soak_next(&d, k));
        soak_tick_checks(dmm_tick_output(&soak_tick), st, &s);
        if (k % 50000u == 49999u) {
            soak_rest_check(&s);
        }
    }
    printf("# %u ticks at %g s (%u iterations each): max |V/V0-1| %.3g, max |R| %.3g N, "
           "max force %.4g N, %u inaccurate, %u rests, max |u| after rest %.3g mm\n",
           (unsigned)ticks, (double)SOAK_DT, (unsigned)c.core.iterations, s.vol_max, s.res_max,
           s.force_max, (unsigned)s.inaccurate, (unsigned)s.rests, s.rest_u_max);
    printf("%s 1 - %u ticks without a fault (%u faulty)\n", s.faults ? "not ok" : "ok",
           (unsigned)ticks, (unsigned)s.faults);
    printf("%s 2 - no output ever NaN or Inf (%u ticks with one)\n",
           s.nonfinite ? "not ok" : "ok", (unsigned)s.nonfinite);
    printf("%s 3 - panel volume within %g of V0 (max %.3g)\n", s.vol_bad ? "not ok" : "ok",
           SOAK_VOL_BOUND, s.vol_max);
    printf("%s 4 - back at rest within %g mm after each of %u rests (max %.3g mm)\n",
           s.rest_bad || s.rests == 0u ? "not ok" : "ok", SOAK_REST_U, (unsigned)s.rests,
           s.rest_u_max);
    printf("%s 5 - the muscle did work (max force %.4g N)\n",
           s.force_max > 50.0 ? "ok" : "not ok", s.force_max);
    printf("1..5\n");
    return (s.faults || s.nonfinite || s.vol_bad || s.rest_bad || s.force_max <= 50.0) ? 1 : 0;
}
