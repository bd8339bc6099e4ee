/*
 * dmmgen.c - model tables for firmware: reads a thesis-style model
 * directory with the CLI's own reader (same checks, same messages) and
 * writes NAME_model.h / NAME_model.c with const tables of the built model,
 * its run configuration and schedule (the activation or excitation, the
 * motion of the driven DOFs and the loads in time), and in the header the
 * layout of its inputs (counts, what each is, a struct of those sizes).
 *
 *   dmmgen MODEL_DIR --name NAME -o DIR [--set key=value]...
 *
 * The output depends only on the input files (a banner gives the tool
 * version and a hash of them, no timestamp) and is written as dmm_out.h
 * says: to temporary files renamed together at the end (the .h and the .c
 * appear together or not at all, and a failed run leaves nothing behind),
 * each target a regular file or absent.
 */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dmm_out.h"
#include "bench/bench_proof.h"
#include "dmm_reader.h"
#include "dmm_tick.h"

#define DMMGEN_VERSION "1.0"

static dmm_input gen_in;

/* ---------------------------------------------------- the schedule
 * (SPEC.md s. 7, docs/benchmarks.md): when PARAMS.DAT names neither
 * iterations nor schedule, the cheapest of gen_candidates that refuses
 * no tick of the benchmark's base classes (ramp, activation steps 0 -> 1,
 * 1 -> 0, 0.5 -> 0.8, a random activation every tick; from rest and
 * held; for a model with one driven DOF also the gait with a noisy
 * length and with a harsh one, gen_prove) and stays within 1e-4 of the
 * converged run on the ramp, run on the host with the model's own
 * settings; the deviations of every class go into the header as the
 * proof.  None passes: gen_fallback, said so. */
static const char *const gen_candidates[] = {
    "NC", "NB", "NCC", "NBB", "NN", "NCCC", "NBBB", "NNC", "NNB", "NNCC", "NNBB",
    "NBNB", "NNN", "NNNB", "NNNN", "NNNNN", "NNNNNN", "NNNNNNNN"};
#define GEN_CANDIDATES ((int)(sizeof gen_candidates / sizeof gen_candidates[0]))
#define GEN_CASES (2 * BENCH_CLASS_COUNT + 2)

typedef struct {
    char word[DMM_SCHEDULE_LEN + 1u];
    int chosen;           /* 1: by the rule; 0: given in PARAMS.DAT or none passed */
    int cases;            /* cases run */
    bench_dev dev[GEN_CASES];
    int cls[GEN_CASES], held[GEN_CASES];
    float noise[GEN_CASES]; /* the gait's drive noise (gen_prove); 0: none */
} gen_proof;

static gen_proof gen_pf;

static uint32_t gen_word_schedule(const char *w)
{
    uint32_t k, sc = 0u;
    for (k = 0; w[k] != '\0'; k++) {
        sc |= (w[k] == 'C' ? DMM_ITER_CHORD : (w[k] == 'B' ? DMM_ITER_BROYDEN : 0u)) << (2u * k);
    }
    return sc;
}

/* The noise a driven model's gait cases add to its drive, a fraction of
 * the muscle-tendon length peak to peak, at random every tick: 0.5 % (a
 * 300 mm muscle-tendon unit on a 5 cm lever arm: an angle sensor within
 * about +-0.9 degree), and a harsh 3 % (+-1.5 %, the length at random of
 * tools/bench/hostile_classes.c).  Only the fixed count's refused ticks
 * count there, not its deviation: with the length jumping by up to 3 % of
 * it from one millisecond to the next the fibres cannot follow, and no
 * schedule short of convergence tracks the converged run (the Hill test
 * muscle at NN peaks at 0.37).  What the harsh case buys: at the schedules
 * chosen without it, one factorisation and one chord or Broyden update,
 * Hill muscles refused tens to hundreds of ticks of lengths at random
 * every tick and committed forces up to 2.7 times those of eight exact
 * iterations (docs/robustness.md). */
#define GEN_GAIT_NOISE 0.005f
#define GEN_HARSH_NOISE 0.03f

/* Runs one case (class cls, start held, drive noise) with cfg into pf's
 * next slot; returns whether it passes. */
static int gen_prove_case(const dmm_model *m, const dmm_settings *cfg, bench_ref **refs,
                          gen_proof *pf, int cls, int held, float noise)
{
    int i = pf->cases++;
    bench_case c = {m, cls, held, 0.0f, noise};
    if (refs[i] == NULL) {
        refs[i] = bench_proof_reference(&c, cfg);
    }
    pf->cls[i] = cls;
    pf->held[i] = held;
    pf->noise[i] = noise;
    if (refs[i] == NULL || bench_proof_fixed(refs[i], cfg, &pf->dev[i]) != 0) {
        memset(&pf->dev[i], 0, sizeof pf->dev[i]);
        pf->dev[i].refused = 1u;
        return 0;
    }
    /* a tick the converged run refuses (a slack many-panel muscle
       relaxing) is no measure of the schedule: only the fixed count's
       refusals count */
    return pf->dev[i].refused == 0u &&
           (cls != BENCH_RAMP || pf->dev[i].peak <= BENCH_RAMP_MAX);
}

/* Runs the base classes with cfg into pf, and for a model with one driven
 * DOF (the muscle-tendon unit's length, as a limb drives it) the gait with
 * a noisy length and with a harsh one; returns whether all pass. */
