#!/usr/bin/python3
"""Turns `radmesh compare` results.csv files into the Markdown of the README's "Results" section.

usage: /usr/bin/python3 tools/results_section.py [--readme README.md] [--images DIR] [--failures TABLE.md]... RESULTS.csv...

One subsection per CSV (scene): the settings and machine, a table of medians (and min–max) over
seeds per (solver, oracle, samples, budget), the charts and renders found in DIR/SCENE/*.png, and
findings computed from the table (rankings, MI against power with the seed spread, 4 against 10
samples, regions, the reference's noise). Each --failures file (what tools/results.sh writes:
a caption line and `radmesh failures`' Markdown table) is included as it is, under "Where methods
fail, measured". The machine (nproc, CPU), the reference settings and
each comparison's wall time come from results.json beside each CSV; without it, from this machine.
With --readme the text replaces what lies between the file's "<!-- results:begin -->" and
"<!-- results:end -->" lines (written atomically); without it, it goes to stdout.
Standard library only. tools/results.sh runs it after the comparisons.
"""
import argparse
import collections
import csv
import json
import math
import os
import statistics
import sys

BEGIN = "<!-- results:begin -->"
END = "<!-- results:end -->"
REGIONS = [("penumbra", "penumbra"), ("concave_edges", "concave edges"), ("open_lit_floor", "open lit floor")]
TITLES = {"cornell_box": "Cornell box", "cube_room": "Cube room"}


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


# One setting of a comparison; rays is hmc's first-iteration ray count ("n/a" for gather).
Key = collections.namedtuple("Key", "solver oracle samples rays budget")


def label(key):
    """'mi (10)' for an oracle with kernel samples, 'power' for hmc's sample-free power."""
    return key.oracle if key.samples == "n/a" else f"{key.oracle} ({key.samples})"


def count(rays):
    return rays if rays == "n/a" else f"{int(rays):,}".replace(",", " ")


def order(key):
    return (key.solver, key.budget, 0 if key.rays == "n/a" else int(key.rays), key.oracle,
            0 if key.samples == "n/a" else int(key.samples))


class Group:
    """The runs of one (solver, oracle, samples, budget) over seeds."""

    def __init__(self, key, rows):
        self.key = key
        self.rows = rows

    def values(self, column):
        out = []
        for r in self.rows:
            v = float(r.get(column, "nan"))  # older CSVs lack the region columns
            if not math.isnan(v):
                out.append(v)
        return out

    def median(self, column):
        v = self.values(column)
        return statistics.median(v) if v else float("nan")

    def spread(self, column):
        v = self.values(column)
        return (min(v), max(v)) if v else (float("nan"), float("nan"))

    @property
    def error(self):
        return self.median("gouraud_rel_l2_luminance")


