"""Errors from Python: lcform.ScenarioError (a ValueError) with the file,
line, column, key and reason of the first problem and every problem; a bad
override writes nothing; .write is all or nothing."""

import os

import pytest

import lcform


def test_an_unknown_key_names_file_line_column_and_key(tmp_path, paper):
    bad = tmp_path / "bad.yaml"
    bad.write_text(paper.read_text().replace("simulation:", "simulaton:", 1).replace("dt: 0.01", "dt: -1"))
    with pytest.raises(lcform.ScenarioError) as e:
        lcform.run(bad)
    err = e.value
    assert isinstance(err, ValueError)
    assert err.file == str(bad)
    assert err.key == "simulaton" and err.kind == "unknown key"
    assert "did you mean 'simulation'" in err.reason
    assert err.line == paper.read_text().split("\n").index("simulation:") + 1 and err.column == 1
    assert len(err.problems) >= 1 and all("message" in p for p in err.problems)


def test_every_problem_is_listed(tmp_path, paper):
    with pytest.raises(lcform.ScenarioError) as e:
        lcform.validate(paper, set={"simulation.dt": -1, "leader.tracking.k1": "fast"})
    keys = [p["key"] for p in e.value.problems]
    assert "simulation.dt" in keys and "leader.tracking.k1" in keys
    assert e.value.file.endswith("(--set simulation.dt)") or "--set" in e.value.file


def test_a_bad_override_writes_nothing(tmp_path, paper, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = sorted(os.listdir(tmp_path))
    with pytest.raises(lcform.ScenarioError) as e:
        lcform.run(paper, set={"simulation.dt": -1})
    assert e.value.key == "simulation.dt" and e.value.kind == "out of range"
    assert "must be > 0" in e.value.reason
    assert sorted(os.listdir(tmp_path)) == before


def test_validate_kinds(repo, paper):
    assert lcform.validate(paper)["kind"] == "scenario"
    assert lcform.validate(repo / "experiments" / "suites" / "smoke.yaml")["kind"] == "suite"
    with pytest.raises(lcform.ScenarioError):
        lcform.validate("name: x\nsimulation: {dt: 0}\n")


def test_write_is_all_or_nothing(tmp_path, paper):
    run = lcform.run(paper)
    # A folder lcform did not make is refused before anything is written, and kept as it was.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(lcform.OutputRefused):
        run.write(mine, figures=False)
    assert sorted(os.listdir(mine)) == ["notes.txt"] and (mine / "notes.txt").read_text() == "keep"
    # A failure while writing (the figure script fails) leaves no folder and no staging folder behind.
    os.environ["LCFORM_PLOT_SCRIPT"] = str(tmp_path / "no_such_script.py")
    try:
        with pytest.raises(RuntimeError):
            run.write(tmp_path / "failed", figures=True)
    finally:
        del os.environ["LCFORM_PLOT_SCRIPT"]
    assert sorted(os.listdir(tmp_path)) == ["mine"]
    # An earlier run folder is replaced whole.
    out = run.write(tmp_path / "out", figures=False)
    again = lcform.run(paper, set={"simulation.duration": 5})
    again.write(out, figures=False)
    assert lcform.run(os.path.join(out, "scenario.resolved.yaml")).trajectory_hash == again.trajectory_hash


def test_bad_arguments(paper):
    with pytest.raises(ValueError):
        lcform.run(paper, seed=-1)
    with pytest.raises(TypeError):
        lcform.run(42)