static int gen_prove(const dmm_model *m, const dmm_settings *cfg, bench_ref **refs,
                     gen_proof *pf)
{
    int cls, held, noisy, all = 1;
    pf->cases = 0;
    for (cls = 0; cls < BENCH_CLASS_COUNT; cls++) {
        for (held = 0; held < BENCH_STARTS && bench_class_variant(cls) == BENCH_VAR_BASE;
             held++) {
            all &= gen_prove_case(m, cfg, refs, pf, cls, held, 0.0f);
        }
    }
    for (noisy = 0; noisy < 2 && m->n_driven == 1u; noisy++) {
        for (held = 0; held < BENCH_STARTS; held++) {
            all &= gen_prove_case(m, cfg, refs, pf, BENCH_GAIT, held,
                                  noisy == 0 ? GEN_GAIT_NOISE : GEN_HARSH_NOISE);
        }
    }
    return all;
}

/* When no candidate passes: the cheapest whose refused ticks of the
 * proof are within a quarter, and two ticks, of the fewest any candidate
 * refuses.  Why not the fewest alone: the counts under the harsh gait are
 * noisy in the count (Rajagopal's adductor magnus: NN 23, NNN 11, NNNN
 * 13, NNNNNN 45, NNNNNNNN 10 of 4,000 ticks, where the converged run
 * refuses 1,150), and the fewest took eight exact iterations, four times
 * NN's cost, for one tick fewer than NNN.  (Before that rule: exact
 * Newton at 3 whatever it refused.) */
static void gen_fallback(dmm_settings *cfg, const uint32_t refused[GEN_CANDIDATES])
{
    uint32_t fewest = refused[0], room;
    int i, best = 0, least = 0;
    for (i = 1; i < GEN_CANDIDATES; i++) {
        if (refused[i] < fewest) {
            fewest = refused[i];
            least = i;
        }
    }
    room = fewest / 4u > 2u ? fewest / 4u : 2u;
    while (refused[best] > fewest + room) {
        best++;
    }
    cfg->iterations = (uint16_t)strlen(gen_candidates[best]);
    cfg->schedule = gen_word_schedule(gen_candidates[best]);
    snprintf(gen_pf.word, sizeof gen_pf.word, "%s", gen_candidates[best]);
    fprintf(stderr, "dmmgen: no schedule refuses no tick of the proof's classes and stays "
                    "within 1e-4 on the ramp: %s, the cheapest within a quarter (and two "
                    "ticks) of the fewest refused: %u ticks of the proof, the fewest %u (%s); "
                    "see the header's proof\n",
            gen_pf.word, (unsigned)refused[best], (unsigned)fewest, gen_candidates[least]);
}

/* Sets cfg->iterations and cfg->schedule (unless PARAMS.DAT gives them)
 * and the proof. */
static void gen_choose(const dmm_model *m, dmm_settings *cfg, int given)
{
    bench_ref *refs[GEN_CASES] = {0};
    int i;
    if (given) {
        int k;
        for (k = 0; k < (int)cfg->iterations && k < (int)DMM_SCHEDULE_LEN; k++) {
            gen_pf.word[k] = "NCB?"[DMM_SCHEDULE_KIND(cfg->schedule, (uint32_t)k)];
        }
        gen_pf.word[k] = '\0';
        (void)gen_prove(m, cfg, refs, &gen_pf);
    } else {
        uint32_t refused[GEN_CANDIDATES];
        for (i = 0; i < GEN_CANDIDATES; i++) {
            dmm_settings c = *cfg;
            int k;
            c.iterations = (uint16_t)strlen(gen_candidates[i]);
            c.schedule = gen_word_schedule(gen_candidates[i]);
            if (gen_prove(m, &c, refs, &gen_pf)) {
                *cfg = c;
                snprintf(gen_pf.word, sizeof gen_pf.word, "%s", gen_candidates[i]);
                gen_pf.chosen = 1;
                break;
            }
            refused[i] = 0u;
            for (k = 0; k < gen_pf.cases; k++) {
                refused[i] += gen_pf.dev[k].refused;
            }
        }
        if (!gen_pf.chosen) {
            gen_fallback(cfg, refused);
            (void)gen_prove(m, cfg, refs, &gen_pf);
        }
    }
    for (i = 0; i < GEN_CASES; i++) {
        bench_proof_free(refs[i]);
    }
}

/* The proof as a comment of the header. */
static void gen_proof_comment(FILE *f, const dmm_settings *cfg)
{
    int i;
    fprintf(f, "/* The schedule %s (%s) at dt = %g s, %s, against the run to convergence\n"
               " * (tools/bench/bench_proof.h; docs/benchmarks.md):\n"
               " *   class      start  refused (converged run's)  peak deviation  longest run > 1e-3 (ticks)\n",
            gen_pf.word,
            gen_pf.chosen ? "the cheapest that refuses no tick and is within 1e-4 on the ramp"
                          : "as given, or the fallback",
            (double)cfg->dt, dmm_integrator_name(cfg->integrator));
    for (i = 0; i < gen_pf.cases; i++) {
        const bench_dev *d = &gen_pf.dev[i];
        fprintf(f, " *   %-10s %-5s  %7u (%u)  %14.3g  %u\n",
                gen_pf.noise[i] >= GEN_HARSH_NOISE  ? "gait+harsh"
                : gen_pf.noise[i] > 0.0f            ? "gait+noise"
                                                    : bench_class_name(gen_pf.cls[i]),
                gen_pf.held[i] ? "held" : "rest", (unsigned)d->refused,
                (unsigned)d->ref_refused, d->peak, (unsigned)d->back);
    }
    fprintf(f, " */\n");
}

typedef struct {
    FILE *f;
    const char *name;  /* C prefix, lower case */
    char up[64];       /* macro prefix, upper case */
} gen_out;

/* A float literal that reads back exactly: %.9g, a '.0' when it has
 * neither point nor exponent, and the f suffix. */
