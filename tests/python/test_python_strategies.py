"""Strategies written in Python, in run, compare and tune: a Python l-psi
law that does the built-in law's arithmetic gives the built-in run bit for
bit; compare gives the same results with one and two worker threads and
with two worker processes; an
exception in a Python law ends the run and is raised."""

import math

import pytest

import lcform
from lpsi_law import PythonSeparationBearing


@pytest.fixture(scope="module", autouse=True)
def registered():
    if "py_lpsi" not in lcform.strategies()["formation"]:
        lcform.register("py_lpsi", PythonSeparationBearing)


@pytest.fixture(scope="module")
def graph(repo):
    return repo / "examples" / "python" / "paper_graph.yaml"


def test_registered_with_its_declared_options():
    entry = lcform.strategies()["formation"]["py_lpsi"]
    assert entry["origin"].startswith("python:") and not entry["exact_derivatives"]
    opts = {o["name"]: o for o in entry["options"]}
    assert opts["l"]["default"] == 0.2 and opts["l"]["tunable"] and opts["l"]["range"]["min_open"]
    with pytest.raises(ValueError, match="registered already"):
        lcform.register("kanayama", PythonKanayama)  # a built-in name


def test_registering_again_swaps_the_class_if_the_options_are_the_same(graph):
    class Again(PythonSeparationBearing):
        made = 0

        def __init__(self, options):
            super().__init__(options)
            Again.made += 1

    built_in = lcform.run(graph)
    lcform.register("py_lpsi", Again)  # a notebook cell run twice
    try:
        assert lcform.run(graph, set={"formation.followers[r2].law.type": "py_lpsi"}).trajectory_hash \
            == built_in.trajectory_hash
        assert Again.made >= 1
    finally:
        lcform.register("py_lpsi", PythonSeparationBearing)

    class OtherOptions(PythonSeparationBearing):
        options = {**PythonSeparationBearing.options, "extra": lcform.Option(1.0)}

    with pytest.raises(ValueError, match="other options"):
        lcform.register("py_lpsi", OtherOptions)


def test_the_python_law_gives_the_built_in_run_bit_for_bit(graph, paper_run):
    built_in = lcform.run(graph)
    assert built_in.trajectory_hash == paper_run.trajectory_hash  # the graph is the paper's preset
    python = lcform.run(graph, set={"formation.followers[r2].law.type": "py_lpsi"})
    assert python.status == "reached"
    assert python.trajectory_hash == built_in.trajectory_hash
    assert (python.formation["value"] == built_in.formation["value"]).all()
    # A Python strategy comes from no plugin file: the resolved scenario lists none.
    assert "plugins:" not in python.resolved_yaml and "py_lpsi" in python.resolved_yaml


def test_its_options_are_checked_like_a_built_in_ones(graph):
    with pytest.raises(lcform.ScenarioError) as e:
        lcform.run(graph, set={"formation.followers[r2].law.type": "py_lpsi",
                               "formation.followers[r2].law.k_l": -1})
    assert e.value.key.endswith("k_l") and e.value.kind == "out of range"


class Failing(lcform.FormationController):
    options = {}

    def command(self, pose, leaders):
        raise ZeroDivisionError("a bug in the law")


def test_an_exception_in_a_law_ends_the_run_and_is_raised(graph):
    if "py_failing" not in lcform.strategies()["formation"]:
        lcform.register("py_failing", Failing)
    with pytest.raises(ZeroDivisionError, match="a bug in the law"):
        lcform.run(graph, set={"formation.followers[r2].law": {"type": "py_failing"},
                               "robots[r2].pose": [-0.3, 0.0, 0.0]})


SUITE = """
name: py_suite
seed: 3
reproducible: true
base_scenario: {base}
set:
  - simulation.duration=40
plot_seeds: 1
methods:
  - name: built_in
    reference: {{type: limit_cycle, r_v: 0}}
  - name: python
    reference: {{type: limit_cycle, r_v: 0}}
    set:
      - formation.followers[r2].law.type=py_lpsi
families:
  - {{type: single_obstacle, seeds: 2}}
  - {{type: disc_field, seeds: 2, density: 0.25}}
"""


