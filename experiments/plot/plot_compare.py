#!/usr/bin/python3
"""Plots of one `lcform compare` output folder.

Usage:
    /usr/bin/python3 experiments/plot/plot_compare.py DIR [--out FIG_DIR] [--format png|pdf|svg]

Reads DIR/results.csv and DIR/paths/ and writes into FIG_DIR (default DIR),
in the given format (default png):

    success_rates.png         success rate per family and method over the
                              seeds with a possible world, with the Wilson
                              95% interval as error bars
    box_path_length.png       leader path length [m] of the reached episodes
    box_time_to_target.png    time to target [s] of the reached episodes
    box_min_clearance.png     minimum obstacle clearance [m] of every episode that ran
    box_formation_error.png   maximum formation (distance) error [mm]
    box_danger_time.png       share of time in the danger zone
    box_rms_jerk.png          RMS jerk of the leader [m/s^3]
    paths_<family>.png        the methods' leader paths on the first saved
                              seeds of each family, with the obstacles, the
                              formation (every robot's footprint) every few
                              seconds, and markers where a robot first
                              collided and where a stuck or timed-out run ended

Every box shows its n under it. world_invalid episodes are left out.

The drawing is lcform_plot's (beside this script). Only the Python standard
library, numpy and matplotlib (Agg) are used, so it runs with Debian 12's
/usr/bin/python3 + python3-matplotlib + python3-numpy.
Exit status: 0 on success, 2 when an input file is missing or malformed.
"""

import argparse
import os
import sys

from lcform_plot import InputError, readers, stats
from lcform_plot.episodes import fig_family_paths
from lcform_plot.output import FORMATS

BOXES = [  # column, reached episodes only, y label, file
    ("path_length_m", True, "leader path length [m] (reached)", "box_path_length.png"),
    ("time_to_target_s", True, "time to target [s] (reached)", "box_time_to_target.png"),
    ("min_obstacle_clearance_m", False, "min obstacle clearance [m]", "box_min_clearance.png"),
    ("max_formation_error_mm", False, "max formation error [mm]", "box_formation_error.png"),
    ("danger_time_share", False, "share of time in the danger zone", "box_danger_time.png"),
    ("rms_jerk_m_per_s3", False, "RMS jerk of the leader [m/s$^3$]", "box_rms_jerk.png"),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="an `lcform compare` output folder")
    parser.add_argument("--out", help="where to write the figures (default: DIR)")
    parser.add_argument("--format", default="png", choices=FORMATS, help="figure format")
    args = parser.parse_args()
    out, fmt = args.out or args.dir, args.format
    try:
        rows = readers.read_results(os.path.join(args.dir, "results.csv"))
        methods = stats.ordered(r["method"] for r in rows)
        families = stats.ordered(r["family"] for r in rows)
        os.makedirs(out, exist_ok=True)
        stats.plot_success(rows, methods, families, out, fmt)
        for column, reached_only, ylabel, name in BOXES:
            stats.plot_box(rows, methods, families, column, reached_only, ylabel, name, out, fmt)
        fig_family_paths(os.path.join(args.dir, "paths"), rows, methods, families, out, fmt)
    except InputError as e:
        print("plot_compare.py: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
