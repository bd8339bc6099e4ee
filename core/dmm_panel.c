/*
 * dmm_panel.c - panel volume and its exact first and second derivatives.
 *
 * Edges k = 0..3: fibre n1->n2, fibre n3->n4, sheath n1->n3, sheath n2->n4,
 * each with length f_k, unit vector u_k and normal n_k = (-u_ky, u_kx).
 * V = F(f, phi): dV/de_k = F_fk u_k + F_phik n_k / f_k, and the Hessian
 * block of edges (k, l) is R_k N_kl R_l' with R = [u n] and
 *   N_kl = [[F_fkfl, F_fkphil / f_l], [F_phikfl / f_k, F_phikphil/(f_k f_l)]]
 *          + (k == l) [[0, -F_phik / f_k^2], [-F_phik / f_k^2, F_fk / f_k]].
 *
 * The loops over the four edges and the ten edge pairs are written out:
 * this runs in every Newton iteration, and at -O2 the loop overhead was a
 * third of its cost on the Cortex-M4F (docs/benchmarks.md).
 */
#include "dmm_panel.h"

#include "dmm.h"

#include <stdint.h>

#include "dmm_math.h"

typedef struct {
    float f[4], inv[4], ux[4], uy[4];
    float sn[2][2]; /* sin(phi_fibre a - phi_sheath b) = s_b^ x f_a^ */
    float cs[2][2]; /* cos of the same angle */
    float sig;      /* mean sine */
    float A, S;     /* fibre and sheath length sums */
    float sig_p[4]; /* d sig / d phi_k */
    float vf[4];    /* dV / d f_k */
    float vp[4];    /* dV / d phi_k */
} dmm_panel_work;

/* Edge k from node t to node h.  Returns 0, 1 (zero length) or 2. */
static inline int dmm_panel_edge(const float p[8], int t, int h, int k,
                                 dmm_panel_work *w)
{
    float ex = p[2 * h] - p[2 * t];
    float ey = p[2 * h + 1] - p[2 * t + 1];
    float f = sqrtf(ex * ex + ey * ey);
    float inv;
    if (!dmm_isfinite(f)) {
        return 2;
    }
    if (!(f > 0.0f)) {
        return 1;
    }
    inv = 1.0f / f;
    w->f[k] = f;
    w->inv[k] = inv;
    w->ux[k] = ex * inv;
    w->uy[k] = ey * inv;
    return 0;
}

static int dmm_panel_edges(const float p[8], dmm_panel_work *w)
{
    int bad = dmm_panel_edge(p, 0, 1, 0, w);
    if (bad == 0) {
        bad = dmm_panel_edge(p, 2, 3, 1, w);
    }
    if (bad == 0) {
        bad = dmm_panel_edge(p, 0, 2, 2, w);
    }
    if (bad == 0) {
        bad = dmm_panel_edge(p, 1, 3, 3, w);
    }
    return bad;
}

/* sin and cos of fibre a against sheath b. */
static inline void dmm_panel_pair(dmm_panel_work *w, int a, int b)
{
    w->sn[a][b] = w->ux[2 + b] * w->uy[a] - w->uy[2 + b] * w->ux[a];
    w->cs[a][b] = w->ux[2 + b] * w->ux[a] + w->uy[2 + b] * w->uy[a];
}

/* dV/de_k = F_fk u_k + (F_phik / f_k) n_k, into gx, gy. */
static inline void dmm_panel_edge_grad(const dmm_panel_work *w, int k, float *gx,
                                       float *gy)
{
    float cp = w->vp[k] * w->inv[k];
    *gx = w->vf[k] * w->ux[k] - cp * w->uy[k];
    *gy = w->vf[k] * w->uy[k] + cp * w->ux[k];
}