@pytest.fixture(scope="module")
def one_job(graph):
    calls = []
    one = lcform.compare(SUITE.format(base=graph), jobs=1, progress=lambda done, total: calls.append((done, total)))
    return one, calls


def test_compare_with_a_python_law_same_results_on_one_and_two_workers(graph, one_job):
    suite = SUITE.format(base=graph)
    one, calls = one_job
    two = lcform.compare(suite, jobs=2)
    assert calls == [(k, 8) for k in range(1, 9)]
    r1, r2 = one.results, two.results
    assert list(r1["method"]) == ["built_in"] * 4 + ["python"] * 4
    assert list(r1["trajectory_hash"]) == list(r2["trajectory_hash"])
    # The Python law is the built-in one: every episode's hash is its built-in twin's.
    assert list(r1["trajectory_hash"][:4]) == list(r1["trajectory_hash"][4:])
    assert_same_results(one, two)
    assert "results.csv" not in one.to_pandas().columns and len(one.to_pandas()) == 8


def assert_same_results(one, two):
    """Every column of results.csv equal but the timing columns (NaN equal to NaN)."""
    timing = set(one.timing_columns)
    r1, r2 = one.results, two.results
    assert list(r1) == list(r2)
    for column in r1:
        if column not in timing:
            a, b = r1[column], r2[column]
            assert ((a == b) | (a != a)).all() if a.dtype.kind == "f" else (a == b).all(), column


def test_compare_on_worker_processes_gives_one_jobs_results(graph, one_job):
    # Two shards, each in a spawned interpreter of its own that registers py_lpsi again, merged.
    suite = SUITE.format(base=graph)
    one = one_job[0]
    calls = []
    procs = lcform.compare(suite, processes=2, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 2), (2, 2)]
    assert list(procs.results["method"]) == ["built_in"] * 4 + ["python"] * 4
    assert_same_results(one, procs)
    assert procs.stats_csv.splitlines()[0] == one.stats_csv.splitlines()[0]


def test_worker_processes_refuse_a_class_they_cannot_import(graph):
    class Local(PythonSeparationBearing):  # defined in a function: no worker can import it
        pass

    lcform.register("py_lpsi", Local)
    try:
        with pytest.raises(ValueError, match="'py_lpsi'.*cannot be loaded by a worker process"):
            lcform.compare(SUITE.format(base=graph), processes=2)
        with pytest.raises(ValueError, match="neither shard=, jobs= nor resume="):
            lcform.compare(SUITE.format(base=graph), processes=2, jobs=2)
    finally:
        lcform.register("py_lpsi", PythonSeparationBearing)


def test_tune_differentiates_a_python_law_numerically_and_says_so(tmp_path, graph):
    spec = tmp_path / "tune.yaml"
    spec.write_text(f"""
name: py_tune
parameters:
  - key: formation.followers[r2].law.k_l
    min: 0.5
    max: 4
train:
  scenarios: [{graph}]
test:
  scenarios: [{graph}]
backend: {{type: ceres, max_iterations: 2}}
cost: {{tracking: 1.0, formation: 1.0}}
""")
    overrides = tmp_path / "params.yaml"
    overrides.write_text("formation.followers[r2].law.type: py_lpsi\nsimulation.duration: 8\n")
    result = lcform.tune(spec, params=overrides)
    p = result.report["parameters"][0]
    assert p["differentiation"] == "numeric", p
    assert "'py_lpsi'" in p["per_scenario"][0]["reason"] and "scalar template" in p["per_scenario"][0]["reason"]
    # The same tuning with the built-in law gets exact derivatives.
    overrides.write_text("simulation.duration: 8\n")
    assert lcform.tune(spec, params=overrides).report["parameters"][0]["differentiation"] == "automatic"
    assert set(result.tuned) == {"formation.followers[r2].law.k_l"}
    assert 0.5 <= result.tuned["formation.followers[r2].law.k_l"] <= 4


class PythonLine(lcform.ReferenceGenerator):
    """A straight line from the leader's start at constant speed (as the built-in `line`)."""

    options = {"speed": lcform.Option(0.2, "m/s", "speed along the line", min=0.0, min_open=True)}
    uses_leader_pose = False

    def setup(self, problem):
        self.x0, self.y0, self.heading = problem["leader_start"]
        self.heading = lcform.wrap_angle(self.heading)

    def reference(self, t, leader):
        s = self.options["speed"]
        return (self.x0 + s * t * math.cos(self.heading), self.y0 + s * t * math.sin(self.heading), self.heading,
                s, 0.0, "trajectory")


