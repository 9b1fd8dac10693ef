// The reference trajectory hashes: the one place each is written down.
// A test either compares a run with a run of the reference path in the same
// test (e.g. a Python law with the built-in one), or, where the property is
// "this shipped run has not changed", with a constant here; then its failure
// says which property changed and how to find the change. The Python tests
// (tests/python/reference_hashes.py) and the install test
// (tests/install/install_test.cmake) read the constants from this file, so
// each value is written once in the whole tree besides docs/equations.md.
// Keep each constant in the form `kName = "..." "...";` (string literals
// only, a hash as one literal of 16 hex digits): the readers match that form.
#pragma once

#include <string_view>

namespace lcform::testing {

/// `lcform run experiments/scenarios/paper.yaml`: provenance.trajectory_hash
/// (core/include/lcform/core/trajectory_hash.hpp: FNV-1a 64 over the bit
/// patterns of t, x, y, theta, v, omega of every recorded row). It pins the
/// paper's laws, the RK4 integration and the order within a step
/// (docs/equations.md section 1.6, "One step of a run").
inline constexpr std::string_view kPaperTrajectoryHash = "399c41f8a6984bfe";

/// What a test says when the paper's run no longer has kPaperTrajectoryHash.
inline constexpr std::string_view kPaperTrajectoryChanged =
    "the paper's trajectory changed: a law, the integrator or the step order moved. Rerun `lcform run "
    "experiments/scenarios/paper.yaml --no-plots --out new` with this build and with the last build that passed, and "
    "compare the two leader.csv (then trajectory.csv) for the first row that differs; if the change is intended, "
    "update kPaperTrajectoryHash in tests/reference_hashes.hpp and docs/equations.md";

}  // namespace lcform::testing