static void dmm_panel_first(dmm_panel_work *w, dmm_panel_geom *g)
{
    float sig2, q, g0x, g0y, g1x, g1y, g2x, g2y, g3x, g3y;
    dmm_panel_pair(w, 0, 0);
    dmm_panel_pair(w, 0, 1);
    dmm_panel_pair(w, 1, 0);
    dmm_panel_pair(w, 1, 1);
    /* SPEC.md s1..s4: (n1n3 x n1n2), (n2n4 x n1n2), (n1n3 x n3n4), (n2n4 x n3n4) */
    g->s[0] = w->sn[0][0];
    g->s[1] = w->sn[0][1];
    g->s[2] = w->sn[1][0];
    g->s[3] = w->sn[1][1];
    w->sig = 0.25f * ((w->sn[0][0] + w->sn[0][1]) + (w->sn[1][0] + w->sn[1][1]));
    w->A = w->f[0] + w->f[1];
    w->S = w->f[2] + w->f[3];
    sig2 = w->sig * w->sig;
    g->sine = w->sig;
    g->vol = 0.125f * w->A * w->S * w->S * sig2;

    w->sig_p[0] = 0.25f * (w->cs[0][0] + w->cs[0][1]);
    w->sig_p[1] = 0.25f * (w->cs[1][0] + w->cs[1][1]);
    w->sig_p[2] = -0.25f * (w->cs[0][0] + w->cs[1][0]);
    w->sig_p[3] = -0.25f * (w->cs[0][1] + w->cs[1][1]);
    w->vf[0] = w->vf[1] = 0.125f * w->S * w->S * sig2;
    w->vf[2] = w->vf[3] = 0.25f * w->A * w->S * sig2;
    q = 0.25f * w->A * w->S * w->S * w->sig;
    w->vp[0] = q * w->sig_p[0];
    w->vp[1] = q * w->sig_p[1];
    w->vp[2] = q * w->sig_p[2];
    w->vp[3] = q * w->sig_p[3];
    dmm_panel_edge_grad(w, 0, &g0x, &g0y);
    dmm_panel_edge_grad(w, 1, &g1x, &g1y);
    dmm_panel_edge_grad(w, 2, &g2x, &g2y);
    dmm_panel_edge_grad(w, 3, &g3x, &g3y);
    /* node n: the signed sum of its edges (tail -, head +) */
    g->grad[0] = -g0x - g2x;
    g->grad[1] = -g0y - g2y;
    g->grad[2] = g0x - g3x;
    g->grad[3] = g0y - g3y;
    g->grad[4] = -g1x + g2x;
    g->grad[5] = -g1y + g2y;
    g->grad[6] = g1x + g3x;
    g->grad[7] = g1y + g3y;
}

/* ---------------------------------------------------------- Hessian
 *
 * With q_k = sig_phik / f_k, alpha_k = dV/df_k/dsig (S^2 sig / 4 for the
 * fibres, A S sig / 2 for the sheaths), c0 = A S^2 / 4, the edge block is
 * B_kl = R_k N_kl R_l' with
 *   N_kl = [[V_fkfl, alpha_k q_l],
 *           [alpha_l q_k, c0 (q_k q_l + sig sig_pp[kl] / (f_k f_l))]]
 * plus, on the diagonal, [[0, -d_k], [-d_k, V_fk / f_k]], d_k = c0 sig q_k
 * / f_k.  V_ff is S sig^2 / 4 for a fibre-sheath pair, A sig^2 / 4 for
 * two sheaths, 0 for two fibres; sig_pp is nonzero on the diagonal and
 * for fibre-sheath pairs only (sn[a][b] / 4).  A node block is the signed
 * sum of the blocks of its two edges and the other node's two. */

typedef struct {
    float q[4], alpha[4];
    float c0, c0sig;
    float ff_fs, ff_ss; /* V_ff: fibre-sheath, sheath-sheath */
    float blk[4][4][4]; /* edge blocks, row-major 2x2 */
} dmm_panel_hess;

/* B_kl = R_k N R_l', R = [[ux, -uy], [uy, ux]]; and B_lk = B_kl'. */
static inline void dmm_panel_rotate(const dmm_panel_work *w, dmm_panel_hess *h,
                                    int k, int l, float n00, float n01, float n10,
                                    float n11)
{
    float *b = h->blk[k][l];
    float *t = h->blk[l][k];
    float t00 = n00 * w->ux[l] - n01 * w->uy[l];
    float t01 = n00 * w->uy[l] + n01 * w->ux[l];
    float t10 = n10 * w->ux[l] - n11 * w->uy[l];
    float t11 = n10 * w->uy[l] + n11 * w->ux[l];
    b[0] = w->ux[k] * t00 - w->uy[k] * t10;
    b[1] = w->ux[k] * t01 - w->uy[k] * t11;
    b[2] = w->uy[k] * t00 + w->ux[k] * t10;
    b[3] = w->uy[k] * t01 + w->ux[k] * t11;
    t[0] = b[0];
    t[1] = b[2];
    t[2] = b[1];
    t[3] = b[3];
}

