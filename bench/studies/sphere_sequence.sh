#!/usr/bin/env bash
# Sphere grid sequence of the full validation level (docs/validation.md, Case 1,
# "Full level"): Re 20, 40, 100 on 72^3, 96^3, 128^3 (D = 9, 12, 16 dx, ratio 4/3)
# in the 8 D box, C_D extrapolated by Richardson (ft_gci, observed order) and
# compared with Clift et al. (1978). Records the machine load and the wall time
# with the numbers, since both vary on a shared machine.
# usage: bench/studies/sphere_sequence.sh BUILD_DIR OUT_DIR [THREADS]
set -euo pipefail
ft=$1/flaptrim out=$2 threads=${3:-2}
mkdir -p "$out"
{
    echo "start $(date -u +%FT%TZ)  load: $(cut -d' ' -f1-3 /proc/loadavg)  threads $threads"
} >"$out/sequence.log"
t0=$(date +%s)
rc=0
"$ft" validate --full --only sphere -o "$out" --threads "$threads" -q || rc=$?
t1=$(date +%s)
{
    echo "end   $(date -u +%FT%TZ)  load: $(cut -d' ' -f1-3 /proc/loadavg)  wall $((t1 - t0)) s  exit $rc"
    # the per-grid table and the checks of report.md
    sed -n '/^## /,$p' "$out/report.md"
} >>"$out/sequence.log"
cat "$out/sequence.log"
exit "$rc"
