#!/usr/bin/python3
"""Conditioning check of a model for a single-precision implementation.

    /usr/bin/python3 tools/ref/perturb.py MODEL_DIR [--eps 6e-8] [--runs 3] [--set key=value]...

Runs the reference (tools/ref/dmm_ref.py) on the model as it is and then
--runs times with every real input (node coordinates, diameters, depths,
loads, load-file and motion-file values) multiplied by (1 + d), d drawn
uniformly from [-eps, eps] (eps = 6e-8: float rounding), and prints, for the
worst column, max|a - b| / max|a| over all rows and runs.  A model whose
outputs move by much more than eps times a modest factor is ill-conditioned:
single precision cannot be compared with the reference at 1e-4 on it.  The
`residual` and `constraint` columns (solver noise) are left out.
"""

import argparse
import io
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dmm_ref  # noqa: E402


def table(m):
    buf = io.StringIO()
    dmm_ref.run(m, buf)
    lines = buf.getvalue().splitlines()
    head = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    return head, data


def main(argv=None):
    ap = argparse.ArgumentParser(prog="perturb.py")
    ap.add_argument("model_dir")
    ap.add_argument("--eps", type=float, default=6e-8)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    m = dmm_ref.read_model(args.model_dir, args.sets)
    head, base = table(m)
    keep = [i for i, h in enumerate(head) if h not in ("residual", "constraint")]
    scale = np.abs(base).max(axis=0)
    worst = np.zeros(len(head))
    for _ in range(args.runs):
        q = dmm_ref.read_model(args.model_dir, args.sets)
        f = lambda a: a * (1.0 + rng.uniform(-args.eps, args.eps, np.shape(a)))
        q.X = f(q.X); q.bD = f(q.bD); q.bh = f(q.bh); q.F = f(q.F)
        q.ud = f(q.ud)
        if q.Fk is not None:
            q.Fk = f(q.Fk)
        Lopt = abs(q.Lm0) / q.lam0
        q.Lm0 = q.X[q.ins, 0] - q.X[q.orig, 0]
        q.lam0 = abs(q.Lm0) / Lopt
        dmm_ref.setup(q)
        _, data = table(q)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.abs(data - base).max(axis=0) / np.where(scale > 1e-12, scale, 1.0)
        worst = np.maximum(worst, rel)
    i = max(keep, key=lambda c: worst[c])
    print("perturb: %s: inputs x (1 +- %.1e): worst column %s moves %.2e of its max "
          "(%.1f x eps); next: %s"
          % (args.model_dir, args.eps, head[i], worst[i], worst[i] / args.eps,
             ", ".join("%s %.1e" % (head[c], worst[c]) for c in
                       sorted(keep, key=lambda c: -worst[c])[1:4])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