static const char *gen_float(float x, char *buf)
{
    char num[32];
    snprintf(num, sizeof num, "%.9g", (double)x);
    snprintf(buf, 40, "%s%sf", num, strpbrk(num, ".e") == NULL ? ".0" : "");
    return buf;
}

static void gen_floats(gen_out *o, const char *what, const float *x, unsigned n)
{
    char b[40];
    unsigned k;
    fprintf(o->f, "static const float %s_%s[%u] = {", o->name, what, n);
    for (k = 0; k < n; k++) {
        fprintf(o->f, "%s%s", k % 4u == 0u ? "\n    " : " ", gen_float(x[k], b));
        if (k + 1u < n) {
            fputc(',', o->f);
        }
    }
    fprintf(o->f, "};\n\n");
}

static void gen_ints(gen_out *o, const char *what, const int16_t *x, unsigned n)
{
    unsigned k;
    fprintf(o->f, "static const int16_t %s_%s[%u] = {", o->name, what, n);
    for (k = 0; k < n; k++) {
        fprintf(o->f, "%s%d%s", k % 8u == 0u ? "\n    " : " ", x[k], k + 1u < n ? "," : "");
    }
    fprintf(o->f, "};\n\n");
}

static void gen_driven(gen_out *o, const dmm_model *m)
{
    unsigned k;
    if (m->n_driven == 0u) {
        return;
    }
    fprintf(o->f, "static const uint16_t %s_driven[%u] = {", o->name, (unsigned)m->n_driven);
    for (k = 0; k < m->n_driven; k++) {
        fprintf(o->f, "%s%u%s", k % 8u == 0u ? "\n    " : " ", (unsigned)m->driven[k],
                k + 1u < m->n_driven ? "," : "");
    }
    fprintf(o->f, "};\n\n");
}

static void gen_bars(gen_out *o, const dmm_model *m)
{
    char b[7][40];
    unsigned k;
    fprintf(o->f, "static const dmm_bar %s_bar[%u] = {\n", o->name, (unsigned)m->n_bars);
    for (k = 0; k < m->n_bars; k++) {
        const dmm_bar *x = &m->bar[k];
        fprintf(o->f,
                "    {.node = {%u, %u}, .unk = {%d, %d, %d, %d}, .type = %u, .law = %u,\n"
                "     .d0 = {%s, %s}, .len0 = %s, .stiff = %s,\n"
                "     .inv_lopt = %s, .inv_vmax = %s, .toe = %s},\n",
                x->node[0], x->node[1], x->unk[0], x->unk[1], x->unk[2], x->unk[3],
                x->type, x->law, gen_float(x->d0[0], b[0]), gen_float(x->d0[1], b[1]),
                gen_float(x->len0, b[2]), gen_float(x->stiff, b[3]),
                gen_float(x->inv_lopt, b[4]), gen_float(x->inv_vmax, b[5]),
                gen_float(x->toe, b[6]));
    }
    fprintf(o->f, "};\n\n");
}

static void gen_panels(gen_out *o, const dmm_model *m)
{
    char b[2][40];
    unsigned k;
    if (m->n_panels == 0u) {
        return;
    }
    fprintf(o->f, "static const dmm_panel %s_panel[%u] = {\n", o->name,
            (unsigned)m->n_panels);
    for (k = 0; k < m->n_panels; k++) {
        const dmm_panel *p = &m->panel[k];
        fprintf(o->f,
                "    {.node = {%u, %u, %u, %u},\n"
                "     .unk = {%d, %d, %d, %d, %d, %d, %d, %d}, .lam = %d,\n"
                "     .vol0 = %s, .orient = %s},\n",
                p->node[0], p->node[1], p->node[2], p->node[3], p->unk[0], p->unk[1],
                p->unk[2], p->unk[3], p->unk[4], p->unk[5], p->unk[6], p->unk[7],
                p->lam, gen_float(p->vol0, b[0]), gen_float(p->orient, b[1]));
    }
    fprintf(o->f, "};\n\n");
}

/* The loads in FORCE.DAT order: the order of a load input's columns. */
static void gen_loads(gen_out *o, const dmm_model *m)
{
    char b[40];
    unsigned k;
    if (m->n_loads == 0u) {
        return;
    }
    fprintf(o->f, "/* inputs.load[k] is the magnitude of load k (N) */\n"
                  "static const dmm_load %s_load[%u] = {\n", o->name, (unsigned)m->n_loads);
    for (k = 0; k < m->n_loads; k++) {
        fprintf(o->f, "    {.dof = %u, .magnitude = %s}, /* %u: node %u %c */\n",
                (unsigned)m->load[k].dof, gen_float(m->load[k].magnitude, b), k,
                m->load[k].dof / 2u + 1u, (m->load[k].dof & 1u) ? 'y' : 'x');
    }
    fprintf(o->f, "};\n\n");
}

