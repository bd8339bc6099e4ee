/*
 * dmm-osim.c - imports a muscle of an OpenSim model (.osim) into a DMM model
 * directory, through the Hill-parameter options of dmm-mkmuscle.
 *
 *   dmm-osim MODEL.osim --muscle NAME -o MODEL_DIR [--panels N] [--dry-run]
 *            [--pennation DEG] [--ignore-wrapping]
 *
 * Reads, with libexpat, the one Millard2012EquilibriumMuscle,
 * Thelen2003Muscle or DeGrooteFregly2016Muscle element whose name attribute
 * is NAME (outside <defaults>), and from it:
 *
 *   max_isometric_force (N)            -> --max-isometric-force (N)
 *   optimal_fiber_length (m)           -> --optimal-fibre-length (mm)
 *   tendon_slack_length (m)            -> --tendon-slack-length (mm)
 *   pennation_angle_at_optimal (rad)   -> --pennation (degrees)
 *   max_contraction_velocity (l_opt/s) -> --vmax (l_opt/s)
 *   activation_time_constant (s)       -> --tau-act
 *   deactivation_time_constant (s)     -> --tau-deact
 *   tendon strain at F0                -> --tendon-strain-at-f0
 *     Thelen2003Muscle:         FmaxTendonStrain
 *     DeGrooteFregly2016Muscle: tendon_strain_at_one_norm_force
 *     Millard2012Equilibrium:   TendonForceLengthCurve/strain_at_one_norm_force
 *
 * then runs dmm-mkmuscle (from this program's own directory) with those
 * numbers, and with --set max_isometric_force=F0 (the force_norm column)
 * and --set activation_dynamics=first_order (off when the muscle says
 * ignore_activation_dynamics): the model is, by construction, the one that
 * dmm-mkmuscle builds from the same numbers typed by hand.  --dry-run
 * prints that command instead of running it.
 *
 * A property that is absent takes the value OpenSim would give it: the
 * document's <defaults> object of the muscle's type, else the class's
 * default (Muscle: pennation 0, max_contraction_velocity 10; Thelen: tau
 * 0.015 / 0.050 s, FmaxTendonStrain 0.04; Millard: 0.010 / 0.040 s, strain
 * 0.049; DeGroote: 0.015 / 0.060 s, strain 0.049).  Millard's and
 * Thelen's time constants are read from the muscle, or, as OpenSim 3.0
 * files hold them, from its MuscleFirstOrderActivationDynamicModel.  The
 * three that size the muscle - max_isometric_force, optimal_fiber_length,
 * tendon_slack_length - are required: OpenSim's defaults for them (1000 N,
 * 0.1 m, 0.2 m) are the base class's placeholders, not a muscle.
 *
 * Refused, with FILE:LINE: malformed XML; a root other than
 * OpenSimDocument; length or force units other than meters and newtons;
 * no muscle NAME (the message lists the muscles there); two forces NAME; a
 * force NAME of another type; path wrapping (a PathWrap in the muscle's
 * path: DMM's muscle is straight), unless --ignore-wrapping (a note then);
 * a required property missing; a value that is not a number or out of
 * range (a pennation of 0, unless --pennation DEG builds it at DEG).  Exit status 0, or 2 (or
 * dmm-mkmuscle's own status).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <expat.h>

#include "dmm_cli.h"
#include "dmm_in.h"
#include "dmm_out.h"

#define OS_PI 3.14159265358979323846
#define OS_MAX_DEPTH 256
#define OS_TAG 80
#define OS_TEXT 256
#define OS_NAMES 12

/* The three types, and what each reads. */
enum { OS_MILLARD, OS_THELEN, OS_DEGROOTE, OS_TYPES };
static const char *const os_type_name[OS_TYPES] = {
    "Millard2012EquilibriumMuscle", "Thelen2003Muscle", "DeGrooteFregly2016Muscle"};

/* The values read.  TAU_*_MODEL are the activation model's (OpenSim 3.0). */
enum {
    P_F0, P_LOPT, P_LTS, P_PEN, P_VMAX, P_TAU_A, P_TAU_D, P_STRAIN, P_TAU_A_MODEL,
    P_TAU_D_MODEL, P_IGN_TENDON, P_IGN_ACT, P_COUNT
};
static const char *const os_prop_name[P_COUNT] = {
    "max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
    "pennation_angle_at_optimal", "max_contraction_velocity", "activation_time_constant",
    "deactivation_time_constant", "tendon strain", "activation_time_constant",
    "deactivation_time_constant", "ignore_tendon_compliance", "ignore_activation_dynamics"};

/* OpenSim's class defaults (Muscle.cpp and each muscle's constructProperties). */
static const double os_default_tau_a[OS_TYPES] = {0.010, 0.015, 0.015};
static const double os_default_tau_d[OS_TYPES] = {0.040, 0.050, 0.060};
static const double os_default_strain[OS_TYPES] = {0.049, 0.04, 0.049};
static const char *const os_strain_name[OS_TYPES] = {
    "TendonForceLengthCurve strain_at_one_norm_force", "FmaxTendonStrain",
    "tendon_strain_at_one_norm_force"};

