#!/usr/bin/env bash
# What accuracy costs in time (docs/accuracy-cost.md): the reference (scene + preset) on two
# packings and one run per fidelity knob (pipelines/accuracy/knobs.toml) on the first, all with
# the same phase-encode schedule, as a Snakemake workflow (pipelines/accuracy/Snakefile); writes
# OUT/accuracy.csv and OUT/accuracy.png. Rerunning after an interruption redoes what is missing.
#
#   pipelines/accuracy-cost.sh --preset paper --out DIR [--scene S] [--knobs FILE]
#                              [--only "NAME ..."] [--cores N] [--seed K] [--members M] [--slurm]
#                              [-- SNAKEMAKE-ARGS]
# --members M: every run acquires member 0 of M of the study's phase-encode schedule (1/M of its
# excitations; default 1, the whole schedule), so that a run on the paper bed fits.
# --slurm: every pack and every run with a simulation of its own is a Slurm job (profile
# pipelines/study/slurm, as paper-study.sh --slurm), so that the runs go at once; the rest runs
# where Snakemake runs. Stopping the command cancels the jobs it submitted (scancel).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
source "$here/pipelines/study/run-snakemake.sh"
die() { echo "accuracy-cost.sh: $*" >&2; exit 2; }

preset="" out="" cores=$(nproc) scene="$here/scenes/paper.toml" seed=1 knobs="$here/pipelines/accuracy/knobs.toml"
only="" extra=() members=1 slurm=0
while (($#)); do
  case $1 in
    --preset) preset=${2:?--preset needs a name or file}; shift 2 ;;
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --scene) scene=${2:?--scene needs a file}; shift 2 ;;
    --knobs) knobs=${2:?--knobs needs a file}; shift 2 ;;
    --only) only=${2:?--only needs knob names}; shift 2 ;;
    --cores) cores=${2:?--cores needs a number}; shift 2 ;;
    --seed) seed=${2:?--seed needs a number}; shift 2 ;;
    --members) members=${2:?--members needs a number}; shift 2 ;;
    --slurm) slurm=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) die "unknown option '$1' (see the comment at the top of $0)" ;;
  esac
done
[[ -n $out ]] || die "--out DIR is required"
[[ $cores =~ ^[1-9][0-9]*$ ]] || die "--cores $cores: must be a whole number >= 1"
[[ $seed =~ ^[0-9]+$ ]] || die "--seed $seed: must be a whole number"
[[ $members =~ ^[1-9][0-9]*$ ]] || die "--members $members: must be a whole number >= 1"
[[ -f $scene ]] || die "--scene $scene: no such file"
[[ -f $knobs ]] || die "--knobs $knobs: no such file"
[[ -n $preset ]] && preset=$(resolve_preset "$preset")
bin=$(stage_bin)
mkdir -p "$out"
threads=$(( cores < 2 ? 1 : 2 ))
profile=()
if ((slurm)); then
  profile=(--profile "$here/pipelines/study/slurm")
  export USER=${USER:-$(id -un)}  # Snakemake's Slurm executor needs it (see paper-study.sh)
  export FBMR_SLURM_WORKDIR=$(realpath "$out")  # stopped, the jobs working there are cancelled
fi
config=(scene="$(realpath "$scene")" seed="$seed" threads="$threads" bin="$bin" knobs="$(realpath "$knobs")"
        members="$members")
[[ -n $preset ]] && config+=(preset="$preset")
[[ -n $only ]] && config+=(only="$only")
run_snakemake -s "$here/pipelines/accuracy/Snakefile" --directory "$out" --cores "$cores" \
  --rerun-incomplete "${profile[@]}" "${extra[@]}" --config "${config[@]}"