static void gen_model_struct(gen_out *o, const dmm_model *m)
{
    char b[5][40], panel[80], driven[80], load[80], small[40];
    snprintf(panel, sizeof panel, "%s_panel", o->name);
    snprintf(driven, sizeof driven, "%s_driven", o->name);
    snprintf(load, sizeof load, "%s_load", o->name);
    fprintf(o->f,
            "const dmm_model %s_model = {\n"
            "    .n_nodes = %s_N_NODES,\n    .n_bars = %s_N_BARS,\n"
            "    .n_panels = %s_N_PANELS,\n    .n_unknowns = %s_N_UNKNOWNS,\n"
            "    .origin = %u,\n    .insertion = %u,\n    .force_length = %u,\n"
            "    .act_dynamics = %u,\n"
            "    .jac_kind = %u,\n    .band = %u,\n    .n_driven = %s_N_DRIVEN,\n"
            "    .n_loads = %s_N_LOADS,\n    .tendon = %d,\n"
            "    .jac_len = %s_JAC_LEN,\n    .muscle_len0 = %s,\n    .lambda0 = %s,\n"
            "    .force_scale = %s,\n    .tau_act = %s,\n    .tau_deact = %s,\n",
            o->name, o->up, o->up, o->up, o->up, m->origin, m->insertion,
            m->force_length, m->act_dynamics, m->jac_kind, m->band, o->up, o->up,
            (int)m->tendon, o->up, gen_float(m->muscle_len0, b[0]),
            gen_float(m->lambda0, b[1]), gen_float(m->force_scale, b[2]),
            gen_float(m->tau_act, b[3]), gen_float(m->tau_deact, b[4]));
    snprintf(small, sizeof small, "&dmm_lu_small_%u", (unsigned)m->n_unknowns);
    fprintf(o->f,
            "    .x0 = %s_x0,\n    .unk = %s_unk,\n    .driven = %s,\n    .mass = %s_mass,\n"
            "    .load = %s,\n    .bar = %s_bar,\n    .panel = %s,\n    .lu_small = %s,\n"
            "};\n\n",
            o->name, o->name, m->n_driven != 0u ? driven : "0", o->name,
            m->n_loads != 0u ? load : "0", o->name, m->n_panels != 0u ? panel : "0",
            m->lu_small != 0 ? small : "0");
}

/* The samples of an input series, for the schedule: NAME_WHAT_t[len] and
 * NAME_WHAT_v[cols * len] (column c at c * len, as dmm_series). */
static void gen_series_tables(gen_out *o, const char *what, const dmm_series *sr)
{
    char t[32], v[32];
    if (sr->len == 0u) {
        return;
    }
    snprintf(t, sizeof t, "%s_t", what);
    snprintf(v, sizeof v, "%s_v", what);
    gen_floats(o, t, sr->t, sr->len);
    gen_floats(o, v, sr->v, sr->cols * sr->len);
}

/* The schedule's field of that series (its tables' names). */
static void gen_series(gen_out *o, const char *what, const dmm_series *sr)
{
    if (sr->len == 0u) {
        fprintf(o->f, "    .%s = {.t = 0, .v = 0, .len = 0, .cols = 0},\n", what);
        return;
    }
    fprintf(o->f, "    .%s = {.t = %s_%s_t, .v = %s_%s_v, .len = %u, .cols = %u},\n", what,
            o->name, what, o->name, what, (unsigned)sr->len, (unsigned)sr->cols);
}

static void gen_run(gen_out *o, const dmm_params *p)
{
    char b[6][40];
    if (p->sched.table_len > 0u) {
        gen_floats(o, "act_t", p->sched.table_t, p->sched.table_len);
        gen_floats(o, "act_a", p->sched.table_a, p->sched.table_len);
    }
    gen_series_tables(o, "motion", &p->sched.motion);
    gen_series_tables(o, "loads", &p->sched.loads);
    fprintf(o->f,
            "const dmm_tick_config %s_config = {\n"
            "    .core = {\n        .dt = %s,\n        .theta = %s,\n        .beta = %s,\n"
            "        .gamma = %s,\n        .integrator = %u, /* %s */\n"
            "        .velocity_dependence = %u,\n        .iterations = %s_ITERATIONS,\n",
            o->name, gen_float(p->cfg.dt, b[0]), gen_float(p->cfg.theta, b[1]),
            gen_float(p->cfg.beta, b[2]), gen_float(p->cfg.gamma, b[3]),
            p->cfg.integrator, dmm_integrator_name(p->cfg.integrator),
            p->cfg.velocity_dependence, o->up);
    fprintf(o->f,
            "        .max_iterations = %u,\n        .tol_residual = %s,\n"
            "        .tol_constraint = %s,\n        .max_step = %s,\n"
            "        .schedule = %s_SCHEDULE,\n    },\n"
            "    .fault_after = 0,\n"
            "    .model_hash = %s_MODEL_HASH, /* dmm_tick_init refuses another model */\n"
            "};\n\n",
            (unsigned)p->cfg.max_iterations, gen_float(p->cfg.tol_residual, b[0]),
            gen_float(p->cfg.tol_constraint, b[1]), gen_float(p->cfg.max_step, b[2]), o->up,
            o->up);
    fprintf(o->f,
            "/* The run of the model's files, for a replay (dmm_run.h: what `dmm run`\n"
            " * feeds the core at every step): the time grid, the activation ramp or\n"
            " * table (the excitation with activation dynamics), the motion of the\n"
            " * driven DOFs and the loads in time (empty: held). */\n"
            "const dmm_schedule %s_schedule = {\n"
            "    .start_time = %s,\n    .duration = %s,\n    .dt = %s,\n"
            "    .activation = %s,\n    .ramp_time = %s,\n",
            o->name, gen_float(p->sched.start_time, b[0]),
            gen_float(p->sched.duration, b[1]), gen_float(p->sched.dt, b[2]),
            gen_float(p->sched.activation, b[3]), gen_float(p->sched.ramp_time, b[4]));
    if (p->sched.table_len > 0u) {
        fprintf(o->f, "    .table_t = %s_act_t,\n    .table_a = %s_act_a,\n"
                      "    .table_len = %u,\n",
                o->name, o->name, (unsigned)p->sched.table_len);
    } else {
        fprintf(o->f, "    .table_t = 0,\n    .table_a = 0,\n    .table_len = 0,\n");
    }
    gen_series(o, "motion", &p->sched.motion);
    gen_series(o, "loads", &p->sched.loads);
    fprintf(o->f, "};\n");
}

