#!/usr/bin/env bash
# Regenerates docs/results.md: the oracle comparison on both built-in scenes, charts and renders.
#
#   tools/results.sh [OUT]      (default OUT: out/results; $RADMESH: another radmesh binary)
#
# 1. `radmesh compare` on the Cornell box at the paper's 1050 and 2000 faces and beyond (4000), and on
#    the cube room at the paper's 14 000 faces and beyond (28 000): oracles mi, power, smooth ×
#    4 and 10 kernel samples × seeds 1-3 × solvers hmc (at 200 000 and 800 000 first-iteration rays:
#    at a fixed ray count hmc's noise grows as the elements shrink) and gather, each against a cached path-traced
#    reference with 2048 (Cornell box) or 4096 (cube room, whose finest errors are lower) walks per
#    probe, so that its noise stays well below the errors it ranks.
# 2. `radmesh render` of seed 1's hmc mi (10 samples) and power meshes (800 000 rays) at the paper's size, from every
#    scene camera (the cube room has two).
# 3. `radmesh failures` (the "where methods fail" scenes, 3 seeds) at each oracle's default ε and at a
#    common budget of 1000 faces: its yes/no tables.
# 4. Copies the charts and renders to data/results/SCENE/ and rewrites the text between
#    docs/results.md's "results:begin" and "results:end" markers with tools/results_section.py.
# Every figure in that part of docs/results.md comes from this command; nothing there is typed by hand.
# Over an hour: on 2 cores shared with a build, the Cornell box's first 87 runs (hmc) took 22 min
# (up to 80 s each at 800 000 rays and 4000 faces), and the cube room's runs at 14 000 and
# 28 000 faces are larger (the compare runs print their progress).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/results}"
radmesh="${RADMESH:-$root/build/release/tools/radmesh/radmesh}"
if [[ ! -x "$radmesh" ]]; then
  echo "results.sh: $radmesh not found; build it first (./tools/bootstrap.sh demo) or set RADMESH" >&2
  exit 2
fi
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "results.sh: /usr/bin/python3 has no matplotlib (apt-get install python3-matplotlib)" >&2
  exit 2
fi

# scene name | output name | budgets | the paper's budget for the renders | reference walks per probe
scenes=("cornell-box cornell_box 1050,2000,4000 2000 2048"
        "cube-room cube_room 14000,28000 14000 4096")

for entry in "${scenes[@]}"; do
  read -r scene name budgets paper paths <<<"$entry"
  echo "== compare $scene (budgets $budgets)" >&2
  "$radmesh" compare "$scene" -o "$out/$name" --budgets "$budgets" --samples 4,10 --seeds 3 \
    --solvers hmc,gather --rays 200000,800000 --reference-paths "$paths"
  cameras="$(grep -c '^# radmesh camera' "$root/data/scenes/$name.obj")"
  for mesh in "hmc-mi-s10-r800000-b$paper-seed1" "hmc-power-r800000-b$paper-seed1"; do
    for ((view = 0; view < cameras; ++view)); do
      echo "== render $mesh view $view" >&2
      "$radmesh" render "$out/$name/meshes/$mesh.ply" --scene "$scene" --view "$view" \
        --width 480 --height 360 -o "$out/$name/render-$mesh-view$view.png" -q
    done
  done
  mkdir -p "$root/data/results/$name"
  rm -f "$root/data/results/$name"/*.png
  cp "$out/$name"/*.png "$root/data/results/$name/"
done

failure_tables=()
for budget in default 1000; do
  echo "== failures ($budget)" >&2
  table="$out/failures-$budget.md"
  if [[ $budget == default ]]; then
    echo "At each oracle's default ε (\`radmesh failures -o DIR --seeds 3\`):" >"$table.tmp"
    "$radmesh" failures -o "$out/failures-$budget" --seeds 3 -q >>"$table.tmp"
  else
    echo "At a common budget of $budget faces (\`radmesh failures -o DIR --seeds 3 --max-faces $budget\`):" >"$table.tmp"
    "$radmesh" failures -o "$out/failures-$budget" --seeds 3 --max-faces "$budget" -q >>"$table.tmp"
  fi
  mv "$table.tmp" "$table"
  failure_tables+=(--failures "$table")
done

/usr/bin/python3 "$root/tools/results_section.py" --readme "$root/docs/results.md" --images "$root/data/results" \
  "${failure_tables[@]}" "$out/cornell_box/results.csv" "$out/cube_room/results.csv"
echo "results.sh: docs/results.md rewritten from $out; images in data/results/" >&2
