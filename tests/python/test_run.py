"""lcform.run from Python against `lcform run`: the same run bit for bit
(trajectory hash), the CSV files' text rebuilt from the arrays, the
summary, and the folder written through the same writer."""

import json
import math
import subprocess

import numpy as np
import pytest

import lcform
from reference_hashes import PAPER_TRAJECTORY_CHANGED, PAPER_TRAJECTORY_HASH


def csv_field(text):
    # RFC 4180 as csv_writers.cpp's csv_field
    plain = not any(c in text for c in ',"\r\n') and (text == "" or (text[0] != " " and text[-1] != " "))
    return text if plain else '"' + text.replace('"', '""') + '"'


def number(v):
    return "%.12g" % v if math.isfinite(v) else ""


def csv_text(columns, header):
    """A CSV file's text from the columns, formatted as csv_writers.cpp does."""
    cols = [columns[h] for h in header]
    lines = [",".join(header)]
    for i in range(len(cols[0])):
        cells = []
        for c in cols:
            v = c[i]
            if c.dtype.kind == "U":
                cells.append(csv_field(str(v)))
            elif c.dtype.kind in "iu":
                cells.append("%d" % v)
            else:
                cells.append(number(float(v)))
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def cli_paper_folder(paper, lcform_program, tmp_path_factory):
    """`lcform run experiments/scenarios/paper.yaml` (the same build's program): its run folder."""
    out = tmp_path_factory.mktemp("cli") / "paper"
    subprocess.run([lcform_program, "run", str(paper), "--out", str(out), "--no-plots", "--quiet"], check=True)
    return out


def test_paper_run_keeps_the_papers_trajectory_hash(paper_run):
    assert paper_run.status == "reached"
    assert paper_run.trajectory_hash == PAPER_TRAJECTORY_HASH, PAPER_TRAJECTORY_CHANGED
    assert paper_run.summary["provenance"]["trajectory_hash"] == paper_run.trajectory_hash


def test_paper_run_has_the_clis_trajectory_hash(paper_run, cli_paper_folder):
    summary = json.loads((cli_paper_folder / "summary.json").read_text())
    assert paper_run.trajectory_hash == summary["provenance"]["trajectory_hash"]


def test_arrays_are_the_run_as_full_doubles(paper_run):
    tr = paper_run.trajectory
    assert list(tr) == ["t", "robot", "x", "y", "theta", "v_cmd", "omega_cmd", "v", "omega", "v_left", "v_right",
                        "singular", "limited", "clearance_obstacle", "clearance_robot", "in_collision", "team",
                        "v_filtered", "omega_filtered", "filter"]
    assert tr["x"].dtype == np.float64 and tr["robot"].dtype.kind == "U"
    assert len(tr["t"]) == 3 * len(paper_run.leader["t"]) == 3 * 3102  # 3101 steps and the last frame
    assert list(tr["robot"][:3]) == ["r1", "r2", "r3"]
    # The hash of the arrays' bit patterns is the run's: nothing was rounded. (trajectory_hash.hpp:
    # FNV-1a 64 with the offset basis 1469598103934665603, as lcform has always computed it.)
    h = 1469598103934665603
    data = np.stack([tr["t"], tr["x"], tr["y"], tr["theta"], tr["v"], tr["omega"]], axis=1).astype("<f8").tobytes()
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    assert "%016x" % h == paper_run.trajectory_hash


def test_csv_text_is_rebuilt_from_the_arrays(paper_run, tmp_path):
    out = tmp_path / "paper"
    paper_run.write(out, figures=False)
    for name, columns in (("trajectory", paper_run.trajectory), ("leader", paper_run.leader),
                          ("formation", paper_run.formation)):
        text = (out / f"{name}.csv").read_text()
        header = text.split("\n", 1)[0].split(",")
        assert list(columns) == header
        assert csv_text(columns, header) == text, name
    assert json.loads((out / "summary.json").read_text())["provenance"]["trajectory_hash"] == paper_run.trajectory_hash
    assert (out / "scenario.resolved.yaml").read_text() == paper_run.resolved_yaml
    manifest = json.loads((out / ".lcform-manifest.json").read_text())
    assert "trajectory.csv" in json.dumps(manifest)


