#!/bin/sh
# The half box against the full box (docs/performance.md, "The half box";
# docs/theory.md §9): the shipped drosophila hover, which is mirror-
# symmetric, run with cfd.symmetry = auto (the half box) and none.
#
#   bench/symmetry.sh BUILD_DIR [compare_n=48] [cycles=2] [cost_n="48 64"] [repeats=2]
#
# 1. Agreement: compare_n^3, `cycles` cycles, both ways; the largest
#    difference of every per-step load of cfd_history.csv and of the cycle
#    means of cycles.csv, each against the peak of its unit (the files
#    carry 10 digits).
# 2. Cost: one cycle at each n of cost_n, 1 thread, full and half
#    interleaved `repeats` times (the machine may be shared: each line
#    gives the load average at its start); seconds per cycle are the
#    run's wall time and its CPU time (user + system).
# Box 5 R per axis, the CG at its centre; everything else the example's.
set -eu
build=${1:?usage: symmetry.sh BUILD_DIR [compare_n] [cycles] [cost_n] [repeats]}
cmp_n=${2:-48}
cycles=${3:-2}
cost_n=${4:-48 64}
repeats=${5:-2}
ft="$build/flaptrim"
ex="$(dirname "$0")/../examples/drosophila.ini"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

run() { # dir n cycles symmetry
    /usr/bin/time -f '%U %S' -o "$1.cpu" "$ft" cfd "$ex" -o "$1" --quiet \
        --set cfd.nx="$2" --set cfd.ny="$2" --set cfd.nz="$2" \
        --set cfd.box_x=5 --set cfd.box_y=5 --set cfd.box_z=5 \
        --set cfd.min_cycles="$3" --set cfd.max_cycles="$3" --set cfd.threads=1 \
        --set cfd.warm_start=no --set cfd.symmetry="$4" --set output.plots=no >/dev/null
}

# largest |a - b| over the rows of two CSV files of equal shape, each
# column against the peak of its unit (the header's suffix: _N, _Nm, _W,
# ...; a column without one against its own): the mirror-odd means (F_y,
# M_x, M_z) are round-off about 0 and have no scale of their own
compare() { # a.csv b.csv label
    python3 - "$1" "$2" "$3" <<'EOF'
import csv, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
assert len(a) == len(b) and a[0] == b[0], "the runs differ in shape"
unit = lambda name: name.rsplit("_", 1)[1] if "_" in name else name
cols = {name: ([float(r[j]) for r in a[1:]], [float(r[j]) for r in b[1:]])
        for j, name in enumerate(a[0])}
peak = {}
for name, (x, _) in cols.items():
    peak[unit(name)] = max(peak.get(unit(name), 0.0), max(abs(v) for v in x))
worst, at = 0.0, ""
for name, (x, y) in cols.items():
    if peak[unit(name)] > 0.0:
        d = max(abs(u - v) for u, v in zip(x, y)) / peak[unit(name)]
        if d > worst:
            worst, at = d, name
print(f"{sys.argv[3]}: largest difference {worst:.2e} of its unit's peak ({at}), {len(a) - 1} rows")
EOF
}

echo "agreement: ${cmp_n}^3, $cycles cycles, loadavg $(cut -d' ' -f1 /proc/loadavg)"
run "$out/full" "$cmp_n" "$cycles" none
run "$out/half" "$cmp_n" "$cycles" auto
grep -q '"half_box":	true' "$out/half/summary.json" || { echo "auto did not take the half box"; exit 1; }
compare "$out/full/cfd_history.csv" "$out/half/cfd_history.csv" "per-step loads"
compare "$out/full/cycles.csv" "$out/half/cycles.csv" "cycle means"

wall() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_s'])" "$1"; }
for n in $cost_n; do
    r=0
    while [ "$r" -lt "$repeats" ]; do
        for sym in none auto; do
            load=$(cut -d' ' -f1 /proc/loadavg)
            rm -rf "$out/cost"
            run "$out/cost" "$n" 1 "$sym"
            echo "cost n=$n symmetry=$sym loadavg=$load wall_s_per_cycle=$(wall "$out/cost/summary.json")" \
                "cpu_s_per_cycle=$(awk '{print $1 + $2}' "$out/cost.cpu")"
        done
        r=$((r + 1))
    done
done
