#!/usr/bin/env bash
# The accuracy-cost workflow through Slurm (pipelines/accuracy-cost.sh --slurm,
# docs/accuracy-cost.md): a one-node cluster of this machine (scripts/slurm-local.sh) runs the
# tiny coupled bed with the two knob settings of accuracy_cost_test.sh. Each pack and each run is
# its own Slurm job; `sharing`, the deviations and the table run where Snakemake runs; the CSV has
# a row per run. Then a workflow stopped while its jobs run cancels them, and the cluster is
# stopped. Needs root and the Debian packages slurm-wlm and munge (WITH_SLURM=1 scripts/setup.sh).
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/slurm_lib.sh"
slurm_start
ACC=(--scene "$SRC/tests/pipelines/scenes/coupled_tiny.toml"
     --preset "$SRC/tests/pipelines/scenes/accuracy_tiny_preset.toml" --cores 2 --members 2 --slurm)
SNAKE=(--default-resources slurm_partition=local --max-status-checks-per-second 1)

env -u USER BUILD_DIR="$BUILD" "$SRC/pipelines/accuracy-cost.sh" "${ACC[@]}" --only "gas2_refresh10 mr_no_t2star" \
  --out "$WORK/acc" -- "${SNAKE[@]}" >"$WORK/acc.log" 2>&1 || { cat "$WORK/acc.log"; fail "accuracy-cost.sh --slurm failed"; }
$PY - "$WORK/acc/accuracy.csv" <<'PYEOF'
import csv, math, sys
rows = {(r["run"], r["bed"]): r for r in csv.DictReader(open(sys.argv[1]))}
assert set(rows) == {("reference", "bed0"), ("reference", "bed1"), ("gas2_refresh10", "bed0"),
                     ("mr_no_t2star", "bed0")}, sorted(rows)
assert all(float(rows[("reference", "bed0")][f"d2_{m}_m2_s2"]) == 0.0 for m in ["mr_type", "frame1"])
for key, r in rows.items():
    assert math.isfinite(float(r["pressure_drop_mean_pa"])) and float(r["wall_h_per_simulated_s"]) > 0, key
print("ok: accuracy.csv has its 4 rows")
PYEOF

# 2 packs; 4 runs: the reference on both beds and gas2_refresh10 simulate, mr_no_t2star's job
# links the reference's variant (it shares the reference's simulation).
slurm_jobs "$WORK/acc.log" "$WORK/acc"
[[ ${JOBS_OF_RULE[pack]:-0} == 2 && ${JOBS_OF_RULE[run]:-0} == 4 && ${#SUBMITTED[@]} == 6 ]] ||
  { cat "$WORK/acc.log"; fail "Slurm ran ${JOBS_OF_RULE[pack]:-0} packs and ${JOBS_OF_RULE[run]:-0} runs of ${#SUBMITTED[@]} jobs, expected 2 and 4 of 6"; }
slurm_ran_locally "$WORK/acc.log" sharing deviations table
echo "ok: Slurm jobs ${SUBMITTED[*]}: 2 packs and 4 runs completed; sharing, deviations and table ran locally"

# Stopped while its jobs run, the workflow cancels them: a knob of 400 averages runs far longer
# than the test waits.
printf '[slow]\n"mr.averages" = 400\n' >"$WORK/slow.toml"
BUILD_DIR="$BUILD" "$SRC/pipelines/accuracy-cost.sh" "${ACC[@]}" --knobs "$WORK/slow.toml" --out "$WORK/stopped" \
  -- "${SNAKE[@]}" >"$WORK/stopped.log" 2>&1 &
RUN=$!
PIDS+=("$RUN")
slurm_stop_cancels "$RUN" "$WORK/stopped.log"
echo "ok: stopped, the workflow cancelled its Slurm jobs ${CANCELLED[*]}"
echo "PASS accuracy_slurm"