/* FNV-1a, 64 bits, over each input file's base name and bytes. */
static uint64_t gen_hash_file(uint64_t h, const char *path)
{
    const char *base = strrchr(path, '/');
    FILE *f = fopen(path, "rb");
    int c;
    for (base = base != NULL ? base + 1 : path; *base != '\0'; base++) {
        h = (h ^ (unsigned char)*base) * 1099511628211ull;
    }
    while (f != NULL && (c = getc(f)) != EOF) {
        h = (h ^ (unsigned char)c) * 1099511628211ull;
    }
    if (f != NULL) {
        fclose(f);
    }
    return h;
}

static uint64_t gen_hash(const dmm_input *in)
{
    const char *files[9];
    uint64_t h = 14695981039346656037ull;
    int k;
    files[0] = in->nodes_path;
    files[1] = in->connect_path;
    files[2] = in->support_path;
    files[3] = in->force_path;
    files[4] = in->panel_path;
    files[5] = in->params_path;
    files[6] = in->p.activation_file;
    files[7] = in->p.motion_file;
    files[8] = in->p.load_file;
    for (k = 0; k < 9; k++) {
        if (files[k][0] != '\0') {
            h = gen_hash_file(h, files[k]);
        }
    }
    return h;
}

/* The model's name goes into a C comment: sanitised (dmm_out.h), so that
 * a directory name holding a newline or a comment delimiter cannot end
 * the comment and put code into the firmware. */
static void gen_banner(gen_out *o, const char *what, const char *model_name,
                       uint64_t hash)
{
    char safe[256];
    dmm_out_sanitize(model_name, safe, sizeof safe);
    fprintf(o->f,
            "/*\n * %s_model.%s - generated by dmmgen " DMMGEN_VERSION " from the model\n"
            " * '%s' (input files FNV-1a-64 %016llx).  Do not edit: regenerate\n"
            " * with `make gen` (tools/dmmgen.c).  Units: mm, N, s, t.\n */\n",
            o->name, what, safe, (unsigned long long)hash);
}

/* "SUPPORT.DAT" of a path: the base name, so the tables do not depend on
 * where the model lies. */
static const char *gen_base(const char *path)
{
    const char *b = strrchr(path, '/');
    return b != NULL ? b + 1 : path;
}

/* "u7x": a DOF as the CSV and the input files' labels name it. */
static void gen_dof(unsigned dof, char *buf, size_t cap, int upper)
{
    snprintf(buf, cap, "%c%u%c", upper ? 'U' : 'u', dof / 2u + 1u,
             (dof & 1u) ? (upper ? 'Y' : 'y') : (upper ? 'X' : 'x'));
}

/* The model's inputs: the counts, what each entry is (driven DOFs in
 * SUPPORT.DAT order, loads in FORCE.DAT order, with index macros), a
 * struct with arrays of exactly those sizes, its rest value and the
 * dmm_inputs it stands for. */
