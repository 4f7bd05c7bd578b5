#!/usr/bin/env python3
"""Tables and chart of tools/adaptive_vs_uniform.sh from its refine reports.

usage: /usr/bin/python3 tools/adaptive_vs_uniform.py OUT DOCS
Reads OUT/seedS/SCENE-FACES-TAG.json (refine --report), writes DOCS/adaptive_vs_uniform.{md,png}:
per mesh the mean over the seeds and the range, and the ratio to the uniform mesh of the same seed.
"""
import json, math, pathlib, sys
out, docs = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
page = docs / "adaptive_vs_uniform.md"
renderpark = {("cornell-box", 816): 0.1043, ("cornell-box", 1686): 0.0827}  # FACTS.md, same rays
runs = []
for f in sorted(out.glob("seed*/*.json")):
    r = json.loads(f.read_text())
    seed = int(f.parent.name[4:])
    first, second, faces, tag = f.stem.split("-", 3)  # e.g. cornell-box-816-power-display0.5
    scene, faces = f"{first}-{second}", int(faces)
    e = r["error"]
    g, noise = e["gouraud"]["rel_l2_luminance"], e["reference_noise"]
    rays = r["counts"]["radiosity_rays"] + r["counts"]["oracle_shadow_rays"]
    rays += r.get("vertex_gather", {}).get("rays", 0) + r.get("display_refine", {}).get("rays", 0)
    runs.append(dict(seed=seed, scene=scene, budget=faces, tag=tag, leaves=r["counts"]["leaves"], gouraud=g,
                     corrected=e["gouraud"]["rel_l2_luminance_noise_corrected"], flat=e["flat"]["rel_l2_luminance"],
                     concave=e["regions"]["concave_edges"]["gouraud"]["rel_l2_luminance"], noise=noise, rays=rays))
# Per seed: the ratio to that seed's gathered uniform mesh; then one row per mesh, means over seeds.
for r in runs:
    base = next(u for u in runs if (u["seed"], u["scene"], u["budget"], u["tag"]) == (r["seed"], r["scene"], r["budget"], "uniform-gathered"))
    r["ratio"] = r["corrected"] / base["corrected"]
rows = []
for key in sorted({(r["scene"], r["budget"], r["tag"]) for r in runs}):
    group = [r for r in runs if (r["scene"], r["budget"], r["tag"]) == key]
    row = {k: sum(r[k] for r in group) / len(group) for k in ("leaves", "gouraud", "corrected", "flat", "concave", "noise", "rays", "ratio")}
    row.update(scene=key[0], budget=key[1], tag=key[2], seeds=len(group),
               lo=min(r["corrected"] for r in group), hi=max(r["corrected"] for r in group),
               ratio_lo=min(r["ratio"] for r in group), ratio_hi=max(r["ratio"] for r in group))
    rows.append(row)
seeds = sorted({r["seed"] for r in runs})
lines = ["# Adaptive against uniform, at equal faces", "",
         "Written by `tools/adaptive_vs_uniform.sh`; do not edit by hand. Error: relative L2 of luminance",
         "against the path-traced reference (Gouraud, i.e. as displayed; *corrected*: with the reference's",
         "own noise removed in quadrature). *vs uniform*: corrected Gouraud error over the gathered",
         "uniform mesh's at the same budget and seed. Rays: radiosity + oracle + gather. Mesh names: the",
         "solver's oracle; displayS: display share S; raysR: first-iteration rays R; vN: N vertex rays (else",
         "512); nh0-vp0: no near-hit gathers and no precision pass (`--near-hit-radius 0 --vertex-precision 0`);",
         "otherwise refine's defaults.",
         f"Every figure is the mean over seeds {', '.join(map(str, seeds))} (`--seed`); ranges are min–max over them.", ""]
for key in sorted({(r["scene"], r["budget"]) for r in rows}):
    group = [r for r in rows if (r["scene"], r["budget"]) == key]
    base = next(r for r in group if r["tag"] == "uniform-gathered")
    lines += [f"## {key[0]}, budget {key[1]} faces (reference noise {base['noise']:.4f})", "",
              "| mesh | leaves | Gouraud | corrected (range) | vs uniform (range) | flat | concave edges | rays (M) |",
              "|---|---|---|---|---|---|---|---|"]
    for r in sorted(group, key=lambda r: r["corrected"]):
        lines.append(f"| {r['tag']} | {r['leaves']:.0f} | {r['gouraud']:.4f} | {r['corrected']:.4f} ({r['lo']:.4f}–{r['hi']:.4f}) | "
                     f"{r['ratio']:.2f}× ({r['ratio_lo']:.2f}–{r['ratio_hi']:.2f}) | {r['flat']:.4f} | {r['concave']:.4f} | {r['rays'] / 1e6:.2f} |")
    if key in renderpark:
        lines.append(f"| RenderPark port (FACTS.md), 5.03 M rays | ≈{key[1]} | {renderpark[key]:.4f} | | | | | 5.03 |")
    lines.append("")
lines += ["![corrected Gouraud error per mesh, at equal faces](adaptive_vs_uniform.png)", ""]
page.parent.mkdir(parents=True, exist_ok=True)
page.write_text("\n".join(lines))

# The chart: per scene and budget, the corrected Gouraud error of the uniform mesh (averaged and
# gathered), the best display-refined mesh, and RenderPark where FACTS.md has it.
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
keys = sorted({(r["scene"], r["budget"]) for r in rows})
series = [("uniform, leaf averages", lambda g: next(r for r in g if r["tag"] == "uniform-averaged")["corrected"]),
          ("uniform, gathered", lambda g: next(r for r in g if r["tag"] == "uniform-gathered")["corrected"]),
          ("best display-refined", lambda g: min(r["corrected"] for r in g if "display" in r["tag"]))]
fig, ax = plt.subplots(figsize=(7, 3.6))
width = 0.2
for k, (label, pick) in enumerate(series):
    values = [pick([r for r in rows if (r["scene"], r["budget"]) == key]) for key in keys]
    ax.bar([i + (k - 1.5) * width for i in range(len(keys))], values, width, label=label)
rp = [renderpark.get(key, float("nan")) for key in keys]
ax.bar([i + 1.5 * width for i in range(len(keys))], rp, width, label="RenderPark port (Gouraud, FACTS.md)")
ax.set_xticks(range(len(keys)), [f"{s} {b} faces" for s, b in keys])
ax.set_ylabel("Gouraud error (rel. L2, noise-corrected)")
ax.set_ylim(0, 1.5 * max(max(rp_ for rp_ in rp if rp_ == rp_), ax.get_ylim()[1] / 1.05))
ax.legend(fontsize=8, ncol=2, loc="upper right")
fig.tight_layout()
fig.savefig(docs / "adaptive_vs_uniform.png", dpi=110)
print(f"adaptive_vs_uniform: wrote {page} and its chart", file=sys.stderr)
