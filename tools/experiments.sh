# tools/experiments.sh - the standard experiments of a muscle in a limb
# (issue 18; docs/validation.md, "The standard experiments"), sourced by
# tools/validation.sh after the thesis chapter: it uses that script's DMM,
# W, FIG, run() and column().  Every run's CSV goes to $W/exp; the tables
# go to $W/blocks/<name>.md and the figures to $FIG.
EM=examples/mtu-driven
EI=examples/mtu-isotonic
EA=examples/appendix-b-driven
EF=examples/drive-free-body
X="$W/exp"
mkdir -p "$X"

# A file under $W as a model directory's input file names it: relative
# to the model directory (examples/NAME), so that the doc's commands are
# the same in every copy of the tree.
from_model() { case $1 in /*) echo "$1" ;; *) echo "../../$1" ;; esac; }

# Runs a sweep, a shell loop written as one line, and logs the line for
# the doc's list of commands instead of each of its runs.
run_loop() {
    printf '%s\n' "$1" >>"$W/commands.txt"
    eval "$1"
}

# SPEC.md section 3, for awk programs: f_V, its inverse on (0, 2), the
# parabola f_L and the thesis passive f_P.
LAWS='
function fv(r) { return r <= -1 ? 0 : r <= 0 ? (1 + r) / (1 - 4 * r) : r <= 1 ? 2 - (1 - r) / (1 + 4 * r) : 2 }
function fv_inv(f) { return f <= 0 ? -1 : f <= 1 ? (f - 1) / (1 + 4 * f) : f < 2 ? (f - 1) / (9 - 4 * f) : 1 }
function fl(l,  v) { v = -6.25 * l * l + 12.5 * l - 5.25; return v > 0 ? v : 0 }
function fp(l,  c) { c = 3.289e-6 * exp(9.037 * (l < 1.72 ? l : 1.72))
    return c - 0.02766 + (l > 1.72 ? 9.037 * c * (l - 1.72) : 0) }
function abs(x) { return x < 0 ? -x : x }
'

# Columns NAMES (comma-separated) of every row of a CSV, blank-separated.
cols() { # FILE NAMES
    awk -F, -v names="$2" '
        NR == 1 { n = split(names, want, ","); for (i = 1; i <= NF; i++) h[$i] = i
                  for (k = 1; k <= n; k++) if (!(want[k] in h)) { print "no column " want[k] >"/dev/stderr"; exit 1 }
                  next }
        { s = ""; for (k = 1; k <= n; k++) s = s (k > 1 ? " " : "") $(h[want[k]]); print s }' "$1"
}

# Per-fibre figures of the last row of a CSV of MODEL: the area-weighted
# mean of l/l_opt (lambda0 = 1, so l_opt = l0), and sigma_max times the
# sums of A f_L(lambda) and of A f_L(lambda) cos(theta), theta the
# fibre's angle to the line of action (x).
fibre_sums() { # MODEL CSV
    awk -v sig=0.4 "$LAWS"'
        FNR == 1 { file++ }
        file <= 2 && (/^[ \t]*#/ || NF == 0) { next }
        file == 1 { x[$1] = $2; y[$1] = $3; next }
        file == 2 { nb++; bi[nb] = $1; bj[nb] = $2; d[nb] = $3; ty[nb] = $4; next }
        FNR == 1 { for (k = 1; k <= NF; k++) h[$k] = k; next }
        { last = $0 }
        END {
            split(last, r, ",")
            for (b = 1; b <= nb; b++) if (ty[b] == 1) {
                i = bi[b]; j = bj[b]; dx0 = x[j] - x[i]; dy0 = y[j] - y[i]
                dx = dx0 + r[h["u" j "x"]] - r[h["u" i "x"]]; dy = dy0 + r[h["u" j "y"]] - r[h["u" i "y"]]
                l = sqrt(dx * dx + dy * dy); lam = l / sqrt(dx0 * dx0 + dy0 * dy0)
                a = 3.14159265358979 * d[b] * d[b] / 4
                sa += a; sal += a * lam; sfl += a * fl(lam); sflc += a * fl(lam) * abs(dx) / l
            }
            printf "%.6f %.4f %.4f\n", sal / sa, sig * sfl, sig * sflc
        }' "$1/NODES.DAT" "$1/CONNECT.DAT" FS=, "$2"
}

# At the row of a CSV of MODEL nearest time T: the mean of the fibres' own
# f_V(r_b), weighted by A_b f_L(lambda_b) (what the fibres' active forces
# add up to, each at its own velocity), the slowest and fastest r_b, and
# the fibres' passive force along the line of action, sigma_max sum A_b
# f_P(lambda_b) cos(theta_b) (N).
fibre_fv() { # MODEL CSV T
    awk -v t="$3" -v vmax=8 "$LAWS"'
        FNR == 1 { file++ }
        file <= 2 && (/^[ \t]*#/ || NF == 0) { next }
        file == 1 { x[$1] = $2; y[$1] = $3; next }
        file == 2 { nb++; bi[nb] = $1; bj[nb] = $2; d[nb] = $3; ty[nb] = $4; next }
        FNR == 1 { for (k = 1; k <= NF; k++) h[$k] = k; next }
        !got || abs($1 - t) < best { best = abs($1 - t); row = $0; got = 1 }
        END {
            split(row, r, ","); lo = 1e9; hi = -1e9
            for (b = 1; b <= nb; b++) if (ty[b] == 1) {
                l0 = sqrt((x[bj[b]] - x[bi[b]]) ^ 2 + (y[bj[b]] - y[bi[b]]) ^ 2)
                lam = r[h["length" b]] / l0; rb = r[h["velocity" b]] / (vmax * l0)
                a = 3.14159265358979 * d[b] * d[b] / 4; w = a * fl(lam); sw += w; swf += w * fv(rb)
                dx = x[bj[b]] - x[bi[b]] + r[h["u" bj[b] "x"]] - r[h["u" bi[b] "x"]]
                sp += 0.4 * a * fp(lam) * abs(dx) / r[h["length" b]]
                if (rb < lo) lo = rb; if (rb > hi) hi = rb
            }
            printf "%.4f %+.4f %+.4f %.4f\n", swf / sw, lo, hi, sp
        }' "$1/NODES.DAT" "$1/CONNECT.DAT" FS=, "$2"
}

# The first local maximum of column C of a whitespace table (rows in
# increasing column 1), refined by the parabola through it and its
# neighbours; prints column 1 there and every column interpolated.
peak() { # FILE C
    awk -v c="$2" '
        { n++; for (k = 1; k <= NF; k++) v[n, k] = $k; nf = NF }
        END {
            for (i = 2; i < n; i++) if (v[i, c] >= v[i - 1, c] && v[i, c] > v[i + 1, c]) break
            y0 = v[i - 1, c]; y1 = v[i, c]; y2 = v[i + 1, c]
            s = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
            j = s < 0 ? i - 1 : i; w = s < 0 ? 1 + s : s
            for (k = 1; k <= nf; k++) printf "%s%.6g", (k > 1 ? " " : ""), v[j, k] + w * (v[j + 1, k] - v[j, k])
            printf "\n" }' "$1"
}

# ------------------------------------------------- the muscle-tendon unit
L0=$(awk '!/^[ \t]*#/ && NF { if (!x1) x1 = $2 + 1e-300; x = $2 } END { printf "%.4f", x - x1 }' $EM/NODES.DAT)
LF0=12.53
A0=30
# v_max l_opt (mm/s), and the insertion speed at which fibres shortening
# in step with it at the rest pennation would reach it.
VF=$(awk -v l="$LF0" 'BEGIN { printf "%.4f", 8 * l }')
VMTU=$(awk -v v="$VF" -v a="$A0" 'BEGIN { printf "%.4f", v / cos(a * 3.14159265358979 / 180) }')

# ------------------------------------ 1. isometric force-length, static
mkdir -p "$X/fl"
FL_U=$(awk 'BEGIN { for (u = -4; u <= 10.0001; u += 0.25) printf "%s%g", (u > -4 ? " " : ""), u }')
run_loop "for u in $FL_U; do printf '0 0\\n0.1 %s\\n' \$u >$X/fl/motion-\$u.txt; for a in 0 1; do $DMM run $EM -o $X/fl/a\$a-\$u.csv --set integrator=static --set dt=0.01 --set ramp_time=0.1 --set duration=0.12 --set activation=\$a --set motion_file=$(from_model "$X/fl")/motion-\$u.txt; done; done"
: >"$X/fl.txt"
for u in $FL_U; do
    # u F_active F_passive lambda_active lambda_passive lambda_A sum_fL sum_fLcos
    # alpha1..4 mean, tendon strain, tendon force, reaction (active)
    a1=$(cols "$X/fl/a1-$u.csv" muscle_force,fibre_length_norm,alpha1,alpha2,alpha3,alpha4,tendon_strain,tendon_force,reaction11x | tail -1)
    a0=$(cols "$X/fl/a0-$u.csv" muscle_force,fibre_length_norm | tail -1)
    echo "$u $a1 $a0 $(fibre_sums $EM "$X/fl/a1-$u.csv")" | awk '{
        printf "%s %s %s %s %s %s %s %s %.4f %s %s %s\n", $1, $2, $11, $3, $12, $13, $14, $15,
            ($4 + $5 + $6 + $7) / 4, $8, $9, $10 }' >>"$X/fl.txt"
done
# columns of fl.txt: 1 u, 2 F active, 3 F passive, 4 lambda active,
# 5 lambda passive, 6 lambda_A active, 7 sigma sum A f_L, 8 the same
# times cos, 9 mean pennation (deg), 10 tendon strain, 11 tendon force,
# 12 reaction
awk '{ print $0, $2 - $3 }' "$X/fl.txt" >"$X/fl-diff.txt"
FL_PEAK=$(peak "$X/fl.txt" 2)
FL_PEAK_DIFF=$(peak "$X/fl-diff.txt" 13)
FL_PEAK_FL=$(peak "$X/fl.txt" 7)
FL_PEAK_FLC=$(peak "$X/fl.txt" 8)
# The isometric force at a mean fibre length (active runs, interpolated):
# the F_iso(lambda) of experiments 2 and 3.
awk '{ print $4, $2 }' "$X/fl.txt" | sort -g >"$X/fiso.txt"
fiso() { # LAMBDA
    awk -v l="$1" 'NR > 1 && pl <= l && $1 >= l { printf "%.6f", pf + (l - pl) / ($1 - pl) * ($2 - pf); exit }
        { pl = $1; pf = $2 }' "$X/fiso.txt"
}
FISO1=$(fiso 1)
F_REST=$(awk '$1 == 0 { print $2 }' "$X/fl.txt")
{
    echo "| stretch u (mm) | MTU length (mm) | active: force (N) | passive: force (N) | active − passive (N) | active: fibre λ̄ (CSV mean) | area-weighted λ | passive: λ̄ | pennation, active (deg) | tendon strain, active | tendon_force − reaction (N) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|"
    awk -v l0="$L0" '$1 == int($1) { printf "| %g | %.2f | %.2f | %.2f | %.2f | %.4f | %.4f | %.4f | %.2f | %.4f | %.1e |\n",
        $1, l0 + $1, $2, $3, $2 - $3, $4, $6, $5, $9, $10, $11 - $12 }' "$X/fl.txt"
} >"$W/blocks/table-fl.md"
{
    echo "| peak of | stretch u (mm) | force there (N) | fibre λ̄ (CSV mean) | area-weighted λ | pennation (deg) |"
    echo "|---|---|---|---|---|---|"
    echo "$FL_PEAK_FL" | awk '{ printf "| σ_max Σ A f_L(λ): the fibres'"'"' own active force, along themselves | %.3f | %.2f | %.4f | %.4f | %.2f |\n", $1, $7, $4, $6, $9 }'
    echo "$FL_PEAK_FLC" | awk '{ printf "| σ_max Σ A f_L(λ) cos θ: the same along the line of action | %.3f | %.2f | %.4f | %.4f | %.2f |\n", $1, $8, $4, $6, $9 }'
    echo "$FL_PEAK" | awk '{ printf "| the active muscle-tendon force (muscle_force, active run) | %.3f | %.2f | %.4f | %.4f | %.2f |\n", $1, $2, $4, $6, $9 }'
    echo "$FL_PEAK_DIFF" | awk '{ printf "| active − passive at the same muscle-tendon length | %.3f | %.2f | %.4f | %.4f | %.2f |\n", $1, $13, $4, $6, $9 }'
} >"$W/blocks/table-fl-peaks.md"
for c in 2 3 13; do
    { echo "t,force"; awk -v c="$c" '{ printf "%s,%s\n", $1, $c }' "$X/fl-diff.txt"; } >"$X/fl-$c.csv"
done
run "$DMM" plot series "$X/fl-2.csv=active (full activation)" "$X/fl-3.csv=passive (activation 0)" \
    "$X/fl-13.csv=active − passive" --column force --xmin -4.5 --xmax 10.5 \
    --xlabel "stretch of the muscle-tendon unit from its rest length (mm)" \
    --ylabel "force at the tendon end (N)" -o "$FIG/mtu_force_length.svg" \
    --title "Isometric force-length of the muscle-tendon unit (static runs)"

# ----------------------------------------- 2. force-velocity, isovelocity
# Ramps of the tendon end at q * VMTU through the length where the fibres
# are at l_opt: from u = 6 mm down to -2 mm (shortening) or up from -2
# mm (lengthening), after the muscle has been activated and held there;
# velocity (no inertia) and dt = 0.5 ms.  Where the mean fibre length
# crosses 1 (interpolated between rows) the force is compared with
# F_iso(1) f_V(r), r = fibre_velocity_norm there.
mkdir -p "$X/fv"
FV_Q="-1 -0.75 -0.5 -0.25 -0.1 0.1 0.25 0.5 0.75 1"
# Writes the motion of speed q to $X/fv/motion-q.txt; prints the run's end.
fv_motion() { # Q
    awk -v q="$1" -v V="$VMTU" -v f="$X/fv/motion-$1.txt" 'BEGIN {
        v = q * V; us = v < 0 ? 6 : -2; ue = v < 0 ? -2 : 6; T = (ue - us) / v
        printf "# t u11x (mm): to %g mm while activating, held, then %g mm/s to %g mm\n0 0\n0.15 %g\n0.65 %g\n%.6f %g\n",
            us, v, ue, us, us, 0.65 + T, ue >f
        printf "%.6f", 0.65 + T }'
}
fv_cross() { # CSV: t F r lambda where lambda crosses 1 after 0.65 s
    cols "$1" t,muscle_force,fibre_velocity_norm,fibre_length_norm | awk '
        $1 > 0.65 && n++ && (pl - 1) * ($4 - 1) <= 0 { w = (1 - pl) / ($4 - pl)
            printf "%.6f %.6f %.6f\n", pt + w * ($1 - pt), pf + w * ($2 - pf), pr + w * ($3 - pr); found = 1; exit }
        { pt = $1; pf = $2; pr = $3; pl = $4 }
        END { if (!found) exit 1 }'
}
: >"$X/fv.txt"
for q in $FV_Q; do
    end=$(fv_motion "$q")
    run "$DMM" run $EM -o "$X/fv/velocity-$q.csv" --set integrator=velocity --set dt=0.0005 \
        --set duration="$end" --set motion_file="$(from_model "$X/fv")/motion-$q.txt"
    c=$(fv_cross "$X/fv/velocity-$q.csv")
    echo "$q velocity $c $(fibre_fv $EM "$X/fv/velocity-$q.csv" "${c%% *}")" >>"$X/fv.txt"
done
for q in -0.5 0.5; do
    end=$(fv_motion "$q")
    run "$DMM" run $EM -o "$X/fv/bdf2-$q.csv" --set integrator=bdf2 --set dt=0.0005 \
        --set duration="$end" --set motion_file="$(from_model "$X/fv")/motion-$q.txt"
    c=$(fv_cross "$X/fv/bdf2-$q.csv")
    echo "$q bdf2 $c $(fibre_fv $EM "$X/fv/bdf2-$q.csv" "${c%% *}")" >>"$X/fv.txt"
done
{
    echo "| insertion speed (mm/s) | its r = v/(v_max ℓ_opt) | integrator | t at λ̄ = 1 (s) | force (N) | fibre r̄ (fibre_velocity_norm) | fibres' r, slowest … fastest | F / F_iso(λ̄ = 1) | f_V(r̄) | difference | the fibres' own f_V, weighted | f_V(insertion's r) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
    awk -v V="$VMTU" -v vf="$VF" -v fi="$FISO1" "$LAWS"'{ v = $1 * V
        printf "| %.1f | %+.3f | %s | %.4f | %.2f | %+.4f | %+.3f … %+.3f | %.4f | %.4f | %+.4f | %.4f | %.4f |\n",
            v, v / vf, $2, $3, $4, $5, $7, $8, $4 / fi, fv($5), $4 / fi - fv($5), $6, fv(v / vf) }' "$X/fv.txt"
} >"$W/blocks/table-fv.md"

awk "$LAWS"'BEGIN { print "t,fv"; for (i = -110; i <= 110; i++) printf "%g,%.6f\n", i / 100, fv(i / 100) }' >"$X/fv-hill.csv"
{ echo "t,fv"; awk -v fi="$FISO1" '$2 == "velocity" { printf "%.6f,%.6f\n", $5, $4 / fi }' "$X/fv.txt" | sort -g; } >"$X/fv-fibre.csv"
{ echo "t,fv"; awk -v fi="$FISO1" -v V="$VMTU" -v vf="$VF" '$2 == "velocity" { printf "%.6f,%.6f\n", $1 * V / vf, $4 / fi }' "$X/fv.txt" | sort -g; } \
    >"$X/fv-insertion.csv"

# ------------------------------------------------------- 3. quick release
# examples/mtu-isotonic: the load on the free tendon end rises with the
# activation to F0, the isometric force at the rest length (experiment
# 1), is held to 0.8 s, then stepped down to f F0 within one 1 ms step;
# bdf2 (the free end needs its mass: the toe tendon is slack at rest).
# 5 ms after the step (when bdf2 has damped the tendon end's recoil) the
# fibres' velocity is compared with Hill's: f_V(r) = F1 / F_iso(lambda).
mkdir -p "$X/qr"
QR_F="0.8 0.6 0.4 0.2 0.05"
QR_T=0.8
QR_M=0.805
: >"$X/qr.txt"
for f in $QR_F; do
    awk -v f0="$F_REST" -v f="$f" -v t="$QR_T" 'BEGIN {
        printf "# t load1 (N): to F0 = %.4f N with the activation, held, then %g F0\n0 0\n0.05 %.4f\n%g %.4f\n%g %.4f\n",
            f0, f, f0, t, f0, t + 0.001, f * f0 }' >"$X/qr/load-$f.txt"
    run "$DMM" run $EI -o "$X/qr/$f.csv" --set duration=0.85 --set load_file="$(from_model "$X/qr")/load-$f.txt"
    # at the step, and 4, 5, 6 ms after it: t u F lambda r
    row=$(cols "$X/qr/$f.csv" t,u11x,muscle_force,fibre_length_norm,fibre_velocity_norm |
        awk -v t="$QR_T" 'function at(s) { return $1 > t + s - 1e-7 && $1 < t + s + 1e-7 }
            at(0) { u0 = $2; l0 = $4 } at(0.004) { u4 = $2 } at(0.006) { u6 = $2 }
            at(0.005) { u5 = $2; F = $3; l = $4; r = $5 }
            END { v = (u6 - u4) / 0.002; printf "%.6f %.6f %.6f %.6f %.6f %.6f", F, l0, l, r, v, u5 - 0.005 * v - u0 }')
    echo "$f $row $(fiso "$(echo "$row" | cut -d' ' -f3)") $(fibre_fv $EI "$X/qr/$f.csv" "$QR_M")" >>"$X/qr.txt"
done
# columns of qr.txt: f, F1, lambda at the step, lambda and r 5 ms after,
# the tendon end's velocity (mm/s), its recoil (mm), F_iso(lambda), then
# fibre_fv's four
{
    echo "| load after the step F1 / F0 | F1 (N) | λ̄ at the step | λ̄ 5 ms after | F_iso(λ̄) (N) | fibre r̄, 5 ms after | Hill: f_V⁻¹(F1 / F_iso(λ̄)) | difference | fibres' r, slowest … fastest | fibres' passive force (N) | tendon end's velocity (mm/s) | the same / (v_max ℓ_opt) | its elastic recoil at the step (mm) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    awk -v vf="$VF" "$LAWS"'{ p = fv_inv($2 / $8)
        printf "| %g | %.2f | %.4f | %.4f | %.2f | %+.4f | %+.4f | %+.4f | %+.3f … %+.3f | %.2f | %.1f | %+.3f | %.3f |\n",
            $1, $2, $3, $4, $8, $5, p, $5 - p, $10, $11, $12, $6, $6 / vf, $7 }' "$X/qr.txt"
} >"$W/blocks/table-qr.md"
set --
for f in $QR_F; do set -- "$@" "$X/qr/$f.csv=load stepped to $f F0"; done
run "$DMM" plot series "$@" --column u11x --xmin 0.79 --xmax 0.85 \
    --ylabel "displacement of the tendon end (mm)" -o "$FIG/mtu_quick_release.svg" \
    --title "Quick release: the isotonic load stepped down from F0 = $(printf '%.1f' "$F_REST") N at 0.8 s (bdf2)"

{ echo "t,fv"; awk "$LAWS"'{ printf "%.6f,%.6f\n", $5, $2 / $8 }' "$X/qr.txt" | sort -g; } >"$X/fv-release.csv"
run "$DMM" plot series "$X/fv-hill.csv=Hill, f_V (SPEC 3)" "$X/fv-fibre.csv=isovelocity ramps, at the fibres' velocity" \
    "$X/fv-release.csv=quick releases, at the fibres' velocity" "$X/fv-insertion.csv=isovelocity ramps, at the tendon end's velocity" \
    --column fv --xmin -1.25 --xmax 1.25 --ymin 0 --ymax 3 \
    --xlabel "velocity / (v_max l_opt), lengthening positive" --ylabel "force / isometric force at the same fibre length" \
    -o "$FIG/mtu_force_velocity.svg" --title "Force-velocity of the muscle-tendon unit against Hill's curve"
set --
for q in -1 -0.25 0.25 1; do set -- "$@" "$X/fv/velocity-$q.csv=$(awk -v q="$q" -v V="$VMTU" 'BEGIN { printf "%+.1f mm/s", q * V }')"; done
run "$DMM" plot series "$@" --column fibre_velocity_norm --xmin 0.6 --xmax 1.0 \
    --ylabel "fibre_velocity_norm, the fibres' mean r (-)" -o "$FIG/mtu_isovelocity.svg" \
    --title "Isovelocity ramps of the tendon end from 0.65 s: the fibres' velocity (velocity, dt = 0.5 ms)"

# ------------------------------------------------------ 4. quick stretch
# The activated muscle held at its rest length to 0.3 s, then its tendon
# end stretched 1 mm in T and held; dt = T/10.  bdf2 (inertia), bdf2 with
# density 1e-15 (the same numerics without mass) and velocity (no
# inertia).  The muscle's own run (examples/mtu-driven: 1 mm in 5 ms at
# 0.5 s, then held to 2 s) shows the relaxation to the static isometric
# force at the new length.
mkdir -p "$X/qs"
QS_T="0.005 0.001 0.00025"
: >"$X/qs.txt"
for T in $QS_T; do
    printf '# t u11x (mm): held, then 1 mm in %s s, held\n0 0\n0.3 0\n%s 1\n' "$T" \
        "$(awk -v T="$T" 'BEGIN { printf "%.6f", 0.3 + T }')" >"$X/qs/motion-$T.txt"
    dt=$(awk -v T="$T" 'BEGIN { printf "%g", T / 10 }')
    for c in "bdf2 1e-9" "bdf2 1e-15" "velocity 1e-9"; do
        # shellcheck disable=SC2086
        set -- $c
        run "$DMM" run $EM -o "$X/qs/$1-$2-$T.csv" --set integrator="$1" --set density="$2" \
            --set dt="$dt" --set duration=0.35 --set motion_file="$(from_model "$X/qs")/motion-$T.txt"
    done
    # Per stretch: force before; peak force and r there, for velocity,
    # massless bdf2 and bdf2; the inertial part d = F(bdf2) - F(velocity):
    # its largest |d|, the last time |d| > 1 N and the period of its
    # oscillation (from its sign changes); the force 50 ms after the start.
    paste -d' ' "$X/qs/velocity-1e-9-$T.csv" "$X/qs/bdf2-1e-15-$T.csv" "$X/qs/bdf2-1e-9-$T.csv" | tr ',' ' ' | awk -v T="$T" '
        NR == 1 { n = NF / 3; for (i = 1; i <= n; i++) { if ($i == "muscle_force") cf = i; if ($i == "fibre_velocity_norm") cr = i }; next }
        { t = $1 }
        t < 0.3 - 1e-9 { f0 = $cf; next }
        { for (k = 0; k < 3; k++) if ($(k * n + cf) > fm[k]) { fm[k] = $(k * n + cf); rm[k] = $(k * n + cr) }
          d = $(2 * n + cf) - $cf; if (d > dm || -d > dm) dm = d < 0 ? -d : d
          if (t > 0.345 - 1e-9) { if (!w++ || d > wh) wh = d; if (w == 1 || d < wl) wl = d }
          if (t > 0.3 + T && pd * d < 0) { if (!nc++) tc0 = t; tc1 = t }
          pd = d; fe[0] = $cf; fe[2] = $(2 * n + cf) }
        END { per = nc > 2 ? 2 * (tc1 - tc0) / (nc - 1) : 0
              printf "%s %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.6f %.6f %.4f %.4f\n", T, f0, fm[0], rm[0], fm[1], fm[2], rm[2],
                  100 * (fm[2] - fm[1]) / fm[1], dm, (wh - wl) / 2, (dm > 1 ? per : 0), fe[0], fe[2] }' >>"$X/qs.txt"
done
{
    echo "| stretch in | dt | force before (N) | peak, velocity (N) | its fibre r̄ | peak, bdf2 with density 1e-15 (N) | peak, bdf2 (N) | its fibre r̄ | inertia's part of the peak | largest \\|F(bdf2) − F(velocity)\\| (N) | its half-range 45–50 ms after the start (N) | period of that ringing (ms) | force 50 ms after the start, velocity / bdf2 (N) |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    awk '{ p = $8; if (p < 0.005 && p > -0.005) p = 0
        printf "| %g ms | %g ms | %.2f | %.2f | %+.3f | %.2f | %.2f | %+.3f | %+.2f %% | %.2f | %s | %s | %.2f / %.2f |\n", 1000 * $1, 100 * $1,
            $2, $3, $4, $5, $6, $7, p, $9, sprintf("%.3f", $10), ($11 > 0 ? sprintf("%.2f", 1000 * $11) : "—"), $12, $13 }' "$X/qs.txt"
} >"$W/blocks/table-qs.md"
run "$DMM" run $EM -o "$X/qs/long.csv"
F_U1=$(awk '$1 == 1 { print $2 }' "$X/fl.txt")
QS_END=$(column "$X/qs/long.csv" muscle_force last)
QS_PEAK=$(cols "$X/qs/long.csv" muscle_force | sort -g | tail -1)
QS_REL=$(cols "$X/qs/long.csv" t,muscle_force | awk -v f="$F_U1" -v p="$QS_PEAK" '
    $1 > 0.5 { d = $2 - f; if (d > 0.1 * (p - f)) t = $1 } END { printf "%.3f", t - 0.5 }')
{
    echo "| quantity | value |"
    echo "|---|---|"
    printf '| force before the stretch (0.5 s) | %.2f N |\n' "$(cols "$X/qs/long.csv" t,muscle_force | awk '$1 <= 0.5 { f = $2 } END { print f }')"
    printf '| peak | %.2f N |\n' "$QS_PEAK"
    printf '| force at 2 s | %.3f N |\n' "$QS_END"
    printf '| static isometric force 1 mm longer (experiment 1) | %.3f N |\n' "$F_U1"
    printf '| time after the stretch for the excess over it to fall below 10 %% | %s s |\n' "$QS_REL"
} >"$W/blocks/table-qs-long.md"
{ echo "t,muscle_force"; echo "0.4,$F_U1"; echo "2,$F_U1"; } >"$X/qs/static-1.csv"
run "$DMM" plot series "$X/qs/bdf2-1e-9-0.001.csv=1 mm in 1 ms, bdf2" "$X/qs/velocity-1e-9-0.001.csv=1 mm in 1 ms, velocity" \
    "$X/qs/bdf2-1e-9-0.00025.csv=1 mm in 0.25 ms, bdf2" "$X/qs/velocity-1e-9-0.00025.csv=1 mm in 0.25 ms, velocity" \
    --column muscle_force --xmin 0.2995 --xmax 0.305 -o "$FIG/mtu_quick_stretch.svg" \
    --ylabel "force at the tendon end (N)" \
    --title "Quick stretch of the active muscle: with inertia (bdf2) and without (velocity)"
run "$DMM" plot series "$X/qs/long.csv=1 mm in 5 ms at 0.5 s, bdf2" "$X/qs/static-1.csv=static isometric, 1 mm longer" \
    --column muscle_force --xmin 0.4 --xmax 2 -o "$FIG/mtu_quick_stretch_relax.svg" \
    --ylabel "force at the tendon end (N)" \
    --title "Quick stretch: the force relaxes to the isometric force of the new length"

# -------------------------------------------------------------- 5. tetanus
# Isometric at the rest length (the tendon end driven at 0); the
# excitation on within 1 ms at 0.05 s, off at 0.55 s, through first-order
# activation dynamics (tau_act 10 ms, tau_deact 40 ms, the defaults);
# bdf2 and velocity, dt = 1 ms.  10-90 % rise and 90-10 % fall times of
# the activation and of the force, each of its own level at 0.55 s.
mkdir -p "$X/tet"
printf '# t u11x (mm): held at the rest length\n0 0\n' >"$X/tet/motion.txt"
printf '# t e: off, on within 1 ms at 0.05 s, off at 0.55 s\n0 0\n0.05 0\n0.051 1\n0.55 1\n0.551 0\n' \
    >"$X/tet/excitation.txt"
for integ in bdf2 velocity; do
    run "$DMM" run $EM -o "$X/tet/$integ.csv" --set integrator=$integ --set dt=0.001 --set duration=1.2 \
        --set activation_dynamics=first_order --set excitation_file="$(from_model "$X/tet")/excitation.txt" \
        --set motion_file="$(from_model "$X/tet")/motion.txt"
done
# t of the crossing of LEVEL by column 2 or 3 (C) after T0, going DIR.
tet_times() { # CSV
    cols "$1" t,activation,muscle_force | awk '
        { n++; t[n] = $1; v[2, n] = $2; v[3, n] = $3; if ($1 <= 0.5505) { top[2] = $2; top[3] = $3 }
          if ($3 > fmax) fmax = $3 }
        function cross(c, lvl, t0, dir,   k) {
            for (k = 2; k <= n; k++) if (t[k] > t0 && (dir > 0 ? v[c, k - 1] < lvl && v[c, k] >= lvl : v[c, k - 1] > lvl && v[c, k] <= lvl))
                return t[k - 1] + (lvl - v[c, k - 1]) / (v[c, k] - v[c, k - 1]) * (t[k] - t[k - 1])
            return -1 }
        END { for (c = 2; c <= 3; c++) {
                  r1 = cross(c, 0.1 * top[c], 0.05, 1); r9 = cross(c, 0.9 * top[c], 0.05, 1); h1 = cross(c, 0.5 * top[c], 0.05, 1)
                  f9 = cross(c, 0.9 * top[c], 0.55, -1); f1 = cross(c, 0.1 * top[c], 0.55, -1); h2 = cross(c, 0.5 * top[c], 0.55, -1)
                  printf "%s%.6f %.6f %.6f %.6f %.6f", (c > 2 ? " " : ""), top[c], r9 - r1, f1 - f9, h1 - 0.05, h2 - 0.55 }
              printf " %.6f\n", fmax }'
}
{
    echo "| integrator | quantity | level at 0.55 s | 10–90 % rise (ms) | 90–10 % fall (ms) | 50 % after the excitation goes on (ms) | 50 % after it goes off (ms) |"
    echo "|---|---|---|---|---|---|---|"
    for integ in bdf2 velocity; do
        tet_times "$X/tet/$integ.csv" | awk -v i="$integ" '{
            printf "| %s | activation | %.4f | %.1f | %.1f | %.1f | %.1f |\n", i, $1, 1000 * $2, 1000 * $3, 1000 * $4, 1000 * $5
            printf "| %s | force | %.2f N | %.1f | %.1f | %.1f | %.1f |\n", i, $6, 1000 * $7, 1000 * $8, 1000 * $9, 1000 * $10 }'
    done
} >"$W/blocks/table-tetanus.md"
TET=$(tet_times "$X/tet/bdf2.csv")
cols "$X/tet/bdf2.csv" t,muscle_force | awk -v f="$(echo "$TET" | cut -d' ' -f6)" \
    'BEGIN { print "t,normalised" } { printf "%s,%.6f\n", $1, $2 / f }' >"$X/tet/force.csv"
cols "$X/tet/bdf2.csv" t,activation | awk 'BEGIN { print "t,normalised" } { printf "%s,%s\n", $1, $2 }' >"$X/tet/activation.csv"
cols "$X/tet/bdf2.csv" t,excitation | awk 'BEGIN { print "t,normalised" } { printf "%s,%s\n", $1, $2 }' >"$X/tet/excitation.csv"
run "$DMM" plot series "$X/tet/excitation.csv=excitation" "$X/tet/activation.csv=activation" \
    "$X/tet/force.csv=force / its level at 0.55 s" --column normalised --xmax 1.2 \
    --ylabel "normalised (-)" -o "$FIG/mtu_tetanus.svg" \
    --title "Tetanus at the rest length: excitation, activation (first order) and force (bdf2)"

# ------------------------------------------------------------ 6. work loop
# u(t) = A (1 - cos 2 pi f t), A = 1.5 mm, f = 2 Hz (lengthening while
# 0 < t mod 0.5 < 0.25 s, shortening after); an excitation burst of 0.15 s
# starting 0.05 s before the longest (burst in shortening) or the shortest
# (burst in lengthening) length, every cycle; bdf2, dt = 1 ms, 4 cycles.
# Net work done by the muscle over a cycle: W = -closed integral of F du
# (F = reaction11x = muscle_force, pulling the tendon end towards the
# origin; u the tendon end's displacement, lengthening positive): positive
# when the muscle shortens against its force more than it is stretched.
mkdir -p "$X/wl"
WL_A=1.5
WL_F=2
awk -v A="$WL_A" -v f="$WL_F" 'BEGIN { print "# t u11x (mm): A (1 - cos 2 pi f t)"
    for (i = 0; i <= 2000; i++) printf "%.3f %.6f\n", i / 1000, A * (1 - cos(2 * 3.14159265358979 * f * i / 1000)) }' \
    >"$X/wl/motion.txt"
for ph in shortening lengthening; do
    awk -v on="$([ $ph = shortening ] && echo 0.2 || echo 0.45)" -v ph="$ph" 'BEGIN {
        printf "# t e: bursts of 0.15 s in %s, every 0.5 s from %g s\n0 0\n", ph, on
        for (s = on; s < 2; s += 0.5) printf "%g 0\n%g 1\n%g 1\n%g 0\n", s, s + 0.001, s + 0.15, s + 0.151 }' \
        >"$X/wl/excitation-$ph.txt"
done
printf '# t e: never excited\n0 0\n' >"$X/wl/excitation-passive.txt"
for c in "shortening bdf2" "lengthening bdf2" "passive bdf2" "shortening velocity" "lengthening velocity"; do
    # shellcheck disable=SC2086
    set -- $c
    run "$DMM" run $EM -o "$X/wl/$1-$2.csv" --set integrator="$2" --set dt=0.001 --set duration=2 \
        --set activation_dynamics=first_order --set excitation_file="$(from_model "$X/wl")/excitation-$1.txt" \
        --set motion_file="$(from_model "$X/wl")/motion.txt"
done
# Net work of each cycle (mJ = N mm), trapezoidal, and the force range.
wl_work() { # CSV
    cols "$1" t,u11x,reaction11x | awk '
        NR > 1 { c = int(($1 - 1e-9) / 0.5); w[c] += -0.5 * ($3 + pf) * ($2 - pu) }
        { pu = $2; pf = $3; if ($1 > 1.5 && ($3 > fmax || !n++)) fmax = $3 }
        END { printf "%.4f %.4f %.4f %.4f %.4f\n", w[0], w[1], w[2], w[3], fmax }'
}
{
    echo "| excitation burst | integrator | net work, cycle 1 (mJ) | cycle 2 | cycle 3 | cycle 4 | mean power over cycle 4 (mW) | peak force, cycle 4 (N) |"
    echo "|---|---|---|---|---|---|---|---|"
    for c in "shortening bdf2" "lengthening bdf2" "passive bdf2" "shortening velocity" "lengthening velocity"; do
        # shellcheck disable=SC2086
        set -- $c
        wl_work "$X/wl/$1-$2.csv" | awk -v ph="$1" -v i="$2" -v f="$WL_F" '{
            for (k = 1; k <= 4; k++) if ($k > -5e-4 && $k < 5e-4) $k = 0
            printf "| %s | %s | %.3f | %.3f | %.3f | %.3f | %.1f | %.2f |\n", (ph == "passive" ? "none (passive)" : "in " ph), i, $1, $2, $3, $4, $4 * f, $5 }'
    done
} >"$W/blocks/table-workloop.md"
for ph in shortening lengthening passive; do
    cols "$X/wl/$ph-bdf2.csv" t,u11x,reaction11x | awk 'BEGIN { print "t,force" } $1 >= 1.5 - 1e-9 { printf "%s,%s\n", $2, $3 }' \
        >"$X/wl/loop-$ph.csv"
done
run "$DMM" plot series "$X/wl/loop-shortening.csv=burst in shortening (counter-clockwise)" \
    "$X/wl/loop-lengthening.csv=burst in lengthening (clockwise)" "$X/wl/loop-passive.csv=passive" \
    --column force --xmin -0.25 --xmax 3.25 \
    --xlabel "stretch of the muscle-tendon unit (mm)" --ylabel "force at the tendon end (N)" \
    -o "$FIG/mtu_work_loop.svg" --title "Work loops at 2 Hz, 3 mm peak to peak (cycle 4, bdf2)"

# ------------------------------------- inertial integrators, driven runs
# Each model's own drive (appendix-b-driven: full activation over 20 ms,
# then 0.4 mm in 20 ms; mtu-driven the same; drive-free-body: 1 mm in
# 20 ms) with wilson, newmark, bdf2 and velocity at 2 and 1 ms, bdf2 with
# density 1e-15 (the same numerics without mass), against the
# inertia-free solution with 0.1 ms steps (velocity).  From the first
# change of driven speed on: the force's largest excess over the
# reference and its largest shortfall; the largest deviation of a
# transverse displacement from the reference's and how often it reverses
# direction (the reference's does not); the committed max |V/V0 - 1|.
mkdir -p "$X/drive"
printf '# t u11x (mm): held while the activation ramps (20 ms), 0.4 mm in 20 ms, held\n0 0\n0.03 0\n0.05 0.4\n' \
    >"$X/drive/mtu-motion.txt"
MTU_DRIVE="--set ramp_time=0.02 --set duration=0.08 --set motion_file=$(from_model "$X/drive")/mtu-motion.txt"
# model name, directory, first change of speed (s), force column, transverse column, extra --set
DRIVE_MODELS="appendix-b-driven|$EA|0.03|muscle_force|u3y|
mtu-driven|$EM|0.03|muscle_force|u6y|$MTU_DRIVE
drive-free-body|$EF|0.02|force1||"
drive_cmp() { # RUN REF T0 FORCE TRANSVERSE
    awk -F, -v t0="$3" -v fc="$4" -v yc="$5" '
        FNR == 1 { f++; for (i = 1; i <= NF; i++) h[f, $i] = i; next }
        { k = sprintf("%.5f", $1) }
        f == 1 { rf[k] = $(h[1, fc]); ry[k] = yc == "" ? 0 : $(h[1, yc]); next }
        { c = $(h[2, "constraint"]); if (c > cmax) cmax = c }
        $1 > t0 - 1e-9 && (k in rf) { e = ($(h[2, fc]) - rf[k]) / rf[k]; if (e > over) over = e; if (-e > under) under = -e
            y = yc == "" ? 0 : $(h[2, yc]); d = y - ry[k]; if (d < 0) d = -d; if (d > dmax) dmax = d
            if (n++) { s = y - py; if (ps != 0 && s * ps < 0 && (s > 1e-7 || s < -1e-7)) rev++; if (s != 0) ps = s }
            py = y }
        END { if (yc == "") printf "%.4f %.4f - - %.1e\n", 100 * over, 100 * under, cmax
              else printf "%.4f %.4f %.2f %d %.1e\n", 100 * over, 100 * under, 1000 * dmax, rev, cmax }' "$2" "$1"
}
{
    echo "| model | integrator | dt (ms) | force above the reference, largest | below it, largest | transverse displacement − reference's, largest (µm) | its reversals of direction | committed max \\|V/V0 − 1\\| |"
    echo "|---|---|---|---|---|---|---|---|"
} >"$W/blocks/table-drive.md"
echo "$DRIVE_MODELS" | while IFS='|' read -r name dir t0 fcol ycol extra; do
    # shellcheck disable=SC2086
    run "$DMM" run "$dir" -o "$X/drive/$name-ref.csv" --set integrator=velocity --set dt=0.0001 $extra
    rref=$(drive_cmp "$X/drive/$name-ref.csv" "$X/drive/$name-ref.csv" "$t0" "$fcol" "$ycol")
    echo "| $name | velocity, the reference | 0.1 | | | | $(echo "$rref" | cut -d' ' -f4) | $(echo "$rref" | cut -d' ' -f5) |" | sed 's/| - |/| — |/g' \
        >>"$W/blocks/table-drive.md"
    for dt in 0.002 0.001; do
        for c in wilson newmark bdf2 "bdf2 1e-15" velocity; do
            # shellcheck disable=SC2086
            set -- $c
            tag="$1${2:+-m0}"
            # shellcheck disable=SC2086
            run "$DMM" run "$dir" -o "$X/drive/$name-$tag-$dt.csv" --set integrator="$1" --set dt="$dt" \
                ${2:+--set density=$2} $extra
            drive_cmp "$X/drive/$name-$tag-$dt.csv" "$X/drive/$name-ref.csv" "$t0" "$fcol" "$ycol" |
                awk -v n="$name" -v i="$1${2:+, density $2}" -v dt="$dt" '{ if ($3 == "-") { $3 = "—"; $4 = "—" }
                    printf "| %s | %s | %g | %+.2f %% | %.2f %% | %s | %s | %s |\n", n, i, 1000 * dt, $1, $2, $3, $4, $5 }' \
                    >>"$W/blocks/table-drive.md"
        done
    done
done
d="$X/drive/appendix-b-driven"
run "$DMM" plot series "$d-ref.csv=velocity, 0.1 ms (reference)" "$d-wilson-0.002.csv=wilson" \
    "$d-newmark-0.002.csv=newmark" "$d-bdf2-0.002.csv=bdf2" "$d-velocity-0.002.csv=velocity" \
    --column muscle_force --xmin 0.025 --xmax 0.08 --ylabel "force at the insertion (N)" \
    -o "$FIG/drive_force.svg" --title "Appendix B driven 0.4 mm in 20 ms from 30 ms: the force at 2 ms steps"
run "$DMM" plot series "$d-ref.csv=velocity, 0.1 ms (reference)" "$d-wilson-0.002.csv=wilson" \
    "$d-newmark-0.002.csv=newmark" "$d-bdf2-0.002.csv=bdf2" "$d-velocity-0.002.csv=velocity" \
    --column u3y --xmin 0.025 --xmax 0.08 -o "$FIG/drive_transverse.svg" \
    --title "Appendix B driven: the transverse displacement of node 3 at 2 ms steps"
d="$X/drive/drive-free-body"
run "$DMM" plot series "$d-ref.csv=velocity, 0.1 ms (reference)" "$d-wilson-0.002.csv=wilson" \
    "$d-newmark-0.002.csv=newmark" "$d-bdf2-0.002.csv=bdf2" "$d-velocity-0.002.csv=velocity" \
    --column force1 --xmin 0.01 --xmax 0.08 --ylabel "fibre force (N)" -o "$FIG/drive_free_body.svg" \
    --title "A free body dragged 1 mm in 20 ms by its driven node: the fibre's force at 2 ms steps"
