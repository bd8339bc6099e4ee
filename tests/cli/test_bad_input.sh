#!/bin/sh
# Every kind of malformed model must be refused by `dmm run` and `dmm check`:
# exit status 2, a message on stderr naming the file (and line) and the
# problem, nothing on stdout and no output file.  Prints TAP.
# usage: test_bad_input.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"

# ---------------------------------------------------------------- files
m=$(model no-nodes); rm "$m/N2.DAT"
refuse no-nodes 'NODES\.DAT: missing'
m=$(model no-connect); rm "$m/CONNECT.DAT"
refuse no-connect 'CONNECT\.DAT: missing'
m=$(model no-support); rm "$m/SUPPORT.DAT"
refuse no-support 'SUPPORT\.DAT: missing'
m=$(model two-nodes-files); cp "$m/N2.DAT" "$m/NODES.DAT"
refuse two-nodes-files 'both .*NODES\.DAT.* and .*N2\.DAT'
m=$(model two-cases); cp "$m/CONNECT.DAT" "$m/connect.dat"
refuse two-cases "both 'CONNECT\.DAT' and 'connect\.dat'|both 'connect\.dat' and 'CONNECT\.DAT'"
refuse no-such-dir 'no-such-dir: cannot open the model directory'

# -------------------------------------------------------------- numbers
m=$(model nan-coord); printf '1 0 0\n2 nan 3.288\n3 19.728 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse nan-coord "N2\.DAT:2: x coordinate 'nan' is not a finite number"
m=$(model inf-coord); printf '1 0 0\n2 10.686 inf\n3 19.728 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse inf-coord "N2\.DAT:2: y coordinate 'inf' is not a finite number"
m=$(model huge-coord); printf '1 0 0\n2 1e999 3.288\n3 19.728 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse huge-coord "N2\.DAT:2: x coordinate '1e999' is not a finite number"
m=$(model junk-number); printf '1 0 0\n2 10.686 3.288\n3 19.7x28 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse junk-number "N2\.DAT:3: x coordinate '19\.7x28' is not a number"
m=$(model junk-diameter); printf '1 2 14.2 1 14.2\n1 3 .1. 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse junk-diameter "CONNECT\.DAT:2: diameter '\.1\.' is not a number"
m=$(model frac-node); printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2.5 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse frac-node "CONNECT\.DAT:3: node '2\.5' is not a whole number"
m=$(model short-line); printf '1 0 0\n2 10.686\n3 19.728 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse short-line 'N2\.DAT:2: expected 3 fields \(node x y\), found 2'
m=$(model long-line); printf '1 2 14.2 1 14.2 7\n' >"$m/CONNECT.DAT"
refuse long-line 'CONNECT\.DAT:1: expected 5 fields .*found 6'
m=$(model short-support); printf '1 1 0\n1 2\n4 1 0\n4 2 0\n' >"$m/SUPPORT.DAT"
refuse short-support 'SUPPORT\.DAT:2: expected 3 fields'

# A CR with more of its line after it (old Mac line ends, or one stray CR
# after a comment, which let the comment swallow the next line: the load
# below was silently dropped, and an activation file lost its first sample)
# UTF-16 (Windows PowerShell's >, Notepad's 'Unicode'), with and without
# its byte order mark, named as such; another NUL byte, with its line
m=$(model utf16-bom); printf '\377\3761\000 \0000\000 \0000\000\n\000' >"$m/N2.DAT"
refuse utf16-bom "N2\.DAT: not a text file: UTF-16 .*save it as UTF-8 or ASCII"
m=$(model utf16-le); printf '1\000 \0000\000 \0000\000\n\0002\000' >"$m/N2.DAT"
refuse utf16-le "N2\.DAT: not a text file: UTF-16"
m=$(model nul-byte); printf '1 0 0\n2 10.686 3.288\n3 19.728\000 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse nul-byte "N2\.DAT:3: not a text file \(contains a NUL byte\)"

