#!/bin/sh
# The standard experiments of a muscle in a limb (docs/validation.md, "The
# standard experiments"), from short runs of their own: the physics each
# one must show - the force-length peak at l_opt once tendon stretch,
# pennation and the fibres' spread are accounted for; Hill's force-velocity
# at the fibres' own velocity; the quick release's velocity; inertia in a
# quick stretch only when it is fast; the tetanus's force slower than its
# activation; the work loop's sign; bdf2 on a driven run.  The laws are
# written out here again (SPEC.md section 3).  Prints TAP.
# usage: test_experiments.sh BUILD_DIR
set -u
B="$1"
DMM="$B/dmm"
MK="$B/dmm-mkmuscle"
EX="$(cd "$(dirname "$0")/../../examples" && pwd)"
EM="$EX/mtu-driven"
EI="$EX/mtu-isotonic"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# shellcheck source=tests/tap.sh
. "$(dirname "$0")/../tap.sh"

LAWS='
function fv(r) { return r <= -1 ? 0 : r <= 0 ? (1 + r) / (1 - 4 * r) : r <= 1 ? 2 - (1 - r) / (1 + 4 * r) : 2 }
function fv_inv(f) { return f <= 0 ? -1 : f <= 1 ? (f - 1) / (1 + 4 * f) : f < 2 ? (f - 1) / (9 - 4 * f) : 1 }
function fl(l,  v) { v = -6.25 * l * l + 12.5 * l - 5.25; return v > 0 ? v : 0 }
function abs(x) { return x < 0 ? -x : x }
function bad(s) { print "# " s; e = 1 }
'
VF=100.24    # v_max l_opt = 8 x 12.53 mm/s
VMTU=115.747 # VF / cos 30: the tendon end's speed of docs/validation.md

# Columns NAMES (comma-separated) of every row of a CSV, blank-separated.
cols() { # FILE NAMES
    awk -F, -v names="$2" '
        NR == 1 { n = split(names, want, ","); for (i = 1; i <= NF; i++) h[$i] = i
                  for (k = 1; k <= n; k++) if (!(want[k] in h)) { print "# no column " want[k]; exit 1 }
                  next }
        { s = ""; for (k = 1; k <= n; k++) s = s (k > 1 ? " " : "") $(h[want[k]]); print s }' "$1"
}
# A run of MODEL; on failure its message as a TAP comment.
drun() { # MODEL OUT SETTINGS...
    m=$1 o=$2
    shift 2
    "$DMM" run "$m" -o "$o" "$@" 2>"$TMP/err" || { sed 's/^/# /' "$TMP/err"; return 1; }
}

# -------------------------------------------------------------- the models
MG="--panels 4 --fibre-length 12.53 --sheath-length 40 --sheath-thickness 0.5 --pennation 30 --depth 7.1 \
--plateau 0.6 --end-depth 2.5 --tendon-length 23.25 --tendon-thickness 0.75 --tendon-width 3"
# shellcheck disable=SC2086
"$MK" $MG --bc isometric -o "$TMP/gi" >/dev/null 2>&1 && "$MK" $MG --bc isotonic --load 74.58 -o "$TMP/gt" >/dev/null 2>&1 &&
    for f in NODES.DAT CONNECT.DAT PANEL.DAT; do cmp -s "$TMP/gi/$f" "$EM/$f" && cmp -s "$TMP/gt/$f" "$EI/$f" || exit 1; done &&
    cmp -s "$TMP/gt/SUPPORT.DAT" "$EI/SUPPORT.DAT" &&
    grep -v '^#' "$EM/SUPPORT.DAT" | awk '{ s = s $1 $2 $3 ";" } END { exit s != "110;120;1020;1112;1120;" }'
ok $? "examples/mtu-driven and mtu-isotonic are dmm-mkmuscle's muscle (the doc's options), tendon end driven in x / free under a load"

