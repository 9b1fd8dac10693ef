#!/usr/bin/python3
"""Figures for one lcform run directory.

Usage:
    /usr/bin/python3 experiments/plot/plot_run.py RUN_DIR [--out FIG_DIR] [--format png|pdf|svg]

Reads RUN_DIR/{trajectory.csv, leader.csv, formation.csv, summary.json} and
writes into FIG_DIR (default RUN_DIR), in the given format (default png):

    paths.png            x-y paths, reference, obstacles, target, snapshots,
                         every avoidance circle the generator uses (the limit
                         cycle's r_v about each covering disc), collisions
                         (seed paper Figs. 7-8)
    tracking_errors.png  leader tracking errors e1, e2 [m] and e3 [deg] (Fig. 9),
                         the reference's mode as shaded spans with a legend
    distances.png        each l constraint: measured vs set-point (Fig. 10 a-c)
    bearing.png          each psi constraint in degrees (Fig. 10 d)
    speeds.png           per robot v, omega (applied / commanded), wheel speeds

Only the Python standard library, numpy and matplotlib (Agg) are used, so it
runs with Debian 12's /usr/bin/python3 + python3-matplotlib + python3-numpy.
Exit status: 0 on success, 2 when an input file is missing or malformed.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.transforms import Affine2D  # noqa: E402

DPI = 150
FORMAT = "png"             # --format: png, pdf or svg
MAX_POINTS = 2000          # per plotted line
SETTLE_TIME = 2.0          # [s] errors are reported after t0 + SETTLE_TIME
DEFAULT_RADIUS = 0.05      # footprint radius when summary.json has none

TRAJ_COLS = ["t", "robot", "x", "y", "theta", "v_cmd", "omega_cmd", "v",
             "omega", "v_left", "v_right", "singular", "limited"]
LEADER_COLS = ["t", "x_r", "y_r", "theta_r", "v_r", "omega_r", "e1", "e2",
               "e3", "mode", "obstacle"]
FORM_COLS = ["t", "follower", "leader", "kind", "value", "setpoint"]


class InputError(Exception):
    """An input file is missing or malformed; the message names the file."""


# --------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------

def read_csv(path, required, text_cols):
    """Read a header-row CSV into {column: np.ndarray}.

    Columns in `text_cols` stay str arrays, the other required columns are
    converted to float. Extra columns are ignored. Raises InputError naming
    the file (and the line) on any problem.
    """
    name = os.path.basename(path)
    if not os.path.isfile(path):
        raise InputError("%s: file not found" % path)
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise InputError("%s: empty file (no header row)" % path)
            header = [h.strip() for h in header]
            missing = [c for c in required if c not in header]
            if missing:
                raise InputError("%s: header lacks column(s) %s (header is: %s)"
                                 % (path, ", ".join(missing), ",".join(header)))
            idx = [header.index(c) for c in required]
            ncol = len(header)
            rows, lines = [], []
            for row in reader:
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue  # blank line
                if len(row) != ncol:
                    raise InputError("%s line %d: %d fields, header has %d"
                                     % (path, reader.line_num, len(row), ncol))
                rows.append([row[i].strip() for i in idx])
                lines.append(reader.line_num)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))

    data = {}
    for j, col in enumerate(required):
        values = [r[j] for r in rows]
        if col in text_cols:
            data[col] = np.array(values, dtype=str)
            continue
        try:
            data[col] = np.array(values, dtype=float)
        except ValueError:
            for k, v in enumerate(values):
                try:
                    float(v)
                except ValueError:
                    raise InputError("%s line %d, column '%s': not a number: "
                                     "%r" % (path, lines[k], col, v))
            raise InputError("%s: column '%s' is not numeric" % (path, col))
    data["_n"] = len(rows)
    data["_name"] = name
    return data


def read_summary(path):
    if not os.path.isfile(path):
        raise InputError("%s: file not found" % path)
    try:
        with open(path) as f:
            s = json.load(f)
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))
    except ValueError as exc:
        raise InputError("%s: invalid JSON: %s" % (path, exc))
    if not isinstance(s, dict):
        raise InputError("%s: top level is not a JSON object" % path)

    def bad(what):
        raise InputError("%s: malformed: %s" % (path, what))

    robots = s.get("robots")
    if not isinstance(robots, list) or not robots:
        bad("'robots' must be a non-empty list")
    out_robots = []
    for i, r in enumerate(robots):
        if not isinstance(r, dict) or not isinstance(r.get("name"), str):
            bad("robots[%d] needs a string 'name'" % i)
        try:
            rad = float(r.get("radius") if r.get("radius") is not None
                        else DEFAULT_RADIUS)
            off = float(r.get("head_offset") if r.get("head_offset") is not None
                        else 0.0)
        except (TypeError, ValueError):
            bad("robots[%d] radius/head_offset not numbers" % i)
        out_robots.append({"name": r["name"], "radius": rad, "head_offset": off})

    scen = s.get("scenario") or {}
    if not isinstance(scen, dict):
        bad("'scenario' must be an object")
    world = s.get("world") or {}
    if not isinstance(world, dict):
        bad("'world' must be an object")
    outcome = s.get("outcome") or {}
    if not isinstance(outcome, dict):
        bad("'outcome' must be an object")

    target = world.get("target")
    if target is not None:
        try:
            target = (float(target[0]), float(target[1]))
        except (TypeError, ValueError, IndexError, KeyError):
            bad("world.target must be [x, y] or null")
    try:
        arrival = float(world.get("arrival_radius") or 0.0)
    except (TypeError, ValueError):
        bad("world.arrival_radius must be a number")

    obstacles = []
    obs = world.get("obstacles") or []
    if not isinstance(obs, list):
        bad("world.obstacles must be a list")
    for i, o in enumerate(obs):
        if not isinstance(o, dict):
            bad("world.obstacles[%d] is not an object" % i)
        typ = o.get("type", "circle")
        points = None
        if typ in ("box", "polygon"):
            try:
                points = [(float(p[0]), float(p[1])) for p in o["points"]]
            except (TypeError, ValueError, IndexError, KeyError):
                bad("world.obstacles[%d] (%s) needs points [[x, y], ...]" % (i, typ))
        elif typ != "circle":
            print("note: obstacle %d (%s) has type %r; not drawn"
                  % (i, o.get("name", "?"), typ))
            continue
        try:
            c = (float(o["center"][0]), float(o["center"][1]))
            rad = float(o["radius"])
            rv = o.get("avoidance_radius")
            rv = float(rv) if rv is not None else None
        except (TypeError, ValueError, IndexError, KeyError):
            bad("world.obstacles[%d] needs center [x, y], radius and "
                "avoidance_radius (number or null)" % i)
        obstacles.append({"name": str(o.get("name", "obstacle %d" % i)),
                          "center": c, "radius": rad, "avoidance_radius": rv,
                          "points": points, "moving": o.get("motion") is not None})

    # world.map (a ROS map_server map): its cells as map.png beside summary.json;
    # obstacles from first_obstacle on are its boxes (the image shows them).
    omap = world.get("map")
    if omap is not None:
        try:
            omap = {"image": os.path.join(os.path.dirname(path), str(omap["image"])),
                    "width": int(omap["width"]), "height": int(omap["height"]),
                    "resolution": float(omap["resolution"]),
                    "origin": [float(v) for v in omap["origin"]][:3],
                    "first_obstacle": int(omap["first_obstacle"])}
        except (TypeError, ValueError, IndexError, KeyError):
            bad("world.map needs image, width, height, resolution, origin "
                "[x, y, yaw] and first_obstacle")
    circles = []
    for i, c in enumerate(world.get("avoidance_circles") or []):
        try:
            circles.append({"obstacle": str(c.get("obstacle", "")),
                            "center": (float(c["center"][0]), float(c["center"][1])),
                            "radius": float(c["radius"]), "r_v": float(c["r_v"])})
        except (TypeError, ValueError, IndexError, KeyError, AttributeError):
            bad("world.avoidance_circles[%d] needs center [x, y], radius and r_v" % i)

    # teams (summary.json's `teams`): each team's own target and arrival radius
    teams = []
    for i, t in enumerate(s.get("teams") or []):
        if not isinstance(t, dict):
            bad("teams[%d] is not an object" % i)
        tt = t.get("target")
        if tt is None:
            continue
        try:
            tt = (float(tt[0]), float(tt[1]))
            ar = float(t.get("arrival_radius") if t.get("arrival_radius") is not None else arrival)
        except (TypeError, ValueError, IndexError, KeyError):
            bad("teams[%d].target must be [x, y] or null and arrival_radius a number" % i)
        teams.append({"name": str(t.get("name", "team%d" % (i + 1))), "target": tt, "arrival_radius": ar})

    ttt = outcome.get("time_to_target")
    try:
        ttt = float(ttt) if ttt is not None else None
    except (TypeError, ValueError):
        bad("outcome.time_to_target must be a number or null")

    return {
        "scenario": str(scen.get("name", "?")),
        "robots": out_robots,
        "target": target,
        "arrival_radius": arrival,
        "teams": teams,
        "obstacles": obstacles,
        "map": omap,
        "avoidance_circles": circles,
        "status": str(outcome.get("status", "?")),
        "time_to_target": ttt,
    }


# --------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------

def sub(n, max_points=MAX_POINTS):
    """Indices that subsample n points to at most max_points (keeps ends)."""
    if n <= max_points:
        return slice(None)
    return np.unique(np.linspace(0, n - 1, max_points).round().astype(int))


def with_gaps(t, *columns):
    """A constraint's samples with a NaN row wherever it was not held for a
    while (a formation schedule's change gave its follower other leaders,
    and later these again), so that its line breaks there instead of
    joining across the gap: consecutive times further apart than 1.5 times
    the usual step."""
    t = np.asarray(t, dtype=float)
    if len(t) < 3:
        return (t,) + tuple(columns)
    d = np.diff(t)
    cut = np.nonzero(d > 1.5 * np.median(d))[0] + 1
    if len(cut) == 0:
        return (t,) + tuple(columns)
    return tuple(np.insert(np.asarray(c, dtype=float), cut, np.nan)
                 for c in (t,) + tuple(columns))


def wrap_deg(a):
    """Wrap degrees to (-180, 180]."""
    return 180.0 - np.mod(180.0 - a, 360.0)


def robot_order(summary, traj_names):
    names = [r["name"] for r in summary["robots"]]
    for n in traj_names:
        if n not in names:
            names.append(n)
    return names


def split_by(keys):
    """Group row indices by key, in first-appearance order."""
    groups = {}
    for i, k in enumerate(keys):
        groups.setdefault(k, []).append(i)
    return {k: np.array(v, dtype=int) for k, v in groups.items()}


def robot_groups(traj):
    """Row indices of each robot in trajectory.csv, sorted by t."""
    groups = split_by(traj["robot"])
    t = traj["t"]
    return {k: g[np.argsort(t[g], kind="stable")] for k, g in groups.items()}


def robot_label(name, leader_name):
    return "%s (leader)" % name if name == leader_name else name


def nice_step(raw):
    """Round a positive duration to 1, 2, 2.5 or 5 times a power of ten."""
    if raw <= 0:
        return 1.0
    p = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if raw <= m * p * 1.0001:
            return m * p
    return 10.0 * p


def constraint_label(kind, leader, follower):
    """Mathtext label like l_{r1 r2} (leader first, as the paper's l12)."""
    ok = all(re.match(r"^[A-Za-z0-9_.\-]+$", n) for n in (leader, follower))
    if not ok:  # odd robot names: plain text, no mathtext
        return "%s(%s,%s)" % ("psi" if kind == "psi" else "l", leader, follower)
    sym = r"\psi" if kind == "psi" else "l"
    esc = [n.replace("_", r"\_") for n in (leader, follower)]
    return r"$%s_{\mathrm{%s}\,\mathrm{%s}}$" % (sym, esc[0], esc[1])


def save(fig, out_dir, fname, written):
    """Saves fig as fname with the chosen format's extension."""
    path = os.path.join(out_dir, os.path.splitext(fname)[0] + "." + FORMAT)
    fig.savefig(path, dpi=DPI, format=FORMAT)
    plt.close(fig)
    written.append(path)


# --------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------

def fig_paths(traj, leader, form, summary, out_dir, written):
    if traj["_n"] == 0:
        print("note: trajectory.csv has no rows; paths.png skipped")
        return
    groups = robot_groups(traj)
    names = [n for n in robot_order(summary, groups.keys()) if n in groups]
    lead_name = summary["robots"][0]["name"]
    radius = {r["name"]: r["radius"] for r in summary["robots"]}
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    color = {n: colors[i % len(colors)] for i, n in enumerate(names)}

    fig, ax = plt.subplots(figsize=(9, 7))

    # the map under everything: its cells, as the run read them
    omap = summary.get("map")
    first_map = None
    if omap is not None:
        first_map = omap["first_obstacle"]
        try:
            cells = plt.imread(omap["image"])
        except (OSError, ValueError) as exc:
            cells = None
            print("note: cannot read %s (%s); map not drawn" % (omap["image"], exc))
        if cells is not None:
            x0, y0, yaw = omap["origin"]
            res = omap["resolution"]
            w, h = omap["width"] * res, omap["height"] * res
            im = ax.imshow(cells, cmap="gray", vmin=0.0, vmax=1.0, zorder=0,
                           extent=(0.0, w, 0.0, h), interpolation="nearest")
            im.set_transform(Affine2D().rotate(yaw).translate(x0, y0) + ax.transData)
            ax.update_datalim([(x0 + math.cos(yaw) * u - math.sin(yaw) * v,
                                y0 + math.sin(yaw) * u + math.cos(yaw) * v)
                               for u, v in ((0, 0), (w, 0), (0, h), (w, h))])
            ax.add_patch(Rectangle((x0, y0), 0.0, 0.0, facecolor="0.0",
                                   edgecolor="0.0",
                                   label="map: occupied (grey: unknown)"))
    # obstacles (a map's boxes are in the image)
    for k, o in enumerate(summary["obstacles"]):
        if first_map is not None and k >= first_map:
            break
        style = dict(facecolor="0.55", edgecolor="0.3", alpha=0.8, zorder=1,
                     label="obstacle" if k == 0 else None)
        if o.get("points"):
            ax.add_patch(Polygon(o["points"], closed=True, **style))
        else:
            ax.add_patch(Circle(o["center"], o["radius"], **style))
        # Without the generator's own circles (older run folders): the
        # per-obstacle radius.
        if o["avoidance_radius"] is not None and not summary["avoidance_circles"]:
            ax.add_patch(Circle(o["center"], o["avoidance_radius"], fill=False,
                                edgecolor="0.35", linestyle="--", lw=1.0,
                                zorder=1,
                                label=r"avoidance circle $r_v$" if k == 0
                                else None))
        ax.annotate(o["name"], o["center"], ha="center", va="center",
                    fontsize=7, color="white", zorder=2)
    # the circles the generator really avoids: r_v about every covering disc
    for k, c in enumerate(summary["avoidance_circles"]):
        ax.add_patch(Circle(c["center"], c["r_v"], fill=False, edgecolor="0.35",
                            linestyle="--", lw=0.9 if first_map is None else 0.5,
                            zorder=1,
                            label=r"avoidance circles $r_v$ (per covering disc)"
                            if k == 0 else None))
        # (on a map, hundreds of covering discs: the image shows the cells)
        if first_map is None and len(summary["avoidance_circles"]) > len(summary["obstacles"]):
            ax.add_patch(Circle(c["center"], c["radius"], fill=False,
                                edgecolor="0.55", linestyle=":", lw=0.7,
                                zorder=1,
                                label="covering discs" if k == 0 else None))
    # collisions
    if "in_collision" in traj:
        hit = np.nonzero(traj["in_collision"] > 0.5)[0]
        if len(hit):
            first = {}
            for i in hit:
                first.setdefault(traj["robot"][i], i)
            xs = [traj["x"][i] for i in first.values()]
            ys = [traj["y"][i] for i in first.values()]
            ax.plot(xs, ys, "x", color="red", ms=10, mew=2.2, zorder=8,
                    label="first collision")
    # target: the world's, or with several teams each team's own, named
    targets = []
    if summary["target"] is not None:
        targets.append((None, summary["target"], summary["arrival_radius"]))
    elif summary.get("teams"):
        targets = [(t["name"], t["target"], t["arrival_radius"]) for t in summary["teams"]]
    several = len(targets) > 1
    for k, (name, (tx, ty), reach) in enumerate(targets):
        if reach > 0:
            ax.add_patch(Circle((tx, ty), reach,
                                facecolor="gold", edgecolor="darkgoldenrod",
                                alpha=0.35, zorder=1,
                                label="arrival radius" if k == 0 else None))
        ax.plot([tx], [ty], marker="*", ms=14, color="darkgoldenrod",
                mec="k", mew=0.5, ls="none", zorder=6,
                label=("target" if not several else "targets") if k == 0 else None)
        if several:
            ax.annotate("target of %s" % name, (tx, ty), textcoords="offset points",
                        xytext=(6, 6), fontsize=7, zorder=7)

    # moving obstacles (obstacles.csv): the path of each, and where it ended
    for k, o in enumerate(o for o in summary["obstacles"] if o.get("moving")):
        track = summary.get("tracks", {}).get(o["name"])
        if track is None or len(track["x"]) == 0:
            continue
        s = sub(len(track["x"]))
        ax.plot(track["x"][s], track["y"][s], ":", color="0.35", lw=1.0, zorder=2,
                label="moving obstacle's path (start filled, end outlined)" if k == 0 else None)
        dx, dy = track["x"][-1] - track["x"][0], track["y"][-1] - track["y"][0]
        style = dict(fill=False, edgecolor="0.3", linestyle="--", lw=1.0, zorder=2)
        if o.get("points"):
            ax.add_patch(Polygon([(px + dx, py + dy) for px, py in o["points"]], closed=True, **style))
        else:
            ax.add_patch(Circle((o["center"][0] + dx, o["center"][1] + dy), o["radius"], **style))

    # reference path (one per team)
    if leader["_n"] > 0:
        teams = leader.get("team")
        keys = list(dict.fromkeys(teams.tolist())) if teams is not None else [None]
        for j, key in enumerate(keys):
            rows = np.arange(leader["_n"]) if key is None else np.nonzero(teams == key)[0]
            s = sub(len(rows))
            ax.plot(leader["x_r"][rows][s], leader["y_r"][rows][s], "k--", lw=1.0, zorder=3,
                    label="reference $(x_r, y_r)$" + (" (per team)" if len(keys) > 1 else "")
                    if j == 0 else None)

    # robot paths and start poses
    for n in names:
        g = groups[n]
        x, y, th = traj["x"][g], traj["y"][g], traj["theta"][g]
        s = sub(len(g))
        bold = n == lead_name
        ax.plot(x[s], y[s], color=color[n], lw=2.4 if bold else 1.2,
                zorder=4 if bold else 3, label=robot_label(n, lead_name))
        ax.plot([x[0]], [y[0]], marker="o", ms=6, mfc="none", mec=color[n],
                mew=1.5, zorder=5)
        r = radius.get(n, DEFAULT_RADIUS)
        ax.annotate("", xy=(x[0] + 2.5 * r * math.cos(th[0]),
                            y[0] + 2.5 * r * math.sin(th[0])),
                    xytext=(x[0], y[0]),
                    arrowprops=dict(arrowstyle="->", color=color[n], lw=1.3),
                    zorder=5)
    ax.plot([], [], marker="o", ms=6, mfc="none", mec="k", ls="none",
            label="start pose")

    # formation snapshots
    t_all = traj["t"]
    t0, t1 = float(np.min(t_all)), float(np.max(t_all))
    dur = t1 - t0
    if dur > 0:
        step = nice_step(dur / 8.0)
        times = np.arange(t0, t1 + 1e-9, step)
        if len(times) > 10:
            times = np.linspace(t0, t1, 10)
    else:
        times = np.array([t0])
    # pairs to join: constrained pairs from formation.csv, else all pairs
    pairs = []
    if form["_n"] > 0:
        for f, l in zip(form["follower"], form["leader"]):
            p = tuple(sorted((f, l)))
            if p not in pairs and f in groups and l in groups:
                pairs.append(p)
    if not pairs:
        pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]
    seg_lines, tick_lines = [], []
    time_labels = []
    span = max(float(np.ptp(traj["x"])), float(np.ptp(traj["y"])), 1e-9)
    label_gap = 0.04 * span  # [m] about a label's width at this scale
    for ts in times:
        pos = {}
        for n in names:
            g = groups[n]
            tg = traj["t"][g]
            k = int(np.clip(np.searchsorted(tg, ts), 0, len(g) - 1))
            if k > 0 and abs(tg[k - 1] - ts) < abs(tg[k] - ts):
                k -= 1
            pos[n] = (traj["x"][g][k], traj["y"][g][k], traj["theta"][g][k])
        for a, b in pairs:
            seg_lines.append([pos[a][:2], pos[b][:2]])
        for n in names:
            x, y, th = pos[n]
            r = radius.get(n, DEFAULT_RADIUS)
            ax.add_patch(Circle((x, y), r, facecolor=color[n], alpha=0.35,
                                edgecolor=color[n], lw=0.8, zorder=5))
            tick_lines.append([(x, y), (x + 1.6 * r * math.cos(th),
                                        y + 1.6 * r * math.sin(th))])
        lx, ly, _ = pos[lead_name] if lead_name in pos else pos[names[0]]
        stamp = round(ts - t0 if abs(t0) > 1e-9 else ts, 2)
        # A leader standing still (stuck, arrived) would stack its time
        # labels: snapshots closer than a label's size share one, "a-b s".
        near = [lab for lab in time_labels
                if math.hypot(lab["x"] - lx, lab["y"] - ly) < label_gap]
        if near:
            lab = near[0]
            lab["last"] = stamp
            lab["text"].set_text("%g-%gs" % (lab["first"], stamp))
        else:
            text = ax.annotate("%gs" % stamp, (lx, ly), xytext=(6, 6),
                               textcoords="offset points", fontsize=7,
                               color="0.2", zorder=7)
            time_labels.append({"x": lx, "y": ly, "first": stamp,
                                "last": stamp, "text": text})
    ax.add_collection(LineCollection(seg_lines, colors="0.25", linewidths=0.7,
                                     zorder=5,
                                     label="formation snapshot"))
    ax.add_collection(LineCollection(tick_lines, colors="k", linewidths=1.0,
                                     zorder=6))

    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    title = "%s: %s" % (summary["scenario"], summary["status"])
    if summary["time_to_target"] is not None:
        title += " (time to target %.2f s)" % summary["time_to_target"]
    ax.set_title(title)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    save(fig, out_dir, "paths.png", written)


