/*
 * dmm_params.c - PARAMS.DAT keys (SPEC.md section 8), their defaults and
 * ranges, --set overrides, and the activation file.
 */
#include "dmm_params.h"
#include "dmm_signal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

const char *const dmm_key_name[DMM_KEY_COUNT] = {
    "e_sheath", "e_tendon", "sigma_max", "vmax", "density", "activation",
    "start_time", "duration", "dt", "ramp_time", "activation_file",
    "integrator", "theta", "beta", "gamma", "velocity_dependence",
    "force_length", "optimum_muscle_length", "origin_node", "insertion_node",
    "iterations", "jacobian", "sheath_law", "tendon_law", "sheath_toe_strain",
    "tendon_toe_strain", "passive", "activation_dynamics", "tau_act", "tau_deact",
    "excitation_file", "motion_file", "load_file", "max_isometric_force", "schedule",
    "lu_small"};

/* Bounds of what the builder can turn into finite single-precision
 * constants (docs/file-formats.md). */
#define DMM_PARAMS_VMAX_MIN 1.0e-3f
#define DMM_PARAMS_LAMBDA0_MIN 1.0e-3
#define DMM_PARAMS_LAMBDA0_MAX 1.0e3

static const char *const dmm_integrators[5] = {"wilson", "newmark", "velocity",
                                               "static", "bdf2"};

const char *dmm_integrator_name(int integrator)
{
    return integrator >= 0 && integrator < 5 ? dmm_integrators[integrator] : "?";
}

/* words[0], words[1], ... joined by ", " into buf. */
static const char *dmm_params_join(const char *const *words, int n, char *buf, size_t cap)
{
    size_t len = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < n && len < cap; i++) {
        int w = snprintf(buf + len, cap - len, "%s%s", i > 0 ? ", " : "", words[i]);
        len += w > 0 ? (size_t)w : 0u;
    }
    return buf;
}

/* Raw "key = value" strings, before they are parsed. */
typedef struct {
    char value[DMM_KEY_COUNT][DMM_TEXT_PATH];
} dmm_raw;

static char *dmm_trim(char *s)
{
    char *end;
    while (isspace((unsigned char)*s)) {
        s++;
    }
    end = s + strlen(s);
    while (end > s && isspace((unsigned char)end[-1])) {
        *--end = '\0';
    }
    return s;
}

static int dmm_key_find(const char *name)
{
    int k;
    for (k = 0; k < DMM_KEY_COUNT; k++) {
        if (dmm_text_ieq(name, dmm_key_name[k])) {
            return k;
        }
    }
    return -1;
}

/* Splits "key = value"; stores it as coming from path:line. */
static int dmm_params_assign(dmm_input *in, dmm_raw *raw, char *text,
                             const char *path, uint32_t line, int is_set,
                             dmm_err *e)
{
    char *eq = strchr(text, '=');
    char *key, *val;
    int k;
    if (eq == NULL) {
        dmm_err_set(e, path, line, "expected 'key = value', found '%s'", text);
        return -1;
    }
    *eq = '\0';
    key = dmm_trim(text);
    val = dmm_trim(eq + 1);
    k = dmm_key_find(key);
    if (k < 0) {
        char known[600];
        dmm_err_set(e, path, line, "unknown key '%s' (known: %s)", key,
                    dmm_params_join(dmm_key_name, DMM_KEY_COUNT, known, sizeof known));
        return -1;
    }
    if (val[0] == '\0') {
        dmm_err_set(e, path, line, "%s has no value", dmm_key_name[k]);
        return -1;
    }
    if (!is_set && in->p.given[k]) {
        dmm_err_set(e, path, line, "%s is already set on line %u", dmm_key_name[k],
                    (unsigned)in->p.src[k].line);
        return -1;
    }
    in->p.given[k] = 1;
    snprintf(in->p.src[k].path, sizeof in->p.src[k].path, "%s", path);
    in->p.src[k].line = line;
    snprintf(in->p.src[k].text, sizeof in->p.src[k].text, "%s = %s", dmm_key_name[k], val);
    snprintf(raw->value[k], sizeof raw->value[k], "%s", val);
    return 0;
}

