/*
 * dmm_reader.c - the data files of a model directory: NODES.DAT (or
 * N2.DAT), CONNECT.DAT, SUPPORT.DAT, FORCE.DAT, PANEL.DAT.  PARAMS.DAT and
 * the activation file are read by dmm_params.c.
 */
#include "dmm_reader.h"

#include <stdio.h>
#include <string.h>

#include "dmm_diag.h"
#include "dmm_params.h"

/* One data file: opens it, and hands each line's fields to a handler. */
typedef int (*dmm_line_fn)(dmm_input *in, const char *path, uint32_t line,
                           char **f, int n, dmm_err *e);

static int dmm_read_lines(dmm_input *in, const char *path, int want,
                          const char *layout, dmm_line_fn fn, dmm_err *e)
{
    dmm_text t;
    char *line;
    int rc = 0;
    if (dmm_text_open(&t, path, e) != 0) {
        return -1;
    }
    while (rc == 0 && (line = dmm_text_next(&t)) != NULL) {
        char *f[DMM_TEXT_MAX_FIELDS];
        int n = dmm_text_fields(line, 0, f);
        if (n != want) {
            dmm_err_set(e, path, t.line, "expected %d fields (%s), found %s%d",
                        want, layout, n > DMM_TEXT_MAX_FIELDS ? "more than " : "",
                        n > DMM_TEXT_MAX_FIELDS ? DMM_TEXT_MAX_FIELDS : n);
            rc = -1;
        } else {
            rc = fn(in, path, t.line, f, n, e);
        }
    }
    dmm_text_close(&t);
    return rc;
}

/* A node number of an existing node (1-based in the file). */
static int dmm_read_node_ref(const dmm_input *in, const char *field,
                             const char *what, const char *path, uint32_t line,
                             uint32_t *node, dmm_err *e)
{
    long k;
    if (dmm_text_int(field, what, path, line, -2147483647L, 2147483647L, &k, e) != 0) {
        return -1;
    }
    if (k < 1 || k > (long)in->n_nodes) {
        dmm_err_set(e, path, line, "%s %ld does not exist (%s has nodes 1..%u)",
                    what, k, in->nodes_path, (unsigned)in->n_nodes);
        return -1;
    }
    *node = (uint32_t)(k - 1);
    return 0;
}

static int dmm_read_node(dmm_input *in, const char *path, uint32_t line,
                         char **f, int n, dmm_err *e)
{
    long k;
    uint32_t i = in->n_nodes;
    (void)n;
    if (dmm_text_int(f[0], "node number", path, line, -2147483647L, 2147483647L,
                     &k, e) != 0) {
        return -1;
    }
    if (k != (long)i + 1) {
        dmm_err_set(e, path, line,
                    "node %ld where node %u was expected (nodes are numbered "
                    "1..M in order, without gaps)",
                    k, (unsigned)i + 1u);
        return -1;
    }
    if (i >= (uint32_t)DMM_MAX_NODES) {
        dmm_err_set(e, path, line,
                    "more than DMM_MAX_NODES = %d nodes (rebuild with "
                    "-DDMM_MAX_NODES=N for bigger models)",
                    DMM_MAX_NODES);
        return -1;
    }
    if (dmm_text_float(f[1], "x coordinate", path, line, &in->xy[2 * i], e) != 0 ||
        dmm_text_float(f[2], "y coordinate", path, line, &in->xy[2 * i + 1], e) != 0) {
        return -1;
    }
    in->node_line[i] = line;
    in->n_nodes++;
    return 0;
}