m=$(model cr-after-comment); printf '# load on the free corner\r3 1 5\n' >"$m/FORCE.DAT"
refuse cr-after-comment 'FORCE\.DAT:1: a carriage return \(CR\) inside a line'
m=$(model cr-only); printf '1 0 0\r2 10.686 3.288\r3 19.728 -3.288\r4 30.414 0\r' >"$m/N2.DAT"
refuse cr-only 'N2\.DAT:1: a carriage return \(CR\) inside a line'
m=$(model cr-act); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"
printf '# t a\n0 0\n0.05 0.5\r0.1 1\n' >"$m/act.txt"
refuse cr-act 'act\.txt:3: a carriage return \(CR\) inside a line'
m=$(model cr-params); printf '# run\rdt = 0.025\nduration = 0.1\n' >"$m/PARAMS.DAT"
refuse cr-params 'PARAMS\.DAT:1: a carriage return \(CR\) inside a line'

# sizes whose products are 0 in single precision: the bar carried nothing
m=$(model tiny-diameter); printf '1 2 1e-40 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse tiny-diameter 'CONNECT\.DAT:1: bar 1: diameter .* are too small: its cross-section, largest force or stiffness is 0'
m=$(model tiny-sheath); printf '1 2 14.2 1 14.2\n1 3 1e-30 2 1e-30\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse tiny-sheath 'CONNECT\.DAT:2: bar 2: diameter .* are too small'
# a load beyond load_file's and the core's bound (the run failed later, exit 1)
m=$(model huge-load); printf '3 1 3e38\n' >"$m/FORCE.DAT"
refuse huge-load 'FORCE\.DAT:1: force 3e\+38 N: beyond \+-1e9 N'
# a normalising force so small that force_norm overflowed to inf
m=$(model f0-tiny); printf 'max_isometric_force = 1e-40\n' >>"$m/PARAMS.DAT"
refuse f0-tiny 'PARAMS\.DAT:3: max_isometric_force = 1e-40: must be between 1e-6 and 1e9'

# ---------------------------------------------------------------- nodes
m=$(model node-gap); printf '1 0 0\n2 10.686 3.288\n4 19.728 -3.288\n5 30.414 0\n' >"$m/N2.DAT"
refuse node-gap 'N2\.DAT:3: node 4 where node 3 was expected'
m=$(model node-dup); printf '1 0 0\n2 10.686 3.288\n2 19.728 -3.288\n3 30.414 0\n' >"$m/N2.DAT"
refuse node-dup 'N2\.DAT:3: node 2 where node 3 was expected'
m=$(model unknown-node-bar); printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 7 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse unknown-node-bar 'CONNECT\.DAT:3: node 7 does not exist'
m=$(model unknown-node-support); printf '1 1 0\n1 2 0\n9 1 0\n4 2 0\n' >"$m/SUPPORT.DAT"
refuse unknown-node-support 'SUPPORT\.DAT:3: node 9 does not exist'
m=$(model unknown-node-force); printf '5 1 3\n' >"$m/FORCE.DAT"
refuse unknown-node-force 'FORCE\.DAT:1: node 5 does not exist'
m=$(model unknown-node-panel); printf '1 1 2 3 6\n' >"$m/PANEL.DAT"
refuse unknown-node-panel 'PANEL\.DAT:1: node n4 6 does not exist'

# ----------------------------------------------------------------- bars
m=$(model zero-length); printf '1 0 0\n2 10.686 3.288\n3 19.728 -3.288\n4 30.414 0\n5 30.414 0\n' >"$m/N2.DAT"
printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n4 5 1 3 1\n' >"$m/CONNECT.DAT"
refuse zero-length 'CONNECT\.DAT:5: bar 5 has zero length'
m=$(model self-bar); printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n2 2 1 3 1\n' >"$m/CONNECT.DAT"
refuse self-bar 'CONNECT\.DAT:5: bar 5 has zero length'
m=$(model dup-bar); printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n2 1 1 3 1\n' >"$m/CONNECT.DAT"
refuse dup-bar 'CONNECT\.DAT:5: bar 5 joins nodes 2 and 1 again \(bar 1 on line 1\)'
m=$(model bar-type); printf '1 2 14.2 1 14.2\n1 3 .1 4 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse bar-type 'CONNECT\.DAT:2: bar type 4 is unknown'
m=$(model bar-type0); printf '1 2 14.2 0 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse bar-type0 'CONNECT\.DAT:1: bar type 0 is unknown'
m=$(model zero-diameter); printf '1 2 14.2 1 14.2\n1 3 0 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse zero-diameter 'CONNECT\.DAT:2: bar 2: diameter \(0\) and depth \(14\.2\) must be positive'
m=$(model neg-depth); printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 -1\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse neg-depth 'CONNECT\.DAT:3: bar 3: diameter .* must be positive'