/* The off-diagonal pair k < l; spp = sig_pp[k][l]. */
static inline void dmm_panel_pair_block(const dmm_panel_work *w, dmm_panel_hess *h,
                                        int k, int l, float ff, float spp)
{
    dmm_panel_rotate(w, h, k, l, ff, h->alpha[k] * h->q[l], h->alpha[l] * h->q[k],
                     h->c0 * h->q[k] * h->q[l] + h->c0sig * spp * w->inv[k] * w->inv[l]);
}

/* The diagonal block k; spp = sig_pp[k][k], vf = hs V_fk. */
static inline void dmm_panel_diag_block(const dmm_panel_work *w, dmm_panel_hess *h,
                                        int k, float ff, float spp, float vf)
{
    float d = h->c0sig * h->q[k] * w->inv[k];
    float n01 = h->alpha[k] * h->q[k] - d;
    dmm_panel_rotate(w, h, k, k, ff, n01, n01,
                     h->c0 * h->q[k] * h->q[k] +
                         h->c0sig * spp * w->inv[k] * w->inv[k] + vf * w->inv[k]);
}

static void dmm_panel_edge_blocks(const dmm_panel_work *w, float hs, dmm_panel_hess *h)
{
    float sig2 = w->sig * w->sig;
    float af = hs * 0.25f * w->S * w->S * w->sig;
    float as = hs * 0.5f * w->A * w->S * w->sig;
    int k;
    h->c0 = hs * 0.25f * w->A * w->S * w->S;
    h->c0sig = h->c0 * w->sig;
    h->ff_fs = hs * 0.25f * w->S * sig2;
    h->ff_ss = hs * 0.25f * w->A * sig2;
    for (k = 0; k < 4; k++) {
        h->q[k] = w->sig_p[k] * w->inv[k];
    }
    h->alpha[0] = h->alpha[1] = af;
    h->alpha[2] = h->alpha[3] = as;
    dmm_panel_diag_block(w, h, 0, 0.0f, -0.25f * (w->sn[0][0] + w->sn[0][1]), hs * w->vf[0]);
    dmm_panel_diag_block(w, h, 1, 0.0f, -0.25f * (w->sn[1][0] + w->sn[1][1]), hs * w->vf[1]);
    dmm_panel_diag_block(w, h, 2, h->ff_ss, -0.25f * (w->sn[0][0] + w->sn[1][0]),
                         hs * w->vf[2]);
    dmm_panel_diag_block(w, h, 3, h->ff_ss, -0.25f * (w->sn[0][1] + w->sn[1][1]),
                         hs * w->vf[3]);
    dmm_panel_pair_block(w, h, 0, 1, 0.0f, 0.0f);
    dmm_panel_pair_block(w, h, 0, 2, h->ff_fs, 0.25f * w->sn[0][0]);
    dmm_panel_pair_block(w, h, 0, 3, h->ff_fs, 0.25f * w->sn[0][1]);
    dmm_panel_pair_block(w, h, 1, 2, h->ff_fs, 0.25f * w->sn[1][0]);
    dmm_panel_pair_block(w, h, 1, 3, h->ff_fs, 0.25f * w->sn[1][1]);
    dmm_panel_pair_block(w, h, 2, 3, h->ff_ss, 0.0f);
}

/* Edges at each node, and the node's sign in each. */
static const uint8_t dmm_panel_inc_edge[4][2] = {{0, 2}, {0, 3}, {1, 2}, {1, 3}};
static const float dmm_panel_inc_sign[4][2] = {
    {-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, 1.0f}};

/* hess (r, c) += v, where both coordinates are free; check is a constant
 * (0 when the sink says every coordinate is). */
DMM_ALWAYS_INLINE void dmm_panel_add(const dmm_panel_sink *k, int check, int r, int c,
                                     float v)
{
    if (!check || (k->row[r] != 0 && k->col[c] >= 0)) {
        k->row[r][k->col[c]] += v;
    }
}

/* Node block (n, m) = sum over the edges e of n and f of m of
 * s_e s_f B_ef, added at (n, m) and, transposed, at (m, n). */
