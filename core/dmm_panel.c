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

/* Edges meeting at each node, with the sign of the node in the edge. */
static const uint8_t dmm_panel_inc_edge[4][2] = {{0, 2}, {0, 3}, {1, 2}, {1, 3}};
static const float dmm_panel_inc_sign[4][2] = {
    {-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, 1.0f}};

typedef struct {
    float f[4], ux[4], uy[4];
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
        float cp = w->vp[k] / w->f[k];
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

/* d2 sig / d phi_k d phi_l: only fibre-sheath pairs and the diagonal. */
static float dmm_panel_sig_pp(const dmm_panel_work *w, int k, int l)
{
    if (k == l) {
        if (k < 2) {
            return -0.25f * (w->sn[k][0] + w->sn[k][1]);
        }
        return -0.25f * (w->sn[0][k - 2] + w->sn[1][k - 2]);
    }
    if (k < 2 && l >= 2) {
        return 0.25f * w->sn[k][l - 2];
    }
    if (l < 2 && k >= 2) {
        return 0.25f * w->sn[l][k - 2];
    }
    return 0.0f;
}

/* d2V / d f_k d f_l */
static float dmm_panel_vff(const dmm_panel_work *w, int k, int l)
{
    float sig2 = w->sig * w->sig;
    int kf = k < 2;
    int lf = l < 2;
    if (kf && lf) {
        return 0.0f;
    }
    if (kf != lf) {
        return 0.25f * w->S * sig2;
    }
    return 0.25f * w->A * sig2;
}

/* d2V / d f_k d phi_l */
static float dmm_panel_vfp(const dmm_panel_work *w, int k, int l)
{
    if (k < 2) {
        return 0.25f * w->S * w->S * w->sig * w->sig_p[l];
    }
    return 0.5f * w->A * w->S * w->sig * w->sig_p[l];
}

/* The 2x2 edge-space block (k, l), scaled by hs, into blk (row-major). */
static void dmm_panel_block(const dmm_panel_work *w, int k, int l, float hs,
                            float blk[4])
{
    float fk = w->f[k];
    float fl = w->f[l];
    float c = 0.25f * w->A * w->S * w->S;
    float n00 = dmm_panel_vff(w, k, l);
    float n01 = dmm_panel_vfp(w, k, l) / fl;
    float n10 = dmm_panel_vfp(w, l, k) / fk;
    float n11 = c * (w->sig_p[k] * w->sig_p[l] + w->sig * dmm_panel_sig_pp(w, k, l)) /
                (fk * fl);
    float t00, t01, t10, t11;
    if (k == l) {
        float d = w->vp[k] / (fk * fk);
        n01 -= d;
        n10 -= d;
        n11 += w->vf[k] / fk;
    }
    n00 *= hs;
    n01 *= hs;
    n10 *= hs;
    n11 *= hs;
    /* T = N R_l', R = [[ux, -uy], [uy, ux]] */
    t00 = n00 * w->ux[l] - n01 * w->uy[l];
    t01 = n00 * w->uy[l] + n01 * w->ux[l];
    t10 = n10 * w->ux[l] - n11 * w->uy[l];
    t11 = n10 * w->uy[l] + n11 * w->ux[l];
    /* R_k T */
    blk[0] = w->ux[k] * t00 - w->uy[k] * t10;
    blk[1] = w->ux[k] * t01 - w->uy[k] * t11;
    blk[2] = w->uy[k] * t00 + w->ux[k] * t10;
    blk[3] = w->uy[k] * t01 + w->ux[k] * t11;
}

static void dmm_panel_hessian(const dmm_panel_work *w, float hs, float *hess)
{
    float blk[4][4][4];
    int k, l, n, m, i, j;
    for (k = 0; k < 4; k++) {
        for (l = k; l < 4; l++) {
            dmm_panel_block(w, k, l, hs, blk[k][l]);
            if (l != k) {
                blk[l][k][0] = blk[k][l][0];
                blk[l][k][1] = blk[k][l][2];
                blk[l][k][2] = blk[k][l][1];
                blk[l][k][3] = blk[k][l][3];
            }
        }
    }
    for (n = 0; n < 4; n++) {
        for (m = 0; m < 4; m++) {
            float h[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            for (i = 0; i < 2; i++) {
                for (j = 0; j < 2; j++) {
                    float sg = dmm_panel_inc_sign[n][i] * dmm_panel_inc_sign[m][j];
                    const float *b = blk[dmm_panel_inc_edge[n][i]][dmm_panel_inc_edge[m][j]];
                    h[0] += sg * b[0];
                    h[1] += sg * b[1];
                    h[2] += sg * b[2];
                    h[3] += sg * b[3];
                }
            }
            hess[(2 * n) * 8 + 2 * m] = h[0];
            hess[(2 * n) * 8 + 2 * m + 1] = h[1];
            hess[(2 * n + 1) * 8 + 2 * m] = h[2];
            hess[(2 * n + 1) * 8 + 2 * m + 1] = h[3];
        }
    }
}

int dmm_panel_eval(const float p[8], dmm_panel_geom *g, float *hess,
                   float hscale)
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
        dmm_panel_hessian(&w, hscale, hess);
    }
    return 0;
}
