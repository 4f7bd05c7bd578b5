#!/usr/bin/env bash
# Adaptive meshes against the uniform mesh with the same faces, and against RenderPark's figures
# (../shared/FACTS.md): writes docs/adaptive_vs_uniform.md (every figure in it comes from this
# command). About 15 minutes on 2 cores once the two references are cached (computing them:
# ~4 min for the Cornell box, ~3 min for the cube room).
#
#   tools/adaptive_vs_uniform.sh [OUT]   (default OUT: out/adaptive; $RADMESH: another binary)
#
# Every run: `radmesh refine SCENE --max-faces N --reference --reference-probes 20000
# --reference-paths P --discretisation-lines 0 --rays R` with the Cornell box at RenderPark's
# two leaf counts (816, 1686; P = 2048, R = 1.25e6, i.e. the 5.03 M radiosity rays of FACTS.md)
# and the cube room at the issue's 9526 (P = 512, R = 8e5), for:
#   - the uniform mesh (`--oracle uniform --display-share 0`), with vertex values averaged from
#     the leaves (`--vertex-rays 0`, how every mesh was displayed before) and gathered (256);
#   - power, mi (10 samples) and uniform as the solver's oracle, with the display refinement
#     spending 0.5 or 0.75 of the faces (`--display-share`), vertex rays 256.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/adaptive}"
radmesh="${RADMESH:-$root/build/release/tools/radmesh/radmesh}"
[[ -x "$radmesh" ]] || { echo "adaptive_vs_uniform.sh: $radmesh not found; build it first" >&2; exit 2; }
mkdir -p "$out"

run() {  # scene faces tag refine-options...
  local scene=$1 faces=$2 tag=$3
  shift 3
  local paths=2048 rays=1.25e6
  [[ $scene == cube-room ]] && paths=512 rays=8e5
  echo "== $scene $faces $tag" >&2
  "$radmesh" refine "$scene" -q -o "$out/$scene-$faces-$tag.ply" --report "$out/$scene-$faces-$tag.json" \
    --max-faces "$faces" --reference --reference-probes 20000 --reference-paths "$paths" \
    --discretisation-lines 0 --rays "$rays" "$@"
}

for entry in "cornell-box 816" "cornell-box 1686" "cube-room 9526"; do
  read -r scene faces <<<"$entry"
  run "$scene" "$faces" uniform-averaged --oracle uniform --display-share 0 --vertex-rays 0
  run "$scene" "$faces" uniform-gathered --oracle uniform --display-share 0 --vertex-rays 256
  for oracle in power mi uniform; do
    for share in 0.5 0.75; do
      run "$scene" "$faces" "$oracle-display$share" --oracle "$oracle" --display-share "$share" --vertex-rays 256
    done
  done
done

/usr/bin/python3 - "$out" "$root/docs/adaptive_vs_uniform.md" <<'PY'
import json, math, pathlib, sys
out, page = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
renderpark = {("cornell-box", 816): 0.1043, ("cornell-box", 1686): 0.0827}  # FACTS.md, same rays
rows = []
for f in sorted(out.glob("*.json")):
    r = json.loads(f.read_text())
    first, second, faces, tag = f.stem.split("-", 3)  # e.g. cornell-box-816-power-display0.5
    scene, faces = f"{first}-{second}", int(faces)
    e = r["error"]
    g, noise = e["gouraud"]["rel_l2_luminance"], e["reference_noise"]
    rays = r["counts"]["radiosity_rays"] + r["counts"]["oracle_shadow_rays"]
    rays += r.get("vertex_gather", {}).get("rays", 0) + r.get("display_refine", {}).get("rays", 0)
    rows.append(dict(scene=scene, budget=faces, tag=tag, leaves=r["counts"]["leaves"], gouraud=g,
                     corrected=e["gouraud"]["rel_l2_luminance_noise_corrected"], flat=e["flat"]["rel_l2_luminance"],
                     concave=e["regions"]["concave_edges"]["gouraud"]["rel_l2_luminance"], noise=noise, rays=rays))
lines = ["# Adaptive against uniform, at equal faces", "",
         "Written by `tools/adaptive_vs_uniform.sh`; do not edit by hand. Error: relative L2 of luminance",
         "against the path-traced reference (Gouraud, i.e. as displayed; *corrected*: with the reference's",
         "own noise removed in quadrature). *vs uniform*: corrected Gouraud error over the gathered",
         "uniform mesh's at the same budget. Rays: radiosity + oracle + gather.", ""]
for key in sorted({(r["scene"], r["budget"]) for r in rows}):
    group = [r for r in rows if (r["scene"], r["budget"]) == key]
    base = next(r for r in group if r["tag"] == "uniform-gathered")
    lines += [f"## {key[0]}, budget {key[1]} faces (reference noise {base['noise']:.4f})", "",
              "| mesh | leaves | Gouraud | corrected | vs uniform | flat | concave edges | rays (M) |",
              "|---|---|---|---|---|---|---|---|"]
    for r in sorted(group, key=lambda r: r["corrected"]):
        lines.append(f"| {r['tag']} | {r['leaves']} | {r['gouraud']:.4f} | {r['corrected']:.4f} | "
                     f"{r['corrected'] / base['corrected']:.2f}× | {r['flat']:.4f} | {r['concave']:.4f} | {r['rays'] / 1e6:.2f} |")
    if key in renderpark:
        lines.append(f"| RenderPark port (FACTS.md), 5.03 M rays | ≈{key[1]} | {renderpark[key]:.4f} | | | | | 5.03 |")
    lines.append("")
page.parent.mkdir(parents=True, exist_ok=True)
page.write_text("\n".join(lines))
print(f"adaptive_vs_uniform.sh: wrote {page}", file=sys.stderr)
PY
