#!/usr/bin/python3
"""Independent double-precision reference of the DMM (dynamic muscle model).

Written from SPEC.md alone (sections 1-8) and the lead's contract for the
inputs that change in time, not from the C sources.  It reads a thesis-style
model directory and writes the CSV of SPEC.md section 8:

    /usr/bin/python3 tools/ref/dmm_ref.py run MODEL_DIR [-o FILE] [--set key=value]...

Every time step is solved by Newton's method to tight convergence
(max|R| <= RTOL * force scale, max|V/V0 - 1| <= GTOL); the Jacobian of the
residual with respect to the displacements is a central finite difference of
the residual (the multiplier columns, in which the residual is linear, are the
volume gradients).  A step that this plain iteration does not solve is solved
again from the same start with an Armijo backtracking line search on the
scaled residual.  The PARAMS key `iterations` (the device's fixed Newton
count), `schedule` (what each of those iterations does) and `jacobian` (the C
implementation's storage of J, docs/file-formats.md) are accepted and ignored: the reference always converges, with a dense J.

Only the standard library and numpy are used.  See docs/reference.md.
"""

import argparse
import math
import os
import sys
import tempfile

import numpy as np

RTOL = 1e-10        # residual tolerance, relative to the force scale
GTOL = 1e-13        # tolerance on |V/V0 - 1| at the solve point
MAX_IT = 60         # Newton cap per step (failure is an error)
FD_REL = 1e-6       # finite-difference step, relative to the model's length scale


class InputError(Exception):
    pass


# ---------------------------------------------------------------------------
# Reading a model directory
# ---------------------------------------------------------------------------

def find_file(dirpath, names, required=True):
    """Case-insensitive lookup of the first of `names` in `dirpath`."""
    try:
        entries = os.listdir(dirpath)
    except OSError as exc:
        raise InputError("%s: cannot read model directory: %s" % (dirpath, exc))
    low = {}
    for e in sorted(entries):
        low.setdefault(e.lower(), e)
    for n in names:
        if n.lower() in low:
            return os.path.join(dirpath, low[n.lower()])
    if required:
        raise InputError("%s: no %s in the model directory" % (dirpath, " or ".join(names)))
    return None