# ------------------------------------------- 1. isometric force-length
# Static: the tendon end driven to u in 10 steps with the activation, held.
fl_run() { # A U
    printf '0 0\n0.1 %s\n' "$2" >"$TMP/fl-$2.txt"
    drun "$EM" "$TMP/fl$1-$2.csv" --set integrator=static --set dt=0.01 --set ramp_time=0.1 --set duration=0.12 \
        --set activation="$1" --set motion_file="$TMP/fl-$2.txt"
}
# u F lambda lambda_A sum_fL tendon_force-reaction(max over rows), last row
fl_row() { # A U
    awk -v u="$2" "$LAWS"'
        FNR == 1 { file++ }
        file <= 2 && (/^[ \t]*#/ || NF == 0) { next }
        file == 1 { x[$1] = $2; y[$1] = $3; next }
        file == 2 { nb++; bi[nb] = $1; bj[nb] = $2; d[nb] = $3; ty[nb] = $4; next }
        FNR == 1 { for (k = 1; k <= NF; k++) h[$k] = k; next }
        { last = $0; dd = abs($(h["tendon_force"]) - $(h["reaction11x"])); if (dd > dmax) dmax = dd }
        END { split(last, r, ",")
            for (b = 1; b <= nb; b++) if (ty[b] == 1) {
                i = bi[b]; j = bj[b]; dx0 = x[j] - x[i]; dy0 = y[j] - y[i]
                dx = dx0 + r[h["u" j "x"]] - r[h["u" i "x"]]; dy = dy0 + r[h["u" j "y"]] - r[h["u" i "y"]]
                lam = sqrt(dx * dx + dy * dy) / sqrt(dx0 * dx0 + dy0 * dy0); a = d[b] * d[b]
                sa += a; sal += a * lam; sfl += a * fl(lam) }
            printf "%s %s %s %.6f %.6f %.6g\n", u, r[h["muscle_force"]], r[h["fibre_length_norm"]], sal / sa, sfl / sa, dmax }' \
        "$EM/NODES.DAT" "$EM/CONNECT.DAT" FS=, "$TMP/fl$1-$2.csv"
}
FL_A="-2 -1 0 1 2 2.5 3 3.5 4 5 6 7"
FL_P="-2 0 1 3 5"
okr=0
: >"$TMP/fl1.txt"
: >"$TMP/fl0.txt"
for u in $FL_A; do fl_run 1 "$u" && fl_row 1 "$u" >>"$TMP/fl1.txt" || okr=1; done
for u in $FL_P; do fl_run 0 "$u" && fl_row 0 "$u" >>"$TMP/fl0.txt" || okr=1; done
ok $okr "force-length: $(echo "$FL_A" | wc -w) active and $(echo "$FL_P" | wc -w) passive static runs of the driven muscle-tendon unit"
awk "$LAWS"'NR == FNR { a[$1] = $2; next }
    { if ($1 <= 0 && abs($2) > 1e-3) bad("passive force " $2 " at u = " $1)
      if ($1 > 0 && $2 <= p + 0.1) bad("passive force not rising at u = " $1)
      if (a[$1] <= $2 + 1) bad("active " a[$1] " not above passive " $2 " at u = " $1); p = $2 }
    END { exit e }' "$TMP/fl1.txt" "$TMP/fl0.txt"
ok $? "force-length: the passive force is 0 to the rest length (the toe tendon goes slack), then rises; the active force exceeds it"
# The grid maximum of column C, refined by the parabola through it and
# its neighbours (evenly spaced there); prints every column interpolated
# at the vertex.
peak() { # FILE C
    awk -v c="$2" '{ n++; for (k = 1; k <= NF; k++) v[n, k] = $k; nf = NF }
        END { m = 2; for (i = 2; i < n; i++) if (v[i, c] > v[m, c]) m = i
            s = 0.5 * (v[m - 1, c] - v[m + 1, c]) / (v[m - 1, c] - 2 * v[m, c] + v[m + 1, c])
            j = s < 0 ? m - 1 : m; w = s < 0 ? 1 + s : s
            for (k = 1; k <= nf; k++) printf "%s%.6g", (k > 1 ? " " : ""), v[j, k] + w * (v[j + 1, k] - v[j, k])
            printf "\n" }' "$1"
}
# shellcheck disable=SC2046
set -- $(awk '$1 <= 5' "$TMP/fl1.txt" | peak /dev/stdin 2)
pk_u=$1 pk_f=$2 pk_l=$3
# shellcheck disable=SC2046
set -- $(awk '$1 <= 5' "$TMP/fl1.txt" | peak /dev/stdin 5)
fl_la=$4
awk -v u="$pk_u" -v l="$pk_l" -v la="$fl_la" "$LAWS"'BEGIN {
    if (u < 2.5 || u > 4) bad("active peak at u = " u)
    if (l < 1 || l > 1.08) bad("mean fibre length at the peak " l)
    if (abs(la - 1) > 0.01) bad("sum A f_L peaks at area-weighted lambda " la)
    exit e }'