def fig_tracking(leader, out_dir, written):
    if leader["_n"] == 0:
        print("note: leader.csv has no rows; tracking_errors.png skipped")
        return
    t = leader["t"]
    s = sub(len(t))
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    a1.axhline(0.0, color="k", lw=0.8)
    a1.plot(t[s], leader["e1"][s], color="tab:red", lw=1.2, label="$e_1$")
    a1.plot(t[s], leader["e2"][s], color="tab:blue", lw=1.2, label="$e_2$")
    a1.set_ylabel("$e_1$, $e_2$ [m]")
    a1.legend(loc="best", fontsize=8)
    a1.set_title("Leader tracking errors")
    a2.axhline(0.0, color="k", lw=0.8)
    a2.plot(t[s], np.degrees(leader["e3"][s]), color="tab:green", lw=1.2,
            label="$e_3$")
    a2.set_ylabel("$e_3$ [deg]")
    a2.set_xlabel("t [s]")
    a2.legend(loc="best", fontsize=8)
    # The reference's mode as shaded spans with one legend entry per mode:
    # no text on the axes, so nothing can overprint however often it changes.
    mode = leader["mode"]
    if len(mode):
        change = np.nonzero(mode[1:] != mode[:-1])[0] + 1
        starts = np.concatenate(([0], change))
        ends = np.concatenate((change, [len(mode) - 1]))
        palette = {"to_target": "tab:green", "limit_cycle": "tab:orange",
                   "arrived": "tab:gray", "trajectory": "tab:blue",
                   "stuck": "tab:red"}
        seen = set()
        for a, b in zip(starts, ends):
            m = str(mode[a])
            for ax in (a1, a2):
                ax.axvspan(t[a], t[b], color=palette.get(m, "tab:purple"),
                           alpha=0.10, lw=0,
                           label=("mode: " + m) if (ax is a2 and m not in seen)
                           else None)
            seen.add(m)
        a2.legend(loc="best", fontsize=8)
    for ax in (a1, a2):
        ax.grid(True, lw=0.4, alpha=0.5)
    fig.tight_layout()
    save(fig, out_dir, "tracking_errors.png", written)


