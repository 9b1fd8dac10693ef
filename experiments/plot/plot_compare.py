#!/usr/bin/python3
"""Plots of one `lcform compare` output folder.

Usage:
    /usr/bin/python3 experiments/plot/plot_compare.py DIR [--out FIG_DIR]

Reads DIR/results.csv and DIR/paths/ and writes into FIG_DIR (default DIR):

    success_rates.png         success rate per family and method, with the
                              Wilson 95% interval as error bars
    box_path_length.png       leader path length [m] of the reached episodes
    box_min_clearance.png     minimum obstacle clearance [m] of every episode
    box_formation_error.png   maximum formation (distance) error [m]
    paths_<family>.png        the methods' leader paths overlaid on the first
                              saved seeds of each family, with the obstacles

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
Z95 = 1.959963984540054
REQUIRED = ["method", "family", "seed_index", "status", "reached", "path_length_m",
            "min_obstacle_clearance_m", "max_formation_error_m"]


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
            cell = [r for r in rows if r["method"] == m and r["family"] == fam]
            k = sum(1 for r in cell if r["reached"] == "1")
            n = len(cell)
            lo, hi = wilson(k, n)
            rate = k / n if n else 0.0
            rates.append(rate)
            low.append(rate - lo)
            high.append(hi - rate)
        ax.bar(x + (i - (len(methods) - 1) / 2) * width, rates, width, yerr=[low, high], capsize=3,
               color=colour[m], label=m)
    ax.set_xticks(x)
    ax.set_xticklabels(families)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (Wilson 95% interval)")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "success_rates.png"), dpi=DPI)
    plt.close(fig)


def plot_box(rows, methods, families, column, reached_only, ylabel, name, out):
    colour = colours(methods)
    fig, ax = plt.subplots(figsize=(1.8 + 1.4 * len(families), 4))
    width = 0.8 / len(methods)
    for i, m in enumerate(methods):
        data, positions = [], []
        for j, fam in enumerate(families):
            vals = [number(r[column]) for r in rows if r["method"] == m and r["family"] == fam
                    and (r["reached"] == "1" or not reached_only)]
            vals = [v for v in vals if math.isfinite(v)]
            if vals:
                data.append(vals)
                positions.append(j + (i - (len(methods) - 1) / 2) * width)
        if data:
            bp = ax.boxplot(data, positions=positions, widths=width * 0.85, patch_artist=True,
                            manage_ticks=False, flierprops={"markersize": 3})
            for patch in bp["boxes"]:
                patch.set_facecolor(colour[m])
                patch.set_alpha(0.6)
        ax.plot([], [], color=colour[m], linewidth=6, alpha=0.6, label=m)
    ax.set_xticks(range(len(families)))
    ax.set_xticklabels(families)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=DPI)
    plt.close(fig)


def read_world(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: {e}")


def read_leader_path(path):
    """x, y of robot 0 from paths/<family>_<seed>_<method>.csv."""
    xs, ys = [], []
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if not {"robot", "x", "y"} <= set(reader.fieldnames or []):
            raise InputError(f"{path}: needs columns t,robot,x,y")
        for r in reader:
            if r["robot"] == "0":
                xs.append(float(r["x"]))
                ys.append(float(r["y"]))
    return xs, ys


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


def plot_paths(paths_dir, methods, families, out):
    colour = colours(methods)
    for fam in families:
        worlds = sorted(glob.glob(os.path.join(paths_dir, glob.escape(fam) + "_*.world.json")),
                        key=lambda p: int(re.search(r"_(\d+)\.world\.json$", p).group(1)))
        if not worlds:
            continue
        fig, axes = plt.subplots(1, len(worlds), figsize=(4.2 * len(worlds), 3.6), squeeze=False)
        for ax, wpath in zip(axes[0], worlds):
            seed = re.search(r"_(\d+)\.world\.json$", wpath).group(1)
            draw_world(ax, read_world(wpath))
            for m in methods:
                p = os.path.join(paths_dir, f"{fam}_{seed}_{m}.csv")
                if os.path.isfile(p):
                    xs, ys = read_leader_path(p)
                    ax.plot(xs, ys, color=colour[m], linewidth=1.3, label=m)
            ax.set_title(f"{fam}, seed {seed}", fontsize=9)
            ax.set_aspect("equal")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.grid(alpha=0.3)
            ax.ticklabel_format(useOffset=False)
        axes[0][0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"paths_{fam}.png"), dpi=DPI)
        plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="an `lcform compare` output folder")
    parser.add_argument("--out", help="where to write the PNGs (default: DIR)")
    args = parser.parse_args()
    out = args.out or args.dir
    try:
        rows = read_results(os.path.join(args.dir, "results.csv"))
        methods = ordered(r["method"] for r in rows)
        families = ordered(r["family"] for r in rows)
        os.makedirs(out, exist_ok=True)
        plot_success(rows, methods, families, out)
        plot_box(rows, methods, families, "path_length_m", True, "leader path length [m] (reached)",
                 "box_path_length.png", out)
        plot_box(rows, methods, families, "min_obstacle_clearance_m", False, "min obstacle clearance [m]",
                 "box_min_clearance.png", out)
        plot_box(rows, methods, families, "max_formation_error_m", False, "max formation error [m]",
                 "box_formation_error.png", out)
        plot_paths(os.path.join(args.dir, "paths"), methods, families, out)
    except InputError as e:
        print(f"plot_compare.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
