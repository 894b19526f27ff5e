# flaptrim couple --resume continues the interrupted coupled trim exactly:
# every iteration's kinematics and high-fidelity loads are reused bit for
# bit (iter_K/start.json, done.json), an interrupted CFD run continues from
# its own checkpoint (not taken for another run's), and the resumed trim
# leaves every output file byte for byte as the uninterrupted one
# (tests/cli/lib.bash same_outputs names the wall-clock fields it skips).
# Resuming a finished run changes no file.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
qs=(--set coupling.solver=qs)

# ---- solver = qs: the states a kill leaves, and real SIGKILLs ----------
expect_status 0 "$FT" couple "$ex" -o "$TMP/q" "${qs[@]}" -q
n=$(ls -d "$TMP"/q/iter_* | wc -l)
[ "$n" -ge 3 ] || fail "the QS coupling took $n iterations; the states below need 3"
# a finished run resumed: same bytes, and its iter_K/ files not rewritten
cp -r "$TMP/q" "$TMP/q_fin"
find "$TMP/q_fin" -type f -exec touch -d '-2 min' {} +
touch -d '-1 min' "$TMP/marker"
expect_status 0 "$FT" couple "$ex" -o "$TMP/q_fin" "${qs[@]}" -q --resume
same_outputs "$TMP/q" "$TMP/q_fin"
[ -z "$(find "$TMP"/q_fin/iter_* -type f -newer "$TMP/marker")" ] ||
    fail "resuming a finished run rewrote $(find "$TMP"/q_fin/iter_* -type f -newer "$TMP/marker" | head -3)"
