"""One way to draw the world (readers' world dict): a map's cells, circle,
box and polygon obstacles with their names where these can be read, the
avoidance circles the limit cycle keeps out of (one per covering disc, or
one enclosing cycle per cluster of obstacles), moving obstacles' paths, the
target(s) and the start; and axes fitted to it.

Label rule: an obstacle's name is written on it only while the world has at
most MAX_LABELLED_OBSTACLES drawn obstacles (a map's boxes are in its image
and count for nothing). Beyond that (BARN-like clutter of hundreds of discs)
no obstacle is named: the names would cover one another and the paths.

Axes fit: the limits are the bounding box of the obstacles, the map, the
target(s) with their arrival radius, the start, moving obstacles' paths and
the given paths (robots, references), and of the avoidance circles where
there are few obstacles and no map (the paper's figures show the whole
limit cycle; among hundreds of obstacles or on a map they would only widen
the frame), grown on each side by a margin of MARGIN_FRACTION of the larger
side (at least the given pad, e.g. a robot's footprint); equal scales, the
axes box (not the limits) takes the shape.
"""

import math

import numpy as np
import matplotlib.patheffects as path_effects
import matplotlib.pyplot as plt
from matplotlib.patches import Circle, Polygon, Rectangle
from matplotlib.transforms import Affine2D

MAX_LABELLED_OBSTACLES = 30
MARGIN_FRACTION = 0.04
OBSTACLE_STYLE = dict(facecolor="0.55", edgecolor="0.3", alpha=0.8)
LABEL_GID = "obstacle-label"       # obstacle k's name is the Text of gid obstacle-label-k


def drawn_obstacles(world):
    """(index, obstacle) of the obstacles drawn as shapes: all but a map's boxes."""
    first_map = world["map"]["first_obstacle"] if world.get("map") else None
    return [(k, o) for k, o in enumerate(world["obstacles"]) if first_map is None or k < first_map]


def labelled_obstacles(world):
    """The obstacles whose names are written (the label rule above)."""
    drawn = [o for _, o in drawn_obstacles(world)]
    return drawn if len(drawn) <= MAX_LABELLED_OBSTACLES else []


def is_cluttered(world):
    return len(drawn_obstacles(world)) > MAX_LABELLED_OBSTACLES


def map_corners(omap):
    """The four corners [m] of a map's image in the world frame."""
    x0, y0, yaw = omap["origin"]
    w, h = omap["width"] * omap["resolution"], omap["height"] * omap["resolution"]
    return [(x0 + math.cos(yaw) * u - math.sin(yaw) * v, y0 + math.sin(yaw) * u + math.cos(yaw) * v)
            for u, v in ((0, 0), (w, 0), (0, h), (w, h))]


def draw_map(ax, world):
    """A map's cells under everything, as the run read them (map.png)."""
    omap = world.get("map")
    if omap is None:
        return
    try:
        cells = plt.imread(omap["image"])
    except (OSError, ValueError) as exc:
        print("note: cannot read %s (%s); map not drawn" % (omap["image"], exc))
        return
    x0, y0, yaw = omap["origin"]
    res = omap["resolution"]
    w, h = omap["width"] * res, omap["height"] * res
    im = ax.imshow(cells, cmap="gray", vmin=0.0, vmax=1.0, zorder=0, extent=(0.0, w, 0.0, h),
                   interpolation="nearest")
    im.set_transform(Affine2D().rotate(yaw).translate(x0, y0) + ax.transData)
    ax.update_datalim(map_corners(omap))
    ax.add_patch(Rectangle((x0, y0), 0.0, 0.0, facecolor="0.0", edgecolor="0.0",
                           label="map: occupied (grey: unknown)"))


def obstacle_patch(o, dx=0.0, dy=0.0, **style):
    """The obstacle's shape (moved by dx, dy) as a patch."""
    if o.get("points"):
        return Polygon([(px + dx, py + dy) for px, py in o["points"]], closed=True, **style)
    return Circle((o["center"][0] + dx, o["center"][1] + dy), o["radius"], **style)


def draw_obstacles(ax, world, skip_moving=False, labels=True, label="obstacle"):
    """Every drawn obstacle (moving ones where they start, unless
    skip_moving), named by the label rule. Returns the name Texts."""
    texts = []
    named = {id(o) for o in labelled_obstacles(world)} if labels else set()
    first = True
    for k, o in drawn_obstacles(world):
        if skip_moving and o.get("moving"):
            continue
        ax.add_patch(obstacle_patch(o, zorder=1, label=label if first else None, **OBSTACLE_STYLE))
        first = False
        if id(o) in named:
            t = ax.annotate(o["name"], o["center"], ha="center", va="center", fontsize=7, color="white",
                            zorder=2, annotation_clip=True)
            # a dark outline keeps a name readable where it spills off its obstacle
            t.set_path_effects([path_effects.withStroke(linewidth=1.2, foreground="0.3")])
            t.set_gid("%s-%d" % (LABEL_GID, k))
            texts.append(t)
    return texts