static void gen_inputs(gen_out *o, const dmm_input *in)
{
    const dmm_model *m = &in->model;
    char dof[16], b[40];
    unsigned k;
    int mtu = dmm_tick_mtu_model(m);
    fprintf(o->f,
            "/* Identity of the model (dmm_tick_model_hash): %s_config carries it,\n"
            " * and dmm_tick_init refuses the config with another model. */\n"
            "#define %s_MODEL_HASH 0x%08lxu\n\n",
            o->name, o->up, (unsigned long)dmm_tick_model_hash(m));
    fprintf(o->f,
            "/* The muscle-tendon length at rest, |muscle_len0| (mm): the origin-\n"
            " * insertion distance along x%s.  %s_MTU_DRIVEN is 1 when\n"
            " * dmm_tick_step_mtu() can drive the model: its one driven DOF is the\n"
            " * insertion's x (node %u) and the origin (node %u) is fixed in x. */\n"
            "#define %s_MUSCLE_LEN0 %s\n#define %s_MTU_DRIVEN %d\n\n",
            m->muscle_len0 < 0.0f ? " (mirrored: the insertion lies at smaller x)" : "",
            o->up, (unsigned)m->insertion + 1u, (unsigned)m->origin + 1u, o->up,
            gen_float(m->muscle_len0 < 0.0f ? -m->muscle_len0 : m->muscle_len0, b), o->up,
            mtu);
    fprintf(o->f,
            "/* The inputs of a tick (dmm_inputs), at its end time:\n"
            " *   excitation  in [0, 1]: %s\n",
            m->act_dynamics == (uint8_t)DMM_ACT_FIRST_ORDER
                ? "the excitation, through first-order activation dynamics"
                : "the activation itself (no activation dynamics)");
    if (m->n_driven == 0u) {
        fprintf(o->f, " *   drive       none: no DOF is driven (SUPPORT.DAT value 2)\n");
    }
    for (k = 0; k < m->n_driven; k++) {
        unsigned d = m->driven[k];
        gen_dof(d, dof, sizeof dof, 0);
        fprintf(o->f, " *   drive[%u]    node %u %c (%s), %s line %u: displacement (mm)\n", k,
                d / 2u + 1u, (d & 1u) ? 'y' : 'x', dof, gen_base(in->support_path),
                (unsigned)in->support_line[d]);
    }
    if (m->n_loads == 0u) {
        fprintf(o->f, " *   load        none: no FORCE.DAT line\n");
    }
    for (k = 0; k < m->n_loads; k++) {
        unsigned d = m->load[k].dof;
        gen_dof(d, dof, sizeof dof, 0);
        fprintf(o->f, " *   load[%u]     node %u %c (%s), %s line %u: magnitude (N), %.9g at rest\n",
                k, d / 2u + 1u, (d & 1u) ? 'y' : 'x', dof, gen_base(in->force_path),
                (unsigned)in->force_line[d], (double)m->load[k].magnitude);
    }
    fprintf(o->f, " * Their indices by DOF: */\n");
    for (k = 0; k < m->n_driven; k++) {
        gen_dof(m->driven[k], dof, sizeof dof, 1);
        fprintf(o->f, "#define %s_DRIVE_%s %uu\n", o->up, dof, k);
    }
    for (k = 0; k < m->n_loads; k++) {
        gen_dof(m->load[k].dof, dof, sizeof dof, 1);
        fprintf(o->f, "#define %s_LOAD_%s %uu\n", o->up, dof, k);
    }
    fprintf(o->f,
            "\n/* The inputs with the model's sizes: fill them every tick and pass\n"
            " * %s_inputs_to_dmm(&in) to dmm_tick_step_inputs(). */\n"
            "typedef struct {\n    float excitation;\n", o->name);
    if (m->n_driven != 0u) {
        fprintf(o->f, "    float drive[%s_N_DRIVEN]; /* mm, %s_DRIVE_* */\n", o->up, o->up);
    } else {
        fprintf(o->f, "    float drive[1];  /* unused: no driven DOF */\n");
    }
    if (m->n_loads != 0u) {
        fprintf(o->f, "    float load[%s_N_LOADS];  /* N, %s_LOAD_* */\n", o->up, o->up);
    } else {
        fprintf(o->f, "    float load[1];   /* unused: no load */\n");
    }
    fprintf(o->f, "} %s_inputs;\n\n", o->name);
    fprintf(o->f,
            "/* At rest: excitation 0, the driven DOFs at 0, the loads at their\n"
            " * FORCE.DAT magnitudes:  %s_inputs in = %s_INPUTS_REST; */\n"
            "#define %s_INPUTS_REST {0.0f, {", o->name, o->up, o->up);
    for (k = 0; k < (m->n_driven != 0u ? m->n_driven : 1u); k++) {
        fprintf(o->f, "%s0.0f", k != 0u ? ", " : "");
    }
    fprintf(o->f, "}, {");
    for (k = 0; k < (m->n_loads != 0u ? m->n_loads : 1u); k++) {
        fprintf(o->f, "%s%s", k != 0u ? ", " : "",
                m->n_loads != 0u ? gen_float(m->load[k].magnitude, b) : "0.0f");
    }
    fprintf(o->f, "}}\n\n");
    fprintf(o->f,
            "/* The dmm_inputs of in (its arrays, not a copy: in must outlive the\n"
            " * call it is passed to). */\n"
            "static inline dmm_inputs %s_inputs_to_dmm(const %s_inputs *in)\n{\n"
            "    dmm_inputs x;\n    x.excitation = in->excitation;\n"
            "    x.drive = %s\n    x.load = %s\n    return x;\n}\n\n",
            o->name, o->name, m->n_driven != 0u ? "in->drive;" : "0; /* no driven DOF */",
            m->n_loads != 0u ? "in->load;" : "0; /* no load: the model's */");
}

/* NAME_SCHEDULE: dmm_settings.schedule, with its letters (PARAMS.DAT's
 * schedule key: N exact Newton, C chord, B Broyden) in a comment. */
static void gen_schedule_macro(gen_out *o, const dmm_settings *c, unsigned iters)
{
    char word[DMM_SCHEDULE_LEN + 1u];
    unsigned k;
    for (k = 0; k < DMM_SCHEDULE_LEN && k < iters; k++) {
        word[k] = "NCB?"[DMM_SCHEDULE_KIND(c->schedule, k)];
    }
    word[k] = '\0';
    fprintf(o->f, "/* schedule = %s%s */\n#define %s_SCHEDULE 0x%08lxu\n", word,
            iters > DMM_SCHEDULE_LEN ? " (then N)" : "", o->up, (unsigned long)c->schedule);
}

