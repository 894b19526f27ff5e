# flaptrim cfd --resume continues exactly: a run stopped by [cfd]
# stop_after_steps, killed with SIGKILL or stopped with SIGINT once it has
# written a checkpoint, and resumed, leaves every output file byte for byte
# as the run that was never stopped (tests/cli/lib.bash same_outputs names
# the few run-specific fields: wall times, how this invocation began); a
# finished run resumed with a larger max_cycles runs the extra cycles and
# ends as a run that ran them all, one resumed with a smaller periodic_tol
# runs on; the temporaries of killed runs are removed by the next run.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=2 --set cfd.max_cycles=2
      --set cfd.field_phases=0,0.5 -q)
# 24^3 for the real signals: a run of ~1.5 s, so that the signal sent once
# the first checkpoint (step 50) is there lands mid-run
sig=("${leaky[@]}" --set cfd.nx=24 --set cfd.ny=24 --set cfd.nz=24 --set cfd.min_cycles=2 --set cfd.max_cycles=2
     --set cfd.checkpoint_every=50 --set output.plots=no -q)

expect_status 0 "$FT" cfd "$ex" -o "$TMP/whole" "${tiny[@]}"
# stopped in its second cycle (~560 steps a cycle), resumed
expect_status 4 "$FT" cfd "$ex" -o "$TMP/stop" "${tiny[@]}" --set cfd.stop_after_steps=850
expect_status 0 "$FT" cfd "$ex" -o "$TMP/stop" "${tiny[@]}" --resume
same_outputs "$TMP/whole" "$TMP/stop"
# stopped again after the resumed part began, then resumed
expect_status 4 "$FT" cfd "$ex" -o "$TMP/twice" "${tiny[@]}" --set cfd.stop_after_steps=300
expect_status 4 "$FT" cfd "$ex" -o "$TMP/twice" "${tiny[@]}" --set cfd.stop_after_steps=700 --resume
expect_status 0 "$FT" cfd "$ex" -o "$TMP/twice" "${tiny[@]}" --resume
same_outputs "$TMP/whole" "$TMP/twice"

# real signals: SIGKILL (nothing written at the kill; maybe a checkpoint
# temporary left) and SIGINT (a checkpoint, exit 4, the code path of
# stop_after_steps above); under the sanitizers a minute more for no new
# code, so the plain build runs them
[ "${FLAPTRIM_SANITIZED:-0}" = 1 ] || expect_status 0 "$FT" cfd "$ex" -o "$TMP/sig_whole" "${sig[@]}"
for s in KILL INT; do
    [ "${FLAPTRIM_SANITIZED:-0}" = 1 ] && break
    "$FT" cfd "$ex" -o "$TMP/sig_$s" "${sig[@]}" >"$TMP/out" 2>"$TMP/err" &
    pid=$!
    wait_for "$TMP/sig_$s/checkpoint.h5"
    kill -"$s" "$pid"
    wait "$pid"
    got=$?
    # on a heavily loaded machine the signal may land after the run ended:
    # the outputs must still be the same, the resume is then untested
    if [ -e "$TMP/sig_$s/summary.json" ]; then
        echo "note: SIG$s came after the run ended (exit $got)"
    elif [ "$s" = INT ]; then
        [ "$got" -eq 4 ] || fail "SIGINT: exit $got (want 4)"
    fi
    expect_status 0 "$FT" cfd "$ex" -o "$TMP/sig_$s" "${sig[@]}" --resume
    same_outputs "$TMP/sig_whole" "$TMP/sig_$s"
done

# a run that ended periodic (tolerance 0.5: after its third cycle, as
# measured at 16^3), resumed with max_cycles 5, runs cycles 4 and 5 and then
# holds what a run of 5 cycles holds
per=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=3 --set output.plots=no -q)
expect_status 0 "$FT" cfd "$ex" -o "$TMP/per" "${per[@]}" --set cfd.max_cycles=4 --set cfd.periodic_tol=0.5
grep -q '"cycles":	3' "$TMP/per/summary.json" || fail "the periodic run did not stop after 3 cycles"
cp -r "$TMP/per" "$TMP/per_tol"
expect_status 0 "$FT" cfd "$ex" -o "$TMP/per" "${per[@]}" --set cfd.max_cycles=5 --set cfd.periodic_tol=0.5 --resume
grep -q '"cycles_run":	2' "$TMP/per/summary.json" || fail "a larger max_cycles ran $(grep cycles_run "$TMP/per/summary.json")"
expect_status 0 "$FT" cfd "$ex" -o "$TMP/five" "${per[@]}" --set cfd.max_cycles=5 --set cfd.periodic_tol=1e-9
for f in cycles.csv cfd_history.csv span_loads.csv split_loads.csv; do
    cmp -s "$TMP/five/$f" "$TMP/per/$f" || fail "$f after the extra cycles differs from a 5-cycle run"
done
# the same run resumed with a smaller periodic_tol is judged again: not
# periodic to 1e-9, it runs on to max_cycles
expect_status 0 "$FT" cfd "$ex" -o "$TMP/per_tol" "${per[@]}" --set cfd.max_cycles=4 --set cfd.periodic_tol=1e-9 --resume
grep -q '"cycles":	4' "$TMP/per_tol/summary.json" || fail "a smaller periodic_tol did not run on"
# and with the same options a finished run runs nothing
expect_status 0 "$FT" cfd "$ex" -o "$TMP/per_tol" "${per[@]}" --set cfd.max_cycles=4 --set cfd.periodic_tol=1e-9 --resume
grep -q '"cycles_run":	0' "$TMP/per_tol/summary.json" || fail "a finished run ran again"

# temporaries of killed runs (their pid is gone) are removed by the next
# run in the directory; a live process's (this shell's) stays
sh -c 'exit 0' &
dead=$!
wait "$dead"
touch "$TMP/whole/checkpoint.h5.tmp.$dead" "$TMP/whole/summary.json.tmp.$dead" \
    "$TMP/whole/fields/fields_0000.h5.tmp.$dead" "$TMP/whole/cycles.csv.tmp.$$"
mkdir -p "$TMP/whole/fields.old.$dead" && touch "$TMP/whole/fields.old.$dead/fields_0000.h5"
expect_status 0 "$FT" cfd "$ex" -o "$TMP/whole" "${tiny[@]}"
for f in checkpoint.h5.tmp.$dead summary.json.tmp.$dead fields/fields_0000.h5.tmp.$dead fields.old.$dead; do
    [ ! -e "$TMP/whole/$f" ] || fail "$f of a killed run was left"
done
[ -e "$TMP/whole/cycles.csv.tmp.$$" ] || fail "a live process's temporary was removed"
finish
