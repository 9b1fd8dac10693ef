#!/usr/bin/python3
"""Plots of one `lcform compare` output folder.

Usage:
    /usr/bin/python3 experiments/plot/plot_compare.py DIR [--out FIG_DIR] [--format png|pdf|svg]

Reads DIR/results.csv and DIR/paths/ and writes into FIG_DIR (default DIR),
in the given format (default png):

    success_rates.png         success rate per family and method over the
                              seeds with a possible world, with the Wilson
                              95% interval as error bars
    box_path_length.png       leader path length [m] of the reached episodes
    box_time_to_target.png    time to target [s] of the reached episodes
    box_min_clearance.png     minimum obstacle clearance [m] of every episode that ran
    box_formation_error.png   maximum formation (distance) error [mm]
    box_danger_time.png       share of time in the danger zone
    box_rms_jerk.png          RMS jerk of the leader [m/s^3]
    paths_<family>.png        the methods' leader paths on the first saved
                              seeds of each family, with the obstacles, the
                              formation (every robot's footprint) every few
                              seconds, and markers where a robot first
                              collided and where a stuck or timed-out run ended

Every box shows its n under it. world_invalid episodes are left out.

Only the Python standard library, numpy and matplotlib (Agg) are used, so it
runs with Debian 12's /usr/bin/python3 + python3-matplotlib + python3-numpy.
Exit status: 0 on success, 2 when an input file is missing or malformed.
"""

import argparse
import csv
import glob
import json
import math
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

DPI = 150
FORMAT = "png"
Z95 = 1.959963984540054
REQUIRED = ["method", "family", "seed_index", "status", "reached", "path_length_m",
            "time_to_target_s", "min_obstacle_clearance_m", "max_formation_error_mm",
            "danger_time_share", "rms_jerk_m_per_s3", "first_collision_x_m",
            "first_collision_y_m", "end_x_m", "end_y_m"]
SNAPSHOT_EVERY = 8.0       # [s] formation snapshots in the path overlays


def save(fig, out, name):
    fig.savefig(os.path.join(out, os.path.splitext(name)[0] + "." + FORMAT), dpi=DPI, format=FORMAT)
    plt.close(fig)


class InputError(Exception):
    """An input file is missing or malformed; the message names the file."""


