#!/usr/bin/python3
"""A video of one lcform run directory.

Usage:
    /usr/bin/python3 experiments/plot/animate.py RUN_DIR --out FILE [--gif] [--fps N]

Reads RUN_DIR/{trajectory.csv, leader.csv, summary.json} (and obstacles.csv,
map.png where the run has them) and writes FILE:
an H.264 MP4 (ffmpeg, libx264), or with --gif a GIF (ffmpeg's palette
filters). Simulated time runs at real speed: frame k shows the recorded
frame nearest to t0 + k / fps. Each frame shows every robot's footprint and
heading, its trail so far, the reference point and its trail, the
obstacles, the avoidance circles (the limit cycle's r_v about every
covering disc; those of the active obstacle highlighted), the target and
the time with the reference's mode.

The world is drawn by lcform_plot (beside this script), as in paths.png.
Speed: the static picture is drawn once and each frame only redraws the
moving artists onto a copy of it (matplotlib blitting); the raw RGBA frames
go through a pipe to one single-threaded ffmpeg. Only the Python standard
library, numpy, matplotlib (Agg) and Debian's ffmpeg are used.
Exit status: 0 on success, 2 when an input file is missing or malformed or
ffmpeg fails.
"""

import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from lcform_plot import InputError, readers, world
from lcform_plot.output import colour_cycle
import matplotlib.pyplot as plt  # noqa: E402  (after lcform_plot chose Agg)
from matplotlib.patches import Circle  # noqa: E402

WIDTH, HEIGHT = 8.0, 6.0             # inches
DPI, GIF_DPI = 100, 80               # MP4 800 x 600 pixels (even, for yuv420p), GIF 640 x 480


def read_run(run_dir):
    """The run as frames: every robot's pose per recorded step, each team's
    reference, the world (readers.read_run's summary)."""
    run = readers.read_run(run_dir, formation=False)
    summary, leader = run["summary"], run["leader"]
    robots = readers.run_robots(run["traj"], summary)
    if not robots or run["traj"]["_n"] == 0:
        raise InputError("%s: no robots or no trajectory rows" % run_dir)
    if len({len(r["t"]) for r in robots}) != 1:
        raise InputError("%s: trajectory.csv rows are not a whole number of frames of %d robots"
                         % (run_dir, len(robots)))
    # Several teams: one reference per team (rows of every team at each step);
    # the clock and the active circle follow the first team.
    refs = []
    for _, rows in readers.team_rows(leader):
        refs.append({"t": leader["t"][rows], "x": leader["x_r"][rows], "y": leader["y_r"][rows],
                     "mode": leader["mode"][rows], "active": leader["obstacle"][rows].astype(int)})
    if not refs or len(refs[0]["t"]) == 0:
        raise InputError("%s: leader.csv has no rows" % os.path.join(run_dir, "leader.csv"))
    return {
        "summary": summary,
        "robots": [r["name"] for r in robots],
        "radius": [r["radius"] for r in robots],
        "t": robots[0]["t"],
        "x": np.stack([r["x"] for r in robots], axis=1),
        "y": np.stack([r["y"] for r in robots], axis=1),
        "theta": np.stack([r["theta"] for r in robots], axis=1),
        "refs": refs,
        "ref_t": refs[0]["t"],
        "mode": refs[0]["mode"],
        "active": refs[0]["active"],
    }


def extent(run):
    """The world's fitted limits, grown to the video's aspect ratio."""
    paths = [(run["x"], run["y"])] + [(r["x"], r["y"]) for r in run["refs"]]
    x0, x1, y0, y1 = world.fitted_limits(run["summary"], paths, pad=2.0 * max(run["radius"]))
    # keep the figure's aspect ratio with equal axes
    want = (WIDTH * 0.92) / (HEIGHT * 0.86)
    w, h = x1 - x0, y1 - y0
    if w / h < want:
        grow = (h * want - w) / 2
        x0, x1 = x0 - grow, x1 + grow
    else:
        grow = (w / want - h) / 2
        y0, y1 = y0 - grow, y1 + grow
    return x0, x1, y0, y1


