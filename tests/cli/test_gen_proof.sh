#!/bin/sh
# The generator's proof of a schedule for a muscle driven by its
# muscle-tendon length (tools/dmmgen.c, gen_prove): besides the base
# classes it runs the gait with a noisy length ("gait+noise", 0.5 % of
# the length peak to peak) and with a harsh one ("gait+harsh", 3 %), each
# from rest and held, and the schedule it chooses refuses no tick there.
# On the Hill-built test muscle (tests/unit/models/hill-3panels) the
# cheapest candidate, NC, refuses ticks of gait+noise, and NB, the
# cheapest without gait+harsh, refuses ticks of gait+harsh, so those cases
# are what move the choice; at the schedule chosen, the muscle refuses no
# tick of the hostile lengths at random every tick (tools/bench/hostile:
# +-1.5 % and +-5 % with a random excitation, 2,000 ticks), where NB
# refuses tens.  A model without a driven DOF has no such rows.  Prints
# TAP.  usage: test_gen_proof.sh BUILD_DIR
set -u
GEN="$1/dmmgen"
HOSTILE="$1/bench/hostile"
ROOT="$(dirname "$0")/../.."
MODEL="$ROOT/tests/unit/models/hill-3panels"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

# refused ticks of the proof's rows named $2 (default gait+noise) of
# header $1, summed
noisy_refused() {
    awk -v c="${2:-gait+noise}" '$2 == c { n++; r += $4 } END { if (n != 2) exit 1; print r }' "$1"
}

# refused ticks of the hostile classes at random every tick for schedule $1
random_refused() {
    "$HOSTILE" "$MODEL" "$1" | awk '$1 == "random-1.5%" || $1 == "jumps-5%" { n++; r += $3 }
                                    END { if (n != 2) exit 1; print r }'
}

"$GEN" "$MODEL" --name h -o "$TMP" >/dev/null 2>"$TMP/err"
ok $? "dmmgen chooses a schedule for the Hill-built muscle"
word=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$TMP/h_model.h")
r=$(noisy_refused "$TMP/h_model.h")
[ -n "$r" ] && [ "$r" -eq 0 ]
ok $? "its proof has gait+noise from rest and held, no tick refused at $word (refused: ${r:-no rows})"
r=$(noisy_refused "$TMP/h_model.h" gait+harsh)
[ -n "$r" ] && [ "$r" -eq 0 ]
ok $? "and gait+harsh from rest and held, no tick refused at $word (refused: ${r:-no rows})"
r=$(random_refused "$word")
[ -n "$r" ] && [ "$r" -eq 0 ]
ok $? "at $word no tick of lengths at random every tick is refused (refused: ${r:-no runs})"

"$GEN" "$MODEL" --name h -o "$TMP" --set schedule=NB >/dev/null 2>&1
r=$(noisy_refused "$TMP/h_model.h" gait+harsh)
[ -n "$r" ] && [ "$r" -gt 0 ] && [ "$word" != NB ]
ok $? "NB, the cheapest without gait+harsh, refuses ${r:-?} ticks there, so the choice is not NB ($word)"
r=$(random_refused NB)
[ -n "$r" ] && [ "$r" -gt 0 ]
ok $? "and refuses ${r:-?} ticks of lengths at random every tick"

"$GEN" "$MODEL" --name h -o "$TMP" --set schedule=NC >/dev/null 2>&1
r=$(noisy_refused "$TMP/h_model.h")
[ -n "$r" ] && [ "$r" -gt 0 ] && [ "$word" != NC ]
ok $? "NC, the cheapest candidate, refuses ${r:-?} ticks there, so the choice is not NC ($word)"

"$GEN" "$ROOT/examples/appendix-b" --name a -o "$TMP" >/dev/null 2>&1
! grep -q 'gait+noise\|gait+harsh' "$TMP/a_model.h"
ok $? "a model without a driven DOF has no gait+noise or gait+harsh rows"

