/*
 * dmm_order.c - Cuthill-McKee ordering of the truss nodes.
 *
 * Two nodes are neighbours when a bar joins them or a panel holds both.
 * Models are small (hundreds of nodes), so neighbours are found by scanning
 * the bars and panels: no adjacency storage is needed.
 */
#include "dmm_order.h"

#include "dmm_assemble.h"

#include <string.h>

#define DMM_ORDER_NONE 0xFFFFu

typedef struct {
    const dmm_desc *d;
    uint16_t degree[DMM_MAX_NODES];
    uint16_t rank[DMM_MAX_NODES]; /* position in the order, or NONE */
    uint16_t order[DMM_MAX_NODES];
    uint32_t count;
} dmm_order_work;

static int dmm_order_panel_has(const dmm_desc_panel *p, uint32_t n)
{
    return p->node[0] == n || p->node[1] == n || p->node[2] == n ||
           p->node[3] == n;
}

static int dmm_order_adjacent(const dmm_desc *d, uint32_t a, uint32_t b)
{
    uint32_t k;
    for (k = 0; k < d->n_bars; k++) {
        if (dmm_desc_bar_joins(&d->bar[k], a, b)) {
            return 1;
        }
    }
    for (k = 0; k < d->n_panels; k++) {
        if (dmm_order_panel_has(&d->panel[k], a) &&
            dmm_order_panel_has(&d->panel[k], b)) {
            return 1;
        }
    }
    return 0;
}

static void dmm_order_degrees(dmm_order_work *w)
{
    uint32_t a, b;
    for (a = 0; a < w->d->n_nodes; a++) {
        w->degree[a] = 0;
    }
    for (a = 0; a < w->d->n_nodes; a++) {
        for (b = a + 1; b < w->d->n_nodes; b++) {
            if (dmm_order_adjacent(w->d, a, b)) {
                w->degree[a]++;
                w->degree[b]++;
            }
        }
    }
}

/* Appends the unranked neighbours of node a, by increasing degree. */
static void dmm_order_visit(dmm_order_work *w, uint32_t a)
{
    uint32_t first = w->count;
    uint32_t b, i;
    for (b = 0; b < w->d->n_nodes; b++) {
        if (w->rank[b] == DMM_ORDER_NONE && dmm_order_adjacent(w->d, a, b)) {
            /* insertion by degree keeps the tie order stable (node number) */
            i = w->count;
            while (i > first && w->degree[w->order[i - 1]] > w->degree[b]) {
                w->order[i] = w->order[i - 1];
                w->rank[w->order[i]] = (uint16_t)i;
                i--;
            }
            w->order[i] = (uint16_t)b;
            w->rank[b] = (uint16_t)i;
            w->count++;
        }
    }
}

/* Breadth-first Cuthill-McKee order of every node, components in turn. */
static void dmm_order_bfs(dmm_order_work *w, uint32_t start)
{
    uint32_t head = 0, a;
    for (a = 0; a < w->d->n_nodes; a++) {
        w->rank[a] = DMM_ORDER_NONE;
    }
    w->count = 0;
    for (;;) {
        if (head == w->count) {
            if (w->rank[start] != DMM_ORDER_NONE) {
                for (start = 0; start < w->d->n_nodes; start++) {
                    if (w->rank[start] == DMM_ORDER_NONE) {
                        break;
                    }
                }
                if (start == w->d->n_nodes) {
                    return;
                }
            }
            w->order[w->count] = (uint16_t)start;
            w->rank[start] = (uint16_t)w->count;
            w->count++;
        }
        dmm_order_visit(w, w->order[head]);
        head++;
    }
}

/* The last node reached, of least degree among the last few: a cheap
 * stand-in for a pseudo-peripheral node. */
static uint32_t dmm_order_far_node(const dmm_order_work *w)
{
    uint32_t best = w->order[w->count - 1];
    uint32_t i = w->count - 1;
    uint32_t seen = 0;
    while (i-- > 0 && seen < 3u) {
        uint32_t n = w->order[i];
        if (w->degree[n] < w->degree[best]) {
            best = n;
        }
        seen++;
    }
    return best;
}

/* Has the panel two of its nodes ranked at or before upto? */
static int dmm_order_panel_half(const dmm_order_work *w, const dmm_desc_panel *p,
                                uint32_t upto)
{
    int c, seen = 0;
    for (c = 0; c < 4; c++) {
        seen += w->rank[p->node[c]] <= upto;
    }
    return seen >= 2;
}

static uint32_t dmm_order_number(const dmm_order_work *w, dmm_panel *panel,
                                 int16_t *unk)
{
    const dmm_desc *d = w->d;
    uint32_t pos = 0, i, k;
    int dir;
    for (k = 0; k < d->n_panels; k++) {
        panel[k].lam = DMM_FIXED;
    }
    for (i = 0; i < d->n_nodes; i++) {
        uint32_t n = w->order[i];
        for (dir = 0; dir < 2; dir++) {
            uint32_t q = 2u * n + (uint32_t)dir;
            if (d->fixed[q]) {
                unk[q] = (int16_t)DMM_FIXED;
            } else {
                unk[q] = (int16_t)pos;
                pos++;
            }
        }
        for (k = 0; k < d->n_panels; k++) {
            if (panel[k].lam == DMM_FIXED && dmm_order_panel_half(w, &d->panel[k], i)) {
                panel[k].lam = (int16_t)pos++;
            }
        }
    }
    return pos;
}

static uint32_t dmm_order_spread(const int16_t *idx, int count)
{
    int lo, hi;
    dmm_asm_span(idx, count, &lo, &hi);
    return hi > lo ? (uint32_t)(hi - lo) : 0u;
}

static uint32_t dmm_order_band(const dmm_desc *d, const dmm_panel *panel,
                               const int16_t *unk)
{
    uint32_t band = 0, k, s;
    int c;
    for (k = 0; k < d->n_bars; k++) {
        int16_t idx[4];
        for (c = 0; c < 2; c++) {
            idx[2 * c] = unk[2u * d->bar[k].node[c]];
            idx[2 * c + 1] = unk[2u * d->bar[k].node[c] + 1];
        }
        s = dmm_order_spread(idx, 4);
        band = s > band ? s : band;
    }
    for (k = 0; k < d->n_panels; k++) {
        int16_t idx[9];
        for (c = 0; c < 4; c++) {
            idx[2 * c] = unk[2u * d->panel[k].node[c]];
            idx[2 * c + 1] = unk[2u * d->panel[k].node[c] + 1];
        }
        idx[8] = panel[k].lam;
        s = dmm_order_spread(idx, 9);
        band = s > band ? s : band;
    }
    return band;
}

void dmm_order_unknowns(const dmm_desc *d, uint32_t start, dmm_panel *panel,
                        int16_t *unk, dmm_order_result *res)
{
    dmm_order_work w; /* about 1 kB of stack at the default capacity */
    int pass;
    memset(&w, 0, sizeof w);
    w.d = d;
    dmm_order_degrees(&w);
    for (pass = 0; pass < 2; pass++) {
        dmm_order_bfs(&w, start);
        start = dmm_order_far_node(&w);
    }
    dmm_order_bfs(&w, start);
    res->n_unknowns = dmm_order_number(&w, panel, unk);
    res->band = dmm_order_band(d, panel, unk);
}