typedef struct {
    char text[OS_TEXT];
    unsigned long line;
    int given;
} os_value;

/* A muscle element (or a <defaults> object of a type) and its properties. */
typedef struct {
    int type;            /* OS_*, -1: none */
    unsigned long line;  /* of its start tag */
    int depth;           /* its depth in the document */
    os_value v[P_COUNT];
} os_obj;

typedef struct {
    const char *path;     /* the .osim file */
    const char *want;     /* --muscle */
    XML_Parser parser;
    char stack[OS_MAX_DEPTH][OS_TAG];
    int depth;            /* elements open */
    int in_defaults;      /* depth of an open <defaults>, or 0 */
    int skip;             /* depth of another force, not searched inside, or 0 */
    os_obj muscle;        /* the muscle NAME */
    os_obj defaults[OS_TYPES];
    os_obj *cur;          /* the object being read, or NULL */
    os_value *val;        /* the property whose text is being read, or NULL */
    size_t val_len;
    /* forces named NAME: how many, the first two lines, the first other type */
    int n_named;
    unsigned long named_line[2];
    char other_type[OS_TAG];
    unsigned long other_line;
    /* the muscles seen, for "no muscle NAME" */
    char names[OS_NAMES][OS_TAG];
    int n_names;
    unsigned long forceset_line;
    os_value length_units, force_units;
    /* --ignore-wrapping: the muscle's PathWraps, counted, not refused */
    int ignore_wrapping, n_wraps;
    unsigned long wrap_line;
    char wrap_name[OS_TAG];
    /* the first error, with its line */
    char err[512];
    unsigned long err_line;
} os_doc;

static os_doc os_d;

static unsigned long os_line(const os_doc *d)
{
    return (unsigned long)XML_GetCurrentLineNumber(d->parser);
}

/* Records the first error and stops the parser. */
static void os_fail(os_doc *d, unsigned long line, const char *fmt, const char *a,
                    const char *b)
{
    if (d->err[0] == '\0') {
        snprintf(d->err, sizeof d->err, fmt, a, b);
        d->err_line = line;
    }
    (void)XML_StopParser(d->parser, XML_FALSE);
}

static int os_type_of(const char *tag)
{
    int k;
    for (k = 0; k < OS_TYPES; k++) {
        if (strcmp(tag, os_type_name[k]) == 0) {
            return k;
        }
    }
    return -1;
}

static const char *os_attr(const XML_Char **atts, const char *key)
{
    int k;
    for (k = 0; atts[k] != NULL && atts[k + 1] != NULL; k += 2) {
        if (strcmp(atts[k], key) == 0) {
            return atts[k + 1];
        }
    }
    return NULL;
}

/* Tag of the element at depth level (1 = the root), "" outside. */
static const char *os_tag(const os_doc *d, int level)
{
    return level >= 1 && level <= d->depth ? d->stack[level - 1] : "";
}

/* Is the element being opened (at depth d->depth + 1) a member of a
 * ForceSet's objects? */
static int os_in_forceset(const os_doc *d)
{
    return strcmp(os_tag(d, d->depth), "objects") == 0 &&
           strcmp(os_tag(d, d->depth - 1), "ForceSet") == 0;
}

static int os_looks_like_muscle(const char *tag)
{
    return strstr(tag, "Muscle") != NULL;
}

/* Which property of object o an element at depth `level` with this tag is,
 * or -1.  The muscle's direct children; the tendon curve's strain
 * (Millard); the activation model's time constants (3.0 files). */
static int os_prop_of(const os_doc *d, const os_obj *o, int level, const char *tag)
{
    static const int direct[] = {P_F0,    P_LOPT,  P_LTS,       P_PEN,      P_VMAX,
                                 P_TAU_A, P_TAU_D, P_IGN_TENDON, P_IGN_ACT};
    if (level == o->depth + 1) {
        size_t k;
        for (k = 0; k < sizeof direct / sizeof direct[0]; k++) {
            if (strcmp(tag, os_prop_name[direct[k]]) == 0) {
                return direct[k];
            }
        }
        if ((o->type == OS_THELEN && strcmp(tag, "FmaxTendonStrain") == 0) ||
            (o->type == OS_DEGROOTE && strcmp(tag, "tendon_strain_at_one_norm_force") == 0)) {
            return P_STRAIN;
        }
        return -1;
    }
    if (level == o->depth + 2) {
        const char *parent = os_tag(d, level - 1);
        if (o->type == OS_MILLARD && strcmp(parent, "TendonForceLengthCurve") == 0 &&
            strcmp(tag, "strain_at_one_norm_force") == 0) {
            return P_STRAIN;
        }
        if (o->type != OS_DEGROOTE &&
            strcmp(parent, "MuscleFirstOrderActivationDynamicModel") == 0) {
            if (strcmp(tag, "activation_time_constant") == 0) {
                return P_TAU_A_MODEL;
            }
            if (strcmp(tag, "deactivation_time_constant") == 0) {
                return P_TAU_D_MODEL;
            }
        }
    }
    return -1;
}