def ffmpeg_command(out, fps, gif, size):
    base = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
            "-s", "%dx%d" % size, "-r", str(fps), "-i", "-", "-threads", "1"]
    if gif:
        # Lossless intermediate; the palette passes run on it afterwards.
        return base + ["-c:v", "libx264rgb", "-preset", "ultrafast", "-qp", "0", out]
    return base + ["-c:v", "libx264", "-preset", "veryfast", "-crf", "23", "-pix_fmt", "yuv420p",
                   "-movflags", "+faststart", "-f", "mp4", out]


def run_ffmpeg(args):
    proc = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if proc.returncode != 0:
        raise InputError("ffmpeg failed: %s" % proc.stderr.decode(errors="replace").strip())


def animate(run, out, fps, gif):
    summary = run["summary"]
    fig = plt.figure(figsize=(WIDTH, HEIGHT), dpi=GIF_DPI if gif else DPI)
    ax = fig.add_axes([0.07, 0.08, 0.9, 0.86])
    x0, x1, y0, y1 = extent(run)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_title("%s: %s" % (summary["scenario"], summary["status"]), fontsize=10)
    # Static: the world (map, obstacles, every avoidance circle, the target,
    # moving obstacles' paths dotted). A moving obstacle itself is drawn each
    # frame where obstacles.csv has it.
    world.draw_world(ax, summary, skip_moving=True, ends=False)
    ax.set_xlim(x0, x1)   # the map image must not move the limits
    ax.set_ylim(y0, y1)
    moving_obstacles = []
    for o, track in world.moving_tracks(summary):
        patch = world.obstacle_patch(o, facecolor="0.4", edgecolor="0.2", zorder=2, animated=True)
        ax.add_patch(patch)
        moving_obstacles.append((o, track, patch))
    circles = summary["avoidance_circles"]
    names = [o["name"] for o in summary["obstacles"]]
    colours = colour_cycle()
    n = len(run["robots"])
    # Moving artists, drawn over the cached background each frame.
    trails = [ax.plot([], [], color=colours[i % len(colours)], lw=2.0 if i == 0 else 1.1, zorder=3,
                      animated=True)[0] for i in range(n)]
    ref_trails = [ax.plot([], [], "k--", lw=0.9, zorder=3, animated=True)[0] for _ in run["refs"]]
    ref_points = [ax.plot([], [], "o", color="k", ms=4, zorder=6, animated=True)[0] for _ in run["refs"]]
    bodies = [Circle((0, 0), run["radius"][i], facecolor=colours[i % len(colours)], edgecolor="k", lw=0.6,
                     alpha=0.75, zorder=5, animated=True) for i in range(n)]
    for b in bodies:
        ax.add_patch(b)
    headings = [ax.plot([], [], color="k", lw=1.2, zorder=6, animated=True)[0] for _ in range(n)]
    active = [Circle(c["center"], c["r_v"], fill=False, edgecolor="crimson", lw=1.6, zorder=2, animated=True)
              for c in circles]
    for a in active:
        ax.add_patch(a)
    clock = ax.text(0.01, 0.99, "", transform=ax.transAxes, ha="left", va="top", fontsize=10, zorder=7,
                    bbox=dict(facecolor="white", alpha=0.8, lw=0), animated=True)
    moving = (trails + ref_trails + ref_points + [m[2] for m in moving_obstacles] + bodies + headings + active +
              [clock])
    # Legend once, in the static picture.
    ax.plot([], [], "k--", lw=0.9, label="reference")
    ax.plot([], [], color="crimson", lw=1.6, label="active $r_v$")
    for i, name in enumerate(run["robots"]):
        ax.plot([], [], color=colours[i % len(colours)], lw=2, label=name)
    ax.legend(loc="upper right", fontsize=7, framealpha=0.85)

    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    size = canvas.get_width_height()
    t = run["t"]
    times = np.arange(t[0], t[-1] + 1e-9, 1.0 / fps)
    frame_of = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    ref_of = np.clip(np.searchsorted(run["ref_t"], times), 0, len(run["ref_t"]) - 1)
    refs_of = [np.clip(np.searchsorted(r["t"], times), 0, len(r["t"]) - 1) for r in run["refs"]]
    tracks_of = [np.clip(np.searchsorted(tr["t"], times), 0, len(tr["t"]) - 1) for _, tr, _ in moving_obstacles]
    # Trails are thinned to at most ~4 points per video frame, whatever the step.
    stride = max(1, int(len(t) / max(1, len(times)) / 4))

    target = out if not gif else os.path.join(tempfile.mkdtemp(prefix="lcform-gif-"), "frames.mkv")
    proc = subprocess.Popen(ffmpeg_command(target, fps, gif, size), stdin=subprocess.PIPE,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        for f, k in enumerate(frame_of):
            canvas.restore_region(background)
            for i in range(n):
                trails[i].set_data(run["x"][:k + 1:stride, i], run["y"][:k + 1:stride, i])
                x, y, th = run["x"][k, i], run["y"][k, i], run["theta"][k, i]
                bodies[i].center = (x, y)
                r = run["radius"][i]
                headings[i].set_data([x, x + 1.8 * r * math.cos(th)], [y, y + 1.8 * r * math.sin(th)])
            kr = int(ref_of[f])
            for r, trail, point, of in zip(run["refs"], ref_trails, ref_points, refs_of):
                j = int(of[f])
                trail.set_data(r["x"][:j + 1:stride], r["y"][:j + 1:stride])
                point.set_data([r["x"][j]], [r["y"][j]])
            for (o, tr, patch), of in zip(moving_obstacles, tracks_of):
                j = int(of[f])
                dx, dy = tr["x"][j] - tr["x"][0], tr["y"][j] - tr["y"][0]
                if o.get("points"):
                    patch.set_xy([(px + dx, py + dy) for px, py in o["points"]])
                else:
                    patch.set_center((o["center"][0] + dx, o["center"][1] + dy))
            act = run["active"][kr]
            act_name = names[act] if 0 <= act < len(names) else None
            for c, a in zip(circles, active):
                a.set_visible(act_name is not None and c["obstacle"] == act_name)
            clock.set_text("t = %5.2f s   %s" % (t[k], run["mode"][kr]))
            for a in moving:
                ax.draw_artist(a)
            proc.stdin.write(canvas.buffer_rgba())
        proc.stdin.close()
        err = proc.stderr.read()
        if proc.wait() != 0:
            raise InputError("ffmpeg failed: %s" % err.decode(errors="replace").strip())
    except BrokenPipeError:
        err = proc.stderr.read()
        proc.wait()
        raise InputError("ffmpeg failed: %s" % err.decode(errors="replace").strip())
    finally:
        plt.close(fig)
    if gif:
        folder = os.path.dirname(target)
        try:
            # The palette from every 8th frame (the picture changes little between frames).
            palette = os.path.join(folder, "palette.png")
            run_ffmpeg(["ffmpeg", "-y", "-loglevel", "error", "-threads", "1", "-i", target,
                        "-vf", r"select=not(mod(n\,8)),palettegen=stats_mode=diff", palette])
            run_ffmpeg(["ffmpeg", "-y", "-loglevel", "error", "-threads", "1", "-i", target, "-i", palette,
                        "-lavfi", "[0:v][1:v] paletteuse=dither=bayer:bayer_scale=4",
                        "-loop", "0", "-f", "gif", out])
        finally:
            shutil.rmtree(folder, ignore_errors=True)
    return len(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Render one lcform run directory as a video.")
    ap.add_argument("run_dir")
    ap.add_argument("--out", required=True, help="the video file to write")
    ap.add_argument("--gif", action="store_true", help="a GIF instead of an MP4")
    ap.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    args = ap.parse_args(argv)
    if shutil.which("ffmpeg") is None:
        print("animate.py: error: ffmpeg not found (apt-get install ffmpeg)", file=sys.stderr)
        return 2
    try:
        run = read_run(args.run_dir)
        frames = animate(run, args.out, args.fps, args.gif)
    except InputError as exc:
        print("animate.py: error: %s" % exc, file=sys.stderr)
        return 2
    print("%s: %d frames at %d fps" % (args.out, frames, args.fps))
    return 0


if __name__ == "__main__":
    sys.exit(main())
