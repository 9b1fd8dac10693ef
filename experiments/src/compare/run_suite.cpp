// Running a suite in memory (the library's run_suite; lcform compare streams
// to a journal instead) on the episode engine (engine.hpp): each result goes
// into its own preallocated slot, so the results (and their order) are the
// same for any number of workers; only the timing figures differ. And the
// progress bar.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "engine.hpp"
#include "lcform/experiments/compare.hpp"
#include "rows.hpp"

namespace lcform::experiments {

namespace {

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

/// Keeps everything in memory: the library's run_suite (the command streams to a journal instead).
class MemorySink : public detail::EpisodeSink {
 public:
  MemorySink(const Suite& suite, const detail::SuitePlan& plan, SuiteResults* results, const ProgressCallback& progress)
      : suite_(suite), plan_(plan), results_(results), progress_(progress) {}
  void world(std::size_t group, const FamilyWorld& world) override {
    const int j = plan_.family(group), k = plan_.seed_index(group);
    results_->worlds[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] = world;
    if (k < suite_.plot_seeds) results_->path_files[detail::world_file_name(suite_, j, k)] = world_json(world);
  }
  void episode(std::size_t index, EpisodeResult&& e) override {
    if (!e.path.empty()) results_->path_files[detail::path_file_name(suite_, e)] = detail::path_csv(e);
    results_->episodes[index] = std::move(e);
    if (progress_) progress_(++done_, results_->episodes.size());
  }

 private:
  const Suite& suite_;
  const detail::SuitePlan& plan_;
  SuiteResults* results_;
  const ProgressCallback& progress_;
  std::size_t done_ = 0;
};

}  // namespace

SuiteResults run_suite(const Suite& suite, const StrategyRegistry& registry, int jobs, const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const detail::SuitePlan plan(suite);
  SuiteResults results;
  results.episodes.resize(plan.episodes());
  results.worlds.resize(suite.families.size());
  for (std::size_t j = 0; j < suite.families.size(); ++j)
    results.worlds[j].resize(static_cast<std::size_t>(suite.families[j].seeds));
  results.jobs = detail::resolve_jobs(jobs, plan.episodes());
  MemorySink sink(suite, plan, &results, progress);
  std::size_t next_group = 0;
  auto next = [&](detail::GroupWork* work) {
    if (next_group >= plan.groups()) return false;
    work->group = next_group++;
    work->methods.clear();
    for (std::size_t i = 0; i < plan.methods(); ++i) work->methods.push_back(static_cast<int>(i));
    return true;
  };
  detail::EngineOptions options;
  options.jobs = results.jobs;
  detail::run_groups(suite, registry, plan, next, sink, options);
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