static void gen_header(gen_out *o, const dmm_input *in, const char *model_name,
                       uint64_t hash)
{
    const dmm_model *m = &in->model;
    unsigned iters = in->p.cfg.iterations != 0u ? in->p.cfg.iterations
                                                : (unsigned)DMM_TICK_ITERATIONS;
    gen_banner(o, "h", model_name, hash);
    fprintf(o->f, "#ifndef DMM_GEN_%s_MODEL_H\n#define DMM_GEN_%s_MODEL_H\n\n", o->up,
            o->up);
    fprintf(o->f, "#include \"dmm.h\"\n#include \"dmm_run.h\"\n#include \"dmm_tick.h\"\n\n");
    fprintf(o->f,
            "#if DMM_MODEL_FORMAT != %d\n#error \"%s_model.h was generated for model "
            "format %d: regenerate it with dmmgen (make gen)\"\n#endif\n\n",
            DMM_MODEL_FORMAT, o->name, DMM_MODEL_FORMAT);
    fprintf(o->f, "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n");
    fprintf(o->f,
            "#define %s_N_NODES %uu\n#define %s_N_BARS %uu\n#define %s_N_PANELS %uu\n"
            "#define %s_N_UNKNOWNS %uu\n#define %s_N_DRIVEN %uu\n#define %s_N_LOADS %uu\n"
            "#define %s_JAC_LEN %luu\n#define %s_ITERATIONS %uu\n#define %s_STEPS %luu\n",
            o->up, (unsigned)m->n_nodes, o->up, (unsigned)m->n_bars, o->up,
            (unsigned)m->n_panels, o->up, (unsigned)m->n_unknowns, o->up,
            (unsigned)m->n_driven, o->up, (unsigned)m->n_loads, o->up,
            (unsigned long)m->jac_len, o->up, iters, o->up, (unsigned long)in->p.steps);
    {
        /* the period the tables were made for: NAME_DT in seconds, and
           in whole microseconds for a preprocessor check of the caller's
           control period (docs/library.md) */
        char b[40];
        double us = (double)in->p.cfg.dt * 1.0e6;
        fprintf(o->f,
                "/* The time step the configuration carries (s), and in microseconds,\n"
                " * rounded: #if %s_DT_US != 1000 #error ... #endif checks a 1 kHz loop. */\n"
                "#define %s_DT %s\n#define %s_DT_US %luu\n",
                o->up, o->up, gen_float(in->p.cfg.dt, b), o->up,
                (unsigned long)(us + 0.5));
    }
    if (m->lu_small != 0) {
        fprintf(o->f,
                "/* 1: the Jacobian's %u unknowns are factored by the LU written out for\n"
                " * that size (dmm_lu_small_%u, which an image with this model links). */\n",
                (unsigned)m->n_unknowns, (unsigned)m->n_unknowns);
    } else {
        fprintf(o->f, "/* 0: the general LU loops (more than 6 unknowns, a band, or\n"
                      " * --set lu_small=0): this model links no unrolled LU. */\n");
    }
    fprintf(o->f, "#define %s_LU_SMALL %uu\n", o->up, m->lu_small != 0 ? 1u : 0u);
    gen_proof_comment(o->f, &in->p.cfg);
    gen_schedule_macro(o, &in->p.cfg, iters);
    fprintf(o->f,
            "/* Caller storage (dmm_storage), as dmm_state_len(), dmm_work_len() and\n"
            " * dmm_index_len() of this model give it:\n"
            " *   float %s_state[%s_STATE_LEN], %s_work[%s_WORK_LEN];\n"
            " *   uint16_t %s_index[%s_INDEX_LEN]; */\n"
            "#define %s_STATE_LEN %luu\n#define %s_WORK_LEN %luu\n#define %s_INDEX_LEN %luu\n\n",
            o->name, o->up, o->name, o->up, o->name, o->up, o->up,
            (unsigned long)dmm_state_len(m), o->up, (unsigned long)dmm_work_len(m), o->up,
            (unsigned long)dmm_index_len(m));
    gen_inputs(o, in);
    fprintf(o->f,
            "extern const dmm_model %s_model;\nextern const dmm_tick_config %s_config;\n"
            "extern const dmm_schedule %s_schedule;\n\n"
            "#ifdef __cplusplus\n}\n#endif\n\n#endif /* DMM_GEN_%s_MODEL_H */\n",
            o->name, o->name, o->name, o->up);
}

static void gen_source(gen_out *o, const dmm_input *in, const char *model_name,
                       uint64_t hash)
{
    const dmm_model *m = &in->model;
    gen_banner(o, "c", model_name, hash);
    fprintf(o->f, "#include \"%s_model.h\"\n\n", o->name);
    gen_floats(o, "x0", m->x0, 2u * m->n_nodes);
    gen_ints(o, "unk", m->unk, 2u * m->n_nodes);
    gen_driven(o, m);
    gen_floats(o, "mass", m->mass, m->n_nodes);
    gen_loads(o, m);
    gen_bars(o, m);
    gen_panels(o, m);
    fprintf(o->f,
            "/* The tables have the sizes the macros say. */\n"
            "typedef char %s_check_nodes[sizeof %s_x0 == 2u * %s_N_NODES * sizeof(float) ? 1 : -1];\n"
            "typedef char %s_check_bars[sizeof %s_bar == %s_N_BARS * sizeof(dmm_bar) ? 1 : -1];\n",
            o->name, o->name, o->up, o->name, o->name, o->up);
    if (m->jac_kind == (uint8_t)DMM_JAC_BAND) {
        fprintf(o->f,
                "typedef char %s_check_jac[%s_JAC_LEN == (3u * %uu + 1u) * %s_N_UNKNOWNS ? 1 : -1];\n\n",
                o->name, o->up, (unsigned)m->band, o->up);
    } else {
        fprintf(o->f,
                "typedef char %s_check_jac[%s_JAC_LEN == %s_N_UNKNOWNS * %s_N_UNKNOWNS ? 1 : -1];\n\n",
                o->name, o->up, o->up, o->up);
    }
    gen_model_struct(o, m);
    gen_run(o, &in->p);
}

/* Writes NAME_model.EXT of dir to out, a temporary (dmm_out.h) committed
 * with its pair; returns 0 or -1. */
static int gen_write(dmm_out *out, const char *dir, const char *name, const char *ext,
                     const char *up, const dmm_input *in, const char *model_name,
                     uint64_t hash)
{
    char path[DMM_OUT_PATH];
    gen_out o;
    snprintf(path, sizeof path, "%s/%s_model.%s", dir, name, ext);
    if (dmm_out_open(out, "dmmgen", path) != 0) {
        return -1;
    }
    o.f = out->f;
    o.name = name;
    snprintf(o.up, sizeof o.up, "%s", up);
    if (ext[0] == 'h') {
        gen_header(&o, in, model_name, hash);
    } else {
        gen_source(&o, in, model_name, hash);
    }
    return 0;
}

/* Names the generated C cannot use: the library's own prefix (NAME_model
 * would be the type dmm_model, NAME_config dmm_tick_config, the macros
 * DMM_...), and C keywords (C23's included), which a future table might
 * use alone. */