static int dmm_read_bar(dmm_input *in, const char *path, uint32_t line,
                        char **f, int n, dmm_err *e)
{
    uint32_t k = in->n_bars;
    uint32_t a, b;
    long type;
    dmm_desc_bar *bar = &in->bar[k];
    (void)n;
    if (k >= (uint32_t)DMM_MAX_BARS) {
        dmm_err_set(e, path, line,
                    "more than DMM_MAX_BARS = %d bars (rebuild with "
                    "-DDMM_MAX_BARS=N for bigger models)",
                    DMM_MAX_BARS);
        return -1;
    }
    if (dmm_read_node_ref(in, f[0], "node", path, line, &a, e) != 0 ||
        dmm_read_node_ref(in, f[1], "node", path, line, &b, e) != 0 ||
        dmm_text_float(f[2], "diameter", path, line, &bar->diameter, e) != 0 ||
        dmm_text_int(f[3], "bar type", path, line, -1000000L, 1000000L, &type, e) != 0 ||
        dmm_text_float(f[4], "depth", path, line, &bar->depth, e) != 0) {
        return -1;
    }
    if (type < 1 || type > 3) {
        dmm_err_set(e, path, line,
                    "bar type %ld is unknown (1 = fibre, 2 = tendon sheath, "
                    "3 = tendon)",
                    type);
        return -1;
    }
    bar->node[0] = (uint16_t)a;
    bar->node[1] = (uint16_t)b;
    bar->type = (uint8_t)type;
    in->bar_line[k] = line;
    in->n_bars++;
    return 0;
}

static int dmm_read_dir(const char *field, const char *path, uint32_t line,
                        uint32_t *dir, dmm_err *e)
{
    long d;
    if (dmm_text_int(field, "direction", path, line, -2147483647L, 2147483647L,
                     &d, e) != 0) {
        return -1;
    }
    if (d != 1 && d != 2) {
        dmm_err_set(e, path, line, "direction %ld is not 1 (x) or 2 (y)", d);
        return -1;
    }
    *dir = (uint32_t)(d - 1);
    return 0;
}

static int dmm_read_is_driven(const dmm_input *in, uint32_t q)
{
    uint32_t k;
    for (k = 0; k < in->n_driven; k++) {
        if (in->driven[k] == q) {
            return 1;
        }
    }
    return 0;
}

static int dmm_read_support(dmm_input *in, const char *path, uint32_t line,
                            char **f, int n, dmm_err *e)
{
    uint32_t node, dir, q;
    long v;
    (void)n;
    if (dmm_read_node_ref(in, f[0], "node", path, line, &node, e) != 0 ||
        dmm_read_dir(f[1], path, line, &dir, e) != 0 ||
        dmm_text_int(f[2], "support value", path, line, -2147483647L,
                     2147483647L, &v, e) != 0) {
        return -1;
    }
    if (v != 0 && v != 1 && v != 2) {
        dmm_err_set(e, path, line,
                    "support value %ld is not 0 (fixed), 1 (free) or 2 (driven)", v);
        return -1;
    }
    q = 2u * node + dir;
    if (in->support_line[q] != 0u && (v == 2 || dmm_read_is_driven(in, q))) {
        /* its motion_file column is its place among the driven DOFs */
        dmm_err_set(e, path, line,
                    "node %u direction %u is listed twice (first on line %u): a driven "
                    "DOF (value 2) may be listed only once",
                    (unsigned)node + 1u, (unsigned)dir + 1u,
                    (unsigned)in->support_line[q]);
        return -1;
    }
    if (in->support_line[q] != 0u && in->fixed[q] != (uint8_t)(v == 0)) {
        dmm_err_set(e, path, line, "node %u direction %u is also given, differently, on line %u",
                    (unsigned)node + 1u, (unsigned)dir + 1u, (unsigned)in->support_line[q]);
        return -1;
    }
    in->fixed[q] = (uint8_t)(v != 1); /* a driven DOF is not an unknown */
    in->support_line[q] = line;
    if (v == 2) {
        in->driven[in->n_driven++] = (uint16_t)q;
    }
    return 0;
}