static int dmm_params_file(dmm_input *in, dmm_raw *raw, dmm_err *e)
{
    dmm_text t;
    char *line;
    int rc = 0;
    if (in->params_path[0] == '\0') {
        return 0;
    }
    if (dmm_text_open(&t, in->params_path, e) != 0) {
        return -1;
    }
    while (rc == 0 && (line = dmm_text_next(&t)) != NULL) {
        rc = dmm_params_assign(in, raw, line, in->params_path, t.line, 0, e);
    }
    dmm_text_close(&t);
    return rc;
}

static int dmm_params_sets(dmm_input *in, dmm_raw *raw, const char *const *sets,
                           int n_sets, dmm_err *e)
{
    int i;
    for (i = 0; i < n_sets; i++) {
        char buf[DMM_TEXT_PATH];
        char where[DMM_TEXT_PATH + 16];
        snprintf(buf, sizeof buf, "%s", sets[i]);
        snprintf(where, sizeof where, "--set '%s'", sets[i]);
        if (dmm_params_assign(in, raw, buf, where, 0, 1, e) != 0) {
            return -1;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- values */

typedef struct {
    dmm_input *in;
    dmm_raw *raw;
    dmm_err *e;
} dmm_pctx;

static const dmm_param_src *dmm_src(const dmm_pctx *c, int k)
{
    return &c->in->p.src[k];
}

/* A float key: parsed when given, else left at its default. */
static int dmm_pfloat(const dmm_pctx *c, int k, float *out)
{
    if (!c->in->p.given[k]) {
        return 0;
    }
    return dmm_text_float(c->raw->value[k], dmm_key_name[k], dmm_src(c, k)->path,
                          dmm_src(c, k)->line, out, c->e);
}

static int dmm_pint(const dmm_pctx *c, int k, long lo, long hi, long *out)
{
    if (!c->in->p.given[k]) {
        return 0;
    }
    return dmm_text_int(c->raw->value[k], dmm_key_name[k], dmm_src(c, k)->path,
                        dmm_src(c, k)->line, lo, hi, out, c->e);
}

/* A word key: the index of the value among words[n]. */
static int dmm_pword(const dmm_pctx *c, int k, const char *const *words, int n,
                     int *out)
{
    int i;
    if (!c->in->p.given[k]) {
        return 0;
    }
    for (i = 0; i < n; i++) {
        if (dmm_text_ieq(c->raw->value[k], words[i])) {
            *out = i;
            return 0;
        }
    }
    {
        char list[200];
        dmm_err_set(c->e, dmm_src(c, k)->path, dmm_src(c, k)->line,
                    "%s '%s' is not one of: %s", dmm_key_name[k], c->raw->value[k],
                    dmm_params_join(words, n, list, sizeof list));
    }
    return -1;
}

/* A range failure on key k: "path:line: key = value: must be ...". */
static int dmm_prange(const dmm_pctx *c, int k, int ok, const char *rule)
{
    if (ok) {
        return 0;
    }
    if (!c->in->p.given[k]) {
        dmm_err_set(c->e, c->in->params_path, 0, "%s (default): %s",
                    dmm_key_name[k], rule);
    } else {
        dmm_err_set(c->e, dmm_src(c, k)->path, dmm_src(c, k)->line, "%s: %s",
                    dmm_src(c, k)->text, rule);
    }
    return -1;
}

static int dmm_params_material(const dmm_pctx *c)
{
    dmm_material *m = &c->in->p.mat;
    int fl = 0;
    if (dmm_pfloat(c, DMM_KEY_E_SHEATH, &m->e_sheath) != 0 ||
        dmm_pfloat(c, DMM_KEY_E_TENDON, &m->e_tendon) != 0 ||
        dmm_pfloat(c, DMM_KEY_SIGMA_MAX, &m->sigma_max) != 0 ||
        dmm_pfloat(c, DMM_KEY_VMAX, &m->vmax) != 0 ||
        dmm_pfloat(c, DMM_KEY_DENSITY, &m->density) != 0 ||
        dmm_pfloat(c, DMM_KEY_OPTIMUM_MUSCLE_LENGTH, &m->optimum_muscle_length) != 0) {
        return -1;
    }
    {
        static const char *const words[2] = {"parabola", "piecewise"};
        if (dmm_pword(c, DMM_KEY_FORCE_LENGTH, words, 2, &fl) != 0) {
            return -1;
        }
        m->force_length = (uint8_t)fl;
    }
    if (dmm_prange(c, DMM_KEY_E_SHEATH, m->e_sheath > 0.0f, "must be > 0") ||
        dmm_prange(c, DMM_KEY_E_TENDON, m->e_tendon > 0.0f, "must be > 0") ||
        dmm_prange(c, DMM_KEY_SIGMA_MAX, m->sigma_max >= 0.0f, "must be >= 0") ||
        dmm_prange(c, DMM_KEY_VMAX, m->vmax >= DMM_PARAMS_VMAX_MIN,
                   "must be >= 0.001 (optimum fibre lengths per second)") ||
        dmm_prange(c, DMM_KEY_DENSITY, m->density >= 0.0f, "must be >= 0") ||
        dmm_prange(c, DMM_KEY_OPTIMUM_MUSCLE_LENGTH,
                   !c->in->p.given[DMM_KEY_OPTIMUM_MUSCLE_LENGTH] ||
                       m->optimum_muscle_length > 0.0f,
                   "must be > 0")) {
        return -1;
    }
    return 0;
}

/* The laws of SPEC.md section 3 and the activation dynamics of 6a. */
static int dmm_params_laws(const dmm_pctx *c)
{
    static const char *const laws[2] = {"linear", "toe"};
    static const char *const passive[2] = {"thesis", "tension_only"};
    static const char *const dyn[2] = {"off", "first_order"};
    dmm_material *m = &c->in->p.mat;
    int sl = 0, tl = 0, pv = 0, ad = 0;
    if (dmm_pword(c, DMM_KEY_SHEATH_LAW, laws, 2, &sl) != 0 ||
        dmm_pword(c, DMM_KEY_TENDON_LAW, laws, 2, &tl) != 0 ||
        dmm_pword(c, DMM_KEY_PASSIVE, passive, 2, &pv) != 0 ||
        dmm_pword(c, DMM_KEY_ACTIVATION_DYNAMICS, dyn, 2, &ad) != 0 ||
        dmm_pfloat(c, DMM_KEY_SHEATH_TOE_STRAIN, &m->sheath_toe_strain) != 0 ||
        dmm_pfloat(c, DMM_KEY_TENDON_TOE_STRAIN, &m->tendon_toe_strain) != 0 ||
        dmm_pfloat(c, DMM_KEY_TAU_ACT, &m->tau_act) != 0 ||
        dmm_pfloat(c, DMM_KEY_TAU_DEACT, &m->tau_deact) != 0) {
        return -1;
    }
    m->sheath_law = (uint8_t)sl;
    m->tendon_law = (uint8_t)tl;
    m->passive = (uint8_t)pv;
    m->act_dynamics = (uint8_t)ad;
    if (dmm_prange(c, DMM_KEY_SHEATH_TOE_STRAIN,
                   m->sheath_toe_strain > 0.0f && m->sheath_toe_strain < 1.0f,
                   "must be > 0 and < 1") ||
        dmm_prange(c, DMM_KEY_TENDON_TOE_STRAIN,
                   m->tendon_toe_strain > 0.0f && m->tendon_toe_strain < 1.0f,
                   "must be > 0 and < 1") ||
        dmm_prange(c, DMM_KEY_TAU_ACT, m->tau_act > 0.0f, "must be > 0 (s)") ||
        dmm_prange(c, DMM_KEY_TAU_DEACT, m->tau_deact > 0.0f, "must be > 0 (s)")) {
        return -1;
    }
    return 0;
}

/* lambda0 = |L_m0| / optimum_muscle_length must be a plausible ratio: the
 * builder divides a bar's length by it, and by the product vmax l_opt, so
 * a denormal optimum length (1e-45) or a huge one would divide by zero in
 * single precision. */
static int dmm_params_lambda0(const dmm_pctx *c)
{
    const dmm_material *m = &c->in->p.mat;
    const float *xy = c->in->xy;
    double lm0 = fabs((double)xy[2 * m->insertion] - (double)xy[2 * m->origin]);
    double lambda0;
    char rule[200];
    if (!c->in->p.given[DMM_KEY_OPTIMUM_MUSCLE_LENGTH] || lm0 == 0.0) {
        return 0; /* the ratio is 1; a muscle without length is the builder's error */
    }
    lambda0 = lm0 / (double)m->optimum_muscle_length; /* > 0: checked before */
    snprintf(rule, sizeof rule,
             "must be within 1/1000 and 1000 times the muscle's reference length "
             "|x_insertion - x_origin| = %g mm",
             lm0);
    return dmm_prange(c, DMM_KEY_OPTIMUM_MUSCLE_LENGTH,
                      lambda0 >= DMM_PARAMS_LAMBDA0_MIN && lambda0 <= DMM_PARAMS_LAMBDA0_MAX,
                      rule);
}

static int dmm_params_nodes(const dmm_pctx *c)
{
    dmm_material *m = &c->in->p.mat;
    long hi = (long)c->in->n_nodes;
    long o = 1, s = hi;
    if (dmm_pint(c, DMM_KEY_ORIGIN_NODE, 1, hi, &o) != 0 ||
        dmm_pint(c, DMM_KEY_INSERTION_NODE, 1, hi, &s) != 0) {
        return -1;
    }
    if (o == s) {
        return dmm_prange(c, c->in->p.given[DMM_KEY_INSERTION_NODE]
                                 ? DMM_KEY_INSERTION_NODE
                                 : DMM_KEY_ORIGIN_NODE,
                          0, "origin and insertion must be different nodes");
    }
    m->origin = (int32_t)(o - 1);
    m->insertion = (int32_t)(s - 1);
    return dmm_params_lambda0(c);
}

/* schedule = a word of one letter per fixed iteration (SPEC.md s. 7,
 * dmm.h DMM_ITER_*): N exact Newton, C chord, B Broyden; iterations is
 * its length when not given, and must equal it when given. */
static int dmm_params_iteration_schedule(const dmm_pctx *c)
{
    dmm_settings *cfg = &c->in->p.cfg;
    const char *w = c->raw->value[DMM_KEY_SCHEDULE];
    uint32_t k, n, sc = 0u, run_b = 0u, run_c = 0u;
    if (!c->in->p.given[DMM_KEY_SCHEDULE]) {
        return 0;
    }
    n = (uint32_t)strlen(w);
    if (dmm_prange(c, DMM_KEY_SCHEDULE, n >= 1u && n <= DMM_SCHEDULE_LEN,
                   "must be 1 to 16 letters, one per iteration: N (exact Newton), "
                   "C (chord), B (Broyden)")) {
        return -1;
    }
    for (k = 0; k < n; k++) {
        int ch = toupper((unsigned char)w[k]);
        uint32_t kind = ch == 'N' ? DMM_ITER_NEWTON
                                  : (ch == 'C' ? DMM_ITER_CHORD
                                               : (ch == 'B' ? DMM_ITER_BROYDEN : 3u));
        if (dmm_prange(c, DMM_KEY_SCHEDULE, kind != 3u,
                       "letters N (exact Newton), C (chord), B (Broyden) only") ||
            dmm_prange(c, DMM_KEY_SCHEDULE, k > 0u || kind == DMM_ITER_NEWTON,
                       "the first iteration must be N: a step starts with no "
                       "factorisation")) {
            return -1;
        }
        run_b = kind == DMM_ITER_NEWTON ? 0u : run_b + (kind == DMM_ITER_BROYDEN);
        run_c = kind == DMM_ITER_NEWTON ? 0u : run_c + (kind == DMM_ITER_CHORD);
        if (dmm_prange(c, DMM_KEY_SCHEDULE, run_b == 0u || run_c == 0u,
                       "after an N, all C or all B, not both") ||
            dmm_prange(c, DMM_KEY_SCHEDULE, run_b <= DMM_BROYDEN_MAX,
                       "at most 3 B after an N")) {
            return -1;
        }
        sc |= kind << (2u * k);
    }
    if (!c->in->p.given[DMM_KEY_ITERATIONS]) {
        cfg->iterations = (uint16_t)n;
    } else if (dmm_prange(c, DMM_KEY_SCHEDULE, cfg->iterations == n,
                          "needs one letter per iteration (iterations)")) {
        return -1;
    }
    cfg->schedule = sc;
    return 0;
}

/* The Jacobian's storage and whether a small one takes the LU written
 * out for its size (docs/model.md, "The linear solve"). */
static int dmm_params_linear(const dmm_pctx *c)
{
    static const char *const kinds[3] = {"auto", "dense", "band"};
    static const char *const onoff[8] = {"on", "off", "yes", "no", "true", "false",
                                         "1", "0"};
    int jk = 0, small = 0;
    if (dmm_pword(c, DMM_KEY_JACOBIAN, kinds, 3, &jk) != 0 ||
        dmm_pword(c, DMM_KEY_LU_SMALL, onoff, 8, &small) != 0) {
        return -1;
    }
    c->in->p.jacobian = (uint8_t)jk;
    c->in->p.no_lu_small = (uint8_t)(small % 2);
    return 0;
}

static int dmm_params_solver(const dmm_pctx *c)
{
    dmm_settings *cfg = &c->in->p.cfg;
    static const char *const onoff[8] = {"on", "off", "yes", "no", "true", "false",
                                         "1", "0"};
    int integ = 0, vd = 0;
    long it = 0;
    if (dmm_pfloat(c, DMM_KEY_DT, &cfg->dt) != 0 ||
        dmm_pfloat(c, DMM_KEY_THETA, &cfg->theta) != 0 ||
        dmm_pfloat(c, DMM_KEY_BETA, &cfg->beta) != 0 ||
        dmm_pfloat(c, DMM_KEY_GAMMA, &cfg->gamma) != 0 ||
        dmm_pword(c, DMM_KEY_INTEGRATOR, dmm_integrators, 5, &integ) != 0 ||
        dmm_pword(c, DMM_KEY_VELOCITY_DEPENDENCE, onoff, 8, &vd) != 0 ||
        dmm_pint(c, DMM_KEY_ITERATIONS, -2147483647L, 2147483647L, &it) != 0) {
        return -1;
    }
    cfg->integrator = (uint8_t)integ;
    cfg->velocity_dependence = (uint8_t)((vd % 2) == 0);
    if (dmm_prange(c, DMM_KEY_DT, cfg->dt > 0.0f, "must be > 0") ||
        dmm_prange(c, DMM_KEY_DT, cfg->dt >= DMM_DT_MIN && cfg->dt <= DMM_DT_MAX,
                   "must be from 1e-6 to 1e7 s (the core's bounds, DMM_DT_MIN/MAX)") ||
        dmm_prange(c, DMM_KEY_THETA, cfg->theta >= 1.0f, "must be >= 1") ||
        dmm_prange(c, DMM_KEY_THETA, cfg->theta <= DMM_THETA_MAX, "must be <= 10") ||
        dmm_prange(c, DMM_KEY_BETA, cfg->beta > 0.0f, "must be > 0") ||
        dmm_prange(c, DMM_KEY_BETA, cfg->beta <= DMM_NEWMARK_MAX, "must be <= 10") ||
        dmm_prange(c, DMM_KEY_GAMMA, cfg->gamma >= 0.0f, "must be >= 0") ||
        dmm_prange(c, DMM_KEY_GAMMA, cfg->gamma <= DMM_NEWMARK_MAX, "must be <= 10") ||
        dmm_prange(c, DMM_KEY_ITERATIONS,
                   !c->in->p.given[DMM_KEY_ITERATIONS] || (it >= 1 && it <= 1000),
                   "must be a whole number from 1 to 1000")) {
        return -1;
    }
    if (dmm_params_linear(c) != 0) {
        return -1;
    }
    cfg->iterations = (uint16_t)it; /* a fixed count: the device's commit rule */
    return dmm_params_iteration_schedule(c);
}

static int dmm_params_schedule(const dmm_pctx *c)
{
    dmm_schedule *s = &c->in->p.sched;
    dmm_params *p = &c->in->p;
    s->dt = p->cfg.dt;
    if (dmm_pfloat(c, DMM_KEY_ACTIVATION, &s->activation) != 0 ||
        dmm_pfloat(c, DMM_KEY_START_TIME, &s->start_time) != 0 ||
        dmm_pfloat(c, DMM_KEY_DURATION, &s->duration) != 0) {
        return -1;
    }
    s->ramp_time = 40.0f * s->dt; /* the thesis program's history() */
    if (dmm_pfloat(c, DMM_KEY_RAMP_TIME, &s->ramp_time) != 0) {
        return -1;
    }
    if (dmm_prange(c, DMM_KEY_ACTIVATION, s->activation >= 0.0f && s->activation <= 1.0f,
                   "must be within [0, 1]") ||
        dmm_prange(c, DMM_KEY_RAMP_TIME, s->ramp_time >= 0.0f, "must be >= 0") ||
        dmm_prange(c, DMM_KEY_DURATION, s->duration > s->start_time,
                   "must be later than start_time")) {
        return -1;
    }
    p->steps = dmm_run_steps(s);
    if (dmm_prange(c, DMM_KEY_DURATION, p->steps >= 1u,
                   "(duration - start_time) / dt rounds to zero steps") ||
        dmm_prange(c, DMM_KEY_DT, dmm_run_grid_valid(s, p->steps),
                   "too fine for the run's length: the core keeps time in single "
                   "precision, and consecutive times near the end would not differ "
                   "(at most 2^24 steps, and dt above the float spacing of the largest "
                   "|time|, twice it when start_time is not 0; at 1 ms, 16384 s from 0)")) {
        return -1;
    }
    return 0;
}

/* max_isometric_force: F0 (N) of the normalised force column force_norm =
 * muscle_force / F0 (docs/file-formats.md); it changes nothing else.  At
 * least 1e-6 N, so that the column is finite for every force a run can
 * give (below 1e-37 it was inf from the second row on); at most 1e9 N,
 * the bound of a load. */
static int dmm_params_outputs(const dmm_pctx *c)
{
    float f0 = 0.0f;
    if (dmm_pfloat(c, DMM_KEY_MAX_ISOMETRIC_FORCE, &f0) != 0 ||
        dmm_prange(c, DMM_KEY_MAX_ISOMETRIC_FORCE,
                   !c->in->p.given[DMM_KEY_MAX_ISOMETRIC_FORCE] ||
                       (f0 >= 1.0e-6f && f0 <= 1.0e9f),
                   "must be between 1e-6 and 1e9 (N)")) {
        return -1;
    }
    c->in->p.max_isometric_force = f0;
    return 0;
}

/* ---------------------------------------------------------- activation file */

/* The activation file named in PARAMS.DAT (dmm_signal: relative to the
 * model directory, plain text or OpenSim storage, values in [0, 1]). */
/* ------------------------------------------------------------ input files */

/* One input file of PARAMS key `key` (SPEC.md 8): located beside the model,
 * read with spec into sig, whose resolved path goes to path. */
static int dmm_inputs_file(dmm_input *in, const dmm_raw *raw, int key,
                           const dmm_signal_spec *spec, dmm_signal *sig, char *path,
                           dmm_err *e)
{
    const dmm_param_src *src = &in->p.src[key];
    sig->len = 0u;
    if (dmm_signal_locate(in->dir, raw->value[key], dmm_key_name[key], src->path,
                          src->line, path, e) != 0) {
        return -1;
    }
    return dmm_signal_read(path, spec, sig, e);
}

/* A key that needs another: "key = value: needs ..." at its line. */
static int dmm_inputs_refuse(const dmm_input *in, int key, const char *why, dmm_err *e)
{
    const dmm_param_src *src = &in->p.src[key];
    dmm_err_set(e, src->path, src->line, "%s: %s", src->text, why);
    return -1;
}

/* The activation or excitation file: the activation itself, or with
 * first-order dynamics the excitation (SPEC.md 6, 6a); never both. */
static int dmm_inputs_activation(dmm_input *in, const dmm_raw *raw, dmm_err *e)
{
    static const char *const act_label[1] = {"activation"};
    static const char *const exc_label[1] = {"excitation"};
    const dmm_params *p = &in->p;
    int act = p->given[DMM_KEY_ACTIVATION_FILE], exc = p->given[DMM_KEY_EXCITATION_FILE];
    int key = exc ? DMM_KEY_EXCITATION_FILE : DMM_KEY_ACTIVATION_FILE;
    dmm_signal_spec spec = {1u, exc ? exc_label : act_label, exc ? "excitation" : "activation",
                            0.0f, 1.0f};
    dmm_signal sig = {NULL, in->act_t, in->act_a, 0u, 0u, DMM_READER_MAX_SAMPLES, NULL};
    if (act && exc) {
        const dmm_param_src *a = &p->src[DMM_KEY_ACTIVATION_FILE];
        char why[DMM_TEXT_PATH + 96];
        if (a->line != 0u) {
            snprintf(why, sizeof why, "activation_file is given too (%s:%u): give one of them",
                     a->path, (unsigned)a->line);
        } else {
            snprintf(why, sizeof why, "activation_file is given too (%s): give one of them",
                     a->path);
        }
        return dmm_inputs_refuse(in, DMM_KEY_EXCITATION_FILE, why, e);
    }
    if (act && p->mat.act_dynamics == (uint8_t)DMM_ACT_FIRST_ORDER) {
        return dmm_inputs_refuse(in, DMM_KEY_ACTIVATION_FILE,
                                 "with activation_dynamics = first_order the file "
                                 "gives the excitation: name it excitation_file", e);
    }
    if (!act && !exc) {
        return 0;
    }
    if (dmm_inputs_file(in, raw, key, &spec, &sig, in->p.activation_file, e) != 0) {
        return -1;
    }
    in->n_act = sig.len;
    in->p.sched.table_t = in->act_t;
    in->p.sched.table_a = in->act_a;
    in->p.sched.table_len = in->n_act;
    return 0;
}

/* Labels "u<k>x" / "u<k>y" of the driven DOFs or "load<l>" of the loads. */
static void dmm_inputs_labels(const dmm_input *in, int motion, char (*buf)[16],
                              const char **label)
{
    uint32_t k, n = motion ? in->n_driven : in->n_loads;
    for (k = 0; k < n; k++) {
        if (motion) {
            dmm_dof_label(in->driven[k], buf[k], 16);
        } else {
            snprintf(buf[k], 16, "load%u", (unsigned)(k + 1u));
        }
        label[k] = buf[k];
    }
}

/* SPEC.md 6a: a driven DOF starts at rest in the reference geometry, so
 * its motion at start_time must be 0 (within 1e-6 mm). */
static int dmm_inputs_motion_start(const dmm_input *in, const dmm_signal *sig,
                                   const char (*label)[16], dmm_err *e)
{
    float t0 = in->p.sched.start_time;
    uint32_t k, ln = 0, s;
    for (s = 0; s < sig->len && ln == 0u; s++) {
        ln = sig->t[s] >= t0 ? in->motion_line[s] : 0u;
    }
    if (ln == 0u) {
        ln = in->motion_line[sig->len - 1u];
    }
    for (k = 0; k < sig->cols; k++) {
        float u0 = dmm_signal_at(sig, k, t0);
        if (!(fabsf(u0) <= 1.0e-6f)) {
            dmm_err_set(e, sig->path, ln,
                        "motion %s is %g mm at start_time = %g s, not 0: the model "
                        "starts at rest in its reference geometry (SPEC.md 6a)",
                        label[k], (double)u0, (double)t0);
            return -1;
        }
    }
    return 0;
}

/* A motion or load file of cols columns into the series dst: the label
 * of each column, a capacity that fits DMM_READER_MAX_VALUES, the read. */
static int dmm_inputs_series(dmm_input *in, const dmm_raw *raw, int motion,
                             dmm_signal *sig, dmm_signal_spec *spec, char (*buf)[16],
                             dmm_series *dst, dmm_err *e)
{
    static const char *label[DMM_MAX_DOFS];
    int key = motion ? DMM_KEY_MOTION_FILE : DMM_KEY_LOAD_FILE;
    spec->cols = motion ? in->n_driven : in->n_loads;
    spec->labels = label;
    sig->cap = (uint32_t)DMM_READER_MAX_VALUES / spec->cols;
    sig->cap = sig->cap < DMM_READER_MAX_SAMPLES ? sig->cap : DMM_READER_MAX_SAMPLES;
    dmm_inputs_labels(in, motion, buf, label);
    if (dmm_inputs_file(in, raw, key, spec, sig, motion ? in->p.motion_file : in->p.load_file,
                        e) != 0) {
        return -1;
    }
    dst->t = sig->t;
    dst->v = sig->v;
    dst->len = sig->len;
    dst->cols = sig->cols;
    return 0;
}

/* motion_file, one column per driven DOF; every driven DOF needs one. */
static int dmm_inputs_motion(dmm_input *in, const dmm_raw *raw, dmm_err *e)
{
    static char buf[DMM_MAX_DOFS][16];
    dmm_signal sig = {NULL, in->motion_t, in->motion_v, 0u, 0u, 0u, in->motion_line};
    dmm_signal_spec spec = {0u, NULL, "motion", -1.0e6f, 1.0e6f};
    if (!in->p.given[DMM_KEY_MOTION_FILE]) {
        if (in->n_driven == 0u) {
            return 0;
        }
        dmm_err_set(e, in->support_path, in->support_line[in->driven[0]],
                    "node %u direction %u is driven (support value 2) but PARAMS.DAT "
                    "names no motion_file",
                    (unsigned)(in->driven[0] / 2u + 1u), (unsigned)(in->driven[0] % 2u + 1u));
        return -1;
    }
    if (in->n_driven == 0u) {
        return dmm_inputs_refuse(in, DMM_KEY_MOTION_FILE,
                                 "no DOF is driven (SUPPORT.DAT value 2)", e);
    }
    if (dmm_inputs_series(in, raw, 1, &sig, &spec, buf, &in->p.sched.motion, e) != 0 ||
        dmm_inputs_motion_start(in, &sig, (const char(*)[16])buf, e) != 0) {
        memset(&in->p.sched.motion, 0, sizeof in->p.sched.motion);
        return -1;
    }
    return 0;
}

/* load_file, one column per FORCE.DAT line. */
static int dmm_inputs_loads(dmm_input *in, const dmm_raw *raw, dmm_err *e)
{
    static char buf[DMM_MAX_DOFS][16];
    dmm_signal sig = {NULL, in->load_t, in->load_v, 0u, 0u, 0u, NULL};
    dmm_signal_spec spec = {0u, NULL, "load", -1.0e9f, 1.0e9f};
    if (!in->p.given[DMM_KEY_LOAD_FILE]) {
        return 0;
    }
    if (in->n_loads == 0u) {
        return dmm_inputs_refuse(in, DMM_KEY_LOAD_FILE,
                                 "the model has no loads (no FORCE.DAT lines)", e);
    }
    return dmm_inputs_series(in, raw, 0, &sig, &spec, buf, &in->p.sched.loads, e);
}

static void dmm_params_defaults(dmm_params *p)
{
    p->mat = dmm_material_default();
    p->cfg = dmm_settings_default(0.025f);
    p->sched.start_time = 0.0f;
    p->sched.duration = 1.0f;
    p->sched.dt = 0.025f;
    p->sched.activation = 1.0f;
    p->sched.ramp_time = 0.0f;
    p->sched.table_t = NULL;
    p->sched.table_a = NULL;
    p->sched.table_len = 0u;
    p->max_isometric_force = 0.0f;
    memset(&p->sched.motion, 0, sizeof p->sched.motion);
    memset(&p->sched.loads, 0, sizeof p->sched.loads);
}

int dmm_params_read(dmm_input *in, const char *const *sets, int n_sets,
                    dmm_err *e)
{
    dmm_raw raw; /* 21 KiB of stack */
    dmm_pctx c;
    memset(&raw, 0, sizeof raw);
    c.in = in;
    c.raw = &raw;
    c.e = e;
    dmm_params_defaults(&in->p);
    if (dmm_params_file(in, &raw, e) != 0 || dmm_params_sets(in, &raw, sets, n_sets, e) != 0 ||
        dmm_params_material(&c) != 0 || dmm_params_laws(&c) != 0 ||
        dmm_params_nodes(&c) != 0 || dmm_params_solver(&c) != 0 ||
        dmm_params_schedule(&c) != 0 || dmm_params_outputs(&c) != 0) {
        return -1;
    }
    return dmm_inputs_activation(in, &raw, e) != 0 || dmm_inputs_motion(in, &raw, e) != 0 ||
                   dmm_inputs_loads(in, &raw, e) != 0
               ? -1
               : 0;
}

int dmm_params_build_error(const dmm_input *in, const dmm_build_report *r,
                           dmm_err *e)
{
    if (r->error == DMM_BUILD_MUSCLE_LENGTH) {
        dmm_err_set(e, in->nodes_path, in->node_line[r->other],
                    "the insertion (node %d) and the origin (node %d) have the same "
                    "x coordinate: the muscle has no length along x (set "
                    "origin_node / insertion_node in PARAMS.DAT)",
                    r->other + 1, r->item + 1);
    } else {
        /* what the reader's own checks refuse first: named by its file anyway */
        const char *path = in->params_path[0] != '\0' ? in->params_path : in->dir;
        uint32_t line = 0;
        if (r->error == DMM_BUILD_BAR_NODE || r->error == DMM_BUILD_BAR_TYPE) {
            path = in->connect_path;
            line = in->bar_line[r->item];
        } else if (r->error == DMM_BUILD_TOO_MANY_BARS) {
            path = in->connect_path;
        } else if (r->error == DMM_BUILD_BAD_COORDINATE) {
            path = in->nodes_path;
            line = in->node_line[r->item];
        } else if (r->error == DMM_BUILD_TOO_MANY_NODES) {
            path = in->nodes_path;
        } else if (r->error == DMM_BUILD_TOO_MANY_PANELS) {
            path = in->panel_path;
        } else if (r->error == DMM_BUILD_BAD_FORCE) {
            path = in->force_path;
        }
        dmm_err_set(e, path, line, "%s (item %d)", r->what, r->item + 1);
    }
    return -1;
}
