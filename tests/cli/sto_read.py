#!/usr/bin/python3
"""Reads an OpenSim storage file (.sto) the way OpenSim's readers do, and
refuses what either of them would misread.  A test tool of
tests/cli/test_sto.sh (docs/file-formats.md, "OpenSim storage output").

usage: sto_read.py FILE.sto [--strict] [--json]

The grammars, from osimCommon (opensim-core, read for the rules):

1. DelimFileAdapter::extendRead (STOFileAdapter, delimiter tab):
   - header lines up to one matching  [ \\t]*endheader[ \\t]*  ;
   - a header line matching  [0-9][0-9.\\t -]+  is an error ("Missing end
     of header block");
   - a header line matching  (.*)=(.*)  with a non-empty key and value is a
     metadata key, whatever it is meant to be; DataType must be "double";
     version and OpenSimVersion are discarded; the other lines make up the
     "header" text;
   - then the label line (tab-separated, trimmed, empty labels dropped,
     blank lines skipped), whose first label must be "time";
   - then rows, tab-separated, as many values as labels, until a blank
     line or the end.
2. createSTOFileAdapterForReading: the header up to the first line that
   contains "endheader" anywhere; a key containing "DataType" names the
   data type (only "double" is ours).
3. Storage::parseHeaders (the version-1 reader, used when version <= 1 and
   nRows or nColumns is given): each trimmed, non-blank line's first
   token up to a space, tab or '=' is a key (name, nr, nRows, datarows, nc,
   nColumns, datacolumns, units, version, inDegrees, Angles, endheader, or
   a SIMM word); otherwise the first line is the name.  Then blank space,
   the label line split on spaces and tabs (a warning when their count is
   not nColumns), and exactly nRows rows of whitespace-separated numbers.

--strict adds what DMM's writer promises: every reader agrees on where the
header ends; the metadata keys are exactly nRows, nColumns, inDegrees
(version discarded), with nRows the number of rows and nColumns the
number of labels; the header text is the name line and '#' comments; the
labels are unique; every value is a finite number; the version-1 reader
reads the same table.

Prints "FILE:LINE: problem" and exits 1 on a violation; with --json prints
{"name", "meta", "header", "labels", "rows"} on success.
"""
import json
import math
import re
import sys

SIMM = {"#", "range", "Range", "wrap", "Wrap", "WRAP", "event", "enforce_loops",
        "enforce_constraints", "calc_derivatives"}
DATA_LINE = re.compile(r"[0-9][0-9.\t -]+")
END_HEADER = re.compile(r"[ \t]*endheader[ \t]*")
KEY_VALUE = re.compile(r"(.*)=(.*)")


class Refused(Exception):
    def __init__(self, line, what):
        Exception.__init__(self, what)
        self.line = line


def number(tok, line):
    try:
        v = float(tok)
    except ValueError:
        raise Refused(line, "not a number: %r" % tok)
    if not math.isfinite(v):
        raise Refused(line, "not finite: %r" % tok)
    return v


def delim_reader(lines):
    """DelimFileAdapter::extendRead with the tab delimiter."""
    meta, header = {}, []
    k = 0
    while True:
        if k == len(lines):
            raise Refused(k, "no endheader line")
        line = lines[k]
        k += 1
        if END_HEADER.fullmatch(line):
            break
        if DATA_LINE.fullmatch(line):
            raise Refused(k, "a header line that reads as data: "
                             "'Missing end of header block'")
        m = KEY_VALUE.fullmatch(line)
        if m:
            key, value = m.group(1), m.group(2).strip()
            if key != "" and value != "":
                tk = key.strip()
                if tk == "DataType":
                    if value != "double":
                        raise Refused(k, "DataType=%s, not double" % value)
                elif tk in ("version", "OpenSimVersion"):
                    pass
                else:
                    meta[key] = (value, k)
                continue
        header.append(line)
    end = k
    labels = []
    while not labels:
        if k == len(lines):
            raise Refused(k, "no label line after endheader")
        labels = [t.strip() for t in lines[k].split("\t")]
        labels = [t for t in labels if t != ""]
        k += 1
    if labels[0] != "time":
        raise Refused(k, "the first label is %r, not 'time'" % labels[0])
    rows = []
    while k < len(lines):
        toks = [t.strip() for t in lines[k].split("\t")]
        if lines[k] == "" or toks == [""]:
            break                       # getNextLine: no tokens ends the table
        k += 1
        if len(toks) != len(labels):
            raise Refused(k, "%d values, %d labels" % (len(toks), len(labels)))
        rows.append((k, toks))
    trailing = [i + 1 for i in range(k, len(lines)) if lines[i].strip() != ""]
    return meta, header, end, labels, rows, trailing


def datatype_scan(lines):
    """createSTOFileAdapterForReading: where it stops, and the DataType."""
    for k, line in enumerate(lines, 1):
        if "endheader" in line:
            return k, None
        m = KEY_VALUE.fullmatch(line)
        if m and m.group(1) and m.group(2) and "DataType" in m.group(1):
            return k, (m.group(2), k)
    return len(lines), None


