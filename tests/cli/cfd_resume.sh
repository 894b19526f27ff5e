# flaptrim cfd --resume: a run stopped in its second cycle (deterministically,
# by [cfd] stop_after_steps) and resumed writes the same cycles.csv,
# cfd_history.csv, span_loads.csv, summary.json (but its wall times) and
# field files as the run that was never stopped; nothing but the checkpoint
# is written by the stopped run; another case's checkpoint is refused, and
# so is one of the other precision ([cfd] precision);
# SIGINT stops a run with a checkpoint and exit status 4.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=2 --set cfd.max_cycles=2
      --set cfd.field_phases=0.5 --set output.plots=no -q)

expect_status 0 "$FT" cfd "$ex" -o "$TMP/whole" "${tiny[@]}"
[ -s "$TMP/whole/fields/fields.xmf" ] || fail "no fields/fields.xmf"
[ -s "$TMP/whole/fields/fields_0000.h5" ] || fail "no fields/fields_0000.h5"
[ -s "$TMP/whole/fields/inflow_0.5R_0000.h5" ] || fail "no inflow plane"
[ -s "$TMP/whole/checkpoint.h5" ] || fail "no checkpoint at the end"

# stopped three quarters through (a cycle is about 560 steps at 16^3)
expect_status 4 "$FT" cfd "$ex" -o "$TMP/part" "${tiny[@]}" --set cfd.stop_after_steps=850
expect_err "stopped at"
expect_err "--resume"
[ -s "$TMP/part/checkpoint.h5" ] || fail "the stopped run left no checkpoint"
for f in summary.json cycles.csv cfd_history.csv span_loads.csv fields; do
    [ ! -e "$TMP/part/$f" ] || fail "the stopped run wrote $f"
done

# another case's checkpoint is refused, and touches nothing
expect_status 2 "$FT" cfd "$ex" -o "$TMP/part" "${tiny[@]}" --resume --set cfd.c_eta=0.003
expect_err "another case"
[ ! -e "$TMP/part/summary.json" ] || fail "a refused resume wrote summary.json"

# a checkpoint of the other precision is refused, naming it, and touches nothing
expect_status 2 "$FT" cfd "$ex" -o "$TMP/part" "${tiny[@]}" --resume --set cfd.precision=single
expect_err "written in double precision, this run uses single"
expect_err "[cfd] precision"
[ ! -e "$TMP/part/summary.json" ] || fail "a refused resume wrote summary.json"

# resumed: the same outputs as the whole run
expect_status 0 "$FT" cfd "$ex" -o "$TMP/part" "${tiny[@]}" --resume
for f in cycles.csv cfd_history.csv span_loads.csv; do
    cmp -s "$TMP/whole/$f" "$TMP/part/$f" || fail "$f of the resumed run differs"
done
grep -q '"start":	"cold"' "$TMP/whole/summary.json" || fail "the whole run did not start cold"
grep -q '"start":	"resumed"' "$TMP/part/summary.json" || fail "the resumed run does not say so"
grep -Ev '_time_s|"start"|"cycles_run"' "$TMP/whole/summary.json" >"$TMP/s1"
grep -Ev '_time_s|"start"|"cycles_run"' "$TMP/part/summary.json" >"$TMP/s2"
cmp -s "$TMP/s1" "$TMP/s2" || fail "summary.json of the resumed run differs: $(diff "$TMP/s1" "$TMP/s2" | head -5)"
[ -s "$TMP/part/fields/fields_0000.h5" ] || fail "the resumed run has no fields"
[ ! -e "$TMP/part/fields.partial" ] || fail "fields.partial left behind"

# SIGINT: checkpoint, a message, exit 4, no outputs
"$FT" cfd "$ex" -o "$TMP/sig" "${tiny[@]}" --set cfd.max_cycles=200 >"$TMP/out" 2>"$TMP/err" &
pid=$!
for _ in $(seq 1 300); do
    [ -s "$TMP/sig/checkpoint.h5" ] && break
    sleep 0.1
done
kill -INT "$pid"
wait "$pid"
got=$?
[ "$got" -eq 4 ] || fail "SIGINT: exit $got (want 4): $(head -c 300 "$TMP/err")"
expect_err "stopped at"
[ ! -e "$TMP/sig/summary.json" ] || fail "an interrupted run wrote summary.json"
finish