class PythonKanayama(lcform.TrackingController):
    """Kanayama's law (seed eq. 4) with the built-in law's arithmetic."""

    options = {"k1": lcform.Option(2.0, "1/s", "", tunable=True), "k2": lcform.Option(25.0, "1/m^2", "", tunable=True),
               "k3": lcform.Option(10.0, "1/m", "", tunable=True)}

    def command(self, pose, reference):
        x, y, th = pose
        xr, yr, thr, vr, wr = reference
        dx, dy, c, s = xr - x, yr - y, math.cos(th), math.sin(th)
        e1, e2, e3 = c * dx + s * dy, -s * dx + c * dy, lcform.wrap_angle(thr - th)
        o = self.options
        return vr * math.cos(e3) + o["k1"] * e1, wr + o["k2"] * vr * e2 + o["k3"] * vr * math.sin(e3)


def test_python_reference_and_tracking_give_the_built_in_runs(paper, paper_run):
    for name, cls in (("py_line", PythonLine), ("py_kanayama", PythonKanayama)):
        if name not in lcform.strategies()["reference" if name == "py_line" else "tracking"]:
            lcform.register(name, cls)
    # Kanayama in Python on the paper's run: the built-in law's run.
    assert lcform.run(paper, set={"leader.tracking.type": "py_kanayama"}).trajectory_hash == paper_run.trajectory_hash
    # A line at 17 degrees, 10 s without a target: the built-in line's run.
    common = {"world.target": None, "simulation.duration": 10, "robots[r1].pose_deg": [0.0, 0.1, 17.0],
              "leader.reference": {"type": "line", "speed": 0.15}}
    built_in = lcform.run(paper, set=common)
    python = lcform.run(paper, set={**common, "leader.reference": {"type": "py_line", "speed": 0.15}})
    assert built_in.status == python.status == "completed"
    assert python.trajectory_hash == built_in.trajectory_hash
    assert list(python.leader["mode"][:2]) == ["trajectory", "trajectory"]


class PythonLineAvoiding(PythonLine):
    """The line, reporting the generic state `avoiding` (obstacle 0) after 0.5 s under the name `mode_name`."""

    mode_name = "avoiding"

    def reference(self, t, leader):
        r = super().reference(t, leader)
        return r[:5] + ((self.mode_name, 0) if t >= 0.5 else ("trajectory", -1))


class PythonLineLimitCycleName(PythonLineAvoiding):
    mode_name = "limit_cycle"


def test_a_python_generator_names_the_avoiding_state_either_way(paper):
    # leader.csv's `mode` is the generator's name for the state: the generic
    # `avoiding`, or `limit_cycle` (the paper's generator's name, also taken).
    common = {"world.target": None, "simulation.duration": 3}
    for name, cls in (("py_line_avoiding", PythonLineAvoiding), ("py_line_lc_name", PythonLineLimitCycleName)):
        if name not in lcform.strategies()["reference"]:
            lcform.register(name, cls)
        run = lcform.run(paper, set={**common, "leader.reference": {"type": name, "speed": 0.15}})
        modes = list(run.leader["mode"])
        assert modes[0] == "trajectory" and modes[-1] == cls.mode_name, (name, modes[0], modes[-1])
        assert set(modes) == {"trajectory", cls.mode_name}
    # The paper's generator writes `limit_cycle` for it, as leader.csv always has.
    assert "limit_cycle" in set(lcform.run(paper).leader["mode"])


class FailingPlacement(PythonSeparationBearing):
    def place_on_setpoints(self, leaders, theta, mirror):
        raise KeyError("no placement")


def test_an_exception_while_loading_is_raised_not_what_it_caused(graph):
    if "py_failing_place" not in lcform.strategies()["formation"]:
        lcform.register("py_failing_place", FailingPlacement)
    # robot 2 starts on its set-points: the loader asks the law where they are
    with pytest.raises(KeyError, match="no placement"):
        lcform.run(graph, set={"formation.followers[r2].law.type": "py_failing_place"})


