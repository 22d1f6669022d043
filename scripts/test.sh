#!/usr/bin/env bash
# Installs what is missing and builds (scripts/setup.sh), then runs the default test suite:
# everything except the `long` label. Extra arguments go to ctest (e.g. -L long, -R scene).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir=${BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE long "$@"
