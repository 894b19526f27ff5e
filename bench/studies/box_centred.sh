#!/usr/bin/env bash
# Box independence at one sub-cell placement (docs/validation.md, "Box and
# sponge of the default set-up"): the baseline at the kinematics of TRIM_JSON
# on a given box of NX x NY x NZ cells of DX, whose centre is the CG, against
# the box grown by 1.5 on every axis at the same DX. Both grids are rounded
# up to even counts, so the CG sits at the same place relative to the nodes
# and the difference is the box's alone (with an automatic box the swept
# volume, not the CG, is centred, and the placement changes with the box).
# Then, with SPONGE2 > 0, the base box again with that sponge thickness.
# usage: bench/studies/box_centred.sh BUILD_DIR OUT_DIR TRIM_JSON SPEED_MS DX NX NY NZ [THREADS] [SPONGE2]
# (DX in R: c/R / points_per_chord, 5/14/6.5 for the baseline at the
# default; NX NY NZ: the automatic box's grid that `flaptrim cfd` prints)
# CFD_SETS (environment): extra --set assignments for every CFD run (cfd_sets.bash).
set -euo pipefail
ft=$1/flaptrim out=$2 kin=$3 speed=$4 dx=$5 threads=${9:-2} sponge2=${10:-0}
n0=("$6" "$7" "$8")
ex=$(dirname "$0")/../../examples/drosophila.ini
mkdir -p "$out"
common=(--kinematics "$kin" --set "flight.speed=$speed m/s" --set cfd.min_cycles=4 --set cfd.max_cycles=5
        --set cfd.threads=$threads --set cfd.warm_start=false --set output.plots=no)
. "$(dirname "$0")/cfd_sets.bash"
common+=(${cfd_sets[@]+"${cfd_sets[@]}"})
even() { echo $(( $1 + $1 % 2 )); }
grid() { # NAME NX NY NZ [more --set]
    local name=$1 nx=$2 ny=$3 nz=$4; shift 4
    [ -s "$out/$name/summary.json" ] && return 0 # a finished run is kept
    "$ft" cfd "$ex" "${common[@]}" --set cfd.nx=$nx --set cfd.ny=$ny --set cfd.nz=$nz \
        --set cfd.box_x="$(python3 -c "print($nx*$dx)")" --set cfd.box_y="$(python3 -c "print($ny*$dx)")" \
        --set cfd.box_z="$(python3 -c "print($nz*$dx)")" "$@" -o "$out/$name" 2>"$out/$name.log" >/dev/null
}
b=() g=()
for k in 0 1 2; do
    b+=("$(even "${n0[k]}")")
    g+=("$(even "$(python3 -c "import math; print(math.ceil(1.5*${n0[k]}))")")")
done
grid base "${b[@]}"
grid big "${g[@]}"
[ "$sponge2" = 0 ] || grid sponge "${b[@]}" --set cfd.sponge="$sponge2"
python3 - "$out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
def load(d):
    s = json.load(open(os.path.join(out, d, "summary.json")))
    W, R = s["weight_N"], 3e-3
    cyc = {int(r["cycle"]): r for r in csv.DictReader(open(os.path.join(out, d, "cycles.csv")))}
    return s, W, R, cyc
base = load("base")
for d in ("big", "sponge"):
    if not os.path.exists(os.path.join(out, d, "summary.json")):
        continue
    other = load(d)
    print("%s %s against base %s" % (d, other[0]["grid"], base[0]["grid"]))
    for k in sorted(set(base[3]) & set(other[3])):
        (a, b), W, R = (base[3][k], other[3][k]), base[1], base[2]
        L0, L1 = -float(a["Fz_N"]) / W, -float(b["Fz_N"]) / W
        P0, P1 = float(a["P_W"]), float(b["P_W"])
        print("  cycle %d: L/W %.4f -> %.4f (%+.2f %%), P %+.2f %%, Fx/W %+.4f, My/(W R) %+.4f"
              % (k, L0, L1, 100 * (L1 - L0) / L0, 100 * (P1 - P0) / P0,
                 (float(b["Fx_N"]) - float(a["Fx_N"])) / W, (float(b["My_Nm"]) - float(a["My_Nm"])) / (W * R)))
PY