static int dmm_read_force(dmm_input *in, const char *path, uint32_t line,
                          char **f, int n, dmm_err *e)
{
    uint32_t node, dir, q;
    float x;
    (void)n;
    if (dmm_read_node_ref(in, f[0], "node", path, line, &node, e) != 0 ||
        dmm_read_dir(f[1], path, line, &dir, e) != 0 ||
        dmm_text_float(f[2], "force", path, line, &x, e) != 0) {
        return -1;
    }
    if (!(x >= -1.0e9f && x <= 1.0e9f)) {
        /* load_file's bound, and the core's (DMM_INPUTS_MAX_LOAD): 3e38 N
           was read and the run failed later, with exit status 1 */
        dmm_err_set(e, path, line, "force %g N: beyond +-1e9 N", (double)x);
        return -1;
    }
    q = 2u * node + dir;
    if (dmm_read_is_driven(in, q)) {
        dmm_err_set(e, path, line,
                    "node %u direction %u is driven (%s line %u): a driven DOF cannot "
                    "also carry a load (its reaction is the force the driver applies)",
                    (unsigned)node + 1u, (unsigned)dir + 1u, in->support_path,
                    (unsigned)in->support_line[q]);
        return -1;
    }
    if (in->force_line[q] != 0u) {
        dmm_err_set(e, path, line,
                    "force on node %u direction %u is already given on line %u",
                    (unsigned)node + 1u, (unsigned)dir + 1u,
                    (unsigned)in->force_line[q]);
        return -1;
    }
    in->force[q] = x;
    in->force_line[q] = line;
    in->load_dof[in->n_loads++] = (uint16_t)q;
    return 0;
}

static int dmm_read_panel(dmm_input *in, const char *path, uint32_t line,
                          char **f, int n, dmm_err *e)
{
    uint32_t k = in->n_panels;
    long num;
    int c;
    (void)n;
    if (dmm_text_int(f[0], "panel number", path, line, -2147483647L, 2147483647L,
                     &num, e) != 0) {
        return -1;
    }
    if (num != (long)k + 1) {
        dmm_err_set(e, path, line,
                    "panel %ld where panel %u was expected (panels are "
                    "numbered 1..P in order)",
                    num, (unsigned)k + 1u);
        return -1;
    }
    if (k >= (uint32_t)DMM_MAX_PANELS) {
        dmm_err_set(e, path, line,
                    "more than DMM_MAX_PANELS = %d panels (rebuild with "
                    "-DDMM_MAX_PANELS=N for bigger models)",
                    DMM_MAX_PANELS);
        return -1;
    }
    for (c = 0; c < 4; c++) {
        uint32_t node;
        char what[16];
        snprintf(what, sizeof what, "node n%d", c + 1);
        if (dmm_read_node_ref(in, f[1 + c], what, path, line, &node, e) != 0) {
            return -1;
        }
        in->panel[k].node[c] = (uint16_t)node;
    }
    in->panel_line[k] = line;
    in->n_panels++;
    return 0;
}

/* Finds the file `name` (required or not) in the model directory. */
static int dmm_read_locate(const char *dir, const char *name, int required,
                           char *out, dmm_err *e)
{
    int rc = dmm_text_find(dir, name, out, DMM_TEXT_PATH, e);
    if (rc < 0) {
        return -1;
    }
    if (rc == 0) {
        out[0] = '\0';
        if (required) {
            char path[DMM_TEXT_PATH];
            snprintf(path, sizeof path, "%s/%s", dir, name);
            dmm_err_set(e, path, 0, "missing: the model needs this file");
            return -1;
        }
    }
    return 0;
}

