/*
 * dmm_panel.c - panel volume and its exact first and second derivatives.
 *
 * Edges k = 0..3: fibre n1->n2, fibre n3->n4, sheath n1->n3, sheath n2->n4,
 * each with length f_k, unit vector u_k and normal n_k = (-u_ky, u_kx).
 * V = F(f, phi): dV/de_k = F_fk u_k + F_phik n_k / f_k, and the Hessian
 * block of edges (k, l) is R_k N_kl R_l' with R = [u n] and
 *   N_kl = [[F_fkfl, F_fkphil / f_l], [F_phikfl / f_k, F_phikphil/(f_k f_l)]]
 *          + (k == l) [[0, -F_phik / f_k^2], [-F_phik / f_k^2, F_fk / f_k]].
 */
#include "dmm_panel.h"

#include <stdint.h>

#include "dmm_math.h"

static const uint8_t dmm_panel_tail[4] = {0, 2, 0, 1};
static const uint8_t dmm_panel_head[4] = {1, 3, 2, 3};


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

static int dmm_panel_edges(const float p[8], dmm_panel_work *w)
{
    int k;
    for (k = 0; k < 4; k++) {
        uint32_t t = 2u * dmm_panel_tail[k];
        uint32_t h = 2u * dmm_panel_head[k];
        float ex = p[h] - p[t];
        float ey = p[h + 1] - p[t + 1];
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
    }
    return 0;
}