/* A start tag inside the object being read. */
static void os_start_inside(os_doc *d, const char *tag, const XML_Char **atts, int level)
{
    os_obj *o = d->cur;
    int p;
    if (o == &d->muscle && strcmp(tag, "PathWrap") == 0) {
        const char *wrap = os_attr(atts, "name");
        char what[2 * OS_TAG];
        snprintf(what, sizeof what, "%s%s%s", wrap != NULL ? "PathWrap '" : "a PathWrap",
                 wrap != NULL ? wrap : "", wrap != NULL ? "'" : "");
        if (d->ignore_wrapping) {
            if (d->n_wraps++ == 0) {
                d->wrap_line = os_line(d);
                snprintf(d->wrap_name, sizeof d->wrap_name, "%s", what);
            }
            return;
        }
        os_fail(d, os_line(d),
                "muscle '%s' wraps over an obstacle (%s): DMM's muscle is straight from "
                "origin to insertion; path wrapping is not supported (--ignore-wrapping "
                "imports its Hill parameters all the same)",
                d->want, what);
        return;
    }
    p = os_prop_of(d, o, level, tag);
    if (p < 0) {
        return;
    }
    if (o->v[p].given) {
        char first[32];
        snprintf(first, sizeof first, "%lu", o->v[p].line);
        os_fail(d, os_line(d), "%s is given twice (first on line %s)", tag, first);
        return;
    }
    o->v[p].given = 1;
    o->v[p].line = os_line(d);
    o->v[p].text[0] = '\0';
    d->val = &o->v[p];
    d->val_len = 0;
}

/* A force named NAME (level: its depth). */
static void os_start_named(os_doc *d, const char *tag, int type, int level)
{
    unsigned long line = os_line(d);
    if (d->n_named < 2) {
        d->named_line[d->n_named] = line;
    }
    d->n_named++;
    if (d->n_named == 2) {
        char first[32];
        snprintf(first, sizeof first, "%lu", d->named_line[0]);
        os_fail(d, line, "two forces are named '%s' (the first on line %s)", d->want, first);
        return;
    }
    if (type < 0) {
        snprintf(d->other_type, sizeof d->other_type, "%s", tag);
        d->other_line = line;
        return;
    }
    d->muscle.type = type;
    d->muscle.line = line;
    d->muscle.depth = level;
    d->cur = &d->muscle;
}

static void XMLCALL os_start(void *ud, const XML_Char *tag, const XML_Char **atts)
{
    os_doc *d = (os_doc *)ud;
    int level = d->depth + 1, type = os_type_of(tag);
    const char *name = os_attr(atts, "name");
    d->val = NULL; /* a property has no elements inside: it is not one */
    if (level == 1 && strcmp(tag, "OpenSimDocument") != 0) {
        os_fail(d, os_line(d),
                "not an OpenSim model: the root element is <%s>, not <OpenSimDocument>%s",
                tag, "");
        return;
    }
    if (level > OS_MAX_DEPTH) {
        os_fail(d, os_line(d), "elements nested deeper than %s levels%s", "256", "");
        return;
    }
    if (d->cur != NULL) {
        os_start_inside(d, tag, atts, level);
    } else if (d->skip > 0) {
        /* inside another force: its parts are not forces */
    } else if (d->in_defaults > 0 && level == d->in_defaults + 1 && type >= 0 &&
               d->defaults[type].type < 0) {
        d->defaults[type].type = type; /* <defaults>' object of this type */
        d->defaults[type].line = os_line(d);
        d->defaults[type].depth = level;
        d->cur = &d->defaults[type];
    } else if (d->in_defaults == 0 && name != NULL &&
               (type >= 0 || os_in_forceset(d) || os_looks_like_muscle(tag))) {
        if (d->n_names < OS_NAMES) {
            snprintf(d->names[d->n_names], OS_TAG, "%s", name);
        }
        d->n_names++;
        if (strcmp(name, d->want) == 0) {
            os_start_named(d, tag, type, level);
        }
        if (d->cur == NULL) {
            d->skip = level;
        }
    } else if (strcmp(tag, "defaults") == 0 && d->in_defaults == 0) {
        d->in_defaults = level;
    } else if (strcmp(tag, "ForceSet") == 0 && d->forceset_line == 0) {
        d->forceset_line = os_line(d);
    } else if (strcmp(os_tag(d, level - 1), "Model") == 0 && level == 3 &&
               (strcmp(tag, "length_units") == 0 || strcmp(tag, "force_units") == 0)) {
        d->val = tag[0] == 'l' ? &d->length_units : &d->force_units;
        d->val->given = 1;
        d->val->line = os_line(d);
        d->val_len = 0;
    }
    d->depth = level;
    snprintf(d->stack[level - 1], OS_TAG, "%s", tag);
}

static void XMLCALL os_end(void *ud, const XML_Char *tag)
{
    os_doc *d = (os_doc *)ud;
    (void)tag;
    d->val = NULL;
    if (d->cur != NULL && d->depth == d->cur->depth) {
        d->cur = NULL;
    }
    if (d->in_defaults == d->depth) {
        d->in_defaults = 0;
    }
    if (d->skip == d->depth) {
        d->skip = 0;
    }
    d->depth--;
}

