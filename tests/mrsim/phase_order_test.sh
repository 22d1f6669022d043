#!/usr/bin/env bash
# The paper's argument for random phase-encode order (section 3.3): on a field pulsing with a
# period of 64 excitations / 10 (so every average meets the same phase), sequential order gives a
# visibly corrupted map while random_permutation does not. Both mrsim runs share one stream.
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
MR="$PY $SRC/tests/mrsim/check_mr.py"
SCENE="$SRC/tests/mrsim/scenes/kinematic_pulsed.toml"
SET=(--set particles.count=1000 --set mr.averages=8 --set run.duration_s=5.2 --set motion.period_s=0.064)
EP=$(ipc_endpoint pulsed)
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --set mr.phase_order=sequential --from "$EP" --out "$WORK/seq.h5" \
  --timeout-s 60 2>"$WORK/seq.err" &
SEQ=$!; PIDS+=("$SEQ")
"$BIN/mrsim" --scene "$SCENE" "${SET[@]}" --from "$EP" --out "$WORK/rnd.h5" --timeout-s 60 2>"$WORK/rnd.err" &
RND=$!; PIDS+=("$RND")
"$BIN/simulate" --scene "$SCENE" "${SET[@]}" --publish "$EP" --wait 2 >/dev/null 2>&1
wait_ok "$SEQ" "mrsim sequential: $(cat "$WORK/seq.err")"
wait_ok "$RND" "mrsim random_permutation: $(cat "$WORK/rnd.err")"
seq=$($MR rms "$WORK/seq.h5")
rnd=$($MR rms "$WORK/rnd.h5")
echo "pulsed field (time average 0): RMS velocity over the bed interior: sequential $seq m/s, random_permutation $rnd m/s"
$PY -c "import sys; s, r = $seq, $rnd; sys.exit(0 if s > 2 * r and s > 0.03 else 1)" ||
  fail "sequential ($seq m/s) should be visibly worse than random_permutation ($rnd m/s): expected > 2x and > 0.03"
echo "PASS mrsim_phase_order"
