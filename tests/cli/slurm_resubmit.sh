# examples/cluster/couple.slurm across a job time limit, with stand-ins for
# Slurm's commands: srun runs its command, sbatch records the resubmission,
# scontrol knows no job. Job 1 gets SIGTERM (what --signal=B:TERM sends the
# batch shell before the limit) in the coupled trim's second iteration: the
# script must forward it, flaptrim checkpoints and stops (exit 4), and the
# script resubmits itself with the same arguments. Job 2 (the recorded
# resubmission) must find the run, add --resume and finish it to the same
# outputs as an uninterrupted run (docs/cli.md, "Checkpoints and --resume").
. "$(dirname "$0")/lib.bash"
if [ "${FLAPTRIM_SANITIZED:-0}" = 1 ]; then
    echo "skipped under the sanitizers: a CFD coupled trim (the plain build runs it)"
    exit 77
fi
ex="$SRC/examples/drosophila.ini"
script="$SRC/examples/cluster/couple.slurm"
shims="$TMP/shims"
mkdir -p "$shims"
cat >"$shims/srun" <<'EOF'
#!/bin/bash
# srun stand-in: drop srun's own options, become the command (signals reach it)
while [ $# -gt 0 ] && [ "${1#-}" != "$1" ]; do shift; done
exec "$@"
EOF
cat >"$shims/sbatch" <<EOF
#!/bin/bash
# sbatch stand-in: record the submission, one argument a line
printf '%s\n' "\$@" >"$TMP/sbatch.args"
EOF
printf '#!/bin/sh\nexit 1\n' >"$shims/scontrol"
chmod +x "$shims"/*

cfd=("${leaky[@]}" --set trim.phi_sum_limit=180deg --set trim.beta_limit=89deg
     --set cfd.nx=24 --set cfd.ny=24 --set cfd.nz=24 --set cfd.clearance=1 --set cfd.min_cycles=1 --set cfd.max_cycles=1
     --set cfd.warm_min_cycles=1 --set cfd.checkpoint_every=50 --set coupling.max_iterations=3
     --set output.plots=no)
# the uninterrupted run (at 24^3 the trim need not converge: exit 3)
expect_status 3 "$FT" couple "$ex" -o "$TMP/ref" "${cfd[@]}" -q

# job 1: SIGTERM to the batch shell once iteration 1's run has a checkpoint
(cd "$TMP" && PATH="$shims:$PATH" FLAPTRIM="$FT" SLURM_CPUS_PER_TASK=1 \
    exec bash "$script" "$ex" "$TMP/run" "${cfd[@]}" >"$TMP/job1.log" 2>&1) &
pid=$!
wait_for "$TMP/run/iter_1/start.json"
for _ in $(seq 1 600); do
    [ -n "$(find "$TMP/run/checkpoint.h5" -newer "$TMP/run/iter_1/start.json" 2>/dev/null)" ] && break
    sleep 0.05
done
kill -TERM "$pid"
wait "$pid"
got=$?
if [ -e "$TMP/run/iter_1/done.json" ]; then
    # a heavily loaded machine may deliver the signal after the iteration:
    # the chain must still end with the same outputs
    echo "note: SIGTERM came after iteration 1 ended"
else
    [ "$got" -eq 4 ] || fail "job 1: exit $got (want 4): $(tail -3 "$TMP/job1.log")"
    grep -q "resubmitting with --resume" "$TMP/job1.log" || fail "job 1 did not say it resubmits"
    [ -s "$TMP/sbatch.args" ] || fail "job 1 did not call sbatch"
    # resubmitted: this script, the same case, output and options
    mapfile -t args <"$TMP/sbatch.args"
    [ "${args[0]}" = "$script" ] || fail "resubmitted ${args[0]}, not $script"
    [ "${args[*]:1}" = "$ex $TMP/run ${cfd[*]}" ] || fail "resubmitted with other arguments: ${args[*]:1}"

    # job 2: the resubmission, which must resume
    (cd "$TMP" && PATH="$shims:$PATH" FLAPTRIM="$FT" SLURM_CPUS_PER_TASK=1 \
        exec bash "${args[@]}" >"$TMP/job2.log" 2>&1)
    got=$?
    [ "$got" -eq 3 ] || fail "job 2: exit $got (want 3): $(tail -3 "$TMP/job2.log")"
    grep -q "resuming from" "$TMP/job2.log" || fail "job 2 did not resume the interrupted run"
    grep -q "finished without a trim" "$TMP/job2.log" || fail "job 2 did not report the end of the chain"
fi
same_outputs "$TMP/ref" "$TMP/run"
finish