static void XMLCALL os_text(void *ud, const XML_Char *s, int len)
{
    os_doc *d = (os_doc *)ud;
    size_t n = len > 0 ? (size_t)len : 0u;
    if (d->val == NULL) {
        return;
    }
    if (d->val_len + n >= sizeof d->val->text) {
        os_fail(d, d->val->line, "the value of <%s> is longer than %s characters",
                os_tag(d, d->depth), "255");
        return;
    }
    memcpy(d->val->text + d->val_len, s, n);
    d->val_len += n;
    d->val->text[d->val_len] = '\0';
}

/* Reads and parses the file; 0, or -1 after the message. */
static int os_parse(os_doc *d)
{
    static char buf[65536];
    char why[256];
    FILE *f = dmm_in_open(d->path, why, sizeof why);
    int done = 0, k;
    if (f == NULL) {
        fprintf(stderr, "dmm-osim: %s: %s\n", d->path, why);
        return -1;
    }
    d->parser = XML_ParserCreate(NULL);
    if (d->parser == NULL) {
        fprintf(stderr, "dmm-osim: out of memory\n");
        fclose(f);
        return -1;
    }
    d->muscle.type = -1;
    for (k = 0; k < OS_TYPES; k++) {
        d->defaults[k].type = -1;
    }
    XML_SetUserData(d->parser, d);
    XML_SetElementHandler(d->parser, os_start, os_end);
    XML_SetCharacterDataHandler(d->parser, os_text);
    while (!done) {
        size_t got = fread(buf, 1, sizeof buf, f);
        done = got < sizeof buf;
        if (ferror(f)) {
            fprintf(stderr, "dmm-osim: %s: cannot read: %s\n", d->path, strerror(errno));
            XML_ParserFree(d->parser);
            fclose(f);
            return -1;
        }
        if (XML_Parse(d->parser, buf, (int)got, done) == XML_STATUS_ERROR) {
            if (d->err[0] == '\0') {
                snprintf(d->err, sizeof d->err, "malformed XML: %s",
                         XML_ErrorString(XML_GetErrorCode(d->parser)));
                d->err_line = os_line(d);
            }
            break;
        }
    }
    XML_ParserFree(d->parser);
    fclose(f);
    if (d->err[0] != '\0') {
        fprintf(stderr, "dmm-osim: %s:%lu: %s\n", d->path, d->err_line, d->err);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------- values */

/* A value as OpenSim would have it: the muscle's, its activation model's,
 * the <defaults> object's, or none (*from says which). */
static const os_value *os_find(const os_doc *d, int p, const char **from)
{
    const os_obj *def = &d->defaults[d->muscle.type];
    int model = p == P_TAU_A ? P_TAU_A_MODEL : p == P_TAU_D ? P_TAU_D_MODEL : -1;
    *from = "";
    if (d->muscle.v[p].given) {
        return &d->muscle.v[p];
    }
    if (model >= 0 && d->muscle.v[model].given) {
        *from = ", in MuscleFirstOrderActivationDynamicModel";
        return &d->muscle.v[model];
    }
    if (def->type >= 0 && def->v[p].given) {
        *from = ", the document's <defaults>";
        return &def->v[p];
    }
    if (def->type >= 0 && model >= 0 && def->v[model].given) {
        *from = ", the document's <defaults>, in MuscleFirstOrderActivationDynamicModel";
        return &def->v[model];
    }
    return NULL;
}

static char *os_trim(char *s)
{
    char *end;
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') {
        s++;
    }
    end = s + strlen(s);
    while (end > s && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\n' || end[-1] == '\r')) {
        *--end = '\0';
    }
    return s;
}

typedef struct {
    double v[P_COUNT];
    char where[P_COUNT][96]; /* "line 12", "OpenSim's default", ... */
} os_params;

static int os_error(const os_doc *d, unsigned long line, const char *what)
{
    if (line > 0) {
        fprintf(stderr, "dmm-osim: %s:%lu: %s\n", d->path, line, what);
    } else {
        fprintf(stderr, "dmm-osim: %s: %s\n", d->path, what);
    }
    return -1;
}

/* Property p: parsed and range-checked; absent, the default (dflt NAN:
 * required).  lo < v < hi (lo_ok: lo itself allowed). */
static int os_number(const os_doc *d, os_params *r, int p, const char *label, double dflt,
                     double lo, int lo_ok, double hi, const char *rule)
{
    const char *from;
    const os_value *val = os_find(d, p, &from);
    char msg[400];
    if (val == NULL) {
        if (isnan(dflt)) {
            snprintf(msg, sizeof msg,
                     "%s '%s' has no %s: it is required (OpenSim's default is the base "
                     "class's placeholder, not a muscle's)",
                     os_type_name[d->muscle.type], d->want, label);
            return os_error(d, d->muscle.line, msg);
        }
        r->v[p] = dflt;
        snprintf(r->where[p], sizeof r->where[p], "absent: OpenSim's default");
    } else {
        char text[OS_TEXT], *t, *end = NULL;
        double v;
        snprintf(text, sizeof text, "%s", val->text);
        t = os_trim(text);
        errno = 0;
        v = strtod(t, &end);
        if (t[0] != '\0' && end != t && *end == '\0' && errno == ERANGE && fabs(v) < 1.0) {
            /* 1e-320: finite, but it underflows (it was called not finite) */
            snprintf(msg, sizeof msg, "%s '%s' is too small to be told from 0", label, t);
            return os_error(d, val->line, msg);
        }
        if (t[0] == '\0' || end == t || *end != '\0' || errno == ERANGE || !isfinite(v)) {
            snprintf(msg, sizeof msg, "%s '%s' is not a finite number", label, t);
            return os_error(d, val->line, msg);
        }
        if (!(v > lo || (lo_ok && v == lo)) || !(v < hi)) {
            snprintf(msg, sizeof msg, "%s = %s: %s", label, t, rule);
            return os_error(d, val->line, msg);
        }
        r->v[p] = v;
        snprintf(r->where[p], sizeof r->where[p], "line %lu%s", val->line, from);
        return 0;
    }
    if (!(dflt > lo || (lo_ok && dflt == lo)) || !(dflt < hi)) {
        snprintf(msg, sizeof msg, "%s '%s' has no %s, and OpenSim's default %g: %s",
                 os_type_name[d->muscle.type], d->want, label, dflt, rule);
        return os_error(d, d->muscle.line, msg);
    }
    return 0;
}

/* A boolean as OpenSim reads one (SimTK::String::tryConvertToBool):
 * true or false in any case, or the whole number 0 or 1; 1, 0, or -1. */
static int os_bool_word(const char *t)
{
    static const char *const word[2] = {"false", "true"};
    int w;
    for (w = 0; w < 2; w++) {
        const char *a = t, *b = word[w];
        while (*a != '\0' && *b != '\0' && (*a | 0x20) == *b) {
            a++;
            b++;
        }
        if (*a == '\0' && *b == '\0') {
            return w;
        }
    }
    {
        char *end = NULL;
        long v;
        errno = 0;
        v = strtol(t, &end, 10);
        if (end != t && *end == '\0' && errno == 0 && (v == 0 || v == 1) &&
            t[0] != ' ' && t[0] != '\t') {
            return (int)v;
        }
    }
    return -1;
}

static int os_bool(const os_doc *d, os_params *r, int p)
{
    const char *from;
    const os_value *val = os_find(d, p, &from);
    char text[OS_TEXT], *t;
    r->v[p] = 0.0;
    if (val == NULL) {
        snprintf(r->where[p], sizeof r->where[p], "absent: OpenSim's default");
        return 0;
    }
    snprintf(text, sizeof text, "%s", val->text);
    t = os_trim(text);
    if (os_bool_word(t) >= 0) {
        r->v[p] = (double)os_bool_word(t);
        snprintf(r->where[p], sizeof r->where[p], "line %lu%s", val->line, from);
        return 0;
    }
    {
        char msg[300];
        snprintf(msg, sizeof msg, "%s '%s': use true or false (in any case), or 1 or 0", os_prop_name[p], t);
        return os_error(d, val->line, msg);
    }
}

/* The model's units: OpenSim's defaults, meters and N, only. */
static int os_units(const os_doc *d)
{
    char text[OS_TEXT], *t, msg[300];
    if (d->length_units.given) {
        snprintf(text, sizeof text, "%s", d->length_units.text);
        t = os_trim(text);
        if (strcmp(t, "meters") != 0 && strcmp(t, "meter") != 0 && strcmp(t, "m") != 0) {
            snprintf(msg, sizeof msg,
                     "length_units '%s': dmm-osim reads models in meters (OpenSim's default)",
                     t);
            return os_error(d, d->length_units.line, msg);
        }
    }
    if (d->force_units.given) {
        snprintf(text, sizeof text, "%s", d->force_units.text);
        t = os_trim(text);
        if (strcmp(t, "N") != 0 && strcmp(t, "newtons") != 0 && strcmp(t, "Newtons") != 0) {
            snprintf(msg, sizeof msg,
                     "force_units '%s': dmm-osim reads models in newtons, N (OpenSim's "
                     "default)",
                     t);
            return os_error(d, d->force_units.line, msg);
        }
    }
    return 0;
}

/* The muscle NAME: found, of a supported type. */
static int os_found(const os_doc *d)
{
    char msg[OS_NAMES * OS_TAG + 300];
    size_t n;
    int k;
    if (d->muscle.type >= 0) {
        return 0;
    }
    if (d->other_type[0] != '\0') {
        snprintf(msg, sizeof msg,
                 "'%s' is a %s: dmm-osim imports Millard2012EquilibriumMuscle, "
                 "Thelen2003Muscle and DeGrooteFregly2016Muscle",
                 d->want, d->other_type);
        return os_error(d, d->other_line, msg);
    }
    n = (size_t)snprintf(msg, sizeof msg, "no muscle named '%s'", d->want);
    for (k = 0; k < d->n_names && k < OS_NAMES && n < sizeof msg; k++) {
        n += (size_t)snprintf(msg + n, sizeof msg - n, "%s%s", k == 0 ? "; its forces: " : ", ",
                              d->names[k]);
    }
    if (d->n_names > OS_NAMES && n < sizeof msg) {
        snprintf(msg + n, sizeof msg - n, " and %d more", d->n_names - OS_NAMES);
    } else if (d->n_names == 0 && n < sizeof msg) {
        snprintf(msg + n, sizeof msg - n, "; it has no forces");
    }
    return os_error(d, d->forceset_line, msg);
}

/* The pennation: the file's, or --pennation's (pen_deg, degrees; NAN:
 * none) in place of it, the file's still read and range-checked, 0
 * allowed: the option is for OpenSim's parallel-fibred muscles. */
static int os_pennation(const os_doc *d, os_params *r, double pen_deg)
{
    char file[96];
    if (isnan(pen_deg)) {
        return os_number(d, r, P_PEN, "pennation_angle_at_optimal", 0.0, 0.0, 0, OS_PI / 2.0,
                         "must be > 0 and < pi/2 rad: DMM's muscle is pennate panels between "
                         "two sheaths, and fibres parallel to them (0) enclose no volume "
                         "(--pennation DEG builds it at DEG degrees instead)");
    }
    if (os_number(d, r, P_PEN, "pennation_angle_at_optimal", 0.0, 0.0, 1, OS_PI / 2.0,
                  "must be >= 0 and < pi/2 rad") != 0) {
        return -1;
    }
    snprintf(file, sizeof file, "%s", r->where[P_PEN]);
    snprintf(r->where[P_PEN], sizeof r->where[P_PEN], "--pennation %.15g; the file's %.8g, %s",
             pen_deg, r->v[P_PEN], file);
    r->v[P_PEN] = pen_deg * (OS_PI / 180.0);
    return 0;
}

static int os_values(const os_doc *d, os_params *r, double pen_deg)
{
    int t = d->muscle.type;
    if (os_number(d, r, P_F0, "max_isometric_force", NAN, 0.0, 0, HUGE_VAL, "must be > 0 (N)") ||
        os_number(d, r, P_LOPT, "optimal_fiber_length", NAN, 0.0, 0, HUGE_VAL,
                  "must be > 0 (m)") ||
        os_number(d, r, P_LTS, "tendon_slack_length", NAN, 0.0, 0, HUGE_VAL,
                  "must be > 0 (m): DMM's tendon is slack at this length") ||
        os_pennation(d, r, pen_deg) ||
        os_number(d, r, P_VMAX, "max_contraction_velocity", 10.0, 0.0, 0, HUGE_VAL,
                  "must be > 0 (optimal fibre lengths per second)") ||
        os_number(d, r, P_TAU_A, "activation_time_constant", os_default_tau_a[t], 0.0, 0,
                  HUGE_VAL, "must be > 0 (s)") ||
        os_number(d, r, P_TAU_D, "deactivation_time_constant", os_default_tau_d[t], 0.0, 0,
                  HUGE_VAL, "must be > 0 (s)") ||
        os_number(d, r, P_STRAIN, os_strain_name[t], os_default_strain[t], 0.0, 0, 1.0,
                  "must be > 0 and < 1") ||
        os_bool(d, r, P_IGN_TENDON) || os_bool(d, r, P_IGN_ACT)) {
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------ options */

typedef struct {
    const char *osim, *muscle, *out, *panels, *pennation;
    int dry_run, ignore_wrapping;
    double pen_deg; /* --pennation, degrees; NAN: the file's */
} os_opts;

static void os_usage(FILE *f)
{
    fputs("usage: dmm-osim MODEL.osim --muscle NAME -o MODEL_DIR [--panels N] [--dry-run]\n"
          "                [--pennation DEG] [--ignore-wrapping]\n"
          "  imports a Millard2012EquilibriumMuscle, Thelen2003Muscle or\n"
          "  DeGrooteFregly2016Muscle of an OpenSim model: runs dmm-mkmuscle with its\n"
          "  Hill parameters (F0, optimal fibre length, tendon slack length, pennation,\n"
          "  maximum contraction velocity, time constants, tendon strain at F0)\n"
          "  --panels N   panels along the sheaths (dmm-mkmuscle's default otherwise)\n"
          "  --dry-run    print the dmm-mkmuscle command instead of running it\n"
          "  --pennation DEG   build the muscle at DEG degrees (0 < DEG < 90) instead of\n"
          "               its pennation_angle_at_optimal: for a parallel-fibred muscle\n"
          "               (0), which DMM's pennate panels cannot hold\n"
          "  --ignore-wrapping import a muscle whose path wraps over obstacles: the\n"
          "               wrapping is OpenSim's geometry of the muscle-tendon length,\n"
          "               which DMM takes as its input (a driven insertion)\n",
          f);
}

/* 0, 1 after --help, -1 after an error. */
static int os_options(int argc, char **argv, os_opts *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->pen_deg = NAN;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            os_usage(stdout);
            return 1;
        } else if (strcmp(a, "--dry-run") == 0) {
            o->dry_run = 1;
        } else if (strcmp(a, "--ignore-wrapping") == 0) {
            o->ignore_wrapping = 1;
        } else if ((strcmp(a, "--muscle") == 0 || strcmp(a, "-o") == 0 ||
                    strcmp(a, "--panels") == 0 || strcmp(a, "--pennation") == 0) &&
                   i + 1 < argc) {
            const char **dst = a[1] == 'o'   ? &o->out
                               : a[2] == 'm' ? &o->muscle
                               : a[3] == 'a' ? &o->panels
                                             : &o->pennation;
            *dst = argv[++i];
        } else if (a[0] != '-' && o->osim == NULL) {
            o->osim = a;
        } else {
            fprintf(stderr, "dmm-osim: '%s': %s (see dmm-osim --help)\n", a,
                    a[0] == '-' ? "an unknown option, or one without its value"
                                : "one MODEL.osim only");
            return -1;
        }
    }
    if (o->osim == NULL || o->muscle == NULL || o->out == NULL) {
        fprintf(stderr, "dmm-osim: give MODEL.osim, --muscle NAME and -o MODEL_DIR "
                        "(see dmm-osim --help)\n");
        return -1;
    }
    if (o->muscle[0] == '\0') {
        fprintf(stderr, "dmm-osim: --muscle '': an empty name\n");
        return -1;
    }
    if (o->panels != NULL) {
        char *end = NULL;
        long n;
        errno = 0;
        n = strtol(o->panels, &end, 10);
        if (end == o->panels || *end != '\0' || errno != 0 || n < 1 || n > 1000) {
            fprintf(stderr, "dmm-osim: --panels '%s': a whole number from 1\n", o->panels);
            return -1;
        }
    }
    if (o->pennation != NULL) {
        char *end = NULL;
        errno = 0;
        o->pen_deg = strtod(o->pennation, &end);
        if (end == o->pennation || *end != '\0' || errno != 0 || !(o->pen_deg > 0.0) ||
            !(o->pen_deg < 90.0)) {
            fprintf(stderr, "dmm-osim: --pennation '%s': degrees, more than 0 and less than 90\n",
                    o->pennation);
            return -1;
        }
    }
    return 0;
}

/* ------------------------------------------------------------- builder */

#define OS_ARGS 40

typedef struct {
    char *argv[OS_ARGS + 1];
    char buf[OS_ARGS][DMM_OUT_PATH];
    int n;
} os_cmd;

static void os_arg(os_cmd *c, const char *s)
{
    if (c->n < OS_ARGS) {
        snprintf(c->buf[c->n], sizeof c->buf[c->n], "%s", s);
        c->argv[c->n] = c->buf[c->n];
        c->n++;
        c->argv[c->n] = NULL;
    }
}

/* An option with a number: 15 significant digits, so that a value given
 * in decimal converts to the decimal a user would type (0.06 m: 60). */
static void os_arg_num(os_cmd *c, const char *opt, double v)
{
    char num[64];
    snprintf(num, sizeof num, "%.15g", v + 0.0);
    os_arg(c, opt);
    os_arg(c, num);
}

/* dmm-mkmuscle beside this program (or on PATH when that cannot be told). */
static void os_builder_path(const char *argv0, char *buf, size_t cap)
{
    char self[DMM_OUT_PATH];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1u);
    const char *slash;
    if (n > 0 && (size_t)n < sizeof self - 1u) {
        self[n] = '\0';
        argv0 = self;
    }
    slash = strrchr(argv0, '/');
    if (slash == NULL) {
        snprintf(buf, cap, "dmm-mkmuscle");
    } else {
        snprintf(buf, cap, "%.*s/dmm-mkmuscle", (int)(slash - argv0), argv0);
    }
}