static int gen_name_reserved(const char *name)
{
    static const char *const words[] = {
        "auto", "break", "case", "char", "const", "continue", "default", "do",
        "double", "else", "enum", "extern", "float", "for", "goto", "if", "inline",
        "int", "long", "register", "restrict", "return", "short", "signed", "sizeof",
        "static", "struct", "switch", "typedef", "union", "unsigned", "void",
        "volatile", "while", "alignas", "alignof", "bool", "constexpr", "false",
        "nullptr", "static_assert", "thread_local", "true", "typeof", "typeof_unqual"};
    size_t k;
    if (strcmp(name, "dmm") == 0 || strncmp(name, "dmm_", 4) == 0) {
        return 1;
    }
    for (k = 0; k < sizeof words / sizeof words[0]; k++) {
        if (strcmp(name, words[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

static void gen_name_err(const char *name, const char *why)
{
    char shown[64];
    size_t k;
    /* the name as given, its control bytes as '?', cut at 40 */
    for (k = 0; k < 40u && name[k] != '\0'; k++) {
        unsigned char c = (unsigned char)name[k];
        char ch = name[k];
        if (c < 0x20u || c == 0x7Fu) {
            ch = '?';
        }
        shown[k] = ch;
    }
    shown[k] = '\0';
    fprintf(stderr, "dmmgen: --name '%s%s': %s (a C identifier in lower case)\n", shown,
            name[k] != '\0' ? "..." : "", why);
}

static int gen_name_ok(const char *name, char *up, size_t cap)
{
    size_t k, n = strlen(name);
    if (n == 0 || n >= cap || !(islower((unsigned char)name[0]))) {
        gen_name_err(name, n == 0 ? "empty"
                           : n >= cap ? "too long"
                                      : "it must begin with a lower-case letter");
        return 0;
    }
    if (gen_name_reserved(name)) {
        fprintf(stderr, "dmmgen: --name '%s': reserved (the library's prefix dmm, dmm_..., "
                        "or a C keyword); choose another\n", name);
        return 0;
    }
    for (k = 0; k < n; k++) {
        unsigned char c = (unsigned char)name[k];
        if (!(islower(c) || isdigit(c) || c == '_')) {
            gen_name_err(name, "only lower-case letters, digits and _");
            return 0;
        }
        up[k] = (char)toupper(c);
    }
    up[n] = '\0';
    return 1;
}

static int gen_usage(void)
{
    fprintf(stderr, "usage: dmmgen MODEL_DIR --name NAME -o DIR [--set key=value]...\n"
                    "  NAME: a C identifier in lower case (tables NAME_model, NAME_config,\n"
                    "  NAME_schedule; macros NAME_N_NODES, NAME_MEM_LEN, ...)\n");
    return 2;
}

/* -o DIR: an existing directory (a symbolic link to one is followed: the
 * files written in it obey dmm_out.h's rule). */
static int gen_out_dir(const char *out)
{
    struct stat st;
    if (strcmp(out, "-") == 0 || stat(out, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "dmmgen: -o %s: %s\n", out,
                strcmp(out, "-") == 0 ? "the tables are two files: give a directory"
                : errno == ENOENT     ? "no such directory"
                                      : "not a directory");
        return -1;
    }
    return 0;
}

static int gen_main(int argc, char **argv)
{
    const char *sets[64], *dir = NULL, *name = NULL, *out = NULL, *base;
    char up[64];
    dmm_out pair[2];
    int n_sets = 0, i;
    uint64_t hash;
    dmm_err e;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--name") == 0 && i + 1 < argc) {
            name = argv[++i];
        } else if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc && n_sets < 64) {
            sets[n_sets++] = argv[++i];
        } else if (argv[i][0] != '-' && dir == NULL) {
            dir = argv[i];
        } else {
            return gen_usage();
        }
    }
    if (dir == NULL || name == NULL || out == NULL || !gen_name_ok(name, up, sizeof up)) {
        return gen_usage();
    }
    if (dmm_read_model(dir, sets, n_sets, &gen_in, &e) != 0) {
        fprintf(stderr, "dmmgen: %s\n", e.msg);
        return 2;
    }
    if (!gen_in.p.given[DMM_KEY_INTEGRATOR]) {
        gen_in.p.cfg.integrator = (uint8_t)DMM_BDF2; /* the controller's (SPEC.md 6) */
    } else if (gen_in.model.n_driven > 0u && gen_in.p.cfg.integrator == (uint8_t)DMM_WILSON) {
        /* what it asked for, said once: docs/robustness.md's hostile lengths */
        fprintf(stderr, "dmmgen: note: %s drives a DOF with wilson; a controller should run "
                        "bdf2 (SPEC.md 6): under lengths that jump, Wilson-theta refuses "
                        "far more ticks (docs/robustness.md has the runs)\n",
                dir);
    }
    gen_choose(&gen_in.model, &gen_in.p.cfg,
               gen_in.p.given[DMM_KEY_ITERATIONS] || gen_in.p.given[DMM_KEY_SCHEDULE]);
    if (gen_out_dir(out) != 0) {
        return 2;
    }
    base = strrchr(dir, '/');
    base = base != NULL && base[1] != '\0' ? base + 1 : dir;
    hash = gen_hash(&gen_in);
    memset(pair, 0, sizeof pair);
    pair[0].slot = pair[1].slot = -1;
    /* both files, or neither: one commit renames the pair (dmm_out.h) */
    if (gen_write(&pair[0], out, name, "h", up, &gen_in, base, hash) != 0 ||
        gen_write(&pair[1], out, name, "c", up, &gen_in, base, hash) != 0) {
        dmm_out_discard(pair, 2);
        return 2;
    }
    return dmm_out_commit(pair, 2, "dmmgen") == 0 ? 0 : 2;
}

int main(int argc, char **argv)
{
    dmm_out_std_init();
    return dmm_out_std_done("dmmgen", gen_main(argc, argv));
}