def read_results(path):
    """results.csv as a list of dicts, with the columns the plots need checked."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: missing (run `lcform compare` first)")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(f"{path}: missing columns {', '.join(missing)}")
        rows = list(reader)
    if not rows:
        raise InputError(f"{path}: no episodes")
    return rows


def valid(rows):
    """The episodes with a possible world (world_invalid ones are in no denominator)."""
    return [r for r in rows if r["status"] != "world_invalid"]


def number(text):
    """A CSV cell as a float; NaN when empty."""
    try:
        return float(text) if text != "" else math.nan
    except ValueError:
        return math.nan


def ordered(values):
    """Unique values in first-seen order (the suite's order)."""
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def wilson(k, n):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    z2 = Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def colours(methods):
    cmap = plt.get_cmap("tab10")
    return {m: cmap(i % 10) for i, m in enumerate(methods)}


def plot_success(rows, methods, families, out):
    colour = colours(methods)
    fig, ax = plt.subplots(figsize=(1.8 + 1.4 * len(families), 4))
    width = 0.8 / len(methods)
    x = np.arange(len(families))
    for i, m in enumerate(methods):
        rates, low, high = [], [], []
        for fam in families:
            cell = [r for r in valid(rows) if r["method"] == m and r["family"] == fam]
            k = sum(1 for r in cell if r["reached"] == "1")
            n = len(cell)
            lo, hi = wilson(k, n)
            rate = k / n if n else 0.0  # no possible world: an empty bar
            rates.append(rate)
            # Rounding may put the rate a hair outside its interval.
            low.append(max(0.0, rate - lo) if n else 0.0)
            high.append(max(0.0, hi - rate) if n else 0.0)
        ax.bar(x + (i - (len(methods) - 1) / 2) * width, rates, width, yerr=[low, high], capsize=3,
               color=colour[m], label=m)
    ax.set_xticks(x)
    ax.set_xticklabels(families)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (Wilson 95% interval)")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out, "success_rates.png")


def plot_box(rows, methods, families, column, reached_only, ylabel, name, out):
    colour = colours(methods)
    fig, ax = plt.subplots(figsize=(1.8 + 1.4 * len(families), 4.3))
    width = 0.8 / len(methods)
    label_size = max(5.0, min(8.0, 40.0 / (len(methods) * len(families))))
    for i, m in enumerate(methods):
        data, positions, counts = [], [], []
        for j, fam in enumerate(families):
            vals = [number(r[column]) for r in valid(rows) if r["method"] == m and r["family"] == fam
                    and (r["reached"] == "1" or not reached_only)]
            vals = [v for v in vals if math.isfinite(v)]
            pos = j + (i - (len(methods) - 1) / 2) * width
            counts.append((pos, len(vals)))
            if vals:
                data.append(vals)
                positions.append(pos)
        if data:
            bp = ax.boxplot(data, positions=positions, widths=width * 0.85, patch_artist=True,
                            manage_ticks=False, flierprops={"markersize": 3})
            for patch in bp["boxes"]:
                patch.set_facecolor(colour[m])
                patch.set_alpha(0.6)
        # n under every box, rotated so that neighbours never overprint.
        for pos, n in counts:
            ax.text(pos, 0.01, "n=%d" % n, transform=ax.get_xaxis_transform(), rotation=90,
                    ha="center", va="bottom", fontsize=label_size, color="0.25")
        ax.plot([], [], color=colour[m], linewidth=6, alpha=0.6, label=m)
    ax.set_xticks(range(len(families)))
    ax.set_xticklabels(families)
    ax.set_xlim(-0.5, len(families) - 0.5)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo - 0.12 * (hi - lo), hi)  # room for the n labels
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out, name)


