"""lcform.run, lcform.validate and the Run they give."""

import functools
import json
import os

import numpy as np

from . import _lcform


def _source(scenario, what="scenario"):
    """(kind, source, file_name): a path ("file"), or YAML text ("text") named in messages."""
    if isinstance(scenario, os.PathLike):
        return "file", os.fspath(scenario), os.fspath(scenario)
    if isinstance(scenario, dict):
        # JSON is YAML: the one reader reads it, with the same checks as a file.
        return "text", json.dumps(scenario, allow_nan=False), f"<{what} dict>"
    if isinstance(scenario, str):
        if "\n" in scenario or scenario.lstrip().startswith("{"):
            return "text", scenario, f"<{what} text>"
        return "file", scenario, scenario
    raise TypeError(f"{what}: expected a path, a YAML text or a dict, got {type(scenario).__name__}")


def _yaml_value(value):
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, np.generic):
        return repr(value.item())
    return json.dumps(value, allow_nan=False, default=lambda v: v.tolist() if hasattr(v, "tolist") else str(v))


def _overrides(set):
    """`--set` texts from {key: value}, [(key, value), ...] or ["key=value", ...]."""
    if set is None:
        return []
    if isinstance(set, dict):
        set = set.items()
    out = []
    for item in set:
        if isinstance(item, str):
            out.append(item)
        else:
            key, value = item
            out.append(f"{key}={_yaml_value(value)}")
    return out


def _params(params):
    """(params file, extra --set texts applied before set=): a path, or a dict of overrides."""
    if params is None:
        return "", []
    if isinstance(params, dict):
        return "", _overrides(params)
    return os.fspath(params), []


def _seed(seed):
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) <= 2**64 - 1:
        raise ValueError(f"seed: expected a whole number 0 to 18446744073709551615 (2^64 - 1), got {seed!r}")
    return int(seed)


def _named(columns, key, names):
    columns[key] = np.asarray(names, dtype=str)[columns[key]]


class Run:
    """One run of a scenario, as `lcform run` runs it.

    ``summary``: summary.json as a dict. ``trajectory``, ``leader``,
    ``formation``: the CSV files' columns as numpy arrays (full doubles;
    names as arrays of str; flags as int8). ``resolved_yaml``: the scenario
    with every default filled in. ``write(dir)``: the folder `lcform run`
    writes, all or nothing.
    """

    def __init__(self, handle, warnings=()):
        self._handle = handle
        self.warnings = list(warnings)

    @property
    def status(self):
        return self._handle.status

    @property
    def trajectory_hash(self):
        return self._handle.trajectory_hash

    @property
    def resolved_yaml(self):
        return self._handle.resolved_yaml

    @functools.cached_property
    def robot_names(self):
        return list(self._handle.robot_names())

    @functools.cached_property
    def team_names(self):
        return list(self._handle.team_names())

    @functools.cached_property
    def summary(self):
        return json.loads(self._handle.summary_json())

    @functools.cached_property
    def trajectory(self):
        columns = self._handle.trajectory()
        _named(columns, "robot", self.robot_names)
        _named(columns, "team", self.team_names)
        return columns

    @functools.cached_property
    def leader(self):
        columns = self._handle.leader()
        columns["mode"] = np.asarray(columns["mode"], dtype=str)  # as each team's generator names it
        _named(columns, "team", self.team_names)
        return columns

    @functools.cached_property
    def formation(self):
        columns = self._handle.formation()
        _named(columns, "follower", self.robot_names)
        _named(columns, "leader", self.robot_names)
        _named(columns, "kind", _lcform.kind_names())
        _named(columns, "team", self.team_names)
        return columns

    def to_pandas(self):
        """{"trajectory", "leader", "formation"}: each a pandas DataFrame (needs pandas)."""
        import pandas as pd
        return {name: pd.DataFrame(getattr(self, name)) for name in ("trajectory", "leader", "formation")}

    def report(self):
        """The summary `lcform run` prints."""
        return self._handle.brief_report()

    def write(self, dir, figures=True, format="png", animate=False, gif=False):
        """Writes the run's folder (trajectory.csv, leader.csv, formation.csv,
        summary.json, scenario.resolved.yaml, .lcform-manifest.json, figures)
        as `lcform run --out dir` does: completely or not at all, only into a
        folder lcform made. Raises lcform.OutputRefused before writing anything
        for a folder it may not replace. Returns the folder."""
        dir = os.fspath(dir)
        self._handle.write(dir, figures, format, animate, gif)
        return dir

    def __repr__(self):
        return f"<lcform.Run {self.status}, trajectory hash {self.trajectory_hash}>"


def load(scenario, set=None, params=None, seed=None, max_output_bytes=4e9):
    """The scenario as the run would use it (loaded, overridden, validated);
    raises lcform.ScenarioError."""
    kind, source, name = _source(scenario)
    params_file, params_sets = _params(params)
    return _lcform.load_scenario(kind, source, name, params_sets + _overrides(set), params_file, _seed(seed),
                                 float(max_output_bytes))


def run(scenario, set=None, params=None, seed=None, plugins=(), max_output_bytes=4e9):
    """Runs a scenario (a path, a YAML text or a dict) as `lcform run` does
    and returns the Run. ``set``: overrides as `--set` ({key.path: value});
    ``params``: a parameter file (as `--params`, e.g. a tuned.yaml) or a dict
    applied before ``set``; ``seed``: as `--seed`; ``plugins``: plugin files
    to load first (as `--plugin`). Raises lcform.ScenarioError for a bad
    scenario or override (nothing is run). A Python strategy's exception
    ends the run and is raised again here."""
    if plugins:
        _lcform.load_plugins([os.fspath(p) for p in plugins])
    handle, warnings = load(scenario, set, params, seed, max_output_bytes)
    return Run(_lcform.simulate(handle), warnings)


def validate(file, set=None, params=None):
    """Checks a scenario, suite or tuning file (or a scenario's YAML text or
    dict) without running it, as `lcform validate` does. Returns a dict
    (kind, name, text, warnings); raises lcform.ScenarioError with every
    problem."""
    kind, source, name = _source(file)
    params_file, params_sets = _params(params)
    sets = params_sets + _overrides(set)
    if kind == "file":
        return _lcform.validate_file(source, sets, params_file)
    handle, warnings = _lcform.load_scenario(kind, source, name, sets, params_file, None, 4e9)
    return {"kind": "scenario", "name": handle.name, "text": f"{name}: valid scenario '{handle.name}'",
            "warnings": list(warnings)}