static void os_command(const os_opts *o, const os_params *r, const char *builder, os_cmd *c)
{
    char set[96];
    c->n = 0;
    os_arg(c, builder);
    os_arg_num(c, "--max-isometric-force", r->v[P_F0]);
    os_arg_num(c, "--optimal-fibre-length", r->v[P_LOPT] * 1000.0);
    os_arg_num(c, "--tendon-slack-length", r->v[P_LTS] * 1000.0);
    os_arg_num(c, "--pennation", r->v[P_PEN] * (180.0 / OS_PI));
    os_arg_num(c, "--tendon-strain-at-f0", r->v[P_STRAIN]);
    os_arg_num(c, "--vmax", r->v[P_VMAX]);
    os_arg_num(c, "--tau-act", r->v[P_TAU_A]);
    os_arg_num(c, "--tau-deact", r->v[P_TAU_D]);
    if (o->panels != NULL) {
        os_arg(c, "--panels");
        os_arg(c, o->panels);
    }
    snprintf(set, sizeof set, "max_isometric_force=%.15g", r->v[P_F0]);
    os_arg(c, "--set");
    os_arg(c, set);
    os_arg(c, "--set");
    os_arg(c, r->v[P_IGN_ACT] != 0.0 ? "activation_dynamics=off"
                                       : "activation_dynamics=first_order");
    os_arg(c, "-o");
    os_arg(c, o->out);
}

