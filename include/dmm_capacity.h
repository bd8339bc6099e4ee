/*
 * dmm_capacity.h - compile-time capacity of the host-side model storage.
 *
 * The core itself never allocates: every array it touches is owned by the
 * caller and sized from the model's own dimensions.  These limits size the
 * static storage of the host tools (the CLI, the table generator and the
 * tests), which must hold any model read from files; a model that does not
 * fit is refused with an error naming the limit.  Override any of them on
 * the compiler command line, e.g. -DDMM_MAX_NODES=512.
 */
#ifndef DMM_CAPACITY_H
#define DMM_CAPACITY_H

#ifndef DMM_MAX_NODES
#define DMM_MAX_NODES 160 /* nodes in one model */
#endif

#ifndef DMM_MAX_BARS
#define DMM_MAX_BARS 480 /* bars (fibres, sheaths, tendons) in one model */
#endif

#ifndef DMM_MAX_PANELS
#define DMM_MAX_PANELS 80 /* constant-volume panels in one model */
#endif

/* Unknowns: two displacement DOFs per node plus one multiplier per panel. */
#define DMM_MAX_DOFS (2 * DMM_MAX_NODES)
#define DMM_MAX_UNKNOWNS (DMM_MAX_DOFS + DMM_MAX_PANELS)

/* Instance storage that holds any model within these limits (host tools
 * and tests keep one static instance of this size): at least
 * dmm_state_len(), dmm_work_len() and dmm_index_len() of such a model, the
 * Jacobian taken dense (tests/unit/test_storage.c holds these bounds to
 * the functions; the 10 per unknown of the work are rhs, dz, the inverse
 * pivots and 2 DMM_BROYDEN_MAX + 1 for Broyden's updates). */
#define DMM_MAX_STATE_LEN                                                      \
    (26 * DMM_MAX_NODES + 6 * DMM_MAX_PANELS + 4 * DMM_MAX_DOFS + 10 * DMM_MAX_BARS)
#define DMM_MAX_WORK_LEN                                                       \
    (4 * DMM_MAX_NODES + 10 * DMM_MAX_UNKNOWNS + DMM_MAX_UNKNOWNS * DMM_MAX_UNKNOWNS + \
     DMM_MAX_DOFS + 3 * DMM_MAX_BARS)
#define DMM_MAX_INDEX_LEN (6 * DMM_MAX_UNKNOWNS)

#if DMM_MAX_UNKNOWNS > 32000
#error "DMM_MAX_UNKNOWNS must fit the core's 16-bit indices"
#endif

#endif /* DMM_CAPACITY_H */
