# flaptrim sweep --coupled --resume continues the interrupted sweep exactly:
# the points and iterations an earlier run finished are reused bit for bit
# (each point starts from the previous one's kinematics and delta, so one
# inexact reuse would move every later point), an interrupted CFD run
# continues from its own checkpoint, and the resumed sweep leaves every
# output file byte for byte as the uninterrupted one (tests/cli/lib.bash
# same_outputs). Resuming a finished sweep changes no file.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
qs=(--vary 'flight.speed=0:0.25:0.5 m/s' --coupled --set coupling.solver=qs -q)

expect_status 0 "$FT" sweep "$ex" -o "$TMP/q" "${qs[@]}"
cp -r "$TMP/q" "$TMP/q_fin"
find "$TMP/q_fin" -type f -exec touch -d '-2 min' {} +
touch -d '-1 min' "$TMP/marker"
expect_status 0 "$FT" sweep "$ex" -o "$TMP/q_fin" "${qs[@]}" --resume
same_outputs "$TMP/q" "$TMP/q_fin"
[ -z "$(find "$TMP"/q_fin/point_*/iter_* -type f -newer "$TMP/marker")" ] ||
    fail "resuming a finished sweep rewrote $(find "$TMP"/q_fin/point_*/iter_* -type f -newer "$TMP/marker" | head -3)"
# killed in point 1 after its iteration 0 (point 2 not begun, no tables)
rm -rf "$TMP/p1" && cp -r "$TMP/q" "$TMP/p1"
rm -rf "$TMP/p1/point_2" "$TMP"/p1/sweep* "$TMP"/p1/point_1/*.csv "$TMP"/p1/point_1/*.json \
    "$TMP"/p1/point_1/*.png
for d in "$TMP"/p1/point_1/iter_*; do
    [ "$d" = "$TMP/p1/point_1/iter_0" ] || rm -rf "$d"
done
expect_status 0 "$FT" sweep "$ex" -o "$TMP/p1" "${qs[@]}" --resume
same_outputs "$TMP/q" "$TMP/p1"
# real SIGKILLs (whatever they hit)
for t in 0.1 0.3; do
    "$FT" sweep "$ex" -o "$TMP/kill_$t" "${qs[@]}" >/dev/null 2>&1 &
    pid=$!
    sleep "$t"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid"
    expect_status 0 "$FT" sweep "$ex" -o "$TMP/kill_$t" "${qs[@]}" --resume
    same_outputs "$TMP/q" "$TMP/kill_$t"
done

# ---- solver = cfd: two points at 24^3, one cycle a run, two iterations
# at most (they need not converge: exit 3) ------------------------------------
if [ "${FLAPTRIM_SANITIZED:-0}" = 1 ]; then
    echo "CFD part skipped under the sanitizers (the plain build runs it)"
    finish
    exit 0
fi
cfd=("${leaky[@]}" --vary 'flight.speed=0:0.25:0.25 m/s' --coupled --set output.plots=no
     --set trim.phi_sum_limit=180deg --set trim.beta_limit=89deg
     --set cfd.nx=24 --set cfd.ny=24 --set cfd.nz=24 --set cfd.clearance=1 --set cfd.min_cycles=1 --set cfd.max_cycles=1
     --set cfd.warm_min_cycles=1 --set cfd.checkpoint_every=50 --set coupling.max_iterations=2)
expect_status 3 "$FT" sweep "$ex" -o "$TMP/c" "${cfd[@]}" -q
[ -s "$TMP/c/point_0/iter_1/done.json" ] && [ -s "$TMP/c/point_1/iter_0/done.json" ] ||
    fail "the CFD sweep did not run 2 iterations at point 0 and 1 at point 1"
# stopped in point 0's first run (stop_after_steps, as SIGINT does)
expect_status 4 "$FT" sweep "$ex" -o "$TMP/c_stop" "${cfd[@]}" -q --set cfd.stop_after_steps=300
expect_status 3 "$FT" sweep "$ex" -o "$TMP/c_stop" "${cfd[@]}" --resume
expect_err "resuming from"
same_outputs "$TMP/c" "$TMP/c_stop"
# SIGKILL in point 1's first run, once it has a checkpoint of its own
"$FT" sweep "$ex" -o "$TMP/c_kill" "${cfd[@]}" -q >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/c_kill/point_1/iter_0/start.json"
for _ in $(seq 1 600); do
    [ -n "$(find "$TMP/c_kill/checkpoint.h5" -newer "$TMP/c_kill/point_1/iter_0/start.json" 2>/dev/null)" ] && break
    sleep 0.05
done
kill -KILL "$pid"
wait "$pid"
# on a heavily loaded machine the kill may land after that run ended: the
# outputs must still be the same, the checkpoint resume is then untested
late=0
[ -e "$TMP/c_kill/point_1/iter_0/done.json" ] && late=1 && echo "note: SIGKILL came after point 1's first run ended"
expect_status 3 "$FT" sweep "$ex" -o "$TMP/c_kill" "${cfd[@]}" --resume
[ "$late" = 1 ] || expect_err "resuming from"
same_outputs "$TMP/c" "$TMP/c_kill"
finish
