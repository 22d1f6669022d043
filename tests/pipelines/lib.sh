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
  local pid mnt
  for pid in "${PIDS[@]:-}"; do
    [[ -n $pid ]] && kill -9 "$pid" 2>/dev/null || true
  done
  wait 2>/dev/null || true
  for mnt in "${MOUNTS[@]:-}"; do
    [[ -n $mnt ]] && umount "$mnt" 2>/dev/null || true
  done
  chmod -R u+w "$WORK" 2>/dev/null || true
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

# refuse CODE TEXT OUTPUT CMD...: CMD exits CODE (not a signal), its stderr has one error line
# containing TEXT, and neither OUTPUT nor OUTPUT.partial exists afterwards.
refuse() {
  local code=$1 text=$2 output=$3 rc=0
  shift 3
  "$@" >"$WORK/last.out" 2>"$WORK/last.err" || rc=$?
  ((rc == code)) || fail "$*: expected exit $code, got $rc: $(cat "$WORK/last.err")"
  [[ $(grep -c ": error: " "$WORK/last.err") -eq 1 ]] || fail "$*: expected one error line: $(cat "$WORK/last.err")"
  grep -q -F -- "$text" "$WORK/last.err" || fail "$*: error line lacks '$text': $(cat "$WORK/last.err")"
  [[ ! -e $output && ! -e $output.partial ]] || fail "$*: left $output or its .partial"
  echo "refused (exit $rc): $(grep ": error: " "$WORK/last.err")"
}

# readonly_dir DIR: makes DIR a directory no write can reach, a read-only tmpfs where this user
# may mount one (root), else mode 555, and sets RO_DIR to it; RO_DIR is empty (and the reason
# printed) where neither holds (root without mount). Call it directly, not in $(...), so that
# cleanup unmounts the tmpfs.
MOUNTS=()
RO_DIR=
readonly_dir() {
  RO_DIR=$1
  mkdir -p "$RO_DIR"
  if mount -t tmpfs -o ro,size=64k tmpfs "$RO_DIR" 2>/dev/null; then
    MOUNTS+=("$RO_DIR")
    return 0
  fi
  chmod 555 "$RO_DIR"
  if touch "$RO_DIR/.probe" 2>/dev/null; then
    rm -f "$RO_DIR/.probe"
    echo "read-only directory: cannot mount a tmpfs, and mode 555 does not stop this user; skipped"
    RO_DIR=
  fi
}

# full_dir DIR: mounts a 64 kB tmpfs on DIR (cleanup unmounts it); false where mounting is
# impossible (the caller then falls back to the file size limit, ulimit -f).
full_dir() {
  mkdir -p "$1"
  mount -t tmpfs -o size=64k tmpfs "$1" 2>/dev/null || return 1
  MOUNTS+=("$1")
}
