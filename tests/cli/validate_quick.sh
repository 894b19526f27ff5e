# flaptrim validate at the quick level (the smoke level where the build is
# sanitized or unoptimised: FT_VALIDATE_LEVEL=smoke from tests/CMakeLists.txt):
# every check passes (exit 0), report.md holds the table of every case and
# embeds plots that exist, results.json agrees; bad usage is exit 2 and
# writes nothing; a run that fails after some cases leaves no report.
. "$(dirname "$0")/lib.bash"
level=${FT_VALIDATE_LEVEL:-quick}
# sanitized builds also say so through FLAPTRIM_SANITIZED (tests/CMakeLists.txt)
if [ "${FLAPTRIM_SANITIZED:-}" = 1 ]; then level=smoke; fi
expect_status 0 "$FT" validate "--$level" -o "$TMP/v" -q
r="$TMP/v/report.md"
[ -s "$r" ] || fail "no report.md"
grep -q "^Level: \*\*$level\*\*" "$r" || fail "report level"
grep -q '^| quantity | reference | computed | error | tolerance | pass | reference source |' "$r" || fail "report table header"
for c in "1. Sphere" "2. Impulsively" "3. Single hovering" "4. Grid" "5. Insect"; do
    grep -q "^## $c" "$r" || fail "report lacks case '$c'"
done
grep -q '| \*\*FAIL\*\* |' "$r" && fail "a check failed: $(grep -F '**FAIL**' "$r" | head -3)"
[ "$(grep -c '| pass |' "$r")" -ge 20 ] || fail "fewer than 20 passing checks in report.md"
n=0
for png in $(grep -o '](\([a-z_]*\.png\))' "$r" | tr -d '()]'); do
    [ -s "$TMP/v/$png" ] || fail "report embeds missing $png"
    n=$((n + 1))
done
[ "$n" -ge 8 ] || fail "only $n plots embedded"
grep -q '"pass":	true' "$TMP/v/results.json" || fail "results.json does not say pass"
expect_out "report: $TMP/v/report.md"
# bad usage: exit 2, nothing written
expect_status 2 "$FT" validate --quick --full -o "$TMP/bad"
expect_status 2 "$FT" validate --only nosuchcase -o "$TMP/bad"
expect_err "unknown case"
expect_status 2 "$FT" validate --threads 0 -o "$TMP/bad"
expect_status 2 "$FT" validate some.ini -o "$TMP/bad"
expect_status 2 "$FT" validate --bogus -o "$TMP/bad"
expect_status 2 "$FT" validate --c-eta-scale 0 -o "$TMP/bad"
expect_err "c-eta-scale"
expect_status 2 "$FT" validate --c-eta-scale 1x -o "$TMP/bad"
expect_status 2 "$FT" validate --insect "$TMP/no_such.ini" -o "$TMP/bad"
[ -z "$(ls -A "$TMP/bad" 2>/dev/null)" ] || fail "bad usage wrote output"
# a case that fails after another one ran: no partial report
printf '[wing]\nno_such_key = 1\n' >"$TMP/bad.ini"
expect_status 2 "$FT" validate --smoke --only wing,insect --insect "$TMP/bad.ini" -o "$TMP/fail" -q
expect_err "no_such_key"
[ -z "$(ls -A "$TMP/fail" 2>/dev/null)" ] || fail "a failed run left output: $(ls "$TMP/fail")"
finish