/* The command as a shell would take it back. */
static void os_print_command(FILE *f, const os_cmd *c)
{
    int k;
    for (k = 0; k < c->n; k++) {
        const char *s = c->argv[k];
        int plain = s[0] != '\0' && strspn(s, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                              "0123456789_-+=.,/:%@") == strlen(s);
        fputs(k > 0 ? " " : "", f);
        if (plain) {
            fputs(s, f);
        } else {
            fputc('\'', f);
            for (; *s != '\0'; s++) {
                if (*s == '\'') {
                    fputs("'\\''", f);
                } else {
                    fputc(*s, f);
                }
            }
            fputc('\'', f);
        }
    }
    fputc('\n', f);
}

static int os_run(const os_cmd *c)
{
    pid_t pid;
    int status = 0;
    fflush(stdout);
    fflush(stderr);
    pid = fork();
    if (pid < 0) {
        fprintf(stderr, "dmm-osim: cannot start dmm-mkmuscle: %s\n", strerror(errno));
        return DMM_EXIT_INPUT;
    }
    if (pid == 0) {
        if (strchr(c->argv[0], '/') != NULL) {
            execv(c->argv[0], c->argv);
        } else {
            execvp(c->argv[0], c->argv);
        }
        fprintf(stderr, "dmm-osim: cannot run %s: %s\n", c->argv[0], strerror(errno));
        _exit(DMM_EXIT_INPUT);
    }
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            fprintf(stderr, "dmm-osim: waiting for dmm-mkmuscle: %s\n", strerror(errno));
            return DMM_EXIT_INPUT;
        }
    }
    if (WIFEXITED(status)) {
        if (WEXITSTATUS(status) != 0) {
            fprintf(stderr, "dmm-osim: dmm-mkmuscle refused (status %d; its message above: "
                            "the imported numbers or the output directory): nothing "
                            "written\n",
                    WEXITSTATUS(status));
        }
        return WEXITSTATUS(status);
    }
    fprintf(stderr, "dmm-osim: dmm-mkmuscle died of signal %d: nothing written\n",
            WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    return DMM_EXIT_INPUT;
}

