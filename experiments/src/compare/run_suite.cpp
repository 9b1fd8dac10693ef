// Running a suite in parallel: a fixed pool of worker threads takes episode
// indices from one atomic counter and writes each result into its own
// preallocated slot, so the results (and their order) are the same for any
// number of workers; only the timing figures differ.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "lcform/experiments/compare.hpp"

namespace lcform::experiments {

namespace {

struct Task {
  int method = 0;
  int family = 0;
  int seed_index = 0;
};

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

}  // namespace

namespace {

/// Runs work(n) for n = 0 .. count - 1 on `jobs` threads (the caller's among
/// them), each index taken once from one atomic counter.
void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  auto loop = [&] {
    for (std::size_t n = next.fetch_add(1); n < count; n = next.fetch_add(1)) work(n);
  };
  std::vector<std::thread> workers;
  for (int w = 1; w < jobs; ++w) workers.emplace_back(loop);
  loop();
  for (std::thread& w : workers) w.join();
}

}  // namespace

SuiteResults run_suite(const Suite& suite, const StrategyRegistry& registry, int jobs, const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SuiteResults results;
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < suite.methods.size(); ++i)
    for (std::size_t j = 0; j < suite.families.size(); ++j)
      for (int k = 0; k < suite.families[j].seeds; ++k) tasks.push_back({static_cast<int>(i), static_cast<int>(j), k});
  results.episodes.resize(tasks.size());

  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, tasks.size())));
  results.jobs = jobs;

  // Worlds first, once per family seed (checked and redrawn while
  // impossible): every method runs on the same one.
  std::vector<Task> seeds;
  results.worlds.resize(suite.families.size());
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    results.worlds[j].resize(static_cast<std::size_t>(suite.families[j].seeds));
    for (int k = 0; k < suite.families[j].seeds; ++k) seeds.push_back({0, static_cast<int>(j), k});
  }
  parallel_for(seeds.size(), jobs, [&](std::size_t n) {
    const Task& t = seeds[n];
    FamilyWorld& slot = results.worlds[static_cast<std::size_t>(t.family)][static_cast<std::size_t>(t.seed_index)];
    try {
      slot = episode_world(suite, t.family, t.seed_index, registry);
    } catch (const std::exception& e) {
      // Nothing may escape a worker; the world is reported instead.
      slot = FamilyWorld{};
      slot.valid = false;
      slot.invalid_reason = std::string("the world could not be drawn: ") + e.what();
    }
  });

  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  parallel_for(tasks.size(), jobs, [&](std::size_t n) {
    const Task& t = tasks[n];
    EpisodeResult& slot = results.episodes[n];
    const FamilyWorld& world =
        results.worlds[static_cast<std::size_t>(t.family)][static_cast<std::size_t>(t.seed_index)];
    try {
      slot = run_episode(suite, t.method, t.family, t.seed_index, world, registry);
    } catch (const std::exception& e) {
      // Nothing may escape a worker; the episode is reported instead.
      slot = EpisodeResult{};
      slot.method = t.method;
      slot.family = t.family;
      slot.seed_index = t.seed_index;
      slot.seed = episode_seed(suite.seed, suite.families[static_cast<std::size_t>(t.family)].name, t.seed_index);
      slot.world_attempt = world.attempt;
      slot.status = RunStatus::invalid;
      slot.reason = std::string("the run failed: ") + e.what();
    }
    const std::size_t finished = done.fetch_add(1) + 1;
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(finished, tasks.size());
    }
  });
  results.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  return results;
}

ProgressCallback stderr_progress(const std::string& label) {
  struct State {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    bool tty = ::isatty(STDERR_FILENO) == 1;
    std::size_t next_decile = 1;
  };
  auto state = std::make_shared<State>();
  return [state, label](std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - state->start).count();
    const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    if (state->tty) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r%s [%s] %zu/%zu %3.0f%%  %s elapsed, ETA %s   ", label.c_str(), bar.c_str(), done, total,
                   100.0 * fraction, format_duration(elapsed).c_str(), format_duration(eta).c_str());
      if (done == total) std::fputc('\n', stderr);
      std::fflush(stderr);
    } else if (total > 0 && done * 10 >= state->next_decile * total) {
      while (done * 10 >= state->next_decile * total) ++state->next_decile;
      std::fprintf(stderr, "%s: %zu/%zu episodes (%.0f%%), %s elapsed, ETA %s\n", label.c_str(), done, total,
                   100.0 * fraction, format_duration(elapsed).c_str(), format_duration(eta).c_str());
    }
  };
}

}  // namespace lcform::experiments