static void dmm_panel_first(dmm_panel_work *w, dmm_panel_geom *g)
{
    int a, b, k;
    float sig2, q;
    for (a = 0; a < 2; a++) {
        for (b = 0; b < 2; b++) {
            w->sn[a][b] = w->ux[2 + b] * w->uy[a] - w->uy[2 + b] * w->ux[a];
            w->cs[a][b] = w->ux[2 + b] * w->ux[a] + w->uy[2 + b] * w->uy[a];
        }
    }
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
    for (k = 0; k < 4; k++) {
        w->vp[k] = q * w->sig_p[k];
    }
    for (k = 0; k < 8; k++) {
        g->grad[k] = 0.0f;
    }
    for (k = 0; k < 4; k++) {
        float cp = w->vp[k] * w->inv[k];
        float gx = w->vf[k] * w->ux[k] - cp * w->uy[k];
        float gy = w->vf[k] * w->uy[k] + cp * w->ux[k];
        uint32_t t = 2u * dmm_panel_tail[k];
        uint32_t h = 2u * dmm_panel_head[k];
        g->grad[h] += gx;
        g->grad[h + 1] += gy;
        g->grad[t] -= gx;
        g->grad[t + 1] -= gy;
    }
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
 * for fibre-sheath pairs only.  A node block is the signed sum of the
 * blocks of its two edges and the other node's two. */

/* Edges at each node, and the node's sign in each. */
static const uint8_t dmm_panel_inc_edge[4][2] = {{0, 2}, {0, 3}, {1, 2}, {1, 3}};
static const float dmm_panel_inc_sign[4][2] = {
    {-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, 1.0f}};

typedef struct {
    float q[4], alpha[4];
    float n00[4][4];  /* V_ff */
    float n11c[4][4]; /* c0 sig sig_pp[kl] / (f_k f_l) */
    float c0;
} dmm_panel_coef;

static void dmm_panel_coefs(const dmm_panel_work *w, float hs, dmm_panel_coef *c)
{
    float sig2 = w->sig * w->sig;
    float c0sig;
    int k, l;
    c->c0 = hs * 0.25f * w->A * w->S * w->S;
    c0sig = c->c0 * w->sig;
    for (k = 0; k < 4; k++) {
        c->q[k] = w->sig_p[k] * w->inv[k];
        c->alpha[k] = k < 2 ? hs * 0.25f * w->S * w->S * w->sig
                            : hs * 0.5f * w->A * w->S * w->sig;
        for (l = 0; l < 4; l++) {
            c->n00[k][l] = 0.0f;
            c->n11c[k][l] = 0.0f;
        }
    }
    for (k = 0; k < 2; k++) {
        for (l = 2; l < 4; l++) {
            c->n00[k][l] = c->n00[l][k] = hs * 0.25f * w->S * sig2;
            c->n11c[k][l] = c->n11c[l][k] =
                c0sig * 0.25f * w->sn[k][l - 2] * w->inv[k] * w->inv[l];
        }
        c->n11c[k][k] = -c0sig * 0.25f * (w->sn[k][0] + w->sn[k][1]) * w->inv[k] * w->inv[k];
        c->n11c[k + 2][k + 2] =
            -c0sig * 0.25f * (w->sn[0][k] + w->sn[1][k]) * w->inv[k + 2] * w->inv[k + 2];
    }
    c->n00[2][3] = c->n00[3][2] = c->n00[2][2] = c->n00[3][3] = hs * 0.25f * w->A * sig2;
}

/* B_kl = R_k N R_l', R = [[ux, -uy], [uy, ux]], into blk (row-major). */
static void dmm_panel_rotate(const dmm_panel_work *w, int k, int l, float n00,
                             float n01, float n10, float n11, float blk[4])
{
    float t00 = n00 * w->ux[l] - n01 * w->uy[l];
    float t01 = n00 * w->uy[l] + n01 * w->ux[l];
    float t10 = n10 * w->ux[l] - n11 * w->uy[l];
    float t11 = n10 * w->uy[l] + n11 * w->ux[l];
    blk[0] = w->ux[k] * t00 - w->uy[k] * t10;
    blk[1] = w->ux[k] * t01 - w->uy[k] * t11;
    blk[2] = w->uy[k] * t00 + w->ux[k] * t10;
    blk[3] = w->uy[k] * t01 + w->ux[k] * t11;
}

/* All edge blocks B_kl (k <= l computed, k > l by transposition). */
static void dmm_panel_edge_blocks(const dmm_panel_work *w, float hs, float blk[4][4][4])
{
    dmm_panel_coef c;
    int k, l;
    dmm_panel_coefs(w, hs, &c);
    for (k = 0; k < 4; k++) {
        float d = c.c0 * w->sig * c.q[k] * w->inv[k];
        dmm_panel_rotate(w, k, k, c.n00[k][k], c.alpha[k] * c.q[k] - d,
                         c.alpha[k] * c.q[k] - d,
                         c.c0 * c.q[k] * c.q[k] + c.n11c[k][k] + hs * w->vf[k] * w->inv[k],
                         blk[k][k]);
        for (l = k + 1; l < 4; l++) {
            float *b = blk[k][l];
            float *t = blk[l][k];
            dmm_panel_rotate(w, k, l, c.n00[k][l], c.alpha[k] * c.q[l], c.alpha[l] * c.q[k],
                             c.c0 * c.q[k] * c.q[l] + c.n11c[k][l], b);
            t[0] = b[0];
            t[1] = b[2];
            t[2] = b[1];
            t[3] = b[3];
        }
    }
}

/* Node blocks (n, m) of the nodes with a free DOF (bit n of nodes). */
static void dmm_panel_hessian(const dmm_panel_work *w, float hs, unsigned nodes,
                              float *hess)
{
    float blk[4][4][4];
    int n, m, i, j;
    dmm_panel_edge_blocks(w, hs, blk);
    for (n = 0; n < 4; n++) {
        if (((nodes >> n) & 1u) == 0u) {
            continue;
        }
        for (m = n; m < 4; m++) {
            float h0 = 0.0f, h1 = 0.0f, h2 = 0.0f, h3 = 0.0f;
            float *r0, *r1;
            if (((nodes >> m) & 1u) == 0u) {
                continue;
            }
            for (i = 0; i < 2; i++) {
                for (j = 0; j < 2; j++) {
                    float sg = dmm_panel_inc_sign[n][i] * dmm_panel_inc_sign[m][j];
                    const float *b = blk[dmm_panel_inc_edge[n][i]][dmm_panel_inc_edge[m][j]];
                    h0 += sg * b[0];
                    h1 += sg * b[1];
                    h2 += sg * b[2];
                    h3 += sg * b[3];
                }
            }
            r0 = hess + 16 * n + 2 * m;
            r1 = r0 + 8;
            r0[0] = h0;
            r0[1] = h1;
            r1[0] = h2;
            r1[1] = h3;
            r0 = hess + 16 * m + 2 * n; /* (m, n) = (n, m)' */
            r1 = r0 + 8;
            r0[0] = h0;
            r0[1] = h2;
            r1[0] = h1;
            r1[1] = h3;
        }
    }
}

/* Nodes of the panel with a free coordinate (bit c of dofs for coordinate
 * c): the Hessian is computed by node blocks. */
static unsigned dmm_panel_nodes_of(unsigned dofs)
{
    unsigned nodes = 0u;
    int n;
    for (n = 0; n < 4; n++) {
        if (((dofs >> (2 * n)) & 3u) != 0u) {
            nodes |= 1u << n;
        }
    }
    return nodes;
}

int dmm_panel_eval_nodes(const float p[8], dmm_panel_geom *g, float *hess,
                         float hscale, unsigned dofs)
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
    if (hess != 0) {
        dmm_panel_hessian(&w, hscale, dmm_panel_nodes_of(dofs), hess);
    }
    return 0;
}

int dmm_panel_eval(const float p[8], dmm_panel_geom *g, float *hess,
                   float hscale)
{
    return dmm_panel_eval_nodes(p, g, hess, hscale, 0xFFu);
}
