#!/bin/sh
# Numbers (issue 14, docs/robustness.md): a field that must be a whole
# number (node, bar type, direction, support value, panel number, origin,
# iterations) is parsed as one - "2.00000001" or "1e-50" is not rounded to
# 2 or 0; a DOS end-of-file byte (0x1A) with data after it is an error, not
# the silent end of the file; and a value that every range check passes but
# single precision cannot hold (a huge modulus, stress, diameter or density,
# a tiny vmax or optimum length) or a panel the core cannot evaluate (90
# degrees) is refused with the file, the line and the item, by dmm run and
# dmm check.  Prints TAP.  usage: test_hostile_numbers.sh BUILD_DIR
set -u
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"
# shellcheck source=tests/cli/refuse.sh
. "$(dirname "$0")/refuse.sh"

# ------------------------------------------------------- whole numbers
m=$(model node-almost); printf '1 0 0\n2.00000001 10.686 3.288\n3 19.728 -3.288\n4 30.414 0\n' >"$m/N2.DAT"
refuse node-almost "N2\.DAT:2: node number '2\.00000001' is not a whole number"
m=$(model bar-node-almost); printf '1 2.00000001 14.2 1 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse bar-node-almost "CONNECT\.DAT:1: node '2\.00000001' is not a whole number"
m=$(model bar-type-almost); printf '1 2 14.2 1.00000001 14.2\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse bar-type-almost "CONNECT\.DAT:1: bar type '1\.00000001' is not a whole number"
m=$(model support-tiny); printf '1 1 0\n1 2 0\n4 1 0\n4 2 1e-50\n' >"$m/SUPPORT.DAT"
refuse support-tiny "SUPPORT\.DAT:4: support value '1e-50' is not a whole number"
m=$(model support-dir-almost); printf '1 1 0\n1 2.00000001 0\n4 1 0\n4 2 0\n' >"$m/SUPPORT.DAT"
refuse support-dir-almost "SUPPORT\.DAT:2: direction '2\.00000001' is not a whole number"
m=$(model force-node-almost); printf '3.0000001 1 5\n' >"$m/FORCE.DAT"
refuse force-node-almost "FORCE\.DAT:1: node '3\.0000001' is not a whole number"
m=$(model panel-node-almost); printf '1 1 2 3 4.00000001\n' >"$m/PANEL.DAT"
refuse panel-node-almost "PANEL\.DAT:1: node n4 '4\.00000001' is not a whole number"
m=$(model panel-number-exp); printf '1e0 1 2 3 4\n' >"$m/PANEL.DAT"
refuse panel-number-exp "PANEL\.DAT:1: panel number '1e0' is not a whole number"
m=$(model origin-exp); printf 'origin_node = 1e0\n' >>"$m/PARAMS.DAT"
refuse origin-exp "PARAMS\.DAT:3: origin_node '1e0' is not a whole number"
m=$(model iterations-almost); printf 'iterations = 3.00000001\n' >>"$m/PARAMS.DAT"
refuse iterations-almost "PARAMS\.DAT:3: iterations '3\.00000001' is not a whole number"

# ---------------------------------------------------------- 0x1A inside
m=$(model eof-inside); printf '3 1 5\n\0323 2 1\n' >"$m/FORCE.DAT"
refuse eof-inside 'FORCE\.DAT:2: a DOS end-of-file byte \(0x1A\) with data after it'
m=$(model eof-params); printf 'dt = 0.025\n\032\nduration = 0.05\n' >"$m/PARAMS.DAT"
refuse eof-params 'PARAMS\.DAT:2: a DOS end-of-file byte \(0x1A\) with data after it'

# ------------------------------------- beyond single precision, named
m=$(model lopt-denormal); printf 'optimum_muscle_length = 1e-45\n' >>"$m/PARAMS.DAT"
refuse lopt-denormal 'PARAMS\.DAT:3: optimum_muscle_length = 1e-45: must be within 1/1000 and 1000 times'
m=$(model vmax-denormal); printf 'vmax = 1e-45\n' >>"$m/PARAMS.DAT"
refuse vmax-denormal 'PARAMS\.DAT:3: vmax = 1e-45: must be >= 0\.001'
m=$(model huge-diameter); printf '1 2 1e30 1 1e30\n1 3 .1 2 14.2\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse huge-diameter 'CONNECT\.DAT:1: bar 1: its largest fibre force sigma_max pi D\^2 / 4 is not finite'
m=$(model huge-sheath-depth); printf '1 2 14.2 1 14.2\n1 3 1e20 2 1e20\n2 4 .1 2 14.2\n3 4 14.2 1 14.2\n' >"$m/CONNECT.DAT"
refuse huge-sheath-depth 'CONNECT\.DAT:2: bar 2: its axial stiffness E D h / L is not finite'
m=$(model huge-modulus); printf 'e_sheath = 3e38\n' >>"$m/PARAMS.DAT"
refuse huge-modulus 'CONNECT\.DAT:2: bar 2: its axial stiffness .*e_sheath = 3e\+38 \(.*PARAMS\.DAT:3\)'
m=$(model huge-stress); printf 'sigma_max = 1e38\n' >>"$m/PARAMS.DAT"
refuse huge-stress 'CONNECT\.DAT:1: bar 1: its largest fibre force .*sigma_max = 1e\+38'
m=$(model huge-density); printf 'density = 1e38\n' >>"$m/PARAMS.DAT"
refuse huge-density 'N2\.DAT:1: node 1: its mass .* is not finite .*density = 1e\+38'
m=$(model huge-coordinates); rm "$m/PANEL.DAT"
printf '1 0 0\n2 1e38 3e38\n3 2e38 -3e38\n4 3e38 0\n' >"$m/N2.DAT"
refuse huge-coordinates 'CONNECT\.DAT:1: bar 1: its length is not finite'
m=$(model panel-90); printf '1 0 0\n2 0 10\n3 10 0\n4 10 10\n' >"$m/N2.DAT"
refuse panel-90 'PANEL\.DAT:1: panel 1: the reference configuration cannot be evaluated .*pinnation angle is 90\.000 degrees'

# docs/robustness.md counts the kinds refused here.
kinds=$(grep -c '^refuse ' "$0")
grep -q "| $kinds kinds × run and check |" "$(dirname "$0")/../../docs/robustness.md"
ok $? "docs/robustness.md says $kinds kinds of number"

finish