ok $? "force-length: the active peak ($pk_f N) at u = $pk_u mm past the rest length, fibres at lambda = $pk_l (plain mean); their own sum A f_L peaks at area-weighted lambda = $fl_la"
awk "$LAWS"'{ f[$1] = $2; if ($6 > 1e-3) bad("tendon_force - reaction " $6 " at u = " $1) }
    END { if (!(f[6] < f[4] && f[6] < f[7])) bad("no dip: " f[4] " " f[6] " " f[7]); exit e }' "$TMP/fl1.txt"
ok $? "force-length: the active curve dips after its peak before the passive rise; tendon_force = reaction11x (static)"
# F_iso at a mean fibre length, from the active runs.
fiso() { # LAMBDA
    sort -g -k3 "$TMP/fl1.txt" | awk -v l="$1" 'NR > 1 && pl <= l && $3 >= l { printf "%.6f", pf + (l - pl) / ($3 - pl) * ($2 - pf); exit }
        { pl = $3; pf = $2 }'
}
FISO1=$(fiso 1)
F_REST=$(awk '$1 == 0 { print $2 }' "$TMP/fl1.txt")
F_U1=$(awk '$1 == 1 { print $2 }' "$TMP/fl1.txt")

# ------------------------------------------------- 2. force-velocity
# Ramps of the tendon end at q VMTU from u = 6 to -2 mm or back, after
# activating there; where the mean fibre length crosses 1: F / F_iso(1)
# against f_V(fibre r).
fv_run() { # INTEGRATOR Q
    end=$(awk -v q="$2" -v V="$VMTU" -v f="$TMP/fv-$2.txt" 'BEGIN { v = q * V; us = v < 0 ? 6 : -2; ue = v < 0 ? -2 : 6
        printf "0 0\n0.15 %g\n0.65 %g\n%.6f %g\n", us, us, 0.65 + (ue - us) / v, ue >f; printf "%.6f", 0.65 + (ue - us) / v }')
    drun "$EM" "$TMP/fv-$1-$2.csv" --set integrator="$1" --set dt=0.001 --set duration="$end" --set motion_file="$TMP/fv-$2.txt" &&
        cols "$TMP/fv-$1-$2.csv" t,muscle_force,fibre_velocity_norm,fibre_length_norm | awk -v q="$2" '
            $1 > 0.65 && n++ && (pl - 1) * ($4 - 1) <= 0 { w = (1 - pl) / ($4 - pl)
                printf "%s %.6f %.6f\n", q, pf + w * ($2 - pf), pr + w * ($3 - pr); found = 1; exit }
            { pf = $2; pr = $3; pl = $4 } END { exit !found }'
}
okr=0
: >"$TMP/fv.txt"
for q in -1 -0.25 0.25 1; do fv_run velocity "$q" >>"$TMP/fv.txt" || okr=1; done
fv_run bdf2 0.25 >"$TMP/fv-bdf2.txt" || okr=1
ok $okr "force-velocity: isovelocity ramps at -1, -0.25, 0.25, 1 x $VMTU mm/s (velocity) and 0.25 (bdf2) cross l_opt"
awk -v fi="$FISO1" -v V="$VMTU" -v vf="$VF" "$LAWS"'{ x = $2 / fi
        if (abs(x - fv($3)) > 0.02) bad("q = " $1 ": F/F_iso " x " against f_V(" $3 ") = " fv($3))
        if (abs($3) >= abs($1 * V / vf)) bad("q = " $1 ": fibres as fast as the tendon end")
        if (NR > 1 && $2 <= pf) bad("force not rising with the speed at q = " $1); pf = $2 }
    END { exit e }' "$TMP/fv.txt"