/* What was imported, and from where (stderr). */
static void os_report(const os_doc *d, const os_params *r)
{
    static const int shown[] = {P_F0,    P_LOPT,  P_LTS,    P_PEN,       P_VMAX,
                                P_TAU_A, P_TAU_D, P_STRAIN, P_IGN_TENDON, P_IGN_ACT};
    static const char *const unit[P_COUNT] = {"N", "m", "m", "rad", "l_opt/s", "s", "s", "",
                                              "", "", "", ""};
    size_t k;
    fprintf(stderr, "dmm-osim: %s:%lu: %s '%s':\n", d->path, d->muscle.line,
            os_type_name[d->muscle.type], d->want);
    for (k = 0; k < sizeof shown / sizeof shown[0]; k++) {
        int p = shown[k];
        char val[64];
        if (p == P_IGN_TENDON || p == P_IGN_ACT) {
            snprintf(val, sizeof val, "%s", r->v[p] != 0.0 ? "true" : "false");
        } else {
            snprintf(val, sizeof val, "%.15g %s", r->v[p], unit[p]);
        }
        fprintf(stderr, "  %-28s %-22s (%s%s%s)\n",
                p == P_STRAIN ? "tendon strain at F0" : os_prop_name[p], val, r->where[p],
                p == P_STRAIN ? ": " : "", p == P_STRAIN ? os_strain_name[d->muscle.type] : "");
    }
    if (r->v[P_IGN_TENDON] != 0.0) {
        fprintf(stderr, "dmm-osim: note: ignore_tendon_compliance is true, but DMM's tendon "
                        "is compliant: it is built with the strain at F0 above\n");
    }
    if (r->v[P_IGN_ACT] != 0.0) {
        fprintf(stderr, "dmm-osim: note: ignore_activation_dynamics is true: the model gets "
                        "activation_dynamics = off (the input is the activation)\n");
    }
    if (d->n_wraps > 0) {
        fprintf(stderr,
                "dmm-osim: note: %s:%lu: the path wraps over %d obstacle%s (%s%s), ignored "
                "(--ignore-wrapping): DMM is straight between its ends; give it the "
                "muscle-tendon length OpenSim's path has\n",
                d->path, d->wrap_line, d->n_wraps, d->n_wraps == 1 ? "" : "s",
                d->n_wraps == 1 ? "" : "the first ", d->wrap_name);
    }
}

static int os_main(int argc, char **argv)
{
    static os_params r;
    static os_cmd c;
    char builder[DMM_OUT_PATH];
    os_opts o;
    os_doc *d = &os_d;
    int rc = os_options(argc, argv, &o);
    if (rc != 0) {
        return rc > 0 ? DMM_EXIT_OK : DMM_EXIT_INPUT;
    }
    d->path = o.osim;
    d->want = o.muscle;
    d->ignore_wrapping = o.ignore_wrapping;
    if (os_parse(d) != 0 || os_units(d) != 0 || os_found(d) != 0 ||
        os_values(d, &r, o.pen_deg) != 0) {
        return DMM_EXIT_INPUT;
    }
    os_report(d, &r);
    os_builder_path(argv[0], builder, sizeof builder);
    os_command(&o, &r, builder, &c);
    if (o.dry_run) {
        os_print_command(stdout, &c);
        return DMM_EXIT_OK;
    }
    fprintf(stderr, "dmm-osim: running ");
    os_print_command(stderr, &c);
    return os_run(&c);
}

int main(int argc, char **argv)
{
    dmm_out_std_init();
    return dmm_out_std_done("dmm-osim", os_main(argc, argv));
}
