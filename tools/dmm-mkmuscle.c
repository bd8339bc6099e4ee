/*
 * dmm-mkmuscle.c - writes a thesis-style model directory (SPEC.md section 8)
 * of a uni-pinnate muscle from its architecture.
 *
 *   dmm-mkmuscle --sheath-length LS --pennation DEG (--fibre-length LF |
 *                --muscle-length LM) --depth H [options] -o MODEL_DIR
 *   dmm-mkmuscle --max-isometric-force F0 --optimal-fibre-length LOPT
 *                --tendon-slack-length LTS --pennation DEG [options] -o MODEL_DIR
 *
 * The second form builds the muscle from the parameters of a Hill-type
 * model (the section "From Hill parameters" below); the first from its
 * architecture.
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
 * From Hill parameters (--max-isometric-force given; docs/validation.md,
 * "A muscle from Hill parameters", says why each choice):
 * - The geometry at optimal fibre length: fibres of length LOPT at the
 *   pennation angle, --panels panels (default 8), sheaths of length LS
 *   (--sheath-length, default half the tendon slack length, shortened
 *   until the free tendon keeps at least half of it).  A Hill model's
 *   tendon slack length is that of tendon and aponeurosis together
 *   (Zajac 1989): the free tendon is LTS less the aponeuroses' share of
 *   the path, D - LOPT cos(alpha) with D the origin-junction distance, so
 *   that the muscle-tendon length at rest is LTS + LOPT cos(alpha) exactly.
 * - The tendon: toe law with the toe ending at F0/3 (Thelen 2003's
 *   shape: toe strain 0.612 e0), EA such that its strain at F0 is e0
 *   (--tendon-strain-at-f0, default 0.049, OpenSim's and DeGroote-Fregly's),
 *   E = e_tendon (1200 N/mm^2), a square cross-section of area EA / E.
 * - The sheaths: the same toe law and modulus (e_sheath = e_tendon unless
 *   --set), the tendon's cross-section (thickness = A / width), so that an
 *   aponeurosis at its loaded end strains as much as the tendon
 *   (Muramatsu et al. 2001; Arampatzis et al. 2005).
 * - Fibres: tension-only passive; total cross-section k F0 / sigma_max
 *   (the "pcsa" rule: the sheath width is F0 / (sigma_max LS sin alpha)),
 *   vmax = --vmax (l_opt/s, default 10 as OpenSim); activation dynamics
 *   first order with --tau-act, --tau-deact (0.01, 0.04 s).  No
 *   max_isometric_force (a host-only output column, force_norm, that the
 *   firmware replay of an example does not write); a --set of it, as
 *   dmm-osim gives, must be F0.
 * - Supports: origin fixed, junction held in y, the tendon's end (the
 *   insertion) driven in x by MOTION.DAT, fixed in y.
 * - The check: at full activation, the static equilibrium with the
 *   insertion driven by LTS e*, e* the tendon's strain at F0 cos(alpha),
 *   i.e. at the muscle-tendon length LTS (1 + e*) + LOPT cos(alpha) where a
 *   Hill model with this tendon has its fibres at LOPT and delivers
 *   F0 cos(alpha).  k is iterated until the model delivers F0 cos(alpha)
 *   there (--calibrate off: k = 1, the force is only reported).  The
 *   model's own run (PARAMS.DAT: static, MOTION.DAT) is that check.
 * Values are taken to 12 significant digits and the files' banner lists
 *   them in one order, so the same numbers give the same files however
 *   they were written (an importer converting from metres, or a hand).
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
#include "dmm_hill.h"
#include "dmm_in.h"
#include "dmm_out.h"

#define MK_PI 3.14159265358979323846
#define MK_MAX_PANELS ((DMM_MAX_NODES - 3) / 2 < DMM_MAX_PANELS ? (DMM_MAX_NODES - 3) / 2 : DMM_MAX_PANELS)
#define MK_MAX_NODES (2 * MK_MAX_PANELS + 3)
#define MK_MAX_BARS (3 * MK_MAX_PANELS + 2)

enum { MK_BC_ISOMETRIC, MK_BC_ISOTONIC, MK_BC_JUNCTION, MK_BC_HILL };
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
    /* Hill parameters (hill: --max-isometric-force given) */
    int hill, panels_given, calibrate;
    double f0, l_opt, l_slack, strain_f0, vmax, tau_act, tau_deact;
    /* derived by mk_hill_design */
    double fibre_scale;     /* k: fibre area / (F0 / sigma_max) */
    double sigma, e_tendon, e_sheath, toe_strain, tendon_ea, drive, target, excess;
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
    int fixed[2 * MK_MAX_NODES][3]; /* node, direction (1-based), value */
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
        "  --set key=value          a PARAMS.DAT line (any key of docs/file-formats.md)\n"
        "\n"
        "usage: dmm-mkmuscle --max-isometric-force F0 --optimal-fibre-length LOPT\n"
        "                    --tendon-slack-length LTS --pennation DEG [options] -o MODEL_DIR\n"
        "from the parameters of a Hill-type muscle (units mm, N, s, degrees; OpenSim's\n"
        "metres and radians converted by the caller):\n"
        "  --max-isometric-force F0     N, the fibres' force at optimal length\n"
        "  --optimal-fibre-length LOPT  mm\n"
        "  --tendon-slack-length LTS    mm, tendon and aponeurosis together\n"
        "  --pennation DEG              degrees, at optimal fibre length (0 < DEG < 90)\n"
        "  --tendon-strain-at-f0 E0     tendon strain at F0 (default 0.049)\n"
        "  --vmax V                     maximum contraction velocity, optimal fibre\n"
        "                               lengths per second (default 10)\n"
        "  --tau-act T --tau-deact T    activation time constants, s (0.01, 0.04)\n"
        "  --panels N                   panels along the sheaths (default 8)\n"
        "  --sheath-length LS           mm (default LTS / 2, less if the free tendon\n"
        "                               would keep under half of LTS)\n"
        "  --sheath-thickness T         mm (default: the tendon's cross-section over\n"
        "                               the sheath width, so both strain alike)\n"
        "  --calibrate on|off           scale the fibre area until the isometric check\n"
        "                               delivers F0 cos(pennation) (default on)\n"
        "  --set key=value              as above (e_tendon, e_sheath, sigma_max, ...;\n"
        "                               not the keys these options set)\n"
        "  dmm-mkmuscle --reference-curve force-length|force-velocity\n"
        "                               prints OpenSim's default Millard2012 curve and\n"
        "                               DMM's own law as CSV (docs/validation.md)\n"
        "It writes the muscle at optimal fibre length with a toe tendon and toe sheaths,\n"
        "tension-only passive fibres, the insertion driven in x by MOTION.DAT, and\n"
        "checks it: at full activation and muscle-tendon length LTS (1 + e*) +\n"
        "LOPT cos(DEG), e* the tendon strain at F0 cos(DEG) (where a Hill model with this\n"
        "tendon has its fibres at LOPT), the force must be F0 cos(DEG) within 2 %; what\n"
        "it chose and what the check gave are printed.  `dmm run MODEL_DIR` repeats it.\n",
        f);
}

