#!/usr/bin/env bash
# The paper's study in one command (docs/study.md): M members, each its own packed bed acquiring
# its block of one phase-encode schedule, merged, compared (Table 5), with a noise floor and a
# report, as a Snakemake workflow (pipelines/study/Snakefile). Rerunning the same command after
# an interruption redoes only what is missing.
#
#   pipelines/paper-study.sh --preset fast --members 4 --out DIR [--cores N] [--scene S]
#                            [--member-threads T] [--set table.key=value ...] [--seed K] [--slurm]
#                            [-- SNAKEMAKE-ARGS]
#   --preset NAME|FILE   scenes/presets/NAME.toml (paper, fast, preview) or a preset file
#   --member-threads T   threads of each pack and member (default 2, or 1 with --cores 1); with
#                        --cores N, N / T of them run at once
#   --slurm              run each pack and member as a Slurm job (profile pipelines/study/slurm);
#                        stopping the command cancels the jobs it submitted (scancel)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
source "$here/pipelines/study/run-snakemake.sh"
die() { echo "paper-study.sh: $*" >&2; exit 2; }

preset="" members=1 out="" cores=$(nproc) member_threads="" scene="$here/scenes/paper.toml" seed=1 slurm=0 sets=() extra=()
while (($#)); do
  case $1 in
    --preset) preset=${2:?--preset needs a name or file}; shift 2 ;;
    --members) members=${2:?--members needs a number}; shift 2 ;;
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --cores) cores=${2:?--cores needs a number}; shift 2 ;;
    --member-threads) member_threads=${2:?--member-threads needs a number}; shift 2 ;;
    --scene) scene=${2:?--scene needs a file}; shift 2 ;;
    --seed) seed=${2:?--seed needs a number}; shift 2 ;;
    --set) sets+=("${2:?--set needs table.key=value}"); shift 2 ;;
    --slurm) slurm=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) die "unknown option '$1' (see the comment at the top of $0)" ;;
  esac
done
[[ -n $out ]] || die "--out DIR is required"
[[ $members =~ ^[1-9][0-9]*$ ]] || die "--members $members: must be a whole number >= 1"
[[ $cores =~ ^[1-9][0-9]*$ ]] || die "--cores $cores: must be a whole number >= 1"
[[ $seed =~ ^[0-9]+$ ]] || die "--seed $seed: must be a whole number"
[[ -f $scene ]] || die "--scene $scene: no such file"
[[ -n $preset ]] && preset=$(resolve_preset "$preset")
for s in "${sets[@]:-}"; do [[ -z $s || $s == *=* ]] || die "--set $s: expected table.key=value"; done
bin=$(stage_bin)
mkdir -p "$out"
threads=${member_threads:-$(( cores < 2 ? 1 : 2 ))}
[[ $threads =~ ^[1-9][0-9]*$ ]] || die "--member-threads $threads: must be a whole number >= 1"
profile=()
if ((slurm)); then
  profile=(--profile "$here/pipelines/study/slurm")
  # Snakemake 7.21's Slurm executor reads $USER to find the Slurm account (sacct, sacctmgr) and
  # fails with a KeyError where it is unset (cron, CI, ctest under some shells).
  export USER=${USER:-$(id -un)}
  # Stopped, the study cancels the Slurm jobs working in its folder (run-snakemake.sh).
  export FBMR_SLURM_WORKDIR=$(realpath "$out")
fi
# Config values go to Snakemake as one argv word each (never through a shell or program text).
config=(scene="$(realpath "$scene")" members="$members" seed="$seed" threads="$threads" bin="$bin")
[[ -n $preset ]] && config+=(preset="$preset")
((${#sets[@]})) && config+=(set="${sets[*]}")
run_snakemake -s "$here/pipelines/study/Snakefile" --directory "$out" --cores "$cores" \
  --rerun-incomplete "${profile[@]}" "${extra[@]}" --config "${config[@]}"
