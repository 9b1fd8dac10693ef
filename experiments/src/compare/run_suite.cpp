// Running a suite in parallel: a fixed pool of worker threads takes episode
// indices from one atomic counter and writes each result into its own
// preallocated slot, so the results (and their order) are the same for any
// number of workers; only the timing figures differ.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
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

SuiteResults run_suite(const Suite& suite, const StrategyRegistry& registry, int jobs, const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  SuiteResults results;
  // Worlds first, once per family seed: every method runs on the same one.
  results.worlds.resize(suite.families.size());
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    const FamilySpec& f = suite.families[j];
    for (int k = 0; k < f.seeds; ++k) results.worlds[j].push_back(generate_family(f, episode_seed(suite.seed, f.name, k)));
  }
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < suite.methods.size(); ++i)
    for (std::size_t j = 0; j < suite.families.size(); ++j)
      for (int k = 0; k < suite.families[j].seeds; ++k) tasks.push_back({static_cast<int>(i), static_cast<int>(j), k});
  results.episodes.resize(tasks.size());

  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, tasks.size())));
  results.jobs = jobs;

  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  auto work = [&] {
    for (std::size_t n = next.fetch_add(1); n < tasks.size(); n = next.fetch_add(1)) {
      const Task& t = tasks[n];
      EpisodeResult& slot = results.episodes[n];
      try {
        slot = run_episode(suite, t.method, t.family, t.seed_index,
                           results.worlds[static_cast<std::size_t>(t.family)][static_cast<std::size_t>(t.seed_index)],
                           registry);
      } catch (const std::exception& e) {
        // Nothing may escape a worker; the episode is reported instead.
        slot = EpisodeResult{};
        slot.method = t.method;
        slot.family = t.family;
        slot.seed_index = t.seed_index;
        slot.seed = episode_seed(suite.seed, suite.families[static_cast<std::size_t>(t.family)].name, t.seed_index);
        slot.status = RunStatus::invalid;
        slot.reason = std::string("the run failed: ") + e.what();
      }
      const std::size_t finished = done.fetch_add(1) + 1;
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress(finished, tasks.size());
      }
    }
  };
  std::vector<std::thread> workers;
  for (int w = 1; w < jobs; ++w) workers.emplace_back(work);
  work();  // the calling thread is one of the workers
  for (std::thread& w : workers) w.join();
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