ok $? "force-velocity: F / F_iso(l_opt) within 0.02 of Hill's f_V at the fibres' own velocity, which is below the tendon end's; force rises with speed"
sed 's/^/# /' "$TMP/fv.txt"
awk 'NR == FNR { if ($1 == 0.25) f = $2; next } { r = ($2 - f) / f; exit !(r < 0.005 && r > -0.005) }' "$TMP/fv.txt" "$TMP/fv-bdf2.txt"
ok $? "force-velocity: bdf2 and velocity agree within 0.5 % (inertia plays no part)"

# --------------------------------------------------- 3. quick release
# The load rises to F_REST with the activation, is held to 0.8 s, then
# stepped to f F_REST in 1 ms; 5 ms later the fibres' r against Hill's.
okr=0
: >"$TMP/qr.txt"
for f in 0.6 0.2; do
    printf '0 0\n0.05 %s\n0.8 %s\n0.801 %s\n' "$F_REST" "$F_REST" "$(awk -v a="$F_REST" -v f="$f" 'BEGIN { print a * f }')" \
        >"$TMP/qr-$f.txt"
    drun "$EI" "$TMP/qr-$f.csv" --set duration=0.82 --set load_file="$TMP/qr-$f.txt" || okr=1
    cols "$TMP/qr-$f.csv" t,u11x,muscle_force,fibre_length_norm,fibre_velocity_norm | awk -v f="$f" '
        function at(s) { return $1 > s - 1e-7 && $1 < s + 1e-7 }
        at(0.8) { u0 = $2 } at(0.801) { u1 = $2 } at(0.804) { u4 = $2 } at(0.806) { u6 = $2 } at(0.805) { F = $3; l = $4; r = $5 }
        END { printf "%s %.6f %.6f %.6f %.6f %.6f\n", f, F, l, r, (u6 - u4) / 0.002, u1 - u0 }' >>"$TMP/qr.txt"
done
ok $okr "quick release: the isotonic load stepped from F0 = $F_REST N to 0.6 and 0.2 F0 (load_file, bdf2)"
while read -r f F l r v rec; do
    echo "$f $F $l $r $v $rec $(fiso "$l")"
done <"$TMP/qr.txt" >"$TMP/qr2.txt"
awk -v vf="$VF" "$LAWS"'{ p = fv_inv($2 / $7)
        if (abs($4 - p) > 0.01 + 0.05 * abs(p)) bad("F1 = " $1 " F0: r " $4 " against Hill " p)
        if ($6 > -0.2) bad("F1 = " $1 " F0: no recoil (" $6 " mm)")
        if (abs($5 / vf) <= abs($4)) bad("F1 = " $1 " F0: tendon end " $5 " mm/s not faster than the fibres")
        if (NR > 1 && $4 >= pr) bad("the lighter load does not shorten faster"); pr = $4 }
    END { exit e }' "$TMP/qr2.txt"
ok $? "quick release: 5 ms after the step the fibres shorten at Hill's f_V^-1(F1 / F_iso) within 0.01 + 5 %; the tendon end recoils and moves faster"
sed 's/^/# /' "$TMP/qr2.txt"

