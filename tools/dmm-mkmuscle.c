/*
 * dmm-mkmuscle.c - writes a thesis-style model directory (SPEC.md section 8)
 * of a uni-pinnate muscle from its architecture.
 *
 *   dmm-mkmuscle --sheath-length LS --pennation DEG (--fibre-length LF |
 *                --muscle-length LM) --depth H [options] -o MODEL_DIR
 *
 * Geometry (thesis ch. 7.2; the appendix-B single panel is the case
 * --panels 1):
 * - Two parallel tendon sheaths (aponeuroses) of length LS, fibres of
 *   length LF at the pennation angle alpha to them: a parallelogram cut
 *   into N panels of equal sheath length LS/N.  Bottom sheath nodes B_0..B_N
 *   (B_0 is the origin), top sheath nodes T_0..T_N (T_N is the
 *   muscle-tendon junction), fibre bundle i from B_i to T_i.  The
 *   parallelogram is turned so that its diagonal B_0 -> T_N, the muscle's
 *   line of action, lies on +x (appendix B has exactly this layout).
 * - Nodes: B_i = node 2i+1, T_i = node 2i+2; the tendon's free end, if any,
 *   is the last node, on the x axis beyond T_N.  Panel i is
 *   (B_{i-1}, T_{i-1}, B_i, T_i): fibres n1-n2, n3-n4, sheaths n1-n3, n2-n4,
 *   with a positive mean sine (SPEC.md section 1).
 * - Bars in CONNECT.DAT: fibre B_0-T_0 ("fibre bundle 1"), then per panel
 *   the bottom sheath, the top sheath and the next fibre; the tendon last.
 * - Depth h(s) along the sheaths: uniform, or a plateau of depth H over the
 *   middle fraction p of the length tapering linearly to the end depth at
 *   both ends (thesis ch. 8.3).  Both sheaths of panel i get the mean of
 *   h over the panel's segment (the exact integral), so the depths of a
 *   coarser model are the averages of a finer one's (thesis ch. 8.2).
 * - Fibre bundle diameters from the sheath widths (thesis ch. 7.2, our
 *   reading): fibre i carries the sheath surface it is attached to, half of
 *   each adjacent segment (area = depth x length, the same top and bottom);
 *   its cross-section pi D^2 / 4 is that area (--fibre-area sheath, the
 *   default), or that area times sin(alpha), the physiological
 *   cross-section of the tissue between the sheaths (--fibre-area pcsa);
 *   or its diameter is the mean width of that sheath (--fibre-area width,
 *   appendix B's convention D = h, whose total fibre area grows with N).
 *   --fibre-diameter D gives every fibre the diameter D instead.
 *
 * The model is written to a temporary directory beside MODEL_DIR, read
 * back and checked by the same reader and mechanism check as `dmm check`,
 * and only then renamed into place; on any error, or a signal (dmm_out.h),
 * nothing is written.  MODEL_DIR must be absent or a directory (not a
 * symbolic link) of regular *.DAT files only; the new one keeps its mode
 * (or gets a new directory's, 0777 less the umask).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dmm_cli.h"
#include "dmm_capacity.h"
#include "dmm_in.h"
#include "dmm_out.h"

#define MK_PI 3.14159265358979323846
#define MK_MAX_PANELS ((DMM_MAX_NODES - 3) / 2 < DMM_MAX_PANELS ? (DMM_MAX_NODES - 3) / 2 : DMM_MAX_PANELS)
#define MK_MAX_NODES (2 * MK_MAX_PANELS + 3)
#define MK_MAX_BARS (3 * MK_MAX_PANELS + 2)

enum { MK_BC_ISOMETRIC, MK_BC_ISOTONIC, MK_BC_JUNCTION };
enum { MK_AREA_SHEATH, MK_AREA_PCSA, MK_AREA_WIDTH };

typedef struct {
    int panels;
    double sheath_len, fibre_len, muscle_len, pennation;
    double sheath_thick, depth, plateau, end_depth;
    int area_rule;
    double fibre_diam;
    double tendon_len, tendon_thick, tendon_width;
    int bc;
    double load;
    const char *set_val[DMM_KEY_COUNT]; /* --set values by key, NULL if none */
    const char *out;
    char args[2048]; /* the options as given, for the files' banner */
} mk_opts;

typedef struct {
    int i, j, type;
    double diam, depth;
} mk_bar;

