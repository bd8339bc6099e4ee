#!/usr/bin/python3
"""Compares two DMM CSV files column by column.

    python3 tools/ref/csvdiff.py A.csv B.csv [--tol 1e-3] [--ignore col,col]
                                 [--tiny 1e-12] [--abs 1e-9] [--all] [--no-default-ignore]

A is the reference (e.g. a golden file), B the file under test.  Columns are
matched by header name; every column of A must be in B (B may have more), and
the row counts must be equal.  For each column c (except the ignored ones;
`residual` and `constraint` are ignored by default, they measure solver noise)
the test is (--ignore adds columns to the ignored ones; --no-default-ignore
compares residual and constraint too)

    max_rows |a - b| <= tol * max_rows |a|        if max_rows |a| >= tiny
    max_rows |a - b| <= abs                       otherwise (a column that is ~0)

The worst column (largest error / allowed) is printed with its error; with
--all every column is listed.  Exit status 0 when all columns are within
tolerance, 1 otherwise (also on a missing column, a row count mismatch or an
unreadable file).
"""

import argparse
import csv
import math
import sys

DEFAULT_IGNORE = ("residual", "constraint")


def load(path):
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and any(x.strip() for x in r)]
    if not rows:
        raise ValueError("%s: empty file" % path)
    head = [h.strip() for h in rows[0]]
    if len(set(head)) != len(head):
        raise ValueError("%s: duplicate column names" % path)
    cols = {h: [] for h in head}
    for no, r in enumerate(rows[1:], 2):
        if len(r) != len(head):
            raise ValueError("%s:%d: %d fields, header has %d" % (path, no, len(r), len(head)))
        for h, x in zip(head, r):
            try:
                cols[h].append(float(x))
            except ValueError:
                raise ValueError("%s:%d: column %s: not a number: %r" % (path, no, h, x))
    return head, cols, len(rows) - 1


def main(argv=None):
    ap = argparse.ArgumentParser(prog="csvdiff.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("a", help="reference CSV (golden)")
    ap.add_argument("b", help="CSV under test")
    ap.add_argument("--tol", type=float, default=1e-3,
                    help="relative tolerance, per column, of the column's max |a| (1e-3)")
    ap.add_argument("--ignore", action="append", default=[],
                    help="comma-separated columns not compared, in addition to "
                         "residual,constraint (repeatable)")
    ap.add_argument("--no-default-ignore", action="store_true",
                    help="compare residual and constraint too")
    ap.add_argument("--tiny", type=float, default=1e-12,
                    help="a column with max |a| below this is compared absolutely (1e-12)")
    ap.add_argument("--abs", dest="abstol", type=float, default=1e-9,
                    help="absolute tolerance of such ~0 columns (1e-9)")
    ap.add_argument("--all", action="store_true", help="print every column")
    args = ap.parse_args(argv)
    ignore = set() if args.no_default_ignore else set(DEFAULT_IGNORE)
    for item in args.ignore:
        ignore.update(c.strip() for c in item.split(",") if c.strip())
    try:
        ha, ca, na = load(args.a)
        hb, cb, nb = load(args.b)
    except (OSError, ValueError) as exc:
        print("csvdiff: %s" % exc)
        return 1
    missing = [h for h in ha if h not in cb and h not in ignore]
    if missing:
        print("csvdiff: columns of %s missing in %s: %s" % (args.a, args.b, ", ".join(missing)))
        return 1
    if na != nb:
        print("csvdiff: row counts differ: %s has %d, %s has %d" % (args.a, na, args.b, nb))
        return 1
    worst = None
    bad = []
    report = []
    for h in ha:
        if h in ignore:
            continue
        a, b = ca[h], cb[h]
        amax = max((abs(x) for x in a), default=0.0)
        err, row = 0.0, 0
        for i, (x, y) in enumerate(zip(a, b)):
            d = abs(x - y)
            if not math.isfinite(y) or not math.isfinite(d):
                d = math.inf
            if d > err:
                err, row = d, i
        allowed = args.tol * amax if amax >= args.tiny else args.abstol
        ratio = err / allowed if allowed > 0 else (0.0 if err == 0 else math.inf)
        rec = (ratio, h, err, allowed, amax, row)
        report.append(rec)
        if worst is None or ratio > worst[0]:
            worst = rec
        if ratio > 1.0:
            bad.append(rec)
    if args.all:
        for ratio, h, err, allowed, amax, row in report:
            print("  %-16s max|a-b| %.3e  allowed %.3e  (max|a| %.3e, row %d)%s"
                  % (h, err, allowed, amax, row + 1, "  FAIL" if ratio > 1 else ""))
    if worst is None:
        print("csvdiff: no columns compared")
        return 0
    ratio, h, err, allowed, amax, row = worst
    status = "FAIL" if bad else "ok"
    print("csvdiff: %s: worst column %s: max|a-b| = %.3e at data row %d, allowed %.3e "
          "(%.3g of allowed; max|a| = %.3e); %d of %d columns out of tolerance"
          % (status, h, err, row + 1, allowed, ratio, amax, len(bad), len(report)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
