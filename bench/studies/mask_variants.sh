#!/usr/bin/env bash
# How the wing plate is drawn on the grid, measured on the revolving wing
# (revolving_wing.ini; docs/validation.md, "Wing mask variants"): each
# VARIANT is LABEL:PPC[:KEY=VALUE,...] run at angle of attack ALPHA and
# Reynolds number RE (at the radius of gyration) on the automatic box; the
# table gives C_L, C_D over the window of revolving_coeffs.py against the
# Dickinson et al. (1999) fit, and the steps and wall time of each run.
# usage: bench/studies/mask_variants.sh BUILD OUT THREADS ALPHA RE VARIANT...
#   e.g. ... build /tmp/mv 2 40 100 base:6.5 h1:6.5:cfd.mask_smoothing=1
# CFD_SETS (environment): extra --set assignments for every CFD run (cfd_sets.bash).
set -euo pipefail
ft=$1/flaptrim out=$2 threads=$3 alpha=$4 re=$5
shift 5
here=$(dirname "$0")
case=$here/revolving_wing.ini
f=$(python3 -c "print('%.6g' % ($re / 0.3757))")
. "$here/cfd_sets.bash"
mkdir -p "$out"
printf '%-14s %5s %8s %8s %8s %8s %6s %7s\n' variant ppc CL CL/fit CD CD/fit steps wall_s
for v in "$@"; do
    IFS=: read -r label ppc extra <<<"$v"
    d="$out/$label"
    set=(--set "kinematics.frequency=$f Hz" --set "kinematics.pitch_mean=$alpha deg"
         --set cfd.points_per_chord="$ppc" --set cfd.threads="$threads" --set cfd.warm_start=false)
    set+=(${cfd_sets[@]+"${cfd_sets[@]}"})
    if [ -n "${extra:-}" ]; then
        IFS=, read -ra kv <<<"$extra"
        for x in "${kv[@]}"; do set+=(--set "$x"); done
    fi
    if [ ! -f "$d/summary.json" ]; then
        t0=$(date +%s.%N)
        "$ft" cfd "$case" "${set[@]}" -o "$d" 2>"$d.log" >/dev/null
        python3 -c "print('%.1f' % ($(date +%s.%N) - $t0))" >"$d.wall"
    fi
    read -r cl cd <<<"$(python3 "$here/revolving_coeffs.py" "$d/cfd_history.csv" "$f")"
    read -r lf df <<<"$(python3 -c "
import sys; sys.path.insert(0, '$here'); import revolving_coeffs as r
print('%.5f %.5f' % r.fit($alpha))")"
    steps=$(python3 -c "import json; print(json.load(open('$d/summary.json')).get('steps', '-'))" 2>/dev/null || echo -)
    printf '%-14s %5s %8.4f %8.3f %8.4f %8.3f %6s %7s\n' "$label" "$ppc" "$cl" \
        "$(python3 -c "print($cl / $lf)")" "$cd" "$(python3 -c "print($cd / $df)")" "$steps" "$(cat "$d.wall")"
done