def read_world(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: {e}")


def read_path(path):
    """{robot: (t, x, y)} from paths/<family>_<seed>_<method>.csv."""
    robots = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if not {"t", "robot", "x", "y"} <= set(reader.fieldnames or []):
            raise InputError(f"{path}: needs columns t,robot,x,y")
        for r in reader:
            t, x, y = robots.setdefault(int(r["robot"]), ([], [], []))
            t.append(float(r["t"]))
            x.append(float(r["x"]))
            y.append(float(r["y"]))
    return robots


def draw_world(ax, world):
    for o in world.get("obstacles", []):
        if o["type"] == "circle":
            ax.add_patch(Circle(o["center"], o["radius"], color="0.55"))
        else:
            ax.add_patch(Polygon(o["points"], closed=True, color="0.55"))
    sx, sy = world["start"][0], world["start"][1]
    tx, ty = world["target"]
    ax.plot([sx], [sy], "ko", markersize=4)
    ax.plot([tx], [ty], "k*", markersize=9)


def draw_formation(ax, robots, radii, colour):
    """Every robot's footprint every SNAPSHOT_EVERY seconds, joined to the leader."""
    if 0 not in robots:
        return
    t0 = robots[0][0]
    if not t0:
        return
    times = np.arange(t0[0], t0[-1] + 1e-9, SNAPSHOT_EVERY)
    for ts in times:
        pos = {}
        for k, (t, x, y) in robots.items():
            if not t:
                continue
            i = int(np.argmin(np.abs(np.asarray(t) - ts)))
            pos[k] = (x[i], y[i])
        for k, (x, y) in pos.items():
            r = radii[k] if k < len(radii) else 0.05
            ax.add_patch(Circle((x, y), r, facecolor=colour, edgecolor=colour, alpha=0.35, lw=0.6, zorder=4))
            if k != 0:
                ax.plot([pos[0][0], x], [pos[0][1], y], color=colour, lw=0.5, alpha=0.6, zorder=4)


def plot_paths(paths_dir, rows, methods, families, out):
    colour = colours(methods)
    by_key = {(r["family"], r["seed_index"], r["method"]): r for r in rows}
    for fam in families:
        worlds = sorted(glob.glob(os.path.join(paths_dir, glob.escape(fam) + "_*.world.json")),
                        key=lambda p: int(re.search(r"_(\d+)\.world\.json$", p).group(1)))
        if not worlds:
            continue
        fig, axes = plt.subplots(1, len(worlds), figsize=(4.6 * len(worlds), 3.9), squeeze=False)
        marked = set()
        for ax, wpath in zip(axes[0], worlds):
            seed = re.search(r"_(\d+)\.world\.json$", wpath).group(1)
            world = read_world(wpath)
            draw_world(ax, world)
            radii = [r.get("radius", 0.05) for r in world.get("robots", [])]
            for m in methods:
                p = os.path.join(paths_dir, f"{fam}_{seed}_{m}.csv")
                if os.path.isfile(p):
                    robots = read_path(p)
                    if 0 in robots:
                        ax.plot(robots[0][1], robots[0][2], color=colour[m], linewidth=1.3, label=m, zorder=5)
                    draw_formation(ax, robots, radii, colour[m])
                row = by_key.get((fam, seed, m))
                if row is None:
                    continue
                cx, cy = number(row["first_collision_x_m"]), number(row["first_collision_y_m"])
                if math.isfinite(cx) and math.isfinite(cy):
                    ax.plot([cx], [cy], "x", color="red", ms=9, mew=2.0, zorder=7,
                            label=None if "collision" in marked else "first collision")
                    marked.add("collision")
                ex, ey = number(row["end_x_m"]), number(row["end_y_m"])
                if row["status"] in ("stuck", "timeout") and math.isfinite(ex) and math.isfinite(ey):
                    ax.plot([ex], [ey], "s", mfc="none", mec=colour[m], ms=8, mew=1.8, zorder=7,
                            label=None if row["status"] in marked else row["status"] + " (end)")
                    marked.add(row["status"])
            title = f"{fam}, seed {seed}"
            if not world.get("valid", True):
                title += " (world_invalid)"
            ax.set_title(title, fontsize=9)
            ax.set_aspect("equal")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.grid(alpha=0.3)
            ax.ticklabel_format(useOffset=False)
        handles, labels = [], []
        for ax in axes[0]:
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if lab not in labels:
                    handles.append(h)
                    labels.append(lab)
        axes[0][0].legend(handles, labels, fontsize=7)
        fig.tight_layout()
        save(fig, out, f"paths_{fam}.png")


def main():
    global FORMAT
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="an `lcform compare` output folder")
    parser.add_argument("--out", help="where to write the figures (default: DIR)")
    parser.add_argument("--format", default="png", choices=("png", "pdf", "svg"), help="figure format")
    args = parser.parse_args()
    FORMAT = args.format
    out = args.out or args.dir
    try:
        rows = read_results(os.path.join(args.dir, "results.csv"))
        methods = ordered(r["method"] for r in rows)
        families = ordered(r["family"] for r in rows)
        os.makedirs(out, exist_ok=True)
        plot_success(rows, methods, families, out)
        plot_box(rows, methods, families, "path_length_m", True, "leader path length [m] (reached)",
                 "box_path_length.png", out)
        plot_box(rows, methods, families, "time_to_target_s", True, "time to target [s] (reached)",
                 "box_time_to_target.png", out)
        plot_box(rows, methods, families, "min_obstacle_clearance_m", False, "min obstacle clearance [m]",
                 "box_min_clearance.png", out)
        plot_box(rows, methods, families, "max_formation_error_mm", False, "max formation error [mm]",
                 "box_formation_error.png", out)
        plot_box(rows, methods, families, "danger_time_share", False, "share of time in the danger zone",
                 "box_danger_time.png", out)
        plot_box(rows, methods, families, "rms_jerk_m_per_s3", False, "RMS jerk of the leader [m/s$^3$]",
                 "box_rms_jerk.png", out)
        plot_paths(os.path.join(args.dir, "paths"), rows, methods, families, out)
    except InputError as e:
        print(f"plot_compare.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
