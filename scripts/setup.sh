#!/usr/bin/env bash
# Installs every Debian package fluidbed-mr needs, then configures and builds it in Release.
# Usage: scripts/setup.sh            (idempotent; skips apt when everything is present)
#        BUILD_DIR=build-debug BUILD_TYPE=Debug scripts/setup.sh
#        WITH_SLURM=1 scripts/setup.sh   (also slurm-wlm and munge, for scripts/slurm-local.sh)
#        WITH_PARAVIEW=1 scripts/setup.sh   (also python3-paraview, for the long test python_paraview)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libzmq3-dev cppzmq-dev
  python3-zmq
  libfftw3-dev
  libhdf5-dev
  hdf5-tools  # h5diff: the resume tests compare outputs with it (tests/pipelines/resume_lib.sh)
  libeigen3-dev
  libcxxopts-dev
  libgtest-dev
  libtomlplusplus-dev
  libssl-dev
  python3 python3-matplotlib python3-h5py python3-numpy
  python3-xarray python3-h5netcdf  # the test that opens every output with xarray (tests/python/check_xarray.py)
  snakemake
  clang-format-14
)
# Optional: a one-node Slurm cluster (scripts/slurm-local.sh) for the `long` test of the study's
# --slurm mode; no default test needs it. WITH_SLURM=1 scripts/setup.sh installs it.
if [[ ${WITH_SLURM:-0} == 1 ]]; then packages+=(slurm-wlm munge); fi
# Optional: ParaView's Python module (about 110 packages), for the `long` test that opens the
# recordings' XDMF sidecars with ParaView's own reader.
if [[ ${WITH_PARAVIEW:-0} == 1 ]]; then packages+=(python3-paraview); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir=${BUILD_DIR:-build}
build_type=${BUILD_TYPE:-Release}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type"
cmake --build "$build_dir" -j "$(nproc)"
echo "setup: executables are in $build_dir/bin/" >&2
