"""paths_<family>.png of an `lcform compare` folder: on each saved seed's
world, every method's leader path, its formation (every robot's footprint,
joined to the leader) every SNAPSHOT_EVERY seconds, a red cross where a
robot first collided and a square where a stuck or timed-out run ended."""

import math
import os

import matplotlib.pyplot as plt

from . import formations, readers, world
from .output import save
from .runs import mark_collision
from .stats import colours

SNAPSHOT_EVERY = 8.0       # [s] formation snapshots in the path overlays
WORLD_LABELS = {"obstacle", "target", "arrival radius"}   # plain in every panel: not in the legend


def fig_family_paths(paths_dir, rows, methods, families, out, fmt):
    colour = colours(methods)
    by_key = {(r["family"], r["seed_index"], r["method"]): r for r in rows}
    for fam in families:
        worlds = readers.saved_worlds(paths_dir, fam)
        if not worlds:
            continue
        fig, axes = plt.subplots(1, len(worlds), figsize=(4.6 * len(worlds), 3.9), squeeze=False)
        marked = set()
        for ax, (seed, wpath) in zip(axes[0], worlds):
            w = readers.read_compare_world(wpath)
            world.draw_world(ax, w, circles=False, labels=False, target_size=10)
            paths = []
            for m in methods:
                p = os.path.join(paths_dir, "%s_%s_%s.csv" % (fam, seed, m))
                robots = readers.read_compare_path(p, w) if os.path.isfile(p) else []
                if robots:
                    lead = robots[0]
                    ax.plot(lead["x"], lead["y"], color=colour[m], linewidth=1.3, label=m, zorder=5)
                    paths += [(r["x"], r["y"]) for r in robots]
                    t = lead["t"]
                    names = [r["name"] for r in robots]
                    formations.draw_snapshots(ax, robots, formations.every(t[0], t[-1], SNAPSHOT_EVERY),
                                              formations.star_pairs(names), {n: colour[m] for n in names},
                                              link_colour=colour[m], stamps=False, zorder=4, label=None)
                row = by_key.get((fam, seed, m))
                if row is None:
                    continue
                cx, cy = readers.number(row["first_collision_x_m"]), readers.number(row["first_collision_y_m"])
                if math.isfinite(cx) and math.isfinite(cy):
                    mark_collision(ax, [cx], [cy], label=None if "collision" in marked else "first collision")
                    marked.add("collision")
                ex, ey = readers.number(row["end_x_m"]), readers.number(row["end_y_m"])
                if row["status"] in ("stuck", "timeout") and math.isfinite(ex) and math.isfinite(ey):
                    ax.plot([ex], [ey], "s", mfc="none", mec=colour[m], ms=8, mew=1.8, zorder=7,
                            label=None if row["status"] in marked else row["status"] + " (end)")
                    marked.add(row["status"])
            pad = 2.0 * max([r["radius"] for r in w["robots"]] or [readers.DEFAULT_RADIUS])
            world.fit_axes(ax, world.fitted_limits(w, paths, pad=pad))
            title = "%s, seed %s" % (fam, seed)
            if not w["valid"]:
                title += " (world_invalid)"
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.grid(alpha=0.3)
            ax.ticklabel_format(useOffset=False)
        handles, labels = [], []
        for ax in axes[0]:
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if lab not in labels and lab not in WORLD_LABELS:
                    handles.append(h)
                    labels.append(lab)
        axes[0][0].legend(handles, labels, fontsize=7)
        fig.tight_layout()
        save(fig, out, "paths_%s.png" % fam, fmt, tight=True)
