#!/usr/bin/env bash
# Analyses that share a stream (docs/stream.md, "Analyses that share a stream"): pipelines/member.sh
# with VARIANTS runs extra mrsim + average pairs, each with its own overrides, on the one stream
# of the member's simulate. On the kinematic pulsed member (2000 particles, 32 lines):
# (a) each variant's k-space, maps and averages equal, bit for bit, those of a separate member run
#     with that variant's overrides: sharing the stream is exact;
# (b) the member with variants stopped (SIGTERM) once every stage has logged its 2nd checkpoint and
#     run again resumes all seven stages from the newest checkpoint they all hold, to the same bits;
# (c) a variant that sets a key simulate reads (mr.averages) is refused before anything runs, exit
#     2, naming the key; so is one that adds a table whose absence simulate reads;
# (d) a variant stage that fails ends the member with no result that looks complete.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
source "$(dirname "$0")/resume_lib.sh"
SCENE="$SRC/tests/mrsim/scenes/kinematic_pulsed.toml"
SETS=(--set particles.count=2000 --set map.nz=32 --set run.duration_s=0.4)  # 32 windows, 41 frames
EVERY_S=0.022
# Both variants change what mrsim and average make of the stream, never the stream.
T2=(mr.t2star=false)
SLAB=(mr.slice=tophat slice.tophat_halfwidth_m=1e-3 slice.gaussian_sigma_m=4.66e-4)
printf 'no_t2star %s\nslab_2mm %s\n' "${T2[*]}" "${SLAB[*]}" >"$WORK/variants.txt"
sets_of() { local a; for a in "$@"; do printf -- '--set\n%s\n' "$a"; done; }
member() {  # member.sh DIR [--set ...] with the test's scene, log in DIR.log
  local dir=$1
  shift
  BUILD_DIR="$BUILD" PYTHON="$PY" CHECKPOINT_S=$EVERY_S "$SRC/pipelines/member.sh" "$SCENE" "$dir" "${SETS[@]}" "$@" \
    2>>"$dir.log"
}

# (a) The shared run, and each variant as a member of its own.
VARIANTS="$WORK/variants.txt" member "$WORK/shared" || { tail -5 "$WORK/shared.log" >&2; fail "member with variants failed"; }
grep -q "subscriber 6/6 connected" "$WORK/shared.log" || fail "simulate did not wait for all six subscribers"
[[ $(grep -c "^simulate: waiting for" "$WORK/shared.log") == 1 ]] || fail "more than one simulate ran"
mapfile -t t2_sets < <(sets_of "${T2[@]}")
mapfile -t slab_sets < <(sets_of "${SLAB[@]}")
member "$WORK/own_no_t2star" "${t2_sets[@]}" || fail "member no_t2star failed"
member "$WORK/own_slab_2mm" "${slab_sets[@]}" || fail "member slab_2mm failed"
member "$WORK/own_reference" || fail "member reference failed"
same_files "$WORK/own_reference" "$WORK/shared"
same_files "$WORK/own_no_t2star" "$WORK/shared/variants/no_t2star"
same_files "$WORK/own_slab_2mm" "$WORK/shared/variants/slab_2mm"
# The variants really differ from the reference: otherwise (a) would prove nothing.
if same_results "$WORK/own_reference" "$WORK/shared/variants/slab_2mm" >/dev/null 2>&1; then
  fail "the 2 mm top-hat slab gave the reference's results"
fi
if same_results "$WORK/own_reference" "$WORK/shared/variants/no_t2star" >/dev/null 2>&1; then
  fail "T2* off gave the reference's results"
fi
grep -qx "key mr.averages" "$WORK/shared/simulate_reads.txt" || fail "simulate_reads.txt lacks mr.averages"
grep -qx "table mr present" "$WORK/shared/simulate_reads.txt" || fail "simulate_reads.txt lacks the [mr] question"
! grep -q "mr.t2star\|slice\." "$WORK/shared/simulate_reads.txt" || fail "simulate reads a variant's key"