# ------------------------------------------------------ supports, forces
m=$(model support-dir); printf '1 1 0\n1 3 0\n4 1 0\n4 2 0\n' >"$m/SUPPORT.DAT"
refuse support-dir 'SUPPORT\.DAT:2: direction 3 is not 1 \(x\) or 2 \(y\)'
m=$(model support-value); printf '1 1 0\n1 2 3\n4 1 0\n4 2 0\n' >"$m/SUPPORT.DAT"
refuse support-value 'SUPPORT\.DAT:2: support value 3 is not 0 \(fixed\), 1 \(free\) or 2 \(driven\)'
m=$(model support-conflict); printf '1 1 0\n1 2 0\n4 1 0\n4 2 0\n1 1 1\n' >"$m/SUPPORT.DAT"
refuse support-conflict 'SUPPORT\.DAT:5: node 1 direction 1 is also given, differently, on line 1'
m=$(model force-dir); printf '3 0 5\n' >"$m/FORCE.DAT"
refuse force-dir 'FORCE\.DAT:1: direction 0 is not 1 \(x\) or 2 \(y\)'
m=$(model force-dup); printf '3 1 5\n3 1 6\n' >"$m/FORCE.DAT"
refuse force-dup 'FORCE\.DAT:2: force on node 3 direction 1 is already given on line 1'

# --------------------------------------------------------------- panels
m=$(model panel-order); printf '1 1 3 2 4\n' >"$m/PANEL.DAT"
refuse panel-order 'PANEL\.DAT:1: panel 1: its fibre n1-n2 edge \(nodes 1-3\) is not a fibre'
m=$(model panel-sheath); printf '1 2 14.2 1 14.2\n1 3 .1 3 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse panel-sheath 'PANEL\.DAT:1: panel 1: its sheath n1-n3 edge \(nodes 1-3\) is not a tendon sheath'
m=$(model panel-missing-bar); printf '1 2 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n' >"$m/CONNECT.DAT"
refuse panel-missing-bar 'PANEL\.DAT:1: panel 1: its fibre n3-n4 edge \(nodes 3-4\)'
m=$(model panel-repeat); printf '1 1 2 2 4\n' >"$m/PANEL.DAT"
refuse panel-repeat 'PANEL\.DAT:1: panel 1 uses node 2 twice'
m=$(model panel-number); printf '2 1 2 3 4\n' >"$m/PANEL.DAT"
refuse panel-number 'PANEL\.DAT:1: panel 2 where panel 1 was expected'
m=$(model panel-flat); printf '1 0 0\n2 10 0\n3 20 0\n4 30 0\n' >"$m/N2.DAT"
refuse panel-flat 'PANEL\.DAT:1: panel 1 is degenerate'
m=$(model panel-twisted); printf '1 0 0\n2 10.686 3.288\n3 19.728 -3.288\n4 8 0\n' >"$m/N2.DAT"
refuse panel-twisted 'PANEL\.DAT:1: panel 1 is twisted'
m=$(model panel-twice); printf '1 1 2 3 4\n2 3 4 1 2\n' >"$m/PANEL.DAT"
refuse panel-twice 'PANEL\.DAT:2: panel 2 has the two fibres of panel 1 \(line 1\): the same panel twice'
m=$(model all-fixed); printf '1 1 0\n1 2 0\n2 1 0\n2 2 0\n3 1 0\n3 2 0\n4 1 0\n4 2 0\n' >"$m/SUPPORT.DAT"
: >"$m/PANEL.DAT"
refuse all-fixed 'SUPPORT\.DAT: every degree of freedom is fixed or driven and there is no panel'