def read_lines(path):
    """Yields (line number, text without comment) of the non-blank lines."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))
    text = raw.decode("latin-1")
    out = []
    for no, line in enumerate(text.splitlines(), 1):
        line = line.replace("\x1a", "")
        k = line.find("#")
        if k >= 0:
            line = line[:k]
        line = line.strip()
        if line:
            out.append((no, line))
    return out


def parse_num(tok, path, no, what):
    try:
        v = float(tok)
    except ValueError:
        raise InputError("%s:%d: %s: not a number: %r" % (path, no, what, tok))
    if not math.isfinite(v):
        raise InputError("%s:%d: %s: not finite: %r" % (path, no, what, tok))
    return v


def parse_int(tok, path, no, what):
    v = parse_num(tok, path, no, what)
    if v != int(v):
        raise InputError("%s:%d: %s: not an integer: %r" % (path, no, what, tok))
    return int(v)


def read_table(path, ncols, what, min_cols=None):
    rows = []
    min_cols = ncols if min_cols is None else min_cols
    for no, line in read_lines(path):
        toks = line.replace(",", " ").split()
        if len(toks) < min_cols or len(toks) > ncols:
            raise InputError("%s:%d: expected %d numbers (%s), found %d"
                             % (path, no, ncols, what, len(toks)))
        rows.append((no, toks))
    return rows


PARAM_DEFAULTS = {
    "e_sheath": 600.0, "e_tendon": 1200.0, "sigma_max": 0.4, "vmax": 8.0,
    "density": 1e-9, "activation": 1.0, "start_time": 0.0, "duration": 1.0,
    "dt": 0.025, "ramp_time": None, "activation_file": None,
    "integrator": "wilson", "theta": 1.4, "beta": 0.25, "gamma": 0.5,
    "velocity_dependence": "on", "force_length": "parabola",
    "optimum_muscle_length": None, "origin_node": None, "insertion_node": None,
    "iterations": None, "jacobian": "auto", "schedule": None,
    # SPEC sections 3 and 6a (the contract's ranges and defaults)
    "sheath_law": "linear", "tendon_law": "linear",
    "sheath_toe_strain": 0.02, "tendon_toe_strain": 0.02,
    "passive": "thesis", "activation_dynamics": "off",
    "tau_act": 0.01, "tau_deact": 0.04,
    "excitation_file": None, "motion_file": None, "load_file": None,
    # F0 of the normalised force column force_norm = muscle_force / F0, the
    # last column (docs/file-formats.md); it changes nothing else
    "max_isometric_force": None,
}
FLOAT_KEYS = {"e_sheath", "e_tendon", "sigma_max", "vmax", "density", "activation",
              "start_time", "duration", "dt", "ramp_time", "theta", "beta", "gamma",
              "optimum_muscle_length", "sheath_toe_strain", "tendon_toe_strain",
              "tau_act", "tau_deact", "max_isometric_force"}
INT_KEYS = {"origin_node", "insertion_node", "iterations"}
WORD_KEYS = {"integrator": ("wilson", "newmark", "bdf2", "velocity", "static"),
             "velocity_dependence": ("on", "off"),
             "force_length": ("parabola", "piecewise"),
             "jacobian": ("auto", "dense", "band"),      # C storage; ignored here
             "sheath_law": ("linear", "toe"), "tendon_law": ("linear", "toe"),
             "passive": ("thesis", "tension_only"),
             "activation_dynamics": ("off", "first_order")}
FILE_KEYS = {"activation_file", "excitation_file", "motion_file", "load_file"}
# open ranges (lo, hi) of the new keys; None: unbounded on that side
RANGES = {"sheath_toe_strain": (0.0, 1.0), "tendon_toe_strain": (0.0, 1.0),
          "tau_act": (0.0, None), "tau_deact": (0.0, None),
          "max_isometric_force": (0.0, None)}
# keys of the "muscle in a limb" round: a model that gives any of them (or uses
# bdf2 or a driven DOF) gets the round's extra CSV columns, see header()
NEW_KEYS = {"sheath_law", "tendon_law", "sheath_toe_strain", "tendon_toe_strain",
            "passive", "activation_dynamics", "tau_act", "tau_deact",
            "excitation_file", "motion_file", "load_file"}


def set_param(params, key, value, where, wheres=None):
    key = key.strip().lower()
    value = value.strip()
    if key not in PARAM_DEFAULTS:
        raise InputError("%s: unknown key %r" % (where, key))
    if value == "":
        raise InputError("%s: no value for %r" % (where, key))
    if key in FLOAT_KEYS:
        try:
            v = float(value)
        except ValueError:
            raise InputError("%s: %s: not a number: %r" % (where, key, value))
        if not math.isfinite(v):
            raise InputError("%s: %s: not finite: %r" % (where, key, value))
        if key in RANGES:
            lo, hi = RANGES[key]
            if (lo is not None and v <= lo) or (hi is not None and v >= hi):
                raise InputError("%s: %s = %s out of range: must be > %g%s"
                                 % (where, key, value, lo,
                                    "" if hi is None else " and < %g" % hi))
        params[key] = v
    elif key in INT_KEYS:
        try:
            v = float(value)
        except ValueError:
            raise InputError("%s: %s: not an integer: %r" % (where, key, value))
        if v != int(v):
            raise InputError("%s: %s: not an integer: %r" % (where, key, value))
        params[key] = int(v)
    elif key in WORD_KEYS:
        w = value.lower()
        if key == "velocity_dependence":
            w = {"1": "on", "0": "off", "yes": "on", "no": "off",
                 "true": "on", "false": "off"}.get(w, w)
        if w not in WORD_KEYS[key]:
            raise InputError("%s: %s must be one of %s, not %r"
                             % (where, key, "/".join(WORD_KEYS[key]), value))
        params[key] = w
    else:  # a file name
        params[key] = value
    if wheres is not None:
        wheres[key] = where


def read_params(dirpath, overrides):
    """The parameters, and where each one given was set ("PARAMS.DAT:3" or
    "--set key=value"), for messages about it."""
    params = dict(PARAM_DEFAULTS)
    wheres = {}
    path = find_file(dirpath, ["PARAMS.DAT"], required=False)
    if path:
        for no, line in read_lines(path):
            if "=" not in line:
                raise InputError("%s:%d: expected key = value" % (path, no))
            k, v = line.split("=", 1)
            set_param(params, k, v, "%s:%d" % (path, no), wheres)
    for ov in overrides:
        if "=" not in ov:
            raise InputError("--set %s: expected key=value" % ov)
        k, v = ov.split("=", 1)
        set_param(params, k, v, "--set %s" % ov, wheres)
    return params, wheres


# ---------------------------------------------------------------------------
# Input series: activation, excitation, motion and load files (SPEC 8, contract)
# ---------------------------------------------------------------------------

def split_fields(line, path, no):
    """The fields of a data line: separated by blanks or by one comma (with
    blanks around it or not).  An empty field (two commas, or a comma at an
    end) is an error."""
    parts = line.split(",")
    toks = []
    for part in parts:
        sub = part.split()
        if not sub:
            raise InputError("%s:%d: empty field (fields are separated by blanks "
                             "or one comma)" % (path, no))
        toks.extend(sub)
    return toks


def resolve_input(dirpath, name, where, key):
    path = os.path.join(dirpath, name)
    if os.path.isfile(path):
        return path
    d = os.path.dirname(path) or dirpath
    try:
        entries = sorted(os.listdir(d))
    except OSError:
        entries = []
    base = os.path.basename(name).lower()
    for e in entries:
        if e.lower() == base and os.path.isfile(os.path.join(d, e)):
            return os.path.join(d, e)
    raise InputError("%s: %s %r: no such file in %s" % (where, key, name, dirpath))


def read_series(path, labels, what):
    """Reads a time series with len(labels) value columns.

    Plain text: rows `t v1 v2 ...`.  OpenSim storage (.sto/.mot, recognised by
    a line `endheader`): the header up to it is skipped, then a label line whose
    first label is `time` (split at tabs when it has one, else at blanks and
    commas); the columns are matched by label (case-insensitive)
    when every label of `labels` is present, else taken in order when their
    number is right, else it is an error naming the label line and the first
    missing label.  Returns (times (n,), values (n, len(labels)), line numbers)."""
    lines = read_lines(path)
    need = len(labels)
    end = None
    for i, (no, text) in enumerate(lines):
        if text.strip().lower() == "endheader":
            end = i
            break
    cols = list(range(1, need + 1))
    width = need + 1
    if end is not None:
        rest = lines[end + 1:]
        if not rest:
            raise InputError("%s:%d: no label line after endheader" % (path, lines[end][0]))
        lno, ltext = rest[0]
        if "\t" in ltext:   # OpenSim 4: labels split at tabs only, may hold spaces
            labs = [x.strip(" \r\v\f") for x in ltext.split("\t")]
            labs = [x for x in labs if x]
        else:
            labs = [x for x in ltext.replace(",", " ").split()]
        if not labs or labs[0].lower() != "time":
            raise InputError("%s:%d: the first label after endheader must be `time`, not %r"
                             % (path, lno, labs[0] if labs else ""))
        low = [x.lower() for x in labs]
        for x in low:
            if low.count(x) > 1 and x in [y.lower() for y in labels]:
                raise InputError("%s:%d: label %r appears twice" % (path, lno, x))
        missing = [y for y in labels if y.lower() not in low[1:]]
        if not missing:
            cols = [low.index(y.lower()) for y in labels]
        elif len(labs) - 1 == need:
            cols = list(range(1, need + 1))
        else:
            raise InputError("%s:%d: no column labelled %r, and %d data columns where "
                             "%d %s needed (labels: %s)"
                             % (path, lno, missing[0], len(labs) - 1, need,
                                "is" if need == 1 else "are", " ".join(labs)))
        width = len(labs)
        data = rest[1:]
    else:
        data = lines
    ts, vals, nos = [], [], []
    toks_prev = None
    for no, text in data:
        toks = split_fields(text, path, no)
        if len(toks) != width:
            if end is not None:
                raise InputError("%s:%d: %d columns, the label line has %d"
                                 % (path, no, len(toks), width))
            raise InputError("%s:%d: expected %d columns (t %s), found %d"
                             % (path, no, width, " ".join(labels), len(toks)))
        t = parse_num(toks[0], path, no, "time")
        row = [parse_num(toks[c], path, no, labels[q]) for q, c in enumerate(cols)]
        if end is not None:   # the ignored columns must still be numbers
            for c in range(1, width):
                if c not in cols:
                    parse_num(toks[c], path, no, "column %d" % (c + 1))
        if ts and t <= ts[-1]:
            raise InputError("%s:%d: times must increase strictly (%s after %s)"
                             % (path, no, toks[0], toks_prev))
        ts.append(t)
        toks_prev = toks[0]
        vals.append(row)
        nos.append(no)
    if not ts:
        raise InputError("%s: no samples (%s)" % (path, what))
    return np.array(ts), np.array(vals, dtype=float).reshape(len(ts), need), nos


def interp_series(series, t):
    """Linear interpolation at the times t (held constant outside); (len(t), ncols)."""
    ts, vals = series[0], series[1]
    return np.stack([np.interp(t, ts, vals[:, c]) for c in range(vals.shape[1])], axis=1)


class Model:
    pass


def dof_name(dof):
    return "u%d%s" % (dof // 2 + 1, "xy"[dof % 2])


def read_model(dirpath, overrides):
    m = Model()
    m.dir = dirpath
    p, wheres = read_params(dirpath, overrides)
    m.params = p
    m.wheres = wheres

    # nodes
    path = find_file(dirpath, ["NODES.DAT", "N2.DAT"])
    X = []
    for no, toks in read_table(path, 3, "node x y"):
        k = parse_int(toks[0], path, no, "node")
        if k != len(X) + 1:
            raise InputError("%s:%d: node %d out of order (expected %d)"
                             % (path, no, k, len(X) + 1))
        X.append((parse_num(toks[1], path, no, "x"), parse_num(toks[2], path, no, "y")))
    if not X:
        raise InputError("%s: no nodes" % path)
    m.X = np.array(X, dtype=float)
    M = m.M = len(X)

    def node_ok(k, path, no):
        if not 1 <= k <= M:
            raise InputError("%s:%d: node %d does not exist (1..%d)" % (path, no, k, M))
        return k - 1

    # bars
    path = find_file(dirpath, ["CONNECT.DAT"])
    bi, bj, bD, bt, bh = [], [], [], [], []
    for no, toks in read_table(path, 5, "node1 node2 diameter type depth", min_cols=4):
        i = node_ok(parse_int(toks[0], path, no, "node1"), path, no)
        j = node_ok(parse_int(toks[1], path, no, "node2"), path, no)
        if i == j:
            raise InputError("%s:%d: a bar needs two different nodes" % (path, no))
        D = parse_num(toks[2], path, no, "diameter")
        t = parse_int(toks[3], path, no, "type")
        if t not in (1, 2, 3):
            raise InputError("%s:%d: type must be 1, 2 or 3" % (path, no))
        if len(toks) < 5 and t != 1:
            raise InputError("%s:%d: a sheath or tendon needs a depth" % (path, no))
        h = parse_num(toks[4], path, no, "depth") if len(toks) == 5 else 0.0
        if D <= 0 or (t != 1 and h <= 0):
            raise InputError("%s:%d: diameter and depth must be positive" % (path, no))
        bi.append(i); bj.append(j); bD.append(D); bt.append(t); bh.append(h)
    if not bi:
        raise InputError("%s: no bars" % path)
    m.bi = np.array(bi); m.bj = np.array(bj)
    m.bD = np.array(bD); m.bt = np.array(bt); m.bh = np.array(bh)
    m.nb = len(bi)

    # supports: 0 fixed, 1 free, 2 driven (SPEC 6a); a DOF may be listed once
    path = find_file(dirpath, ["SUPPORT.DAT"])
    free = np.ones(2 * M, dtype=bool)
    seen = {}
    drv, drv_lines = [], []
    for no, toks in read_table(path, 3, "node direction value"):
        k = node_ok(parse_int(toks[0], path, no, "node"), path, no)
        d = parse_int(toks[1], path, no, "direction")
        v = parse_int(toks[2], path, no, "value")
        if d not in (1, 2):
            raise InputError("%s:%d: direction must be 1 (x) or 2 (y)" % (path, no))
        if v not in (0, 1, 2):
            raise InputError("%s:%d: value must be 0 (fixed), 1 (free) or 2 (driven)"
                             % (path, no))
        dof = 2 * k + d - 1
        if dof in seen:
            raise InputError("%s:%d: node %d direction %d is listed twice (first on line %d)"
                             % (path, no, k + 1, d, seen[dof]))
        seen[dof] = no
        free[dof] = (v == 1)
        if v == 2:
            drv.append(dof)
            drv_lines.append(no)
    m.free = free
    m.drv = np.array(drv, dtype=int)
    m.drv_lines = drv_lines
    m.nd = len(drv)
    m.support_path = path
    m.fixed = ~free
    m.fixed[m.drv] = False

    # forces (optional; repeated entries add up)
    F = np.zeros(2 * M)
    loads = []                    # (dof, magnitude) per FORCE.DAT line, in order
    path = find_file(dirpath, ["FORCE.DAT"], required=False)
    m.force_path = path
    if path:
        for no, toks in read_table(path, 3, "node direction magnitude"):
            k = node_ok(parse_int(toks[0], path, no, "node"), path, no)
            d = parse_int(toks[1], path, no, "direction")
            if d not in (1, 2):
                raise InputError("%s:%d: direction must be 1 (x) or 2 (y)" % (path, no))
            dof = 2 * k + d - 1
            mag = parse_num(toks[2], path, no, "magnitude")
            if dof in set(drv):
                raise InputError("%s:%d: node %d direction %d is driven (%s:%d) and "
                                 "cannot also carry a load"
                                 % (path, no, k + 1, d, m.support_path, seen[dof]))
            F[2 * k + d - 1] += mag
            loads.append((dof, mag))
    m.F = F
    m.loads = loads

    # panels (optional)
    panels = []
    path = find_file(dirpath, ["PANEL.DAT"], required=False)
    if path:
        for no, toks in read_table(path, 5, "panel n1 n2 n3 n4"):
            q = parse_int(toks[0], path, no, "panel")
            if q != len(panels) + 1:
                raise InputError("%s:%d: panel %d out of order" % (path, no, q))
            nodes = [node_ok(parse_int(t, path, no, "node"), path, no) for t in toks[1:]]
            if len(set(nodes)) != 4:
                raise InputError("%s:%d: a panel needs four different nodes" % (path, no))
            panels.append(nodes)
    m.panels = np.array(panels, dtype=int).reshape(-1, 4)
    m.P = len(panels)

    # parameters
    if p["dt"] <= 0:
        raise InputError("dt must be positive")
    m.orig = (p["origin_node"] or 1) - 1
    m.ins = (p["insertion_node"] or M) - 1
    for name, k in (("origin_node", m.orig), ("insertion_node", m.ins)):
        if not 0 <= k < M:
            raise InputError("%s %d does not exist (1..%d)" % (name, k + 1, M))
    m.Lm0 = m.X[m.ins, 0] - m.X[m.orig, 0]
    if m.Lm0 == 0:
        raise InputError("origin and insertion have the same x: muscle length undefined")
    Lopt = p["optimum_muscle_length"]
    if Lopt is None:
        Lopt = abs(m.Lm0)
    if Lopt <= 0:
        raise InputError("optimum_muscle_length must be positive")
    m.lam0 = abs(m.Lm0) / Lopt
    if p["ramp_time"] is None:
        p["ramp_time"] = 40.0 * p["dt"]
    if p["ramp_time"] < 0:
        raise InputError("ramp_time must not be negative")
    m.nsteps = int(math.floor((p["duration"] - p["start_time"]) / p["dt"] + 0.5))
    if m.nsteps < 0:
        raise InputError("duration before start_time")
    m.dyn = p["activation_dynamics"] == "first_order"
    read_inputs(m, dirpath)
    m.new_features = bool(NEW_KEYS & set(wheres)) or m.nd > 0 or p["integrator"] == "bdf2"
    m.extended = m.new_features          # (--all-columns sets it for any model)
    setup(m)
    return m


def read_inputs(m, dirpath):
    """The time series of SPEC 6a at the step times t_k = start_time + k dt:
    m.exc (excitation, or None), m.act (activation), m.ud (driven DOFs,
    (N+1, nd)), m.Fk (load vectors, (N+1, 2M), or None: constant m.F)."""
    p, wh = m.params, m.wheres
    dt = p["dt"]
    t0 = p["start_time"]
    tk = np.array([t0 + k * dt for k in range(m.nsteps + 1)])
    m.tk = tk
    where = lambda key: wh.get(key, "PARAMS.DAT")

    # conflicts between the keys and the model
    if p["excitation_file"] is not None and p["activation_file"] is not None:
        raise InputError("%s: excitation_file and activation_file (%s) both given; "
                         "give one" % (where("excitation_file"), where("activation_file")))
    if m.dyn and p["activation_file"] is not None:
        raise InputError("%s: activation_file gives the activation itself; with "
                         "activation_dynamics = first_order give the excitation in "
                         "excitation_file" % where("activation_file"))
    if m.dyn and not 0.0 <= p["activation"] <= 1.0:
        raise InputError("%s: activation = %g: with activation_dynamics = first_order "
                         "the ramp's level is an excitation and must be in [0, 1]"
                         % (where("activation"), p["activation"]))
    if m.nd and p["motion_file"] is None:
        raise InputError("%s:%d: node %d direction %d is driven (value 2) but no "
                         "motion_file is given" % (m.support_path, m.drv_lines[0],
                                                   m.drv[0] // 2 + 1, m.drv[0] % 2 + 1))
    if p["motion_file"] is not None and not m.nd:
        raise InputError("%s: motion_file given but SUPPORT.DAT drives no DOF (value 2)"
                         % where("motion_file"))
    if p["load_file"] is not None and not m.loads:
        raise InputError("%s: load_file given but there are no FORCE.DAT lines"
                         % where("load_file"))

    # activation / excitation
    m.actfile = None
    e_series = None
    if p["activation_file"] is not None:
        path = resolve_input(dirpath, p["activation_file"], where("activation_file"),
                             "activation_file")
        ts, vals, _ = read_series(path, ["activation"], "activation")
        m.actfile = (ts, vals[:, 0])
    if p["excitation_file"] is not None:
        path = resolve_input(dirpath, p["excitation_file"], where("excitation_file"),
                             "excitation_file")
        ts, vals, nos = read_series(path, ["excitation"], "excitation")
        for q, no in enumerate(nos):
            if not 0.0 <= vals[q, 0] <= 1.0:
                raise InputError("%s:%d: excitation %r outside [0, 1]"
                                 % (path, no, float(vals[q, 0])))
        e_series = (ts, vals[:, 0])
    if e_series is not None:
        e = np.interp(tk, e_series[0], e_series[1])
    else:
        e = np.array([ramp_activation(m, k) for k in range(m.nsteps + 1)])
    if m.dyn:
        a = np.empty_like(e)
        a[0] = e[0]                  # the contract: a(start_time) = e(start_time)
        for k in range(1, len(e)):
            ek, ak = e[k], a[k - 1]
            if ek > ak:
                tau = p["tau_act"] * (0.5 + 1.5 * ak)
            else:
                tau = p["tau_deact"] / (0.5 + 1.5 * ak)
            a[k] = ek + (ak - ek) * math.exp(-dt / tau)
        m.exc, m.act = e, a
    else:
        m.exc, m.act = None, e

    # driven DOFs
    m.ud = np.zeros((m.nsteps + 1, m.nd))
    if m.nd:
        path = resolve_input(dirpath, p["motion_file"], where("motion_file"), "motion_file")
        labels = [dof_name(d) for d in m.drv]
        ts, vals, nos = read_series(path, labels, "motion")
        u0 = interp_series((ts, vals), np.array([t0]))[0]
        i = int(np.searchsorted(ts, t0, side="left"))
        i = min(i, len(ts) - 1)
        for c in range(m.nd):
            if abs(u0[c]) > 1e-6:
                raise InputError("%s:%d: motion %s at start_time %g is %.9g mm; it must be "
                                 "0 (the model starts at rest in its reference geometry)"
                                 % (path, nos[i], labels[c], t0, u0[c]))
        m.ud = interp_series((ts, vals), tk)

    # loads in time
    m.Fk = None
    if p["load_file"] is not None:
        path = resolve_input(dirpath, p["load_file"], where("load_file"), "load_file")
        labels = ["load%d" % (l + 1) for l in range(len(m.loads))]
        ts, vals, _ = read_series(path, labels, "load")
        mags = interp_series((ts, vals), tk)
        Fk = np.zeros((m.nsteps + 1, 2 * m.M))
        for l, (dof, _) in enumerate(m.loads):
            Fk[:, dof] += mags[:, l]
        m.Fk = Fk
        m.Fmaxload = float(np.abs(vals).max())


# ---------------------------------------------------------------------------
# Derived data
# ---------------------------------------------------------------------------

def setup(m):
    p = m.params
    d0 = m.X[m.bj] - m.X[m.bi]
    m.d0 = d0
    m.l0 = np.sqrt((d0 * d0).sum(axis=1))
    if np.any(m.l0 == 0):
        raise InputError("CONNECT.DAT: a bar has zero length")
    fib = m.bt == 1
    m.fib = fib
    A = np.where(fib, math.pi * m.bD ** 2 / 4.0, m.bD * m.bh)
    m.A = A
    E = np.where(m.bt == 2, p["e_sheath"], p["e_tendon"])
    m.kax = np.where(fib, 0.0, E * A / m.l0)           # sheath / tendon stiffness
    # toe law (SPEC 3) per bar: its E*A and toe strain, for the bars that use it
    toe = np.zeros(m.nb, dtype=bool)
    et = np.zeros(m.nb)
    for typ, law, key in ((2, "sheath_law", "sheath_toe_strain"),
                          (3, "tendon_law", "tendon_toe_strain")):
        if p[law] == "toe":
            toe |= m.bt == typ
            et[m.bt == typ] = p[key]
    m.toe = toe
    m.toe_EA = E * A
    m.toe_et = et
    m.lopt = m.l0 / m.lam0                              # fibre optimum length
    m.vmaxb = p["vmax"] * m.lopt
    m.Fmax = p["sigma_max"] * A                          # fibre sigma_max * A
    # lumped mass: each bar's rho*A*l0, half to each node, both DOFs
    mn = np.zeros(m.M)
    np.add.at(mn, m.bi, 0.5 * p["density"] * A * m.l0)
    np.add.at(mn, m.bj, 0.5 * p["density"] * A * m.l0)
    m.mass = np.repeat(mn, 2)
    # incidence (node x bar) for scattering bar forces
    G = np.zeros((m.M, m.nb))
    G[m.bj, np.arange(m.nb)] += 1.0
    G[m.bi, np.arange(m.nb)] -= 1.0
    m.G = G
    # panel corner incidence (corner c: node x panel)
    m.Gp = np.zeros((4, m.M, m.P))
    for c in range(4):
        m.Gp[c, m.panels[:, c], np.arange(m.P)] = 1.0
    m.freeidx = np.nonzero(m.free)[0]
    m.nf = len(m.freeidx)
    m.V0 = panel_geometry(m, np.zeros((1, 2 * m.M)))[0][0] if m.P else np.zeros(0)
    if m.P and np.any(m.V0 <= 0):
        raise InputError("PANEL.DAT: a panel has zero volume")
    ext = m.X.max(axis=0) - m.X.min(axis=0)
    m.Lscale = max(float(ext.max()), float(m.l0.max()))
    fs = [float(m.Fmax[fib].max()) if fib.any() else 0.0,
          float(np.abs(m.F).max()),
          m.Fmaxload if m.Fk is not None else 0.0,
          float((m.kax * m.l0).max()) * 1e-3]
    m.Fscale = max(max(fs), 1e-12)
    m.sign = 1.0 if m.Lm0 > 0 else -1.0


# ---------------------------------------------------------------------------
# Constitutive laws (SPEC section 3), vectorised
# ---------------------------------------------------------------------------

FP_A, FP_B, FP_C, LAM_P = 3.289e-6, 9.037, 0.02766, 1.72


def f_passive(lam):
    lc = np.minimum(lam, LAM_P)
    val = FP_A * np.exp(FP_B * lc) - FP_C
    slope = FP_A * FP_B * math.exp(FP_B * LAM_P)
    return np.where(lam > LAM_P, val + slope * (lam - LAM_P), val)


TOE_K = 3.0


def toe_law(eps, et):
    """N / (E A) of the toe law (SPEC 3): 0 for eps <= 0, exponential up to the
    toe strain et, then linear with slope 1; value and slope continuous at et."""
    k = TOE_K
    ek = math.exp(k)
    x = np.minimum(np.maximum(eps, 0.0), et)
    toe = et * (np.exp(k * x / et) - 1.0) / (k * ek)
    lin = et * (ek - 1.0) / (k * ek) + (eps - et)
    return np.where(eps <= 0.0, 0.0, np.where(eps <= et, toe, lin))


def f_length(lam, kind):
    if kind == "parabola":
        return np.maximum(0.0, -6.25 * lam * lam + 12.5 * lam - 5.25)
    out = np.zeros_like(lam)
    out = np.where((lam > 0.6) & (lam < 0.8), 4.421 * lam - 2.653, out)
    out = np.where((lam >= 0.8) & (lam < 0.94), 1.067 * lam - 0.03, out)
    out = np.where((lam >= 0.94) & (lam < 1.06), 1.0, out)
    out = np.where((lam >= 1.06) & (lam < 1.72), -1.515 * lam + 2.606, out)
    return out


def f_velocity(r):
    with np.errstate(divide="ignore", invalid="ignore"):
        sh = (1.0 + r) / (1.0 - 4.0 * r)
        ln = 2.0 - (1.0 - r) / (1.0 + 4.0 * r)
    out = np.where(r <= -1.0, 0.0, np.where(r <= 0.0, sh, np.where(r <= 1.0, ln, 2.0)))
    return out


# ---------------------------------------------------------------------------
# Bars and panels on a batch of full displacement vectors (B, 2M)
# ---------------------------------------------------------------------------

def bar_state(m, U):
    Un = U.reshape(U.shape[0], m.M, 2)
    du = Un[:, m.bj] - Un[:, m.bi]                    # (B, nb, 2)
    d = m.d0[None] + du
    l = np.sqrt((d * d).sum(axis=2))
    # e = l - l0 without cancellation: (|d|^2 - l0^2) / (l + l0)
    e = ((2.0 * m.d0[None] + du) * du).sum(axis=2) / (l + m.l0[None])
    n = d / l[..., None]
    return l, e, n


def bar_forces(m, U, Vel, act, fv_on):
    """Axial forces N (B, nb) and unit vectors (B, nb, 2)."""
    l, e, n = bar_state(m, U)
    N = m.kax[None] * e
    if m.toe.any():
        t = m.toe
        N[:, t] = m.toe_EA[t][None] * toe_law(e[:, t] / m.l0[t][None], m.toe_et[t][None])
    if m.fib.any():
        f = m.fib
        lam = l[:, f] / m.lopt[f][None]
        fl = f_length(lam, m.params["force_length"])
        fp = f_passive(lam)
        if m.params["passive"] == "tension_only":
            fp = np.maximum(0.0, fp)        # slope 0 where it is clipped
        if fv_on:
            Vn = Vel.reshape(Vel.shape[0], m.M, 2)
            dv = Vn[:, m.bj[f]] - Vn[:, m.bi[f]]
            rate = (n[:, f] * dv).sum(axis=2)
            fv = f_velocity(rate / m.vmaxb[f][None])
        else:
            fv = 1.0
        N = N.copy()
        N[:, f] = m.Fmax[f][None] * (np.asarray(act)[..., None] * fl * fv + fp)
    return N, n


def internal_force(m, N, n):
    """f_int (B, 2M) = sum_b N_b de_b/du."""
    fn = np.einsum("mb,Bbk->Bmk", m.G, N[..., None] * n)
    return fn.reshape(N.shape[0], 2 * m.M)


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def dcross(a, b):
    """Gradients of cross(a, b) with respect to a and to b."""
    da = np.stack([b[..., 1], -b[..., 0]], axis=-1)
    db = np.stack([-a[..., 1], a[..., 0]], axis=-1)
    return da, db


def panel_geometry(m, U, grad=False):
    """Panel volume V (B, P), mean sine sbar (B, P) and, if grad, dV/du (B, 2M) per
    panel as (B, P, 2M)."""
    B = U.shape[0]
    if m.P == 0:
        z = np.zeros((B, 0))
        return z, z, (np.zeros((B, 0, 2 * m.M)) if grad else None)
    x = m.X[None] + U.reshape(B, m.M, 2)
    pts = x[:, m.panels]                              # (B, P, 4, 2)
    x1, x2, x3, x4 = (pts[:, :, c] for c in range(4))
    e12, e34, e13, e24 = x2 - x1, x4 - x3, x3 - x1, x4 - x2
    f1 = np.sqrt((e12 ** 2).sum(-1)); f2 = np.sqrt((e34 ** 2).sum(-1))
    f3 = np.sqrt((e13 ** 2).sum(-1)); f4 = np.sqrt((e24 ** 2).sum(-1))
    # the four sines of SPEC section 4, written with the edge vectors:
    # s1 = (x3-x1)x(x2-x1)/(f3 f1), s2 = -(x4-x2)x(x1-x2)/(f4 f1) = (x4-x2)x(x2-x1)/(f4 f1)
    # s3 = -(x1-x3)x(x4-x3)/(f3 f2) = (x3-x1)x(x4-x3)/(f3 f2), s4 = (x2-x4)x(x3-x4)/(f4 f2)
    #    = (x4-x2)x(x4-x3)/(f4 f2)
    c1 = cross(e13, e12); c2 = cross(e24, e12); c3 = cross(e13, e34); c4 = cross(e24, e34)
    s1 = c1 / (f3 * f1); s2 = c2 / (f4 * f1); s3 = c3 / (f3 * f2); s4 = c4 / (f4 * f2)
    sb = 0.25 * (s1 + s2 + s3 + s4)
    F12 = f1 + f2
    S = f3 + f4
    V = 0.125 * F12 * S * S * sb * sb
    if not grad:
        return V, sb, None
    # derivatives with respect to the edge vectors e12, e34, e13, e24
    u12 = e12 / f1[..., None]; u34 = e34 / f2[..., None]
    u13 = e13 / f3[..., None]; u24 = e24 / f4[..., None]
    g = {k: np.zeros_like(e12) for k in ("12", "34", "13", "24")}
    # dsbar = 1/4 sum ds_i;  s = c/(fa fb): ds = dc/(fa fb) - s (dfa/fa + dfb/fb)
    for c, s, ea, eb, ka, kb, fa, fb, ua, ub in (
            (c1, s1, e13, e12, "13", "12", f3, f1, u13, u12),
            (c2, s2, e24, e12, "24", "12", f4, f1, u24, u12),
            (c3, s3, e13, e34, "13", "34", f3, f2, u13, u34),
            (c4, s4, e24, e34, "24", "34", f4, f2, u24, u34)):
        da, db = dcross(ea, eb)
        w = 0.25 / (fa * fb)
        g[ka] += w[..., None] * da - 0.25 * (s / fa)[..., None] * ua
        g[kb] += w[..., None] * db - 0.25 * (s / fb)[..., None] * ub
    # V = 1/8 F12 S^2 sb^2
    cV_sb = 0.25 * F12 * S * S * sb
    cV_F = 0.125 * S * S * sb * sb
    cV_S = 0.25 * F12 * S * sb * sb
    G12 = cV_sb[..., None] * g["12"] + cV_F[..., None] * u12
    G34 = cV_sb[..., None] * g["34"] + cV_F[..., None] * u34
    G13 = cV_sb[..., None] * g["13"] + cV_S[..., None] * u13
    G24 = cV_sb[..., None] * g["24"] + cV_S[..., None] * u24
    # node gradients: e12 = x2-x1, e34 = x4-x3, e13 = x3-x1, e24 = x4-x2
    gx1 = -G12 - G13
    gx2 = G12 - G24
    gx3 = -G34 + G13
    gx4 = G34 + G24
    gradV = np.zeros((B, m.P, m.M, 2))
    idx = np.arange(m.P)
    for c, gc in enumerate((gx1, gx2, gx3, gx4)):
        np.add.at(gradV, (slice(None), idx, m.panels[:, c]), gc)
    return V, sb, gradV.reshape(B, m.P, 2 * m.M)


# ---------------------------------------------------------------------------
# Activation
# ---------------------------------------------------------------------------

def ramp_activation(m, k):
    """The activation (or, with first_order dynamics, the excitation) of step k
    from the ramp or the activation_file."""
    p = m.params
    if m.actfile is not None:
        t = p["start_time"] + k * p["dt"]
        ts, As = m.actfile
        return float(np.interp(t, ts, As))
    if k == 0:
        return 0.0
    if p["ramp_time"] == 0:
        return p["activation"]
    return p["activation"] * min(1.0, k * p["dt"] / p["ramp_time"])


# ---------------------------------------------------------------------------
# One step
# ---------------------------------------------------------------------------

class StepContext:
    """Affine maps u -> velocity, acceleration (full vectors) for one solve, the
    load vector F at the solve point, and the driven DOFs' velocity there."""

    def __init__(self, m, mode, ut, vt, at, act, fv_on, F=None, vd=None,
                 uprev=None, vprev=None):
        p = m.params
        dt = p["dt"]
        self.act = act
        self.fv_on = fv_on and mode != "static"
        self.use_mass = mode in ("wilson", "newmark", "bdf2")
        self.F = m.F if F is None else F
        self.drv = m.drv
        self.vd = vd                      # driven DOFs' velocity s (None: none driven)
        if mode == "wilson":
            th = p["theta"]
            T = th * dt
            self.cv, self.ca = 3.0 / T, 6.0 / (T * T)
            self.v0 = -self.cv * ut - 2.0 * vt - 0.5 * T * at
            self.a0 = -self.ca * ut - 6.0 / T * vt - 2.0 * at
        elif mode == "newmark":
            be, ga = p["beta"], p["gamma"]
            self.ca = 1.0 / (be * dt * dt)
            self.a0 = -self.ca * ut - vt / (be * dt) - (0.5 / be - 1.0) * at
            self.cv = dt * ga * self.ca
            self.v0 = vt + dt * (1.0 - ga) * at + dt * ga * self.a0
        elif mode == "bdf2":
            if uprev is None:
                # first step after the initial state: backward Euler
                # v = (u - u_t)/dt, a = (v - v_t)/dt
                self.cv = 1.0 / dt
                self.v0 = -ut / dt
                self.ca = self.cv / dt
                self.a0 = (self.v0 - vt) / dt
            else:
                # v = (3u - 4u_t + u_{t-dt})/(2dt), a = (3v - 4v_t + v_{t-dt})/(2dt)
                self.cv = 1.5 / dt
                self.v0 = (-4.0 * ut + uprev) / (2.0 * dt)
                self.ca = 1.5 * self.cv / dt
                self.a0 = (3.0 * self.v0 - 4.0 * vt + vprev) / (2.0 * dt)
        elif mode == "velocity":
            self.cv, self.ca = 1.0 / dt, 0.0
            self.v0 = -ut / dt
            self.a0 = np.zeros_like(ut)
        else:  # static
            self.cv = self.ca = 0.0
            self.v0 = np.zeros_like(ut)
            self.a0 = np.zeros_like(ut)
            if vd is not None:
                self.vd = np.zeros_like(vd)      # static: v = 0 everywhere


