#!/usr/bin/python3
"""Charts of a `radmesh compare` run, drawn from its results.csv (matplotlib, Agg backend).

usage: /usr/bin/python3 tools/charts.py DIR/results.csv OUTDIR

Writes (atomically: a temporary file renamed into place) OUTDIR/
  error_vs_time.png   Gouraud error against the run's whole wall time (every stage: solve, face-budget trials, display pass, output)
  error_vs_faces.png  Gouraud error against leaf faces
  error_vs_rays.png   Gouraud error against total rays (radiosity, oracle, face-budget trials, display-pass gather)
  stability.png       Gouraud error per budget for 4 vs 10 samples: median over seeds, IQR whiskers
  faces_vs_eps.png    faces against the eps the search found
One marker set per (solver, oracle, samples[, rays when hmc ran at several ray counts]). Exit codes: 0 ok, 1 bad input, 3 no matplotlib.
"""
import csv
import os
import sys


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no runs")
    for r in rows:
        for key in ("eps", "faces", "budget", "total_rays", "seconds_total", "gouraud_rel_l2_luminance",
                    "flat_rel_l2_luminance", "reference_noise"):
            r[key] = float(r[key])
    return rows


def series_key(r, several_rays=False):
    samples = "" if r["samples"] == "n/a" else f", {r['samples']} samples"
    rays = f", {int(r['rays_setting']):,} rays" if several_rays and r["rays_setting"] != "n/a" else ""
    return f"{r['solver']} {r['oracle']}{samples}{rays}"


def series_order(r):
    """Sort key: solver, oracle, samples numerically (power's "n/a" first), then rays."""
    return (r["solver"], r["oracle"], 0 if r["samples"] == "n/a" else int(r["samples"]),
            0 if r["rays_setting"] == "n/a" else int(r["rays_setting"]))


def quartiles(values):
    v = sorted(values)
    def q(p):
        # linear interpolation between order statistics (numpy's default)
        x = p * (len(v) - 1)
        lo = int(x)
        hi = min(lo + 1, len(v) - 1)
        return v[lo] + (v[hi] - v[lo]) * (x - lo)
    return q(0.25), q(0.5), q(0.75)


def save(fig, outdir, name):
    target = os.path.join(outdir, name)
    temporary = os.path.join(outdir, f".{name}.tmp.png")
    fig.savefig(temporary, dpi=110, bbox_inches="tight")
    os.replace(temporary, target)


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 1
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("charts.py: matplotlib is missing (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return 3
    try:
        rows = load(argv[1])
    except (OSError, ValueError, KeyError) as e:
        print(f"charts.py: {e}", file=sys.stderr)
        return 1
    outdir = argv[2]
    os.makedirs(outdir, exist_ok=True)
    scene = rows[0]["scene"]
    # hmc runs at several first-iteration ray counts (compare --rays a,b) are separate series:
    # the same colour per (oracle, samples), another marker per ray count.
    ray_counts = sorted({int(r["rays_setting"]) for r in rows if r["rays_setting"] != "n/a"})
    several = len(ray_counts) > 1
    for r in rows:
        r["series"] = series_key(r, several)
    keys = [r["series"] for r in sorted(rows, key=series_order)]
    keys = list(dict.fromkeys(keys))  # unique, in order
    # Colour and marker by (oracle, samples); filled for hmc, hollow (and hatched bars) for gather.
    markers = "osD^vP*Xh"
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    kinds = list(dict.fromkeys((r["oracle"], r["samples"]) for r in sorted(rows, key=series_order)))
    solver_of = {r["series"]: r["solver"] for r in rows}
    kind_of = {r["series"]: (r["oracle"], r["samples"]) for r in rows}
    rays_of = {r["series"]: r["rays_setting"] for r in rows}

    def look(k):
        i = kinds.index(kind_of[k])
        colour = colours[i % len(colours)]
        hollow = solver_of[k] != "hmc"
        shift = ray_counts.index(int(rays_of[k])) if several and rays_of[k] != "n/a" else 0
        return dict(marker=markers[(i + 3 * shift) % len(markers)], color=colour, markerfacecolor="none" if hollow else colour)
    noise = sorted(r["reference_noise"] for r in rows)[len(rows) // 2]

    def scatter(xkey, xlabel, name, logx):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for k in keys:
            pts = [r for r in rows if r["series"] == k]
            ax.plot([r[xkey] for r in pts], [r["gouraud_rel_l2_luminance"] for r in pts], label=k,
                    alpha=0.8, linestyle="none", **look(k))
        ax.axhline(noise, color="grey", linestyle=":", linewidth=1, label="reference noise")
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("Gouraud rel. L2 error of luminance")
        ax.set_title(f"{scene}: error against {xlabel.split(' (')[0]}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
        save(fig, outdir, name)
        plt.close(fig)

    scatter("seconds_total", "time (s, whole run: every stage)", "error_vs_time.png", True)
    scatter("faces", "faces (leaves)", "error_vs_faces.png", True)
    scatter("total_rays", "total rays (solve, oracle, trials, display-pass gather)", "error_vs_rays.png", True)

    # Stability: per budget, per oracle (and samples), median and IQR over seeds.
    budgets = sorted({r["budget"] for r in rows})
    fig, ax = plt.subplots(figsize=(min(16.0, max(7.0, 2.0 + 0.3 * len(keys) * len(budgets))), 4.5))
    width = 0.8 / max(1, len(keys))
    for i, k in enumerate(keys):
        xs, med, lo, hi = [], [], [], []
        for j, b in enumerate(budgets):
            values = [r["gouraud_rel_l2_luminance"] for r in rows if r["series"] == k and r["budget"] == b]
            if not values:
                continue
            q1, q2, q3 = quartiles(values)
            xs.append(j + (i - (len(keys) - 1) / 2) * width)
            med.append(q2)
            lo.append(q2 - q1)
            hi.append(q3 - q2)
        ax.bar(xs, med, width * 0.9, yerr=[lo, hi], capsize=3, label=k, color=look(k)["color"],
               hatch="//" if solver_of[k] != "hmc" else None, edgecolor="white" if solver_of[k] != "hmc" else None)
    ax.set_xticks(range(len(budgets)))
    ax.set_xticklabels([f"{int(b)} faces" for b in budgets])
    ax.set_ylabel("Gouraud rel. L2 error (median, IQR over seeds)")
    ax.set_title(f"{scene}: stability at matched faces ({len({r['seed'] for r in rows})} seeds)")
    ax.axhline(noise, color="grey", linestyle=":", linewidth=1, label="reference noise")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    save(fig, outdir, "stability.png")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k in keys:
        pts = [r for r in rows if r["series"] == k]
        ax.plot([r["eps"] for r in pts], [r["faces"] for r in pts], label=k, alpha=0.8, linestyle="none", **look(k))
    for b in budgets:
        ax.axhline(b, color="grey", linestyle=":", linewidth=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("eps found by the face-budget search")
    ax.set_ylabel("faces (leaves)")
    ax.set_title(f"{scene}: faces against eps (dotted: budgets)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    save(fig, outdir, "faces_vs_eps.png")
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