static int dmm_read_locate_nodes(dmm_input *in, dmm_err *e)
{
    char n2[DMM_TEXT_PATH];
    if (dmm_read_locate(in->dir, "NODES.DAT", 0, in->nodes_path, e) != 0 ||
        dmm_read_locate(in->dir, "N2.DAT", 0, n2, e) != 0) {
        return -1;
    }
    if (in->nodes_path[0] != '\0' && n2[0] != '\0') {
        dmm_err_set(e, in->dir, 0, "both %s and %s exist; keep one", in->nodes_path,
                    n2);
        return -1;
    }
    if (in->nodes_path[0] == '\0') {
        if (n2[0] == '\0') {
            char path[DMM_TEXT_PATH];
            snprintf(path, sizeof path, "%s/NODES.DAT", in->dir);
            dmm_err_set(e, path, 0, "missing (neither NODES.DAT nor N2.DAT is there)");
            return -1;
        }
        snprintf(in->nodes_path, sizeof in->nodes_path, "%s", n2);
    }
    return 0;
}

static int dmm_read_files(dmm_input *in, dmm_err *e)
{
    if (dmm_read_locate_nodes(in, e) != 0 ||
        dmm_read_locate(in->dir, "CONNECT.DAT", 1, in->connect_path, e) != 0 ||
        dmm_read_locate(in->dir, "SUPPORT.DAT", 1, in->support_path, e) != 0 ||
        dmm_read_locate(in->dir, "FORCE.DAT", 0, in->force_path, e) != 0 ||
        dmm_read_locate(in->dir, "PANEL.DAT", 0, in->panel_path, e) != 0 ||
        dmm_read_locate(in->dir, "PARAMS.DAT", 0, in->params_path, e) != 0) {
        return -1;
    }
    if (dmm_read_lines(in, in->nodes_path, 3, "node x y", dmm_read_node, e) != 0) {
        return -1;
    }
    if (in->n_nodes < 2u) {
        dmm_err_set(e, in->nodes_path, 0, "a model needs at least 2 nodes, found %u",
                    (unsigned)in->n_nodes);
        return -1;
    }
    if (dmm_read_lines(in, in->connect_path, 5, "node1 node2 diameter type depth",
                       dmm_read_bar, e) != 0) {
        return -1;
    }
    if (in->n_bars == 0u) {
        dmm_err_set(e, in->connect_path, 0, "no bars");
        return -1;
    }
    if (dmm_read_lines(in, in->support_path, 3, "node direction value",
                       dmm_read_support, e) != 0) {
        return -1;
    }
    if (in->force_path[0] != '\0' &&
        dmm_read_lines(in, in->force_path, 3, "node direction magnitude",
                       dmm_read_force, e) != 0) {
        return -1;
    }
    if (in->panel_path[0] != '\0' &&
        dmm_read_lines(in, in->panel_path, 5, "panel n1 n2 n3 n4", dmm_read_panel,
                       e) != 0) {
        return -1;
    }
    return 0;
}

