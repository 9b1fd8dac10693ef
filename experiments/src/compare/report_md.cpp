// report.md: per method and family the success rate with its Wilson 95%
// interval, medians and quartiles of the main figures, and paired
// differences between methods on identical family seeds.
#include <sstream>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_stats.hpp"

namespace lcform::experiments {

using detail::fixed;
using detail::num;

namespace {

/// The episodes of one method on one family, by seed index (nullptr where missing).
std::vector<const EpisodeResult*> cell(const SuiteResults& r, int method, int family, int seeds) {
  std::vector<const EpisodeResult*> out(static_cast<std::size_t>(seeds), nullptr);
  for (const EpisodeResult& e : r.episodes)
    if (e.method == method && e.family == family) out[static_cast<std::size_t>(e.seed_index)] = &e;
  return out;
}

int count_status(const std::vector<const EpisodeResult*>& episodes, RunStatus status) {
  int n = 0;
  for (const EpisodeResult* e : episodes) n += (e != nullptr && e->status == status) ? 1 : 0;
  return n;
}

struct Metric {
  const char* title;
  const char* unit;
  bool reached_only;  // taken over reached episodes only (a time to target exists only there)
  std::optional<double> (*get)(const EpisodeResult&);
};

const Metric kMetrics[] = {
    {"Time to target", "s", true, [](const EpisodeResult& e) { return e.time_to_target; }},
    {"Leader path length", "m", true, [](const EpisodeResult& e) { return std::optional<double>(e.path_length); }},
    {"Minimum obstacle clearance", "m", false,
     [](const EpisodeResult& e) { return std::optional<double>(e.min_obstacle_clearance); }},
    {"Maximum formation (distance) error", "m", false,
     [](const EpisodeResult& e) { return std::optional<double>(e.max_formation_error); }},
};

/// The metric's value for one episode, if it counts.
std::optional<double> value_of(const Metric& m, const EpisodeResult* e) {
  if (e == nullptr || e->status == RunStatus::invalid || e->status == RunStatus::no_path) return std::nullopt;
  if (m.reached_only && !e->reached()) return std::nullopt;
  const std::optional<double> v = m.get(*e);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

void success_table(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  out << "## Success rates\n\n"
         "Success: the leader reached the target with no collision. 95% Wilson score interval.\n\n"
         "| family | method | n | reached | rate | 95% interval | collision | stuck | timeout | no_path | invalid |\n"
         "|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    for (std::size_t i = 0; i < suite.methods.size(); ++i) {
      const auto eps = cell(r, static_cast<int>(i), static_cast<int>(j), suite.families[j].seeds);
      const int n = static_cast<int>(eps.size());
      const int ok = count_status(eps, RunStatus::reached);
      const Interval ci = wilson_interval(ok, n);
      out << "| " << suite.families[j].name << " | " << suite.methods[i].name << " | " << n << " | " << ok << " | "
          << fixed(n > 0 ? static_cast<double>(ok) / n : 0.0, 2) << " | [" << fixed(ci.low, 3) << ", "
          << fixed(ci.high, 3) << "] | " << count_status(eps, RunStatus::collision) << " | "
          << count_status(eps, RunStatus::stuck) << " | " << count_status(eps, RunStatus::timeout) << " | "
          << count_status(eps, RunStatus::no_path) << " | " << count_status(eps, RunStatus::invalid) << " |\n";
    }
  }
  out << "\n";
}

void metric_tables(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  for (const Metric& m : kMetrics) {
    out << "## " << m.title << " [" << m.unit << "]\n\n"
        << (m.reached_only ? "Over the episodes that reached the target.\n\n"
                           : "Over every episode that ran (not invalid or no_path).\n\n")
        << "| family | method | n | median | q1 | q3 |\n|---|---|---:|---:|---:|---:|\n";
    for (std::size_t j = 0; j < suite.families.size(); ++j) {
      for (std::size_t i = 0; i < suite.methods.size(); ++i) {
        std::vector<double> values;
        for (const EpisodeResult* e : cell(r, static_cast<int>(i), static_cast<int>(j), suite.families[j].seeds))
          if (const auto v = value_of(m, e)) values.push_back(*v);
        out << "| " << suite.families[j].name << " | " << suite.methods[i].name << " | ";
        if (const auto q = quartiles(values))
          out << q->n << " | " << fixed(q->median, 3) << " | " << fixed(q->q1, 3) << " | " << fixed(q->q3, 3) << " |\n";
        else
          out << "0 | - | - | - |\n";
      }
    }
    out << "\n";
  }
}

void paired_tables(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  if (suite.methods.size() < 2) return;
  out << "## Paired differences on identical seeds\n\n"
         "For each pair (A, B) the same family seeds: `A only` / `B only` count the seeds that one of them reached "
         "and the other did not; the differences A - B are over the seeds both reached (lower is better: "
         "`A wins` counts seeds where A's value is lower).\n\n"
         "| family | A | B | A only | B only | both | path A-B median [m] | A wins | B wins | time A-B median [s] | "
         "A wins | B wins |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    const int seeds = suite.families[j].seeds;
    for (std::size_t a = 0; a < suite.methods.size(); ++a) {
      for (std::size_t b = a + 1; b < suite.methods.size(); ++b) {
        const auto ea = cell(r, static_cast<int>(a), static_cast<int>(j), seeds);
        const auto eb = cell(r, static_cast<int>(b), static_cast<int>(j), seeds);
        int a_only = 0, b_only = 0;
        std::vector<std::optional<double>> pa, pb, ta, tb;
        for (int k = 0; k < seeds; ++k) {
          const EpisodeResult* x = ea[static_cast<std::size_t>(k)];
          const EpisodeResult* y = eb[static_cast<std::size_t>(k)];
          const bool xr = x != nullptr && x->reached();
          const bool yr = y != nullptr && y->reached();
          a_only += (xr && !yr) ? 1 : 0;
          b_only += (yr && !xr) ? 1 : 0;
          pa.push_back(value_of(kMetrics[1], x));
          pb.push_back(value_of(kMetrics[1], y));
          ta.push_back(value_of(kMetrics[0], x));
          tb.push_back(value_of(kMetrics[0], y));
        }
        const PairedDifference dp = paired_difference(pa, pb);
        const PairedDifference dt = paired_difference(ta, tb);
        out << "| " << suite.families[j].name << " | " << suite.methods[a].name << " | " << suite.methods[b].name
            << " | " << a_only << " | " << b_only << " | " << dp.pairs << " | "
            << (dp.median ? fixed(*dp.median, 3) : "-") << " | " << dp.a_wins << " | " << dp.b_wins << " | "
            << (dt.median ? fixed(*dt.median, 2) : "-") << " | " << dt.a_wins << " | " << dt.b_wins << " |\n";
      }
    }
  }
  out << "\n";
}

}  // namespace

