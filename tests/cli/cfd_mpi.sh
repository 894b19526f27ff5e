# mpiexec -n 2 flaptrim cfd: the grid split over two ranks (FFTW-MPI slabs)
# gives the one-process run's summary.json and cycles.csv to round-off (the
# transforms and the order of the global sums differ; docs/theory.md §12),
# rank 0 alone prints and writes; so do couple and sweep --coupled, whose
# ranks share the CFD; other commands refuse to run on several ranks. Skipped (77) unless CTest found MPI and mpiexec (FT_MPIEXEC, with
# the Open MPI environment of tests/CMakeLists.txt).
. "$(dirname "$0")/lib.bash"
if [ -z "${FT_MPIEXEC:-}" ] || [ ! -x "$FT_MPIEXEC" ]; then
    echo "skipped: no MPI build or no mpiexec"
    exit 77
fi
ex="$SRC/examples/drosophila.ini"
tiny=("${leaky[@]}" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.min_cycles=1 --set cfd.max_cycles=1
      --set output.plots=no)

expect_status 0 "$FT" cfd "$ex" -o "$TMP/one" "${tiny[@]}"
expect_status 0 "$FT_MPIEXEC" -n 2 "$FT" cfd "$ex" -o "$TMP/two" "${tiny[@]}"
[ "$(grep -c '^wrote ' "$TMP/out")" -eq 1 ] || fail "not rank 0 alone printed: $(grep -c '^wrote ' "$TMP/out") summaries"
grep -q '"ranks":	2' "$TMP/two/summary.json" || fail "the 2-rank run did not use 2 ranks"
grep -q '"ranks":	1' "$TMP/one/summary.json" || fail "the 1-process run says otherwise"

# every number of summary.json (but wall times and the rank count) within
# 1e-11 of the largest value of its unit (or of its object, without a
# unit suffix); measured 6e-15
nums() { grep -E '^[[:space:]]*"[A-Za-z0-9_]+":[[:space:]]*-?[0-9]' "$1" | grep -Ev '_time_s|"ranks"'; }
nums "$TMP/one/summary.json" >"$TMP/a"
nums "$TMP/two/summary.json" >"$TMP/b"
[ -s "$TMP/a" ] && [ "$(wc -l <"$TMP/a")" -eq "$(wc -l <"$TMP/b")" ] || fail "summary.json shapes differ"
paste "$TMP/a" "$TMP/b" | awk -F'\t' '
    function unit(k) { n = split(k, p, "_"); return n > 1 ? p[n] : "plain" }
    {
        # "key": value, | "key": value,
        split($0, f, "\"")
        key = f[2]
        split($0, v, ":")
        a = v[2] + 0; b = v[3] + 0
        # v[2] holds "value,\t\t\"key2\"": the numeric prefix is the value
        k[NR] = key; x[NR] = a; y[NR] = b; u = unit(key)
        s = (a < 0 ? -a : a); t = (b < 0 ? -b : b); if (t > s) s = t
        if (s > scale[u]) scale[u] = s
    }
    END {
        worst = 0; at = ""
        for (i = 1; i <= NR; i++) {
            d = x[i] - y[i]; if (d < 0) d = -d
            sc = scale[unit(k[i])]; r = sc > 0 ? d / sc : 0
            if (r > worst) { worst = r; at = k[i] }
        }
        printf "largest difference %.2e (%s)\n", worst, at
        exit !(worst < 1e-11)
    }' >"$TMP/cmp" || fail "1 and 2 ranks differ: $(cat "$TMP/cmp")"
cat "$TMP/cmp"
# cycles.csv, span_loads.csv and split_loads.csv (the pressure/viscous
# split: sums over both ranks' slabs): the same rows, every value within
# 1e-11 of the largest magnitude of its unit (the header's suffix: _N,
# _Nm, _W, _N_per_m, ...; the files carry 10 digits)
csv_close() {
    [ "$(wc -l <"$1")" -eq "$(wc -l <"$2")" ] || { echo "rows differ"; return 1; }
    paste -d, "$1" "$2" | awk -F, 'NR == 1 {
            n = NF / 2
            for (c = 1; c <= n; c++) {
                u[c] = $c
                sub(/^(right|left)_/, "", u[c]); sub(/^[^_]*_/, "", u[c]); sub(/^(p|v|penal)_/, "", u[c])
            }
            next
        }
        {
            for (c = 1; c <= n; c++) {
                a[NR, c] = $c + 0; b[NR, c] = $(c + n) + 0
                s = a[NR, c] < 0 ? -a[NR, c] : a[NR, c]; if (s > m[u[c]]) m[u[c]] = s
            }
            rows = NR
        }
        END {
            worst = 0
            for (r = 2; r <= rows; r++)
                for (c = 1; c <= n; c++) {
                    d = a[r, c] - b[r, c]; if (d < 0) d = -d
                    if (m[u[c]] > 0 && d / m[u[c]] > worst) worst = d / m[u[c]]
                }
            printf "largest difference %.2e\n", worst
            exit !(worst < 1e-11)
        }'
}
for f in cycles.csv span_loads.csv split_loads.csv; do
    csv_close "$TMP/one/$f" "$TMP/two/$f" >"$TMP/cmp_$f" || fail "$f: 1 and 2 ranks differ: $(cat "$TMP/cmp_$f")"
    echo "$f: $(cat "$TMP/cmp_$f")"
