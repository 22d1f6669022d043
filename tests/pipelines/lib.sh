# Shared helpers for pipeline tests (docs/style.md practice 8). Source after `set -euo pipefail`.
# Usage in a test: source "$(dirname "$0")/lib.sh" "$@"   (args: BUILD_DIR SOURCE_DIR)
BUILD=${1:?usage: test.sh BUILD_DIR SOURCE_DIR}
SRC=${2:?usage: test.sh BUILD_DIR SOURCE_DIR}
BIN="$BUILD/bin"
PY=/usr/bin/python3
CHECK="$PY $SRC/tests/pipelines/check_maps.py"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/fbmr-test.XXXXXX")
PIDS=()

cleanup() {
  local pid
  for pid in "${PIDS[@]:-}"; do
    [[ -n $pid ]] && kill -9 "$pid" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT

# A unique ipc endpoint / free tcp port per run, so tests can run in parallel.
ipc_endpoint() { echo "ipc://$WORK/${1:-stream}.ipc"; }
tcp_endpoint() {
  local port
  port=$($PY -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()')
  echo "tcp://127.0.0.1:$port"
}

fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_fail "what" CMD...: CMD must exit non-zero; its stderr is kept in $WORK/last.err
expect_fail() {
  local what=$1; shift
  if "$@" 2>"$WORK/last.err"; then fail "$what: expected a non-zero exit"; fi
  [[ $(wc -l <"$WORK/last.err") -ge 1 ]] || fail "$what: expected an error line on stderr"
}
expect_stderr() { grep -q -- "$1" "$WORK/last.err" || fail "stderr lacks '$1': $(cat "$WORK/last.err")"; }

# wait_for_line FILE REGEX [--pid PID] [--count N] [--timeout-s T]: waits for an event in a log
# file (never a fixed sleep: under load a process may take seconds to start); fails the test if
# PID exits first or T (60) seconds pass. count_lines FILE REGEX: how many lines match now.
wait_for_line() {
  $PY "$SRC/tests/pipelines/wait_for_line.py" "$@" || fail "waiting for '$2' in $1"
}
count_lines() {
  local n
  n=$(grep -c -- "$2" "$1" 2>/dev/null) || true
  echo "${n:-0}"
}

# wait_ok PID WHAT: waits for a background process and fails the test if it exited non-zero.
wait_ok() {
  local rc=0
  wait "$1" || rc=$?
  ((rc == 0)) || fail "$2 (exit $rc)"
}
