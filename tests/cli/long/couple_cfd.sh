# A real CFD coupling of the baseline hover at CI resolution (64^3, box
# 3.5 R, the leaky explicit plate of lib.bash that the bounds below were
# measured on): the coupled trim converges, its CFD mean loads trim the
# vehicle within the tolerance, and the kinematics moved from the QS trim the way
# the CFD's lift deficit demands.
#
# Tolerances: at 64^3 a CFD run of 2-4 cycles from the previous flow is
# periodic to 0.5 % cycle to cycle, but runs at kinematics 0.1 deg apart
# differ by 1-2 % of W (the box flow still drifts), so the coupled trim
# jitters at that level: measured HF residuals 0.5-2.5 % of W and steps of
# 0.7-1 deg from iteration 3 on (docs/performance.md). force/moment_tol 3 %
# and var_tol 1 deg sit above that floor; the loop itself is held to
# round-off by the synthetic-model tests (test_couple, test_external).
. "$(dirname "$0")/../lib.bash"
if [ "${FLAPTRIM_SANITIZED:-0}" = 1 ]; then
    echo "skipped: minutes of CFD under the sanitizers (the plain build runs it)"
    exit 77
fi
ex="$SRC/examples/drosophila.ini"
expect_status 0 "$FT" couple "$ex" -o "$TMP/c" -q --set output.plots=no "${leaky[@]}" \
    --set cfd.nx=64 --set cfd.ny=64 --set cfd.nz=64 \
    --set cfd.box_x=3.5 --set cfd.box_y=3.5 --set cfd.box_z=3.5 \
    --set cfd.min_cycles=3 --set cfd.max_cycles=4 --set cfd.threads=2 \
    --set coupling.max_iterations=8 --set coupling.force_tol=0.03 \
    --set coupling.moment_tol=0.03 --set coupling.var_tol=1deg --set coupling.delta_tol=0.1
grep -qF '"converged":	true' "$TMP/c/summary.json" || fail "CFD coupling did not converge"
# the last row of couple.csv: HF residual within 3 % of W, phi_max well
# above the QS trim's 52.5 deg (QS overpredicts the CFD lift by ~2x here)
awk -F, 'END { exit !($10 <= 0.03 && $2 > 60 && $2 < 80) }' "$TMP/c/couple.csv" ||
    fail "final iteration: $(tail -1 "$TMP/c/couple.csv")"
# warm starts: the runs after the first start from the previous flow and
# need fewer cycles on average than the cold first run (measured: 4 cold,
# 2-4 warm, the large first kinematic step taking the most)
awk -F, 'NR == 2 { c0 = $15 } NR > 2 { s += $15; n++ } END { exit !(n > 0 && s / n < c0) }' \
    "$TMP/c/couple.csv" ||
    fail "warm-started runs did not need fewer cycles: $(cut -d, -f15 "$TMP/c/couple.csv" | tr '\n' ' ')"
finish
