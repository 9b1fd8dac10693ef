#!/usr/bin/python3
"""String stability along chains: the `string_stability` entries of the
summary.json of one or more `lcform run` output folders (the first
chain-like team of each), drawn against the robot's place along the chain:
the peak yaw rate |omega| of every robot, the ratio of each follower's peak
yaw rate to its predecessor's, and the peak formation error (the leader's:
its tracking position error). A figure that was not measured (null) is not
drawn. README "String stability of chains" has the commands that made
docs/img/string_stability.png.

Usage: plot_string_stability.py DIR [DIR ...] --out FILE [--label TEXT ...]
       [--gain G] (a dashed line at the ratio G, e.g. l / d = 4)
"""
import argparse
import sys

from lcform_plot import InputError, readers
import matplotlib.pyplot as plt  # noqa: E402  (after lcform_plot chose Agg)


def series(team, key):
    """(depth, value) of every robot whose `key` was measured, in depth order."""
    points = [(r["depth"], r[key]) for r in team["robots"] if r[key] is not None]
    return [p[0] for p in points], [p[1] for p in points]


def main(folders, out, labels, gain):
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 9.0), sharex=True)
    for i, folder in enumerate(folders):
        summary, team = readers.read_chain(folder)
        outcome = summary["outcome"]
        label = labels[i] if i < len(labels) else summary["scenario"]["name"]
        label += " (%s at %.2f s; from %.1f s)" % (outcome["status"], outcome["end_time"], team["from"])
        style = dict(marker=".", markersize=4, linewidth=1, color="C%d" % i, label=label)
        x, y = series(team, "peak_yaw_rate")
        x, y = zip(*[(a, b) for a, b in zip(x, y) if b > 0]) if any(b > 0 for b in y) else ([], [])
        axes[0].plot(x, y, **style)
        x, y = series(team, "yaw_rate_ratio")
        axes[1].plot(x, y, **style)
        x, y = series(team, "peak_error")
        x, y = zip(*[(a, b) for a, b in zip(x, y) if b > 0]) if any(b > 0 for b in y) else ([], [])
        axes[2].plot(x, y, **style)
    axes[0].set_yscale("log")
    axes[0].set_ylabel("peak |omega| [rad/s]")
    axes[0].set_title("String stability along a chain")
    axes[1].set_ylabel("peak |omega| / predecessor's")
    if gain:
        axes[1].axhline(gain, color="0.4", linestyle="--", linewidth=0.8)
        axes[1].annotate("l / d = %g" % gain, (1.0, gain), xycoords=("axes fraction", "data"),
                         textcoords="offset points", xytext=(-4, 3), ha="right", fontsize=8, color="0.3")
    axes[1].axhline(1.0, color="0.6", linestyle=":", linewidth=0.8)
    axes[2].set_yscale("log")
    axes[2].set_ylabel("peak error [m]\n(leader: tracking)")
    axes[2].set_xlabel("robot's place along the chain (links from the leader)")
    for ax in axes:
        ax.grid(True, which="major", alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(usage=__doc__)
    parser.add_argument("dirs", nargs="+")
    parser.add_argument("--out", required=True)
    parser.add_argument("--label", action="append", default=[])
    parser.add_argument("--gain", type=float, default=None)
    args = parser.parse_args()
    try:
        main(args.dirs, args.out, args.label, args.gain)
    except (InputError, KeyError, TypeError) as exc:
        print("plot_string_stability.py: error: %s" % exc, file=sys.stderr)
        sys.exit(2)