/* The builder's verdict, with the file and line of the item concerned. */
static int dmm_read_build_error(const dmm_input *in, const dmm_build_report *r,
                                dmm_err *e)
{
    static const char *const edge[4] = {"fibre n1-n2", "fibre n3-n4",
                                        "sheath n1-n3", "sheath n2-n4"};
    int32_t k = r->item;
    switch (r->error) {
    case DMM_BUILD_BAR_SIZE:
        if (r->other == 1) {
            dmm_err_set(e, in->connect_path, in->bar_line[k],
                        "bar %d: diameter (%g) and depth (%g) are too small: its "
                        "cross-section, largest force or stiffness is 0 in single precision",
                        k + 1, (double)in->bar[k].diameter, (double)in->bar[k].depth);
            break;
        }
        dmm_err_set(e, in->connect_path, in->bar_line[k],
                    "bar %d: diameter (%g) and depth (%g) must be positive", k + 1,
                    (double)in->bar[k].diameter, (double)in->bar[k].depth);
        break;
    case DMM_BUILD_BAR_ZERO_LENGTH:
        dmm_err_set(e, in->connect_path, in->bar_line[k],
                    "bar %d has zero length (nodes %u and %u are at the same point)",
                    k + 1, in->bar[k].node[0] + 1u, in->bar[k].node[1] + 1u);
        break;
    case DMM_BUILD_BAR_DUPLICATE:
        dmm_err_set(e, in->connect_path, in->bar_line[k],
                    "bar %d joins nodes %u and %u again (bar %d on line %u)", k + 1,
                    in->bar[k].node[0] + 1u, in->bar[k].node[1] + 1u, r->other + 1,
                    (unsigned)in->bar_line[r->other]);
        break;
    case DMM_BUILD_PANEL_DUPLICATE:
        dmm_err_set(e, in->panel_path, in->panel_line[k],
                    "panel %d has the two fibres of panel %d (line %u): the same panel "
                    "twice", k + 1, r->other + 1, (unsigned)in->panel_line[r->other]);
        break;
    case DMM_BUILD_PANEL_NODE:
        dmm_err_set(e, in->panel_path, in->panel_line[k],
                    "panel %d uses node %u twice (its four nodes must differ)", k + 1,
                    in->panel[k].node[r->other] + 1u);
        break;
    case DMM_BUILD_PANEL_EDGE: {
        static const int ends[4][2] = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};
        const uint16_t *n = in->panel[k].node;
        dmm_err_set(e, in->panel_path, in->panel_line[k],
                    "panel %d: its %s edge (nodes %u-%u) is not a %s bar in %s", k + 1,
                    edge[r->other], n[ends[r->other][0]] + 1u, n[ends[r->other][1]] + 1u,
                    r->other < 2 ? "fibre (type 1)" : "tendon sheath (type 2)",
                    in->connect_path);
        break;
    }
    case DMM_BUILD_PANEL_DEGENERATE:
        dmm_err_set(e, in->panel_path, in->panel_line[k],
                    "panel %d is degenerate: zero volume or zero pinnation angle "
                    "(check its node coordinates and order)",
                    k + 1);
        break;
    case DMM_BUILD_PANEL_TWISTED:
        dmm_err_set(e, in->panel_path, in->panel_line[k],
                    "panel %d is twisted: its corner angles turn different ways "
                    "(nodes must be ordered fibres n1-n2, n3-n4; sheaths n1-n3, n2-n4)",
                    k + 1);
        break;
    default:
        return dmm_params_build_error(in, r, e);
    }
    return -1;
}

const char *dmm_dof_label(uint32_t q, char *buf, size_t cap)
{
    snprintf(buf, cap, "u%u%c", (unsigned)(q / 2u + 1u), (q & 1u) ? 'y' : 'x');
    return buf;
}

int dmm_read_model(const char *dir, const char *const *sets, int n_sets,
                   dmm_input *in, dmm_err *e)
{
    dmm_build_report r;
    memset(in, 0, sizeof *in);
    snprintf(in->dir, sizeof in->dir, "%s", dir);
    if (dmm_read_files(in, e) != 0 || dmm_params_read(in, sets, n_sets, e) != 0) {
        return -1;
    }
    in->desc.n_nodes = in->n_nodes;
    in->desc.n_bars = in->n_bars;
    in->desc.n_panels = in->n_panels;
    in->desc.xy = in->xy;
    in->desc.fixed = in->fixed;
    in->desc.force = in->force;
    in->desc.load_dof = in->load_dof;
    in->desc.n_loads = in->n_loads;
    in->desc.driven = in->driven;
    in->desc.n_driven = in->n_driven;
    in->desc.bar = in->bar;
    in->desc.panel = in->panel;
    in->desc.mat = in->p.mat;
    in->desc.jacobian = in->p.jacobian;
    in->desc.no_lu_small = in->p.no_lu_small;
    if (dmm_build(&in->desc, &in->store, &in->model, &r) != DMM_BUILD_OK) {
        return dmm_read_build_error(in, &r, e);
    }
    if (in->model.n_unknowns == 0u) {
        dmm_err_set(e, in->support_path, 0,
                    "every degree of freedom is fixed or driven and there is no panel: "
                    "nothing moves, there is nothing to solve");
        return -1;
    }
    return dmm_diag_model(in, e);
}