# (b) Stopped after every one of the seven stages logged checkpoint 2, then the same command again.
(VARIANTS="$WORK/variants.txt" BUILD_DIR="$BUILD" PYTHON="$PY" CHECKPOINT_S=$EVERY_S exec "$SRC/pipelines/member.sh" \
  "$SCENE" "$WORK/stopped" "${SETS[@]}" 2>>"$WORK/stopped.log") &
M=$!
PIDS+=("$M")
wait_for_line "$WORK/stopped.log" "^(simulate|mrsim|average): checkpoint 2 at t = " --pid "$M" --count 7
kill -TERM "$M" || fail "member.sh finished before it was stopped"
if wait "$M"; then fail "member.sh finished before it was stopped"; fi
for f in mr.h5 average.h5 variants/no_t2star/mr.h5 variants/slab_2mm/average.h5; do
  [[ ! -e $WORK/stopped/$f ]] || fail "the stopped member committed $f"
done
VARIANTS="$WORK/variants.txt" member "$WORK/stopped" || { tail -5 "$WORK/stopped.log" >&2; fail "member.sh did not resume"; }
grep -q "member.sh: resuming .*/stopped from checkpoint [2-9]" "$WORK/stopped.log" || fail "member.sh did not resume"
[[ $(grep -c "restarted from .*checkpoint" "$WORK/stopped.log") -ge 6 ]] || fail "not every subscriber restarted"
for v in "" /variants/no_t2star /variants/slab_2mm; do
  same_results "$WORK/shared$v" "$WORK/stopped$v"
  same_files "$WORK/shared$v" "$WORK/stopped$v"
done

# (c) A key simulate reads never shares the stream: refused before any stage starts.
printf 'no_t2star mr.t2star=false\nhalf mr.averages=2\n' >"$WORK/bad_variants.txt"
rc=0
VARIANTS="$WORK/bad_variants.txt" member "$WORK/refused" || rc=$?
((rc == 2)) || fail "a variant setting mr.averages: expected exit 2, got $rc"
grep -q "variant 'half' cannot share the stream: mr.averages: simulate reads it" "$WORK/refused.log" \
  || fail "the refusal does not name the key: $(cat "$WORK/refused.log")"
! grep -q "waiting for" "$WORK/refused.log" || fail "simulate started for a refused variant"

printf 'key gravity.acceleration_m_s2\ntable gravity absent\ntable mr present\n' >"$WORK/listing.txt"
rc=0
$PY "$SRC/pipelines/shares_stream.py" "$WORK/listing.txt" gravity.acceleration_m_s2=9.8 >"$WORK/why.txt" || rc=$?
((rc == 1)) && grep -q "simulate reads it" "$WORK/why.txt" || fail "a read key was let share: $(cat "$WORK/why.txt")"
rc=0
$PY "$SRC/pipelines/shares_stream.py" "$WORK/listing.txt" gravity.x=1 mr.t2star=false >"$WORK/why.txt" || rc=$?
((rc == 1)) && grep -q "^gravity.x: it adds the table \[gravity\]" "$WORK/why.txt" && ! grep -q mr.t2star "$WORK/why.txt" \
  || fail "an added table was let share, or mr.t2star refused: $(cat "$WORK/why.txt")"

# The listing runs nothing and writes nothing.
expect_fail "--list-read-keys with --publish" "$BIN/simulate" --scene "$SCENE" "${SETS[@]}" --list-read-keys \
  --publish "$(ipc_endpoint listing)"
expect_stderr "--list-read-keys runs nothing and writes nothing: drop --publish"

# (d) A variant whose mrsim fails at its start (a slice profile it does not know) ends the member.
printf 'broken mr.slice=nonsense\n' >"$WORK/broken.txt"
rc=0
VARIANTS="$WORK/broken.txt" member "$WORK/broken" || rc=$?
((rc == 2)) || fail "a member whose variant failed: expected exit 2, got $rc"
# Both of the variant's stages refuse the profile; the first to exit ends the member.
grep -Eq "^(mrsim|average): error: .*mr.slice" "$WORK/broken.log" || fail "the variant's error is not shown: $(cat "$WORK/broken.log")"
for f in mr.h5 average.h5 variants/broken/mr.h5 variants/broken/average.h5; do
  [[ ! -e $WORK/broken/$f ]] || fail "the member whose variant failed left $f"
done
echo "PASS member_variants"