typedef struct {
    int n_nodes, n_bars, n_panels, n_fixed;
    double xy[2 * MK_MAX_NODES];
    mk_bar bar[MK_MAX_BARS];
    int panel[MK_MAX_PANELS][4];
    int fixed[2 * MK_MAX_NODES][2]; /* node, direction (1-based) */
    int load_node;                  /* 0: no FORCE.DAT */
    double load;
} mk_model;

static mk_opts mk_o;
static mk_model mk_m;
static dmm_input mk_in;

static void mk_usage(FILE *f)
{
    fputs(
        "usage: dmm-mkmuscle [options] -o MODEL_DIR\n"
        "architecture (mm, degrees):\n"
        "  --panels N               panels along the sheaths (default 1)\n"
        "  --sheath-length LS       tendon sheath (aponeurosis) length (required)\n"
        "  --pennation DEG          angle between fibres and sheaths (required)\n"
        "  --fibre-length LF        fibre length, or instead\n"
        "  --muscle-length LM       origin to muscle-tendon junction distance\n"
        "  --sheath-thickness T     sheath bar 'diameter' (default 0.1, appendix B)\n"
        "  --depth H                sheath depth (width), uniform unless:\n"
        "  --plateau P --end-depth E  H over the middle fraction P of the length,\n"
        "                           tapering linearly to E at both ends\n"
        "  --fibre-area sheath|pcsa|width  fibre cross-section = the sheath area it\n"
        "                           serves (default), or that x sin(pennation); or the\n"
        "                           fibre diameter = that sheath's mean width\n"
        "  --fibre-diameter D       every fibre bundle this diameter instead\n"
        "  --tendon-length L --tendon-thickness T --tendon-width W\n"
        "                           a tendon (A = T x W) from the junction along +x\n"
        "supports:\n"
        "  --bc isometric           origin and insertion fixed (default); with a\n"
        "                           tendon the junction is also fixed in y\n"
        "  --bc isotonic --load F   insertion free in x, fixed in y, F newton along +x\n"
        "  --bc junction            thesis 8.2: junction free in x, fixed in y,\n"
        "                           tendon end fixed (needs a tendon)\n"
        "run parameters:\n"
        "  --set key=value          a PARAMS.DAT line (any key of docs/file-formats.md)\n",
        f);
}

/* A whole-field finite number, or an error naming the option. */
static int mk_number(const char *opt, const char *s, double *out)
{
    char *end = NULL;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "dmm-mkmuscle: %s '%s' is not a number\n", opt, s);
        return -1;
    }
    *out = v;
    return 0;
}

static int mk_word(const char *opt, const char *s, const char *const *words, int n,
                   int *out)
{
    int k;
    for (k = 0; k < n; k++) {
        if (strcmp(s, words[k]) == 0) {
            *out = k;
            return 0;
        }
    }
    fprintf(stderr, "dmm-mkmuscle: %s '%s': use", opt, s);
    for (k = 0; k < n; k++) {
        fprintf(stderr, "%s %s", k ? (k == n - 1 ? " or" : ",") : "", words[k]);
    }
    fputc('\n', stderr);
    return -1;
}

/* A PARAMS.DAT key=value: the key must be one the reader knows. */
static int mk_set(const char *kv)
{
    const char *eq = strchr(kv, '=');
    char key[64];
    size_t n;
    int k;
    if (eq == NULL || eq == kv || (n = (size_t)(eq - kv)) >= sizeof key) {
        fprintf(stderr, "dmm-mkmuscle: --set '%s': use key=value\n", kv);
        return -1;
    }
    memcpy(key, kv, n);
    key[n] = '\0';
    for (k = 0; k < DMM_KEY_COUNT; k++) {
        if (dmm_text_ieq(key, dmm_key_name[k])) {
            break;
        }
    }
    if (k == DMM_KEY_COUNT) {
        fprintf(stderr, "dmm-mkmuscle: --set '%s': unknown PARAMS.DAT key '%s'\n", kv, key);
        return -1;
    }
    if (eq[1] == '\0' || strpbrk(eq + 1, "#\r\n") != NULL) {
        fprintf(stderr, "dmm-mkmuscle: --set '%s': the value is empty or has '#'\n", kv);
        return -1;
    }
    mk_o.set_val[k] = eq + 1; /* a later --set of the same key wins */
    return 0;
}

