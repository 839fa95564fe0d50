#!/usr/bin/python3
"""PNG plots for one experiments/run_all.sh result folder.

  /usr/bin/python3 experiments/scripts/plot_results.py RESULTS_DIR

Writes into RESULTS_DIR/plots/:
  sdf_error_vs_speed.png          value error (p95) against queries per second, per backend
  scaling_time_vs_frames.png      seconds per iteration against frames, per backend
  scaling_time_vs_terrain.png     seconds per iteration against terrain size, per backend
  nonheightfield_penetration.png  penetration depth per frame before and after, per backend
  footskate_foot_speed.png        per-frame foot speed of the example, before, parc and plant
Skips a plot whose program has no results, and skips everything (exit 0, with a message)
when matplotlib is missing: use Debian's /usr/bin/python3, which has it.
"""
import json
import math
import os
import sys


def load(results_dir, program):
    path = os.path.join(results_dir, program, "results.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def rows(results, table):
    """Rows of a table as dicts; None when absent."""
    if not results or table not in results.get("tables", {}):
        return None
    t = results["tables"][table]
    return [dict(zip(t["columns"], r)) for r in t["rows"]]


def number(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return math.nan
    return v


def backend_label(r):
    voxel = number(r.get("voxel_size"))
    if r["backend"] in ("vdb", "vdb-coarse") and voxel > 0:
        return f"{r['backend']} {voxel:g} m"
    return r["backend"]


def plot_sdf(plt, results_dir, out_dir):
    data = rows(load(results_dir, "compare_sdf_backends"), "backends")
    if not data:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), squeeze=False)
    kinds = [("heightfield", "heightfield terrains"), ("mesh", "mesh terrains")]
    markers = "osd^v<>ph*"
    # One colour per backend across both panels.
    colours = {label: f"C{i % 10}" for i, label in enumerate(sorted({backend_label(r)
                                                                      for r in data}))}
    for ax, (kind, title) in zip(axes[0], kinds):
        subset = [r for r in data if r.get("kind") == kind]
        labels = sorted({backend_label(r) for r in subset})
        terrains = sorted({r["terrain"] for r in subset})
        for label in labels:
            pts = [r for r in subset if backend_label(r) == label]
            for r in pts:
                m = markers[terrains.index(r["terrain"]) % len(markers)]
                err = max(number(r["value_err_p95"]), 1e-12)
                ax.scatter(number(r["qps_1t"]), err, marker=m, color=colours[label])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("queries per second, 1 thread (value + gradient)")
        ax.set_ylabel("|phi - phi_exact|, 95th percentile (m)")
        ax.set_title(f"{title}\nmarkers: " + ", ".join(
            f"{markers[j % len(markers)]}={t}" for j, t in enumerate(terrains)), fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        if labels:  # colour = backend (the marker is the terrain, so the key uses a plain dot)
            ax.legend(handles=[ax.scatter([], [], marker="o", color=colours[label], label=label)
                               for label in labels], fontsize=8)
    fig.suptitle("SDF backends: error versus speed (points 0-1 m from the surface and inside; "
                 "exact backends have error ~0, drawn at 1e-12)", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out_dir, "sdf_error_vs_speed.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_lines(plt, data, x_key, x_label, title, path, group_keys=("backend",),
               y_key="sec_per_iter"):
    groups = {}
    for r in data:
        key = tuple(str(r.get(k)) for k in group_keys)
        groups.setdefault(key, []).append(r)
    fig, ax = plt.subplots(figsize=(7, 5))
    for i, (key, pts) in enumerate(sorted(groups.items())):
        pts = sorted(pts, key=lambda r: number(r[x_key]))
        threads = pts[0].get("threads")
        style = "--" if str(threads) == "2" else "-"
        ax.plot([number(r[x_key]) for r in pts], [number(r[y_key]) for r in pts], style,
                marker="o", color=f"C{i % 10}",
                label=", ".join(f"{k} {v}" if k == "threads" else v
                                for k, v in zip(group_keys, key)))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(x_label)
    ax.set_ylabel("seconds per iteration")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_scaling(plt, results_dir, out_dir):
    results = load(results_dir, "scaling")
    made = []
    frames = rows(results, "frames")
    if frames:
        made.append(plot_lines(plt, frames, "frames", "frames",
                               "Cost per iteration versus motion length",
                               os.path.join(out_dir, "scaling_time_vs_frames.png"),
                               group_keys=("backend", "threads")))
    terrain = rows(results, "terrain_size")
    if terrain:
        made.append(plot_lines(plt, terrain, "terrain_size",
                               "terrain size (heightfield cells, or mesh triangles)",
                               "Cost per iteration versus terrain size",
                               os.path.join(out_dir, "scaling_time_vs_terrain.png"),
                               group_keys=("backend",)))
    return made


def plot_penetration(plt, results_dir, out_dir):
    data = rows(load(results_dir, "nonheightfield_terrain"), "per_frame")
    if not data:
        return None
    terrains = list(dict.fromkeys(r["terrain"] for r in data))  # in the program's order
    has_gap = "contact_gap_after" in data[0]
    columns = [("penetration", "deepest penetration (m)")]
    if has_gap:
        columns.append(("contact_gap", "contact gap of bodies in contact (m)"))
    fig, axes = plt.subplots(len(terrains), len(columns),
                             figsize=(7 * len(columns), 3.0 * len(terrains)), squeeze=False)
    for row, terrain in enumerate(terrains):
        subset = [r for r in data if r["terrain"] == terrain]
        backends = list(dict.fromkeys(r["backend"] for r in subset))
        for col, (key, label) in enumerate(columns):
            ax = axes[row][col]
            first = sorted([r for r in subset if r["backend"] == backends[0]],
                           key=lambda r: number(r["frame"]))
            ax.plot([number(r["frame"]) for r in first],
                    [number(r[key + "_before"]) for r in first], "k--", label="before")
            for i, b in enumerate(backends):
                pts = sorted([r for r in subset if r["backend"] == b],
                             key=lambda r: number(r["frame"]))
                ax.plot([number(r["frame"]) for r in pts], [number(r[key + "_after"]) for r in pts],
                        color=f"C{i}", label=f"after, optimized with {b}")
            ax.set_title(f"{terrain}: {label}, judged on the true mesh", fontsize=10)
            ax.set_xlabel("frame")
            ax.set_ylabel(label.split(" (")[0] + " (m)")
            ax.grid(True, alpha=0.3)
            if row == 0:
                ax.legend(fontsize=7)
    fig.tight_layout()
    path = os.path.join(out_dir, "nonheightfield_penetration.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_foot_speed(plt, results_dir, out_dir):
    data = rows(load(results_dir, "footskate"), "foot_speed")
    if not data:
        return None
    feet = list(dict.fromkeys(r["foot"] for r in data))
    fig, axes = plt.subplots(len(feet), 1, figsize=(12, 3.2 * len(feet)), squeeze=False)
    for row, foot in enumerate(feet):
        ax = axes[row][0]
        pts = sorted([r for r in data if r["foot"] == foot], key=lambda r: number(r["frame"]))
        frames = [number(r["frame"]) for r in pts]
        # Shade the frame pairs labelled in contact: there the speed should be 0.
        for r in pts:
            if number(r["in_contact"]) > 0:
                f = number(r["frame"])
                ax.axvspan(f, f + 1, color="0.9", lw=0)
        ax.plot(frames, [number(r["source"]) for r in pts], "k--", lw=1, label="before (input)")
        ax.plot(frames, [number(r["parc"]) for r in pts], color="C1", label="after, parc")
        ax.plot(frames, [number(r["plant"]) for r in pts], color="C0", label="after, plant")
        ax.set_yscale("symlog", linthresh=0.01)
        ax.set_title(f"{foot}: horizontal speed of its contact points (grey: labelled contact)",
                     fontsize=10)
        ax.set_xlabel("frame")
        ax.set_ylabel("m/s")
        ax.grid(True, alpha=0.3)
        if row == 0:
            ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, "footskate_foot_speed.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    results_dir = sys.argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_results.py: matplotlib is missing; no plots made "
              "(run with Debian's /usr/bin/python3, package python3-matplotlib)")
        return 0
    out_dir = os.path.join(results_dir, "plots")
    os.makedirs(out_dir, exist_ok=True)
    made = []
    for plot in (plot_sdf, plot_scaling, plot_penetration, plot_foot_speed):
        result = plot(plt, results_dir, out_dir)
        made += result if isinstance(result, list) else [result]
    made = [m for m in made if m]
    for m in made:
        print(f"plot: {m}")
    if not made:
        print("plot_results.py: no results to plot in " + results_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