def _constraint_groups(form, kind):
    sel = np.nonzero(form["kind"] == kind)[0]
    keys = [(form["follower"][i], form["leader"][i]) for i in sel]
    groups = split_by(keys)
    return [(k, sel[v]) for k, v in groups.items()]


def _max_err_after(t, err, unit_scale):
    t0 = float(np.min(t))
    m = t >= t0 + SETTLE_TIME
    note = "t > %g s" % SETTLE_TIME
    if not np.any(m):
        m = np.ones_like(t, dtype=bool)
        note = "all t"
    e = np.abs(err[m])
    e = e[np.isfinite(e)]
    if len(e) == 0:
        return float("nan"), note
    return float(np.max(e)) * unit_scale, note


def fig_distances(form, out_dir, written):
    groups = _constraint_groups(form, "l") if form["_n"] else []
    if not groups:
        print("note: formation.csv has no 'l' constraints; distances.png skipped")
        return
    n = len(groups)
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.3 * n + 0.8),
                             squeeze=False)
    for ax, ((fol, lea), idx) in zip(axes[:, 0], groups):
        t, v, sp = form["t"][idx], form["value"][idx], form["setpoint"][idx]
        s = sub(len(t))
        lab = constraint_label("l", lea, fol)
        tg, vg, spg = with_gaps(t[s], v[s], sp[s])
        ax.plot(tg, vg, color="red", lw=1.2, label="measured " + lab)
        ax.plot(tg, spg, color="blue", lw=1.0, ls="--",
                label="set-point")
        emax, note = _max_err_after(t, v - sp, 1000.0)
        ax.set_title("%s (%s follows %s): max |error| (%s) = %.3g mm"
                     % (lab, fol, lea, note, emax), fontsize=10)
        ax.set_ylabel(lab + " [m]")
        # Errors are sub-millimetre: plain tick labels, not an offset.
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, out_dir, "distances.png", written)


