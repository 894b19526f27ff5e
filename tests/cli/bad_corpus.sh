# The bad-input corpus (tests/data/bad/, listed with what each message must
# name in expect.tsv): every file is refused with exit status 2, a message
# naming the file, the line (where the file has lines) and the key, and no
# output directory. Then --set overrides (named "--set section.key") and
# files that are not regular files (FIFO, device, directory), which must be
# refused at once instead of blocking or reading forever.
. "$(dirname "$0")/lib.bash"
D="$SRC/tests/data/bad"
printf '[wing]\nlength = 3 mm\n' >"$TMP/good.ini"
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=1 --set cfd.max_cycles=1 -q)
n=0
# refused NAME LINE KEY OUT CMD...: exit 2, the message names NAME[:LINE] and KEY, OUT not made
refused() {
    local name=$1 line=$2 key=$3 out=$4; shift 4
    # a hang is a failure too: 20 s is far more than any refusal takes
    expect_status 2 timeout 20 "$@"
    if [ "$line" = - ]; then expect_err "$name"; else expect_err "$name:$line:"; fi
    [ "$key" = - ] || expect_err "$key"
    [ -e "$out" ] && fail "$name: output directory $out was left behind"
    n=$((n + 1))
}
while IFS=$'\t' read -r name line key cmd; do
    case "$name" in '#'* | '') continue ;; esac
    [ -e "$D/$name" ] || { fail "expect.tsv lists $name, which is not in $D"; continue; }
    out="$TMP/out_$name"
    case "$cmd" in
    qs) refused "$name" "$line" "$key" "$out" "$FT" qs "$D/$name" -o "$out" -q ;;
    cfd) refused "$name" "$line" "$key" "$out" "$FT" cfd "$D/$name" -o "$out" -q ;;
    kinematics) refused "$name" "$line" "$key" "$out" "$FT" cfd "$TMP/good.ini" --kinematics "$D/$name" -o "$out" "${tiny[@]}" ;;
    *) fail "expect.tsv: unknown command '$cmd' for $name" ;;
    esac
done <"$D/expect.tsv"
# every file of the corpus is in the list
for f in "$D"/*; do
    b=$(basename "$f")
    [ "$b" = expect.tsv ] || grep -q "^$b	" "$D/expect.tsv" || fail "$b is not listed in expect.tsv"
done

# --set: the message names the override, also when a check across keys blames it
set_refused() { # KEY ARGS...
    local key=$1; shift
    expect_status 2 "$FT" qs "$TMP/good.ini" -o "$TMP/out_set" -q "$@"
    expect_err "--set $key"
    [ -e "$TMP/out_set" ] && fail "--set $key: output directory left behind"
    n=$((n + 1))
}
set_refused wing.length --set wing.length=3
set_refused wing.lenght --set wing.lenght=3mm
set_refused nosuch.key --set nosuch.key=1
set_refused kinematics.left.phi_max --set kinematics.left.phi_max=100deg
set_refused wing.root_offset --set wing.root_offset=5mm
set_refused kinematics.left.phi_off --set kinematics.left.phi_off=60deg
set_refused cfd.max_cycles --set cfd.min_cycles=3 --set cfd.max_cycles=2
set_refused wing.length --set wing.length=1e-320mm
# a cross-key check caused by the override, not by the file's line
printf '[wing]\nroot_offset = 1 mm\n' >"$TMP/offset.ini"
expect_status 2 "$FT" qs "$TMP/offset.ini" -o "$TMP/out_set" -q --set wing.length=0.5mm
expect_err "--set wing.length"
n=$((n + 1))

# not regular files: refused at once, exit 2, naming the file
mkfifo "$TMP/fifo.ini" "$TMP/fifo.json"
ln -s /dev/zero "$TMP/zero.ini"
ln -s /dev/urandom "$TMP/urandom.json"
mkdir "$TMP/dir.ini"
for f in fifo.ini zero.ini dir.ini; do
    refused "$f" - "regular file" "$TMP/out_$f" "$FT" qs "$TMP/$f" -o "$TMP/out_$f" -q
done
for f in fifo.json urandom.json; do
    refused "$f" - "regular file" "$TMP/out_$f" "$FT" cfd "$TMP/good.ini" --kinematics "$TMP/$f" -o "$TMP/out_$f" "${tiny[@]}"
done
refused missing.json - "missing.json" "$TMP/out_missing" "$FT" cfd "$TMP/good.ini" --kinematics "$TMP/missing.json" -o "$TMP/out_missing" "${tiny[@]}"
refused missing.ini - "missing.ini" "$TMP/out_missing" "$FT" qs "$TMP/missing.ini" -o "$TMP/out_missing" -q

# legal but suspicious: an empty or comments-only case file runs the
# defaults, with a note on stderr
printf '; nothing here\n# nor here\n' >"$TMP/comments.ini"
expect_status 0 "$FT" qs "$TMP/comments.ini" -o "$TMP/out_comments" -q --set output.plots=no
expect_err "sets no key"
: >"$TMP/empty.ini"
expect_status 0 "$FT" qs "$TMP/empty.ini" -o "$TMP/out_empty" -q --set output.plots=no
expect_err "sets no key"
# CR-only line ends are read as lines: the same case as with LF
printf '[kinematics]\rphi_max = 60 deg\r' >"$TMP/cr_good.ini"
printf '[kinematics]\nphi_max = 60 deg\n' >"$TMP/lf_good.ini"
expect_status 0 "$FT" qs "$TMP/cr_good.ini" -o "$TMP/cr" -q --set output.plots=no
expect_status 0 "$FT" qs "$TMP/lf_good.ini" -o "$TMP/lf" -q --set output.plots=no
cmp -s "$TMP/cr/qs_history.csv" "$TMP/lf/qs_history.csv" || fail "CR-only file read differently from LF"
[ "$n" -ge 100 ] || fail "only $n refusals checked"
echo "$n bad inputs refused as promised"
finish
