"""The figure library (experiments/plot/lcform_plot): the obstacle label rule
and the axes fit, on worlds drawn with the library and on plot_run.py's
paths figure of a synthetic run folder (make_sample_run.py) with its
obstacles replaced.

Label rule: a world of at most world.MAX_LABELLED_OBSTACLES obstacles has
every obstacle named; a cluttered one (300 discs) none. Axes fit: the limits
hold every obstacle and lie within the margin of the world's bounding box
(obstacles, target, paths), not a mostly empty frame."""

import json
import math
import pathlib
import random
import subprocess
import sys

import pytest

PLOT = pathlib.Path(__file__).resolve().parent.parent.parent / "experiments" / "plot"
sys.path.insert(0, str(PLOT))

matplotlib = pytest.importorskip("matplotlib")
from lcform_plot import readers, world  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

PYTHON = "/usr/bin/python3"


def discs(count, seed, side=20.0):
    """count named circle obstacles, radii 0.05-0.2 m, in a side x side field
    right of x = 1 (every random choice from `seed`)."""
    rng = random.Random(seed)
    return [{"name": "clutter_%03d" % k, "center": (1.0 + rng.uniform(0, side), rng.uniform(-side / 2, side / 2)),
             "radius": rng.uniform(0.05, 0.2), "avoidance_radius": None, "points": None, "moving": False}
            for k in range(count)]


def a_world(obstacles, target=(22.0, 0.5)):
    return {"obstacles": obstacles, "map": None, "avoidance_circles": [], "target": target, "arrival_radius": 0.1,
            "teams": [], "start": (0.0, 0.0), "tracks": {}}


def drawn_labels(ax):
    return [t for t in ax.texts if (t.get_gid() or "").startswith(world.LABEL_GID + "-")]


def draw(w, paths):
    fig, ax = plt.subplots()
    world.draw_world(ax, w)
    limits = world.fitted_limits(w, paths)
    world.fit_axes(ax, limits)
    return fig, ax, limits


def bounding_box(w, paths):
    xs, ys = [], []
    for o in w["obstacles"]:
        (cx, cy), r = o["center"], o["radius"]
        xs += [cx - r, cx + r]
        ys += [cy - r, cy + r]
    tx, ty = w["target"]
    xs += [tx - w["arrival_radius"], tx + w["arrival_radius"], w["start"][0]]
    ys += [ty - w["arrival_radius"], ty + w["arrival_radius"], w["start"][1]]
    for px, py in paths:
        xs += list(px)
        ys += list(py)
    return min(xs), max(xs), min(ys), max(ys)


def expect_fit(ax, box):
    """The axes hold the box and reach beyond it by at most the margin."""
    x0, x1, y0, y1 = box
    margin = world.MARGIN_FRACTION * max(x1 - x0, y1 - y0)
    (ax0, ax1), (ay0, ay1) = ax.get_xlim(), ax.get_ylim()
    assert ax0 <= x0 and ax1 >= x1 and ay0 <= y0 and ay1 >= y1
    assert x0 - ax0 <= margin * 1.0001 and ax1 - x1 <= margin * 1.0001
    assert y0 - ay0 <= margin * 1.0001 and ay1 - y1 <= margin * 1.0001


def test_a_cluttered_world_names_no_obstacle_and_fits_its_axes():
    w = a_world(discs(300, seed=24))
    path = ([0.0, 5.0, 12.0, 22.0], [0.0, 1.0, -0.5, 0.5])
    fig, ax, _ = draw(w, [path])
    assert drawn_labels(ax) == []
    assert len(ax.patches) >= 300   # every disc is drawn all the same
    expect_fit(ax, bounding_box(w, [path]))
    plt.close(fig)


def test_a_few_obstacles_are_named():
    w = a_world(discs(5, seed=7), target=(6.0, 0.0))
    fig, ax, _ = draw(w, [])
    assert sorted(t.get_text() for t in drawn_labels(ax)) == ["clutter_%03d" % k for k in range(5)]
    expect_fit(ax, bounding_box(w, []))
    plt.close(fig)


