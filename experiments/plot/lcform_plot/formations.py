"""Formation snapshots: every robot's footprint (and heading) at chosen
times, the formation's links between them and the time of each snapshot."""

import math

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle


def nice_step(raw):
    """Round a positive duration to 1, 2, 2.5 or 5 times a power of ten."""
    if raw <= 0:
        return 1.0
    p = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if raw <= m * p * 1.0001:
            return m * p
    return 10.0 * p


def snapshot_times(t0, t1, count=8, most=10):
    """About `count` snapshot times at a round step over [t0, t1], at most `most`."""
    dur = t1 - t0
    if dur <= 0:
        return np.array([t0])
    times = np.arange(t0, t1 + 1e-9, nice_step(dur / float(count)))
    return np.linspace(t0, t1, most) if len(times) > most else times


def every(t0, t1, step):
    """Snapshot times t0, t0 + step, ... up to t1."""
    return np.arange(t0, t1 + 1e-9, step)


def positions_at(robots, ts):
    """{name: (x, y, theta or None)}: each robot's recorded sample nearest to ts."""
    pos = {}
    for r in robots:
        t = r["t"]
        if len(t) == 0:
            continue
        k = int(np.clip(np.searchsorted(t, ts), 0, len(t) - 1))
        if k > 0 and abs(t[k - 1] - ts) < abs(t[k] - ts):
            k -= 1
        pos[r["name"]] = (r["x"][k], r["y"][k], r["theta"][k] if r.get("theta") is not None else None)
    return pos


def constraint_pairs(form, names):
    """The robot pairs to join: formation.csv's constrained pairs, else all pairs."""
    pairs = []
    if form is not None and form["_n"] > 0:
        for f, l in zip(form["follower"], form["leader"]):
            p = tuple(sorted((f, l)))
            if p not in pairs and f in names and l in names:
                pairs.append(p)
    return pairs or [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]


def star_pairs(names):
    """The leader (first) joined to every other robot."""
    return [(names[0], n) for n in names[1:]]


def draw_snapshots(ax, robots, times, pairs, colour, link_colour="0.25", stamps=True, t_origin=None,
                   leader_name=None, zorder=5, label="formation snapshot"):
    """At each time: footprints (colour per robot name), headings where
    known, the links of `pairs` (link_colour) and, with stamps, the time by
    the leader (times relative to t_origin). Snapshots of a leader standing
    still (stuck, arrived) share one stamp, "a-b s", instead of stacking."""
    if not robots:
        return
    names = [r["name"] for r in robots]
    leader_name = leader_name if leader_name in names else names[0]
    radius = {r["name"]: r["radius"] for r in robots}
    xs = np.concatenate([r["x"] for r in robots])
    ys = np.concatenate([r["y"] for r in robots])
    span = max(float(np.ptp(xs)) if len(xs) else 0.0, float(np.ptp(ys)) if len(ys) else 0.0, 1e-9)
    label_gap = 0.04 * span  # [m] about a stamp's width at this scale
    t0 = t_origin if t_origin is not None else (times[0] if len(times) else 0.0)
    seg_lines, tick_lines, stamps_at = [], [], []
    for ts in times:
        pos = positions_at(robots, ts)
        seg_lines += [[pos[a][:2], pos[b][:2]] for a, b in pairs if a in pos and b in pos]
        for n, (x, y, th) in pos.items():
            r = radius[n]
            ax.add_patch(Circle((x, y), r, facecolor=colour[n], alpha=0.35, edgecolor=colour[n], lw=0.8,
                                zorder=zorder))
            if th is not None:
                tick_lines.append([(x, y), (x + 1.6 * r * math.cos(th), y + 1.6 * r * math.sin(th))])
        if not stamps or leader_name not in pos:
            continue
        lx, ly, _ = pos[leader_name]
        stamp = round(ts - t0 if abs(t0) > 1e-9 else ts, 2)
        near = [s for s in stamps_at if math.hypot(s["x"] - lx, s["y"] - ly) < label_gap]
        if near:
            near[0]["text"].set_text("%g-%gs" % (near[0]["first"], stamp))
        else:
            text = ax.annotate("%gs" % stamp, (lx, ly), xytext=(6, 6), textcoords="offset points", fontsize=7,
                               color="0.2", zorder=zorder + 2)
            stamps_at.append({"x": lx, "y": ly, "first": stamp, "text": text})
    ax.add_collection(LineCollection(seg_lines, colors=link_colour, linewidths=0.7, zorder=zorder, label=label))
    if tick_lines:
        ax.add_collection(LineCollection(tick_lines, colors="k", linewidths=1.0, zorder=zorder + 1))