def fig_bearing(form, out_dir, written):
    groups = _constraint_groups(form, "psi") if form["_n"] else []
    if not groups:
        print("note: formation.csv has no 'psi' constraints; bearing.png skipped")
        return
    n = len(groups)
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.6 * n + 0.8),
                             squeeze=False)
    for ax, ((fol, lea), idx) in zip(axes[:, 0], groups):
        t = form["t"][idx]
        v = np.degrees(form["value"][idx])
        # set-point shown in [0, 360) (the paper's psi12 = 260 deg), kept
        # continuous over time; the measured angle is drawn as set-point
        # plus the wrapped error so it never jumps by 360 deg near it.
        sp = np.mod(np.degrees(form["setpoint"][idx]), 360.0)
        if len(sp) > 1:
            sp = np.degrees(np.unwrap(np.radians(sp)))
        err = wrap_deg(v - sp)
        shown = sp + err
        s = sub(len(t))
        lab = constraint_label("psi", lea, fol)
        tg, shown_g, sp_g = with_gaps(t[s], shown[s], sp[s])
        ax.plot(tg, shown_g, color="red", lw=1.2, label="measured " + lab)
        ax.plot(tg, sp_g, color="blue", lw=1.0, ls="--", label="set-point")
        emax, note = _max_err_after(t, err, 1.0)
        ax.set_title("%s (%s follows %s): max |error| (%s) = %.3g deg"
                     % (lab, fol, lea, note, emax), fontsize=10)
        ax.set_ylabel(lab + " [deg]")
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, out_dir, "bearing.png", written)


