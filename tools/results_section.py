#!/usr/bin/python3
"""Turns a `radmesh compare` results.csv into the Markdown of the README's "Results" section.

usage: /usr/bin/python3 tools/results_section.py DIR/results.csv > results.md

Medians (and min–max) over seeds per (solver, oracle, samples, budget). The machine (nproc,
CPU model), the reference settings and the run's wall time come from results.json beside the
CSV (where the comparison ran); without it, from this machine. Standard library only.
"""
import csv
import json
import os
import statistics
import sys


def this_machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu": cpu}


def order(key):
    solver, oracle, samples, budget = key
    return (solver, budget, oracle, 0 if samples == "n/a" else int(samples))


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 1
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"results_section.py: {argv[1]}: no runs", file=sys.stderr)
        return 1
    meta = {}
    json_path = os.path.join(os.path.dirname(argv[1]) or ".", "results.json")
    if os.path.exists(json_path):
        with open(json_path) as f:
            meta = json.load(f)
    machine = meta.get("machine", this_machine())
    groups = {}
    for r in rows:
        groups.setdefault((r["solver"], r["oracle"], r["samples"], int(r["budget"])), []).append(r)
    seeds = sorted({r["seed"] for r in rows})

    def med(members, key):
        return statistics.median(float(m[key]) for m in members)

    def spread(members, key):
        values = [float(m[key]) for m in members]
        return min(values), max(values)

    out = []
    ref = meta.get("reference", {})
    settings = meta.get("settings", {})
    out.append(f"Scene `{rows[0]['scene']}`, {len(rows)} runs, seeds {', '.join(seeds)} (the same across oracles), "
               f"{settings.get('rays', rows[0]['rays_setting'])} radiosity rays in the first iteration. "
               f"Machine: {machine['nproc']} cores, {machine['cpu']}."
               + (f" Whole comparison: {meta['seconds']:.0f} s wall" if "seconds" in meta else "")
               + (f" (reference {ref.get('probes')} probes × {ref.get('paths_per_probe')} paths, "
                  f"{ref.get('seconds', 0):.1f} s to compute{', cached' if ref.get('cached') else ''})." if ref else "."))
    out.append("")
    out.append("Error: relative L2 of luminance against the path-traced reference (Gouraud = vertex-interpolated, "
               "what viewers show), median over seeds with [min–max]; time: the final solve at the ε found; "
               "rays: radiosity + oracle shadow rays.")
    out.append("")
    out.append("| solver | oracle | samples | budget | median ε | median faces | Gouraud error | flat error | rays (M) | solve s | within 2 % |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for key in sorted(groups, key=order):
        m = groups[key]
        lo, hi = spread(m, "gouraud_rel_l2_luminance")
        within = sum(1 for r in m if r["within_tolerance"] == "1")
        out.append(f"| {key[0]} | {key[1]} | {key[2]} | {key[3]} | {med(m, 'eps'):.3g} | {med(m, 'faces'):.0f} | "
                   f"{med(m, 'gouraud_rel_l2_luminance'):.4f} [{lo:.4f}–{hi:.4f}] | {med(m, 'flat_rel_l2_luminance'):.4f} | "
                   f"{med(m, 'total_rays') / 1e6:.2f} | {med(m, 'seconds_solve'):.2f} | {within}/{len(m)} |")
    noise = statistics.median(float(r["reference_noise"]) for r in rows)
    lowest = min(float(r["gouraud_rel_l2_luminance"]) for r in rows)
    out.append("")
    out.append(f"Reference noise (same norm): {noise:.4f}; lowest error measured: {lowest:.4f}"
               + ("." if noise < lowest else " — **the reference noise is not below every error: rankings within it mean nothing**."))
    best = {}
    for key, m in groups.items():
        budget = key[3]
        e = med(m, "gouraud_rel_l2_luminance")
        if budget not in best or e < best[budget][0]:
            best[budget] = (e, key)
    for budget in sorted(best):
        e, key = best[budget]
        label = f"{key[0]} {key[1]}" + ("" if key[2] == "n/a" else f" ({key[2]} samples)")
        out.append(f"Lowest median Gouraud error at {budget} faces: {label}, {e:.4f}.")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