"$GEN" "$MODEL" --name h -o "$TMP" --set integrator=wilson >/dev/null 2>"$TMP/err"
grep -q 'note: .* drives a DOF with wilson; a controller should run bdf2' "$TMP/err"
ok $? "a driven muscle generated with wilson gets a note that a controller should run bdf2"
"$GEN" "$MODEL" --name h -o "$TMP" >/dev/null 2>"$TMP/err" &&
    "$GEN" "$ROOT/examples/appendix-b" --name a -o "$TMP" >/dev/null 2>>"$TMP/err"
[ ! -s "$TMP/err" ]
ok $? "with bdf2, and for a model that drives no DOF (appendix B with wilson), none"
# A muscle no schedule passes (a Hill muscle with a 10 mm tendon and
# 45 mm fibres at 25 degrees, 2 panels, at 5 ms): the fallback is the
# cheapest candidate within a quarter (and two ticks) of the fewest
# refused ticks of the proof, named on stderr; it was exact Newton at 3
# whatever that refused (45 ticks here, against 34 at NNNNN).
"$1/dmm-mkmuscle" --max-isometric-force 1500 --optimal-fibre-length 45 \
    --tendon-slack-length 10 --pennation 25 --panels 2 -o "$TMP/short" >/dev/null
"$GEN" "$TMP/short" --name s -o "$TMP" --set dt=0.005 --set integrator=bdf2 >/dev/null 2>"$TMP/err"
rc=$?
word=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$TMP/s_model.h")
total() { awk '$1 == "*" && $3 ~ /^(rest|held)$/ { r += $4 } END { print r + 0 }' "$1"; }
fell=$(total "$TMP/s_model.h")
"$GEN" "$TMP/short" --name n -o "$TMP" --set dt=0.005 --set integrator=bdf2 \
    --set schedule=NNN >/dev/null 2>&1
nnn=$(total "$TMP/n_model.h")
[ $rc -eq 0 ] && grep -q "no schedule refuses no tick.*: $word, the cheapest within a quarter (and two ticks) of the fewest refused: $fell ticks of the proof" "$TMP/err" &&
    [ "$fell" -lt "$nnn" ]
ok $? "no schedule passes: the fallback $word refuses $fell ticks of the proof, NNN $nnn"
# And not eight exact iterations for a tick fewer: Rajagopal 2016's
# adductor magnus (distal; dmm-osim's numbers), whose converged run refuses
# over a thousand ticks of the harsh gait and every candidate a handful
# (NNN 11, NNNNNNNN 10); the fewest alone took NNNNNNNN.
"$1/dmm-mkmuscle" --max-isometric-force 597.295081967214 --optimal-fibre-length 177.2 \
    --tendon-slack-length 87.3806954617727 --pennation 11.1557758960103 \
    --tendon-strain-at-f0 0.049 -o "$TMP/amag" >/dev/null
"$GEN" "$TMP/amag" --name g -o "$TMP" --set dt=0.001 --set integrator=bdf2 >/dev/null 2>"$TMP/err"
rc=$?
line=$(grep 'the cheapest within a quarter' "$TMP/err")
word=$(sed -n 's|^/\* schedule = \([NCB]*\) \*/$|\1|p' "$TMP/g_model.h")
fell=$(echo "$line" | sed -n 's/.*fewest refused: \([0-9]*\) ticks.*/\1/p')
fewest=$(echo "$line" | sed -n 's/.*the fewest \([0-9]*\) (\([NCB]*\)).*/\1/p')
least=$(echo "$line" | sed -n 's/.*the fewest [0-9]* (\([NCB]*\)).*/\1/p')
[ $rc -eq 0 ] && [ -n "$fell" ] && [ "$fell" -eq "$(total "$TMP/g_model.h")" ] &&
    [ "$fell" -le $((fewest + (fewest / 4 > 2 ? fewest / 4 : 2))) ] &&
    [ ${#word} -lt ${#least} ]
ok $? "the adductor magnus: the fallback $word ($fell ticks), not $least ($fewest ticks)"

finish