def fig_displacements(form, out_dir, written):
    """Consensus laws' dx, dy constraints: per follower and neighbour, the
    norm of the displacement error |(dx, dy) - set-point| on a log scale (an
    exponential decay is a straight line), and its two components."""
    if not form["_n"]:
        return
    gx = dict(_constraint_groups(form, "dx"))
    gy = dict(_constraint_groups(form, "dy"))
    pairs = [k for k in gx if k in gy]
    if not pairs:
        return
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5.6), squeeze=False)
    worst = 0.0
    for (fol, lea) in pairs:
        ix, iy = gx[(fol, lea)], gy[(fol, lea)]
        n = min(len(ix), len(iy))
        ix, iy = ix[:n], iy[:n]
        t = form["t"][ix]
        ex = form["value"][ix] - form["setpoint"][ix]
        ey = form["value"][iy] - form["setpoint"][iy]
        norm = np.hypot(ex, ey)
        s = sub(len(t))
        lab = "%s-%s" % (fol, lea)
        line, = axes[0, 0].plot(t[s], np.maximum(norm[s], 1e-12), lw=1.0, label=lab)
        axes[1, 0].plot(t[s], 1000.0 * ex[s], lw=1.0, color=line.get_color())
        axes[1, 0].plot(t[s], 1000.0 * ey[s], lw=1.0, ls="--", color=line.get_color())
        emax, note = _max_err_after(t, norm, 1000.0)
        if np.isfinite(emax):
            worst = max(worst, emax)
    axes[0, 0].set_yscale("log")
    axes[0, 0].set_ylabel("|(dx, dy) - set-point| [m]")
    axes[0, 0].set_title("consensus displacement errors, follower-neighbour: max (%s) = %.3g mm"
                         % (note, worst), fontsize=10)
    if len(pairs) <= 12:
        axes[0, 0].legend(loc="best", fontsize=7, ncol=3)
    axes[1, 0].set_ylabel("dx (solid), dy (dashed) error [mm]")
    axes[1, 0].set_xlabel("t [s]")
    for ax in axes[:, 0]:
        ax.grid(True, lw=0.4, alpha=0.5)
    fig.tight_layout()
    save(fig, out_dir, "displacements.png", written)


