"""lcform.tune and the Tuning it gives."""

import functools
import json
import os

from . import _lcform
from ._run import _overrides


class Tuning:
    """The outcome of `lcform tune`: ``report`` (report.json as a dict),
    ``tuned`` ({scenario key: tuned value}, ready for run(set=...)),
    ``tuned_yaml`` (tuned.yaml's text, ready for run(params=...)), and
    ``write(dir)``: the folder `lcform tune` writes, all or nothing."""

    def __init__(self, handle):
        self._handle = handle

    @functools.cached_property
    def report(self):
        return json.loads(self._handle.report_json())

    @functools.cached_property
    def tuned(self):
        return dict(self._handle.tuned_values())

    @functools.cached_property
    def tuned_yaml(self):
        return self._handle.tuned_yaml()

    @functools.cached_property
    def history_csv(self):
        return self._handle.history_csv()

    def brief_report(self):
        return self._handle.brief_report()

    def write(self, dir, figures=True, format="png"):
        dir = os.fspath(dir)
        self._handle.write(dir, figures, format)
        return dir

    def __repr__(self):
        return f"<lcform.Tuning {self.tuned}>"


def tune(file, set=None, params=None, jobs=None, progress=None):
    """Tunes the parameters of a tuning file, as `lcform tune` does.
    ``set``: overrides of the tuning file's keys (as `--set`); ``params``: a
    file of scenario overrides (as `--params`); ``jobs``: scenarios in
    parallel (None: backend.threads); ``progress(dict)`` after each
    iteration or evaluation. Strategies written in Python are differentiated
    by central differences (report["parameters"][i]["reason"] says so).
    Raises lcform.ScenarioError for a bad file (nothing run)."""
    return Tuning(_lcform.tune(os.fspath(file), _overrides(set), "" if params is None else os.fspath(params),
                               -1 if jobs is None else int(jobs), progress))