/* One option with its value; returns 0, or -1 after an error message. */
static int mk_option(const char *opt, const char *val)
{
    static const char *const bcs[] = {"isometric", "isotonic", "junction"};
    static const char *const areas[] = {"sheath", "pcsa", "width"};
    static const struct {
        const char *name;
        double *dst;
    } nums[] = {
        {"--sheath-length", &mk_o.sheath_len}, {"--fibre-length", &mk_o.fibre_len},
        {"--muscle-length", &mk_o.muscle_len}, {"--pennation", &mk_o.pennation},
        {"--sheath-thickness", &mk_o.sheath_thick}, {"--depth", &mk_o.depth},
        {"--plateau", &mk_o.plateau}, {"--end-depth", &mk_o.end_depth},
        {"--fibre-diameter", &mk_o.fibre_diam}, {"--tendon-length", &mk_o.tendon_len},
        {"--tendon-thickness", &mk_o.tendon_thick},
        {"--tendon-width", &mk_o.tendon_width}, {"--load", &mk_o.load}};
    size_t k;
    double v;
    for (k = 0; k < sizeof nums / sizeof nums[0]; k++) {
        if (strcmp(opt, nums[k].name) == 0) {
            return mk_number(opt, val, nums[k].dst);
        }
    }
    if (strcmp(opt, "--panels") == 0) {
        if (mk_number(opt, val, &v) != 0) {
            return -1;
        }
        if (v != floor(v) || v < 1 || v > MK_MAX_PANELS) {
            fprintf(stderr, "dmm-mkmuscle: --panels '%s': a whole number 1..%d\n", val,
                    (int)MK_MAX_PANELS);
            return -1;
        }
        mk_o.panels = (int)v;
        return 0;
    }
    if (strcmp(opt, "--bc") == 0) {
        return mk_word(opt, val, bcs, 3, &mk_o.bc);
    }
    if (strcmp(opt, "--fibre-area") == 0) {
        return mk_word(opt, val, areas, 3, &mk_o.area_rule);
    }
    if (strcmp(opt, "--set") == 0) {
        return mk_set(val);
    }
    if (strcmp(opt, "-o") == 0) {
        mk_o.out = val;
        return 0;
    }
    fprintf(stderr, "dmm-mkmuscle: unknown option '%s' (see --help)\n", opt);
    return -1;
}

static void mk_defaults(void)
{
    memset(&mk_o, 0, sizeof mk_o);
    mk_o.panels = 1;
    mk_o.sheath_len = mk_o.fibre_len = mk_o.muscle_len = mk_o.pennation = NAN;
    mk_o.depth = mk_o.plateau = mk_o.end_depth = mk_o.fibre_diam = NAN;
    mk_o.tendon_len = mk_o.tendon_thick = mk_o.tendon_width = mk_o.load = NAN;
    mk_o.sheath_thick = 0.1;
    mk_o.bc = MK_BC_ISOMETRIC;
    mk_o.area_rule = MK_AREA_SHEATH;
}

/* Remembers the options (without -o) for the banner of every file. */
static void mk_remember(const char *opt, const char *val)
{
    size_t n = strlen(mk_o.args);
    if (strcmp(opt, "-o") != 0) {
        snprintf(mk_o.args + n, sizeof mk_o.args - n, " %s %s", opt, val);
    }
}

/* The options: 0, 1 when --help was printed, -1 after an error message. */
static int mk_parse(int argc, char **argv)
{
    int i;
    mk_defaults();
    for (i = 1; i < argc; i++) {
        char opt[64];
        const char *val, *eq = strchr(argv[i], '=');
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            mk_usage(stdout);
            return 1; /* done; standard output is checked on the way out */
        }
        if (strncmp(argv[i], "--", 2) == 0 && eq != NULL && strncmp(argv[i], "--set=", 6) != 0) {
            snprintf(opt, sizeof opt, "%.*s", (int)(eq - argv[i]), argv[i]);
            val = eq + 1;
        } else if (strcmp(argv[i], "--set=") == 0 || strncmp(argv[i], "--set=", 6) == 0) {
            snprintf(opt, sizeof opt, "--set");
            val = argv[i] + 6;
        } else if (i + 1 < argc && argv[i][0] == '-') {
            snprintf(opt, sizeof opt, "%s", argv[i]);
            val = argv[++i];
        } else {
            fprintf(stderr, "dmm-mkmuscle: '%s': %s\n", argv[i],
                    argv[i][0] == '-' ? "needs a value" : "unexpected argument");
            return -1;
        }
        if (mk_option(opt, val) != 0) {
            return -1;
        }
        mk_remember(opt, val);
    }
    return 0;
}

