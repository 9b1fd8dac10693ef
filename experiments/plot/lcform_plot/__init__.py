"""The figure library of lcform's plot scripts (experiments/plot/*.py).

One reader of lcform's output files and one way to draw each thing, so that
plot_run.py, plot_compare.py, animate.py, plot_tuning.py and
plot_string_stability.py draw the same world the same way:

    readers     every file an lcform run, compare or tune writes that a
                figure reads (trajectory.csv, leader.csv, formation.csv,
                obstacles.csv, summary.json, map.png; results.csv,
                paths/*.world.json, paths/*.csv; history.csv, report.json)
    world       the world: map, circle/box/polygon obstacles (labelled only
                where the labels can be read), avoidance and cluster cycles,
                moving obstacles' paths, the target(s); the axes fitted to it
    runs        robots' paths, start poses and reference paths
    formations  formation snapshots: footprints, headings, links, time stamps
    series      the time-series figures of one run (errors, constraints, speeds)
    stats       the statistics figures of a compare (success rates, boxes)
    output      figure format and saving

The scripts put their own folder on sys.path (Python does for a script run
by path), so the package is found beside them, in the source tree and in the
installed share/lcform/plot/ alike. Only the Python standard library, numpy
and matplotlib (Agg) are used: Debian 12's /usr/bin/python3 with
python3-matplotlib and python3-numpy.
"""

try:  # the figures draw off-screen (Agg); readers alone need only numpy
    import matplotlib

    matplotlib.use("Agg")
except ImportError:
    pass

from .readers import InputError  # noqa: E402

__all__ = ["InputError"]
