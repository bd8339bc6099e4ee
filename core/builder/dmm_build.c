/*
 * dmm_build.c - model description -> dmm_model: validation, derived
 * constants (SPEC.md sections 1, 3, 5) and a banded unknown ordering.
 */
#include "dmm_build.h"

#include "dmm_math.h"
#include "dmm_order.h"
#include "dmm_panel.h"

#define DMM_PI 3.14159265358979f

dmm_material dmm_material_default(void)
{
    dmm_material m;
    m.e_sheath = 600.0f;
    m.e_tendon = 1200.0f;
    m.sigma_max = 0.4f;
    m.vmax = 8.0f;
    m.density = 1.0e-9f;
    m.optimum_muscle_length = 0.0f;
    m.force_length = (uint8_t)DMM_FL_PARABOLA;
    m.passive = (uint8_t)DMM_PASSIVE_THESIS;
    m.sheath_law = (uint8_t)DMM_LAW_LINEAR;
    m.tendon_law = (uint8_t)DMM_LAW_LINEAR;
    m.sheath_toe_strain = 0.02f;
    m.tendon_toe_strain = 0.02f;
    m.act_dynamics = (uint8_t)DMM_ACT_DIRECT;
    m.tau_act = 0.01f;
    m.tau_deact = 0.04f;
    m.origin = -1;
    m.insertion = -1;
    return m;
}

dmm_desc dmm_desc_default(void)
{
    dmm_desc d;
    d.n_nodes = d.n_bars = d.n_panels = 0u;
    d.xy = 0;
    d.fixed = 0;
    d.force = 0;
    d.load_dof = 0;
    d.n_loads = 0u;
    d.driven = 0;
    d.n_driven = 0u;
    d.bar = 0;
    d.panel = 0;
    d.mat = dmm_material_default();
    d.jacobian = 0u;
    d.no_lu_small = 0u;
    return d;
}

static dmm_build_error dmm_build_fail(dmm_build_report *r, dmm_build_error e,
                                      int32_t item, int32_t other,
                                      const char *what)
{
    if (r != 0) {
        r->error = e;
        r->item = item;
        r->other = other;
        r->what = what;
    }
    return e;
}

static dmm_build_error dmm_build_check_counts(const dmm_desc *d,
                                              dmm_build_report *r)
{
    if (d->n_nodes < 2u || d->n_nodes > (uint32_t)DMM_MAX_NODES) {
        return dmm_build_fail(r, DMM_BUILD_TOO_MANY_NODES, (int32_t)d->n_nodes,
                              DMM_MAX_NODES, "node count outside 2..DMM_MAX_NODES");
    }
    if (d->n_bars < 1u || d->n_bars > (uint32_t)DMM_MAX_BARS) {
        return dmm_build_fail(r, DMM_BUILD_TOO_MANY_BARS, (int32_t)d->n_bars,
                              DMM_MAX_BARS, "bar count outside 1..DMM_MAX_BARS");
    }
    if (d->n_panels > (uint32_t)DMM_MAX_PANELS) {
        return dmm_build_fail(r, DMM_BUILD_TOO_MANY_PANELS, (int32_t)d->n_panels,
                              DMM_MAX_PANELS, "panel count above DMM_MAX_PANELS");
    }
    return DMM_BUILD_OK;
}

static dmm_build_error dmm_build_check_material(const dmm_material *m,
                                                dmm_build_report *r)
{
    if (!dmm_positive(m->e_sheath) || !dmm_positive(m->e_tendon) ||
        !dmm_positive(m->vmax) || !(m->sigma_max >= 0.0f) ||
        !dmm_isfinite(m->sigma_max) || !(m->density >= 0.0f) ||
        !dmm_isfinite(m->density) || !dmm_isfinite(m->optimum_muscle_length) ||
        m->force_length > (uint8_t)DMM_FL_PIECEWISE ||
        m->passive > (uint8_t)DMM_PASSIVE_TENSION_ONLY ||
        m->sheath_law > (uint8_t)DMM_LAW_TOE || m->tendon_law > (uint8_t)DMM_LAW_TOE ||
        !(m->sheath_toe_strain > 0.0f && m->sheath_toe_strain < 1.0f) ||
        !(m->tendon_toe_strain > 0.0f && m->tendon_toe_strain < 1.0f) ||
        m->act_dynamics > (uint8_t)DMM_ACT_FIRST_ORDER || !dmm_positive(m->tau_act) ||
        !dmm_positive(m->tau_deact)) {
        return dmm_build_fail(r, DMM_BUILD_MATERIAL, 0, 0,
                              "material constant out of range");
    }
    return DMM_BUILD_OK;
}