static int mk_require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "dmm-mkmuscle: %s\n", what);
    }
    return ok ? 0 : -1;
}

static int mk_given(double v)
{
    return !isnan(v);
}

static int mk_check_shape(void)
{
    mk_opts *o = &mk_o;
    int bad = 0;
    bad |= mk_require(o->out != NULL, "no output directory (-o MODEL_DIR)");
    bad |= mk_require(mk_given(o->sheath_len) && o->sheath_len > 0,
                      "--sheath-length must be given and > 0");
    bad |= mk_require(mk_given(o->pennation) && o->pennation > 0 && o->pennation < 90,
                      "--pennation must be given, between 0 and 90 degrees");
    bad |= mk_require(mk_given(o->fibre_len) != mk_given(o->muscle_len),
                      "give exactly one of --fibre-length and --muscle-length");
    bad |= mk_require(!mk_given(o->fibre_len) || o->fibre_len > 0,
                      "--fibre-length must be > 0");
    bad |= mk_require(!mk_given(o->muscle_len) || !mk_given(o->sheath_len) ||
                          o->muscle_len > o->sheath_len,
                      "--muscle-length must exceed --sheath-length");
    bad |= mk_require(o->sheath_thick > 0, "--sheath-thickness must be > 0");
    bad |= mk_require(mk_given(o->depth) && o->depth > 0, "--depth must be given and > 0");
    bad |= mk_require(mk_given(o->plateau) == mk_given(o->end_depth),
                      "--plateau and --end-depth go together");
    bad |= mk_require(!mk_given(o->plateau) || (o->plateau >= 0 && o->plateau <= 1),
                      "--plateau is a fraction of the length, 0..1");
    bad |= mk_require(!mk_given(o->end_depth) || o->end_depth > 0,
                      "--end-depth must be > 0");
    bad |= mk_require(!mk_given(o->fibre_diam) || o->fibre_diam > 0,
                      "--fibre-diameter must be > 0");
    return bad;
}

static int mk_check_ends(void)
{
    mk_opts *o = &mk_o;
    int tendon = mk_given(o->tendon_len);
    int bad = 0;
    bad |= mk_require(tendon == mk_given(o->tendon_thick) && tendon == mk_given(o->tendon_width),
                      "--tendon-length, --tendon-thickness and --tendon-width go together");
    bad |= mk_require(!tendon || (o->tendon_len > 0 && o->tendon_thick > 0 && o->tendon_width > 0),
                      "the tendon's length, thickness and width must be > 0");
    bad |= mk_require(o->bc != MK_BC_JUNCTION || tendon, "--bc junction needs a tendon");
    bad |= mk_require(mk_given(o->load) == (o->bc == MK_BC_ISOTONIC),
                      "--load goes with --bc isotonic, and isotonic needs a --load");
    return bad;
}

/* Integral of the depth profile h over [0, s] (mm^2). */
static double mk_depth_integral(double s)
{
    const mk_opts *o = &mk_o;
    double L = o->sheath_len, sa, he, H = o->depth;
    double ramp, full;
    if (!mk_given(o->plateau) || o->plateau >= 1) {
        return H * s;
    }
    sa = 0.5 * (1.0 - o->plateau) * L; /* end of the first taper */
    he = o->end_depth;
    ramp = he * sa + 0.5 * (H - he) * sa; /* integral over one taper */
    full = 2.0 * ramp + H * (L - 2.0 * sa);
    if (s <= sa) {
        return he * s + 0.5 * (H - he) * s * s / sa;
    }
    if (s <= L - sa) {
        return ramp + H * (s - sa);
    }
    s = L - s;
    return full - (he * s + 0.5 * (H - he) * s * s / sa);
}

static double mk_segment_depth(int k)
{
    double ds = mk_o.sheath_len / mk_o.panels;
    return (mk_depth_integral((k + 1) * ds) - mk_depth_integral(k * ds)) / ds;
}

/* Fibre bundle i (0..N): the sheath area it serves, to a diameter. */
static double mk_fibre_diameter(int i)
{
    const mk_opts *o = &mk_o;
    double half = 0.5 * o->sheath_len / o->panels, area = 0.0, len = 0.0;
    if (mk_given(o->fibre_diam)) {
        return o->fibre_diam;
    }
    if (i > 0) {
        area += half * mk_segment_depth(i - 1);
        len += half;
    }
    if (i < o->panels) {
        area += half * mk_segment_depth(i);
        len += half;
    }
    if (o->area_rule == MK_AREA_WIDTH) {
        return area / len; /* the mean width of that sheath (appendix B: D = h) */
    }
    if (o->area_rule == MK_AREA_PCSA) {
        area *= sin(o->pennation * MK_PI / 180.0);
    }
    return sqrt(4.0 * area / MK_PI);
}

