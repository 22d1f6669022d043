#!/usr/bin/env bash
# docs/formats.md names everything the stages write: every group, dataset and attribute of a
# recording (frames, mr windows, diagnostics, every output.frames.* field and the gas grid of a
# coupled run), a state file, a checkpoint of a
# coupled run, an average map file and an mrsim output, each file written here by the built stages.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
MR=("$SRC/scenes/quick_mr.toml" --set particles.count=50 --set run.duration_s=0.05 --set mr.averages=1 --set map.nz=4)
COUPLED=("$SRC/tests/pipelines/scenes/coupled_tiny.toml")

"$BIN/simulate" --scene "${MR[@]}" --record "$WORK/recording.h5" --record-mr 2>/dev/null >/dev/null
"$BIN/mrsim" --scene "${MR[@]}" --from "$WORK/recording.h5" --out "$WORK/mrsim.h5" 2>/dev/null >/dev/null
"$BIN/average" --scene "${MR[@]}" --from "$WORK/recording.h5" --out "$WORK/maps.h5" 2>/dev/null >/dev/null
"$BIN/simulate" --scene "${COUPLED[@]}" --pack "$WORK/state.h5" 2>/dev/null >/dev/null
"$BIN/simulate" --scene "${COUPLED[@]}" --set particles.from_file="$WORK/state.h5" --set run.duration_s=0.0005 \
  --set output.frames.angular_velocity=true --set output.frames.contact_force=true --set output.frames.gas_force=true \
  --set output.frames.gas=true --record "$WORK/coupled.h5" --checkpoint "$WORK/checkpoint.h5" 2>/dev/null >/dev/null

$PY - "$SRC/docs/formats.md" "$WORK"/{recording,mrsim,maps,state,coupled,checkpoint}.h5 <<'PYEOF'
import re, sys
import h5py

doc = open(sys.argv[1]).read()
# Every name the document writes in backticks: `/frames/position`, `accel1`, `units`, ...
named = set()
for span in re.findall(r"`([^`\n]+)`", doc):
    named.update(t for t in re.split(r"[/,\s()=<>]+", span) if t)
missing = {}
for path in sys.argv[2:]:
    with h5py.File(path, "r") as f:
        objects = [("/", f)]
        f.visititems(lambda name, obj: objects.append((name, obj)))
        for name, obj in objects:
            leaves = [] if name == "/" else [name.rsplit("/", 1)[-1]]
            leaves += list(obj.attrs)
            for leaf in leaves:
                if leaf not in named:
                    missing.setdefault(leaf, f"{path.rsplit('/', 1)[-1]}: /{name.lstrip('/')}")
    print(f"{path.rsplit('/', 1)[-1]}: {len(objects)} groups and datasets")
if missing:
    sys.exit("FAIL: docs/formats.md does not name:\n  " + "\n  ".join(f"{k} (in {v})" for k, v in sorted(missing.items())))
PYEOF
echo "PASS docs_formats"