def test_the_cli_writes_the_same_csv_files(paper_run, cli_paper_folder, tmp_path):
    paper_run.write(tmp_path / "py", figures=False)
    for name in ("trajectory.csv", "leader.csv", "formation.csv", "scenario.resolved.yaml"):
        assert (tmp_path / "py" / name).read_bytes() == (cli_paper_folder / name).read_bytes(), name


def test_overrides_seed_and_sources(paper, paper_run):
    text = paper.read_text()
    from_text = lcform.run(text)
    assert from_text.trajectory_hash == paper_run.trajectory_hash  # the file's text is the file's run
    halved = lcform.run(paper, set={"simulation.dt": 0.005})
    assert len(halved.leader["t"]) > 6000
    assert halved.summary["provenance"]["trajectory_hash"] != paper_run.trajectory_hash
    assert lcform.run(paper, set=["simulation.dt=0.005"]).trajectory_hash == halved.trajectory_hash
    # The resolved scenario reruns bit for bit, from a YAML text.
    assert lcform.run(halved.resolved_yaml).trajectory_hash == halved.trajectory_hash


def test_a_dict_scenario(paper_run):
    # The resolved YAML is block YAML; a dict goes through JSON. A simple dict scenario:
    scenario = {
        "name": "line", "simulation": {"duration": 5},
        "world": {"target": None},
        "robots": [{"name": "a", "pose": [0, 0, 0]}],
        "leader": {"reference": {"type": "line", "speed": 0.1}, "tracking": {"type": "kanayama"}},
    }
    run = lcform.run(scenario)
    assert run.status == "completed"
    assert run.trajectory["x"][-1] == pytest.approx(0.5, abs=1e-6)
    assert set(run.to_pandas()) == {"trajectory", "leader", "formation"}


def test_strategies_lists_every_option():
    s = lcform.strategies()
    k = s["tracking"]["kanayama"]
    assert k["exact_derivatives"] and k["origin"] == "built-in"
    assert {o["name"] for o in k["options"]} >= {"k1", "k2", "k3"}
    assert "limit_cycle" in s["reference"] and "SB12C_SB13SB23C" in s["formation_presets"]


def test_the_interpreter_lock_is_released_while_the_simulator_runs(paper):
    # A Python thread counts while the main thread is inside the C++ simulation:
    # it can only count if the run does not hold the interpreter lock.
    import threading
    from lcform import _lcform
    scenario, _ = _lcform.load_scenario("file", str(paper), str(paper), ["simulation.dt=0.002"], "", None, 4e9)
    count, inside, stop = [0], [0], [False]

    def spin():
        while not stop[0]:
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        before = count[0]
        run = _lcform.simulate(scenario)  # about 15 000 steps
        inside[0] = count[0] - before
    finally:
        stop[0] = True
        thread.join()
    assert run.status == "reached"
    assert inside[0] > 1000, inside[0]


def test_plugins_are_loaded_as_by_the_cli(paper, paper_run):
    import os
    plugin = os.environ.get("LCFORM_TRACKER_PLUGIN")
    if not plugin:
        pytest.skip("LCFORM_TRACKER_PLUGIN not set (ctest sets it)")
    # tests/plugins/tracker_plugin.cpp: Kanayama's law under another name.
    run = lcform.run(paper, set={"leader.tracking.type": "kanayama_plugin"}, plugins=[plugin])
    assert run.trajectory_hash == paper_run.trajectory_hash  # the built-in law's run
    entry = lcform.strategies()["tracking"]["kanayama_plugin"]
    assert entry["origin"] == os.path.realpath(plugin) and entry["exact_derivatives"]
    assert "plugins:" in run.resolved_yaml and os.path.realpath(plugin) in run.resolved_yaml
    with pytest.raises(ValueError):
        lcform.run(paper, plugins=[str(paper)])  # not a shared library
