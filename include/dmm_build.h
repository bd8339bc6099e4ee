/*
 * dmm_build.h - turn a model description (what the thesis data files say)
 * into a dmm_model: validation, derived constants and the unknown ordering.
 *
 * Used on the host by the file reader, the table generator and the tests;
 * it is freestanding like the rest of the core (no allocation, no I/O), so
 * a target may also build a model at start-up.  The result points into a
 * caller-owned dmm_model_store sized by dmm_capacity.h.
 */
#ifndef DMM_BUILD_H
#define DMM_BUILD_H

#include "dmm.h"
#include "dmm_capacity.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t node[2]; /* 0-based node numbers */
    uint8_t type;     /* 1 fibre, 2 sheath, 3 tendon (anything else: error) */
    float diameter;   /* D (mm) */
    float depth;      /* h (mm) */
} dmm_desc_bar;

typedef struct {
    uint16_t node[4]; /* 0-based n1..n4 */
} dmm_desc_panel;

/* Material and muscle constants (PARAMS.DAT keys of the same names). */
typedef struct {
    float e_sheath;   /* N/mm^2 (600) */
    float e_tendon;   /* N/mm^2 (1200) */
    float sigma_max;  /* N/mm^2 (0.4) */
    float vmax;       /* 1/s, in optimum fibre lengths per second (8) */
    float density;    /* t/mm^3 (1e-9) */
    float optimum_muscle_length; /* L_opt (mm); <= 0: L_m0, so lambda0 = 1 */
    uint8_t force_length;        /* dmm_force_length */
    uint8_t passive;             /* dmm_passive (thesis) */
    uint8_t sheath_law;          /* dmm_bar_law (linear) */
    uint8_t tendon_law;          /* dmm_bar_law (linear) */
    float sheath_toe_strain;     /* toe strain of the toe law (0.02) */
    float tendon_toe_strain;     /* (0.02) */
    uint8_t act_dynamics;        /* dmm_act_dynamics (direct) */
    float tau_act, tau_deact;    /* s (0.01, 0.04) */
    int32_t origin;   /* 0-based node; -1: first node */
    int32_t insertion;/* 0-based node; -1: last node */
} dmm_material;

/* Defaults of SPEC.md section 3 and 8. */
dmm_material dmm_material_default(void);

typedef struct {
    uint32_t n_nodes, n_bars, n_panels;
    const float *xy;          /* [2 n_nodes] reference coordinates (mm) */
    const uint8_t *fixed;     /* [2 n_nodes] nonzero: not an unknown (a
                                 support, or a driven DOF) */
    const float *force;       /* [2 n_nodes] external force (N), or NULL */
    const uint16_t *load_dof; /* [n_loads] the DOFs that carry a load, in
                                 the order of their inputs (FORCE.DAT's);
                                 NULL: every DOF with a nonzero force, in
                                 DOF order */
    uint32_t n_loads;
    const uint16_t *driven;   /* [n_driven] the driven DOFs (2 node + dir),
                                 in the order of their inputs */
    uint32_t n_driven;
    const dmm_desc_bar *bar;  /* [n_bars] */
    const dmm_desc_panel *panel; /* [n_panels] */
    dmm_material mat;
    uint8_t jacobian; /* 0: band when its storage is smaller than the
                         dense one, else dense; 1: dense; 2: band */
    uint8_t no_lu_small; /* 0: a dense Jacobian of at most 6 unknowns is
                            factored by the LU written out for its size
                            (dmm_model.lu_small); nonzero: by the general
                            loops (PARAMS.DAT lu_small = 0) */
} dmm_desc;

/* An empty description: no nodes, bars, panels, loads or driven DOFs,
 * NULL arrays, the default material and the automatic Jacobian storage.
 * Start every description from it, so that a field added later is 0. */
dmm_desc dmm_desc_default(void);

/* Storage a built model points into (host-sized, see dmm_capacity.h). */
typedef struct {
    float x0[DMM_MAX_DOFS];
    int16_t unk[DMM_MAX_DOFS];
    float mass[DMM_MAX_NODES];
    dmm_load load[DMM_MAX_DOFS];
    uint16_t driven[DMM_MAX_DOFS];
    dmm_bar bar[DMM_MAX_BARS];
    dmm_panel panel[DMM_MAX_PANELS];
} dmm_model_store;

/* Why a description was refused.  item (and other) say where. */
typedef enum {
    DMM_BUILD_OK = 0,
    DMM_BUILD_TOO_MANY_NODES,   /* n_nodes > DMM_MAX_NODES (or < 2) */
    DMM_BUILD_TOO_MANY_BARS,    /* n_bars > DMM_MAX_BARS (or 0) */
    DMM_BUILD_TOO_MANY_PANELS,  /* n_panels > DMM_MAX_PANELS */
    DMM_BUILD_BAD_COORDINATE,   /* node item: coordinate not finite */
    DMM_BUILD_BAD_FORCE,        /* DOF item: force not finite */
    DMM_BUILD_BAR_NODE,         /* bar item: node out of range */
    DMM_BUILD_BAR_TYPE,         /* bar item: type not 1, 2 or 3 */
    DMM_BUILD_BAR_SIZE,         /* bar item: diameter or depth <= 0 */
    DMM_BUILD_BAR_ZERO_LENGTH,  /* bar item: its nodes coincide */
    DMM_BUILD_BAR_DUPLICATE,    /* bar item repeats bar other */
    DMM_BUILD_PANEL_NODE,       /* panel item: node out of range or repeated */
    DMM_BUILD_PANEL_EDGE,       /* panel item: edge other (0: fibre n1-n2,
                                   1: fibre n3-n4, 2: sheath n1-n3,
                                   3: sheath n2-n4) is not such a bar */
    DMM_BUILD_PANEL_DEGENERATE, /* panel item: zero volume or mean sine */
    DMM_BUILD_PANEL_TWISTED,    /* panel item: corner sines disagree in sign */
    DMM_BUILD_MATERIAL,         /* a material constant out of range */
    DMM_BUILD_MUSCLE_NODES,     /* origin/insertion out of range or equal */
    DMM_BUILD_MUSCLE_LENGTH,    /* insertion and origin share an x */
    DMM_BUILD_DRIVEN,           /* DOF item: driven but not out of the
                                   unknowns (fixed), out of range, or twice */
    DMM_BUILD_DRIVEN_LOAD,      /* DOF item: driven and loaded */
    DMM_BUILD_LOAD,             /* DOF item: a load list entry out of range
                                   or twice */
    DMM_BUILD_PANEL_DUPLICATE   /* panel item has the fibres of panel other */
} dmm_build_error;

typedef struct {
    dmm_build_error error;
    int32_t item;   /* the node, bar, panel or DOF concerned (0-based) */
    int32_t other;  /* a second index (duplicate bar, panel edge) */
    const char *what; /* one-line explanation, static string */
} dmm_build_report;

/* Validates d and builds *model into *store.  Returns DMM_BUILD_OK or the
 * first problem found (also in *report, if not NULL). */
dmm_build_error dmm_build(const dmm_desc *d, dmm_model_store *store,
                          dmm_model *model, dmm_build_report *report);

#ifdef __cplusplus
}
#endif

#endif /* DMM_BUILD_H */
