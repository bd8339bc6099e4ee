/*
 * dmm_order.h - numbering of the unknowns so that the Jacobian is banded:
 * nodes in Cuthill-McKee order from a pseudo-peripheral node, their free
 * DOFs in that order, and each panel's multiplier right after the second
 * of its four nodes (in the middle of the panel's unknowns: its row and
 * column then reach least far).
 */
#ifndef DMM_ORDER_H
#define DMM_ORDER_H

#include "dmm_build.h"

/* Does bar x join nodes a and b (either way round)? */
static inline int dmm_desc_bar_joins(const dmm_desc_bar *x, uint32_t a, uint32_t b)
{
    return (x->node[0] == a && x->node[1] == b) || (x->node[0] == b && x->node[1] == a);
}

typedef struct {
    uint32_t n_unknowns; /* free DOFs + panels */
    uint32_t band;       /* max |row - column| over structural nonzeros */
} dmm_order_result;

/* Fills unk[2 n_nodes] (unknown index or DMM_FIXED) and panel[k].lam. */
void dmm_order_unknowns(const dmm_desc *d, uint32_t start, dmm_panel *panel,
                        int16_t *unk, dmm_order_result *res);

#endif /* DMM_ORDER_H */
