/*
 * dmm_cli_run.c - `dmm run`: simulate a model and write its result table.
 *
 * The table is written as dmm_out.h says: to a temporary file next to the
 * destination, renamed when the whole run has succeeded (for stdout, copied
 * out at the end): a failed run leaves no file and prints nothing on
 * stdout, and the destination must be a regular file that is not an input.
 */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "dmm_cli.h"
#include "dmm_csv.h"
#include "dmm_out.h"
#include "dmm_sto.h"

typedef struct {
    const char *dest;   /* NULL or "-": stdout */
    int sto;            /* OpenSim storage format */
    int si;             /* --units si: the muscle's outputs in SI (dmm_sto.h) */
    const char *name;   /* --name: the muscle's name in the SI labels */
    int quiet;          /* no progress */
    dmm_out out;
} dmm_run_out;

static dmm_input dmm_run_in;

/* Where the rows go: dmm_csv.c's rows (the CSV, or the default .sto), and
 * after them, when PARAMS gives max_isometric_force, the host's own column
 * force_norm = muscle_force / F0, added at the end of each line so that
 * without the key the output is byte for byte what it was (and what the
 * firmware prints). */
typedef struct {
    FILE *f;
    dmm_csv csv;
    const dmm_instance *s; /* the instance of the row being written */
    float f0;              /* N; 0: no force_norm column */
    int header;            /* the header row is being written */
    int si;                /* the SI .sto instead (dmm_sto.h) */
    dmm_sto_si sto;
} dmm_run_writer;

static void dmm_run_put(void *ctx, const char *s, size_t n)
{
    const dmm_run_writer *w = (const dmm_run_writer *)ctx;
    /* errors: the stream's, checked at commit */
    if (w->f0 > 0.0f && n > 0u && s[n - 1u] == '\n') { /* a line's end */
        char buf[48];
        size_t k = 0;
        fwrite(s, 1, n - 1u, w->f);
        buf[k++] = w->csv.sep;
        if (w->header) {
            k += (size_t)snprintf(buf + k, sizeof buf - k, "force_norm");
        } else {
            k += dmm_csv_float(buf + k, sizeof buf - k, w->s->out.muscle_force / w->f0);
        }
        buf[k++] = '\n';
        fwrite(buf, 1, k, w->f);
    } else {
        fwrite(s, 1, n, w->f);
    }
}

/* The header row, with force_norm at its end when F0 is given. */
static void dmm_run_header(dmm_run_writer *w, const dmm_model *m)
{
    w->header = 1;
    dmm_csv_header(&w->csv, m);
    w->header = 0;
}

static void dmm_run_row(dmm_run_writer *w, const dmm_instance *s, float t)
{
    w->s = s;
    if (w->si) {
        dmm_sto_si_row(w->f, &w->sto, s, t);
    } else {
        dmm_csv_row(&w->csv, s, t);
    }
}

