// benchmark.log in OMPL's benchmark log format (ompl::tools::Benchmark::
// saveResultsToStream), read by ompl_benchmark_statistics into an SQLite
// database: one "planner" per method, one "run" per episode. The grammar is
// the one that script's readBenchmarkLog parses; its pitfalls:
// `time REAL` and `solved BOOLEAN` are always there (the parser's views use
// them), every run value is followed by "; ", the status is an enum of our
// own name (lcform_status) so that it cannot clash with OMPL's own `status`
// in a shared database, and per-run seeds are a run property.
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <iterator>
#include <sstream>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"

#ifndef LCFORM_VERSION
#define LCFORM_VERSION "0.0.0"
#endif

namespace lcform::experiments {

using detail::num;

namespace {

constexpr RunStatus kAllStatuses[] = {RunStatus::running, RunStatus::reached,   RunStatus::completed,
                                      RunStatus::timeout, RunStatus::collision, RunStatus::stuck,
                                      RunStatus::no_path, RunStatus::invalid};

constexpr bool statuses_in_enum_order() {
  for (std::size_t i = 0; i < std::size(kAllStatuses); ++i)
    if (static_cast<std::size_t>(kAllStatuses[i]) != i) return false;
  return true;
}
// The enum's labels are listed by value: label i is RunStatus value i.
static_assert(statuses_in_enum_order());

/// One token: the parser takes the experiment name as the last whitespace-separated word.
std::string no_spaces(std::string s) {
  for (char& c : s)
    if (c == ' ' || c == '\t') c = '_';
  return s;
}

/// Run values may hold neither "; " nor a line break.
std::string run_value(std::string s) {
  for (char& c : s)
    if (c == ';' || c == '\n' || c == '\r') c = ',';
  return s;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  return no_spaces(buf);
}

std::string now_text() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

struct RunProperty {
  const char* name;
  const char* type;
};

// In the order of the values written for each run.
constexpr RunProperty kRunProperties[] = {
    {"time", "REAL"},                     // [s] time to target when reached, else the simulated run time
    {"solved", "BOOLEAN"},                // reached the target
    {"lcform_status", "ENUM"},
    {"family_index", "INTEGER"},          // into the experiment property `families`
    {"seed_index", "INTEGER"},
    {"seed", "INTEGER"},                  // the episode seed (scenario and planner)
    {"time_to_target", "REAL"},           // [s], NULL when not reached
    {"path_length", "REAL"},              // leader [m]
    {"min_obstacle_clearance", "REAL"},   // [m]
    {"min_robot_clearance", "REAL"},      // [m]
    {"collision_steps", "INTEGER"},
    {"rms_formation_error_mm", "REAL"},   // [mm]
    {"max_formation_error_mm", "REAL"},   // [mm]
    {"max_bearing_error_deg", "REAL"},    // [deg]
    {"rms_tracking_error", "REAL"},       // [m]
    {"planning_time", "REAL"},            // [s]
    {"mean_step_time", "REAL"},           // [s]
    {"max_step_time", "REAL"},            // [s]
    {"wall_time", "REAL"},                // [s]
    {"obstacles", "INTEGER"},
};

std::string count(const std::optional<std::int64_t>& v) { return v ? std::to_string(*v) : std::string(); }

void write_run(std::ostream& out, const EpisodeResult& e) {
  const double time = e.reached() && e.time_to_target ? *e.time_to_target : e.end_time.value_or(0.0);
  const std::string values[] = {
      num(time),
      e.reached() ? "1" : "0",
      std::to_string(static_cast<int>(e.status)),
      std::to_string(e.family),
      std::to_string(e.seed_index),
      std::to_string(e.seed),
      e.reached() ? num(e.time_to_target) : std::string(),
      num(e.path_length),
      num(e.min_obstacle_clearance),
      num(e.min_robot_clearance),
      count(e.collision_steps),
      num(e.rms_formation_error_mm),
      num(e.max_formation_error_mm),
      num(e.max_bearing_error_deg),
      num(e.rms_tracking_error),
      num(e.planning_time),
      num(e.mean_step_time),
      num(e.max_step_time),
      num(e.wall_time),
      std::to_string(e.obstacles),
  };
  static_assert(std::size(values) == std::size(kRunProperties));
  for (const std::string& v : values) out << run_value(v) << "; ";
  out << "\n";
}

}  // namespace

std::string benchmark_log(const Suite& suite, const SuiteResults& results) {
  std::ostringstream out;
  write_benchmark_log(out, suite, results);
  return out.str();
}

void write_benchmark_log(std::ostream& out, const Suite& suite, const SuiteResults& results) {
  // world_invalid episodes are no runs of any planner: they are left out.
  std::size_t runs_per_method = 0;
  for (const EpisodeResult& e : results.episodes) runs_per_method += (e.method == 0 && !e.world_invalid) ? 1 : 0;
  double longest_run = 0.0;  // [s] simulated: the log's "seconds per run" limit
  double collect_time = 0.0;  // [s] the episodes' wall times
  for (const EpisodeResult& e : results.episodes) {
    longest_run = std::max(longest_run, e.end_time.value_or(0.0));
    collect_time += e.wall_time.value_or(0.0);
  }
  std::string families;
  for (std::size_t j = 0; j < suite.families.size(); ++j)
    families += (j > 0 ? " " : "") + std::to_string(j) + ":" + suite.families[j].name;

  out << "lcform version " << LCFORM_VERSION << "\n";
  out << "Experiment lcform_" << no_spaces(suite.name) << "\n";
  out << "3 experiment properties\n";
  out << "suite_seed INTEGER = " << suite.seed << "\n";
  out << "reproducible BOOLEAN = " << (suite.reproducible ? 1 : 0) << "\n";
  out << "families TEXT = " << families << "\n";
  out << "Running on " << host_name() << "\n";
  out << "Starting at " << now_text() << "\n";
  out << "<<<|\n";
  out << "lcform compare " << suite.file << "\n";
  out << "base scenario: " << suite.base_source << "\n";
  for (const Override& o : suite.sets) out << "set " << o.path << "=" << o.value << "\n";
  for (const FamilySpec& f : suite.families) {
    out << "family " << f.name << " (" << to_string(f.type) << ", " << f.seeds << " seeds):";
    for (const auto& [knob, value] : f.knobs) out << " " << knob << "=" << num(value);
    for (const std::string& file : f.scenario_files) out << " " << (f.type == FamilyType::fixed ? "file=" : "base=") << file;
    out << "\n";
  }
  out << "|>>>\n";
  out << suite.seed << " is the random seed\n";
  out << num(longest_run) << " seconds per run\n";
  out << "0 MB per run\n";
  out << runs_per_method << " runs per planner\n";
  out << num(collect_time) << " seconds spent to collect the data\n";
  out << "1 enum type\n";
  out << "lcform_status";
  for (const RunStatus s : kAllStatuses) out << "|" << to_string(s);
  out << "\n";
  out << suite.methods.size() << " planners\n";
  for (std::size_t i = 0; i < suite.methods.size(); ++i) {
    const MethodSpec& m = suite.methods[i];
    out << m.name << "\n";
    out << (1 + m.reference_options.size() + m.sets.size()) << " common properties\n";
    out << "reference = " << m.reference_type << "\n";
    for (const auto& [name, value] : m.reference_options) out << name << " = " << value << "\n";
    for (const Override& o : m.sets) out << o.path << " = " << o.value << "\n";
    out << std::size(kRunProperties) << " properties for each run\n";
    for (const RunProperty& p : kRunProperties) out << p.name << " " << p.type << "\n";
    std::size_t count = 0;
    for (const EpisodeResult& e : results.episodes) count += (e.method == static_cast<int>(i) && !e.world_invalid) ? 1 : 0;
    out << count << " runs\n";
    for (const EpisodeResult& e : results.episodes)
      if (e.method == static_cast<int>(i) && !e.world_invalid) write_run(out, e);
    out << ".\n";
  }
}

}  // namespace lcform::experiments
