# Bad input: a clear message naming file, line and key, exit status 2, and
# no output written.
. "$(dirname "$0")/lib.bash"
run_bad() { # NAME CONTENT EXPECTED-TEXT...
    local name=$1 content=$2; shift 2
    printf '%b' "$content" >"$TMP/$name.ini"
    expect_status 2 "$FT" qs "$TMP/$name.ini" -o "$TMP/out_$name"
    for t in "$@"; do expect_err "$t"; done
    [ -z "$(ls -A "$TMP/out_$name" 2>/dev/null)" ] || fail "$name: output written"
}
run_bad unknown_key '[wing]\nlength = 3 mm\nlenght = 3 mm\n' "$TMP/unknown_key.ini:3" lenght "length"
run_bad missing_unit2 '[wing]\n\nlength = 3\n' "missing_unit2.ini:3" length unit
run_bad wrong_unit '[vehicle]\nmass = 1.11 mm\n' "wrong_unit.ini:2" mass
run_bad range '[kinematics]\nphi_max = 120 deg\n' "range.ini:2" phi_max
run_bad nonfinite '[air]\ndensity = nan kg/m^3\n' "nonfinite.ini:2" density
run_bad section '[wings]\nlength = 3 mm\n' "section.ini:1" wings
run_bad syntax '[wing\nlength = 3 mm\n' "syntax.ini:1"
run_bad badenum '[wing]\nplanform = hexagon\n' "badenum.ini:2" planform drosophila
run_bad duplicate '[wing]\nlength = 3 mm\nlength = 4 mm\n' "duplicate.ini:3" length
run_bad badprecision '[cfd]\nprecision = quad\n' "badprecision.ini:2" cfd.precision "double, single"
expect_status 2 "$FT" qs "$TMP/does_not_exist.ini" -o "$TMP/out_missing"
expect_err "does_not_exist.ini"
printf '[wing]\nlength = 3 mm\n' >"$TMP/good.ini"
expect_status 2 "$FT" qs "$TMP/good.ini" -o "$TMP/out_set" --set wing.length=3
expect_err "--set"
expect_err "wing.length"
expect_status 2 "$FT" qs "$TMP/good.ini" --set wing.lenght=3mm
expect_err "length"
expect_status 2 "$FT" qs "$TMP/good.ini" --set nonsense
expect_status 2 "$FT" qs "$TMP/good.ini" --bogus-option
expect_status 2 "$FT" qs
expect_status 2 "$FT" frobnicate "$TMP/good.ini"
expect_status 0 "$FT" qs --help
expect_status 0 "$FT" --help
[ -z "$(ls -A "$TMP/out_set" 2>/dev/null)" ] || fail "output written on bad --set"
expect_status 2 "$FT" cfd "$SRC/examples/drosophila.ini" -o "$TMP/out_prec" --set cfd.precision=half
expect_err "--set cfd.precision=half"
expect_err "double, single"
[ -z "$(ls -A "$TMP/out_prec" 2>/dev/null)" ] || fail "output written on a bad cfd.precision"
finish