static void mk_add_bar(int i, int j, int type, double diam, double depth)
{
    mk_bar *b = &mk_m.bar[mk_m.n_bars++];
    b->i = i;
    b->j = j;
    b->type = type;
    b->diam = diam;
    b->depth = depth;
}

static void mk_fix(int node, int dir)
{
    mk_m.fixed[mk_m.n_fixed][0] = node;
    mk_m.fixed[mk_m.n_fixed][1] = dir;
    mk_m.n_fixed++;
}

/* Nodes of the parallelogram, its diagonal on +x (see the header). */
static void mk_nodes(void)
{
    const mk_opts *o = &mk_o;
    double a = o->pennation * MK_PI / 180.0, lf = o->fibre_len, ls = o->sheath_len;
    double phi = -atan2(lf * sin(a), ls + lf * cos(a)); /* sheath direction */
    double sx = cos(phi), sy = sin(phi), fx = cos(phi + a), fy = sin(phi + a);
    int i, n = o->panels;
    for (i = 0; i <= n; i++) {
        double s = ls * i / n;
        mk_m.xy[4 * i] = s * sx + 0.0; /* + 0.0: no "-0.000000" */
        mk_m.xy[4 * i + 1] = s * sy + 0.0;
        mk_m.xy[4 * i + 2] = s * sx + lf * fx;
        mk_m.xy[4 * i + 3] = s * sy + lf * fy;
    }
    mk_m.xy[4 * n + 3] = 0.0; /* the junction is on the axis exactly */
    mk_m.n_nodes = 2 * n + 2;
    if (mk_given(o->tendon_len)) {
        mk_m.xy[2 * mk_m.n_nodes] = mk_m.xy[4 * n + 2] + o->tendon_len;
        mk_m.xy[2 * mk_m.n_nodes + 1] = 0.0;
        mk_m.n_nodes++;
    }
}

static void mk_bars_panels(void)
{
    const mk_opts *o = &mk_o;
    int i, n = o->panels;
    mk_add_bar(1, 2, 1, mk_fibre_diameter(0), mk_fibre_diameter(0));
    for (i = 1; i <= n; i++) {
        double h = mk_segment_depth(i - 1), d = mk_fibre_diameter(i);
        mk_add_bar(2 * i - 1, 2 * i + 1, 2, o->sheath_thick, h);
        mk_add_bar(2 * i, 2 * i + 2, 2, o->sheath_thick, h);
        mk_add_bar(2 * i + 1, 2 * i + 2, 1, d, d);
        mk_m.panel[i - 1][0] = 2 * i - 1;
        mk_m.panel[i - 1][1] = 2 * i;
        mk_m.panel[i - 1][2] = 2 * i + 1;
        mk_m.panel[i - 1][3] = 2 * i + 2;
    }
    mk_m.n_panels = n;
    if (mk_given(o->tendon_len)) {
        mk_add_bar(2 * n + 2, 2 * n + 3, 3, o->tendon_thick, o->tendon_width);
    }
}

static void mk_supports(void)
{
    const mk_opts *o = &mk_o;
    int last = mk_m.n_nodes, junction = 2 * o->panels + 2;
    mk_fix(1, 1);
    mk_fix(1, 2);
    if (last != junction) {
        mk_fix(junction, 2); /* held only along the tendon otherwise */
    }
    if (o->bc != MK_BC_ISOTONIC) {
        mk_fix(last, 1);
    }
    if (last != junction || o->bc == MK_BC_ISOTONIC || o->bc == MK_BC_ISOMETRIC) {
        mk_fix(last, 2);
    }
    if (o->bc == MK_BC_ISOTONIC) {
        mk_m.load_node = last;
        mk_m.load = o->load;
    }
}

static void mk_build(void)
{
    memset(&mk_m, 0, sizeof mk_m);
    if (!mk_given(mk_o.fibre_len)) {
        /* |LS s + LF f| = LM with s.f = cos(alpha): a quadratic in LF */
        double c = cos(mk_o.pennation * MK_PI / 180.0), ls = mk_o.sheath_len;
        mk_o.fibre_len = -ls * c + sqrt(ls * ls * c * c - ls * ls + mk_o.muscle_len * mk_o.muscle_len);
    }
    mk_nodes();
    mk_bars_panels();
    mk_supports();
}