# --------------------------------------------------------------- params
m=$(model unknown-key); printf 'dtt = 0.01\n' >>"$m/PARAMS.DAT"
refuse unknown-key "PARAMS\.DAT:3: unknown key 'dtt'"
m=$(model no-equals); printf 'dt 0.01\n' >"$m/PARAMS.DAT"
refuse no-equals "PARAMS\.DAT:1: expected 'key = value'"
m=$(model dup-key); printf 'dt = 0.01\n' >>"$m/PARAMS.DAT"
refuse dup-key 'PARAMS\.DAT:3: dt is already set on line 1'
m=$(model dt-zero); printf 'dt = 0\n' >"$m/PARAMS.DAT"
refuse dt-zero 'PARAMS\.DAT:1: dt = 0: must be > 0'
m=$(model dt-neg); printf 'dt = -0.01\n' >"$m/PARAMS.DAT"
refuse dt-neg 'PARAMS\.DAT:1: dt = -0\.01: must be > 0'
m=$(model theta-low); printf 'theta = 0.9\n' >"$m/PARAMS.DAT"
refuse theta-low 'PARAMS\.DAT:1: theta = 0\.9: must be >= 1'
m=$(model act-high); printf 'activation = 1.5\n' >"$m/PARAMS.DAT"
refuse act-high 'PARAMS\.DAT:1: activation = 1\.5: must be within \[0, 1\]'
m=$(model act-neg); printf 'activation = -0.1\n' >"$m/PARAMS.DAT"
refuse act-neg 'PARAMS\.DAT:1: activation = -0\.1: must be within \[0, 1\]'
m=$(model iter-zero); printf 'iterations = 0\n' >"$m/PARAMS.DAT"
refuse iter-zero 'PARAMS\.DAT:1: iterations = 0: must be a whole number'
m=$(model iter-frac); printf 'iterations = 2.5\n' >"$m/PARAMS.DAT"
refuse iter-frac "PARAMS\.DAT:1: iterations '2\.5' is not a whole number"
m=$(model integrator); printf 'integrator = euler\n' >"$m/PARAMS.DAT"
refuse integrator "PARAMS\.DAT:1: integrator 'euler' is not one of: wilson, newmark, velocity, static"
m=$(model vdep); printf 'velocity_dependence = maybe\n' >"$m/PARAMS.DAT"
refuse vdep "PARAMS\.DAT:1: velocity_dependence 'maybe' is not one of"
m=$(model fl); printf 'force_length = cubic\n' >"$m/PARAMS.DAT"
refuse fl "PARAMS\.DAT:1: force_length 'cubic' is not one of: parabola, piecewise"
m=$(model jac); printf 'jacobian = sparse\n' >"$m/PARAMS.DAT"
refuse jac "PARAMS\.DAT:1: jacobian 'sparse' is not one of: auto, dense, band"
m=$(model duration); printf 'start_time = 2\nduration = 1\n' >"$m/PARAMS.DAT"
refuse duration 'PARAMS\.DAT:2: duration = 1: must be later than start_time'
m=$(model same-ends); printf 'origin_node = 2\ninsertion_node = 2\n' >"$m/PARAMS.DAT"
refuse same-ends 'PARAMS\.DAT:2: insertion_node = 2: origin and insertion must be different'
m=$(model origin-range); printf 'origin_node = 9\n' >"$m/PARAMS.DAT"
refuse origin-range 'PARAMS\.DAT:1: origin_node 9 is outside 1\.\.4'
m=$(model neg-modulus); printf 'e_sheath = -600\n' >"$m/PARAMS.DAT"
refuse neg-modulus 'PARAMS\.DAT:1: e_sheath = -600: must be > 0'
m=$(model nan-param); printf 'theta = nan\n' >"$m/PARAMS.DAT"
refuse nan-param "PARAMS\.DAT:1: theta 'nan' is not a finite number"
m=$(model set-unknown)
refuse set-unknown "--set 'foo=1': unknown key 'foo'" --set foo=1
m=$(model set-range)
refuse set-range "--set 'activation=2': activation = 2: must be within" --set activation=2

