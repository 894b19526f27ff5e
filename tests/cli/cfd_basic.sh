# flaptrim cfd on a tiny grid: the documented files and columns, the
# trim.json hand-over, and refusals (a failed trim, an impossible grid).
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
tiny=(--set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=1 --set cfd.max_cycles=1 --set output.plots=no -q)
expect_status 0 "$FT" trim "$ex" -o "$TMP/trim" --set output.plots=no
expect_status 0 "$FT" cfd "$ex" -o "$TMP/cfd" --kinematics "$TMP/trim/trim.json" "${tiny[@]}"
for f in cfd_history.csv cycles.csv summary.json span_loads.csv; do
    [ -s "$TMP/cfd/$f" ] || fail "no $f"
done
head -1 "$TMP/cfd/cfd_history.csv" | grep -q '^phase,t_s,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm,P_W' || fail "cfd_history header"
[ "$(head -1 "$TMP/cfd/cfd_history.csv")" = "$(head -1 "$TMP/trim/trim_history.csv")" ] || fail "cfd and trim histories have different columns"
for k in '"steps"' '"cycles"' '"periodic"' '"wall_time_s"' '"mean"' '"lift_to_power_N_per_W"'; do
    grep -q "$k" "$TMP/cfd/summary.json" || fail "summary.json lacks $k"
done
grep -q '"phi_max_deg":	52.5' "$TMP/cfd/summary.json" || fail "the trimmed kinematics were not used"
[ "$(wc -l <"$TMP/cfd/cycles.csv")" -eq 2 ] || fail "cycles.csv rows"
# the set-up a load is a result of, and the defaults: C_eta from a 1 % leak
# (the estimate solved for C_eta gives back 0.01 to round-off), rk3_split
python3 - "$TMP/cfd/summary.json" 0.01 rk3_split <<'PY' || fail "defaults in summary.json"
import json, sys
d = json.load(open(sys.argv[1]))
assert abs(d["leak"] - float(sys.argv[2])) < 1e-12, d["leak"]
assert d["scheme"] == sys.argv[3], d["scheme"]
assert d["c_eta_T"] > 0 and d["sponge_R"] == 0.3 and len(d["box_R"]) == 3, d
PY
# a given c_eta is run as given (the leak then follows from it) ...
expect_status 0 "$FT" cfd "$ex" -o "$TMP/ce" "${tiny[@]}" --set cfd.c_eta=0.003 --set cfd.scheme=ab2
grep -q '"c_eta_T":	0.003,' "$TMP/ce/summary.json" || fail "the given c_eta was not run"
# ... and giving it with a leak is refused, naming both, before any output
expect_status 2 "$FT" cfd "$ex" -o "$TMP/both" "${tiny[@]}" --set cfd.leak=0.02 --set cfd.c_eta=0.003
expect_err "cfd.c_eta and cfd.leak"
[ ! -e "$TMP/both" ] || fail "output written for a refused case"
# a trim that failed is not a trim to run
expect_status 3 "$FT" trim "$ex" -o "$TMP/fail" --set "flight.speed=2 m/s" --set output.plots=no
expect_status 2 "$FT" cfd "$ex" -o "$TMP/cfd2" --kinematics "$TMP/fail/trim.json" "${tiny[@]}"
expect_err "converged"
# a grid that cannot fit in memory is refused before anything runs
expect_status 2 "$FT" cfd "$ex" -o "$TMP/cfd3" --set cfd.nx=4096 --set cfd.ny=4096 --set cfd.nz=4096 -q
expect_err "GiB"
[ -z "$(ls -A "$TMP/cfd3" 2>/dev/null)" ] || fail "output written for a refused grid"
finish
