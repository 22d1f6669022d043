# Helpers for the merge tests (tests/mrsim/merge_test.sh, tests/average/merge_test.sh).
# Source after tests/pipelines/lib.sh.
MERGE="$PY $SRC/tests/pipelines/check_merge.py"

# refuse_merge STAGE WHAT TEXT FILE...: `STAGE --merge FILE... --out bad.h5` must fail with exit 2
# (an input error), exactly one stderr line containing TEXT, and no output file.
refuse_merge() {
  local stage=$1 what=$2 text=$3 rc=0
  shift 3
  "$BIN/$stage" --merge "$@" --out "$WORK/bad.h5" 2>"$WORK/last.err" >/dev/null || rc=$?
  ((rc == 2)) || fail "$stage --merge, $what: expected exit 2 (input error), got $rc: $(cat "$WORK/last.err")"
  [[ $(wc -l <"$WORK/last.err") -eq 1 ]] || fail "$stage --merge, $what: expected one error line: $(cat "$WORK/last.err")"
  expect_stderr "$text"
  [[ ! -e $WORK/bad.h5 && ! -e $WORK/bad.h5.partial ]] || fail "$stage --merge, $what: left an output file"
  echo "refused ($what): $(cat "$WORK/last.err")"
}