class SeesTheWorld(PythonLine):
    seen = []

    def setup(self, problem):
        SeesTheWorld.seen.append(problem)
        return super().setup(problem)


def test_a_python_generator_sees_the_world(paper):
    if "py_sees" not in lcform.strategies()["reference"]:
        lcform.register("py_sees", SeesTheWorld)
    run = lcform.run(paper, set={"leader.reference": {"type": "py_sees"}, "world.target": None,
                                 "simulation.duration": 3})
    assert run.status == "completed"
    problem = SeesTheWorld.seen[-1]
    assert problem["target"] is None and problem["dt"] == 0.01 and problem["leader_start"] == (0.0, 0.0, 0.0)
    assert problem["obstacles"] == [{"name": "obstacle", "type": "circle", "center": (3.0, -0.3), "radius": 0.3,
                                     "bounding_circle": (3.0, -0.3, 0.3)}]


# --- Formation laws beyond l and psi: consensus (pose-only, cycles), schedules ---

from consensus_law import PythonConsensus  # noqa: E402


def _register(name, cls):
    if name not in lcform.strategies()["formation"]:
        lcform.register(name, cls)


def test_a_python_consensus_law_gives_the_built_in_run_bit_for_bit(repo):
    """consensus.yaml's four followers form a graph with cycles: the Python law
    declares that it needs only its neighbours' poses (and reads the team
    leader), so the same graph loads, and its dx, dy constraints are the
    built-in law's, step for step."""
    _register("py_consensus", PythonConsensus)
    scenario = repo / "experiments" / "scenarios" / "consensus.yaml"
    built_in = lcform.run(scenario)
    assert built_in.status == "reached"
    python = lcform.run(scenario, set={f"formation.followers[{r}].law.type": "py_consensus"
                                       for r in ("r2", "r3", "r4", "r5")})
    assert python.status == "reached"
    assert python.trajectory_hash == built_in.trajectory_hash
    assert set(python.formation["kind"]) == {"dx", "dy"}
    assert (python.formation["value"] == built_in.formation["value"]).all()
    assert (python.formation["setpoint"] == built_in.formation["setpoint"]).all()


class CommandsNeeded(PythonConsensus):
    needs_leader_commands = True  # as an l-psi law: its leaders must be computed before it


def test_a_cycle_among_python_laws_that_need_commands_is_refused(repo):
    _register("py_consensus_commands", CommandsNeeded)
    with pytest.raises(lcform.ScenarioError) as e:
        lcform.run(repo / "experiments" / "scenarios" / "consensus.yaml",
                   set={f"formation.followers[{r}].law.type": "py_consensus_commands"
                        for r in ("r2", "r3", "r4", "r5")})
    assert "cycle" in str(e.value)


def test_a_schedule_moves_a_python_laws_setpoints_as_a_built_in_ones(tmp_path, graph):
    """Options with set-point roles and set_setpoint: a formation schedule's
    transition drives the Python l-psi law exactly as the built-in one."""
    scenario = tmp_path / "scheduled.yaml"
    scenario.write_text(graph.read_text() + "formation_schedule:\n"
                        "  - {at: 5.0, setpoints: {r2: {l: 0.25, psi_deg: 240}}}\n")
    built_in = lcform.run(scenario)
    python = lcform.run(scenario, set={"formation.followers[r2].law.type": "py_lpsi"})
    assert built_in.status == python.status == "reached"
    assert python.trajectory_hash == built_in.trajectory_hash
    f = python.formation
    r2_l = f["setpoint"][(f["follower"] == "r2") & (f["kind"] == "l")]
    assert r2_l[0] == 0.2 and abs(r2_l[-1] - 0.25) < 1e-15 and len(set(r2_l)) > 100  # it moved, step by step
    assert (python.formation["setpoint"] == built_in.formation["setpoint"]).all()


def test_a_role_that_does_not_exist_is_refused():
    class BadRole(lcform.FormationController):
        options = {"l": lcform.Option(0.2, "m", roles="distance_set_point")}

        def command(self, pose, leaders):
            return 0.0, 0.0, [(0.0, 0.0), (0.0, 0.0)]

    with pytest.raises(ValueError, match="role 'distance_set_point'"):
        lcform.register("py_bad_role", BadRole)
