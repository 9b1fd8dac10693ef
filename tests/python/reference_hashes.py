"""The reference trajectory hashes for the Python tests, read from
tests/reference_hashes.hpp, the one place each is written (its C++ tests
and the install test read the same file). A test compares with one of
these only where the property is "this shipped run has not changed", and
then fails with the header's message saying what changed; elsewhere it
compares with a run of the reference path in the same test."""

import pathlib
import re

HEADER = pathlib.Path(__file__).resolve().parent.parent / "reference_hashes.hpp"


def _definition(name):
    """The string literals after `name =` in the header, up to the `;`."""
    match = re.search(r'\b%s\s*=\s*((?:"(?:[^"\\]|\\.)*"\s*)+);' % re.escape(name), HEADER.read_text())
    if match is None:
        raise RuntimeError(f"{HEADER} defines no {name}")
    return match.group(1)


def _hash(name):
    match = re.fullmatch(r'"([0-9a-f]{16})"\s*', _definition(name))
    if match is None:
        raise RuntimeError(f"{HEADER}: {name} is not one string of 16 hex digits")
    return match.group(1)


def _text(name):
    """A string constant of adjacent literals ("a " "b"), joined."""
    return "".join(re.findall(r'"((?:[^"\\]|\\.)*)"', _definition(name)))


# `lcform run experiments/scenarios/paper.yaml`: provenance.trajectory_hash.
PAPER_TRAJECTORY_HASH = _hash("kPaperTrajectoryHash")
# What a test says when the paper's run no longer has it.
PAPER_TRAJECTORY_CHANGED = _text("kPaperTrajectoryChanged")