static int dmm_run_options(char **rest, int n, dmm_run_out *o)
{
    int i;
    memset(o, 0, sizeof *o);
    for (i = 0; i < n; i++) {
        if (strcmp(rest[i], "-o") == 0 && i + 1 < n) {
            o->dest = rest[++i];
        } else if (strcmp(rest[i], "-") == 0 && i > 0 && strcmp(rest[i - 1], "-o") == 0) {
            o->dest = rest[i];
        } else if (strcmp(rest[i], "--format") == 0 && i + 1 < n) {
            i++;
            if (strcmp(rest[i], "sto") == 0 || strcmp(rest[i], "csv") == 0) {
                o->sto = strcmp(rest[i], "sto") == 0; /* the last one given wins */
            } else {
                fprintf(stderr, "dmm run: --format '%s': use csv or sto\n", rest[i]);
                return DMM_EXIT_INPUT;
            }
        } else if (strcmp(rest[i], "--units") == 0 && i + 1 < n) {
            i++;
            if (strcmp(rest[i], "si") == 0 || strcmp(rest[i], "dmm") == 0) {
                o->si = strcmp(rest[i], "si") == 0;
            } else {
                fprintf(stderr, "dmm run: --units '%s': use dmm (mm, N, degrees: the "
                                "default) or si (with --format sto)\n", rest[i]);
                return DMM_EXIT_INPUT;
            }
        } else if (strcmp(rest[i], "--name") == 0 && i + 1 < n) {
            o->name = rest[++i];
            if (!dmm_sto_name_valid(o->name)) {
                fprintf(stderr, "dmm run: --name '%s': 1 to %d letters, digits, '_', "
                                "'.' or '-' (it goes into every label, NAME|fiber_length)\n",
                        o->name, DMM_STO_NAME - 1);
                return DMM_EXIT_INPUT;
            }
        } else if (strcmp(rest[i], "--quiet") == 0 || strcmp(rest[i], "-q") == 0) {
            o->quiet = 1;
        } else {
            fprintf(stderr, "dmm run: unknown or incomplete option '%s'\n", rest[i]);
            return DMM_EXIT_INPUT;
        }
    }
    if (o->si && !o->sto) {
        fprintf(stderr, "dmm run: --units si goes with --format sto (OpenSim's storage "
                        "file; the CSV is in DMM's units)\n");
        return DMM_EXIT_INPUT;
    }
    if (o->name != NULL && !o->si) {
        fprintf(stderr, "dmm run: --name goes with --format sto --units si (the name "
                        "of the SI labels)\n");
        return DMM_EXIT_INPUT;
    }
    return DMM_EXIT_OK;
}

static void dmm_run_progress(const dmm_run_out *o, uint32_t k, uint32_t n, float t)
{
    uint32_t every = n / 200u + 1u;
    if (o->quiet || n < 2000u || !isatty(STDERR_FILENO)) {
        return;
    }
    if (k == n) {
        fputs("\r\033[K", stderr);
    } else if (k % every == 0u) {
        fprintf(stderr, "\rdmm run: t = %.4g s, step %u of %u (%u%%)", (double)t,
                (unsigned)k, (unsigned)n, (unsigned)(100.0 * k / n));
    }
}

static void dmm_run_failure(const dmm_input *in, const dmm_instance *s, uint32_t k)
{
    const dmm_params *p = &in->p;
    char extra[200] = "";
    if (s->info.outcome == (uint8_t)DMM_SINGULAR) {
        char what[96];
        dmm_cli_unknown_name(&in->model, s->info.failed_unknown, what, sizeof what);
        snprintf(extra, sizeof extra, " (pivot of %s)", what);
    }
    fprintf(stderr,
            "dmm run: %s: step %u of %u (t = %g s) failed: %s%s after %u "
            "iteration(s)%s; max |R| = %.3g N (tolerance %.3g N), max |V/V0 - 1| = "
            "%.3g (tolerance %.3g); no output written\n",
            in->dir, (unsigned)k, (unsigned)p->steps,
            (double)dmm_run_time(&p->sched, k), dmm_cli_outcome_name(s->info.outcome),
            extra, (unsigned)s->info.iterations,
            p->cfg.iterations != 0u ? " (fixed count)" : "", (double)s->info.residual,
            (double)s->tol_r, (double)s->info.constraint, (double)s->tol_g);
    if (p->cfg.iterations == 0u && (s->info.outcome == (uint8_t)DMM_NOT_CONVERGED ||
                                    s->info.outcome == (uint8_t)DMM_SINGULAR)) {
        /* a slack many-panel or Hill muscle can be nearly a mechanism there */
        fputs("dmm run: a fixed count of iterations (--set iterations=3, the device's "
              "way) commits such a step unconverged, flagged in its outcome, instead of "
              "stopping\n",
              stderr);
    }
}

/* SPEC.md 8: a run whose committed volume drift exceeds 1e-3 says so on
 * stderr once, with the first time it happened. */
