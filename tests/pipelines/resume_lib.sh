# Shared steps of the resume tests (source after lib.sh): a member is simulate -> mrsim + average
# over one ipc stream, every stage checkpointing at the stream's checkpoint messages
# (docs/stream.md, "Checkpoints"). The caller sets SCENE_ARGS (scene and --set) and EVERY_S.

# start_member DIR TAG [N]: starts the three stages in the background, logging to DIR/*.log;
# with N, each restarts from checkpoint N of its own files. Sets MR_PID, AV_PID, SIM_PID.
start_member() {
  local dir=$1 tag=$2 n=${3:-} ep
  ep=$(ipc_endpoint "$tag")
  local rm=() ra=() rs=()
  if [[ -n $n ]]; then
    rm=(--restart "$dir/mrsim_state.h5" --restart-checkpoint "$n")
    ra=(--restart "$dir/average_state.h5" --restart-checkpoint "$n")
    rs=(--restart "$dir/simulate_checkpoint.h5" --restart-checkpoint "$n")
  fi
  mkdir -p "$dir"
  "$BIN/mrsim" "${SCENE_ARGS[@]}" --from "$ep" --out "$dir/mr.h5" --timeout-s 60 \
    --checkpoint "$dir/mrsim_state.h5" "${rm[@]}" >>"$dir/mrsim.out" 2>>"$dir/mrsim.log" &
  MR_PID=$!
  "$BIN/average" "${SCENE_ARGS[@]}" --from "$ep" --out "$dir/average.h5" --timeout-s 60 \
    --checkpoint "$dir/average_state.h5" "${ra[@]}" >>"$dir/average.out" 2>>"$dir/average.log" &
  AV_PID=$!
  "$BIN/simulate" "${SCENE_ARGS[@]}" --publish "$ep" --wait 2 --checkpoint "$dir/simulate_checkpoint.h5" \
    --checkpoint-interval-s "$EVERY_S" "${rs[@]}" >>"$dir/simulate.out" 2>>"$dir/simulate.log" &
  SIM_PID=$!
  PIDS+=("$MR_PID" "$AV_PID" "$SIM_PID")
}

finish_member() {
  wait_ok "$SIM_PID" "simulate"
  wait_ok "$MR_PID" "mrsim"
  wait_ok "$AV_PID" "average"
}

# interrupt_member DIR SIGNAL: once every stage has logged its 2nd checkpoint, signals all three;
# nothing may have been committed.
interrupt_member() {
  local dir=$1 sig=$2 p
  wait_for_line "$dir/simulate.log" "checkpoint 2 at t = " --pid "$SIM_PID"
  wait_for_line "$dir/mrsim.log" "checkpoint 2 at t = " --pid "$MR_PID"
  wait_for_line "$dir/average.log" "checkpoint 2 at t = " --pid "$AV_PID"
  kill -"$sig" "$SIM_PID" "$MR_PID" "$AV_PID" || fail "$sig: a stage finished before it was stopped (make the run longer)"
  for p in "$SIM_PID" "$MR_PID" "$AV_PID"; do
    if wait "$p"; then fail "$sig: a stage finished before it was stopped (make the run longer)"; fi
  done
  [[ ! -e $dir/mr.h5 && ! -e $dir/average.h5 ]] || fail "$sig: an interrupted stage committed its output"
}

# newest_common_checkpoint DIR: the newest checkpoint all three stages hold (a publisher writes
# its checkpoint before it sends the message, so a subscriber may be one behind).
newest_common_checkpoint() {
  $PY - "$1" <<'PYEOF'
import sys, h5py
d = sys.argv[1]
print(min(int(h5py.File(f"{d}/{n}.h5", "r")["stream"].attrs["checkpoints"])
          for n in ("simulate_checkpoint", "mrsim_state", "average_state")))
PYEOF
}

# same_results REF DIR: mrsim's k-space, visits and map and average's maps, bit for bit.
same_results() {
  $PY - "$1" "$2" <<'PYEOF'
import sys, h5py, numpy as np
ref, got = sys.argv[1], sys.argv[2]
def arrays(path, names):
    f = h5py.File(path, "r")
    out = {}
    f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) and
                 any(n.startswith(p) for p in names) else None)
    return out
for name, prefixes in (("mr.h5", ("mr/kspace", "mr/line_visits", "mr/signal_weight", "maps/")),
                       ("average.h5", ("maps/",))):
    a, b = arrays(f"{ref}/{name}", prefixes), arrays(f"{got}/{name}", prefixes)
    assert a and sorted(a) == sorted(b), (name, sorted(a), sorted(b))
    for k in a:
        assert a[k].shape == b[k].shape and np.array_equal(a[k], b[k], equal_nan=True), \
            f"{name}:{k} differs after the restart"
    print(f"ok: {got.rsplit('/', 1)[1]}/{name}: {len(a)} datasets bit-identical")
vis = h5py.File(f"{got}/mr.h5", "r")["mr/line_visits"][()]
assert vis.sum() > 0, "no k-space line was acquired"
PYEOF
}

# resume_case REF TAG SIGNAL: interrupt a member with SIGNAL, restart all three, compare to REF.
resume_case() {
  local ref=$1 dir=$WORK/$2 sig=$3 n
  start_member "$dir" "$2"
  interrupt_member "$dir" "$sig"
  n=$(newest_common_checkpoint "$dir")
  ((n >= 2)) || fail "$sig: the stages hold checkpoint $n, expected at least 2"
  start_member "$dir" "$2-resumed" "$n"
  finish_member
  grep -q "restarted from .*checkpoint $n" "$dir/mrsim.log" || fail "mrsim did not restart from checkpoint $n"
  grep -q "restarted from .*checkpoint $n" "$dir/average.log" || fail "average did not restart from checkpoint $n"
  same_results "$ref" "$dir"
}

# same_files REF DIR: DIR's mr.h5 and average.h5 equal REF's in every dataset and attribute
# (h5diff), /provenance aside (the command line, the start time and the input files' checksums).
same_files() {
  local name
  for name in mr.h5 average.h5; do
    h5diff --exclude-path /provenance "$1/$name" "$2/$name" >"$WORK/h5diff.out" 2>&1 \
      || fail "$2/$name differs from $1/$name: $(head -20 "$WORK/h5diff.out")"
  done
  echo "ok: $2: mr.h5 and average.h5 equal $1's (h5diff, /provenance aside)"
}
