#!/usr/bin/env bash
# Bad input gets one clear error line naming the file, key or message, and a non-zero exit.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"

# Scene errors.
printf '[particles]\ncount = 10\ncolour = "red"\n' >"$WORK/bad.toml"
expect_fail "unknown key" "$BIN/simulate" --scene "$WORK/bad.toml"
expect_stderr "bad.toml: unknown key 'particles.colour'"
expect_fail "out of range" "$BIN/simulate" --scene "$SCENE" --set particles.diameter_spread=0.5
expect_stderr "particles.diameter_spread = 0.5"
expect_fail "bad --set" "$BIN/simulate" --scene "$SCENE" --set particles.count=many
expect_stderr "particles.count = 'many'"
expect_fail "missing scene" "$BIN/simulate" --scene "$WORK/nope.toml"
expect_stderr "nope.toml: cannot open"
expect_fail "run too short for mr" "$BIN/simulate" --scene "$SCENE" --set mr.averages=200
expect_stderr "run.duration_s"
printf '[particles]\ncount = 10\ndiameter_mm = 1e-3\n' >"$WORK/typo.toml"
expect_fail "misspelt key" "$BIN/simulate" --scene "$WORK/typo.toml"
expect_stderr "unknown key 'particles.diameter_mm' (did you mean 'particles.diameter_m'?)"
expect_fail "missing bed file" "$BIN/simulate" --scene "$SRC/scenes/dem_small.toml" --set particles.from_file="$WORK/nobed.h5"
expect_stderr "dem_small.toml: particles.from_file: $WORK/nobed.h5: no such file"

# A key that the scene sets and the run never reads is named on stderr; the run still succeeds.
"$BIN/simulate" --scene "$SCENE" --set run.duration_s=0.05 --set contact.friction=0.3 --record "$WORK/unread.h5" \
  >/dev/null 2>"$WORK/unread.err" || fail "a kinematic run with an unread key failed: $(cat "$WORK/unread.err")"
grep -q "simulate: warning: --set: contact.friction is set but not used by this run" "$WORK/unread.err" ||
  fail "no warning for the unread contact.friction: $(cat "$WORK/unread.err")"
[[ $(grep -c "is set but not used" "$WORK/unread.err") -eq 1 ]] || fail "expected one unread key: $(cat "$WORK/unread.err")"

# A truncated recording is rejected by name; so is a file that is not HDF5.
"$BIN/simulate" --scene "$SCENE" --set run.duration_s=0.5 --record "$WORK/rec.h5" >/dev/null
size=$(stat -c %s "$WORK/rec.h5")
head -c $((size / 2)) "$WORK/rec.h5" >"$WORK/truncated.h5"
expect_fail "truncated" "$BIN/average" --scene "$SCENE" --from "$WORK/truncated.h5" --out "$WORK/a.h5"
expect_stderr "truncated.h5"
$CHECK absent "$WORK/a.h5"
echo "not hdf5" >"$WORK/text.h5"
expect_fail "not hdf5" "$BIN/average" --scene "$SCENE" --from "$WORK/text.h5" --out "$WORK/a.h5"
expect_stderr "text.h5: not an HDF5 file"
expect_fail "unknown method" "$BIN/average" --scene "$SCENE" --from "$WORK/rec.h5" --out "$WORK/a.h5" --methods frame9
expect_stderr "unknown method 'frame9'"

# A subscriber that joins a stream late sees a gap and says so. The stream starts once a first
# subscriber has joined; the late one starts only after that.
EP=$(ipc_endpoint late)
"$BIN/average" --scene "$SCENE" --from "$EP" --out "$WORK/early.h5" --timeout-s 100 2>/dev/null &
PIDS+=($!)
"$BIN/simulate" --scene "$SCENE" --set run.duration_s=100 --publish "$EP" --wait 1 --hwm 4 >/dev/null \
  2>"$WORK/late_sim.err" &
PIDS+=($!); LATE_SIM=$!
wait_for_line "$WORK/late_sim.err" "subscriber 1/1 connected" --pid $LATE_SIM
expect_fail "late joiner" "$BIN/average" --scene "$SCENE" --from "$EP" --out "$WORK/late.h5" --timeout-s 10
expect_stderr "gap"
$CHECK absent "$WORK/late.h5"

# compare: a reference with several maps must name one; unknown map is named.
"$BIN/average" --scene "$SCENE" --from "$WORK/rec.h5" --out "$WORK/maps.h5" >/dev/null
expect_fail "ambiguous reference" "$BIN/compare" --reference "$WORK/maps.h5" "$WORK/maps.h5"
expect_stderr "name one as FILE.h5:METHOD"
expect_fail "unknown map" "$BIN/compare" --reference "$WORK/maps.h5:mr_type" "$WORK/maps.h5"
expect_stderr "no map 'mr_type'"
# SIGTERM stops a waiting subscriber at once with exit 130, one line, and no output.
"$BIN/average" --scene "$SCENE" --from "$(ipc_endpoint silent)" --out "$WORK/term.h5" 2>"$WORK/last.err" &
TERM_PID=$!
wait_for_line "$WORK/last.err" "subscribed to" --pid $TERM_PID
kill -TERM $TERM_PID
rc=0
wait $TERM_PID || rc=$?
[[ $rc == 130 ]] || fail "SIGTERM: expected exit 130, got $rc"
expect_stderr "stopped by signal"
$CHECK absent "$WORK/term.h5"
echo "PASS bad_input"
