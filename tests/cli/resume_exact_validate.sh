# flaptrim validate --resume continues exactly: the smoke level of every
# case, stopped by --stop-after-steps again and again (inside runs of cases
# 1, 3, 4 and 5) and resumed each time, leaves every
# output as the run never stopped: the runs' histories (DIR/runs/*/
# history.csv), the plots, results.json and report.md but for their wall
# times and the line naming the command. A wing run stopped with SIGINT once
# it has a checkpoint resumes the same; a finished set resumed again runs
# nothing ("taken whole") and changes nothing.
. "$(dirname "$0")/lib.bash"
# under the sanitizers cases 2 and 5 only (710 of the 4900 steps)
only=()
[ "${FLAPTRIM_SANITIZED:-0}" = 1 ] && only=(--only wing,insect)
run=(--smoke --checkpoint-every 40 "${only[@]}" -q)

# report.md: the first paragraph names the command and time, each case its
# wall time; the rest must agree
normalise() {
    sed -i -e '/^Level: /d' -e '/^Wall time /d' "$1/report.md"
}

expect_status 0 "$FT" validate "${run[@]}" -o "$TMP/whole"
[ -s "$TMP/whole/runs/wing_36x24x24/history.csv" ] || fail "no wing history"
head -1 "$TMP/whole/runs/wing_36x24x24/history.csv" | grep -qx 't_U_over_c,C_L,C_D' ||
    fail "wing history header: $(head -1 "$TMP/whole/runs/wing_36x24x24/history.csv")"

# the knob counts each case's steps from 0 in every call: 500 at a time
# stops twice in case 1 (1160 steps), once in case 3 (945), four times in
# case 4 (2133) and once in case 5 (560); case 2 (150) is stopped by SIGINT
# below
n=500
[ "${FLAPTRIM_SANITIZED:-0}" = 1 ] && n=100
: >"$TMP/stops"
got=4
for i in $(seq 1 14); do
    extra=()
    [ "$i" -gt 1 ] && extra=(--resume)
    "$FT" validate "${run[@]}" -o "$TMP/stop" --stop-after-steps "$n" "${extra[@]}" \
        >"$TMP/out" 2>"$TMP/err"
    got=$?
    [ "$got" -eq 0 ] && break
    [ "$got" -eq 4 ] || fail "stopped run $i: exit $got (want 4): $(head -c 300 "$TMP/err")"
    expect_err "from which --resume continues"
    [ -e "$TMP/stop/report.md" ] && fail "stopped run $i wrote report.md"
    cat "$TMP/err" >>"$TMP/stops"
done
[ "$got" -eq 0 ] || fail "not finished after 14 resumes"
if [ "${FLAPTRIM_SANITIZED:-0}" = 1 ]; then
    want=("insect: CFD")
else
    want=("sphere at Re" "flapping wing alpha" "insect: CFD")
    [ "$(grep -c 'stopped at' "$TMP/stops")" -ge 7 ] ||
        fail "only $(grep -c 'stopped at' "$TMP/stops") stops (8 expected)"
fi
for w in "${want[@]}"; do
    grep -qF "$w" "$TMP/stops" || fail "no stop in the run of '$w': $(cat "$TMP/stops")"
done
normalise "$TMP/whole"
normalise "$TMP/stop"
same_outputs "$TMP/whole" "$TMP/stop"

# a finished set resumed: every run read back, nothing changes
cp -r "$TMP/stop" "$TMP/again"
expect_status 0 "$FT" validate --smoke --checkpoint-every 40 "${only[@]}" -o "$TMP/again" --resume
expect_err "taken whole"
grep -qF "resumed at" "$TMP/err" && fail "a finished run was resumed: $(grep -F "resumed at" "$TMP/err" | head -2)"
normalise "$TMP/again"
same_outputs "$TMP/whole" "$TMP/again"

# SIGINT in the wing run once its first checkpoint is there (a checkpoint,
# exit 4), then --resume; the real signal is left to the plain build
if [ "${FLAPTRIM_SANITIZED:-0}" != 1 ]; then
    w=(--smoke --only wing --checkpoint-every 20 -q)
    expect_status 0 "$FT" validate "${w[@]}" -o "$TMP/wing_whole"
    "$FT" validate "${w[@]}" -o "$TMP/sig" >"$TMP/out" 2>"$TMP/err" &
    pid=$!
    wait_for "$TMP/sig/runs/wing_36x24x24/checkpoint.h5"
    kill -INT "$pid"
    wait "$pid"
    got=$?
    if [ -e "$TMP/sig/report.md" ]; then
        echo "note: SIGINT came after the run ended (exit $got)"
    else
        [ "$got" -eq 4 ] || fail "SIGINT: exit $got (want 4)"
    fi
    expect_status 0 "$FT" validate "${w[@]}" -o "$TMP/sig" --resume
    normalise "$TMP/wing_whole"
    normalise "$TMP/sig"
    same_outputs "$TMP/wing_whole" "$TMP/sig"
fi

# bad usage: exit 2, nothing written
expect_status 2 "$FT" validate --smoke --checkpoint-every 0 -o "$TMP/bad"
expect_err "checkpoint-every"
expect_status 2 "$FT" validate --smoke --stop-after-steps x -o "$TMP/bad"
expect_err "stop-after-steps"
[ -z "$(ls -A "$TMP/bad" 2>/dev/null)" ] || fail "bad usage wrote output"
finish
