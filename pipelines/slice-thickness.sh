#!/usr/bin/env bash
# The slice-thickness study of the paper's section 5.2 (docs/results/slice-thickness.md): the
# particle-based maps (top-hat eq 3, Gaussian eq 5) of recorded frames for slices of several
# thicknesses, one `average` per member and thickness, the members merged per thickness
# (`average --merge`), then the profiles of the paper's Figure 6 for each thickness and the largest
# profile difference from the reference thickness against the member-to-member noise floor
# (pipelines/slice_thickness.py report): OUT/slice_thickness.png and OUT/slice_thickness.csv.
#
#   pipelines/slice-thickness.sh --out DIR [--thicknesses-mm "2 3 5 7.5 10"] [--reference-mm 5]
#       MEMBER [MEMBER ...]
#
# MEMBER is one member's recording (simulate --record; one scene's study members 0, 1, ... in
# order), or CONTINUATION=EARLIER: a run restarted from a checkpoint, whose continuation
# (recording.from-checkpoint-n.h5) must hold every frame of the stopped run's recording EARLIER
# (it continues from frame 0 and the frames both hold are bit-identical; checked), so the
# continuation alone is averaged. Partial recordings are accepted (average --accept-partial).
# A thickness T is the full top-hat width (halfwidth T/2) and the Gaussian's full width at one
# tenth of its peak (sigma = T / (2 sqrt(2 ln 10)); 5 mm is the paper's 1.165 mm).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${BUILD_DIR:-$here/build}/bin
py=${PY:-/usr/bin/python3}
helper=$here/pipelines/slice_thickness.py
die() { echo "slice-thickness.sh: error: $*" >&2; exit 2; }

out="" thicknesses="2 3 5 7.5 10" reference=5 members=()
while (($#)); do
  case $1 in
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --thicknesses-mm) thicknesses=${2:?--thicknesses-mm needs a list}; shift 2 ;;
    --reference-mm) reference=${2:?--reference-mm needs a thickness}; shift 2 ;;
    -*) die "unknown option '$1' (see the comment at the top of $0)" ;;
    *) members+=("$1"); shift ;;
  esac
done
[[ -n $out ]] || die "--out DIR is required"
((${#members[@]})) || die "no member recording given"
awk -v r="$reference" -v list="$thicknesses" \
  'BEGIN { n = split(list, t, /[ ,]+/); for (i = 1; i <= n; i++) if (t[i] != "" && t[i] + 0 == r + 0) exit 0; exit 1 }' ||
  die "--reference-mm $reference is not one of --thicknesses-mm \"$thicknesses\""
mkdir -p "$out"

for ((k = 0; k < ${#members[@]}; k++)); do
  recording=${members[k]%%=*}
  [[ -f $recording ]] || die "member $k: $recording: no such file"
  if [[ ${members[k]} == *=* ]]; then
    earlier=${members[k]#*=}
    [[ -f $earlier ]] || die "member $k: $earlier: no such file"
    "$py" "$helper" overlap "$earlier" "$recording"
  fi
  mkdir -p "$out/member$k"
  "$py" "$helper" scene "$recording" "$out/member$k/scene.toml"
  for t in $thicknesses; do
    read -r halfwidth_m sigma_m name < <("$py" "$helper" slab "$t")
    "$bin/average" --scene "$out/member$k/scene.toml" --from "$recording" --accept-partial \
      --methods particle_tophat,particle_gaussian --set slice.tophat_halfwidth_m="$halfwidth_m" \
      --set slice.gaussian_sigma_m="$sigma_m" --out "$out/member$k/$name" >"$out/member$k/$name.log" 2>&1 ||
      { cat "$out/member$k/$name.log" >&2; die "average failed for member $k, $t mm"; }
    echo "slice-thickness.sh: member $k, $t mm (top-hat halfwidth $halfwidth_m m, Gaussian sigma $sigma_m m):" \
      "$(grep -m1 '^average: [0-9]* frames' "$out/member$k/$name.log")"
  done
done

for t in $thicknesses; do
  read -r _ _ name < <("$py" "$helper" slab "$t")
  if ((${#members[@]} == 1)); then
    cp "$out/member0/$name" "$out/$name"
  else
    inputs=()
    for ((k = 0; k < ${#members[@]}; k++)); do inputs+=("$out/member$k/$name"); done
    "$bin/average" --merge "${inputs[@]}" --out "$out/$name" >"$out/$name.log" 2>&1 ||
      { cat "$out/$name.log" >&2; die "average --merge failed for $t mm"; }
  fi
done

PYTHONPATH="$here/python${PYTHONPATH:+:$PYTHONPATH}" "$py" "$helper" report --out "$out" \
  --thicknesses-mm "$thicknesses" --reference-mm "$reference" --members "${#members[@]}"