m=$(model grid-too-fine); printf 'dt = 0.001\nduration = 20000\n' >"$m/PARAMS.DAT"
refuse grid-too-fine "PARAMS\.DAT:1: dt = 0\.001: too fine for the run's length: the core keeps time in single precision"

# ------------------------------------------------------ activation file
m=$(model act-missing); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"
refuse act-missing "PARAMS\.DAT:3: activation_file 'act\.txt' is missing"
m=$(model act-order); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"
printf '0 0\n0.05 0.5\n0.05 0.6\n0.1 1\n' >"$m/act.txt"
refuse act-order 'act\.txt:3: time 0\.05 does not increase'
m=$(model act-range); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"
printf '0, 0\n0.05, 1.2\n' >"$m/act.txt"
refuse act-range 'act\.txt:2: activation 1\.2 is outside \[0, 1\]'
m=$(model act-empty); printf 'activation_file = act.txt\n' >>"$m/PARAMS.DAT"
printf '# nothing\n' >"$m/act.txt"
refuse act-empty 'act\.txt: no samples'

# ------------------------------------------------------------- capacity
m=$(model too-many-nodes)
awk 'BEGIN { for (i = 1; i <= 161; i++) printf "%d %d 0\n", i, i }' >"$m/N2.DAT"
refuse too-many-nodes 'N2\.DAT:161: more than DMM_MAX_NODES = 160 nodes'

# ------------------------------------------------------------ mechanism
m=$(model loose-node); printf '1 0 0\n2 10.686 3.288\n3 19.728 -3.288\n4 30.414 0\n5 40 0\n' >"$m/N2.DAT"
refuse loose-node 'SUPPORT\.DAT: the structure is a mechanism: node 5 x \(u5x\) is unrestrained'
m=$(model stiff-pendulum); printf 'dt = 0.001\nduration = 0.01\ne_sheath = 1e7\n' >"$m/PARAMS.DAT"
printf '5 40.414 3\n' >>"$m/N2.DAT"; printf '4 5 1 3 1\n' >>"$m/CONNECT.DAT"
refuse stiff-pendulum 'SUPPORT\.DAT: the structure is a mechanism: node 5 y \(u5y\) is unrestrained'
m=$(model static-mechanism); printf '1 1 0\n1 2 0\n' >"$m/SUPPORT.DAT"; printf 'integrator = static\n' >>"$m/PARAMS.DAT"
refuse static-mechanism 'SUPPORT\.DAT: the structure is a mechanism: node [0-9] [xy] \(u[0-9][xy]\) is unrestrained'

# --------------------------------------- result files read back
# `dmm table` and `dmm plot` read a result CSV: a row that does not match
# the header is refused (status 2, file:line and the problem, nothing on
# stdout, no figure), not read as zeros or as a shorter series.
"$DMM" run "$BASE" -o "$TMP/good.csv" 2>/dev/null
{ head -n 2 "$TMP/good.csv"; sed -n 3p "$TMP/good.csv" | cut -d, -f1-10; } >"$TMP/cut.csv"
awk -F, 'NR == 5 { $4 = "12x" } { print }' OFS=, "$TMP/good.csv" >"$TMP/word.csv"
awk -F, 'NR == 6 { $4 = "" } { print }' OFS=, "$TMP/good.csv" >"$TMP/hole.csv"
awk 'NR == 7 { print "" } { print }' "$TMP/good.csv" >"$TMP/gap.csv"
awk -F, 'NR == 4 { $5 = "inf" } { print }' OFS=, "$TMP/good.csv" >"$TMP/inf.csv"
head -1 "$TMP/good.csv" >"$TMP/header.csv"
: >"$TMP/empty.csv"
# reject_result FILE PATTERN
reject_result() {
    for cmd in table series config; do
        rm -f "$TMP/fig.svg"
        case $cmd in
        table) "$DMM" table "$TMP/$1" >"$TMP/stdout" 2>"$TMP/stderr" ;;
        series) "$DMM" plot series "$TMP/$1" --column u3x -o "$TMP/fig.svg" >"$TMP/stdout" 2>"$TMP/stderr" ;;
        config) "$DMM" plot config "$BASE" "$TMP/$1" -o "$TMP/fig.svg" >"$TMP/stdout" 2>"$TMP/stderr" ;;
        esac
        judge $? "$cmd refuses $1" "$2" "$TMP/fig.svg"
    done
}
reject_result cut.csv 'cut\.csv:3: 10 fields, but the header has 33'
reject_result word.csv "word\.csv:5: column 'muscle_force': '12x' is not a finite number"
reject_result hole.csv "hole\.csv:6: column 'muscle_force': '' is not a finite number"
reject_result gap.csv 'gap\.csv:7: blank line among the rows'
reject_result inf.csv "inf\.csv:4: column 'u1x': 'inf' is not a finite number"
reject_result header.csv 'header\.csv: no data rows'
reject_result empty.csv 'empty\.csv: empty \(no header row\)'

