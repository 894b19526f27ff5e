# flaptrim cfd on two grid levels (tiny, one cycle each): the level grids
# and C_eta follow the stated rules, the reported means are the two-grid
# Richardson values of the per-level means, convergence.csv and the
# summary say so; bad level settings and a sponge that reaches the wings
# are refused before any output; a coupled trim on levels reports its
# uncertainty.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
loud=(--set cfd.points_per_chord=1.5 --set cfd.min_cycles=1 --set cfd.max_cycles=1 --set output.plots=no)
tiny=("${loud[@]}" -q)
expect_status 0 "$FT" trim "$ex" -o "$TMP/trim" --set output.plots=no
expect_status 0 "$FT" cfd "$ex" -o "$TMP/lv" --kinematics "$TMP/trim/trim.json" --levels 2 "${loud[@]}"
# a level stopped by the cycle limit says so (one cycle cannot be judged
# periodic), and the levels are then not extrapolated
expect_err "level 1 of 2 is not periodic after 1 cycles"
expect_err "level 2 of 2 is not periodic after 1 cycles"
expect_err "raise cfd.max_cycles"
# c/dx 1.5: the placement warning
expect_err "c/dx = 1.50 on the coarsest level, below 6.5"
[ -s "$TMP/lv/convergence.csv" ] || fail "no convergence.csv"
[ "$(wc -l <"$TMP/lv/convergence.csv")" -eq 9 ] || fail "convergence.csv: 8 quantities expected"
[ -s "$TMP/lv/checkpoint.h5.L0" ] && [ -s "$TMP/lv/checkpoint.h5.L1" ] || fail "one checkpoint per level expected"
python3 - "$TMP/lv/summary.json" <<'PY' || fail "levels summary"
import json, sys
s = json.load(open(sys.argv[1]))
c = s["convergence"]
g0, g1 = c["grids"]
assert c["levels"] == 2 and c["ratio"] == 1.5, c
# level grids n1 = 1.5 n0, one box; the k_eta rule: C_eta ~ dx^2
assert all(b == 1.5 * a for a, b in zip(g0["n"], g1["n"])), (g0["n"], g1["n"])
assert abs(g1["dx_R"] * 1.5 - g0["dx_R"]) < 1e-12 * g0["dx_R"]
assert abs(g1["c_eta"] / g0["c_eta"] - (1 / 1.5) ** 2) < 1e-12
# the default: the coarsest C_eta from a 1 % leak, which k_eta then refines
# as dx (the leak ~ C_eta/t, t = dx), stepped by rk3_split
assert abs(g0["leak"] - 0.01) < 1e-12 and abs(g1["leak"] / g0["leak"] - 1 / 1.5) < 1e-12, (g0, g1)
assert g0["scheme"] == g1["scheme"] == "rk3_split" and g0["sponge_R"] == 0.3, (g0, g1)
# levels with a start-up left in them: the finest grid's value, the
# coarse-to-fine difference as the error bar, nothing extrapolated
q = c["quantities"]["lift_N"]
f, co = g1["mean"]["lift_N"], g0["mean"]["lift_N"]
assert not g0["periodic"] and not g1["periodic"], (g0, g1)
assert q["status"] == "unsettled" and q["extrapolated"] is None, q
assert q["value"] == f and abs(q["error_bar"] - abs(f - co)) < 1e-12 * abs(f), (q, f, co)
assert abs(s["lift_N"] - f) < 1e-9 * abs(f), (s["lift_N"], f)
assert c["extrapolated"] is False and c["unsettled"] is True
PY
# periodic levels are extrapolated (three cycles, judged with a loose
# tolerance: the coarse level's cycle 1 to 2 change exceeds W)
expect_status 0 "$FT" cfd "$ex" -o "$TMP/lvp" --kinematics "$TMP/trim/trim.json" --levels 2 "${tiny[@]}" \
    --set cfd.min_cycles=3 --set cfd.max_cycles=3 --set cfd.periodic_tol=0.5
python3 - "$TMP/lvp/summary.json" <<'PY' || fail "periodic levels summary"
import json, sys
s = json.load(open(sys.argv[1]))
c = s["convergence"]
g0, g1 = c["grids"]
assert g0["periodic"] and g1["periodic"] and c["unsettled"] is False, c
# two grids, formal order 1: value = fine + (fine - coarse) / (1.5 - 1),
# error bar = 3 |fine - coarse| / 0.5 (Roache's two-grid safety factor)
q = c["quantities"]["lift_N"]
f, co = g1["mean"]["lift_N"], g0["mean"]["lift_N"]
assert q["status"] == "two-grid", q
assert abs(q["value"] - (f + (f - co) / 0.5)) < 1e-12 * abs(f), (q, f, co)
assert abs(q["error_bar"] - 3 * abs(f - co) / 0.5) < 1e-12 * abs(f)
# the reported cycle mean is the extrapolated one
assert abs(s["lift_N"] - q["value"]) < 1e-9 * abs(f), (s["lift_N"], q["value"])
assert c["extrapolated"] is True
PY
# refusals name the key and leave nothing behind
expect_status 2 "$FT" cfd "$ex" -o "$TMP/bad1" --kinematics "$TMP/trim/trim.json" --levels 4 "${tiny[@]}"
expect_err "cfd.levels"
expect_status 2 "$FT" cfd "$ex" -o "$TMP/bad2" --kinematics "$TMP/trim/trim.json" --set cfd.level_ratio=1.7 "${tiny[@]}"
expect_err "level_ratio"
expect_status 2 "$FT" cfd "$ex" -o "$TMP/bad3" --kinematics "$TMP/trim/trim.json" --set cfd.box_x=3.5 \
    --set cfd.box_y=3.5 --set cfd.box_z=3.5 --set cfd.sponge=0.6 "${tiny[@]}"
expect_err "cfd.sponge"
expect_err "cfd.box_y"
expect_status 2 "$FT" cfd "$ex" -o "$TMP/bad4" --kinematics "$TMP/trim/trim.json" --set cfd.box_x=3.5 "${tiny[@]}"
expect_err "give all three"
for d in bad1 bad2 bad3 bad4; do
    [ -z "$(ls -A "$TMP/$d" 2>/dev/null)" ] || fail "output written for refused run $d"
done
# a coupled trim on two levels: its trim variables carry an uncertainty
# one iteration cannot converge (exit 3); its summary still carries the error bars
expect_status 3 "$FT" couple "$ex" -o "$TMP/cp" --set cfd.levels=2 --set coupling.max_iterations=1 "${tiny[@]}"
python3 - "$TMP/cp/summary.json" <<'PY' || fail "couple uncertainty"
import json, sys
s = json.load(open(sys.argv[1]))
u = s["uncertainty"]
v = u["variables_deg"]
assert set(v) >= {"phi_max", "phi_off", "beta"}, v
assert all(x["sigma"] >= 0 and x["worst_case"] >= x["sigma"] - 1e-12 for x in v.values()), v
assert u["P_error_bar_W"] >= 0
PY
finish
