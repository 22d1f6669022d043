#!/usr/bin/env bash
# Two subscribers over tcp (as on separate hosts, with the study's CURVE keys) get the same
# stream: identical maps.
set -euo pipefail
source "$(dirname "$0")/lib.sh" "$@"
SCENE="$SRC/scenes/kinematic_gulf_stream.toml"
EP=$(tcp_endpoint)
"$BIN/simulate" --make-keys "$WORK/keys" >/dev/null

for s in a b; do
  "$BIN/average" --scene "$SCENE" --from "$EP" --keys "$WORK/keys" --out "$WORK/$s.h5" --timeout-s 60 &
  PIDS+=($!)
done
"$BIN/simulate" --scene "$SCENE" --publish "$EP" --keys "$WORK/keys" --wait 2
for p in "${PIDS[@]}"; do wait_ok "$p" "a subscriber failed"; done
$CHECK equal "$WORK/a.h5" "$WORK/b.h5"
echo "PASS stream_tcp_two_subscribers"