def load(csv_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{csv_path}: no runs")
    meta = {}
    json_path = os.path.join(os.path.dirname(csv_path) or ".", "results.json")
    if os.path.exists(json_path):
        with open(json_path) as f:
            meta = json.load(f)
    groups = {}
    for r in rows:
        groups.setdefault(Key(r["solver"], r["oracle"], r["samples"], r.get("rays_setting", "n/a"), int(r["budget"])), []).append(r)
    return rows, meta, {k: Group(k, v) for k, v in groups.items()}


def fmt(x, digits=4):
    return "–" if math.isnan(x) else f"{x:.{digits}f}"


def table(groups):
    header = "| solver | oracle | samples | hmc rays | budget | median ε | median faces | Gouraud error [min–max] | flat error |"
    rule = "|---|---|---|---|---|---|---|---|---|"
    for _, title in REGIONS:
        header += f" {title} |"
        rule += "---|"
    header += " rays (M) | solve s | within 2 % |"
    rule += "---|---|---|"
    out = [header, rule]
    for key in sorted(groups, key=order):
        g = groups[key]
        lo, hi = g.spread("gouraud_rel_l2_luminance")
        within = sum(1 for r in g.rows if r["within_tolerance"] == "1")
        line = (f"| {key.solver} | {key.oracle} | {key.samples} | {count(key.rays)} | {key.budget} | {g.median('eps'):.3g} | {g.median('faces'):.0f} | "
                f"{fmt(g.error)} [{fmt(lo)}–{fmt(hi)}] | {fmt(g.median('flat_rel_l2_luminance'))} |")
        for column, _ in REGIONS:
            line += f" {fmt(g.median(column + '_gouraud_rel_l2_luminance'))} |"
        line += f" {g.median('total_rays') / 1e6:.2f} | {g.median('seconds_solve'):.2f} | {within}/{len(g.rows)} |"
        out.append(line)
    return out


def cells(groups):
    """(solver, rays, budget) -> the groups run there: the settings whose oracles compete on equal terms."""
    out = {}
    for key, g in groups.items():
        out.setdefault((key.solver, key.rays, key.budget), []).append(g)
    return out


def cell_order(cell):
    solver, rays, budget = cell
    return (solver, budget, 0 if rays == "n/a" else int(rays))


def best_of(members, oracle):
    candidates = [g for g in members if g.key.oracle == oracle]
    return min(candidates, key=lambda g: g.error) if candidates else None


def compare_pair(a, b):
    """'a lower/higher than b by x %', and whether their min–max ranges over seeds are apart
    (None with a single seed: one run has no spread to compare against)."""
    change = (a.error - b.error) / b.error * 100
    if len(a.rows) < 2 or len(b.rows) < 2:
        return change, None
    lo_a, hi_a = a.spread("gouraud_rel_l2_luminance")
    lo_b, hi_b = b.spread("gouraud_rel_l2_luminance")
    separated = hi_a < lo_b or hi_b < lo_a
    return change, separated


def findings(groups):
    out = []
    by_cell = cells(groups)
    several_rays = len({key.rays for key in groups if key.rays != "n/a"}) > 1
    for cell in sorted(by_cell, key=cell_order):
        solver, rays, budget = cell
        members = sorted(by_cell[cell], key=lambda g: g.error)
        ranking = " < ".join(f"{label(g.key)} {fmt(g.error)}" for g in members)
        setting = f"{solver}, {count(rays)} rays, {budget} faces" if several_rays and rays != "n/a" else f"{solver}, {budget} faces"
        out.append(f"- **{setting}**, median Gouraud error, lowest first: {ranking}.")
        mi, power = best_of(members, "mi"), best_of(members, "power")
        if mi and power:
            change, separated = compare_pair(mi, power)
            word = "lower" if change < 0 else "higher"
            rays = mi.median("total_rays") / power.median("total_rays")
            out.append(f"  Best MI, {label(mi.key)}, is {abs(change):.1f} % {word} than best power, {label(power.key)}; "
                       + {True: "their ranges over seeds do not overlap",
                          False: "their ranges over seeds overlap, so the seeds do not tell them apart",
                          None: "one seed, so no spread to judge the difference by"}[separated]
                       + f". MI used {rays:.2f}× power's rays.")
        pairs = []
        for oracle in ("mi", "smooth"):
            four = [g for g in members if g.key.oracle == oracle and g.key.samples == "4"]
            ten = [g for g in members if g.key.oracle == oracle and g.key.samples == "10"]
            if four and ten:
                lo4, hi4 = four[0].spread("gouraud_rel_l2_luminance")
                lo10, hi10 = ten[0].spread("gouraud_rel_l2_luminance")
                pairs.append(f"{oracle} {fmt(four[0].error)} with 4 samples (seed range {fmt(hi4 - lo4)}) and "
                             f"{fmt(ten[0].error)} with 10 (range {fmt(hi10 - lo10)})")
        if pairs:
            out.append("  4 against 10 samples: " + "; ".join(pairs) + ".")
        region_best = []
        for column, title in REGIONS:
            scored = [(g.median(column + "_gouraud_rel_l2_luminance"), g) for g in members]
            scored = [(e, g) for e, g in scored if not math.isnan(e)]
            if scored:
                e, g = min(scored, key=lambda t: t[0])
                region_best.append(f"{title} {label(g.key)} {fmt(e)}")
        if region_best:
            out.append("  Lowest by region: " + "; ".join(region_best) + ".")
    return out


def budget_trend(groups):
    """Does each (solver, oracle, samples, rays)'s median error fall as the face budget grows?"""
    series = {}
    for key, g in groups.items():
        series.setdefault(key._replace(budget=0), []).append(g)
    budgets = sorted({key.budget for key in groups})
    several_rays = len({key.rays for key in groups if key.rays != "n/a"}) > 1
    if len(budgets) < 2:
        return []
    falls, rises = [], []
    for name in sorted(series, key=order):
        members = sorted(series[name], key=lambda g: g.key.budget)
        errors = [g.error for g in members]
        path = " → ".join(f"{fmt(g.error)} ({g.key.budget})" for g in members)
        rays = f" at {count(name.rays)} rays" if several_rays and name.rays != "n/a" else ""
        text = f"{name.solver} {label(name)}{rays} {path}"
        (rises if any(b > a for a, b in zip(errors, errors[1:])) else falls).append(text)
    out = [f"- **Error against the budget** ({' → '.join(str(b) for b in budgets)} faces): it falls at every step for "
           f"{len(falls)} of {len(falls) + len(rises)} (solver, oracle, samples{', rays' if several_rays else ''})"
           + (", and rises somewhere for: " + "; ".join(rises) + "." if rises else ".")]
    return out


def cost_front(groups):
    """Per (solver, budget): the settings no other beats on both median total rays and median error
    (the lower-left front of the error-against-rays chart), cheapest first."""
    by = {}
    for key, g in groups.items():
        by.setdefault((key.solver, key.budget), []).append(g)
    several_rays = len({key.rays for key in groups if key.rays != "n/a"}) > 1
    out = []
    for solver, budget in sorted(by):
        members = sorted(by[(solver, budget)], key=lambda g: (g.median("total_rays"), g.error))
        front, best = [], float("inf")
        for g in members:
            if g.error < best - 5e-5:  # lower at the table's four decimals, not a tie shown as one
                front.append(g)
                best = g.error
        def name(g):
            rays = f" at {count(g.key.rays)} rays" if several_rays and g.key.rays != "n/a" else ""
            return f"{label(g.key)}{rays} ({g.median('total_rays') / 1e6:.2f} M rays, {fmt(g.error)})"
        out.append(f"- **Cheapest for its error, {solver} at {budget} faces** (the error-against-rays front, cheapest "
                   f"first; for every setting not listed, a listed one has no more rays and a lower error): " + " → ".join(name(g) for g in front) + ".")
    return out


def rays_trend(groups):
    """hmc at several first-iteration ray counts: what do more rays buy at each budget?"""
    counts = sorted({int(key.rays) for key in groups if key.rays != "n/a"})
    if len(counts) < 2:
        return []
    series = {}
    for key, g in groups.items():
        if key.rays != "n/a":
            series.setdefault(key._replace(rays="n/a"), []).append(g)
    lower, items = 0, []
    for name in sorted(series, key=order):
        members = sorted(series[name], key=lambda g: int(g.key.rays))
        if len(members) < 2:
            continue
        first, last = members[0], members[-1]
        lower += last.error < first.error
        items.append(f"{label(name)} at {name.budget} faces {fmt(first.error)} → {fmt(last.error)} "
                     f"({last.median('total_rays') / first.median('total_rays'):.1f}× the rays)")
    return [f"- **More rays for hmc** ({' → '.join(count(str(c)) for c in counts)} in the first iteration): the median error "
            f"is lower with the most rays for {lower} of {len(items)} (oracle, samples, budget): " + "; ".join(items) + "."]


def tally(all_groups):
    """Over every (scene, solver, budget): which oracle has the lowest median, and MI against power."""
    wins = {}
    mi_better = power_better = tied = single = 0
    ray_ratios = []
    for groups in all_groups:
        for members in cells(groups).values():
            best = min(members, key=lambda g: g.error)
            wins[best.key.oracle] = wins.get(best.key.oracle, 0) + 1
            mi, power = best_of(members, "mi"), best_of(members, "power")
            if mi and power:
                change, separated = compare_pair(mi, power)
                ray_ratios.append(mi.median("total_rays") / power.median("total_rays"))
                if separated is None:
                    single += 1
                elif not separated:
                    tied += 1
                elif change < 0:
                    mi_better += 1
                else:
                    power_better += 1
    total = sum(wins.values())
    out = [f"Over all {total} (scene, solver, rays, budget) settings below, the lowest median Gouraud error is "
           + ", ".join(f"{oracle}'s in {n}" for oracle, n in sorted(wins.items(), key=lambda t: -t[1])) + ". "
           f"Best MI against best power: MI lower with the seed ranges apart in {mi_better}, power lower with the "
           f"ranges apart in {power_better}, ranges overlapping in {tied}"
           + (f", a single seed in {single}." if single else ".")
           + (f" That is at matched faces; best MI used {min(ray_ratios):.2f}× to {max(ray_ratios):.2f}× best power's rays"
              " (radiosity + oracle shadow rays), which the error-against-rays charts weigh." if ray_ratios else "")]
    return out


def images(images_dir, scene, relative_to):
    if not images_dir:
        return []
    folder = os.path.join(images_dir, scene)
    if not os.path.isdir(folder):
        return []
    files = sorted(f for f in os.listdir(folder) if f.endswith(".png"))
    rel = lambda f: os.path.relpath(os.path.join(folder, f), relative_to)
    out = []
    charts = [f for f in ("error_vs_rays.png", "stability.png") if f in files]
    if charts:
        out.append(" ".join(f"![{scene}: {f[:-4].replace('_', ' ')}]({rel(f)})" for f in charts))
        out.append("")
    others = [f for f in ("error_vs_faces.png", "error_vs_time.png", "faces_vs_eps.png") if f in files]
    if others:
        out.append("More charts: " + ", ".join(f"[{f[:-4].replace('_', ' ')}]({rel(f)})" for f in others) + ".")
        out.append("")
    renders = [f for f in files if f.startswith("render-")]
    if renders:
        out.append("Renders (`radmesh render`, wireframe over flat colours | Gouraud) of seed 1's meshes:")
        out.append("")
        for f in renders:
            name = f[len("render-"):-4]
            out.append(f"`{name}`:")
            out.append("")
            out.append(f"![{scene} {name}]({rel(f)})")
            out.append("")
    return out


def scene_section(rows, meta, groups, images_dir, relative_to):
    scene = rows[0]["scene"]
    machine = meta.get("machine", this_machine())
    ref = meta.get("reference", {})
    settings = meta.get("settings", {})
    seeds = sorted({r["seed"] for r in rows}, key=int)
    out = [f"### {TITLES.get(scene, scene)}", ""]
    ray_counts = sorted({int(r["rays_setting"]) for r in rows if r.get("rays_setting", "n/a") != "n/a"})
    out.append(f"Scene `{scene}`, {len(rows)} runs, seeds {', '.join(seeds)} (the same across oracles)"
               + (f"; hmc with {' or '.join(count(str(c)) for c in ray_counts)} radiosity rays in the first iteration" if ray_counts else "")
               + f". Machine: {machine['nproc']} cores, {machine['cpu']}."
               + (f" Comparison: {meta['seconds']:.0f} s wall" if "seconds" in meta else "")
               + (f" (reference {ref.get('probes')} probes × {ref.get('paths_per_probe')} paths, "
                  f"{ref.get('seconds', 0):.1f} s to compute{', cached' if ref.get('cached') else ''})." if ref else "."))
    out.append("")
    out.extend(table(groups))
    out.append("")
    noise = statistics.median(float(r["reference_noise"]) for r in rows)
    lowest = min(float(r["gouraud_rel_l2_luminance"]) for r in rows)
    out.append(f"Reference noise (same norm): {noise:.4f}, {noise / lowest:.2f} of the lowest error measured ({lowest:.4f})"
               + ("." if noise < lowest else " — **the reference noise is not below every error: rankings within it mean nothing**.")
               + " One reference serves every run, so its noise adds the same amount in quadrature to each error:"
               " in expectation it narrows the differences between runs but does not reorder them.")
    out.append("")
    out.extend(findings(groups))
    out.extend(budget_trend(groups))
    out.extend(rays_trend(groups))
    out.extend(cost_front(groups))
    out.append("")
    out.extend(images(images_dir, scene, relative_to))
    return out


def splice(readme, text):
    with open(readme) as f:
        lines = f.read().split("\n")
    try:
        begin = lines.index(BEGIN)
        end = lines.index(END)
    except ValueError:
        raise ValueError(f"{readme}: needs a line '{BEGIN}' and a later line '{END}'")
    if end < begin:
        raise ValueError(f"{readme}: '{END}' comes before '{BEGIN}'")
    new = lines[:begin + 1] + text + lines[end:]
    temporary = readme + ".tmp"
    with open(temporary, "w") as f:
        f.write("\n".join(new))
    os.replace(temporary, readme)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv", nargs="+", help="results.csv of a `radmesh compare` run")
    parser.add_argument("--readme", help="rewrite this file's text between the results markers")
    parser.add_argument("--images", help="directory holding SCENE/*.png (charts, renders) to show")
    parser.add_argument("--failures", action="append", default=[], help="a `radmesh failures` table (Markdown) to include")
    args = parser.parse_args(argv[1:])
    relative_to = os.path.dirname(os.path.abspath(args.readme)) if args.readme else os.getcwd()
    try:
        loaded = [load(path) for path in args.csv]
        failure_tables = []
        for path in args.failures:
            with open(path) as f:
                failure_tables.append(f.read().rstrip("\n").split("\n"))
    except (OSError, ValueError, KeyError) as e:
        print(f"results_section.py: {e}", file=sys.stderr)
        return 1
    text = ["", "<!-- Written by tools/results.sh (tools/results_section.py); do not edit by hand. -->", ""]
    text.extend(tally([groups for _, _, groups in loaded]))
    text.append("")
    text.append("Error: relative L2 of luminance against the path-traced reference (Gouraud = vertex-interpolated, "
                "what viewers show; regions: Gouraud error over the probes in penumbra, in bands along concave edges "
                "and on the open lit floor), median over seeds with [min–max]; time: the final solve at the ε found; "
                "hmc rays: hmc's radiosity rays in the first iteration (later iterations shoot the unshot power with "
                "proportionally fewer; gather shoots none); rays (M): all rays traced, radiosity + oracle shadow rays. "
                "Samples in brackets after an oracle: kernel samples per evaluation.")
    text.append("")
    for rows, meta, groups in loaded:
        text.extend(scene_section(rows, meta, groups, args.images, relative_to))
    if failure_tables:
        text.extend(["### Where methods fail, measured", "",
                     "The scenes and criteria are described under \"Where methods fail\" below; yes/no counts over seeds.", ""])
        for table in failure_tables:
            text.extend([table[0], ""] + table[1:] + [""])  # caption, blank line, the table
    if args.readme:
        try:
            splice(args.readme, text)
        except (OSError, ValueError) as e:
            print(f"results_section.py: {e}", file=sys.stderr)
            return 1
    else:
        print("\n".join(text))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