def draw_avoidance_circles(ax, world):
    """The circles the reference generator keeps out of: r_v about every
    covering disc, dashed, and a cluster's one enclosing cycle, dash-dot;
    where the obstacles have more covering discs than themselves, the discs
    (a cluster's: its body) dotted.
    Runs written before the generator recorded them: each obstacle's r_v."""
    circles = world.get("avoidance_circles") or []
    on_map = world.get("map") is not None
    thin = on_map or is_cluttered(world)
    if not circles:
        first = True
        for _, o in drawn_obstacles(world):
            if o.get("avoidance_radius") is None:
                continue
            ax.add_patch(Circle(o["center"], o["avoidance_radius"], fill=False, edgecolor="0.35",
                                linestyle="--", lw=0.5 if thin else 1.0, zorder=1,
                                label=r"avoidance circle $r_v$" if first else None))
            first = False
        return
    clusters = cluster_cycles(world)
    first_disc = True
    for k, c in enumerate(circles):
        if k in clusters:
            ax.add_patch(Circle(c["center"], c["r_v"], fill=False, edgecolor="tab:purple", linestyle="-.",
                                lw=0.6 if thin else 1.1, zorder=1,
                                label="cluster cycle (one per cluster)" if k == min(clusters) else None))
        else:
            ax.add_patch(Circle(c["center"], c["r_v"], fill=False, edgecolor="0.5" if thin else "0.35",
                                linestyle="--", lw=0.5 if thin else 0.9, zorder=1,
                                label=r"avoidance circles $r_v$ (per covering disc)" if first_disc else None))
            first_disc = False
        # (on a map, hundreds of covering discs: the image shows the cells)
        if not on_map and len(circles) > len(world["obstacles"]):
            ax.add_patch(Circle(c["center"], c["radius"], fill=False, edgecolor="0.55", linestyle=":",
                                lw=0.7, zorder=1, label="covering discs" if k == 0 else None))


def cluster_cycles(world):
    """Indices of the avoidance circles that are a cluster's one cycle (the
    cluster limit cycle, docs/cluster_limit_cycle.md): summary.json names
    its lowest-index member, and its body (the enclosing circle of the
    members) is larger than that member's covering circle, which no
    covering disc of one obstacle is."""
    radius = {o["name"]: o["radius"] for o in world["obstacles"]}
    return {k for k, c in enumerate(world.get("avoidance_circles") or [])
            if c["obstacle"] in radius and c["radius"] > radius[c["obstacle"]] * (1.0 + 1e-9) + 1e-9}


def targets(world):
    """[(team name or None, (x, y), arrival radius)]: the world's target, or
    with several teams each team's own."""
    if world.get("target") is not None:
        return [(None, world["target"], world.get("arrival_radius") or 0.0)]
    return [(t["name"], t["target"], t["arrival_radius"]) for t in world.get("teams") or []]


def draw_targets(ax, world, ms=14):
    found = targets(world)
    several = len(found) > 1
    for k, (name, (tx, ty), reach) in enumerate(found):
        if reach > 0:
            ax.add_patch(Circle((tx, ty), reach, facecolor="gold", edgecolor="darkgoldenrod", alpha=0.35,
                                zorder=1, label="arrival radius" if k == 0 else None))
        ax.plot([tx], [ty], marker="*", ms=ms, color="darkgoldenrod", mec="k", mew=0.5, ls="none", zorder=6,
                label=("target" if not several else "targets") if k == 0 else None)
        if several:
            ax.annotate("target of %s" % name, (tx, ty), textcoords="offset points", xytext=(6, 6),
                        fontsize=7, zorder=7)


def draw_start(ax, world):
    if world.get("start") is not None:
        ax.plot([world["start"][0]], [world["start"][1]], "ko", markersize=4, zorder=6)


def moving_tracks(world):
    """[(obstacle, track)] of the moving obstacles obstacles.csv has."""
    out = []
    for o in world["obstacles"]:
        track = (world.get("tracks") or {}).get(o["name"]) if o.get("moving") else None
        if track is not None and len(track["x"]):
            out.append((o, track))
    return out


def draw_tracks(ax, world, ends=True, max_points=2000):
    """Moving obstacles' paths (dotted) and, with ends, where each ended
    (its shape outlined, dashed)."""
    for k, (o, track) in enumerate(moving_tracks(world)):
        n = len(track["x"])
        s = slice(None) if n <= max_points else np.unique(np.linspace(0, n - 1, max_points).round().astype(int))
        label = "moving obstacle's path (start filled, end outlined)" if ends else "moving obstacles' paths"
        ax.plot(track["x"][s], track["y"][s], ":", color="0.35" if ends else "0.45", lw=1.0 if ends else 0.8,
                zorder=2 if ends else 1, label=label if k == 0 else None)
        if ends:
            dx, dy = track["x"][-1] - track["x"][0], track["y"][-1] - track["y"][0]
            ax.add_patch(obstacle_patch(o, dx, dy, fill=False, edgecolor="0.3", linestyle="--", lw=1.0, zorder=2))


