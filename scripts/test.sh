#!/usr/bin/env bash
# Installs what is missing and builds (scripts/setup.sh), then runs the default test suite:
# everything except the `long` label. Extra arguments go to ctest: `scripts/test.sh -L long`
# runs the long validation cases instead, `scripts/test.sh -R scene` a subset.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir=${BUILD_DIR:-build}
labels=(-LE long)
for arg in "$@"; do [[ $arg == -L || $arg == -L* ]] && labels=(); done
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "${labels[@]}" "$@"