def _shade(ax, t, flag, color, label):
    """Shade the time spans where flag is true (full-resolution data)."""
    if not np.any(flag):
        return
    ax.fill_between(t, 0, 1, where=flag, transform=ax.get_xaxis_transform(),
                    color=color, alpha=0.15, lw=0, step="mid", label=label)


def fig_speeds(traj, summary, out_dir, written):
    if traj["_n"] == 0:
        print("note: trajectory.csv has no rows; speeds.png skipped")
        return
    groups = robot_groups(traj)
    names = [n for n in robot_order(summary, groups.keys()) if n in groups]
    lead_name = summary["robots"][0]["name"]
    n = len(names)
    fig, axes = plt.subplots(n, 3, sharex=True, figsize=(13, 2.4 * n + 0.9),
                             squeeze=False)
    for row, name in zip(axes, names):
        g = groups[name]
        t = traj["t"][g]
        s = sub(len(g))
        lim = traj["limited"][g] > 0.5
        sing = traj["singular"][g] > 0.5
        av, aw, aws = row
        av.plot(t[s], traj["v"][g][s], color="tab:blue", lw=1.2,
                label="v applied")
        av.plot(t[s], traj["v_cmd"][g][s], color="tab:blue", lw=1.2, ls=":",
                label="v commanded")
        aw.plot(t[s], traj["omega"][g][s], color="tab:orange", lw=1.2,
                label=r"$\omega$ applied")
        aw.plot(t[s], traj["omega_cmd"][g][s], color="tab:orange", lw=1.2,
                ls=":", label=r"$\omega$ commanded")
        aws.plot(t[s], traj["v_left"][g][s], color="tab:green", lw=1.1,
                 label="$v_{left}$")
        aws.plot(t[s], traj["v_right"][g][s], color="tab:purple", lw=1.1,
                 label="$v_{right}$")
        for ax in row:
            ax.axhline(0.0, color="k", lw=0.6)
            ylim = ax.get_ylim()   # shading must not rescale the y axis
            _shade(ax, t, lim, "red", "limited")
            _shade(ax, t, sing, "black", "singular")
            ax.set_ylim(ylim)
            ax.grid(True, lw=0.4, alpha=0.5)
            ax.legend(loc="best", fontsize=7)
        lbl = robot_label(name, lead_name)
        av.set_ylabel("%s\nv [m/s]" % lbl)
        aw.set_ylabel(r"$\omega$ [rad/s]")
        aws.set_ylabel("wheel speed [m/s]")
    axes[0, 0].set_title("linear speed")
    axes[0, 1].set_title("angular speed")
    axes[0, 2].set_title("wheel speeds")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, out_dir, "speeds.png", written)


