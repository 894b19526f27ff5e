#!/bin/sh
# Single against double precision (docs/performance.md, "Single precision";
# docs/theory.md §10.11): the baseline hover of examples/drosophila.ini at
# its QS trim, on fixed grids in a 3.5 R cube, run in double and then in
# single, back to back at each grid.
#
#   bench/precision.sh BUILD_DIR [n="64 128"] [cycles=2] [threads=2] [plan=measure]
#
# The QS trim is computed first (flaptrim trim, a second). Each run is
# `flaptrim cfd ... --kinematics trim.json` under /usr/bin/time -v; per
# grid it prints the machine load at the start of each run, steps, wall
# time per step (wall, and CPU: user + system of the whole run, which a
# shared machine disturbs less), ns per point-step (points of the n^3 grid;
# the hover runs on the half box, symmetry = auto), peak RSS per point, and the last
# cycle's mean lift (-Fz), horizontal force Fx and power in both
# precisions with their differences in units of the weight W and relative.
set -eu
build=${1:?usage: precision.sh BUILD_DIR [n] [cycles] [threads] [plan]}
ns=${2:-64 128}
cycles=${3:-2}
threads=${4:-2}
plan=${5:-measure}
ft="$build/flaptrim"
ex="$(dirname "$0")/../examples/drosophila.ini"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

"$ft" trim "$ex" -o "$out/T" --quiet >/dev/null

run() { # dir n precision
    uptime | sed 's/.*load/load/' >"$1.load"
    /usr/bin/time -v -o "$1.time" "$ft" cfd "$ex" --kinematics "$out/T/trim.json" -o "$1" \
        --quiet --set cfd.nx="$2" --set cfd.ny="$2" --set cfd.nz="$2" \
        --set cfd.box_x=3.5 --set cfd.box_y=3.5 --set cfd.box_z=3.5 \
        --set cfd.min_cycles="$cycles" --set cfd.max_cycles="$cycles" \
        --set cfd.threads="$threads" --set cfd.fft_plan="$plan" --set cfd.precision="$3" \
        --set output.plots=no >/dev/null
}

for n in $ns; do
    run "$out/d$n" "$n" double
    run "$out/s$n" "$n" single
    python3 - "$out/d$n" "$out/s$n" "$n" <<'EOF'
import csv, json, re, sys
runs = []
for d in sys.argv[1:3]:
    s = json.load(open(d + "/summary.json"))
    rows = list(csv.DictReader(open(d + "/cycles.csv")))
    tv = open(d + ".time").read()
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv).group(1)) * 1024
    cpu = sum(float(re.search(k + r" time \(seconds\): ([0-9.]+)", tv).group(1))
              for k in ("User", "System"))
    s["cpu_s"] = cpu
    runs.append((s, rows[-1], rss, open(d + ".load").read().strip()))
n = int(sys.argv[3])
pts = n ** 3
W = runs[0][0]["weight_N"]
print(f"{n}^3, {runs[0][0]['cycles']} cycles, half box {runs[0][0]['half_box']}, W = {W:.6g} N")
for name, (s, c, rss, load) in zip(("double", "single"), runs):
    per = s["wall_time_s"] / s["steps"]
    print(f"  {name}: {s['steps']} steps, {per:.4f} s/step, {1e9 * per / pts:.1f} ns/(point step), "
          f"FFT {s['fft_time_s'] / s['steps']:.4f} s/step, CPU {s['cpu_s'] / s['steps']:.4f} s/step "
          f"(user + system, whole run), peak RSS {rss / pts:.1f} B/point ({load})")
(d, cd, _, _), (s, cs, _, _) = runs
for label, key, sign in (("lift -Fz", "Fz_N", -1.0), ("Fx", "Fx_N", 1.0), ("power", "P_W", 1.0)):
    a, b = sign * float(cd[key]), sign * float(cs[key])
    unit = "W" if key != "P_W" else "W (watts)"
    rel = (b - a) / abs(a) if a != 0 else float("nan")
    inW = f", {(b - a) / W:+.2e} of the weight" if key != "P_W" else ""
    print(f"  {label}: double {a:.10g}, single {b:.10g}: difference {b - a:+.3e}{inW}, "
          f"{rel:+.2e} relative")
print(f"  single/double: wall per step {(s['wall_time_s'] / s['steps']) / (d['wall_time_s'] / d['steps']):.3f}, "
      f"CPU per step {(s['cpu_s'] / s['steps']) / (d['cpu_s'] / d['steps']):.3f}")
EOF
done
