#!/usr/bin/env bash
# Box independence of the automatic box (docs/validation.md, "Box independence"):
# the baseline at its QS trim in hover and at 1 m/s, on the automatic box and on
# a box 1.5x as long on every axis at the same dx (c/dx = PPC), last-cycle means.
# usage: bench/studies/box_independence.sh BUILD_DIR OUT_DIR [PPC] [THREADS] [CLEARANCE] [CONDITIONS]
# (CONDITIONS: "hover:0 v1:1", names and flight speeds in m/s)
# CFD_SETS (environment): extra --set assignments for every CFD run (cfd_sets.bash).
set -euo pipefail
ft=$1/flaptrim out=$2 ppc=${3:-6.5} threads=${4:-1} clearance=${5:-1.0} conditions=${6:-hover:0 v1:1}
ex=$(dirname "$0")/../../examples/drosophila.ini
mkdir -p "$out"
common=(--set cfd.points_per_chord=$ppc --set cfd.clearance=$clearance --set cfd.min_cycles=4 --set cfd.max_cycles=5
        --set cfd.threads=$threads --set cfd.warm_start=false --set output.plots=no)
. "$(dirname "$0")/cfd_sets.bash"
common+=(${cfd_sets[@]+"${cfd_sets[@]}"})
for cond in $conditions; do
    name=${cond%%:*} speed=${cond##*:}
    [ -s "$out/$name-trim/trim.json" ] ||
        "$ft" trim "$ex" --set flight.speed="$speed m/s" -o "$out/$name-trim" -q >/dev/null
    kin=(--kinematics "$out/$name-trim/trim.json" --set flight.speed="$speed m/s")
    # the automatic box, then its grid and box grown by 1.5 (n rounded up: same dx)
    # a finished run is kept (the study resumes where it stopped)
    [ -s "$out/$name-auto/summary.json" ] ||
        "$ft" cfd "$ex" "${kin[@]}" "${common[@]}" -o "$out/$name-auto" 2>"$out/$name-auto.log" >/dev/null
    read -r nx ny nz bx by bz < <(python3 -c "
import json,math; s=json.load(open('$out/$name-auto/summary.json'))
c=s.get('cfd', s); g=c['grid']; dx=c['dx_R']
n=[math.ceil(1.5*k) for k in g]; print(*n, *[k*dx for k in n])")
    [ -s "$out/$name-big/summary.json" ] ||
    "$ft" cfd "$ex" "${kin[@]}" "${common[@]}" --set cfd.nx=$nx --set cfd.ny=$ny --set cfd.nz=$nz \
        --set cfd.box_x=$bx --set cfd.box_y=$by --set cfd.box_z=$bz \
        -o "$out/$name-big" 2>"$out/$name-big.log" >/dev/null
done
python3 - "$out" <<'PY'
import json, sys, os
out = sys.argv[1]
def q(d):
    s = json.load(open(os.path.join(out, d, "summary.json")))
    W = s["weight_N"]
    return {"grid": s["grid"], "dx_R": s["dx_R"], "L/W": s["lift_N"] / W,
            "Fx/W": s["mean"]["Fx_N"] / W, "D/W": s["drag_N"] / W,
            "My/(W R)": s["mean"]["My_Nm"] / (W * 3e-3), "P_uW": s["P_W"] * 1e6,
            "periodic": s["periodic"], "cycles": s["cycles"]}
for name in sorted({d.rsplit("-", 1)[0] for d in os.listdir(out) if d.endswith("-big")}):
    a, b = q(name + "-auto"), q(name + "-big")
    print(name, "auto", a)
    print(name, "big ", b)
    for k in ("L/W", "D/W", "P_uW"):
        print("  %-9s change %+.2f %%" % (k, 100 * (b[k] - a[k]) / a[k]))
    for k in ("Fx/W", "My/(W R)"):
        print("  %-9s change %+.4f (of W or W R)" % (k, b[k] - a[k]))
PY
