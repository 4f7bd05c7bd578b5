#!/usr/bin/env bash
# The default refine against the fair baseline of issue 25: the uniform mesh (`--oracle uniform`)
# with the same gather, fit and display refinement, at the default's faces (`--max-faces N`) and
# at the default's total rays (`--vertex-rays` scaled until the run's rays are within 5 %), judged by the
# probe reference (`--reference`, cached), seeds 1-3, on the built-ins and the held-out scenes
# (data/scenes/README.md: the furnished room under its lamp and under a sky, the courtyard under
# a sky, the sculpture room judged against a 65536-path reference, its default one being as
# noisy as the errors).
#
#   tools/fair_baseline.sh [OUT] (default OUT: out/fair_baseline; $RADMESH: another binary;
#                                 $SEEDS: default "1 2 3"; $CACHE: reference cache folder;
#                                 $SCENES: the rows, one per line, default all of them)
#
# Prints a Markdown table: per scene the faces, the raw Gouraud error (relative L2 of luminance)
# of the default and of uniform at equal faces, their ratio, and both runs' total rays; then
# uniform at equal rays (its faces, error and rays). The reference's noise is in the scene column.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/fair_baseline}"
radmesh="${RADMESH:-$root/build/release/tools/radmesh/radmesh}"
seeds="${SEEDS:-1 2 3}"
cache="${CACHE:-$out/reference_cache}"
[[ -x "$radmesh" ]] || { echo "fair_baseline.sh: $radmesh not found; build it first" >&2; exit 2; }
mkdir -p "$out"

run() {  # run NAME ARGS...: one refine with the reference, its report in OUT/NAME.json
  local name="$1"
  shift
  "$radmesh" refine "$@" --threads 2 --reference --reference-cache "$cache" -q -o "$out/$name.ply" \
    --report "$out/$name.json" >"$out/$name.log" 2>&1 || { echo "fair_baseline.sh: $name failed; see $out/$name.log" >&2; exit 1; }
}
field() { /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

echo "| scene (reference noise) | seed | faces | raw Gouraud: default | uniform, equal faces | uniform / default | rays (M): default | uniform | uniform at equal rays: faces | its raw Gouraud | its rays (M) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
scenes="${SCENES:-cornell-box
cube-room
furnished-room
furnished-room --sky 1,1,1
courtyard --sky 1,1,1
sculpture-room --reference-paths 65536}"
while IFS= read -r item; do
  [[ -n "$item" ]] || continue
  read -r -a words <<<"$item"
  tag="$(echo "$item" | tr -c 'A-Za-z0-9\n-' '-' | tr -s '-')"
  for seed in $seeds; do
    run "$tag-$seed-default" "${words[@]}" --seed "$seed"
    faces="$(field "$out/$tag-$seed-default.json" "r['counts']['faces_written']")"
    rays="$(field "$out/$tag-$seed-default.json" "r['cost']['rays']['total']")"
    run "$tag-$seed-uniform" "${words[@]}" --seed "$seed" --oracle uniform --max-faces "$faces"
    # Equal rays: the uniform mesh at the default's faces spends more (its face-budget search,
    # its display refinement). Scale every gather point's rays (--vertex-rays) by the ratio of
    # the rays wanted to the rays spent, and again from the run that gives, until the run is
    # within 5 % of the default's total (at most 4 runs; the search's trial solves do not scale,
    # so the first step alone stopped 1.1-1.4x above it). The table shows what the last run spent.
    urays="$(field "$out/$tag-$seed-uniform.json" "r['cost']['rays']['total']")"
    vr=512  # the default
    for _ in 1 2 3 4; do
      vr="$(/usr/bin/python3 -c "print(max(16, round($vr * $rays / $urays)))")"
      run "$tag-$seed-uniform-rays" "${words[@]}" --seed "$seed" --oracle uniform --max-faces "$faces" --vertex-rays "$vr"
      urays="$(field "$out/$tag-$seed-uniform-rays.json" "r['cost']['rays']['total']")"
      /usr/bin/python3 -c "import sys; sys.exit(0 if abs($urays / $rays - 1) <= 0.05 else 1)" && break
    done
    /usr/bin/python3 - "$out/$tag-$seed" "$item" "$seed" <<'PY'
import json, sys
base, item, seed = sys.argv[1:]
d, u, q = (json.load(open(f"{base}-{arm}.json")) for arm in ("default", "uniform", "uniform-rays"))
err = lambda r: r["error"]["gouraud"]["rel_l2_luminance"]
mrays = lambda r: r["cost"]["rays"]["total"] / 1e6
print(f"| {item} ({d['error']['reference_noise']:.4f}) | {seed} | {d['counts']['faces_written']} | {err(d):.4f} | "
      f"{err(u):.4f} | {err(u) / err(d):.2f} | {mrays(d):.1f} | {mrays(u):.1f} | {q['counts']['faces_written']} | "
      f"{err(q):.4f} | {mrays(q):.1f} |")
PY
  done
done <<<"$scenes"
