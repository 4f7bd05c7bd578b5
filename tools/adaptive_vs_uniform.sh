#!/usr/bin/env bash
# Adaptive meshes against the uniform mesh with the same faces, and against RenderPark's figures
# (../shared/FACTS.md): writes docs/adaptive_vs_uniform.md (every figure in it comes from this
# command). About 5 minutes per seed on 2 cores once the two references are cached (computing
# them on one thread: ~4 min for the Cornell box, 2 min for the cube room).
#
#   tools/adaptive_vs_uniform.sh [OUT]   (default OUT: out/adaptive; $RADMESH: another binary;
#                                         $SEEDS: the seeds, default "1 2 3";
#                                         ONLY_EXTRAS=1: only the runs after the main loop)
#
# Every run is repeated for each seed (`--seed S`, into OUT/seedS/); the page gives each mesh's
# mean over the seeds with its range, and its ratio to the uniform mesh of the same seed.
#
# Every run: `radmesh refine SCENE --max-faces N --reference --reference-probes 20000
# --reference-paths P --discretisation-lines 0 --rays R` with the Cornell box at RenderPark's
# two leaf counts (816, 1686; P = 2048, R = 1.25e6, i.e. the 5.03 M radiosity rays of FACTS.md)
# and the cube room at the issue's 9526 (P = 4096, R = 8e5), for:
#   - the uniform mesh (`--oracle uniform --display-share 0`), with vertex values averaged from
#     the leaves (`--vertex-rays 0`, how every mesh was displayed before) and gathered (512, the
#     default; $VERTEX_RAYS sets another);
#   - power, mi (10 samples) and uniform as the solver's oracle, with the display refinement
#     spending 0.5 or 0.75 of the faces (`--display-share`), vertex rays as above;
#   - on the Cornell box, the best of those with fewer radiosity rays (0.75e6, 0.3e6), 256
#     vertex rays and neither near-hit gathers nor the precision pass (`--near-hit-radius 0
#     --vertex-precision 0`), so that radiosity + gather rays stay within RenderPark's 5.03 M.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/adaptive}"
radmesh="${RADMESH:-$root/build/release/tools/radmesh/radmesh}"
[[ -x "$radmesh" ]] || { echo "adaptive_vs_uniform.sh: $radmesh not found; build it first" >&2; exit 2; }
mkdir -p "$out"
vertex_rays=${VERTEX_RAYS:-512}

run() {  # scene faces tag refine-options...
  local scene=$1 faces=$2 tag=$3
  shift 3
  local paths=2048 rays=${rays:-1.25e6}
  [[ $scene == cube-room ]] && paths=4096 rays=8e5
  # With ONLY_EXTRAS a run whose report is there already is kept (same seed, same output).
  [[ -n ${ONLY_EXTRAS:-} && -f $out/seed$seed/$scene-$faces-$tag.json ]] && return
  echo "== seed $seed: $scene $faces $tag" >&2
  mkdir -p "$out/seed$seed"
  "$radmesh" refine "$scene" -q -o "$out/seed$seed/$scene-$faces-$tag.ply" --report "$out/seed$seed/$scene-$faces-$tag.json" \
    --max-faces "$faces" --reference --reference-probes 20000 --reference-paths "$paths" \
    --discretisation-lines 0 --rays "$rays" --seed "$seed" "$@"
}

for seed in ${SEEDS:-1 2 3}; do
  [[ -n ${ONLY_EXTRAS:-} ]] || for entry in "cornell-box 816" "cornell-box 1686" "cube-room 9526"; do
    read -r scene faces <<<"$entry"
    run "$scene" "$faces" uniform-averaged --oracle uniform --display-share 0 --vertex-rays 0
    run "$scene" "$faces" uniform-gathered --oracle uniform --display-share 0 --vertex-rays "$vertex_rays"
    for oracle in power mi uniform; do
      for share in 0.5 0.75; do
        run "$scene" "$faces" "$oracle-display$share" --oracle "$oracle" --display-share "$share" --vertex-rays "$vertex_rays"
      done
    done
  done

  # RenderPark's rays or fewer in all (radiosity + gather, vertex fit included), at its leaf
  # counts: 256 vertex rays (512 would spend 2.1 M and 4.2 M of the 5.03 M on the gather alone),
  # no near-hit gathers or precision pass (they double the gather's rays and more), and
  # first-iteration rays cut until the total fits (seed 1: 4.85 M and 4.95 M).
  rays=0.75e6 run cornell-box 816 power-display0.75-rays0.75e6-v256-nh0-vp0 --oracle power --display-share 0.75 --vertex-rays 256 --near-hit-radius 0 --vertex-precision 0
  rays=0.3e6 run cornell-box 1686 uniform-display0.5-rays0.3e6-v256-nh0-vp0 --oracle uniform --display-share 0.5 --vertex-rays 256 --near-hit-radius 0 --vertex-precision 0
  # The default oracle and share (mi, 0.5) within RenderPark's rays too.
  rays=0.75e6 run cornell-box 816 mi-display0.5-rays0.75e6-v256-nh0-vp0 --oracle mi --display-share 0.5 --vertex-rays 256 --near-hit-radius 0 --vertex-precision 0
  rays=0.3e6 run cornell-box 1686 mi-display0.5-rays0.3e6-v256-nh0-vp0 --oracle mi --display-share 0.5 --vertex-rays 256 --near-hit-radius 0 --vertex-precision 0
  # A smaller display share on the cube room, where 0.5 is the best of the loop above.
  run cube-room 9526 power-display0.4 --oracle power --display-share 0.4 --vertex-rays "$vertex_rays"
  run cube-room 9526 mi-display0.4 --oracle mi --display-share 0.4 --vertex-rays "$vertex_rays"
done

/usr/bin/python3 "$root/tools/adaptive_vs_uniform.py" "$out" "$root/docs"

