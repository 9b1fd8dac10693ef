"""Robots' paths, start poses, first collisions and reference paths, as
readers.run_robots / read_compare_path give them."""

import math

import numpy as np

from .output import colour_cycle
from .readers import run_robots, team_rows

MAX_POINTS = 2000          # per plotted line


def sub(n, max_points=MAX_POINTS):
    """Indices that subsample n points to at most max_points (keeps ends)."""
    if n <= max_points:
        return slice(None)
    return np.unique(np.linspace(0, n - 1, max_points).round().astype(int))


def robot_label(name, leader_name):
    return "%s (leader)" % name if name == leader_name else name


def robot_colours(robots):
    """{robot name: colour}, the default cycle in the robots' order."""
    colours = colour_cycle()
    return {r["name"]: colours[i % len(colours)] for i, r in enumerate(robots)}


def path_extents(robots, leader=None):
    """(xs, ys) of every robot path and reference path, for the axes fit."""
    out = [(r["x"], r["y"]) for r in robots]
    if leader is not None and leader["_n"] > 0:
        out.append((leader["x_r"], leader["y_r"]))
    return out


def draw_robot_paths(ax, robots, colour, leader_name, start_poses=True):
    """Each robot's path (the leader's bold) and, with start_poses, its
    start position (circle) and heading (arrow)."""
    for r in robots:
        n, x, y = r["name"], r["x"], r["y"]
        s = sub(len(x))
        bold = n == leader_name
        ax.plot(x[s], y[s], color=colour[n], lw=2.4 if bold else 1.2, zorder=4 if bold else 3,
                label=robot_label(n, leader_name))
        if not start_poses or len(x) == 0:
            continue
        ax.plot([x[0]], [y[0]], marker="o", ms=6, mfc="none", mec=colour[n], mew=1.5, zorder=5)
        if r.get("theta") is not None:
            th, rad = r["theta"][0], r["radius"]
            ax.annotate("", xy=(x[0] + 2.5 * rad * math.cos(th), y[0] + 2.5 * rad * math.sin(th)),
                        xytext=(x[0], y[0]), arrowprops=dict(arrowstyle="->", color=colour[n], lw=1.3), zorder=5)
    if start_poses:
        ax.plot([], [], marker="o", ms=6, mfc="none", mec="k", ls="none", label="start pose")


def draw_reference(ax, leader):
    """The reference (x_r, y_r), one line per team."""
    if leader["_n"] == 0:
        return
    teams = team_rows(leader)
    for j, (_, rows) in enumerate(teams):
        s = sub(len(rows))
        ax.plot(leader["x_r"][rows][s], leader["y_r"][rows][s], "k--", lw=1.0, zorder=3,
                label="reference $(x_r, y_r)$" + (" (per team)" if len(teams) > 1 else "") if j == 0 else None)


def draw_first_collisions(ax, traj):
    """A red cross where each robot first collided (trajectory.csv's in_collision)."""
    if "in_collision" not in traj:
        return
    hit = np.nonzero(traj["in_collision"] > 0.5)[0]
    if len(hit) == 0:
        return
    first = {}
    for i in hit:
        first.setdefault(traj["robot"][i], i)
    mark_collision(ax, [traj["x"][i] for i in first.values()], [traj["y"][i] for i in first.values()])


def mark_collision(ax, xs, ys, label="first collision"):
    ax.plot(xs, ys, "x", color="red", ms=10, mew=2.2, zorder=8, label=label)


def fig_paths(run, out_dir, fmt, written):
    """paths.png: the world (seed paper Figs. 7-8: obstacles, every avoidance
    circle, the target), the reference, every robot's path and start pose,
    formation snapshots and first collisions."""
    from . import formations, world
    from .output import save

    traj, leader, summary = run["traj"], run["leader"], run["summary"]
    if traj["_n"] == 0:
        print("note: trajectory.csv has no rows; paths.png skipped")
        return
    robots = run_robots(traj, summary)
    lead_name = summary["robots"][0]["name"]
    colour = robot_colours(robots)
    pad = 2.0 * max(r["radius"] for r in robots)
    limits = world.fitted_limits(summary, path_extents(robots, leader), pad=pad)
    fig, ax, legend = world.world_figure(limits)

    world.draw_map(ax, summary)
    world.draw_obstacles(ax, summary)
    world.draw_avoidance_circles(ax, summary)
    draw_first_collisions(ax, traj)
    world.draw_targets(ax, summary)
    world.draw_tracks(ax, summary)
    draw_reference(ax, leader)
    draw_robot_paths(ax, robots, colour, lead_name)
    t0, t1 = float(np.min(traj["t"])), float(np.max(traj["t"]))
    names = [r["name"] for r in robots]
    formations.draw_snapshots(ax, robots, formations.snapshot_times(t0, t1),
                              formations.constraint_pairs(run["form"], names), colour, t_origin=t0,
                              leader_name=lead_name)

    world.fit_axes(ax, limits)   # patches and images must not move the limits
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    title = "%s: %s" % (summary["scenario"], summary["status"])
    if summary["time_to_target"] is not None:
        title += " (time to target %.2f s)" % summary["time_to_target"]
    ax.set_title(title)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(**legend)
    save(fig, out_dir, "paths.png", fmt, written, tight=True)
