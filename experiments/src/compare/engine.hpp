// The one way episodes are run, whoever runs them (run_suite in memory,
// lcform compare's journal, each rank of --mpi): a group's world is drawn
// and checked once, then each pending method runs on it. Private to src/compare.
//
// Worker threads take the next ready episode (a method on a checked world)
// and, when there is none, the next group from the source, whose world they
// check; a world is freed after its last episode, so only about as many
// worlds as workers are held at once, however long the suite. Results go to
// a sink, one call at a time. Which thread runs what does not change any
// result: only the timing figures differ.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "lcform/experiments/compare.hpp"
#include "plan.hpp"

namespace lcform::experiments::detail {

/// A group to run: the family seed and the methods still to run on it (in order).
struct GroupWork {
  std::size_t group = 0;
  std::vector<int> methods;
};

class EpisodeSink {
 public:
  virtual ~EpisodeSink() = default;
  /// The checked world of a group, before any of its episodes is passed on.
  virtual void world(std::size_t group, const FamilyWorld& world) = 0;
  /// A finished episode (`index`: its row of results.csv).
  virtual void episode(std::size_t index, EpisodeResult&& result) = 0;
};

struct EngineOptions {
  int jobs = 1;  // worker threads, the caller's among them (0: every core)
  /// Called by the caller's thread after each world and episode it ran (the
  /// MPI collector answers the other ranks there).
  std::function<void()> between;
};

/// Runs the groups that `next` hands out (false: no more; called by one
/// thread at a time) until none is left, and passes every world and episode
/// to `sink` (one call at a time). An exception from the sink or the source
/// stops the workers and is rethrown here.
void run_groups(const Suite& suite, const StrategyRegistry& registry, const SuitePlan& plan,
                const std::function<bool(GroupWork*)>& next, EpisodeSink& sink, const EngineOptions& options);

/// The checked world of a group; a world that cannot be drawn is reported invalid.
FamilyWorld group_world(const Suite& suite, const StrategyRegistry& registry, const SuitePlan& plan, std::size_t group);

/// One episode on its checked world; one that throws is reported invalid with the reason.
EpisodeResult group_episode(const Suite& suite, const StrategyRegistry& registry, const SuitePlan& plan,
                            std::size_t group, int method, const FamilyWorld& world);

/// The worker count `jobs` stands for (0: every core), at most `tasks` (at least 1).
int resolve_jobs(int jobs, std::size_t tasks);

}  // namespace lcform::experiments::detail
