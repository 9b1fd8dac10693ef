// The episode engine (engine.hpp).
#include "engine.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

namespace lcform::experiments::detail {

int resolve_jobs(int jobs, std::size_t tasks) {
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(jobs, static_cast<int>(std::min<std::size_t>(tasks, 1u << 20))));
}

FamilyWorld group_world(const Suite& suite, const StrategyRegistry& registry, const SuitePlan& plan, std::size_t group) {
  try {
    return episode_world(suite, plan.family(group), plan.seed_index(group), registry);
  } catch (const std::exception& e) {
    // Nothing may escape a worker; the world is reported instead.
    FamilyWorld w;
    w.valid = false;
    w.invalid_reason = std::string("the world could not be drawn: ") + e.what();
    return w;
  }
}

EpisodeResult group_episode(const Suite& suite, const StrategyRegistry& registry, const SuitePlan& plan,
                            std::size_t group, int method, const FamilyWorld& world) {
  const int family = plan.family(group), seed_index = plan.seed_index(group);
  try {
    return run_episode(suite, method, family, seed_index, world, registry);
  } catch (const std::exception& e) {
    // Nothing may escape a worker; the episode is reported instead.
    EpisodeResult slot;
    slot.method = method;
    slot.family = family;
    slot.seed_index = seed_index;
    slot.seed = episode_seed(suite.seed, suite.families[static_cast<std::size_t>(family)].name, seed_index);
    slot.world_attempt = world.attempt;
    slot.status = RunStatus::invalid;
    slot.reason = std::string("the run failed: ") + e.what();
    return slot;
  }
}

void run_groups(const Suite& suite, const StrategyRegistry& registry, const SuitePlan& plan,
                const std::function<bool(GroupWork*)>& next, EpisodeSink& sink, const EngineOptions& options) {
  struct Ready {
    std::shared_ptr<const FamilyWorld> world;  // shared by the group's episodes; freed after the last
    std::size_t group;
    int method;
  };
  std::mutex mutex;        // the queue, the source and the state below
  std::mutex sink_mutex;   // one sink call at a time
  std::condition_variable changed;
  std::deque<Ready> ready;
  int checking = 0;        // workers checking a world (their episodes are still to come)
  bool source_done = false;
  std::exception_ptr failure;

  auto worker = [&](bool caller) {
    std::unique_lock<std::mutex> lock(mutex);
    while (!failure) {
      if (!ready.empty()) {
        Ready task = std::move(ready.front());
        ready.pop_front();
        lock.unlock();
        try {
          EpisodeResult e = group_episode(suite, registry, plan, task.group, task.method, *task.world);
          task.world.reset();
          {
            const std::lock_guard<std::mutex> s(sink_mutex);
            sink.episode(plan.episode(task.method, task.group), std::move(e));
          }
          if (caller && options.between) options.between();
        } catch (...) {
          lock.lock();
          if (!failure) failure = std::current_exception();
          changed.notify_all();
          continue;
        }
        lock.lock();
        continue;
      }
      if (!source_done) {
        GroupWork work;
        bool got = false;
        try {
          got = next(&work);
        } catch (...) {
          failure = std::current_exception();
          changed.notify_all();
          break;
        }
        if (!got) {
          source_done = true;
          changed.notify_all();
          continue;
        }
        if (work.methods.empty()) continue;
        ++checking;
        lock.unlock();
        std::shared_ptr<const FamilyWorld> world;
        try {
          world = std::make_shared<const FamilyWorld>(group_world(suite, registry, plan, work.group));
          {
            const std::lock_guard<std::mutex> s(sink_mutex);
            sink.world(work.group, *world);
          }
          if (caller && options.between) options.between();
        } catch (...) {
          lock.lock();
          --checking;
          if (!failure) failure = std::current_exception();
          changed.notify_all();
          continue;
        }
        lock.lock();
        --checking;
        for (const int m : work.methods) ready.push_back({world, work.group, m});
        changed.notify_all();
        continue;
      }
      if (checking > 0) {
        changed.wait(lock);
        continue;
      }
      break;
    }
    changed.notify_all();
  };

  const int jobs = std::max(1, options.jobs);
  std::vector<std::thread> workers;
  for (int w = 1; w < jobs; ++w) workers.emplace_back(worker, false);
  worker(true);
  for (std::thread& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace lcform::experiments::detail
