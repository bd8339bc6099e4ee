#!/usr/bin/python3
"""The SI .sto of `dmm run --format sto --units si` against the CSV of the
same run: read with tests/cli/sto_read.py's strict grammar, then every
label and value checked (a test tool of tests/cli/test_sto.sh).

usage: sto_si_check.py RUN.sto RUN.csv NAME L_M0 F0

L_M0 is the reference origin-insertion distance (mm, as `dmm check`
prints it), F0 the max_isometric_force given (0: none).  A value must be
the CSV's, scaled to SI, in single precision (the model computes in float
and the .sto prints each float exactly); the length within 1e-6 of
muscle_length x |L_m0| (L_m0 is printed with 6 digits); the normalised
force, the mean pennation and its cosine within an ulp.  Prints "ok", or
the first difference and exits 1.
"""
import csv
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sto_read  # noqa: E402


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def main(argv):
    sto, csvfile, name, lm0, f0 = argv[1], argv[2], argv[3], float(argv[4]), float(argv[5])
    try:
        t = sto_read.read(sto, True)
    except sto_read.Refused as e:
        print("%s:%d: %s" % (sto, e.line, e))
        return 1
    rows = list(csv.reader(open(csvfile)))
    head = rows[0]
    col = {h: i for i, h in enumerate(head)}
    want = ["excitation", "activation", "length", "tendon_force"]
    if f0 > 0:
        want += ["normalized_tendon_force"]
    if "fibre_length" in col:
        want += ["fiber_length", "normalized_fiber_length", "fiber_velocity",
                 "normalized_fiber_velocity"]
    if "alpha1" in col:
        want += ["pennation_angle", "cos_pennation_angle"]
    if "tendon_length" in col:
        want += ["tendon_length", "tendon_strain"]
    labels = ["time"] + ["%s|%s" % (name, w) for w in want]
    if t["labels"] != labels:
        print("labels %s, expected %s" % (t["labels"], labels))
        return 1
    if t["meta"]["inDegrees"] != "no":
        print("inDegrees=%s" % t["meta"]["inDegrees"])
        return 1
    if t["header"][0] not in (name, "dmm " + name):
        print("name line %r" % t["header"][0])
        return 1
    if len(t["rows"]) != len(rows) - 1:
        print("%d rows, the CSV has %d" % (len(t["rows"]), len(rows) - 1))
        return 1
    panels = [h for h in head if h.startswith("alpha")]
    for r, c in zip(t["rows"], rows[1:]):
        v = dict(zip(t["labels"], r))

        def g(h):
            return f32(float(c[col[h]]))

        def same(label, x, tol=0.0):
            y = f32(v["%s|%s" % (name, label)])
            if abs(y - f32(x)) > tol * abs(x):
                raise AssertionError("t = %s: %s|%s = %r, expected %r"
                                     % (c[0], name, label, y, f32(x)))

        try:
            if f32(r[0]) != g("t"):
                raise AssertionError("time %r, the CSV's %r" % (r[0], g("t")))
            same("excitation", g("excitation") if "excitation" in col else g("activation"))
            same("activation", g("activation"))
            same("length", g("muscle_length") * abs(lm0) / 1000.0, 1e-6)
            same("tendon_force", g("muscle_force"))
            if f0 > 0:
                same("normalized_tendon_force", f32(g("muscle_force")) / f32(f0), 1.2e-7)
            if "fibre_length" in col:
                same("fiber_length", g("fibre_length") / 1000.0)
                same("normalized_fiber_length", g("fibre_length_norm"))
                same("fiber_velocity", g("fibre_velocity") / 1000.0)
                same("normalized_fiber_velocity", g("fibre_velocity_norm"))
            if panels:
                pen = sum(abs(g(h)) for h in panels) / len(panels) * (math.pi / 180.0)
                same("pennation_angle", pen, 1.2e-7)
                same("cos_pennation_angle", math.cos(pen), 1.2e-7)
            if "tendon_length" in col:
                same("tendon_length", g("tendon_length") / 1000.0)
                same("tendon_strain", g("tendon_strain"))
        except AssertionError as e:
            print(e)
            return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