/* ------------------------------------------------------------ writing */

/* The temporaries a signal must remove (dmm_out.h): the directory and
 * every file created in it. */
static int mk_slot[8];
static int mk_n_slots;

static int mk_track(const char *path, int dir)
{
    int slot = mk_n_slots < 8 ? dmm_out_track(path, dir) : -1;
    if (slot >= 0) {
        mk_slot[mk_n_slots++] = slot;
    }
    return slot;
}

static void mk_untrack_all(void)
{
    while (mk_n_slots > 0) {
        dmm_out_untrack(mk_slot[--mk_n_slots]);
    }
}

static FILE *mk_open(const char *dir, const char *name, const char *what)
{
    char path[DMM_TEXT_PATH + 64];
    FILE *f = NULL;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (mk_track(path, 0) >= 0) {
        f = fopen(path, "w"); /* in a directory of our own: a new file */
    }
    if (f == NULL) {
        fprintf(stderr, "dmm-mkmuscle: %s: cannot create: %s\n", path,
                mk_n_slots == 8 ? "too many files" : strerror(errno));
        return NULL;
    }
    fprintf(f, "# %s, written by dmm-mkmuscle%s\n", what, mk_o.args);
    return f;
}

static int mk_close(FILE *f, const char *dir, const char *name)
{
    if (dmm_out_close_file(f) != 0) {
        fprintf(stderr, "dmm-mkmuscle: %s/%s: cannot write: %s\n", dir, name, strerror(errno));
        return -1;
    }
    return 0;
}

static int mk_write_geometry(const char *dir)
{
    FILE *f;
    int k;
    if ((f = mk_open(dir, "NODES.DAT", "node x y (mm)")) == NULL) {
        return -1;
    }
    for (k = 0; k < mk_m.n_nodes; k++) {
        fprintf(f, "%d\t%.6f\t%.6f\n", k + 1, mk_m.xy[2 * k], mk_m.xy[2 * k + 1]);
    }
    if (mk_close(f, dir, "NODES.DAT") != 0 ||
        (f = mk_open(dir, "CONNECT.DAT",
                     "node1 node2 diameter type depth (mm; type 1 fibre, 2 sheath, 3 tendon)")) == NULL) {
        return -1;
    }
    for (k = 0; k < mk_m.n_bars; k++) {
        const mk_bar *b = &mk_m.bar[k];
        fprintf(f, "%d\t%d\t%.6g\t%d\t%.6g\n", b->i, b->j, b->diam, b->type, b->depth);
    }
    if (mk_close(f, dir, "CONNECT.DAT") != 0 ||
        (f = mk_open(dir, "PANEL.DAT", "panel n1 n2 n3 n4")) == NULL) {
        return -1;
    }
    for (k = 0; k < mk_m.n_panels; k++) {
        fprintf(f, "%d\t%d\t%d\t%d\t%d\n", k + 1, mk_m.panel[k][0], mk_m.panel[k][1],
                mk_m.panel[k][2], mk_m.panel[k][3]);
    }
    return mk_close(f, dir, "PANEL.DAT");
}

static int mk_write_supports(const char *dir)
{
    FILE *f = mk_open(dir, "SUPPORT.DAT", "node direction(1 x, 2 y) 0=fixed");
    int k;
    if (f == NULL) {
        return -1;
    }
    for (k = 0; k < mk_m.n_fixed; k++) {
        fprintf(f, "%d\t%d\t0\n", mk_m.fixed[k][0], mk_m.fixed[k][1]);
    }
    if (mk_close(f, dir, "SUPPORT.DAT") != 0) {
        return -1;
    }
    if (mk_m.load_node == 0) {
        return 0;
    }
    if ((f = mk_open(dir, "FORCE.DAT", "node direction force (N)")) == NULL) {
        return -1;
    }
    fprintf(f, "%d\t1\t%.9g\n", mk_m.load_node, mk_m.load);
    return mk_close(f, dir, "FORCE.DAT");
}