def residual(m, ctx, U, lam, need_grad=True):
    """R (B, 2M) on all DOFs and g (B, P) for displacement batch U (B, 2M), multipliers
    lam (P,) in N/mm^2.  Returns also gradV (B, P, 2M).  A driven DOF's entries of U
    are its prescribed value; its velocity is ctx.vd and its acceleration 0."""
    Vel = ctx.cv * U + ctx.v0[None]
    if ctx.vd is not None:
        Vel[:, ctx.drv] = ctx.vd[None]
    N, n = bar_forces(m, U, Vel, ctx.act, ctx.fv_on)
    R = internal_force(m, N, n) - ctx.F[None]
    if ctx.use_mass:
        Acc = ctx.ca * U + ctx.a0[None]
        if ctx.vd is not None:
            Acc[:, ctx.drv] = 0.0
        R = R + m.mass[None] * Acc
    V, _, gV = panel_geometry(m, U, grad=True)
    if m.P:
        R = R + np.einsum("p,Bpk->Bk", lam, gV)
        g = V / m.V0[None] - 1.0
    else:
        g = np.zeros((U.shape[0], 0))
    return R, g, gV


def solve_step(m, ctx, u_guess, lam_guess, log=None):
    nf, P = m.nf, m.P
    fi = m.freeidx
    tolR = RTOL * m.Fscale
    h = FD_REL * m.Lscale
    u = u_guess.copy()
    lam = lam_guess.copy()
    hist = []
    polished = False
    best = None
    for it in range(MAX_IT + 1):
        R, g, gV = residual(m, ctx, u[None], lam)
        rn = float(np.abs(R[0, fi]).max()) if nf else 0.0
        gn = float(np.abs(g[0]).max()) if P else 0.0
        hist.append((rn, gn))
        if rn <= tolR and gn <= GTOL:
            if polished or it == MAX_IT:
                return u, lam, rn, gn, hist
            polished = True        # converged: one more Newton step to reach round-off
            best = (u, lam, rn, gn, list(hist))
        elif polished:
            return best
        if it == MAX_IT:
            break
        # Jacobian: central differences in u (free DOFs), exact in lambda (linear)
        J = fd_jacobian(m, ctx, u, lam, gV, h)
        rhs = -np.concatenate([R[0, fi], g[0] * m.V0])
        try:
            dz = np.linalg.solve(J, rhs)
        except np.linalg.LinAlgError:
            raise RuntimeError("singular Jacobian (is the structure a mechanism?)")
        # plain Newton; halve the step if the scaled residual grows a lot
        merit0 = max(rn / m.Fscale, gn)
        step = 1.0
        for _ in range(30):
            un = u.copy()
            un[fi] += step * dz[:nf]
            ln = lam + step * dz[nf:]
            Rn, gn_, _ = residual(m, ctx, un[None], ln)
            mer = max(float(np.abs(Rn[0, fi]).max()) / m.Fscale if nf else 0.0,
                      float(np.abs(gn_[0]).max()) if P else 0.0)
            if np.isfinite(mer) and (mer <= 2.0 * merit0 or merit0 < 1e-9):
                break
            step *= 0.5
        u, lam = un, ln
    raise RuntimeError("Newton did not converge in %d iterations: history %s"
                       % (MAX_IT, ", ".join("%.3g/%.3g" % hh for hh in hist[-8:])))