# another high-fidelity model at the same kinematics: nothing is reused
cp -r "$TMP/q" "$TMP/q_other"
expect_status 0 "$FT" couple "$ex" -o "$TMP/q_other" "${qs[@]}" --set coupling.qs_coefficients=wang2004 --resume
grep -q "(resume)" "$TMP/err" && fail "an iteration of another HF model was reused"
# killed after iteration k was committed (k = 0, 1), with or without the
# next one's start.json; killed while committing iteration 1 (its
# histories published, done.json not)
state() { # NAME KEEP_DONE START_NEXT
    rm -rf "$TMP/$1" && cp -r "$TMP/q" "$TMP/$1"
    rm -f "$TMP/$1"/*.csv "$TMP/$1"/*.json "$TMP/$1"/*.png
    local k
    for ((k = $2 + 1; k < n; k++)); do
        rm -f "$TMP/$1/iter_$k"/{done.json,delta.csv,hf_history.csv,qs_history.csv}
        [ "$k" -eq $(($2 + 1)) ] && [ "$3" = 1 ] || rm -f "$TMP/$1/iter_$k/start.json"
    done
}
for s in "k0 0 1" "k0_bare 0 0" "k1 1 1"; do
    set -- $s
    state "$1" "$2" "$3"
    expect_status 0 "$FT" couple "$ex" -o "$TMP/$1" "${qs[@]}" -q --resume
    same_outputs "$TMP/q" "$TMP/$1"
done
state mid 0 1
cp "$TMP/q/iter_1/hf_history.csv" "$TMP/q/iter_1/qs_history.csv" "$TMP/mid/iter_1/"
expect_status 0 "$FT" couple "$ex" -o "$TMP/mid" "${qs[@]}" -q --resume
same_outputs "$TMP/q" "$TMP/mid"
# real SIGKILLs at a few moments of a run of ~0.3 s (whatever they hit)
for t in 0.05 0.15; do
    "$FT" couple "$ex" -o "$TMP/kill_$t" "${qs[@]}" -q >/dev/null 2>&1 &
    pid=$!
    sleep "$t"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid"
    expect_status 0 "$FT" couple "$ex" -o "$TMP/kill_$t" "${qs[@]}" -q --resume
    same_outputs "$TMP/q" "$TMP/kill_$t"
done

# ---- solver = cfd: 24^3, one cycle a run (at this grid the CFD's lift
# only trims within widened limits; the trim need not converge, exit 3) --
if [ "${FLAPTRIM_SANITIZED:-0}" = 1 ]; then
    echo "CFD part skipped under the sanitizers (the plain build runs it)"
    finish
    exit 0
fi
cfd=("${leaky[@]}" --set trim.phi_sum_limit=180deg --set trim.beta_limit=89deg
     --set cfd.nx=24 --set cfd.ny=24 --set cfd.nz=24 --set cfd.clearance=1 --set cfd.min_cycles=1 --set cfd.max_cycles=1
     --set cfd.warm_min_cycles=1 --set cfd.checkpoint_every=50 --set coupling.max_iterations=3)
expect_status 3 "$FT" couple "$ex" -o "$TMP/c" "${cfd[@]}" -q
[ -s "$TMP/c/iter_2/done.json" ] || fail "the CFD coupling ran fewer than 3 iterations"
# finished, resumed: nothing runs, no file changes
cp -r "$TMP/c" "$TMP/c_fin"
expect_status 3 "$FT" couple "$ex" -o "$TMP/c_fin" "${cfd[@]}" --resume
grep -q "cfd: cycle" "$TMP/err" && fail "resuming the finished CFD coupling ran the CFD"
same_outputs "$TMP/c" "$TMP/c_fin"
cmp -s "$TMP/c/checkpoint.h5" "$TMP/c_fin/checkpoint.h5" || fail "resuming the finished run rewrote its checkpoint"
# killed after iteration 2's CFD run ended, before the iteration was
# committed: that run is found finished in its checkpoint and not run again
cp -r "$TMP/c" "$TMP/c_end"
rm -f "$TMP"/c_end/*.csv "$TMP"/c_end/*.json "$TMP"/c_end/*.png "$TMP/c_end/iter_2/done.json" \
    "$TMP"/c_end/iter_2/*.csv
expect_status 3 "$FT" couple "$ex" -o "$TMP/c_end" "${cfd[@]}" --resume
expect_err "resuming from"
grep -q "cfd: cycle" "$TMP/err" && fail "the finished CFD run of iteration 2 ran again"
same_outputs "$TMP/c" "$TMP/c_end"
# stopped in iteration 0's run (stop_after_steps, as SIGINT does)
expect_status 4 "$FT" couple "$ex" -o "$TMP/c_stop" "${cfd[@]}" -q --set cfd.stop_after_steps=300
expect_status 3 "$FT" couple "$ex" -o "$TMP/c_stop" "${cfd[@]}" --resume
expect_err "resuming from"
same_outputs "$TMP/c" "$TMP/c_stop"
# SIGINT in iteration 1's run, SIGKILL in iteration 2's: the resumed run
# continues that run's own checkpoint, not as a warm start of another
for s in "INT 1" "KILL 2"; do
    set -- $s
    "$FT" couple "$ex" -o "$TMP/c_$1" "${cfd[@]}" -q >/dev/null 2>"$TMP/err" &
    pid=$!
    wait_for "$TMP/c_$1/iter_$2/start.json"
    # until iteration $2's run has written a checkpoint of its own
    for _ in $(seq 1 600); do
        [ -n "$(find "$TMP/c_$1/checkpoint.h5" -newer "$TMP/c_$1/iter_$2/start.json" 2>/dev/null)" ] && break
        sleep 0.05
    done
    kill -"$1" "$pid"
    wait "$pid"
    got=$?
    # on a heavily loaded machine the signal may land after the iteration
    # ended: the outputs must still be the same, the rest is then untested
    late=0
    [ -e "$TMP/c_$1/iter_$2/done.json" ] && late=1 && echo "note: SIG$1 came after iteration $2 ended"
    [ "$1" = KILL ] || [ "$late" = 1 ] || [ "$got" -eq 4 ] || fail "SIG$1: exit $got (want 4)"
    expect_status 3 "$FT" couple "$ex" -o "$TMP/c_$1" "${cfd[@]}" --resume
    grep -q "iteration $(($2 - 1)): high-fidelity loads from .* (resume)" "$TMP/err" ||
        fail "SIG$1: iteration $(($2 - 1)) was not reused"
    if [ "$late" = 0 ]; then
        expect_err "resuming from"
        # the interrupted iteration's run resumes its own checkpoint; a later
        # iteration may then start warm from it (same automatic box)
        grep -m1 -E "resuming from|warm start from the flow field" "$TMP/err" |
            grep -q "resuming from" ||
            fail "SIG$1: the interrupted run's checkpoint was taken for another run's"
    fi
    same_outputs "$TMP/c" "$TMP/c_$1"
done
finish