static dmm_build_error dmm_build_check_nodes(const dmm_desc *d,
                                             dmm_build_report *r)
{
    uint32_t k;
    for (k = 0; k < d->n_nodes; k++) {
        if (!dmm_isfinite(d->xy[2 * k]) || !dmm_isfinite(d->xy[2 * k + 1])) {
            return dmm_build_fail(r, DMM_BUILD_BAD_COORDINATE, (int32_t)k, 0,
                                  "coordinate is not a finite number");
        }
    }
    for (k = 0; d->force != 0 && k < 2u * d->n_nodes; k++) {
        if (!dmm_isfinite(d->force[k])) {
            return dmm_build_fail(r, DMM_BUILD_BAD_FORCE, (int32_t)k, 0,
                                  "force is not a finite number");
        }
    }
    return DMM_BUILD_OK;
}

/* The length scale of bar k's "zero length": its nodes' largest
 * coordinate magnitude (the float spacing there is what a length below
 * 1e-6 of it cannot be told from).  The bar's own, not the model's: with
 * one node far away, every short bar elsewhere was refused as of zero
 * length (and the first of them named). */
static float dmm_build_bar_scale(const dmm_desc *d, uint32_t i, uint32_t j)
{
    float a = dmm_maxf(dmm_absf(d->xy[2 * i]), dmm_absf(d->xy[2 * i + 1]));
    float b = dmm_maxf(dmm_absf(d->xy[2 * j]), dmm_absf(d->xy[2 * j + 1]));
    return dmm_maxf(a, b);
}

/* A bar's cross-section (mm^2): a fibre bundle's pi D^2 / 4, a sheath's
 * or tendon's D h (SPEC.md s. 3). */
static float dmm_build_bar_area(const dmm_desc_bar *b)
{
    return b->type == (uint8_t)DMM_BAR_FIBRE ? 0.25f * DMM_PI * b->diameter * b->diameter
                                             : b->diameter * b->depth;
}

/* A bar whose cross-section, or whose largest force or axial stiffness,
 * is 0 in single precision although its sizes are positive (a diameter
 * of 1e-40 mm: sigma_max pi D^2 / 4 underflows), would carry nothing. */
static int dmm_build_bar_underflows(const dmm_desc *d, const dmm_desc_bar *b, float len)
{
    const dmm_material *m = &d->mat;
    float area = dmm_build_bar_area(b);
    if (!(area > 0.0f)) {
        return 1;
    }
    if (b->type == (uint8_t)DMM_BAR_FIBRE) {
        return m->sigma_max > 0.0f && !(m->sigma_max * area > 0.0f);
    }
    {
        float e = b->type == (uint8_t)DMM_BAR_SHEATH ? m->e_sheath : m->e_tendon;
        /* a length that is not finite is told apart later (dmm_model_check) */
        return dmm_isfinite(len) && !(e * area / len > 0.0f);
    }
}

static dmm_build_error dmm_build_check_bar(const dmm_desc *d, uint32_t k,
                                           dmm_build_report *r)
{
    const dmm_desc_bar *b = &d->bar[k];
    uint32_t i = b->node[0];
    uint32_t j = b->node[1];
    uint32_t m;
    float dx, dy, len;
    if (i >= d->n_nodes || j >= d->n_nodes) {
        return dmm_build_fail(r, DMM_BUILD_BAR_NODE, (int32_t)k, 0,
                              "bar refers to a node that does not exist");
    }
    if (b->type < 1u || b->type > 3u) {
        return dmm_build_fail(r, DMM_BUILD_BAR_TYPE, (int32_t)k, 0,
                              "bar type must be 1 (fibre), 2 (sheath) or 3 (tendon)");
    }
    if (!dmm_positive(b->diameter) || !dmm_positive(b->depth)) {
        return dmm_build_fail(r, DMM_BUILD_BAR_SIZE, (int32_t)k, 0,
                              "bar diameter and depth must be positive");
    }
    dx = d->xy[2 * j] - d->xy[2 * i];
    dy = d->xy[2 * j + 1] - d->xy[2 * i + 1];
    len = sqrtf(dx * dx + dy * dy);
    if (i == j || !(len > 1.0e-6f * dmm_build_bar_scale(d, i, j))) {
        return dmm_build_fail(r, DMM_BUILD_BAR_ZERO_LENGTH, (int32_t)k, 0,
                              "bar has zero length");
    }
    if (dmm_build_bar_underflows(d, b, len)) {
        return dmm_build_fail(r, DMM_BUILD_BAR_SIZE, (int32_t)k, 1,
                              "bar cross-section or stiffness is 0 in single precision");
    }
    for (m = 0; m < k; m++) {
        if (dmm_desc_bar_joins(&d->bar[m], b->node[0], b->node[1])) {
            return dmm_build_fail(r, DMM_BUILD_BAR_DUPLICATE, (int32_t)k,
                                  (int32_t)m, "bar repeats an earlier bar");
        }
    }
    return DMM_BUILD_OK;
}

