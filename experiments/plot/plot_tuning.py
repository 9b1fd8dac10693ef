#!/usr/bin/python3
"""cost.png of an `lcform tune` output folder: training cost of every
evaluation, the best so far, and the held-out test cost at its checkpoints,
against the number of training-set evaluations (log scale of cost).

Usage: plot_tuning.py DIR [--format png|pdf|svg]
       (reads DIR/history.csv and DIR/report.json, writes DIR/cost.<format>)
"""
import argparse
import sys

from lcform_plot import InputError, readers
from lcform_plot.output import FORMATS, save
import matplotlib.pyplot as plt  # noqa: E402  (after lcform_plot chose Agg)


def main(folder, fmt="png"):
    history = readers.read_tuning(folder)
    report, ev, train, best, test = (history[k] for k in ("report", "evaluation", "train", "best", "test"))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(ev, train, ".", color="0.6", markersize=3, label="training cost, each evaluation")
    ax.plot(ev, best, "-", color="C0", label="training cost, best so far")
    if test:
        ax.plot([t[0] for t in test], [t[1] for t in test], "o-", color="C3", markersize=4,
                label="held-out test cost")
    ax.set_yscale("log")
    ax.set_xlabel("training-set evaluations")
    ax.set_ylabel("cost (sum of squared residuals)")
    ax.set_title("%s: %s %s, %.1f s" % (report["name"], report["backend"], report["algorithm"],
                                        report["wall_time_s"]))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    save(fig, folder, "cost.png", fmt, dpi=120)
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(usage=__doc__)
    parser.add_argument("dir")
    parser.add_argument("--format", default="png", choices=FORMATS)
    args = parser.parse_args()
    try:
        sys.exit(main(args.dir, args.format))
    except InputError as exc:
        print("plot_tuning.py: error: %s" % exc, file=sys.stderr)
        sys.exit(2)
