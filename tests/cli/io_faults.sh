# I/O faults end cleanly: a disk that fills while a CFD checkpoint is written
# gives exit 1 with a message (not SIGSEGV at exit from HDF5's atexit
# handler) and leaves no partial output; two runs on one output directory
# cannot mix their files: the second is refused (exit 2) while the first
# holds DIR/.flaptrim.lock, and a lock left by a killed run is taken over.
. "$(dirname "$0")/lib.bash"
ex="$SRC/examples/drosophila.ini"
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=1 --set cfd.max_cycles=1 --set output.plots=no -q)

# -- lock: a holder (flock(1) takes the same flock(2) lock flaptrim does)
printf '[wing]\nlength = 3 mm\n' >"$TMP/good.ini"
mkdir -p "$TMP/locked"
flock -o "$TMP/locked/.flaptrim.lock" sleep 5 &
holder=$!
sleep 0.5
expect_status 2 "$FT" qs "$TMP/good.ini" -o "$TMP/locked" -q
expect_err "in use by another flaptrim run"
expect_err "$TMP/locked"
[ -e "$TMP/locked/summary.json" ] && fail "the refused run wrote into the locked directory"
kill "$holder" 2>/dev/null
wait "$holder" 2>/dev/null
# a stale lock (its run is gone; the file holds a pid but nobody the flock)
echo 999999 >"$TMP/locked/.flaptrim.lock"
expect_status 0 "$FT" qs "$TMP/good.ini" -o "$TMP/locked" -q --set output.plots=no
[ -s "$TMP/locked/summary.json" ] || fail "no summary.json after taking over a stale lock"
[ -e "$TMP/locked/.flaptrim.lock" ] && fail "the lock file outlived its run"
# two real runs at once: one CFD run holds the directory while it computes
"$FT" cfd "$ex" -o "$TMP/busy" "${leaky[@]}" --set cfd.nx=24 --set cfd.ny=24 --set cfd.nz=24 --set cfd.min_cycles=2 --set cfd.max_cycles=2 --set output.plots=no -q >/dev/null 2>&1 &
first=$!
for _ in $(seq 50); do [ -e "$TMP/busy/.flaptrim.lock" ] && break; sleep 0.1; done
expect_status 2 "$FT" qs "$TMP/good.ini" -o "$TMP/busy" -q
expect_err "pid $first"
wait "$first" || fail "the first run failed"
[ -s "$TMP/busy/cfd_history.csv" ] || fail "the first run's results are missing"
[ -e "$TMP/busy/qs_history.csv" ] && fail "the refused run wrote into the busy directory"

# -- full disk: a 300 KiB tmpfs cannot hold the 16^3 checkpoint (~430 KB).
# Mounting needs root and a container that allows it; otherwise skip this part.
small="$TMP/small"
mkdir -p "$small"
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=300k tmpfs "$small" 2>/dev/null; then
    expect_status 1 "$FT" cfd "$ex" -o "$small/c" "${tiny[@]}"
    expect_err "No space left on device"
    grep -q "Segmentation\|core dumped" "$TMP/err" && fail "crashed on a full disk"
    [ -e "$small/c" ] && fail "a failed run on a full disk left $(ls -A "$small/c" | tr '\n' ' ')"
    umount "$small"
    # room for the first checkpoint only: the second fails, the first is kept
    mount -t tmpfs -o size=700k tmpfs "$small"
    expect_status 1 "$FT" cfd "$ex" -o "$small/c" "${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 \
        --set cfd.min_cycles=3 --set cfd.max_cycles=3 --set output.plots=no -q
    [ -s "$small/c/checkpoint.h5" ] || fail "the earlier checkpoint was lost"
    ls "$small/c" | grep -q '\.tmp\.' && fail "temporary files left behind"
    umount "$small"
else
    echo "full-disk part skipped: cannot mount a tmpfs here"
fi
finish
