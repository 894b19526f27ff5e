# Helpers for the command-line tests (sourced, not a test itself): each test script is run as
#   bash SCRIPT FLAPTRIM SOURCE_DIR SCRATCH_DIR
set -u
FT=$1
SRC=$2
TMP=$3
rm -rf "$TMP" && mkdir -p "$TMP"
failures=0

# The leaky explicit plate (C_eta 0.002 T as given, ab2) that the tests of
# the run's mechanics (resume, warm start, faults, MPI) were sized on: the
# default leak-set C_eta with rk3_split costs ~6x a cycle and those tests
# check bytes and files, not loads. cfd_basic.sh runs the defaults.
leaky=(--set cfd.c_eta=0.002 --set cfd.scheme=ab2)

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_status CODE CMD...: run CMD, capture stdout/stderr in $TMP/out, $TMP/err
expect_status() {
    local want=$1; shift
    "$@" >"$TMP/out" 2>"$TMP/err"
    local got=$?
    [ "$got" -eq "$want" ] || fail "exit $got (want $want): $* -- $(head -c 400 "$TMP/err")"
}

# expect_err TEXT: the last stderr contains TEXT
expect_err() { grep -qF -- "$1" "$TMP/err" || fail "stderr lacks '$1': $(head -c 400 "$TMP/err")"; }
expect_out() { grep -qF -- "$1" "$TMP/out" || fail "stdout lacks '$1': $(head -c 400 "$TMP/out")"; }

finish() {
    if [ "$failures" -ne 0 ]; then echo "$failures check(s) failed"; exit 1; fi
    echo "all checks passed"
}

# same_outputs REF DIR: DIR holds the same files as REF, byte for byte, but
# for what is by definition particular to one run (docs/cli.md, "Checkpoints
# and --resume"): the restart state checkpoint.h5 and checkpoint.h5.prev
# (solver state plus the wall time so far; .prev is whichever checkpoint came
# before the last), the wall-clock keys "wall_time_s", "fft_time_s",
# "hf_wall_time_s", "hf_seconds", the hf_wall_s column of couple.csv, and in
# cfd's summary.json how this invocation began, "start" and "cycles_run".
same_outputs() {
    local ref=$1 dir=$2 f
    (cd "$ref" && find . -type f ! -name 'checkpoint.h5*' | sort) >"$TMP/files_ref"
    (cd "$dir" && find . -type f ! -name 'checkpoint.h5*' | sort) >"$TMP/files_got"
    cmp -s "$TMP/files_ref" "$TMP/files_got" ||
        fail "$dir holds other files than $ref: $(diff "$TMP/files_ref" "$TMP/files_got" | head -5 | tr '\n' ' ')"
    while read -r f; do
        [ -f "$dir/$f" ] || continue
        case "$f" in
        *.json)
            grep -Ev '^[[:space:]]*"(wall_time_s|fft_time_s|hf_wall_time_s|hf_seconds|start|cycles_run)":' \
                "$ref/$f" >"$TMP/a"
            grep -Ev '^[[:space:]]*"(wall_time_s|fft_time_s|hf_wall_time_s|hf_seconds|start|cycles_run)":' \
                "$dir/$f" >"$TMP/b" ;;
        */couple.csv)
            awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "hf_wall_s") c = i }
                              { if (c) $c = "-"; print }' "$ref/$f" >"$TMP/a"
            awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "hf_wall_s") c = i }
                              { if (c) $c = "-"; print }' "$dir/$f" >"$TMP/b" ;;
        *) cp "$ref/$f" "$TMP/a"; cp "$dir/$f" "$TMP/b" ;;
        esac
        cmp -s "$TMP/a" "$TMP/b" || fail "$dir/$f differs from $ref/$f: $(diff "$TMP/a" "$TMP/b" 2>/dev/null | head -4 | tr '\n' ' ')"
    done <"$TMP/files_ref"
}

# wait_for FILE [TENTHS]: until FILE exists (at most TENTHS x 0.1 s, default 600)
wait_for() {
    local i
    for i in $(seq 1 "${2:-600}"); do
        [ -e "$1" ] && return 0
        sleep 0.1
    done
    fail "timed out waiting for $1"
    return 1
}
