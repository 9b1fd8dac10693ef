#!/usr/bin/python3
"""Figures for one lcform run directory.

Usage:
    /usr/bin/python3 experiments/plot/plot_run.py RUN_DIR [--out FIG_DIR] [--format png|pdf|svg]

Reads RUN_DIR/{trajectory.csv, leader.csv, formation.csv, summary.json}
(and obstacles.csv, map.png where the run has them) and writes into FIG_DIR
(default RUN_DIR), in the given format (default png):

    paths.png            x-y paths, reference, obstacles (named while there
                         are at most 30), target, snapshots, every avoidance
                         circle the generator uses (the limit cycle's r_v
                         about each covering disc, or a cluster's one
                         cycle), collisions (seed paper Figs. 7-8); the axes
                         fit the world and the paths
    tracking_errors.png  leader tracking errors e1, e2 [m] and e3 [deg] (Fig. 9),
                         the reference's mode as shaded spans with a legend
    distances.png        each l constraint: measured vs set-point (Fig. 10 a-c)
    bearing.png          each psi constraint in degrees (Fig. 10 d)
    displacements.png    consensus dx, dy constraints' errors (consensus laws only)
    speeds.png           per robot v, omega (applied / commanded), wheel speeds

The drawing is lcform_plot's (beside this script). Only the Python standard
library, numpy and matplotlib (Agg) are used, so it runs with Debian 12's
/usr/bin/python3 + python3-matplotlib + python3-numpy.
Exit status: 0 on success, 2 when an input file is missing or malformed.
"""

import argparse
import os
import sys

from lcform_plot import InputError, readers, runs, series
from lcform_plot.output import FORMATS


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot one lcform run directory.")
    ap.add_argument("run_dir", help="directory with trajectory.csv, leader.csv, formation.csv and summary.json")
    ap.add_argument("--out", default=None, help="directory for the figures (default: RUN_DIR)")
    ap.add_argument("--format", default="png", choices=FORMATS, help="figure format (default png)")
    args = ap.parse_args(argv)
    out_dir = args.out or args.run_dir
    try:
        run = readers.read_run(args.run_dir)
        os.makedirs(out_dir, exist_ok=True)
    except InputError as exc:
        print("plot_run.py: error: %s" % exc, file=sys.stderr)
        return 2
    except OSError as exc:
        print("plot_run.py: error: cannot create %s: %s" % (out_dir, exc), file=sys.stderr)
        return 2

    fmt, written = args.format, []
    runs.fig_paths(run, out_dir, fmt, written)
    # with several teams the tracking figure shows the first team's leader
    first_team = readers.rows_of(run["leader"], readers.team_rows(run["leader"])[0][1])
    series.fig_tracking(first_team, out_dir, fmt, written)
    series.fig_distances(run["form"], out_dir, fmt, written)
    series.fig_bearing(run["form"], out_dir, fmt, written)
    series.fig_displacements(run["form"], out_dir, fmt, written)
    series.fig_speeds(run["traj"], run["summary"], out_dir, fmt, written)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