std::string report_markdown(const Suite& suite, const SuiteResults& r) {
  std::ostringstream out;
  out << "# Comparison: " << suite.name << "\n\n";
  if (!suite.description.empty()) out << suite.description << "\n\n";
  out << "- suite file: `" << suite.file << "`; base scenario: `" << suite.base_source << "`\n"
      << "- suite seed " << suite.seed << ", " << (suite.reproducible ? "reproducible" : "wall-clock")
      << " mode; " << r.episodes.size() << " episodes on " << r.jobs << " worker(s) in " << fixed(r.wall_time, 1)
      << " s\n";
  out << "- methods:";
  for (const MethodSpec& m : suite.methods) {
    out << " `" << m.name << "` (" << m.reference_type;
    for (const auto& [k, v] : m.reference_options) out << ", " << k << ": " << v;
    for (const Override& o : m.sets) out << ", " << o.path << "=" << o.value;
    out << ")";
  }
  out << "\n- families:";
  for (const FamilySpec& f : suite.families) {
    const FamilyInfo& info = family_info(f.type);
    out << " `" << f.name << "` (" << to_string(f.type) << ", " << info.difficulty << " " << num(f.knobs.at(info.difficulty))
        << ", " << f.seeds << " seeds)";
  }
  out << "\n\n";
  success_table(out, suite, r);
  metric_tables(out, suite, r);
  paired_tables(out, suite, r);
  return out.str();
}

}  // namespace lcform::experiments