LS_MAX_IT = 200      # iteration cap of the line-search Newton
LS_C = 1e-4          # Armijo constant
LS_MIN = 1e-12       # smallest step length tried
LS_MEMORY = 10       # non-monotone: compare with the largest of the last 10 merits


def fd_jacobian(m, ctx, u, lam, gV, h):
    """[dR/du_f, dR/dlam; V0 dg/du_f, 0] with central differences in u."""
    nf, P, fi = m.nf, m.P, m.freeidx
    Ub = np.repeat(u[None], 2 * nf, axis=0)
    Ub[np.arange(nf), fi] += h
    Ub[nf + np.arange(nf), fi] -= h
    Rb, gb, _ = residual(m, ctx, Ub, lam)
    J = np.zeros((nf + P, nf + P))
    J[:nf, :nf] = ((Rb[:nf] - Rb[nf:]) / (2 * h))[:, fi].T
    if P:
        J[nf:, :nf] = ((gb[:nf] - gb[nf:]) / (2 * h)).T * m.V0[:, None]
        J[:nf, nf:] = gV[0][:, fi].T
    return J


def solve_step_ls(m, ctx, u_guess, lam_guess, log=None):
    """Newton's method globalised by an Armijo backtracking line search on the
    merit phi = |r|^2 / 2 of the scaled residual r = [R_free / F_scale; g].
    The Newton direction dz solves J dz = -[R; V0 g]; for the exact J it is a
    descent direction of phi with phi'(0) = -2 phi.  A step length alpha is
    accepted when phi(alpha) <= phi_ref - 2 c alpha phi(0), where phi_ref is the
    largest merit of the last LS_MEMORY iterates (the non-monotone rule of
    Grippo, Lampariello and Lucidi, 1986: a monotone rule crawls along the
    curved valley of a soft structure's first step in steps of 1/300);
    otherwise alpha is cut (by the minimiser of the quadratic through phi(0),
    phi'(0) and phi(alpha), kept within [alpha/10, alpha/2]).  Converged as
    solve_step, and then one full Newton step more to reach round-off."""
    nf, P = m.nf, m.P
    fi = m.freeidx
    tolR = RTOL * m.Fscale
    h = FD_REL * m.Lscale
    u = u_guess.copy()
    lam = lam_guess.copy()

    def merit(u, lam):
        R, g, gV = residual(m, ctx, u[None], lam)
        rn = float(np.abs(R[0, fi]).max()) if nf else 0.0
        gn = float(np.abs(g[0]).max()) if P else 0.0
        r = np.concatenate([R[0, fi] / m.Fscale, g[0]])
        phi = 0.5 * float(r @ r)
        return R, g, gV, rn, gn, phi

    R, g, gV, rn, gn, phi = merit(u, lam)
    phis = [phi]
    hist = []
    polished = False
    best = None
    cuts = 0
    for it in range(LS_MAX_IT + 1):
        hist.append((rn, gn))
        ok = rn <= tolR and gn <= GTOL
        if ok:
            if polished or it == LS_MAX_IT:
                return u, lam, rn, gn, hist
            polished = True
            best = (u, lam, rn, gn, list(hist))
        elif polished:
            return best
        if it == LS_MAX_IT or not np.isfinite(phi):
            break
        J = fd_jacobian(m, ctx, u, lam, gV, h)
        rhs = -np.concatenate([R[0, fi], g[0] * m.V0])
        try:
            dz = np.linalg.solve(J, rhs)
        except np.linalg.LinAlgError:
            raise RuntimeError("singular Jacobian (is the structure a mechanism?)")
        if polished:                  # the polishing step is a full Newton step
            un = u.copy(); un[fi] += dz[:nf]
            ln = lam + dz[nf:]
            R, g, gV, rn, gn, phi = merit(un, ln)
            u, lam = un, ln
            continue
        alpha = 1.0
        tried = None
        phi_ref = max(phis[-LS_MEMORY:])
        while True:
            un = u.copy(); un[fi] += alpha * dz[:nf]
            ln = lam + alpha * dz[nf:]
            Rn, gn_, gVn, rnn, gnn, phin = merit(un, ln)
            if np.isfinite(phin) and (tried is None or phin < tried[5]):
                tried = (Rn, gn_, gVn, rnn, gnn, phin, un, ln)
            if np.isfinite(phin) and phin <= phi_ref - 2.0 * LS_C * alpha * phi:
                tried = (Rn, gn_, gVn, rnn, gnn, phin, un, ln)
                break
            if alpha < LS_MIN:
                break
            cuts += 1
            if np.isfinite(phin):
                den = phin - phi + 2.0 * alpha * phi
                a_q = alpha * alpha * phi / den if den > 0 else 0.5 * alpha
                alpha = min(0.5 * alpha, max(0.1 * alpha, a_q))
            else:
                alpha *= 0.1
        if tried is None or not tried[5] < phi_ref:
            # no decrease along dz (a kink of a law or a poor FD column): stop
            break
        R, g, gV, rn, gn, phi, u, lam = tried
        phis.append(phi)
        if log:
            log.write("    ls it %d alpha %.3g phi %.3e\n" % (it, alpha, phi))
    raise RuntimeError("line-search Newton did not converge (%d iterations, %d cuts): "
                       "history %s" % (len(hist) - 1, cuts,
                                       ", ".join("%.3g/%.3g" % hh for hh in hist[-8:])))