# --------------------------------------------------------------------------

def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot one lcform run directory.")
    ap.add_argument("run_dir", help="directory with trajectory.csv, "
                    "leader.csv, formation.csv and summary.json")
    ap.add_argument("--out", default=None,
                    help="directory for the figures (default: RUN_DIR)")
    ap.add_argument("--format", default="png", choices=("png", "pdf", "svg"),
                    help="figure format (default png)")
    args = ap.parse_args(argv)
    global FORMAT
    FORMAT = args.format
    run_dir = args.run_dir
    out_dir = args.out or run_dir

    try:
        if not os.path.isdir(run_dir):
            raise InputError("%s: run directory not found" % run_dir)
        summary = read_summary(os.path.join(run_dir, "summary.json"))
        traj = read_csv(os.path.join(run_dir, "trajectory.csv"), TRAJ_COLS,
                        {"robot"})
        # in_collision is optional (older run folders lack it)
        try:
            extra = read_csv(os.path.join(run_dir, "trajectory.csv"),
                             ["in_collision"], set())
            traj["in_collision"] = extra["in_collision"]
        except InputError:
            pass
        leader = read_csv(os.path.join(run_dir, "leader.csv"), LEADER_COLS,
                          {"mode"})
        # team is optional (runs before teams lack it); with several teams
        # the tracking figure shows the first team's leader.
        try:
            leader["team"] = read_csv(os.path.join(run_dir, "leader.csv"),
                                      ["team"], {"team"})["team"]
        except InputError:
            pass
        # moving obstacles' paths (obstacles.csv, only with moving obstacles)
        summary["tracks"] = {}
        obstacles_csv = os.path.join(run_dir, "obstacles.csv")
        if os.path.isfile(obstacles_csv):
            obs = read_csv(obstacles_csv, ["t", "obstacle", "x", "y"], {"obstacle"})
            for name, rows in split_by(obs["obstacle"]).items():
                summary["tracks"][name] = {"x": obs["x"][rows], "y": obs["y"][rows]}
        form = read_csv(os.path.join(run_dir, "formation.csv"), FORM_COLS,
                        {"follower", "leader", "kind"})
        bad_kind = sorted(set(form["kind"]) - {"l", "psi", "dx", "dy"})
        if bad_kind:
            raise InputError("%s: unknown constraint kind(s) %s (expected l, "
                             "psi, dx or dy)" % (os.path.join(run_dir, "formation.csv"),
                                          ", ".join(bad_kind)))
        # the leader row of summary.json must exist in the trajectory data
        if traj["_n"] and summary["robots"][0]["name"] not in set(traj["robot"]):
            print("note: leader %s of summary.json has no rows in "
                  "trajectory.csv" % summary["robots"][0]["name"])
    except InputError as exc:
        print("plot_run.py: error: %s" % exc, file=sys.stderr)
        return 2

    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as exc:
        print("plot_run.py: error: cannot create %s: %s" % (out_dir, exc),
              file=sys.stderr)
        return 2

    written = []
    fig_paths(traj, leader, form, summary, out_dir, written)
    first_team = leader
    if "team" in leader and leader["_n"] > 0:
        rows = np.nonzero(leader["team"] == leader["team"][0])[0]
        first_team = {k: (v[rows] if isinstance(v, np.ndarray) else v) for k, v in leader.items()}
        first_team["_n"] = len(rows)
    fig_tracking(first_team, out_dir, written)
    fig_distances(form, out_dir, written)
    fig_bearing(form, out_dir, written)
    fig_displacements(form, out_dir, written)
    fig_speeds(traj, summary, out_dir, written)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
