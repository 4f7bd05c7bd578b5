#!/usr/bin/env bash
# The paper's three claims (Feixas et al. 2002), each answered by one computed sentence, twice:
# with the oracle alone placing every face and the leaves shown as solved (`--vertex-rays 0
# --display-share 0`: no gather, no fit, no display refinement), and in the full default
# pipeline, where the display refinement places part of the faces (the table says how many).
#   1. MI keeps illumination detail better than power: the error in the penumbrae (the report's
#      error.regions.penumbra) and overall, MI against power.
#   2. MI avoids the classic smoothness oracle's over-refinement: the share of leaves refined to
#      the area floor (mesh_quality.leaves_at_area_floor: children would fall below --min-area),
#      MI against smooth, and their errors.
#   3. MI stays good at 4 kernel samples: MI at 4 against MI at 10 (and smooth at 4 against 10).
# Every run is matched in faces (`--max-faces`), seeds 1-3, judged by the default reference
# (`--reference`, cached). A difference is called real only where the seeds' min-max ranges do
# not overlap.
#
#   tools/paper_claims.sh [OUT] (default OUT: out/paper_claims; $RADMESH: another binary;
#                                $SEEDS: default "1 2 3"; $SCENE: default cornell-box;
#                                $FACES: default 1050, the paper's; $CACHE: reference cache)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/paper_claims}"
radmesh="${RADMESH:-$root/build/release/tools/radmesh/radmesh}"
seeds="${SEEDS:-1 2 3}"
scene="${SCENE:-cornell-box}"
faces="${FACES:-1050}"
cache_args=()
[[ -n "${CACHE:-}" ]] && cache_args=(--reference-cache "$CACHE")
[[ -x "$radmesh" ]] || { echo "paper_claims.sh: $radmesh not found; build it first" >&2; exit 2; }
mkdir -p "$out"

# arm name and its oracle options
arms=("mi10:--oracle mi --samples 10" "mi4:--oracle mi --samples 4" "power:--oracle power"
      "smooth10:--oracle smooth --samples 10" "smooth4:--oracle smooth --samples 4")
for mode in oracle-only full; do
  mode_args=()
  [[ "$mode" == oracle-only ]] && mode_args=(--vertex-rays 0 --display-share 0)
  for arm in "${arms[@]}"; do
    name="${arm%%:*}"
    read -r -a oracle_args <<<"${arm#*:}"
    for seed in $seeds; do
      report="$out/$mode-$name-$seed.json"
      "$radmesh" refine "$scene" "${oracle_args[@]}" "${mode_args[@]}" --max-faces "$faces" --seed "$seed" --threads 2 \
        --reference "${cache_args[@]}" -q -o "$out/$mode-$name-$seed.ply" --report "$report" \
        >"$out/$mode-$name-$seed.log" 2>&1 || { echo "paper_claims.sh: $mode $name seed $seed failed; see $out/$mode-$name-$seed.log" >&2; exit 1; }
    done
  done
done

/usr/bin/python3 - "$out" "$seeds" "$scene" "$faces" <<'PY'
import json, sys
out, seeds, scene, faces = sys.argv[1], sys.argv[2].split(), sys.argv[3], sys.argv[4]
arms = ["mi10", "mi4", "power", "smooth10", "smooth4"]
label = {"mi10": "MI, 10 samples", "mi4": "MI, 4 samples", "power": "power",
         "smooth10": "smooth, 10 samples", "smooth4": "smooth, 4 samples"}

def load(mode, arm, seed):
    return json.load(open(f"{out}/{mode}-{arm}-{seed}.json"))

def metrics(r):
    e = r["error"]
    dr = r.get("display_refine", {})
    return {"faces": r["counts"]["faces_written"],
            "raw": e["gouraud"]["rel_l2_luminance"],
            "penumbra": e["regions"]["penumbra"]["gouraud"]["rel_l2_luminance"],
            "floor": r["mesh_quality"]["leaves_at_area_floor"] / max(1, r["counts"]["leaves"]),
            "display_share": 3 * dr.get("splits", 0) / max(1, r["counts"]["leaves"]),
            "noise": e["reference_noise"]}