DMM_ALWAYS_INLINE void dmm_panel_node_block(const dmm_panel_hess *h, int n, int m,
                                            const dmm_panel_sink *k, int check)
{
    const float *b00 = h->blk[dmm_panel_inc_edge[n][0]][dmm_panel_inc_edge[m][0]];
    const float *b01 = h->blk[dmm_panel_inc_edge[n][0]][dmm_panel_inc_edge[m][1]];
    const float *b10 = h->blk[dmm_panel_inc_edge[n][1]][dmm_panel_inc_edge[m][0]];
    const float *b11 = h->blk[dmm_panel_inc_edge[n][1]][dmm_panel_inc_edge[m][1]];
    float s00 = dmm_panel_inc_sign[n][0] * dmm_panel_inc_sign[m][0];
    float s01 = dmm_panel_inc_sign[n][0] * dmm_panel_inc_sign[m][1];
    float s10 = dmm_panel_inc_sign[n][1] * dmm_panel_inc_sign[m][0];
    float s11 = dmm_panel_inc_sign[n][1] * dmm_panel_inc_sign[m][1];
    float r[4];
    int i;
    for (i = 0; i < 4; i++) {
        r[i] = (s00 * b00[i] + s01 * b01[i]) + (s10 * b10[i] + s11 * b11[i]);
    }
    dmm_panel_add(k, check, 2 * n, 2 * m, r[0]);
    dmm_panel_add(k, check, 2 * n, 2 * m + 1, r[1]);
    dmm_panel_add(k, check, 2 * n + 1, 2 * m, r[2]);
    dmm_panel_add(k, check, 2 * n + 1, 2 * m + 1, r[3]);
    if (n != m) {
        dmm_panel_add(k, check, 2 * m, 2 * n, r[0]);
        dmm_panel_add(k, check, 2 * m, 2 * n + 1, r[2]);
        dmm_panel_add(k, check, 2 * m + 1, 2 * n, r[1]);
        dmm_panel_add(k, check, 2 * m + 1, 2 * n + 1, r[3]);
    }
}

/* Node blocks (n, m) of the nodes with a free coordinate, written out so
 * that every block's edges and signs are constants; check as for
 * dmm_panel_add. */
DMM_ALWAYS_INLINE void dmm_panel_node_blocks(const dmm_panel_hess *h,
                                             const dmm_panel_sink *k, int check)
{
    int n0 = !check || k->row[0] != 0 || k->row[1] != 0;
    int n1 = !check || k->row[2] != 0 || k->row[3] != 0;
    int n2 = !check || k->row[4] != 0 || k->row[5] != 0;
    int n3 = !check || k->row[6] != 0 || k->row[7] != 0;
    if (n0) {
        dmm_panel_node_block(h, 0, 0, k, check);
        if (n1) dmm_panel_node_block(h, 0, 1, k, check);
        if (n2) dmm_panel_node_block(h, 0, 2, k, check);
        if (n3) dmm_panel_node_block(h, 0, 3, k, check);
    }
    if (n1) {
        dmm_panel_node_block(h, 1, 1, k, check);
        if (n2) dmm_panel_node_block(h, 1, 2, k, check);
        if (n3) dmm_panel_node_block(h, 1, 3, k, check);
    }
    if (n2) {
        dmm_panel_node_block(h, 2, 2, k, check);
        if (n3) dmm_panel_node_block(h, 2, 3, k, check);
    }
    if (n3) {
        dmm_panel_node_block(h, 3, 3, k, check);
    }
}

/* The Hessian into the sink: without a test per entry when every
 * coordinate is free, as in a panel away from the supports; with one else. */
static void dmm_panel_hessian(const dmm_panel_work *w, float hs,
                              const dmm_panel_sink *k)
{
    dmm_panel_hess h;
    dmm_panel_edge_blocks(w, hs, &h);
    if (k->all_free) {
        dmm_panel_node_blocks(&h, k, 0);
    } else {
        dmm_panel_node_blocks(&h, k, 1);
    }
}

int dmm_panel_eval_into(const float p[8], dmm_panel_geom *g, float hscale,
                        const dmm_panel_sink *sink)
{
    dmm_panel_work w;
    int bad = dmm_panel_edges(p, &w);
    if (bad != 0) {
        return bad;
    }
    dmm_panel_first(&w, g);
    if (!dmm_isfinite(g->vol)) {
        return 2;
    }
    if (sink != 0) {
        dmm_panel_hessian(&w, hscale, sink);
    }
    return 0;
}

int dmm_panel_reference_gradient(const dmm_model *model, uint32_t k, float grad[8])
{
    dmm_panel_geom g;
    float x[8];
    int r;
    if (model == 0 || k >= model->n_panels) {
        return -1;
    }
    dmm_panel_gather(model->panel[k].node, model->x0, 0, x);
    if (dmm_panel_eval_into(x, &g, 0.0f, 0) != 0) {
        return -1;
    }
    for (r = 0; r < 8; r++) {
        grad[r] = g.grad[r];
    }
    return 0;
}
