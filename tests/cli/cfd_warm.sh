# flaptrim cfd warm starts (cfd.warm_start, default on): a second run in the
# same directory with other kinematics starts from the first run's flow
# field; the same run again resumes its own checkpoint and runs no cycle; a
# stopped run evaluated again without --resume continues where it stopped
# and ends as the whole run; cfd.warm_start=false starts from rest.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=2 --set cfd.max_cycles=3
      --set output.plots=no)
json_has() { grep -q "$2" "$1/summary.json" || fail "$1/summary.json lacks $2"; }

expect_status 0 "$FT" cfd "$ex" -o "$TMP/a" "${tiny[@]}"
json_has "$TMP/a" '"start":	"cold"'
cp "$TMP/a/summary.json" "$TMP/first.json"
expect_status 0 "$FT" cfd "$ex" -o "$TMP/a" "${tiny[@]}" --set kinematics.phi_max="47 deg"
expect_err "warm start from the flow field of"
json_has "$TMP/a" '"start":	"warm"'
json_has "$TMP/a" '"warm_started":	true'
# the same run again: its own checkpoint, no cycle run (the warm run above
# wrote it)
expect_status 0 "$FT" cfd "$ex" -o "$TMP/a" "${tiny[@]}" --set kinematics.phi_max="47 deg"
expect_err "resuming from"
json_has "$TMP/a" '"start":	"resumed"'
json_has "$TMP/a" '"cycles_run":	0'
# this run's checkpoint, but with more cycles than max_cycles now allows:
# its flow field starts the run (case b) rather than refusing it
expect_status 0 "$FT" cfd "$ex" -o "$TMP/a" "${tiny[@]}" --set kinematics.phi_max="47 deg" \
    --set cfd.min_cycles=1 --set cfd.max_cycles=1
expect_err "warm start from the flow field of"
json_has "$TMP/a" '"start":	"warm"'
# off: from rest, as the first run (the same kinematics, the same numbers)
expect_status 0 "$FT" cfd "$ex" -o "$TMP/a" "${tiny[@]}" --set cfd.warm_start=false
json_has "$TMP/a" '"start":	"cold"'
grep -Ev '_time_s' "$TMP/first.json" >"$TMP/s1"
grep -Ev '_time_s' "$TMP/a/summary.json" >"$TMP/s2"
cmp -s "$TMP/s1" "$TMP/s2" || fail "warm_start=false differs from a first run: $(diff "$TMP/s1" "$TMP/s2" | head -5)"

# stopped, then run again without --resume: it continues (warm start case a)
expect_status 0 "$FT" cfd "$ex" -o "$TMP/whole" "${tiny[@]}"
expect_status 4 "$FT" cfd "$ex" -o "$TMP/part" "${tiny[@]}" --set cfd.stop_after_steps=700
expect_status 0 "$FT" cfd "$ex" -o "$TMP/part" "${tiny[@]}"
expect_err "resuming from"
for f in cycles.csv cfd_history.csv span_loads.csv; do
    cmp -s "$TMP/whole/$f" "$TMP/part/$f" || fail "$f of the continued run differs"
done
finish