/* Is there a bar of the given type between nodes a and b? */
static int dmm_build_has_bar(const dmm_desc *d, uint32_t a, uint32_t b,
                             uint8_t type)
{
    uint32_t k;
    for (k = 0; k < d->n_bars; k++) {
        const dmm_desc_bar *x = &d->bar[k];
        if (dmm_desc_bar_joins(x, a, b) && x->type == type) {
            return 1;
        }
    }
    return 0;
}

static dmm_build_error dmm_build_check_panel_geometry(const dmm_desc *d,
                                                      uint32_t k,
                                                      dmm_build_report *r)
{
    dmm_panel_geom g;
    float p[8];
    int c;
    dmm_panel_gather(d->panel[k].node, d->xy, 0, p);
    if (dmm_panel_eval_into(p, &g, 0.0f, 0) != 0 || !(g.vol > 0.0f) ||
        !(dmm_absf(g.sine) > 1.0e-3f)) {
        return dmm_build_fail(r, DMM_BUILD_PANEL_DEGENERATE, (int32_t)k, 0,
                              "panel is degenerate (zero volume or zero pinnation)");
    }
    for (c = 0; c < 4; c++) {
        if (!(g.s[c] * g.sine > 0.0f)) {
            return dmm_build_fail(r, DMM_BUILD_PANEL_TWISTED, (int32_t)k, c,
                                  "panel is twisted: its corner sines differ in sign");
        }
    }
    return DMM_BUILD_OK;
}

/* Do the node pairs (a, b) and (c, e) name the same bar? */
static int dmm_build_same_pair(uint32_t a, uint32_t b, uint32_t c, uint32_t e)
{
    return (a == c && b == e) || (a == e && b == c);
}

static dmm_build_error dmm_build_check_panel(const dmm_desc *d, uint32_t k,
                                             dmm_build_report *r)
{
    static const uint8_t edge[4][3] = {
        {0, 1, DMM_BAR_FIBRE}, {2, 3, DMM_BAR_FIBRE},
        {0, 2, DMM_BAR_SHEATH}, {1, 3, DMM_BAR_SHEATH}};
    const uint16_t *n = d->panel[k].node;
    int a, b;
    for (a = 0; a < 4; a++) {
        if (n[a] >= d->n_nodes) {
            return dmm_build_fail(r, DMM_BUILD_PANEL_NODE, (int32_t)k, a,
                                  "panel refers to a node that does not exist");
        }
        for (b = 0; b < a; b++) {
            if (n[a] == n[b]) {
                return dmm_build_fail(r, DMM_BUILD_PANEL_NODE, (int32_t)k, a,
                                      "panel uses the same node twice");
            }
        }
    }
    for (a = 0; a < 4; a++) {
        if (!dmm_build_has_bar(d, n[edge[a][0]], n[edge[a][1]], edge[a][2])) {
            return dmm_build_fail(r, DMM_BUILD_PANEL_EDGE, (int32_t)k, a,
                                  "panel edge is not the bar SPEC.md requires");
        }
    }
    for (b = 0; b < (int)k; b++) {
        const uint16_t *o = d->panel[b].node;
        /* the same two fibres, in either order or direction: its volume
           and constraint counted twice */
        int f1 = dmm_build_same_pair(o[0], o[1], n[0], n[1]) ||
                 dmm_build_same_pair(o[0], o[1], n[2], n[3]);
        int f2 = dmm_build_same_pair(o[2], o[3], n[0], n[1]) ||
                 dmm_build_same_pair(o[2], o[3], n[2], n[3]);
        if (f1 && f2) {
            return dmm_build_fail(r, DMM_BUILD_PANEL_DUPLICATE, (int32_t)k, b,
                                  "panel repeats an earlier panel");
        }
    }
    return dmm_build_check_panel_geometry(d, k, r);
}