data = {m: {a: [metrics(load(m, a, s)) for s in seeds] for a in arms} for m in ["oracle-only", "full"]}
rng = lambda m, a, k: (min(x[k] for x in data[m][a]), max(x[k] for x in data[m][a]))
fmt = lambda lo, hi, p=4: f"{lo:.{p}f}" if abs(hi - lo) < 0.5 * 10 ** -p else f"{lo:.{p}f}-{hi:.{p}f}"

def verdict(m, a, b, k):
    """How arm a's metric k compares with arm b's: "lower than", "higher than" or "not separable
    from" (the seeds' min-max ranges overlap)."""
    la, ha = rng(m, a, k)
    lb, hb = rng(m, b, k)
    if ha < lb: return "lower than"
    if la > hb: return "higher than"
    return "not separable from"

noise = data["full"]["mi10"][0]["noise"]
print(f"{scene}, {faces} faces at most (`--max-faces {faces}`), seeds {', '.join(seeds)}; raw Gouraud error "
      f"(relative L2 of luminance) against the default reference (noise {noise:.4f}); ranges are min-max over the seeds.\n")
print("| mode | oracle | faces | raw Gouraud | penumbra raw Gouraud | leaves at the area floor | faces placed by the display refinement |")
print("|---|---|---|---|---|---|---|")
for m in ["oracle-only", "full"]:
    for a in arms:
        f = rng(m, a, "faces")
        fl = rng(m, a, "floor")
        ds = rng(m, a, "display_share")
        print(f"| {m} | {label[a]} | {f[0]}-{f[1]} | {fmt(*rng(m, a, 'raw'))} | {fmt(*rng(m, a, 'penumbra'))} | "
              f"{100 * fl[0]:.1f}-{100 * fl[1]:.1f} % | {100 * ds[0]:.0f}-{100 * ds[1]:.0f} % |")
print()

def share(m, a):
    lo, hi = rng(m, a, "floor")
    return f"{100 * lo:.1f}-{100 * hi:.1f} %"

def claim(m):
    where = "With the oracle alone" if m == "oracle-only" else "In the full pipeline"
    s1 = (f"1. Detail. {where}, MI's penumbra error is {verdict(m, 'mi10', 'power', 'penumbra')} power's "
          f"({fmt(*rng(m, 'mi10', 'penumbra'))} against {fmt(*rng(m, 'power', 'penumbra'))}), and its overall error "
          f"{verdict(m, 'mi10', 'power', 'raw')} power's ({fmt(*rng(m, 'mi10', 'raw'))} against {fmt(*rng(m, 'power', 'raw'))}).")
    s2 = (f"2. Over-refinement. {where}, MI leaves {share(m, 'mi10')} of its leaves at the area floor and smooth "
          f"{share(m, 'smooth10')} (MI's share {verdict(m, 'mi10', 'smooth10', 'floor')} smooth's); MI's error is "
          f"{verdict(m, 'mi10', 'smooth10', 'raw')} smooth's ({fmt(*rng(m, 'mi10', 'raw'))} against "
          f"{fmt(*rng(m, 'smooth10', 'raw'))}).")
    s3 = (f"3. Four samples. {where}, MI's error at 4 samples is {verdict(m, 'mi4', 'mi10', 'raw')} its error at 10 "
          f"({fmt(*rng(m, 'mi4', 'raw'))} against {fmt(*rng(m, 'mi10', 'raw'))}); smooth's at 4 is "
          f"{verdict(m, 'smooth4', 'smooth10', 'raw')} its error at 10 ({fmt(*rng(m, 'smooth4', 'raw'))} against "
          f"{fmt(*rng(m, 'smooth10', 'raw'))}).")
    return [s1, s2, s3]

for m in ["oracle-only", "full"]:
    for s in claim(m):
        print(s)
    print()
PY