/* v to 12 significant digits: a value converted from metres (0.051 * 1000
 * = 51.000000000000007) and the same value typed (51) give one model. */
static double mk_round12(double v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%.12g", v);
    return strtod(buf, NULL);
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
        {"--tendon-width", &mk_o.tendon_width}, {"--load", &mk_o.load},
        {"--max-isometric-force", &mk_o.f0}, {"--optimal-fibre-length", &mk_o.l_opt},
        {"--tendon-slack-length", &mk_o.l_slack}, {"--tendon-strain-at-f0", &mk_o.strain_f0},
        {"--vmax", &mk_o.vmax}, {"--tau-act", &mk_o.tau_act}, {"--tau-deact", &mk_o.tau_deact}};
    static const char *const on_off[] = {"off", "on"};
    size_t k;
    double v;
    for (k = 0; k < sizeof nums / sizeof nums[0]; k++) {
        if (strcmp(opt, nums[k].name) == 0) {
            if (mk_number(opt, val, nums[k].dst) != 0) {
                return -1;
            }
            *nums[k].dst = mk_round12(*nums[k].dst);
            return 0;
        }
    }
    if (strcmp(opt, "--calibrate") == 0) {
        return mk_word(opt, val, on_off, 2, &mk_o.calibrate);
    }
    if (strcmp(opt, "--panels") == 0) {
        if (mk_number(opt, val, &v) != 0) {
            return -1;
        }
        /* digits only, as dmm-osim --panels: strtod took 0x10 for 16 */
        if (v != floor(v) || v < 1 || v > MK_MAX_PANELS ||
            strspn(val, "0123456789") != strlen(val)) {
            fprintf(stderr, "dmm-mkmuscle: --panels '%s': a whole number 1..%d\n", val,
                    (int)MK_MAX_PANELS);
            return -1;
        }
        mk_o.panels = (int)v;
        mk_o.panels_given = 1;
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
    mk_o.sheath_thick = NAN; /* 0.1 (appendix B), or the Hill rule */
    mk_o.f0 = mk_o.l_opt = mk_o.l_slack = NAN;
    mk_o.strain_f0 = 0.049;
    mk_o.vmax = 10.0;
    mk_o.tau_act = 0.01;
    mk_o.tau_deact = 0.04;
    mk_o.calibrate = 1;
    mk_o.fibre_scale = 1.0;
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

/* --reference-curve NAME: the normalised curves of docs/validation.md as
 * CSV on standard output: OpenSim's Millard2012 defaults beside DMM's own
 * laws (dmm_hill.h). */
static int mk_reference_curve(const char *name)
{
    int i;
    if (strcmp(name, "force-length") == 0) {
        printf("norm_fibre_length,millard2012_active,dmm_active,dmm_passive\n");
        for (i = 40; i <= 190; i++) {
            double x = i / 100.0;
            printf("%.2f,%.6f,%.6f,%.6f\n", x, dmm_hill_millard_fl(x), dmm_hill_dmm_fl(x),
                   dmm_hill_dmm_fp(x));
        }
        return 0;
    }
    if (strcmp(name, "force-velocity") == 0) {
        printf("norm_fibre_velocity,millard2012,dmm\n");
        for (i = -100; i <= 100; i++) {
            double v = i / 100.0;
            printf("%.2f,%.6f,%.6f\n", v, dmm_hill_millard_fv(v), dmm_hill_dmm_fv(v));
        }
        return 0;
    }
    fprintf(stderr, "dmm-mkmuscle: --reference-curve '%s': use force-length or "
                    "force-velocity\n", name);
    return -1;
}

/* The options: 0, 1 when --help or a curve was printed, -1 after an error
 * message. */
static int mk_parse(int argc, char **argv)
{
    int i;
    mk_defaults();
    if (argc == 3 && strcmp(argv[1], "--reference-curve") == 0) {
        return mk_reference_curve(argv[2]) == 0 ? 1 : -1;
    }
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

/* Whether option opt was given (mk_remember's record). */
static int mk_was_given(const char *opt)
{
    char pat[64];
    snprintf(pat, sizeof pat, " %s ", opt);
    return strstr(mk_o.args, pat) != NULL;
}

/* The options of one form that the other does not take. */
static const char *const mk_hill_only[] = {
    "--max-isometric-force", "--optimal-fibre-length", "--tendon-slack-length",
    "--tendon-strain-at-f0", "--vmax", "--tau-act", "--tau-deact", "--calibrate"};
static const char *const mk_arch_only[] = {
    "--fibre-length", "--muscle-length", "--depth", "--plateau", "--end-depth",
    "--fibre-area", "--fibre-diameter", "--tendon-length", "--tendon-thickness",
    "--tendon-width", "--bc", "--load"};
/* PARAMS keys the Hill form sets from its own options. */
static const struct {
    dmm_key key;
    const char *use;
} mk_hill_keys[] = {{DMM_KEY_VMAX, "--vmax"},
                    {DMM_KEY_TAU_ACT, "--tau-act"},
                    {DMM_KEY_TAU_DEACT, "--tau-deact"},
                    {DMM_KEY_TENDON_TOE_STRAIN, "--tendon-strain-at-f0"},
                    {DMM_KEY_TENDON_LAW, "--tendon-strain-at-f0 (the toe law)"},
                    {DMM_KEY_MOTION_FILE, "the MOTION.DAT it writes (copy the model to drive it "
                                          "otherwise)"},
                    {DMM_KEY_OPTIMUM_MUSCLE_LENGTH, "--optimal-fibre-length"},
                    {DMM_KEY_ORIGIN_NODE, "the geometry it writes"},
                    {DMM_KEY_INSERTION_NODE, "the geometry it writes"}};

static int mk_check_forms(void)
{
    size_t k;
    int bad = 0;
    mk_o.hill = mk_was_given("--max-isometric-force");
    for (k = 0; k < sizeof mk_hill_only / sizeof mk_hill_only[0]; k++) {
        if (!mk_o.hill && mk_was_given(mk_hill_only[k])) {
            fprintf(stderr, "dmm-mkmuscle: %s is a Hill parameter: give it with "
                            "--max-isometric-force (see --help)\n", mk_hill_only[k]);
            bad = -1;
        }
    }
    for (k = 0; k < sizeof mk_arch_only / sizeof mk_arch_only[0]; k++) {
        if (mk_o.hill && mk_was_given(mk_arch_only[k])) {
            fprintf(stderr, "dmm-mkmuscle: %s is not taken with --max-isometric-force: "
                            "the Hill form derives it (see --help)\n", mk_arch_only[k]);
            bad = -1;
        }
    }
    if (mk_o.hill && mk_o.set_val[DMM_KEY_MAX_ISOMETRIC_FORCE] != NULL) {
        /* the importer's spelling of F0 (the force_norm column): the same */
        double f = NAN;
        if (mk_number("--set max_isometric_force", mk_o.set_val[DMM_KEY_MAX_ISOMETRIC_FORCE],
                      &f) != 0 || mk_round12(f) != mk_o.f0) {
            fprintf(stderr, "dmm-mkmuscle: --set max_isometric_force: with "
                            "--max-isometric-force it is that value (%.12g N)\n", mk_o.f0);
            bad = -1;
        }
    }
    for (k = 0; mk_o.hill && k < sizeof mk_hill_keys / sizeof mk_hill_keys[0]; k++) {
        if (mk_o.set_val[mk_hill_keys[k].key] != NULL) {
            fprintf(stderr, "dmm-mkmuscle: --set %s: with --max-isometric-force it comes "
                            "from %s\n", dmm_key_name[mk_hill_keys[k].key], mk_hill_keys[k].use);
            bad = -1;
        }
    }
    return bad;
}

/* A --set value that the Hill form computes with: def when not given. */
static int mk_set_number(dmm_key key, double def, double *out)
{
    const char *v = mk_o.set_val[key];
    char opt[80];
    *out = def;
    if (v == NULL) {
        return 0;
    }
    snprintf(opt, sizeof opt, "--set %s", dmm_key_name[key]);
    if (mk_number(opt, v, out) != 0) {
        return -1;
    }
    if (!(*out > 0)) {
        fprintf(stderr, "dmm-mkmuscle: %s=%s must be > 0\n", opt, v);
        return -1;
    }
    return 0;
}

static int mk_check_hill(void)
{
    mk_opts *o = &mk_o;
    int bad = 0;
    bad |= mk_require(o->out != NULL, "no output directory (-o MODEL_DIR)");
    bad |= mk_require(o->f0 >= 1e-6 && o->f0 <= 1e9,
                      "--max-isometric-force must be between 1e-6 and 1e9 N (the range of "
                      "PARAMS.DAT's max_isometric_force)");
    bad |= mk_require(mk_given(o->l_opt) && o->l_opt > 0,
                      "--optimal-fibre-length must be given and > 0");
    bad |= mk_require(mk_given(o->l_slack) && o->l_slack > 0,
                      "--tendon-slack-length must be given and > 0 (DMM's tendon is a bar)");
    bad |= mk_require(mk_given(o->pennation) && o->pennation > 0 && o->pennation < 90,
                      "--pennation must be given, between 0 and 90 degrees (a DMM panel "
                      "needs fibres at an angle to its sheaths)");
    bad |= mk_require(o->strain_f0 > 0 && o->strain_f0 < 0.5,
                      "--tendon-strain-at-f0 must be between 0 and 0.5");
    bad |= mk_require(o->vmax > 0, "--vmax must be > 0");
    bad |= mk_require(o->tau_act > 0 && o->tau_deact > 0,
                      "--tau-act and --tau-deact must be > 0");
    bad |= mk_require(!mk_given(o->sheath_len) || o->sheath_len > 0,
                      "--sheath-length must be > 0");
    bad |= mk_require(!mk_given(o->sheath_thick) || o->sheath_thick > 0,
                      "--sheath-thickness must be > 0");
    if (bad == 0) {
        bad |= mk_set_number(DMM_KEY_SIGMA_MAX, 0.4, &o->sigma);
        bad |= mk_set_number(DMM_KEY_E_TENDON, 1200.0, &o->e_tendon);
        bad |= mk_set_number(DMM_KEY_E_SHEATH, o->e_tendon, &o->e_sheath);
    }
    return bad;
}

static int mk_check_shape(void)
{
    mk_opts *o = &mk_o;
    int bad = 0;
    if (!mk_given(o->sheath_thick)) {
        o->sheath_thick = 0.1; /* appendix B */
    }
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

/* ------------------------------------------------- from Hill parameters */

/* The aponeuroses' share of the muscle-tendon path with sheaths of length
 * ls: the origin-junction distance less the fibres' projection. */
static double mk_hill_excess(double ls)
{
    double l = mk_o.l_opt, c = cos(mk_o.pennation * MK_PI / 180.0);
    return sqrt(ls * ls + l * l + 2.0 * ls * l * c) - l * c;
}

/* The architecture of the Hill form (see the header); 0, or -1 after a
 * message. */
static int mk_hill_design(void)
{
    mk_opts *o = &mk_o;
    double a = o->pennation * MK_PI / 180.0, area_t;
    if (!o->panels_given) {
        o->panels = 8;
    }
    if (!mk_given(o->sheath_len)) {
        double lo = 0.0, hi = 0.5 * o->l_slack;
        int it;
        if (mk_hill_excess(0.0) >= 0.5 * o->l_slack) {
            fprintf(stderr, "dmm-mkmuscle: --tendon-slack-length %g mm is too short for "
                            "fibres of %g mm at %g degrees: their own slant takes %g mm of "
                            "the path, more than half of it\n",
                    o->l_slack, o->l_opt, o->pennation, mk_hill_excess(0.0));
            return -1;
        }
        for (it = 0; it < 200 && mk_hill_excess(hi) > 0.5 * o->l_slack; it++) {
            double mid = 0.5 * (lo + hi);
            if (mk_hill_excess(mid) > 0.5 * o->l_slack) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        o->sheath_len = mk_round12(hi);
        if (!(o->sheath_len > 1e-6 * o->l_opt)) {
            /* the slant takes all but a rounding error of half the path
               (60 degrees and a tendon as long as the fibres: exactly half):
               sheaths of no length, their nodes at one point */
            fprintf(stderr, "dmm-mkmuscle: --tendon-slack-length %g mm is too short for "
                            "fibres of %g mm at %g degrees: their own slant takes %g mm of "
                            "the path, half of it, and leaves the aponeuroses %g mm\n",
                    o->l_slack, o->l_opt, o->pennation, mk_hill_excess(0.0), o->sheath_len);
            return -1;
        }
    }
    o->excess = mk_hill_excess(o->sheath_len);
    if (o->excess >= o->l_slack) {
        fprintf(stderr, "dmm-mkmuscle: --sheath-length %g mm leaves no free tendon: the "
                        "aponeuroses take %g mm of the %g mm tendon slack length\n",
                o->sheath_len, o->excess, o->l_slack);
        return -1;
    }
    o->toe_strain = dmm_hill_toe_strain(o->strain_f0);
    o->tendon_ea = dmm_hill_tendon_ea(o->f0, o->strain_f0);
    area_t = o->tendon_ea / o->e_tendon;
    o->fibre_len = o->l_opt;
    o->depth = o->f0 / o->sigma / (o->sheath_len * sin(a));
    if (!mk_given(o->sheath_thick)) {
        o->sheath_thick = area_t / o->depth * o->e_tendon / o->e_sheath;
    }
    o->area_rule = MK_AREA_PCSA;
    o->tendon_len = o->l_slack - o->excess;
    o->tendon_thick = o->tendon_width = sqrt(area_t);
    o->bc = MK_BC_HILL;
    o->target = o->f0 * cos(a);
    o->drive = o->l_slack * dmm_hill_toe_strain_at(o->target / o->tendon_ea, o->toe_strain);
    return 0;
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
    return sqrt(4.0 * area * o->fibre_scale / MK_PI);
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

static void mk_support(int node, int dir, int value)
{
    mk_m.fixed[mk_m.n_fixed][0] = node;
    mk_m.fixed[mk_m.n_fixed][1] = dir;
    mk_m.fixed[mk_m.n_fixed][2] = value;
    mk_m.n_fixed++;
}

static void mk_fix(int node, int dir)
{
    mk_support(node, dir, 0);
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
    if (o->bc == MK_BC_HILL) { /* the insertion driven along the tendon */
        mk_fix(junction, 2);
        mk_support(last, 1, 2);
        mk_fix(last, 2);
        return;
    }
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

/* A file of the temporary model directory dir; again: rewritten (it is
 * tracked already). */
static FILE *mk_open_file(const char *dir, const char *name, const char *what, int again)
{
    char path[DMM_TEXT_PATH + 64];
    FILE *f = NULL;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (again || mk_track(path, 0) >= 0) {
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

static FILE *mk_open(const char *dir, const char *name, const char *what)
{
    return mk_open_file(dir, name, what, 0);
}

static int mk_close(FILE *f, const char *dir, const char *name)
{
    if (dmm_out_close_file(f) != 0) {
        fprintf(stderr, "dmm-mkmuscle: %s/%s: cannot write: %s\n", dir, name, strerror(errno));
        return -1;
    }
    return 0;
}

/* CONNECT.DAT (again: rewritten with the calibrated fibres). */
static int mk_write_bars(const char *dir, int again)
{
    FILE *f = mk_open_file(dir, "CONNECT.DAT",
                           "node1 node2 diameter type depth (mm; type 1 fibre, 2 sheath, 3 tendon)",
                           again);
    int k;
    if (f == NULL) {
        return -1;
    }
    for (k = 0; k < mk_m.n_bars; k++) {
        const mk_bar *b = &mk_m.bar[k];
        fprintf(f, "%d\t%d\t%.6g\t%d\t%.6g\n", b->i, b->j, b->diam, b->type, b->depth);
    }
    return mk_close(f, dir, "CONNECT.DAT");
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
    if (mk_close(f, dir, "NODES.DAT") != 0 || mk_write_bars(dir, 0) != 0 ||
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
    FILE *f = mk_open(dir, "SUPPORT.DAT", mk_o.hill ? "node direction(1 x, 2 y) 0=fixed 2=driven"
                                                    : "node direction(1 x, 2 y) 0=fixed");
    int k;
    if (f == NULL) {
        return -1;
    }
    for (k = 0; k < mk_m.n_fixed; k++) {
        fprintf(f, "%d\t%d\t%d\n", mk_m.fixed[k][0], mk_m.fixed[k][1], mk_m.fixed[k][2]);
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

/* The Hill form's PARAMS.DAT values (the check's run: static, the
 * activation ramped over 0.5 s with the drive, held to 1 s) into value. */
static void mk_hill_params(const char **value)
{
    static char num[8][32];
    static const struct {
        dmm_key key;
        const char *value;
    } fixed[] = {{DMM_KEY_DENSITY, "1e-9"},       {DMM_KEY_ACTIVATION, "1"},
                 {DMM_KEY_DURATION, "1.0"},       {DMM_KEY_DT, "0.025"},
                 {DMM_KEY_RAMP_TIME, "0.5"},      {DMM_KEY_INTEGRATOR, "static"},
                 {DMM_KEY_VELOCITY_DEPENDENCE, "on"}, {DMM_KEY_SHEATH_LAW, "toe"},
                 {DMM_KEY_TENDON_LAW, "toe"},     {DMM_KEY_PASSIVE, "tension_only"},
                 {DMM_KEY_ACTIVATION_DYNAMICS, "first_order"},
                 {DMM_KEY_MOTION_FILE, "MOTION.DAT"}};
    const struct {
        dmm_key key;
        double v;
    } derived[] = {{DMM_KEY_E_SHEATH, mk_o.e_sheath},   {DMM_KEY_E_TENDON, mk_o.e_tendon},
                   {DMM_KEY_SIGMA_MAX, mk_o.sigma},     {DMM_KEY_VMAX, mk_o.vmax},
                   {DMM_KEY_SHEATH_TOE_STRAIN, mk_o.toe_strain},
                   {DMM_KEY_TENDON_TOE_STRAIN, mk_o.toe_strain},
                   {DMM_KEY_TAU_ACT, mk_o.tau_act}, {DMM_KEY_TAU_DEACT, mk_o.tau_deact}};
    size_t k;
    for (k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
        value[fixed[k].key] = fixed[k].value;
    }
    for (k = 0; k < sizeof derived / sizeof derived[0]; k++) {
        snprintf(num[k], sizeof num[k], "%.12g", derived[k].v);
        value[derived[k].key] = num[k];
    }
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
    for (k = 0; !mk_o.hill && k < sizeof defaults / sizeof defaults[0]; k++) {
        value[defaults[k].key] = defaults[k].value;
    }
    if (mk_o.hill) {
        mk_hill_params(value);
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

/* MOTION.DAT of the Hill form: the insertion driven to the check's length
 * with the activation ramp, then held. */
static int mk_write_motion(const char *dir)
{
    FILE *f;
    if (!mk_o.hill) {
        return 0;
    }
    f = mk_open(dir, "MOTION.DAT", "t (s) and the insertion's x displacement (mm), "
                                   "to the length of the isometric check");
    if (f == NULL) {
        return -1;
    }
    fprintf(f, "0\t0\n0.5\t%.9g\n", mk_o.drive);
    return mk_close(f, dir, "MOTION.DAT");
}

/* ------------------------------------------------- checking, replacing */

/* A path of in that starts with the temporary directory dir, as it will
 * be called: under mk_o.out. */
static void mk_display_path(char *path, const char *dir)
{
    char buf[DMM_TEXT_PATH];
    size_t n = strlen(dir);
    if (strncmp(path, dir, n) == 0 &&
        (size_t)snprintf(buf, sizeof buf, "%s%s", mk_o.out, path + n) < sizeof buf) {
        memcpy(path, buf, strlen(buf) + 1u);
    }
}

/* The model as `dmm check` sees it: the reader, the builder and the
 * mechanism check.  The reader's messages name the temporary copy, and
 * so would the check's: both are told the name it will have (a user
 * never sees out.tmp.XXXXXX, which is gone when the message is read). */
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
    mk_display_path(mk_in.dir, dir);
    mk_display_path(mk_in.nodes_path, dir);
    mk_display_path(mk_in.connect_path, dir);
    mk_display_path(mk_in.support_path, dir);
    mk_display_path(mk_in.force_path, dir);
    mk_display_path(mk_in.panel_path, dir);
    mk_display_path(mk_in.params_path, dir);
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

/* ------------------------------------------------ the isometric check */

#define MK_CHECK_PARTS 20 /* static steps from rest to the check */
static dmm_hill_state mk_result;

static int mk_hill_check(dmm_hill_state *st)
{
    char why[256];
    double drive = mk_o.drive;
    if (dmm_hill_equilibrium(&mk_in, 1.0, &drive, MK_CHECK_PARTS, st, why, sizeof why) != 0) {
        fprintf(stderr, "dmm-mkmuscle: the isometric check failed: %s; nothing written\n",
                why);
        return -1;
    }
    return 0;
}

/* The fibres of mk_in with area scale k (their diameters when the model
 * was read had scale k0), rebuilt. */
static int mk_rescale(double k, double k0)
{
    dmm_build_report rep;
    int b;
    for (b = 0; b < mk_m.n_bars; b++) {
        if (mk_m.bar[b].type == DMM_BAR_FIBRE) {
            mk_in.bar[b].diameter = (float)(mk_m.bar[b].diam * sqrt(k / k0));
        }
    }
    if (dmm_build(&mk_in.desc, &mk_in.store, &mk_in.model, &rep) != DMM_BUILD_OK) {
        fprintf(stderr, "dmm-mkmuscle: fibre area scale %g: %s\n", k, rep.what);
        return -1;
    }
    return 0;
}

/* The next area scale: the fixed point k F_target / F while it at least
 * halves the error a try (as it does where the force is nearly
 * proportional to the fibre area, and the models written before stay the
 * same to the bit), else the secant of ln F against ln k through the
 * last two checks, its slope s within (0.05, 4) or taken as 1, the step
 * in ln k within +-1.  The fixed point converges as |1 - s| a try, and s
 * is not always near 1: 8,000 N on fibres of 10 mm with a tendon of
 * 300 mm has s = 1.9, the tries swung about the target by 0.9 of their
 * last error and were 0.2 % off after 40 (nothing written); the secant
 * reaches 1e-4 in a few more. */
static double mk_next_scale(double k, double f, double k_prev, double f_prev)
{
    double s = 1.0, step;
    double err = fabs(f / mk_o.target - 1.0), err_prev = fabs(f_prev / mk_o.target - 1.0);
    if (k_prev <= 0.0 || err <= 0.5 * err_prev) {
        return k * (mk_o.target / f);
    }
    if (f_prev > 0.0 && k != k_prev) {
        double slope = (log(f) - log(f_prev)) / (log(k) - log(k_prev));
        s = slope > 0.05 && slope < 4.0 ? slope : 1.0;
    }
    step = (log(mk_o.target) - log(f)) / s;
    step = step > 1.0 ? 1.0 : (step < -1.0 ? -1.0 : step);
    return k * exp(step);
}

/* The Hill form: k until the check delivers the target
 * (mk_next_scale), CONNECT.DAT rewritten with it, read back and checked
 * again: mk_result is what the written model does. */
/* The bracket of the area scale: the largest k whose check fell short of
 * the target and the smallest that passed it (0 until one is seen). */
typedef struct {
    double lo, f_lo, hi, f_hi;
} mk_bracket;

static void mk_bracket_add(mk_bracket *b, double k, double f)
{
    if (f < mk_o.target && (b->lo == 0.0 || k > b->lo)) {
        b->lo = k;
        b->f_lo = f;
    } else if (f >= mk_o.target && (b->hi == 0.0 || k < b->hi)) {
        b->hi = k;
        b->f_hi = f;
    }
}

/* Within a bracket, the next scale is mk_next_scale's while it falls
 * inside the bracket and the tries are fewer than ten; else the secant of
 * ln F against ln k through the bracket's ends (false position), or the
 * bracket's geometric middle where that secant comes within a tenth of
 * the bracket of either end.  Why: 20 N on 10 mm fibres with a 400 mm
 * tendon has d ln F / d ln k of 4 to 6, outside mk_next_scale's trusted
 * slopes, and its tries cycled between 18.7, 20.3 and 22.8 N about the
 * target of 19.9 N for all 40 (nothing written); the bracket holds the
 * target from the second try, and halving it converges whatever the
 * slope. */
static double mk_bracketed(const mk_bracket *b, double next, int it)
{
    double l, h, x;
    if (b->lo == 0.0 || b->hi == 0.0 || (it < 10 && next > b->lo && next < b->hi)) {
        return next;
    }
    l = log(b->lo);
    h = log(b->hi);
    x = l + (h - l) * (log(mk_o.target) - log(b->f_lo)) / (log(b->f_hi) - log(b->f_lo));
    if (!(x > l + 0.1 * (h - l) && x < h - 0.1 * (h - l))) {
        x = 0.5 * (l + h);
    }
    return exp(x);
}

static int mk_calibrate(const char *dir)
{
    double k = 1.0, err = 0.0, k_prev = 0.0, f_prev = 0.0;
    mk_bracket br = {0.0, 0.0, 0.0, 0.0};
    int it;
    for (it = 0; it < 40; it++) {
        if (mk_hill_check(&mk_result) != 0) {
            return -1;
        }
        err = mk_result.force / mk_o.target - 1.0;
        if (!mk_o.calibrate || fabs(err) < 1e-4) {
            break;
        }
        if (!(mk_result.force > 0.0)) {
            fprintf(stderr, "dmm-mkmuscle: the muscle delivers no force at the check's "
                            "length; nothing written\n");
            return -1;
        }
        mk_bracket_add(&br, k, mk_result.force);
        {
            double next = mk_bracketed(&br, mk_next_scale(k, mk_result.force, k_prev, f_prev), it);
            k_prev = k;
            f_prev = mk_result.force;
            k = next;
        }
        if (mk_rescale(k, 1.0) != 0) {
            return -1;
        }
    }
    if (mk_o.calibrate && fabs(err) >= 1e-4) {
        fprintf(stderr, "dmm-mkmuscle: the fibre area did not converge (force %.6g N, "
                        "target %.6g N, after 40 tries); nothing written\n",
                mk_result.force, mk_o.target);
        return -1;
    }
    mk_o.fibre_scale = k;
    mk_build(); /* the same geometry, the fibres of area k F0 / sigma_max */
    if (mk_write_bars(dir, 1) != 0 || mk_verify(dir) != 0 || mk_hill_check(&mk_result) != 0) {
        return -1;
    }
    if (mk_o.calibrate && fabs(mk_result.force / mk_o.target - 1.0) > 0.02) {
        fprintf(stderr, "dmm-mkmuscle: the written model delivers %.6g N, not %.6g N within "
                        "2 %%; nothing written\n", mk_result.force, mk_o.target);
        return -1;
    }
    return 0;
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
    rc = rc != 0 ? rc : mk_write_motion(tmp);
    rc = rc != 0 ? rc : mk_verify(tmp);
    rc = rc != 0 || !mk_o.hill ? rc : mk_calibrate(tmp);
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

/* The Hill form's banner: every value in one order, to 12 digits. */
static void mk_hill_banner(void)
{
    char *a = mk_o.args;
    size_t cap = sizeof mk_o.args, n;
    int k;
    snprintf(a, cap,
             " --max-isometric-force %.12g --optimal-fibre-length %.12g"
             " --tendon-slack-length %.12g --pennation %.12g --tendon-strain-at-f0 %.12g"
             " --vmax %.12g --tau-act %.12g --tau-deact %.12g --panels %d",
             mk_o.f0, mk_o.l_opt, mk_o.l_slack, mk_o.pennation, mk_o.strain_f0, mk_o.vmax,
             mk_o.tau_act, mk_o.tau_deact, mk_o.panels_given ? mk_o.panels : 8);
    if (mk_given(mk_o.sheath_len)) {
        n = strlen(a);
        snprintf(a + n, cap - n, " --sheath-length %.12g", mk_o.sheath_len);
    }
    if (mk_given(mk_o.sheath_thick)) {
        n = strlen(a);
        snprintf(a + n, cap - n, " --sheath-thickness %.12g", mk_o.sheath_thick);
    }
    if (!mk_o.calibrate) {
        n = strlen(a);
        snprintf(a + n, cap - n, " --calibrate off");
    }
    for (k = 0; k < DMM_KEY_COUNT; k++) {
        if (mk_o.set_val[k] != NULL) {
            n = strlen(a);
            snprintf(a + n, cap - n, " --set %s=%s", dmm_key_name[k], mk_o.set_val[k]);
        }
    }
}

/* What the Hill form chose and what its check gave. */
static void mk_hill_report(void)
{
    const mk_opts *o = &mk_o;
    const dmm_hill_state *r = &mk_result;
    double a = o->pennation * MK_PI / 180.0, at = o->tendon_thick * o->tendon_width;
    double area = o->fibre_scale * o->f0 / o->sigma;
    printf("%s: a muscle from Hill parameters, F0 %.6g N, optimal fibre length %.6g mm, "
           "tendon slack length %.6g mm, pennation %.6g deg; %d panels, %d nodes, %d bars\n",
           o->out, o->f0, o->l_opt, o->l_slack, o->pennation, mk_m.n_panels, mk_m.n_nodes,
           mk_m.n_bars);
    printf("  sheaths (aponeuroses): %.6g mm long, %.6g mm wide, %.6g mm thick, E %.6g N/mm2, "
           "toe law, toe strain %.4g\n",
           o->sheath_len, o->depth, o->sheath_thick, o->e_sheath, o->toe_strain);
    printf("  tendon: %.6g mm free (the slack length less the aponeuroses' %.6g mm of the path), "
           "%.6g mm2, E %.6g N/mm2, toe law, toe strain %.4g, strain %.4g at F0\n",
           o->tendon_len, o->excess, at, o->e_tendon, o->toe_strain, o->strain_f0);
    printf("  fibres: %.6g mm at %.6g deg, cross-section %.6g mm2 = k F0/sigma_max, k = %.5f "
           "(sigma_max %.6g N/mm2%s), tension-only passive, vmax %.6g l_opt/s, "
           "tau_act %.6g s, tau_deact %.6g s\n",
           o->l_opt, o->pennation, area, o->fibre_scale, o->sigma,
           o->calibrate ? "" : ", not calibrated", o->vmax, o->tau_act, o->tau_deact);
    printf("  check: full activation, insertion driven %.6g mm, to muscle-tendon length %.6g mm "
           "= %.6g (1 + %.5f) + %.6g cos %.6g: force %.6g N = %.4f F0 cos(pennation) "
           "(%.6g N); fibres at %.4f l_opt (%.4f..%.4f), pennation %.4g deg, tendon strain "
           "%.5f, largest sheath strain %.5f\n",
           o->drive, o->l_slack + o->drive + o->l_opt * cos(a), o->l_slack,
           o->drive / o->l_slack, o->l_opt, o->pennation, r->force, r->force / o->target,
           o->target, r->lambda, r->lambda_min, r->lambda_max, r->alpha, r->tendon_strain,
           r->sheath_strain);
}

static int mk_main(int argc, char **argv)
{
    int rc = mk_parse(argc, argv);
    if (rc != 0) {
        return rc > 0 ? DMM_EXIT_OK : DMM_EXIT_INPUT;
    }
    if (mk_check_forms() != 0) {
        return DMM_EXIT_INPUT;
    }
    if (mk_o.hill) {
        if (mk_check_hill() != 0) {
            return DMM_EXIT_INPUT;
        }
        mk_hill_banner();
        if (mk_hill_design() != 0) {
            return DMM_EXIT_INPUT;
        }
    } else if ((mk_check_shape() | mk_check_ends()) != 0) {
        return DMM_EXIT_INPUT;
    }
    mk_build();
    if (mk_write() != 0) {
        return DMM_EXIT_INPUT;
    }
    if (mk_o.hill) {
        mk_hill_report();
        return DMM_EXIT_OK;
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