static dmm_build_error dmm_build_check_muscle(const dmm_desc *d,
                                              uint32_t *origin,
                                              uint32_t *insertion,
                                              dmm_build_report *r)
{
    int32_t o = d->mat.origin < 0 ? 0 : d->mat.origin;
    int32_t s = d->mat.insertion < 0 ? (int32_t)d->n_nodes - 1 : d->mat.insertion;
    if (o >= (int32_t)d->n_nodes || s >= (int32_t)d->n_nodes || o == s) {
        return dmm_build_fail(r, DMM_BUILD_MUSCLE_NODES, o, s,
                              "origin and insertion must be two existing nodes");
    }
    if (!(d->xy[2 * s] != d->xy[2 * o])) {
        return dmm_build_fail(r, DMM_BUILD_MUSCLE_LENGTH, o, s,
                              "insertion and origin have the same x coordinate");
    }
    *origin = (uint32_t)o;
    *insertion = (uint32_t)s;
    return DMM_BUILD_OK;
}

/* Is DOF q in list[0..n-1] before position `before`? */
static int dmm_build_listed(const uint16_t *list, uint32_t before, uint16_t q)
{
    uint32_t k;
    for (k = 0; k < before; k++) {
        if (list[k] == q) {
            return 1;
        }
    }
    return 0;
}

/* The driven DOFs (not unknowns, each once, not loaded: a driven DOF's
 * reaction is what the driver applies) and the load list (each DOF once). */
static dmm_build_error dmm_build_check_inputs(const dmm_desc *d, dmm_build_report *r)
{
    uint32_t k, nd = 2u * d->n_nodes;
    for (k = 0; d->load_dof != 0 && k < d->n_loads; k++) {
        uint16_t q = d->load_dof[k];
        if (q >= nd || dmm_build_listed(d->load_dof, k, q)) {
            return dmm_build_fail(r, DMM_BUILD_LOAD, (int32_t)k, 0,
                                  "load on a DOF that does not exist, or twice");
        }
    }
    for (k = 0; k < d->n_driven; k++) {
        uint16_t q = d->driven[k];
        if (q >= nd || !d->fixed[q] || dmm_build_listed(d->driven, k, q)) {
            return dmm_build_fail(r, DMM_BUILD_DRIVEN, (int32_t)q, 0,
                                  "driven DOF out of range, free, or listed twice");
        }
        if ((d->load_dof != 0 && dmm_build_listed(d->load_dof, d->n_loads, q)) ||
            (d->load_dof == 0 && d->force != 0 && d->force[q] != 0.0f)) {
            return dmm_build_fail(r, DMM_BUILD_DRIVEN_LOAD, (int32_t)q, 0,
                                  "a driven DOF cannot also carry a load");
        }
    }
    return DMM_BUILD_OK;
}

static dmm_build_error dmm_build_validate(const dmm_desc *d, uint32_t *origin,
                                          uint32_t *insertion,
                                          dmm_build_report *r)
{
    dmm_build_error e = dmm_build_check_counts(d, r);
    uint32_t k;
    if (e == DMM_BUILD_OK) {
        e = dmm_build_check_material(&d->mat, r);
    }
    if (e == DMM_BUILD_OK) {
        e = dmm_build_check_nodes(d, r);
    }
    if (e != DMM_BUILD_OK) {
        return e;
    }
    for (k = 0; k < d->n_bars && e == DMM_BUILD_OK; k++) {
        e = dmm_build_check_bar(d, k, r);
    }
    for (k = 0; k < d->n_panels && e == DMM_BUILD_OK; k++) {
        e = dmm_build_check_panel(d, k, r);
    }
    if (e == DMM_BUILD_OK) {
        e = dmm_build_check_muscle(d, origin, insertion, r);
    }
    if (e == DMM_BUILD_OK) {
        e = dmm_build_check_inputs(d, r);
    }
    return e;
}