static int mk_write_params(const char *dir)
{
    /* thesis ch. 8.1 values (moduli as the program's prompts, SPEC.md 9) */
    static const struct {
        dmm_key key;
        const char *value;
    } defaults[] = {
        {DMM_KEY_E_SHEATH, "600"}, {DMM_KEY_E_TENDON, "1200"},
        {DMM_KEY_SIGMA_MAX, "0.4"}, {DMM_KEY_VMAX, "8"}, {DMM_KEY_DENSITY, "1e-9"},
        {DMM_KEY_ACTIVATION, "1"}, {DMM_KEY_DURATION, "1.0"}, {DMM_KEY_DT, "0.025"},
        {DMM_KEY_INTEGRATOR, "wilson"}, {DMM_KEY_VELOCITY_DEPENDENCE, "on"}};
    FILE *f = mk_open(dir, "PARAMS.DAT", "run parameters (docs/file-formats.md)");
    const char *value[DMM_KEY_COUNT] = {NULL};
    size_t k;
    if (f == NULL) {
        return -1;
    }
    for (k = 0; k < sizeof defaults / sizeof defaults[0]; k++) {
        value[defaults[k].key] = defaults[k].value;
    }
    for (k = 0; k < DMM_KEY_COUNT; k++) {
        if (mk_o.set_val[k] != NULL) {
            value[k] = mk_o.set_val[k];
        }
        if (value[k] != NULL) {
            fprintf(f, "%s = %s\n", dmm_key_name[k], value[k]);
        }
    }
    return mk_close(f, dir, "PARAMS.DAT");
}

/* ------------------------------------------------- checking, replacing */

/* The model as `dmm check` sees it: the reader, the builder and the
 * mechanism check.  Messages name the temporary copy; say what it is. */
static int mk_verify(const char *dir)
{
    dmm_instance inst;
    dmm_err e;
    size_t n = strlen(dir);
    if (dmm_read_model(dir, NULL, 0, &mk_in, &e) != 0) {
        /* name the file as it would have been called */
        int tmp = strncmp(e.msg, dir, n) == 0;
        fprintf(stderr, "dmm-mkmuscle: the model would be refused: %s%s\n",
                tmp ? mk_o.out : "", e.msg + (tmp ? n : 0));
        return -1;
    }
    if (dmm_cli_instance(&mk_in, &inst) != DMM_EXIT_OK || dmm_cli_probe(&mk_in, &inst) != DMM_EXIT_OK) {
        fprintf(stderr, "dmm-mkmuscle: the model fails dmm check; nothing written\n");
        return -1;
    }
    return 0;
}

/* Whether the entry name of dir is a model file: a regular file (not a
 * link, not a directory) named *.DAT. */
static int mk_is_model_file(const char *dir, const char *name, char *path, size_t cap)
{
    struct stat st;
    size_t n = strlen(name);
    snprintf(path, cap, "%s/%s", dir, name);
    return n >= 5 && dmm_text_ieq(name + n - 4, ".DAT") && lstat(path, &st) == 0 &&
           S_ISREG(st.st_mode);
}

/* Removes a directory holding only model files (regular *.DAT files); 0 if
 * it held only those (or is gone), -1 if it holds anything else or cannot
 * be read (then it is kept; with dry_run nothing is removed). */
static int mk_remove_model_dir(const char *dir, int dry_run)
{
    DIR *d = opendir(dir);
    struct dirent *ent;
    char path[DMM_TEXT_PATH + 300];
    int bad = 0;
    if (d == NULL) {
        return errno == ENOENT ? 0 : -1;
    }
    while ((errno = 0, ent = readdir(d)) != NULL) {
        if (strcmp(ent->d_name, ".") == 0 || strcmp(ent->d_name, "..") == 0) {
            continue;
        }
        if (!mk_is_model_file(dir, ent->d_name, path, sizeof path) ||
            (!dry_run && remove(path) != 0)) {
            bad = 1;
        }
    }
    bad |= errno != 0;
    closedir(d);
    if (!dry_run && !bad && rmdir(dir) != 0) {
        bad = 1;
    }
    return bad ? -1 : 0;
}

/* -o DIR: absent, or a real directory (not a symbolic link: replacing
 * the link would empty the directory it points to) holding only model
 * files.  *mode: the mode the model directory gets (the old one's, or a
 * new directory's).  0, or -1 after a message. */
