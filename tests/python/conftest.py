"""pytest set-up for the Python API's tests: the module built in the build
tree (ctest sets PYTHONPATH to <build>/python), the repository's files and
the paper's run, the reference path the tests compare other runs with."""

import os
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent
sys.path.insert(0, str(HERE))  # the test strategies (lpsi_law.py)


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def paper(repo):
    return repo / "experiments" / "scenarios" / "paper.yaml"


@pytest.fixture(scope="session")
def lcform_program():
    """The `lcform` program of the same build (ctest passes it)."""
    path = os.environ.get("LCFORM_PROGRAM")
    if not path:
        pytest.skip("LCFORM_PROGRAM not set (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def paper_run(paper):
    """lcform.run of experiments/scenarios/paper.yaml (test_run.py holds it to
    the paper's trajectory hash, reference_hashes.PAPER_TRAJECTORY_HASH)."""
    import lcform
    return lcform.run(paper)