# plot series: an axis range that is empty, or holds no data, is refused
# (it drew NaN coordinates); a window between two samples is drawn.
# range_refused NAME PATTERN OPTIONS...
range_refused() {
    name=$1
    pattern=$2
    shift 2
    rm -f "$TMP/fig.svg"
    "$DMM" plot series "$TMP/good.csv" --column muscle_force "$@" -o "$TMP/fig.svg" \
        >"$TMP/stdout" 2>"$TMP/stderr"
    judge $? "plot series refuses $name ($*)" "$pattern" "$TMP/fig.svg"
}
range_refused "an x range beyond the data" 'the x range 5\.\.1 is empty' --xmin 5
range_refused "an inverted x range" 'the x range 1\.\.0 is empty' --xmin 1 --xmax 0
range_refused "an x window without data" 'no data between --xmin and --xmax \(5\.\.6 s\)' --xmin 5 --xmax 6
range_refused "an empty y range" 'the y range 0\.\.0 is empty' --ymin 0 --ymax 0
range_refused "a y range above the data" 'the y range 1000\.\.[0-9.]+ is empty' --ymin 1000
rm -f "$TMP/fig.svg"
"$DMM" plot series "$TMP/good.csv" --column muscle_force --xmin 0.51 --xmax 0.52 \
    -o "$TMP/fig.svg" 2>"$TMP/stderr" && [ -s "$TMP/fig.svg" ] &&
    ! grep -qi 'nan\|inf' "$TMP/fig.svg"
ok $? "plot series draws a window between two samples (0.51..0.52 s at dt 0.025), all coordinates finite"

# An axis, a sample or a magnified node beyond what double (or, in the
# figure, single) precision holds is refused, naming the option or the
# file and line: hi - lo overflowed and the figure was written with nan.
range_refused "a y range wider than double precision" \
    'the y axis from --ymin -1e\+308 to --ymax 1e\+308 cannot be drawn: too wide' \
    --ymin -1e308 --ymax 1e308
range_refused "an x range wider than double precision" \
    'the x axis from --xmin -1e\+308 to --xmax 1e\+308 cannot be drawn: too wide' \
    --xmin -1e308 --xmax 1e308
range_refused "a y range that rounds out beyond double precision" \
    'the y axis from .*good\.csv:[0-9]+ \(muscle_force [-0-9.e]+\) to --ymax 1\.79e\+308 cannot be drawn: too wide' \
    --ymax 1.79e308
range_refused "a y range too narrow for double precision" \
    'the y axis from --ymin 0 to --ymax 1e-310 cannot be drawn: too narrow' --ymin 0 --ymax 1e-310
range_refused "a sample too far outside the y range" \
    'good\.csv:[0-9]+: muscle_force [-0-9.e+]+ \(t = [0-9.e-]+ s\) lies too far outside the y axis 0\.\.1e-40 to draw' \
    --ymin 0 --ymax 1e-40
awk -F, 'NR == 2 { $4 = "1.7e308" } NR == 3 { $4 = "-1.7e308" } { print }' OFS=, \
    "$TMP/good.csv" >"$TMP/huge.csv"
