#!/usr/bin/env bash
# The command line every stage shares (common/stage.h): --version with the git commit, which the
# outputs' /provenance repeats together with the input files and their SHA-256; --help quotes each
# default once; an option of one value given twice is refused; --threads 0 means all cores.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_plug.toml"
SHORT=(--set particles.count=200 --set run.duration_s=0.05)

for stage in simulate mrsim average compare; do
  version=$("$BIN/$stage" --version)
  [[ $version =~ ^$stage\ [0-9]+\.[0-9]+\.[0-9]+\ \(git\ ([0-9a-f]{12}|unknown)\)$ ]] ||
    fail "$stage --version: '$version'"
  "$BIN/$stage" --help | tr -s ' \n' ' ' >"$WORK/$stage.help"  # one line: the help wraps descriptions
  if grep -E "\(default:[^)]*\) ?\(default:" "$WORK/$stage.help"; then fail "$stage --help quotes a default twice"; fi
done
commit=$("$BIN/simulate" --version | sed -E 's/.*\(git (.*)\)$/\1/')
grep -q -- "--timeout-s arg longest silence on a live stream before giving up, s (default: 600)" "$WORK/mrsim.help" ||
  fail "mrsim --help lacks the timeout default"
for stage in simulate mrsim average; do
  grep -q -- "--threads arg OpenMP threads; 0: all cores (or OMP_NUM_THREADS) (default: 0)" "$WORK/$stage.help" ||
    fail "$stage --help: --threads"
done

"$BIN/simulate" --scene "$SCENE" "${SHORT[@]}" --record "$WORK/rec.h5" --threads 0 >/dev/null 2>&1
expect_fail "repeated --from" "$BIN/average" --scene "$SCENE" --from "$WORK/rec.h5" --from "$WORK/other.h5" \
  --out "$WORK/a.h5"
expect_stderr "average: error: --from is given 2 times but takes one value"
[[ $(wc -l <"$WORK/last.err") -eq 1 ]] || fail "repeated --from: more than one line: $(cat "$WORK/last.err")"
expect_fail "negative threads" "$BIN/mrsim" --scene "$SCENE" --threads -1 --from "$WORK/rec.h5" --out "$WORK/m.h5"
expect_stderr "--threads -1: must be 0 (all cores) or more"

printf '[slice]\ngaussian_sigma_m = 1.2e-3\n' >"$WORK/preset.toml"
"$BIN/average" --scene "$SCENE" "${SHORT[@]}" --preset "$WORK/preset.toml" --from "$WORK/rec.h5" \
  --out "$WORK/maps.h5" --threads 0 >/dev/null 2>&1 || fail "average --threads 0 failed"
$PY - "$WORK/maps.h5" "$commit" "$SCENE" "$WORK/preset.toml" "$WORK/rec.h5" <<'PYEOF'
import hashlib, sys
import h5py
path, commit, *inputs = sys.argv[1:]
with h5py.File(path, "r") as f:
    p = f["provenance"].attrs
    assert p["git_commit"].decode() == commit, (p["git_commit"], commit)
    lines = [l.split("\t") for l in p["input_files"].decode().split("\n")]
roles = {"--scene": inputs[0], "--preset": inputs[1], "--from": inputs[2]}
assert sorted(r for r, _, _ in lines) == sorted(roles), lines
for role, name, digest in lines:
    assert name == roles[role], (role, name)
    want = hashlib.sha256(open(name, "rb").read()).hexdigest()
    assert digest == want, (name, digest, want)
print("provenance:", len(lines), "input files with matching SHA-256")
PYEOF
MR=(--scene "$SRC/scenes/quick_mr.toml" --set particles.count=50 --set run.duration_s=0.05 --set mr.averages=1
    --set map.nz=4)
"$BIN/simulate" "${MR[@]}" --record "$WORK/mr_rec.h5" --record-mr >/dev/null 2>&1
"$BIN/mrsim" "${MR[@]}" --from "$WORK/mr_rec.h5" --out "$WORK/mr.h5" --threads 0 >/dev/null 2>"$WORK/mr.err" ||
  fail "mrsim --threads 0 failed: $(cat "$WORK/mr.err")"
echo "PASS stage_cli"