done

# couple and sweep --coupled on 2 ranks take ~8 min under the sanitizers
# (497 s measured, most of the sanitized suite): the plain build runs them
if [ "${FLAPTRIM_SANITIZED:-0}" = 1 ]; then
    echo "couple and sweep --coupled on 2 ranks skipped under the sanitizers (the plain build runs them)"
    finish
    exit 0
fi

# couple on 2 ranks: rank 0 runs QS, trims and writes, the ranks share the
# CFD; two iterations (the second from the first's delta) give the
# one-process couple.csv and summary.json to the same 1e-11 (at 16^3 no
# trim exists within the normal limits, so they are opened and the run
# stops unconverged, exit 3: the comparison is of the outputs; c/dx = 2 on
# the automatic grid, 27 x 32 x 20 points)
cpl=("${leaky[@]}" --set cfd.points_per_chord=2 --set cfd.min_cycles=1 --set cfd.max_cycles=1 --set output.plots=no
     --set coupling.max_iterations=2 --set "trim.phi_sum_limit=180 deg" --set "trim.beta_limit=89 deg")
expect_status 3 "$FT" couple "$ex" -o "$TMP/c1" "${cpl[@]}"
expect_status 3 "$FT_MPIEXEC" -n 2 "$FT" couple "$ex" -o "$TMP/c2" "${cpl[@]}"
[ "$(grep -c '^coupled trim' "$TMP/out")" -eq 1 ] || fail "couple: not rank 0 alone printed"
# couple.csv without its wall-time column
drop_wall() { awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "hf_wall_s") c = i }
                               { if (c) $c = "0"; print }' "$1"; }
drop_wall "$TMP/c1/couple.csv" >"$TMP/c1.csv"
drop_wall "$TMP/c2/couple.csv" >"$TMP/c2.csv"
[ "$(wc -l <"$TMP/c1.csv")" -eq 3 ] || fail "couple.csv: two iterations expected"
csv_close "$TMP/c1.csv" "$TMP/c2.csv" >"$TMP/cmp_couple" || fail "couple.csv: 1 and 2 ranks differ: $(cat "$TMP/cmp_couple")"
echo "couple.csv: $(cat "$TMP/cmp_couple")"
for k in 0 1; do
    [ -s "$TMP/c2/iter_$k/done.json" ] || fail "couple on 2 ranks: no iter_$k/done.json"
done
# resumed on 2 ranks, the finished run changes no file (every rank reads
# the records, rank 0 would write)
cp -r "$TMP/c2" "$TMP/c2_before"
expect_status 3 "$FT_MPIEXEC" -n 2 "$FT" couple "$ex" -o "$TMP/c2" --resume "${cpl[@]}"
expect_out "2 high-fidelity runs reused"
same_outputs "$TMP/c2_before" "$TMP/c2"
# sweep --coupled: every point's couple.csv the same way
sw=(--vary "flight.speed=0:0.5:0.5 m/s" --coupled "${cpl[@]}" --set coupling.max_iterations=1)
"$FT" sweep "$ex" -o "$TMP/s1" "${sw[@]}" -q >/dev/null 2>&1
"$FT_MPIEXEC" -n 2 "$FT" sweep "$ex" -o "$TMP/s2" "${sw[@]}" -q >/dev/null 2>&1
for p in point_0 point_1; do
    drop_wall "$TMP/s1/$p/couple.csv" >"$TMP/s1.csv"
    drop_wall "$TMP/s2/$p/couple.csv" >"$TMP/s2.csv"
    csv_close "$TMP/s1.csv" "$TMP/s2.csv" >"$TMP/cmp_sweep" || fail "sweep $p: 1 and 2 ranks differ: $(cat "$TMP/cmp_sweep")"
done
# a second QS model or an external command runs in one process
expect_status 2 "$FT_MPIEXEC" -n 2 "$FT" couple "$ex" -o "$TMP/cq" --set coupling.solver=qs -q
expect_err "runs in one process"

# other commands run in one process only
expect_status 2 "$FT_MPIEXEC" -n 2 "$FT" trim "$ex" -o "$TMP/trim"
expect_err "only 'flaptrim cfd', 'couple' and 'sweep --coupled' use them"
finish