# ---------------------------------------------------------------------------
# Output
# ---------------------------------------------------------------------------

def tendon_bar(m):
    """The tendon bar (type 3) ending at the insertion node, when exactly one does."""
    t = np.nonzero((m.bt == 3) & ((m.bi == m.ins) | (m.bj == m.ins)))[0]
    return int(t[0]) if len(t) == 1 else None


def header(m):
    cols = ["t", "activation", "muscle_length", "muscle_force"]
    for k in range(1, m.M + 1):
        cols += ["u%dx" % k, "u%dy" % k]
    for q in range(1, m.P + 1):
        cols += ["alpha%d" % q, "lambda%d" % q, "volume%d" % q]
    cols += ["force%d" % b for b in range(1, m.nb + 1)]
    cols += ["residual", "constraint"]
    if m.extended:
        # the contract's columns, in its order
        if m.dyn:
            cols += ["excitation"]
        cols += ["reaction%d%s" % (d // 2 + 1, "xy"[d % 2]) for d in m.drv]
        if m.fib.any():
            cols += ["fibre_length", "fibre_velocity",
                     "fibre_length_norm", "fibre_velocity_norm"]
        if tendon_bar(m) is not None:
            cols += ["tendon_force", "tendon_length", "tendon_strain"]
        cols += ["length%d" % b for b in range(1, m.nb + 1)]
        cols += ["velocity%d" % b for b in range(1, m.nb + 1)]
    if m.params["max_isometric_force"] is not None:
        cols += ["force_norm"]
    return cols


def output_row(m, t, act, u, v, lam, fv_on, rn, gn, k=0):
    N, n = bar_forces(m, u[None], v[None], act, fv_on)
    fint = internal_force(m, N, n)[0]
    V, sb, gV = panel_geometry(m, u[None], grad=True)
    if m.P:
        fint = fint + np.einsum("p,pk->k", lam, gV[0])
    mf = m.sign * fint[2 * m.ins]
    x = m.X + u.reshape(m.M, 2)
    ml = (x[m.ins, 0] - x[m.orig, 0]) / m.Lm0
    vals = [t, act, ml, mf] + list(u)
    for q in range(m.P):
        s = min(1.0, max(-1.0, float(sb[0, q])))
        vals += [math.degrees(math.asin(s)), lam[q], V[0, q] / m.V0[q]]
    vals += list(N[0])
    vals += [rn, gn]
    if m.extended:
        if m.dyn:
            vals += [m.exc[k]]
        F = m.F if m.Fk is None else m.Fk[k]
        vals += list(fint[m.drv] - F[m.drv])          # reactions
        l, e, nb = bar_state(m, u[None])
        l, e, nb = l[0], e[0], nb[0]
        vn = v.reshape(m.M, 2)
        rate = (nb * (vn[m.bj] - vn[m.bi])).sum(axis=1)
        f = m.fib
        if f.any():
            vals += [float(l[f].mean()), float(rate[f].mean()),
                     float((l[f] / m.lopt[f]).mean()),
                     float((rate[f] / m.vmaxb[f]).mean())]
        tb = tendon_bar(m)
        if tb is not None:
            vals += [N[0, tb], l[tb], e[tb] / m.l0[tb]]
        vals += list(l) + list(rate)
    if m.params["max_isometric_force"] is not None:
        vals += [mf / m.params["max_isometric_force"]]
    return vals


def solve(m, ctx, u, lam, log, line_search):
    """A step's solution.  With line_search, the line-search Newton
    (solve_step_ls).  Otherwise plain Newton (solve_step), and the line-search
    Newton from the same start when plain Newton fails.  Returns also whether
    the line search solved it."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        first = None
        if not line_search:
            try:
                return solve_step(m, ctx, u, lam, log) + (False,)
            except RuntimeError as exc:
                first = str(exc)
                if log:
                    log.write("  plain Newton failed (%s); line search\n" % first)
        try:
            return solve_step_ls(m, ctx, u, lam, log) + (True,)
        except RuntimeError as exc:
            raise RuntimeError("%s%s" % (exc, "" if first is None else
                                         "; plain Newton: " + first))


def run(m, out, log=None, solver="auto"):
    """Runs the model, writing the CSV to out.  solver: "line-search" solves
    every step with the line-search Newton; "plain" with plain Newton (the
    line search only where it fails); "auto" is line-search for a model that
    uses the round's features (m.new_features: driven DOFs, bdf2, new keys)
    and plain for the others, whose golden files plain Newton made."""
    p = m.params
    mode = p["integrator"]
    fv_on = p["velocity_dependence"] == "on" and mode != "static"
    dt = p["dt"]
    ndof = 2 * m.M
    u = np.zeros(ndof); v = np.zeros(ndof); acc = np.zeros(ndof)
    uprev = vprev = None                  # bdf2's state at t - dt
    lam = np.zeros(m.P)
    drv = m.drv
    out.write(",".join(header(m)) + "\n")

    def emit(vals):
        # (+ 0.0 turns a negative zero into 0)
        out.write(",".join("%.12g" % (float(x) + 0.0) for x in vals) + "\n")

    a_prev = m.act[0]
    emit(output_row(m, p["start_time"], a_prev, u, v, lam, fv_on, 0.0, 0.0, 0))
    stats = {"iters": [], "hist": [], "gcommit": [], "ls": 0, "warned": None}
    fixed = m.fixed
    if solver == "auto":
        solver = "line-search" if m.new_features else "plain"
    line_search = solver == "line-search"
    ratio = p["theta"] if mode == "wilson" else 1.0   # tau / dt of the solve point
    for k in range(1, m.nsteps + 1):
        a_new = m.act[k]
        t_new = m.tk[k]
        if mode == "wilson":
            act = a_prev + p["theta"] * (a_new - a_prev)
        else:
            act = a_new
        F = None
        if m.Fk is not None:
            F = m.Fk[k] if ratio == 1.0 else m.Fk[k - 1] + ratio * (m.Fk[k] - m.Fk[k - 1])
        vd = None
        ug = u
        if m.nd:
            s = (m.ud[k] - m.ud[k - 1]) / dt
            vd = s
            ug = u.copy()
            ug[drv] = m.ud[k] if ratio == 1.0 else m.ud[k - 1] + ratio * (m.ud[k] - m.ud[k - 1])
        ctx = StepContext(m, mode, u, v, acc, act, fv_on, F=F, vd=vd,
                          uprev=uprev, vprev=vprev)
        us, lam, rn, gn, hist, used_ls = solve(m, ctx, ug, lam, log, line_search)
        stats["iters"].append(len(hist) - 1)
        stats["hist"].append(hist)
        stats["ls"] += used_ls
        if mode == "wilson":
            th = p["theta"]
            a_th = ctx.ca * us + ctx.a0
            a_n = acc + (a_th - acc) / th
            u_n = u + dt * v + dt * dt / 6.0 * (a_n + 2.0 * acc)
            v_n = v + 0.5 * dt * (a_n + acc)
        elif mode in ("newmark", "bdf2"):
            a_n = ctx.ca * us + ctx.a0
            v_n = ctx.cv * us + ctx.v0
            u_n = us
        elif mode == "velocity":
            u_n = us
            v_n = (us - u) / dt
            a_n = np.zeros(ndof)
        else:
            u_n = us
            v_n = np.zeros(ndof)
            a_n = np.zeros(ndof)
        u_n[fixed] = 0.0; v_n[fixed] = 0.0; a_n[fixed] = 0.0
        if m.nd:
            u_n[drv] = m.ud[k]
            v_n[drv] = ctx.vd
            a_n[drv] = 0.0
        if mode == "bdf2":
            uprev, vprev = u, v
        u, v, acc = u_n, v_n, a_n
        row = output_row(m, t_new, a_new, u, v, lam, fv_on, rn, gn, k)
        if m.P:
            V, _, _ = panel_geometry(m, u[None])
            gc = float(np.abs(V[0] / m.V0 - 1.0).max())
            stats["gcommit"].append(gc)
            if gc > 1e-3 and stats["warned"] is None:
                stats["warned"] = t_new
                sys.stderr.write("dmm_ref: %s: committed |V/V0 - 1| = %.3g exceeds 1e-3, "
                                 "first at t = %.9g\n" % (m.dir, gc, t_new))
        emit(row)
        if log:
            log.write("step %d t=%.4g act=%.4g iters=%d%s |R|=%.3g |g|=%.3g  hist=%s\n"
                      % (k, t_new, act, len(hist) - 1, " (line search)" if used_ls else "",
                         rn, gn, " ".join("%.1e/%.1e" % hh for hh in hist)))
        a_prev = a_new
    return stats


def main(argv=None):
    ap = argparse.ArgumentParser(prog="dmm_ref.py",
                                 description="double-precision DMM reference")
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a model directory, write CSV")
    r.add_argument("model_dir")
    r.add_argument("-o", dest="output", default=None, help="output CSV (default stdout)")
    r.add_argument("--set", dest="sets", action="append", default=[],
                   metavar="key=value", help="override a PARAMS.DAT key")
    r.add_argument("-v", "--verbose", action="store_true",
                   help="per-step Newton history on stderr")
    r.add_argument("--stats", action="store_true",
                   help="summary (iterations, committed volume error) on stderr")
    r.add_argument("--solver", choices=("auto", "plain", "line-search"), default="auto",
                   help="Newton globalisation: line-search (every step), plain (plain "
                        "Newton, the line search where it fails) or auto (default: "
                        "line-search for models that use driven DOFs, bdf2 or the new "
                        "keys, plain for the others)")
    r.add_argument("--all-columns", action="store_true",
                   help="write the extra columns of the contract also for a model "
                        "that uses none of its features")
    args = ap.parse_args(argv)
    try:
        m = read_model(args.model_dir, args.sets)
        m.extended = m.extended or args.all_columns
    except InputError as exc:
        sys.stderr.write("dmm_ref: %s\n" % exc)
        return 2
    log = sys.stderr if args.verbose else None
    try:
        if args.output:
            d = os.path.dirname(os.path.abspath(args.output))
            fd, tmp = tempfile.mkstemp(prefix=".dmm_ref.", dir=d)
            try:
                with os.fdopen(fd, "w", newline="\n") as fh:
                    stats = run(m, fh, log, args.solver)
                umask = os.umask(0)
                os.umask(umask)
                os.chmod(tmp, 0o666 & ~umask)
                os.replace(tmp, args.output)
            except BaseException:
                os.unlink(tmp)
                raise
        else:
            stats = run(m, sys.stdout, log, args.solver)
    except RuntimeError as exc:
        sys.stderr.write("dmm_ref: %s: %s\n" % (args.model_dir, exc))
        return 3
    if args.stats:
        it = stats["iters"]
        sys.stderr.write("dmm_ref: %s: %d steps, %d unknowns, Newton iterations "
                         "min/mean/max %d/%.2f/%d, %d step(s) by the line search, "
                         "max committed |V/V0-1| %.3g\n"
                         % (args.model_dir, len(it), m.nf + m.P,
                            min(it) if it else 0, (sum(it) / len(it)) if it else 0,
                            max(it) if it else 0, stats["ls"],
                            max(stats["gcommit"]) if stats["gcommit"] else 0.0))
    return 0


if __name__ == "__main__":
    sys.exit(main())