/* Bars: reference geometry, stiffness, fibre optimum length; node masses. */
static void dmm_build_bars(const dmm_desc *d, float lambda0,
                           dmm_model_store *s)
{
    const dmm_material *m = &d->mat;
    uint32_t k;
    for (k = 0; k < d->n_nodes; k++) {
        s->mass[k] = 0.0f;
    }
    for (k = 0; k < d->n_bars; k++) {
        const dmm_desc_bar *b = &d->bar[k];
        dmm_bar *o = &s->bar[k];
        uint32_t i = b->node[0];
        uint32_t j = b->node[1];
        float area, len, half;
        o->node[0] = b->node[0];
        o->node[1] = b->node[1];
        o->type = b->type;
        o->law = 0u;
        o->toe = 0.0f;
        o->d0[0] = d->xy[2 * j] - d->xy[2 * i];
        o->d0[1] = d->xy[2 * j + 1] - d->xy[2 * i + 1];
        len = sqrtf(o->d0[0] * o->d0[0] + o->d0[1] * o->d0[1]);
        o->len0 = len;
        area = dmm_build_bar_area(b);
        if (b->type == (uint8_t)DMM_BAR_FIBRE) {
            float lopt = len / lambda0;
            o->stiff = m->sigma_max * area;
            o->inv_lopt = 1.0f / lopt;
            o->inv_vmax = 1.0f / (m->vmax * lopt);
            o->law = m->passive;
        } else {
            int sheath = b->type == (uint8_t)DMM_BAR_SHEATH;
            float e = sheath ? m->e_sheath : m->e_tendon;
            o->stiff = e * area / len;
            o->inv_lopt = 0.0f;
            o->inv_vmax = 0.0f;
            o->law = sheath ? m->sheath_law : m->tendon_law;
            if (o->law == (uint8_t)DMM_LAW_TOE) {
                o->toe = (sheath ? m->sheath_toe_strain : m->tendon_toe_strain) * len;
            }
        }
        half = 0.5f * m->density * area * len;
        s->mass[i] += half;
        s->mass[j] += half;
    }
}

static float dmm_build_force_scale(const dmm_desc *d, const dmm_model_store *s,
                                   uint32_t n_loads)
{
    float big = 0.0f;
    uint32_t k;
    for (k = 0; k < d->n_bars; k++) {
        const dmm_bar *b = &s->bar[k];
        float f = b->type == (uint8_t)DMM_BAR_FIBRE ? b->stiff
                                                    : 0.01f * b->stiff * b->len0;
        big = dmm_maxf(big, f);
    }
    for (k = 0; k < n_loads; k++) {
        big = dmm_maxf(big, dmm_absf(s->load[k].magnitude));
    }
    return big > 0.0f ? big : 1.0f;
}

/* The load list: the DOFs of load_dof in order, or every DOF with a
 * nonzero force in DOF order.  Returns its length. */
static uint32_t dmm_build_loads(const dmm_desc *d, dmm_model_store *s)
{
    uint32_t k, n = 0;
    if (d->load_dof != 0) {
        for (k = 0; k < d->n_loads; k++) {
            uint16_t q = d->load_dof[k];
            s->load[n].dof = q;
            s->load[n++].magnitude = d->force != 0 ? d->force[q] : 0.0f;
        }
        return n;
    }
    for (k = 0; d->force != 0 && k < 2u * d->n_nodes; k++) {
        if (d->force[k] != 0.0f) {
            s->load[n].dof = (uint16_t)k;
            s->load[n++].magnitude = d->force[k];
        }
    }
    return n;
}

/* The one tendon bar that ends at the insertion, or -1. */
static int16_t dmm_build_tendon(const dmm_desc *d, uint32_t insertion)
{
    int16_t found = -1;
    uint32_t k;
    for (k = 0; k < d->n_bars; k++) {
        const dmm_desc_bar *b = &d->bar[k];
        if (b->type == (uint8_t)DMM_BAR_TENDON &&
            (b->node[0] == insertion || b->node[1] == insertion)) {
            if (found >= 0) {
                return -1;
            }
            found = (int16_t)k;
        }
    }
    return found;
}

static void dmm_build_panels(const dmm_desc *d, dmm_model_store *s)
{
    uint32_t k;
    for (k = 0; k < d->n_panels; k++) {
        dmm_panel *o = &s->panel[k];
        dmm_panel_geom g;
        float p[8];
        int c;
        for (c = 0; c < 4; c++) {
            o->node[c] = d->panel[k].node[c];
        }
        dmm_panel_gather(o->node, d->xy, 0, p);
        (void)dmm_panel_eval_into(p, &g, 0.0f, 0);
        o->vol0 = g.vol;
        o->orient = g.sine > 0.0f ? 1.0f : -1.0f;
    }
}