rm -f "$TMP/fig.svg"
"$DMM" plot series "$TMP/huge.csv" --column muscle_force -o "$TMP/fig.svg" \
    >"$TMP/stdout" 2>"$TMP/stderr"
judge $? "plot series refuses a result whose values span more than double precision" \
    'the y axis from .*huge\.csv:3 \(muscle_force -1\.7e\+308\) to .*huge\.csv:2 \(muscle_force 1\.7e\+308\) cannot be drawn: too wide' \
    "$TMP/fig.svg"
rm -f "$TMP/fig.svg"
"$DMM" plot config "$BASE" "$TMP/good.csv" --magnify 1e308 -o "$TMP/fig.svg" \
    >"$TMP/stdout" 2>"$TMP/stderr"
judge $? "plot config refuses a --magnify that sends a node beyond single precision" \
    "--magnify 1e\+308 is too large: node [0-9]+'s [xy], .*good\.csv:[0-9]+\), is beyond single precision" \
    "$TMP/fig.svg"
awk -F, 'NR == 4 { $9 = "1.7e308" } { print }' OFS=, "$TMP/good.csv" >"$TMP/hugeu.csv"
rm -f "$TMP/fig.svg"
"$DMM" plot config "$BASE" "$TMP/hugeu.csv" --time 0.05 -o "$TMP/fig.svg" \
    >"$TMP/stdout" 2>"$TMP/stderr"
judge $? "plot config refuses a displacement beyond single precision" \
    'hugeu\.csv:4: u3x 1\.7e\+308 mm moves node 3 beyond single precision' "$TMP/fig.svg"
rm -f "$TMP/fig.svg" "$TMP/fig2.svg"
"$DMM" plot series "$TMP/good.csv" --column muscle_force --ymin -1e308 -o "$TMP/fig.svg" \
    2>"$TMP/stderr" && [ -s "$TMP/fig.svg" ] && ! grep -qi 'nan\|inf' "$TMP/fig.svg" &&
    "$DMM" plot config "$BASE" "$TMP/good.csv" --magnify 1e30 -o "$TMP/fig2.svg" \
        2>"$TMP/stderr" && [ -s "$TMP/fig2.svg" ] && ! grep -qi 'nan\|inf' "$TMP/fig2.svg"
ok $? "plot draws --ymin -1e308 and --magnify 1e30 (within the precisions), all coordinates finite"

# An option of the other kind of figure is refused, not ignored.
rm -f "$TMP/fig.svg"
"$DMM" plot series "$TMP/good.csv" --column u3x --magnify 3 -o "$TMP/fig.svg" \
    >"$TMP/stdout" 2>"$TMP/stderr"
judge $? "plot series refuses --magnify (an option of plot config)" \
    'dmm plot series: --magnify is an option of dmm plot config' "$TMP/fig.svg"
rm -f "$TMP/fig.svg"
"$DMM" plot config "$BASE" "$TMP/good.csv" --xmin 0.5 -o "$TMP/fig.svg" \
    >"$TMP/stdout" 2>"$TMP/stderr"
judge $? "plot config refuses --xmin (an option of plot series)" \
    'dmm plot config: --xmin is an option of dmm plot series' "$TMP/fig.svg"

# A message quotes its input: control bytes reach the terminal as '?'
# (an escape sequence in PARAMS.DAT cleared the screen)
m=$(model escape-in-value); printf 'dt = 0.025\nintegrator = \033[2Jstatic\n' >"$m/PARAMS.DAT"
"$DMM" check "$m" >"$TMP/stdout" 2>"$TMP/stderr"
rc=$?
[ $rc -eq 2 ] && grep -q "integrator '?\[2Jstatic'" "$TMP/stderr" &&
    [ "$(tr -d '\000-\011\013-\037\177' <"$TMP/stderr")" = "$(cat "$TMP/stderr")" ]
ok $? "a control byte in the input is written as '?' in the message"

# docs/robustness.md counts the kinds of model refused here.
kinds=$(grep -c '^refuse ' "$0")
grep -q "| $kinds kinds × run and check |" "$(dirname "$0")/../../docs/robustness.md"
ok $? "docs/robustness.md says $kinds kinds of malformed model"

finish