static void dmm_run_drift(const dmm_instance *s, float t, int *warned)
{
    if (!*warned && s->out.constraint > 1.0e-3f) {
        /* why, as far as the run's settings tell it */
        const char *why =
            s->cfg.integrator == (uint8_t)DMM_WILSON
                ? "Wilson-theta holds the constraint at t + theta dt only: bdf2 or "
                  "newmark hold it at every committed state"
                : "steps committed after a fixed count of iterations, unconverged";
        fprintf(stderr,
                "dmm run: warning: at t = %g s the committed state's volume is off "
                "by %.3g (max |V/V0 - 1| > 1e-3; %s)\n",
                (double)t, (double)s->out.constraint, why);
        *warned = 1;
    }
}

static int dmm_run_steps_write(const dmm_input *in, dmm_instance *s,
                               dmm_run_writer *w, const dmm_run_out *o)
{
    static float drive[DMM_MAX_DOFS], load[DMM_MAX_DOFS];
    const dmm_schedule *sc = &in->p.sched;
    uint32_t k;
    int warned = 0;
    dmm_run_row(w, s, dmm_run_time(sc, 0));
    for (k = 1; k <= in->p.steps; k++) {
        dmm_inputs x;
        x.excitation = dmm_run_activation(sc, k);
        x.drive = dmm_run_series(sc, &sc->motion, k, drive);
        x.load = dmm_run_series(sc, &sc->loads, k, load);
        if (dmm_step_inputs(s, &x) != DMM_OK) {
            dmm_run_progress(o, in->p.steps, in->p.steps, 0.0f);
            dmm_run_failure(in, s, k);
            return DMM_EXIT_FAILED;
        }
        dmm_run_row(w, s, dmm_run_time(sc, k));
        dmm_run_drift(s, dmm_run_time(sc, k), &warned);
        dmm_run_progress(o, k, in->p.steps, dmm_run_time(sc, k));
    }
    return DMM_EXIT_OK;
}

int dmm_cli_run(int argc, char **argv)
{
    dmm_input *in = &dmm_run_in;
    char *rest[64];
    int n_rest = 0, rc;
    dmm_run_out o;
    dmm_instance s;
    dmm_run_writer w;
    if (argc > 64) {
        fprintf(stderr, "dmm run: too many arguments\n");
        return DMM_EXIT_INPUT;
    }
    rc = dmm_cli_load(argc, argv, "run", in, rest, &n_rest);
    if (rc == DMM_EXIT_OK) {
        rc = dmm_run_options(rest, n_rest, &o);
    }
    if (rc == DMM_EXIT_OK) {
        rc = dmm_cli_instance(in, &s);
    }
    if (rc == DMM_EXIT_OK) {
        rc = dmm_cli_probe(in, &s);
    }
    if (rc != DMM_EXIT_OK || dmm_out_open(&o.out, "dmm run", o.dest) != 0) {
        return rc != DMM_EXIT_OK ? rc : DMM_EXIT_INPUT;
    }
    memset(&w, 0, sizeof w);
    w.f = o.out.f;
    w.f0 = in->p.max_isometric_force;
    w.csv.put = dmm_run_put;
    w.csv.ctx = &w;
    w.csv.sep = o.sto ? '\t' : ',';
    w.csv.time = o.sto ? "time" : "t";
    if (o.si) {
        w.si = 1;
        w.sto.model = &in->model;
        w.sto.f0 = w.f0;
        if (o.name != NULL) {
            snprintf(w.sto.name, sizeof w.sto.name, "%s", o.name);
        } else {
            dmm_sto_name_from_dir(in->dir, w.sto.name, sizeof w.sto.name);
        }
        dmm_sto_si_header(o.out.f, &w.sto, (unsigned)in->p.steps + 1u);
    } else {
        if (o.sto) {
            dmm_sto_header(o.out.f, in->dir, (unsigned)in->p.steps + 1u,
                           dmm_csv_columns(&in->model) + (w.f0 > 0.0f ? 1u : 0u));
        }
        dmm_run_header(&w, &in->model);
    }
    rc = dmm_run_steps_write(in, &s, &w, &o);
    if (rc != DMM_EXIT_OK) {
        dmm_out_discard(&o.out, 1);
        return rc;
    }
    return dmm_out_commit(&o.out, 1, "dmm run") == 0 ? DMM_EXIT_OK : DMM_EXIT_INPUT;
}