def storage_reader(lines):
    """Storage::parseHeaders, then the version-1 table reader."""
    info = {"name": None, "nr": 0, "nc": 0, "version": 0, "inDegrees": None}
    first = True
    k = 0
    while True:
        if k == len(lines):
            raise Refused(k, "Storage: no endheader")
        line = lines[k].strip(" \t")
        k += 1
        if line == "":
            continue
        cut = re.search(r"[ \t=]", line)
        key = line if cut is None else line[:cut.start()]
        rest = "" if cut is None else line[cut.start():].lstrip(" \t=")
        if key == "name":
            info["name"] = rest
        elif key in ("nr", "nRows", "datarows"):
            info["nr"] = int(re.match(r"[+-]?\d*", rest).group(0) or 0)
        elif key in ("nc", "nColumns", "datacolumns"):
            info["nc"] = int(re.match(r"[+-]?\d*", rest).group(0) or 0)
        elif key in SIMM or key == "units":
            pass
        elif key == "version":
            info["version"] = int(re.match(r"[+-]?\d*", rest).group(0) or 0)
        elif key == "inDegrees":
            info["inDegrees"] = rest.lower() in ("yes", "y")
        elif key == "Angles" and info["version"] == 0:
            pass
        elif key == "endheader":
            break
        elif first:
            info["name"] = line
        first = False
    info["end"] = k
    if info["version"] > 1 or (info["nr"] < 1 and info["nc"] < 1):
        return info, None, None
    # the version-1 reader: blank space, labels, nr rows of numbers
    rest_lines = lines[k:]
    while rest_lines and rest_lines[0].strip(" \t") == "":
        rest_lines = rest_lines[1:]
        k += 1
    if not rest_lines:
        raise Refused(k, "Storage: no label line")
    labels = rest_lines[0].split()
    words = " ".join(rest_lines[1:]).split()
    ny = info["nc"] - 1
    need = info["nr"] * (ny + 1)
    if len(words) < need:
        raise Refused(len(lines), "Storage: %d numbers for nRows=%d x nColumns=%d"
                      % (len(words), info["nr"], info["nc"]))
    return info, labels, words[:need] if len(words) == need else words


def read(path, strict):
    with open(path, "rb") as f:
        raw = f.read()
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError:
        raise Refused(0, "not ASCII")
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    lines = [l[:-1] if l.endswith("\r") else l for l in lines]
    meta, header, end, labels, rows, trailing = delim_reader(lines)
    scan_end, dtype = datatype_scan(lines)
    if dtype is not None and dtype[0] != "double":
        raise Refused(dtype[1], "DataType %s" % dtype[0])
    info, s_labels, s_words = storage_reader(lines)
    out = {"meta": {k.strip(): v for k, (v, _) in meta.items()}, "header": header,
           "labels": labels, "name": info["name"]}
    values = []
    for line, toks in rows:
        values.append([number(t, line) for t in toks])
    out["rows"] = values
    if not strict:
        return out
    # the readers agree on where the header ends
    if scan_end != end or info["end"] != end:
        raise Refused(min(scan_end, info["end"], end),
                      "the readers end the header at different lines "
                      "(DelimFileAdapter %d, DataType scan %d, Storage %d)"
                      % (end, scan_end, info["end"]))
    if trailing:
        raise Refused(trailing[0], "a row after a blank line (OpenSim stops at it)")
    keys = sorted(k for k in meta)
    if keys != ["inDegrees", "nColumns", "nRows"]:
        extra = [k for k in keys if k not in ("inDegrees", "nColumns", "nRows")]
        line = meta[extra[0]][1] if extra else end
        raise Refused(line, "metadata keys %s, expected exactly inDegrees, nColumns, "
                            "nRows%s" % (keys, " (a stray key: %r)" % extra[0]
                                          if extra else ""))
    if meta["nRows"][0] != str(len(rows)):
        raise Refused(meta["nRows"][1], "nRows=%s, %d rows" % (meta["nRows"][0], len(rows)))
    if meta["nColumns"][0] != str(len(labels)):
        raise Refused(meta["nColumns"][1],
                      "nColumns=%s, %d labels" % (meta["nColumns"][0], len(labels)))
    if meta["inDegrees"][0] not in ("yes", "no"):
        raise Refused(meta["inDegrees"][1], "inDegrees=%s" % meta["inDegrees"][0])
    if not header or header[0].startswith("#"):
        raise Refused(1, "no name line")
    for i, h in enumerate(header[1:], 2):
        if not h.startswith("#"):
            raise Refused(i, "a header line that is neither the name, a key nor a "
                             "'#' comment: %r" % h)
    if header[0] != info["name"]:
        raise Refused(1, "Storage reads the name %r, DelimFileAdapter %r"
                      % (info["name"], header[0]))
    if len(set(labels)) != len(labels):
        dup = [l for l in labels if labels.count(l) > 1][0]
        raise Refused(end + 1, "label %r twice" % dup)
    if s_labels is None:
        raise Refused(end, "the version-1 reader is not used (version, nRows, nColumns)")
    if s_labels != labels:
        raise Refused(end + 1, "Storage reads other labels")
    flat = [t for _, toks in rows for t in toks]
    if s_words != flat:
        raise Refused(end + 2, "Storage reads other values (%d numbers, %d written)"
                      % (len(s_words), len(flat)))
    return out


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        sys.stderr.write(__doc__)
        return 2
    try:
        out = read(args[0], "--strict" in argv)
    except Refused as e:
        sys.stderr.write("%s:%d: %s\n" % (args[0], e.line, e))
        return 1
    if "--json" in argv:
        json.dump(out, sys.stdout)
        sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
