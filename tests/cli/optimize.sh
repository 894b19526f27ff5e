# flaptrim optimize: outputs, trim.json usable by --kinematics, an optimum at
# a bound, infeasible bounds (exit 3 naming the limit), bad --free/--bound
# (exit 2 naming the option, no output), and --from-couple.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
expect_status 0 "$FT" optimize "$ex" --free kinematics.alpha_mid -o "$TMP/opt" -q
for f in trim.json trim_history.csv trim_history.png optimize.json optimize_history.csv \
         optimize_history.png optimum.set; do
    [ -s "$TMP/opt/$f" ] || fail "no $f"
done
for k in '"converged":	true' '"P_W"' '"phi_max_deg"' '"alpha_mid_deg"' '"jacobian"' \
         '"optimization"' '"power_saving"' '"plain_trim"' '"active_bounds"'; do
    grep -qF "$k" "$TMP/opt/trim.json" || fail "trim.json lacks $k"
done
# the optimum saves power against the plain trim (the case's 40 deg is far
# from the QS optimum near 22 deg; the saving is measured, not assumed)
s=$(grep -o '"power_saving":[^,]*' "$TMP/opt/optimize.json" | cut -d: -f2 | tr -d '\t ')
awk -v s="$s" 'BEGIN { exit !(s > 0.1 && s < 1) }' || fail "power saving $s"
head -1 "$TMP/opt/optimize_history.csv" | grep -q '^evaluation,kinematics.alpha_mid_rad,phi_max_deg' ||
    fail "optimize_history.csv header"
grep -q '^--set=kinematics.alpha_mid=.*rad$' "$TMP/opt/optimum.set" || fail "optimum.set"
# the trim.json drives cfd (the optimum's alpha_mid is used)
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=1 --set cfd.max_cycles=1 --set output.plots=no -q)
a=$(grep -o '"alpha_mid_deg":	[0-9.]*' "$TMP/opt/trim.json" | head -1 | cut -f2 | cut -c1-5)
expect_status 0 "$FT" cfd "$ex" -o "$TMP/cfd" --kinematics "$TMP/opt/trim.json" "${tiny[@]}"
grep -q "\"alpha_mid_deg\":	$a" "$TMP/cfd/summary.json" || fail "cfd did not run the optimum's alpha_mid ($a)"
# an optimum at the bound is named as active
expect_status 0 "$FT" optimize "$ex" --free kinematics.alpha_mid --bound "kinematics.alpha_mid=30:60 deg" \
    -o "$TMP/bound" --set output.plots=no -q
expect_out "(lower bound)"
grep -q '"active_bounds":	\["kinematics.alpha_mid"\]' "$TMP/bound/optimize.json" || fail "active bound not named"
# no trim within the limits inside the bounds: exit 3, the limit named, no trim.json
expect_status 3 "$FT" optimize "$ex" --free kinematics.frequency --bound "kinematics.frequency=50:80 Hz" \
    -o "$TMP/infeasible" --set output.plots=no -q
expect_err "phi_max + |phi_off|"
expect_err "kinematics.frequency = 80 Hz (upper bound)"
[ ! -e "$TMP/infeasible/trim.json" ] || fail "an infeasible optimisation wrote trim.json"
grep -q '"why"' "$TMP/infeasible/optimize.json" || fail "optimize.json does not say why"
# bad --free / --bound: exit 2 naming the option, nothing written
expect_status 2 "$FT" optimize "$ex" --free kinematics.phi_max -o "$TMP/bad1"
expect_err "--free"
expect_err "trim variable"
expect_status 2 "$FT" optimize "$ex" --free kinematics.alpha_mdi -o "$TMP/bad2"
expect_err "kinematics.alpha_mdi"
expect_status 2 "$FT" optimize "$ex" --free kinematics.alpha_mid --bound "kinematics.alpha_mid=10:120 deg" -o "$TMP/bad3"
expect_err "--bound"
expect_status 2 "$FT" optimize "$ex" --free kinematics.alpha_mid --bound "kinematics.frequency=1:2 Hz" -o "$TMP/bad4"
expect_err "not a --free key"
expect_status 2 "$FT" optimize "$ex" --free kinematics.alpha_mid --objective speed -o "$TMP/bad5"
expect_err "--objective"
expect_status 2 "$FT" optimize "$ex" -o "$TMP/bad6"
expect_err "--free"
for d in bad1 bad2 bad3 bad4 bad5 bad6; do
    [ -z "$(ls -A "$TMP/$d" 2>/dev/null)" ] || fail "output written for $d"
done
# --from-couple: QS + the finished coupling's delta (a second QS model as the
# high-fidelity one, so it runs in a moment); a coupling that did not
# converge is refused
expect_status 0 "$FT" couple "$ex" --set coupling.solver=qs -o "$TMP/couple" --set output.plots=no -q
expect_status 0 "$FT" optimize "$ex" --free kinematics.alpha_mid --from-couple "$TMP/couple" \
    -o "$TMP/optc" --set output.plots=no -q
grep -q '"delta_iteration"' "$TMP/optc/optimize.json" || fail "from_couple not recorded"
# its plain trim is the coupled trim: QS + delta reproduces the HF power there
p_hf=$(grep -o '"P_W":[^,]*' "$TMP/couple/summary.json" | head -1 | cut -d: -f2 | tr -d '\t ')
p_pl=$(grep -A2 '"plain_trim"' "$TMP/optc/optimize.json" | grep -o '"P_W":[^,]*' | cut -d: -f2 | tr -d '\t ')
awk -v a="$p_hf" -v b="$p_pl" 'BEGIN { d = (a - b) / a; exit !(d < 1e-6 && d > -1e-6) }' ||
    fail "plain QS + delta power $p_pl differs from the coupled $p_hf"
# and couple runs from the optimum
expect_status 0 "$FT" couple "$ex" --set coupling.solver=qs $(cat "$TMP/optc/optimum.set") -o "$TMP/couple2" \
    --set output.plots=no -q
sed -i 's/"converged":	true/"converged":	false/' "$TMP/couple/summary.json"
expect_status 2 "$FT" optimize "$ex" --free kinematics.alpha_mid --from-couple "$TMP/couple" -o "$TMP/optc2" -q
expect_err "did not converge"
finish