# --------------------------------------------------- 4. quick stretch
# Held at the rest length to 0.3 s, then 1 mm in T: bdf2, massless bdf2,
# velocity; peak force and inertia's part of it.
okr=0
: >"$TMP/qs.txt"
for T in 0.005 0.001; do
    printf '0 0\n0.3 0\n%s 1\n' "$(awk -v T="$T" 'BEGIN { print 0.3 + T }')" >"$TMP/qs-$T.txt"
    for c in "bdf2 1e-9" "bdf2 1e-15" "velocity 1e-9"; do
        # shellcheck disable=SC2086
        set -- $c
        drun "$EM" "$TMP/qs.csv" --set integrator="$1" --set density="$2" --set dt="$(awk -v T="$T" 'BEGIN { print T / 10 }')" \
            --set duration=0.31 --set motion_file="$TMP/qs-$T.txt" || okr=1
        cols "$TMP/qs.csv" t,muscle_force | awk -v k="$T $1 $2" '$1 < 0.3 - 1e-9 { f0 = $2 } $2 > fm { fm = $2 }
            END { printf "%s %.6f %.6f\n", k, f0, fm }' >>"$TMP/qs.txt"
    done
done
drun "$EM" "$TMP/qs-long.csv" || okr=1
ok $okr "quick stretch: 1 mm in 5 ms and in 1 ms of the active muscle, bdf2, bdf2 without mass, velocity; the example's own run"
awk "$LAWS"'{ f0[$1, $2 $3] = $4; fm[$1, $2 $3] = $5; r = $5 / $4; if (r < 1.4 || r > 2) bad($0 ": peak / before " r) }
    END { for (k = 1; k <= 2; k++) { T = k == 1 ? "0.005" : "0.001"
            part = (fm[T, "bdf21e-9"] - fm[T, "bdf21e-15"]) / fm[T, "bdf21e-15"]
            nm = (fm[T, "bdf21e-15"] - fm[T, "velocity1e-9"]) / fm[T, "velocity1e-9"]
            if (abs(nm) > 0.005) bad(T ": massless bdf2 and velocity differ by " nm)
            if (T == "0.005" && abs(part) > 0.005) bad("5 ms: inertia part " part)
            if (T == "0.001" && (part < 0.005 || part > 0.05)) bad("1 ms: inertia part " part)
            printf "# stretch in %s s: inertia %+.4f of the peak\n", T, part }
          exit e }' "$TMP/qs.txt"
ok $? "quick stretch: the peak is 1.4-2 times the force before; inertia adds < 0.5 % to it in a 5 ms stretch and 0.5-5 % in a 1 ms one"
f=$(cols "$TMP/qs-long.csv" muscle_force | tail -1)
awk -v f="$f" -v s="$F_U1" 'BEGIN { exit !((f - s) / s < 1e-3 && (s - f) / s < 1e-3) }'
ok $? "quick stretch: the force relaxes to the static isometric force 1 mm longer ($f N against $F_U1 N)"

# ------------------------------------------------------------ 5. tetanus
printf '0 0\n' >"$TMP/hold.txt"
printf '0 0\n0.05 0\n0.051 1\n0.55 1\n0.551 0\n' >"$TMP/tet.txt"
drun "$EM" "$TMP/tet.csv" --set dt=0.001 --set duration=1.2 --set activation_dynamics=first_order \
    --set excitation_file="$TMP/tet.txt" --set motion_file="$TMP/hold.txt"