static int mk_target(const char *out, mode_t *mode)
{
    struct stat st;
    *mode = dmm_out_new_mode(1);
    if (strcmp(out, "-") == 0 || out[0] == '\0') {
        fprintf(stderr, "dmm-mkmuscle: -o '%s': a model is a directory: give its path\n", out);
        return -1;
    }
    if (lstat(out, &st) != 0) {
        if (errno == ENOENT) {
            return 0;
        }
        fprintf(stderr, "dmm-mkmuscle: %s: %s\n", out, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode) || mk_remove_model_dir(out, 1) != 0) {
        fprintf(stderr, "dmm-mkmuscle: %s exists and is %s, not a model directory (only "
                        "regular *.DAT files); not replaced\n", out,
                S_ISDIR(st.st_mode) ? "a directory with other entries" : dmm_in_kind(st.st_mode));
        return -1;
    }
    *mode = (mode_t)(st.st_mode & 0777u);
    return 0;
}

/* tmp (complete, checked) becomes out; an old model there is replaced.
 * No signal in between: the old model is never lost half way. */
static int mk_replace(const char *tmp, const char *out)
{
    char old[DMM_TEXT_PATH + 16];
    struct stat st;
    sigset_t saved;
    mode_t mode;
    int rc = 0;
    if (mk_target(out, &mode) != 0) { /* it may have changed meanwhile */
        return -2;
    }
    snprintf(old, sizeof old, "%s.old", tmp);
    dmm_out_block(&saved);
    if (lstat(out, &st) != 0) {
        rc = rename(tmp, out) == 0 ? 0 : -1;
    } else if (rename(out, old) != 0) {
        rc = -1;
    } else if (rename(tmp, out) != 0) {
        rename(old, out);
        rc = -1;
    } else if (mk_remove_model_dir(old, 0) != 0) {
        fprintf(stderr, "dmm-mkmuscle: the previous model could not be removed: it is in %s\n",
                old);
    }
    if (rc == 0) {
        mk_untrack_all(); /* the temporaries are the model now */
    }
    dmm_out_unblock(&saved);
    return rc;
}

static int mk_write(void)
{
    char tmp[DMM_TEXT_PATH];
    sigset_t saved;
    mode_t mode;
    int rc, slot = -1;
    if (strlen(mk_o.out) + 16 >= sizeof tmp) {
        fprintf(stderr, "dmm-mkmuscle: %s: path too long\n", mk_o.out);
        return -1;
    }
    if (mk_target(mk_o.out, &mode) != 0) {
        return -1;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.XXXXXX", mk_o.out);
    while (strlen(tmp) > 0 && tmp[strlen(tmp) - 1] == '/') {
        tmp[strlen(tmp) - 1] = '\0';
    }
    dmm_out_block(&saved);
    if (mkdtemp(tmp) != NULL) {
        slot = mk_track(tmp, 1);
    }
    dmm_out_unblock(&saved);
    if (slot < 0 || chmod(tmp, mode) != 0) { /* mkdtemp gives 0700 */
        fprintf(stderr, "dmm-mkmuscle: %s: cannot create a directory beside it: %s\n",
                mk_o.out, strerror(errno));
        if (slot >= 0) {
            rmdir(tmp);
            mk_untrack_all();
        }
        return -1;
    }
    rc = mk_write_geometry(tmp);
    rc = rc != 0 ? rc : mk_write_supports(tmp);
    rc = rc != 0 ? rc : mk_write_params(tmp);
    rc = rc != 0 ? rc : mk_verify(tmp);
    if (rc == 0 && (rc = mk_replace(tmp, mk_o.out)) == -1) {
        fprintf(stderr, "dmm-mkmuscle: %s: cannot put the model in place: %s\n", mk_o.out,
                strerror(errno));
    }
    if (rc != 0) {
        mk_remove_model_dir(tmp, 0);
        mk_untrack_all();
    }
    return rc == 0 ? 0 : -1;
}

static int mk_main(int argc, char **argv)
{
    int rc = mk_parse(argc, argv);
    if (rc != 0) {
        return rc > 0 ? DMM_EXIT_OK : DMM_EXIT_INPUT;
    }
    if ((mk_check_shape() | mk_check_ends()) != 0) {
        return DMM_EXIT_INPUT;
    }
    mk_build();
    if (mk_write() != 0) {
        return DMM_EXIT_INPUT;
    }
    printf("%s: %d nodes, %d bars, %d panels; fibre length %.6g mm, pennation %.6g deg\n",
           mk_o.out, mk_m.n_nodes, mk_m.n_bars, mk_m.n_panels, mk_o.fibre_len, mk_o.pennation);
    return DMM_EXIT_OK;
}

int main(int argc, char **argv)
{
    dmm_out_std_init();
    return dmm_out_std_done("dmm-mkmuscle", mk_main(argc, argv));
}
