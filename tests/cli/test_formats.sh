#!/bin/sh
# What SPEC.md section 8 allows must be accepted, and must not change the
# result: the appendix-B model written with CRLF line ends and a DOS EOF
# byte, lower-case names, NODES.DAT for N2.DAT, comments and blank lines,
# numbers spelled differently - every variant gives byte-identical CSV.
# Also: stdout equals -o FILE, the .sto format, and a failing run leaves
# no file behind.  Prints TAP.  usage: test_formats.sh BUILD_DIR
set -u
DMM="$1/dmm"
BASE="$(dirname "$0")/../../examples/appendix-b"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

copy() {
    rm -rf "${TMP:?}/$1"
    mkdir -p "$TMP/$1"
    cp "$BASE"/* "$TMP/$1/"
    echo "$TMP/$1"
}

"$DMM" run "$BASE" -o "$TMP/ref.csv" 2>"$TMP/err"
ok $? "the thesis appendix-B files run as printed"

same() {
    "$DMM" run "$TMP/$1" -o "$TMP/$1.csv" 2>"$TMP/err"
    rc=$?
    cmp -s "$TMP/ref.csv" "$TMP/$1.csv"
    r2=$?
    [ $rc -eq 0 ] && [ $r2 -eq 0 ]
    ok $? "$2"
    [ $rc -eq 0 ] || sed 's/^/# /' "$TMP/err"
}

m=$(copy crlf)
for f in "$m"/*; do
    sed 's/$/\r/' "$f" >"$f.x" && printf '\032' >>"$f.x" && mv "$f.x" "$f"
done
same crlf "CRLF line ends and a trailing DOS EOF byte give the same result"

m=$(copy padded-eof)
for f in "$m"/*; do
    printf '\032\n\032\032  \r\n' >>"$f"
done
same padded-eof "a DOS EOF byte followed by line ends, blanks and more of them (CP/M padding) gives the same result"

m=$(copy bom)
for f in "$m"/*; do
    printf '\357\273\277' >"$f.x" && cat "$f" >>"$f.x" && mv "$f.x" "$f"
done
same bom "a UTF-8 byte order mark at the start of every file gives the same result"

m=$(copy lower)
for f in "$m"/*; do
    mv "$f" "$(dirname "$f")/$(basename "$f" | tr 'A-Z' 'a-z')"
done
same lower "lower-case file names give the same result"

m=$(copy mixed)
mv "$m/N2.DAT" "$m/Nodes.Dat"
mv "$m/PARAMS.DAT" "$m/params.DAT"
same mixed "NODES.DAT (mixed case) in place of N2.DAT gives the same result"

m=$(copy comments)
{
    echo "# node   x        y       (thesis appendix B)"
    echo ""
    printf '1   0.0    0.0   # origin\n'
    printf '  2\t10.686\t 3.288\n\n'
    printf '3 19.728 -3.288\t\t\n'
    printf '4 30.414 0 # insertion\n'
} >"$m/N2.DAT"
printf '# type: 1 fibre, 2 sheath\n1.0 2 1.42e1 1 14.2\n1 3 0.1 2.0 14.20\n2 4 1e-1 2 14.2\n3 4 14.2 1 142e-1\n' >"$m/CONNECT.DAT"
printf 'INTEGRATOR = Wilson  # the default\nDt=0.025\nduration = 1.0\n\n  activation=1\n' >"$m/PARAMS.DAT"
same comments "comments, blank lines, spacing, spellings of numbers and key case give the same result"

m=$(copy whole)
printf '1. 2. 14.2 1. 14.2\n1 3 .1 +2 14.2\n2 4 .1 2.00 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
same whole "whole numbers written 1., +2 and 2.00 give the same result"

m=$(copy noforce)
rm "$m/FORCE.DAT"
same noforce "FORCE.DAT is optional (all zero)"

"$DMM" run "$BASE" >"$TMP/stdout.csv" 2>"$TMP/err"
cmp -s "$TMP/ref.csv" "$TMP/stdout.csv"
ok $? "without -o the CSV goes to stdout, identical"
"$DMM" run "$BASE" -o - >"$TMP/dash.csv" 2>"$TMP/err"
cmp -s "$TMP/ref.csv" "$TMP/dash.csv"
ok $? "-o - writes to stdout"

head -1 "$TMP/ref.csv" | grep -q '^t,activation,muscle_length,muscle_force,u1x,u1y,u2x,u2y,u3x,u3y,u4x,u4y,alpha1,lambda1,volume1,force1,force2,force3,force4,residual,constraint,fibre_length,fibre_velocity,fibre_length_norm,fibre_velocity_norm,length1,velocity1,length2,velocity2,length3,velocity3,length4,velocity4$'
ok $? "CSV header names the SPEC.md columns in order"
[ "$(wc -l <"$TMP/ref.csv")" -eq 42 ]
ok $? "41 rows: the initial state and 40 steps"

"$DMM" run "$BASE" --format sto -o "$TMP/r.sto" 2>"$TMP/err"
rc=$?
grep -q '^endheader$' "$TMP/r.sto" && grep -q '^nRows=41$' "$TMP/r.sto" &&
    grep -q '^nColumns=33$' "$TMP/r.sto" && grep -q '^inDegrees=yes$' "$TMP/r.sto" &&
    grep -q "^time	activation	muscle_length" "$TMP/r.sto"
r2=$?
sed '1,/^endheader$/d' "$TMP/r.sto" | tail -n +2 | tr '\t' ',' >"$TMP/sto.body"
tail -n +2 "$TMP/ref.csv" | cmp -s - "$TMP/sto.body"
r3=$?
[ $rc -eq 0 ] && [ $r2 -eq 0 ] && [ $r3 -eq 0 ]
ok $? "--format sto: OpenSim header, endheader, tab-separated, same numbers"

# A run that fails part-way (the insertion pulled far beyond what the
# muscle can hold, in the static case) exits 1 and leaves nothing.
m=$(copy fails)
printf '1 1 0\n1 2 0\n4 2 0\n' >"$m/SUPPORT.DAT"
printf '4 1 1e5\n' >"$m/FORCE.DAT"
printf 'integrator = static\ndt = 0.025\nduration = 1\n' >"$m/PARAMS.DAT"
"$DMM" run "$m" -o "$TMP/fails.csv" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc -eq 1 ] && [ ! -e "$TMP/fails.csv" ] && ! ls "$TMP"/fails.csv.tmp* >/dev/null 2>&1 &&
    [ ! -s "$TMP/out" ] && grep -q 'failed' "$TMP/err"
ok $? "a failing run exits 1, says which step failed, writes no file"
[ $rc -eq 1 ] || { echo "# rc=$rc"; sed 's/^/# /' "$TMP/err"; }

# A load on a fixed DOF is accepted (the thesis's FORCE.DAT lists every
# DOF, supports included) but carried by the support: the result is that
# of the model without it, and `dmm check` names it.
m=$(copy heldload)
printf '1 1 5\n2 2 0\n' >"$m/FORCE.DAT"
"$DMM" run "$m" -o "$TMP/heldload.csv" 2>"$TMP/err" &&
    cmp -s "$TMP/ref.csv" "$TMP/heldload.csv"
ok $? "a load on a fixed DOF leaves the result as without it"
"$DMM" check "$m" >"$TMP/check" 2>"$TMP/err" &&
    grep -q '^loads       0 on free DOFs (sum x 0 N, y 0 N); 1 on fixed DOFs, carried by their supports, not applied: node 1 x 5 N$' "$TMP/check"
ok $? "dmm check lists the load on a fixed DOF"
printf '2 1 3\n3 1 -1\n2 2 0.5\n' >"$m/FORCE.DAT"
"$DMM" check "$m" >"$TMP/check" 2>"$TMP/err" &&
    grep -q '^loads       3 on free DOFs (sum x 2 N, y 0.5 N)$' "$TMP/check"
ok $? "dmm check counts and sums the loads on free DOFs"

# dmm table: evenly spaced rows, first and last included, the numbers of
# the CSV rounded; a truss without panels gets no panel columns; with no
# more rows than asked for, every row is shown.
"$DMM" table "$TMP/ref.csv" >"$TMP/table" 2>"$TMP/err"
rc=$?
want=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { t = $1; g = $2; f = $c["muscle_force"]; u = $c["u3x"]; a = $c["alpha1"] }
    END { printf "%8.3f %10.3f %14.3f %12.4f %11.3f", t, g, f, u, a }' "$TMP/ref.csv")
[ $rc -eq 0 ] && [ "$(wc -l <"$TMP/table")" -eq 13 ] &&
    sed -n 3p "$TMP/table" | grep -q '^   0.000      0.000 ' &&
    tail -1 "$TMP/table" | grep -q "^$want "
ok $? "dmm table: 11 of the 41 rows, the first and the last, the CSV's numbers rounded"
m="$TMP/truss"
mkdir -p "$m"
printf '1 0 0\n2 10 0\n' >"$m/NODES.DAT"
printf '1 2 1 3 1\n' >"$m/CONNECT.DAT"
printf '1 1 0\n1 2 0\n2 2 0\n' >"$m/SUPPORT.DAT"
printf '2 1 5\n' >"$m/FORCE.DAT"
printf 'integrator = static\ndt = 0.1\nduration = 0.3\n' >"$m/PARAMS.DAT"
"$DMM" run "$m" -o "$TMP/truss.csv" 2>"$TMP/err" &&
    "$DMM" table "$TMP/truss.csv" >"$TMP/table" 2>>"$TMP/err" &&
    [ "$(wc -l <"$TMP/table")" -eq 6 ] && head -1 "$TMP/table" | grep -q 'u2x$' &&
    tail -1 "$TMP/table" | grep -q '^   0.300      0.075          5.000       0.0417$'
ok $? "dmm table on a truss without panels: its last node, no panel columns, all 4 rows (e = F L / E A = 0.0417 mm)"
{ printf '\357\273\277'; cat "$TMP/ref.csv"; } >"$TMP/bom.csv"
"$DMM" table "$TMP/ref.csv" >"$TMP/t1" 2>"$TMP/err" && "$DMM" table "$TMP/bom.csv" >"$TMP/t2" 2>>"$TMP/err" &&
    cmp -s "$TMP/t1" "$TMP/t2"
ok $? "dmm table reads a result saved with a UTF-8 byte order mark (as a spreadsheet writes it)"
"$DMM" table "$TMP/truss.csv" --panel 1 >"$TMP/out" 2>"$TMP/err"
[ $? -eq 2 ] && [ ! -s "$TMP/out" ] && grep -q "truss.csv: no column 'alpha1'" "$TMP/err"
ok $? "dmm table --panel 1 on a result without panels is refused"

# README's sample of `make demo` is what the table of the appendix-B run
# prints now (its rows, line for line).
"$DMM" table "$TMP/ref.csv" --node 3 --panel 1 >"$TMP/table" 2>"$TMP/err"
sed -n '/^   t (s) activation/,/^Full results/p' "$(dirname "$0")/../../README.md" |
    grep '^ *[0-9]' >"$TMP/readme-rows"
[ -s "$TMP/readme-rows" ] && ! grep -vxF -f "$TMP/table" "$TMP/readme-rows" >"$TMP/stale"
ok $? "README's demo sample rows are what dmm table prints now"
sed 's/^/# stale: /' "$TMP/stale"

# A regular structure of very different stiffnesses is not a mechanism:
# a tendon of 10^6 N/mm^2 beside a nearly flat 5-degree truss (whose
# sideways pivots are 10^-6 of the tendon's EA/l) passes dmm check and
# runs; the probe judges the structure scaled, not its units.
"$1/dmm-mkmuscle" --panels 4 --sheath-length 40 --pennation 5 --fibre-length 30 --depth 10 \
    --tendon-length 20 --tendon-thickness 1 --tendon-width 10 --bc junction \
    --set e_tendon=1e6 --set dt=0.001 --set duration=0.05 -o "$TMP/flat" >/dev/null 2>"$TMP/err" &&
    "$DMM" check "$TMP/flat" 2>>"$TMP/err" | grep -q '^first step  Jacobian regular: not a mechanism$' &&
    "$DMM" run "$TMP/flat" -o "$TMP/flat.csv" 2>>"$TMP/err" && [ "$(wc -l <"$TMP/flat.csv")" -eq 52 ]
ok $? "a stiff tendon beside a flat truss is not a mechanism: checked and run (Wilson, 50 steps)"
sed 's/^/# /' "$TMP/err"

# run's options before MODEL_DIR: -o, --format, --units, --name took their
# values for the model directory ("dmm run -o out.csv MODEL": "out.csv:
# cannot open the model directory")
rm -f "$TMP/ord1.csv" "$TMP/ord2.csv" "$TMP/ord1.sto" "$TMP/ord2.sto"
"$DMM" run "$BASE" -o "$TMP/ord1.csv" 2>"$TMP/err" &&
    "$DMM" run -o "$TMP/ord2.csv" "$BASE" 2>>"$TMP/err" && cmp -s "$TMP/ord1.csv" "$TMP/ord2.csv" &&
    "$DMM" run "$BASE" --format sto --units si --name sol -o "$TMP/ord1.sto" 2>>"$TMP/err" &&
    "$DMM" run --format sto --units si --name sol -o "$TMP/ord2.sto" "$BASE" 2>>"$TMP/err" &&
    cmp -s "$TMP/ord1.sto" "$TMP/ord2.sto"
ok $? "dmm run with -o, --format, --units, --name before MODEL_DIR: the same bytes as after it"
sed 's/^/# /' "$TMP/err"

finish