def test_the_label_rule_turns_at_its_bound():
    assert len(world.labelled_obstacles(a_world(discs(world.MAX_LABELLED_OBSTACLES, 1)))) == \
        world.MAX_LABELLED_OBSTACLES
    assert world.labelled_obstacles(a_world(discs(world.MAX_LABELLED_OBSTACLES + 1, 1))) == []


def sample_run(tmp_path, count):
    """make_sample_run.py's folder with its one obstacle replaced by `count` discs."""
    run = tmp_path / ("run%d" % count)
    subprocess.run([PYTHON, str(PLOT / "make_sample_run.py"), str(run), "--duration", "20"], check=True,
                   stdout=subprocess.DEVNULL)
    summary = json.loads((run / "summary.json").read_text())
    summary["world"]["obstacles"] = [{"name": o["name"], "type": "circle", "center": list(o["center"]),
                                      "radius": o["radius"], "avoidance_radius": None}
                                     for o in discs(count, seed=count, side=6.0)]
    (run / "summary.json").write_text(json.dumps(summary))
    return run


@pytest.mark.parametrize("count", [5, 300])
def test_plot_run_paths_figure_follows_the_label_rule(tmp_path, count):
    run = sample_run(tmp_path, count)
    subprocess.run([PYTHON, str(PLOT / "plot_run.py"), str(run), "--format", "svg"], check=True,
                   stdout=subprocess.DEVNULL)
    svg = (run / "paths.svg").read_text()
    named = [k for k in range(count) if 'id="%s-%d"' % (world.LABEL_GID, k) in svg]
    assert named == (list(range(count)) if count <= world.MAX_LABELLED_OBSTACLES else [])
    # the axes (read back the way the figure reads the folder) fit the world
    data = readers.read_run(str(run))
    robots = readers.run_robots(data["traj"], data["summary"])
    paths = [(r["x"], r["y"]) for r in robots] + [(data["leader"]["x_r"], data["leader"]["y_r"])]
    x0, x1, y0, y1 = world.world_bounds(data["summary"], paths)
    lx0, lx1, ly0, ly1 = world.fitted_limits(data["summary"], paths, pad=0.1)
    for o in data["summary"]["obstacles"]:
        (cx, cy), r = o["center"], o["radius"]
        assert lx0 <= cx - r and cx + r <= lx1 and ly0 <= cy - r and cy + r <= ly1
    margin = max(world.MARGIN_FRACTION * max(x1 - x0, y1 - y0), 0.1)
    assert math.isclose(x0 - lx0, margin) and math.isclose(lx1 - x1, margin)


def test_cluster_cycles_are_drawn_apart_from_covering_discs_circles():
    # summary.json of a cluster limit-cycle run (lcform run paper.yaml with
    # cluster: true, three discs merged, a wall covered by two discs): the
    # cluster's one cycle names its first member, its body larger than it.
    w = a_world([{"name": "a", "center": (3.0, -0.3), "radius": 0.2, "avoidance_radius": 0.88, "points": None,
                  "moving": False},
                 {"name": "b", "center": (3.3, 0.0), "radius": 0.2, "avoidance_radius": 0.88, "points": None,
                  "moving": False},
                 {"name": "wall", "center": (4.5, 0.5), "radius": 0.51, "avoidance_radius": 0.54,
                  "points": [(4.4, 0.0), (4.6, 0.0), (4.6, 1.0), (4.4, 1.0)], "moving": False}], target=(6.0, 0.0))
    w["avoidance_circles"] = [{"obstacle": "a", "center": (3.02, -0.02), "radius": 0.48, "r_v": 0.88},
                              {"obstacle": "wall", "center": (4.5, 0.2), "radius": 0.14, "r_v": 0.54},
                              {"obstacle": "wall", "center": (4.5, 0.8), "radius": 0.14, "r_v": 0.54}]
    assert world.cluster_cycles(w) == {0}
    fig, ax, limits = draw(w, [])
    by_label = {p.get_label(): p for p in ax.patches}
    assert "cluster cycle (one per cluster)" in by_label
    assert by_label["cluster cycle (one per cluster)"].get_radius() == 0.88
    assert r"avoidance circles $r_v$ (per covering disc)" in by_label
    # few obstacles: the whole cycles are in the frame
    assert limits[2] <= -0.02 - 0.88 and limits[3] >= 0.8 + 0.54
    plt.close(fig)
