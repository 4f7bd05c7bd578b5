#!/usr/bin/env bash
# The default refine against the uniform mesh with the same display pass at equal faces, judged
# by the picture: `radmesh render SCENE --reference` of each (the same path-traced truth, the
# same seed, so the comparison is paired), on the built-in scenes with a camera.
#
#   tools/image_vs_uniform.sh [OUT] (default OUT: out/image_vs_uniform; $RADMESH: another binary;
#                                    $PATHS: truth paths per pixel, default 1024; $SIZE: 256)
#
# Per scene: the default (`render SCENE --reference`), then the uniform oracle
# (`--oracle uniform --max-faces N`, N the default's face count; the display refinement takes
# its share of N as in the default; rendered at the default's exposure). Prints a Markdown
# table: faces, the Gouraud image's mean |difference|, its RMS difference without the truth's
# noise, SSIM, and the truth's noise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/image_vs_uniform}"
radmesh="${RADMESH:-$root/build/release/tools/radmesh/radmesh}"
paths="${PATHS:-1024}"
size="${SIZE:-256}"
[[ -x "$radmesh" ]] || { echo "image_vs_uniform.sh: $radmesh not found; build it first" >&2; exit 2; }
mkdir -p "$out"

metric() {  # the numbers of render's metric line: mean, rms, ssim, noise
  sed -nE 's/.*mean \|difference\| ([0-9.]+), RMS without the truth.s noise ([0-9.]+), SSIM ([0-9.]+); the truth.s own noise ([0-9.]+) levels.*/\1 \2 \3 \4/p' "$1"
}
faces() { sed -nE 's/^rendered ([0-9]+) faces.*/\1/p' "$1"; }
exposure() { sed -nE 's/^rendered [0-9]+ faces \([^)]*exposure ([0-9.e+-]+)\).*/\1/p' "$1"; }

echo "| scene | mesh | faces | mean abs diff | RMS diff, truth noise removed | SSIM | truth noise |"
echo "|---|---|---|---|---|---|---|"
# The built-ins, then the held-out furnished room (data/scenes/README.md) under a sky.
for item in "cornell-box" "cube-room" "furnished-room --sky 1,1,1"; do
  read -r -a words <<<"$item"
  scene="${words[0]}"
  flags=("${words[@]:1}")
  "$radmesh" render "$scene" "${flags[@]}" --reference --reference-paths "$paths" --width "$size" --height "$size" \
    --mode gouraud -o "$out/$scene-default.png" >"$out/$scene-default.log" 2>&1
  n="$(faces "$out/$scene-default.log")"
  # The default's exposure for both: the metrics are in 8-bit levels, which each mesh's
  # automatic exposure would otherwise scale differently.
  e="$(exposure "$out/$scene-default.log")"
  "$radmesh" render "$scene" "${flags[@]}" --reference --reference-paths "$paths" --width "$size" --height "$size" \
    --mode gouraud --oracle uniform --max-faces "$n" --exposure "$e" -o "$out/$scene-uniform.png" >"$out/$scene-uniform.log" 2>&1
  for arm in default uniform; do
    read -r mean rms ssim noise < <(metric "$out/$scene-$arm.log")
    echo "| $item | $arm | $(faces "$out/$scene-$arm.log") | $mean | $rms | $ssim | $noise |"
  done
done