ok $? "tetanus: excitation on at 0.05 s, off at 0.55 s, first-order activation dynamics, isometric at the rest length (bdf2)"
cols "$TMP/tet.csv" t,activation,muscle_force | awk -v fs="$F_REST" "$LAWS"'
    { n++; t[n] = $1; v[2, n] = $2; v[3, n] = $3; if ($1 <= 0.5505) { top[2] = $2; top[3] = $3 }
      if ($3 > fs * 1.001) over = $3 }
    function cross(c, lvl, t0, dir,   k) {
        for (k = 2; k <= n; k++) if (t[k] > t0 && (dir > 0 ? v[c, k - 1] < lvl && v[c, k] >= lvl : v[c, k - 1] > lvl && v[c, k] <= lvl))
            return t[k - 1] + (lvl - v[c, k - 1]) / (v[c, k] - v[c, k - 1]) * (t[k] - t[k - 1])
        return -1 }
    END { for (c = 2; c <= 3; c++) { rise[c] = cross(c, 0.9 * top[c], 0.05, 1) - cross(c, 0.1 * top[c], 0.05, 1)
                                    fall[c] = cross(c, 0.1 * top[c], 0.55, -1) - cross(c, 0.9 * top[c], 0.55, -1) }
          printf "# rise: activation %.4f s, force %.4f s; fall: %.4f s, %.4f s\n", rise[2], rise[3], fall[2], fall[3]
          if (rise[3] < 2 * rise[2]) bad("force rises too fast")
          if (fall[3] < fall[2]) bad("force falls faster than the activation")
          if (over) bad("force " over " above the static " fs)
          if (abs(top[3] - fs) > 1e-3 * fs) bad("force " top[3] " not the static " fs)
          exit e }'
ok $? "tetanus: the force rises more than twice as slowly as the activation, falls no faster, reaches the static isometric force without overshoot"

# ---------------------------------------------------------- 6. work loop
awk 'BEGIN { for (i = 0; i <= 2000; i++) printf "%.3f %.6f\n", i / 1000, 1.5 * (1 - cos(4 * 3.14159265358979 * i / 1000)) }' \
    >"$TMP/wl.txt"
okr=0
for ph in 0.2 0.45 none; do
    if [ $ph = none ]; then printf '0 0\n' >"$TMP/wl-$ph.txt"; else
        awk -v on=$ph 'BEGIN { print "0 0"; for (s = on; s < 2; s += 0.5) printf "%g 0\n%g 1\n%g 1\n%g 0\n", s, s + 0.001, s + 0.15, s + 0.151 }' \
            >"$TMP/wl-$ph.txt"
    fi
    drun "$EM" "$TMP/wl-$ph.csv" --set dt=0.001 --set duration=2 --set activation_dynamics=first_order \
        --set excitation_file="$TMP/wl-$ph.txt" --set motion_file="$TMP/wl.txt" || okr=1
done
ok $okr "work loop: 2 Hz, 3 mm peak to peak, bursts in shortening, in lengthening, none (bdf2)"
for ph in 0.2 0.45 none; do
    printf '%s ' $ph
    cols "$TMP/wl-$ph.csv" t,u11x,reaction11x | awk '
        NR > 1 { c = int(($1 - 1e-9) / 0.5); w[c] += -0.5 * ($3 + pf) * ($2 - pu) } { pu = $2; pf = $3 }
        END { printf "%.6f %.6f\n", w[2], w[3] }'
done >"$TMP/wl-work.txt"
sed 's/^/# burst from, work of cycles 3 and 4 (mJ): /' "$TMP/wl-work.txt"
awk "$LAWS"'{ w[$1] = $3; if ($1 != "none" && abs($3 - $2) > 1e-3 * abs($3)) bad($1 ": cycles differ") }
    END { if (!(w["0.2"] > 10)) bad("no positive work in shortening")
          if (!(w["0.45"] < -10)) bad("no negative work in lengthening")
          if (abs(w["none"]) > 1e-3) bad("passive loop work " w["none"])
          exit e }' "$TMP/wl-work.txt"
ok $? "work loop: net work (-closed integral F du) positive with the burst in shortening, negative in lengthening, 0 passive; periodic"

