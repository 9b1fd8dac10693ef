"""lcform.compare and the Comparison it gives."""

import csv
import functools
import io
import os

import numpy as np

from . import _lcform
from ._run import _overrides, _source


# Columns that are text even where every cell reads as a number.
_TEXT_COLUMNS = {"trajectory_hash", "method", "family", "status", "reason", "follower", "leader", "kind"}


def _table(text):
    """A CSV text as {column: numpy array}: numbers as float (an empty cell,
    a figure that was not measured, is NaN), other columns as str."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        if name in _TEXT_COLUMNS:
            out[name] = np.array(cells, dtype=str)
            continue
        try:
            out[name] = np.array([float(c) if c != "" else np.nan for c in cells], dtype=float)
        except ValueError:
            out[name] = np.array(cells, dtype=str)
    return out


class Comparison:
    """The results of a suite, as `lcform compare` computes them.

    ``results``: results.csv as {column: numpy array} (one row per episode);
    ``formation_errors`` and ``stats`` likewise; ``report_md``: report.md;
    ``*_csv``: the files' texts. ``write(dir)``: the folder `lcform compare`
    writes, all or nothing.
    """

    def __init__(self, handle):
        self._handle = handle

    @functools.cached_property
    def results_csv(self):
        return self._handle.results_csv()

    @functools.cached_property
    def stats_csv(self):
        return self._handle.stats_csv()

    @functools.cached_property
    def formation_errors_csv(self):
        return self._handle.formation_errors_csv()

    @functools.cached_property
    def report_md(self):
        return self._handle.report_markdown()

    @functools.cached_property
    def results(self):
        return _table(self.results_csv)

    @functools.cached_property
    def stats(self):
        return _table(self.stats_csv)

    @functools.cached_property
    def formation_errors(self):
        return _table(self.formation_errors_csv)

    @property
    def timing_columns(self):
        """The columns of results that depend on the machine and the worker count."""
        return list(self._handle.timing_columns())

    @property
    def jobs(self):
        return self._handle.jobs

    @property
    def wall_time(self):
        return self._handle.wall_time

    def to_pandas(self):
        """results.csv as a pandas DataFrame (needs pandas)."""
        import pandas as pd
        return pd.read_csv(io.StringIO(self.results_csv))

    def write(self, dir, figures=True, format="png"):
        dir = os.fspath(dir)
        self._handle.write(dir, figures, format)
        return dir

    def __repr__(self):
        n = len(next(iter(self.results.values()), []))
        return f"<lcform.Comparison {n} episodes on {self.jobs} worker(s)>"


def compare(suite, jobs=None, shard=None, progress=None, set=None, scenario_set=None, seeds=None):
    """Runs every method of a suite (a path, a YAML text or a dict) on every
    seed of its families, as `lcform compare` does. ``jobs``: worker threads
    (None: the suite's; 0: every core; the results do not depend on it, also
    with Python strategies, which take turns under the interpreter lock);
    ``progress(done, total)`` after each episode; ``set``/``scenario_set``:
    as `--set`/`--scenario-set`; ``seeds``: as `--seeds`. Raises
    lcform.ScenarioError for a bad suite (nothing run)."""
    if shard is not None:
        raise NotImplementedError("shard=: this lcform has no sharded compare yet (issue 13); nothing was run")
    kind, source, name = _source(suite, "suite")
    handle = _lcform.load_suite(kind, source, name, _overrides(set), _overrides(scenario_set), int(seeds or 0))
    if jobs is not None and (isinstance(jobs, bool) or not 0 <= int(jobs) <= 1024):
        raise ValueError(f"jobs: must be 0 (every core) to 1024, got {jobs!r}")
    return Comparison(_lcform.run_suite(handle, -1 if jobs is None else int(jobs), progress))