def draw_world(ax, world, circles=True, labels=True, skip_moving=False, ends=True, target_size=14):
    """The whole world: map, obstacles (named by the label rule), avoidance
    circles, moving obstacles' paths, target(s) (a star of target_size
    points) and start."""
    draw_map(ax, world)
    texts = draw_obstacles(ax, world, skip_moving=skip_moving, labels=labels)
    if circles:
        draw_avoidance_circles(ax, world)
    draw_tracks(ax, world, ends=ends)
    draw_targets(ax, world, ms=target_size)
    draw_start(ax, world)
    return texts


# --------------------------------------------------------------------------
# Axes fit
# --------------------------------------------------------------------------

def world_bounds(world, paths=()):
    """(x0, x1, y0, y1) [m] of the world (obstacles, map, targets with their
    arrival radius, start, moving obstacles' paths, avoidance circles by the
    rule above) and the given paths, each an (xs, ys) pair; None when there
    is nothing."""
    xs, ys = [], []

    def add(x, y):
        x, y = np.asarray(x, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()
        ok = np.isfinite(x) & np.isfinite(y)
        if np.any(ok):
            xs.extend((float(np.min(x[ok])), float(np.max(x[ok]))))
            ys.extend((float(np.min(y[ok])), float(np.max(y[ok]))))

    for _, o in drawn_obstacles(world):
        if o.get("points"):
            add([p[0] for p in o["points"]], [p[1] for p in o["points"]])
        else:
            (cx, cy), r = o["center"], o["radius"]
            add([cx - r, cx + r], [cy - r, cy + r])
    if world.get("map"):
        corners = map_corners(world["map"])
        add([c[0] for c in corners], [c[1] for c in corners])
    for _, (tx, ty), reach in targets(world):
        add([tx - reach, tx + reach], [ty - reach, ty + reach])
    if world.get("start") is not None:
        add([world["start"][0]], [world["start"][1]])
    for o, track in moving_tracks(world):
        add(np.asarray(track["x"]) + np.array([[-o["radius"]], [o["radius"]]]),
            np.asarray(track["y"]) + np.array([[-o["radius"]], [o["radius"]]]))
    for px, py in paths:
        add(px, py)
    if world.get("map") is None and not is_cluttered(world):
        for c in world.get("avoidance_circles") or []:
            (cx, cy), r = c["center"], c["r_v"]
            add([cx - r, cx + r], [cy - r, cy + r])
        if not world.get("avoidance_circles"):
            for _, o in drawn_obstacles(world):
                if o.get("avoidance_radius") is not None:
                    (cx, cy), r = o["center"], o["avoidance_radius"]
                    add([cx - r, cx + r], [cy - r, cy + r])
    if not xs:
        return None
    return min(xs), max(xs), min(ys), max(ys)


def fitted_limits(world, paths=(), pad=0.0, margin_fraction=MARGIN_FRACTION):
    """world_bounds grown by the margin: max(margin_fraction * larger side, pad)."""
    b = world_bounds(world, paths)
    if b is None:
        return -1.0, 1.0, -1.0, 1.0
    x0, x1, y0, y1 = b
    side = max(x1 - x0, y1 - y0, 1e-6)
    m = max(margin_fraction * side, pad)
    # a degenerate side (a straight run along x) gets some height
    if y1 - y0 < 0.1 * side:
        mid = 0.5 * (y0 + y1)
        y0, y1 = mid - 0.05 * side, mid + 0.05 * side
    if x1 - x0 < 0.1 * side:
        mid = 0.5 * (x0 + x1)
        x0, x1 = mid - 0.05 * side, mid + 0.05 * side
    return x0 - m, x1 + m, y0 - m, y1 + m


def fit_axes(ax, limits):
    """Equal scales on exactly these limits; the axes box takes their shape."""
    x0, x1, y0, y1 = limits
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")


def axes_size(limits, max_width, max_height):
    """(width, height) [in] of an axes box with the limits' shape that fits
    in max_width x max_height."""
    x0, x1, y0, y1 = limits
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    if aspect * max_width <= max_height:
        return max_width, aspect * max_width
    return max_height / aspect, max_height


def world_figure(limits, max_width=8.5, max_height=6.5):
    """A figure with one equal-scale axes box of the limits' shape and room
    for the legend: beside it for a tall or square world, under it for a
    wide one. Returns (fig, ax, legend options for ax.legend)."""
    x0, x1, y0, y1 = limits
    wide = (y1 - y0) / max(x1 - x0, 1e-9) < 0.6
    if wide:
        w, h = axes_size(limits, max_width + 1.5, max_height)
        w, h = max(w, 1.0), max(h, 1.6)
        fig = plt.figure(figsize=(w + 1.1, h + 2.6))
        # under the x label: 0.55 in below the axes, whatever their height
        legend = dict(loc="upper center", bbox_to_anchor=(0.5, -0.55 / h), ncol=3, fontsize=8, framealpha=0.85)
    else:
        w, h = axes_size(limits, max_width - 1.0, max_height)
        w, h = max(w, 2.5), max(h, 2.5)
        fig = plt.figure(figsize=(w + 4.0, h + 1.1))
        legend = dict(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, framealpha=0.85)
    ax = fig.add_subplot(1, 1, 1)
    fit_axes(ax, limits)
    return fig, ax, legend
