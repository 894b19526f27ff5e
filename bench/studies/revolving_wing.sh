#!/usr/bin/env bash
# Revolving wing against the translational fits the QS model uses
# (docs/validation.md, "Revolving wing"): the Drosophila planform swept once
# through 180 deg at constant rate and angle of attack (revolving_wing.ini),
# CFD (automatic box, c/dx = PPC, no body) and QS (Dickinson et al. 1999 fit,
# translational only) side by side. Coefficients on the speed at the radius
# of gyration, C = 2 F / (rho (Omega r2 R)^2 S); lift -Fz (stroke plane
# horizontal), drag against the motion; window phi in [-20, 60] deg (after
# 70 deg of travel, 1.9 cbar at r2, past the start transient; before the
# wings near each other at the end of the stroke): revolving_coeffs.py.
# usage: bench/studies/revolving_wing.sh BUILD_DIR OUT_DIR [PPC] [THREADS] [SCHEME] [RE...]
# CFD_SETS (environment): extra --set assignments for every CFD run (cfd_sets.bash).
set -euo pipefail
ft=$1/flaptrim out=$2 ppc=${3:-6.5} threads=${4:-1} scheme=${5:-ab2}
shift $(( $# < 5 ? $# : 5 ))
res=("$@"); [ ${#res[@]} -gt 0 ] || res=(100 200)
case=$(dirname "$0")/revolving_wing.ini
. "$(dirname "$0")/cfd_sets.bash"
mkdir -p "$out"
for re in "${res[@]}"; do
    f=$(python3 -c "print('%.6g' % ($re / 0.3757))")
    for a in 10 25 40 55 70; do
        d="$out/re${re}_a$a"
        set=(--set "kinematics.frequency=$f Hz" --set "kinematics.pitch_mean=$a deg")
        "$ft" qs "$case" "${set[@]}" -o "$d-qs" -q >/dev/null
        "$ft" cfd "$case" "${set[@]}" ${cfd_sets[@]+"${cfd_sets[@]}"} --set cfd.points_per_chord=$ppc --set cfd.scheme=$scheme \
            --set cfd.threads=$threads --set cfd.warm_start=false -o "$d-cfd" 2>"$d-cfd.log" >/dev/null
    done
done
here=$(dirname "$0")
python3 - "$here" "$out" "${res[@]}" <<'PY'
import os, sys
sys.path.insert(0, sys.argv[1])
from revolving_coeffs import window, fit
out, res = sys.argv[2], sys.argv[3:]
print("Re  alpha  CL_cfd  CL_qs  CL_fit   CD_cfd  CD_qs  CD_fit   CL_cfd/fit CD_cfd/fit")
for re in res:
    f = float(re) / 0.3757
    for a in (10, 25, 40, 55, 70):
        d = os.path.join(out, "re%s_a%d" % (re, a))
        lc, dc = window(d + "-cfd/cfd_history.csv", f)
        lq, dq = window(d + "-qs/qs_history.csv", f)
        lf, df = fit(a)
        print("%-4s %5d  %6.3f  %6.3f %6.3f   %6.3f  %6.3f %6.3f   %8.3f %9.3f" % (
            re, a, lc, lq, lf, dc, dq, df, lc / lf, dc / df))
PY
