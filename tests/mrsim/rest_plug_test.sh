#!/usr/bin/env bash
# Known answers on kinematic scenes, simulate -> mrsim live over ipc (docs/mr-sequence.md, "Checks"):
# rest reads 0 (|v| < 1e-3 m/s), plug reads V within 1 % in the bed interior, and plug flow
# above the encoding limit is reported as aliased on stdout/stderr and in the file.
set -euo pipefail
source "$2/tests/pipelines/lib.sh" "$@"
MR="$PY $SRC/tests/mrsim/check_mr.py"
SCENES="$SRC/tests/mrsim/scenes"

# live_mr NAME SCENE [--set ...]: runs simulate and mrsim linked, mrsim output in $WORK/NAME.h5
live_mr() {
  local name=$1 scene=$2; shift 2
  local ep; ep=$(ipc_endpoint "$name")
  "$BIN/mrsim" --scene "$scene" "$@" --from "$ep" --out "$WORK/$name.h5" --timeout-s 60 \
    >"$WORK/$name.out" 2>"$WORK/$name.err" &
  local pid=$!; PIDS+=("$pid")
  "$BIN/simulate" --scene "$scene" "$@" --publish "$ep" --wait 1 >/dev/null 2>&1
  wait_ok "$pid" "mrsim on $name: $(cat "$WORK/$name.err")"
}

live_mr rest "$SCENES/kinematic_rest.toml"
$MR near "$WORK/rest.h5" 0.0 1e-3 300
live_mr plug "$SCENES/kinematic_plug.toml"
$MR near "$WORK/plug.h5" 0.1 1e-3 300
grep -q "dropped" "$WORK/plug.err" || fail "mrsim did not report the particles dropped for jumps"
[[ $($MR attr "$WORK/plug.h5" dropped_jump) -gt 0 ]] || fail "plug wrapping at the bed top dropped no particle"

live_mr fast "$SCENES/kinematic_plug.toml" --set motion.velocity_m_s=0.5
aliased=$($MR attr "$WORK/fast.h5" aliased_pixels)
echo "plug at 0.5 m/s (limit 0.366 m/s): $aliased aliased pixels"
[[ $aliased -gt 500 ]] || fail "plug above the encoding limit: $aliased aliased pixels reported, expected > 500"
grep -q "ALIASED" "$WORK/fast.err" || fail "no ALIASED warning on stderr: $(cat "$WORK/fast.err")"
grep -q "aliased pixels $aliased" "$WORK/fast.out" || fail "stdout summary lacks the aliased count"
echo "PASS mrsim_rest_plug"