# ------------------------------------- inertial integrators, driven runs
EA="$EX/appendix-b-driven"
okr=0
drun "$EA" "$TMP/ab-ref.csv" --set integrator=velocity --set dt=0.0001 || okr=1
for c in wilson newmark bdf2; do drun "$EA" "$TMP/ab-$c.csv" --set integrator=$c || okr=1; done
drun "$EA" "$TMP/ab-m0.csv" --set density=1e-15 || okr=1
printf '0 0\n0.03 0\n0.05 0.4\n' >"$TMP/mtu-drive.txt"
for c in "ref velocity 0.0001" "bdf2 bdf2 0.002"; do
    # shellcheck disable=SC2086
    set -- $c
    drun "$EM" "$TMP/mtu-$1.csv" --set integrator="$2" --set dt="$3" --set ramp_time=0.02 --set duration=0.08 \
        --set motion_file="$TMP/mtu-drive.txt" || okr=1
done
EF="$EX/drive-free-body"
drun "$EF" "$TMP/fb-ref.csv" --set integrator=velocity --set dt=0.0001 || okr=1
drun "$EF" "$TMP/fb-vel.csv" --set integrator=velocity || okr=1
ok $okr "integrators: appendix-b-driven, mtu-driven and drive-free-body, each against velocity at 0.1 ms"
# Largest |F / F_ref - 1| from T0 on, and the largest committed drift.
dev() { # RUN REF T0 COLUMN
    awk -F, -v t0="$3" -v c="$4" 'FNR == 1 { f++; for (i = 1; i <= NF; i++) h[f, $i] = i; next }
        { k = sprintf("%.5f", $1) } f == 1 { r[k] = $(h[1, c]); next }
        { d = $(h[2, "constraint"]); if (d > cm) cm = d }
        $1 > t0 - 1e-9 && (k in r) { e = $(h[2, c]) / r[k] - 1; if (e < 0) e = -e; if (e > m) m = e }
        END { printf "%.6f %.3g\n", m, cm }' "$2" "$1"
}
# shellcheck disable=SC2046
set -- $(dev "$TMP/ab-bdf2.csv" "$TMP/ab-ref.csv" 0.03 muscle_force)
b=$1 bc=$2
w=$(dev "$TMP/ab-wilson.csv" "$TMP/ab-ref.csv" 0.03 muscle_force | cut -d' ' -f1)
nw=$(dev "$TMP/ab-newmark.csv" "$TMP/ab-ref.csv" 0.03 muscle_force | cut -d' ' -f1)
awk -v b="$b" -v bc="$bc" -v w="$w" -v n="$nw" 'BEGIN { exit !(b < 0.015 && b <= w && b <= n && bc < 1e-5) }'
ok $? "integrators: on appendix B at 2 ms bdf2 is within 1.5 % of the inertia-free force ($b), no worse than wilson ($w) or newmark ($nw), V/V0 = 1 within $bc"
m=$(dev "$TMP/ab-m0.csv" "$TMP/ab-bdf2.csv" 0.03 muscle_force | cut -d' ' -f1)
awk -v m="$m" 'BEGIN { exit !(m < 1e-3) }'
ok $? "integrators: bdf2 without mass gives the force with mass within 0.1 % ($m): the masses play no part at 2 ms"
m=$(dev "$TMP/mtu-bdf2.csv" "$TMP/mtu-ref.csv" 0.03 muscle_force | cut -d' ' -f1)
awk -v m="$m" 'BEGIN { exit !(m < 0.005) }'
ok $? "integrators: on the muscle-tendon unit, driven through its tendon, bdf2 at 2 ms is within 0.5 % of the inertia-free force ($m)"
m=$(dev "$TMP/fb-vel.csv" "$TMP/fb-ref.csv" 0.02 force1 | cut -d' ' -f1)
awk -v m="$m" 'BEGIN { exit !(m < 0.02) }'
ok $? "integrators: the free body dragged by its driven node, velocity at 2 ms: the fibre's force goes on as without the drive ($m)"

finish