/* Copies each bar's and panel's unknown indices out of the DOF map. */
static void dmm_build_unknown_refs(const dmm_desc *d, dmm_model_store *s)
{
    uint32_t k;
    int c;
    for (k = 0; k < d->n_bars; k++) {
        dmm_bar *b = &s->bar[k];
        for (c = 0; c < 2; c++) {
            b->unk[2 * c] = s->unk[2u * b->node[c]];
            b->unk[2 * c + 1] = s->unk[2u * b->node[c] + 1];
        }
    }
    for (k = 0; k < d->n_panels; k++) {
        dmm_panel *p = &s->panel[k];
        for (c = 0; c < 4; c++) {
            p->unk[2 * c] = s->unk[2u * p->node[c]];
            p->unk[2 * c + 1] = s->unk[2u * p->node[c] + 1];
        }
    }
}

/* Dense or band storage (SPEC.md s. 7: LU with partial pivoting either way).
 * With the reach table (dmm_lu.h) both do the same multiply-adds: the
 * Jacobian's zeros outside the band are skipped by either.  What differs is
 * the storage, n rows of 3 b + 1 entries against n^2, which every
 * iteration clears and scans for the pivot scale: take the smaller. */
static void dmm_build_jacobian(const dmm_desc *d, const dmm_order_result *o,
                               dmm_model *m)
{
    uint32_t n = o->n_unknowns;
    uint32_t w = 3u * o->band + 1u;
    int band = d->jacobian == 2u || (d->jacobian == 0u && w < n);
    m->band = (uint16_t)o->band;
    m->jac_kind = (uint8_t)(band ? DMM_JAC_BAND : DMM_JAC_DENSE);
    m->jac_len = band ? w * n : n * n;
    /* the unrolled LU of its size, unless declined (NULL above 6 unknowns) */
    m->lu_small = band || d->no_lu_small != 0u ? 0 : dmm_lu_small_for(n);
}

dmm_build_error dmm_build(const dmm_desc *d, dmm_model_store *s,
                          dmm_model *m, dmm_build_report *r)
{
    uint32_t origin = 0, insertion = 0, k, n_loads;
    float lm0, lambda0;
    dmm_order_result ord;
    dmm_build_error e = dmm_build_validate(d, &origin, &insertion, r);
    if (e != DMM_BUILD_OK) {
        return e;
    }
    lm0 = d->xy[2 * insertion] - d->xy[2 * origin];
    lambda0 = d->mat.optimum_muscle_length > 0.0f
                  ? dmm_absf(lm0) / d->mat.optimum_muscle_length
                  : 1.0f;
    for (k = 0; k < 2u * d->n_nodes; k++) {
        s->x0[k] = d->xy[k];
    }
    n_loads = dmm_build_loads(d, s);
    dmm_build_bars(d, lambda0, s);
    dmm_build_panels(d, s);
    dmm_order_unknowns(d, origin, s->panel, s->unk, &ord);
    dmm_build_unknown_refs(d, s);

    m->n_nodes = (uint16_t)d->n_nodes;
    m->n_bars = (uint16_t)d->n_bars;
    m->n_panels = (uint16_t)d->n_panels;
    m->n_unknowns = (uint16_t)ord.n_unknowns;
    m->origin = (uint16_t)origin;
    m->insertion = (uint16_t)insertion;
    m->force_length = d->mat.force_length;
    dmm_build_jacobian(d, &ord, m);
    m->muscle_len0 = lm0;
    m->lambda0 = lambda0;
    m->force_scale = dmm_build_force_scale(d, s, n_loads);
    m->x0 = s->x0;
    m->unk = s->unk;
    m->mass = s->mass;
    m->n_loads = (uint16_t)n_loads;
    m->load = n_loads != 0u ? s->load : 0;
    m->n_driven = (uint16_t)d->n_driven;
    for (k = 0; k < d->n_driven; k++) {
        s->driven[k] = d->driven[k];
    }
    m->driven = d->n_driven != 0u ? s->driven : 0;
    m->act_dynamics = d->mat.act_dynamics;
    m->tau_act = d->mat.tau_act;
    m->tau_deact = d->mat.tau_deact;
    m->tendon = dmm_build_tendon(d, insertion);
    m->bar = s->bar;
    m->panel = s->panel;
    if (r != 0) {
        r->error = DMM_BUILD_OK;
        r->item = -1;
        r->other = -1;
        r->what = "ok";
    }
    return DMM_BUILD_OK;
}
