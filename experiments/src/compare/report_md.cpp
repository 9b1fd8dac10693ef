// report.md: the worlds (valid, redrawn, world_invalid), success rates with
// their Wilson 95% intervals (world_invalid seeds excluded from every
// denominator), medians and quartiles of every metric, the paired tests
// (exact McNemar on success, Wilcoxon signed-rank on each metric, the
// Hodges-Lehmann 95% interval, Holm's correction) and every failure with the
// command that reruns it. A pure function of the suite and the episodes'
// results: no wall time, no worker count.
#include <sstream>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_stats.hpp"
#include "paired_tests.hpp"

namespace lcform::experiments {

using detail::episode_cell;
using detail::fixed;

namespace {

/// A p-value in a table: three significant digits.
std::string p_text(const std::optional<double>& p) {
  if (!p) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, *p < 1e-3 ? "%.2e" : "%.3g", *p);
  return buf;
}

/// A knob or setting in prose: four significant digits.
std::string short_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string value_text(const std::optional<double>& v, int decimals) { return v ? fixed(*v, decimals) : "n/a"; }

std::string unit_text(const char* unit) { return unit[0] == '\0' ? "" : std::string(" [") + unit + "]"; }

/// Table cells may hold no '|' or line break.
std::string cell_text(std::string s) {
  for (char& c : s)
    if (c == '|' || c == '\n' || c == '\r') c = ' ';
  return s;
}

int count_status(const std::vector<const EpisodeResult*>& episodes, RunStatus status) {
  int n = 0;
  for (const EpisodeResult* e : episodes) n += (e != nullptr && !e->world_invalid && e->status == status) ? 1 : 0;
  return n;
}

void header(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  out << "# Comparison: " << suite.name << "\n\n";
  if (!suite.description.empty()) out << suite.description << "\n\n";
  out << "- suite file: `" << suite.file << "`; base scenario: `" << suite.base_source << "` (formation radius r_f = "
      << fixed(suite.formation_radius, 4) << " m at the start)\n"
      << "- suite seed " << suite.seed << ", " << (suite.reproducible ? "reproducible" : "wall-clock") << " mode; "
      << r.episodes.size() << " episodes\n"
      << "- safety_distance " << short_text(suite.safety_distance) << " m (danger zone), world_clearance "
      << short_text(suite.world_clearance) << " m, world_redraws " << suite.world_redraws;
  if (suite.episode_timeout > 0.0) out << ", episode_timeout " << short_text(suite.episode_timeout) << " s (wall clock)";
  out << "\n";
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
    out << " `" << f.name << "` (" << to_string(f.type);
    if (!info.difficulty.empty()) out << ", " << info.difficulty << " " << short_text(f.knobs.at(info.difficulty));
    out << ", " << f.seeds << (f.type == FamilyType::fixed ? " files)" : " seeds)");
  }
  out << "\n\n";
  int limited = 0;
  for (const EpisodeResult& e : r.episodes) limited += e.wall_clock_limited() ? 1 : 0;
  if (limited > 0)
    out << "**Not reproducible.** " << limited << " episode(s) ran past the suite's episode_timeout of "
        << short_text(suite.episode_timeout)
        << " s and were ended there (status `timeout`, reason `" << kWallClockLimit
        << "`; listed under Failures). Where such an episode stops depends on the machine and its load, so the "
           "results of this suite are not reproducible: rerun it with a larger episode_timeout (0: none).\n\n";
}

void worlds_table(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  out << "## Worlds\n\n"
         "A world is impossible, whatever the method, when a footprint overlaps an obstacle or another robot at the "
         "start, the target lies inside an obstacle, or the formation's disc (r_f + world_clearance) has no "
         "collision-free path from the start to the target (a complete grid test on exact signed distances). Such a "
         "world is drawn again from the episode seed (fixed files cannot be); after 1 + world_redraws draws it is "
         "`world_invalid`, reported here and left out of every method's denominator. Every method runs on the same "
         "worlds.\n\n"
         "| family | seeds | first draw possible | redrawn | world_invalid |\n|---|---:|---:|---:|---:|\n";
  std::vector<std::string> invalid;
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    const auto& worlds = r.worlds.at(j);
    int first = 0, redrawn = 0, bad = 0;
    for (std::size_t k = 0; k < worlds.size(); ++k) {
      const FamilyWorld& w = worlds[k];
      if (!w.valid) {
        ++bad;
        invalid.push_back("- " + suite.families[j].name + " seed " + std::to_string(k) + ": " +
                          cell_text(w.invalid_reason));
      } else if (w.attempt > 0) {
        ++redrawn;
      } else {
        ++first;
      }
    }
    out << "| " << suite.families[j].name << " | " << worlds.size() << " | " << first << " | " << redrawn << " | "
        << bad << " |\n";
  }
  out << "\n";
  if (!invalid.empty()) {
    out << "world_invalid seeds:\n\n";
    for (const std::string& line : invalid) out << line << "\n";
    out << "\n";
  }
}

void success_table(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  out << "## Success rates\n\n"
         "Success: the leader reached the target with no collision. n: the seeds with a possible world. 95% Wilson "
         "score interval. `invalid` and `no_path` are the method's own refusals (its set-up, e.g. the target inside "
         "its r_v circle, or a planner that found no path): they count against it.\n\n"
         "| family | method | n | reached | rate | 95% interval | collision | stuck | timeout | no_path | invalid |\n"
         "|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    for (std::size_t i = 0; i < suite.methods.size(); ++i) {
      const auto eps = episode_cell(r, static_cast<int>(i), static_cast<int>(j), suite.families[j].seeds);
      int n = 0, ok = 0;
      for (const EpisodeResult* e : eps) {
        if (e == nullptr || e->world_invalid) continue;
        ++n;
        ok += e->reached() ? 1 : 0;
      }
      const Interval ci = wilson_interval(ok, n);
      out << "| " << suite.families[j].name << " | " << suite.methods[i].name << " | " << n << " | " << ok << " | "
          << (n > 0 ? fixed(static_cast<double>(ok) / n, 2) : "n/a") << " | [" << fixed(ci.low, 3) << ", "
          << fixed(ci.high, 3) << "] | " << count_status(eps, RunStatus::collision) << " | "
          << count_status(eps, RunStatus::stuck) << " | " << count_status(eps, RunStatus::timeout) << " | "
          << count_status(eps, RunStatus::no_path) << " | " << count_status(eps, RunStatus::invalid) << " |\n";
    }
  }
  out << "\n";
  int timeouts = 0;
  for (const EpisodeResult& e : r.episodes)
    timeouts += (!e.world_invalid && e.status == RunStatus::timeout && !e.wall_clock_limited()) ? 1 : 0;
  if (timeouts > 0)
    out << timeouts << " episode(s) ran out of simulation.duration (the base scenario's, or the suite's `set:`). "
        << "The built-in families' length is 20 r_f (" << fixed(20.0 * suite.formation_radius, 2)
        << " m here): a larger formation needs a longer duration, or a time-out counts against the method.\n\n";
}

/// "median [q1, q3] (n)" of one metric over one cell.
std::string summary_cell(const detail::MetricColumn& m, const std::vector<const EpisodeResult*>& eps) {
  std::vector<double> values;
  for (const EpisodeResult* e : eps)
    if (e != nullptr)
      if (const auto v = detail::metric_value(m, *e)) values.push_back(*v);
  const auto q = quartiles(values);
  if (!q) return "n/a (0)";
  return fixed(q->median, m.decimals) + " [" + fixed(q->q1, m.decimals) + ", " + fixed(q->q3, m.decimals) + "] (" +
         std::to_string(q->n) + ")";
}

void metric_tables(std::ostream& out, const Suite& suite, const SuiteResults& r, bool timing) {
  std::vector<const detail::MetricColumn*> metrics;
  for (const detail::MetricColumn& m : detail::metric_columns())
    if (m.timing == timing) metrics.push_back(&m);
  if (!timing) {
    out << "## Metrics\n\n"
           "Median [first quartile, third quartile] (n) over the episodes that ran; time to target and path length "
           "over the episodes that reached the target. n/a: not measured. Formation errors in mm, bearings in "
           "degrees; the path-quality metrics are defined in experiments/suites/README.md.\n\n";
  } else {
    out << "## Compute time\n\n"
           "Timing columns (they depend on the machine and on --jobs, so they are reported but never tested): the "
           "method's compute time per step (phase 1 + phase 2, without the safety probe and the observers).\n\n";
  }
  // Tables of at most five metrics, so that they stay readable.
  for (std::size_t first = 0; first < metrics.size(); first += 5) {
    const std::size_t last = std::min(metrics.size(), first + 5);
    out << "| family | method |";
    for (std::size_t c = first; c < last; ++c) out << " " << metrics[c]->title << unit_text(metrics[c]->unit) << " |";
    out << "\n|---|---|";
    for (std::size_t c = first; c < last; ++c) out << "---:|";
    out << "\n";
    for (std::size_t j = 0; j < suite.families.size(); ++j) {
      for (std::size_t i = 0; i < suite.methods.size(); ++i) {
        const auto eps = episode_cell(r, static_cast<int>(i), static_cast<int>(j), suite.families[j].seeds);
        out << "| " << suite.families[j].name << " | " << suite.methods[i].name << " |";
        for (std::size_t c = first; c < last; ++c) out << " " << summary_cell(*metrics[c], eps) << " |";
        out << "\n";
      }
    }
    out << "\n";
  }
}

void paired_tables(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  if (suite.methods.size() < 2) return;
  out << "## Paired tests\n\n"
         "For every pair of methods (A, B) on the same seeds of a family (stats.csv has the same rows):\n\n"
         "- success (`reached`): the exact McNemar test, the two-sided binomial test at 1/2 of the discordant pairs "
         "(`+`: A reached and B did not; `-`: B only; `0`: both or neither); statistic = `+`;\n"
         "- every metric: the Wilcoxon signed-rank test of the differences A - B over the seeds where both have a "
         "value (time and path length: both reached), as scipy.stats.wilcoxon's defaults (zeros dropped, no "
         "continuity correction, exact null distribution for n <= 50 without zeros, else the normal approximation "
         "with the tie correction); statistic T = min(R+, R-); `+ / - / 0` count A - B > 0, < 0, = 0;\n"
         "- the median of A - B and the Hodges-Lehmann estimate (median of the Walsh averages) with its "
         "distribution-free 95% interval (the interval that inverts the signed-rank test; n/a below 6 pairs);\n"
         "- p (Holm): Holm's step-down correction within each family and metric, over its method pairs.\n\n";
  const auto rows = detail::paired_tests(suite, r);
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    out << "### " << suite.families[j].name << "\n\n"
        << "| metric | A | B | n | + / - / 0 | statistic | p | p (Holm) | median A-B | Hodges-Lehmann A-B [95%] |\n"
           "|---|---|---|---:|---|---:|---:|---:|---:|---|\n";
    for (const detail::PairedTestRow& row : rows) {
      if (row.family != static_cast<int>(j)) continue;
      const int decimals = row.column != nullptr ? row.column->decimals + 1 : 0;
      out << "| " << row.metric() << " | " << suite.methods[static_cast<std::size_t>(row.method_a)].name << " | "
          << suite.methods[static_cast<std::size_t>(row.method_b)].name << " | " << row.n << " | " << row.positive
          << " / " << row.negative << " / " << row.zero << " | "
          << (row.statistic ? fixed(*row.statistic, row.column != nullptr ? 1 : 0) : "n/a") << " | "
          << p_text(row.p_value) << " | " << p_text(row.p_holm) << " | ";
      if (row.column == nullptr) {
        out << "- | - |\n";
        continue;
      }
      out << value_text(row.shift.median, decimals) << " | " << value_text(row.shift.hodges_lehmann, decimals);
      if (row.shift.interval)
        out << " [" << fixed(row.shift.interval->low, decimals) << ", " << fixed(row.shift.interval->high, decimals) << "]";
      else if (row.shift.hodges_lehmann)
        out << " [n/a]";
      out << " |\n";
    }
    out << "\n";
  }
}

void failures(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  out << "## Failures\n\n"
         "Every episode that did not reach the target (world_invalid seeds are under Worlds), with the command that "
         "reruns it into a run folder of its own (CSV files, figures, scenario.resolved.yaml; the same trajectory "
         "hash as results.csv).\n\n";
  bool any = false;
  for (const EpisodeResult& e : r.episodes) {
    if (e.world_invalid || e.reached()) continue;
    if (!any) out << "| method | family | seed | status | reason | rerun |\n|---|---|---:|---|---|---|\n";
    any = true;
    std::string reason = e.reason;
    if (reason.size() > 160) reason = reason.substr(0, 157) + "...";
    out << "| " << suite.methods[static_cast<std::size_t>(e.method)].name << " | "
        << suite.families[static_cast<std::size_t>(e.family)].name << " | " << e.seed_index << " | " << e.status_text()
        << " | " << cell_text(reason) << " | `" << episode_command(suite, e.method, e.family, e.seed_index) << "` |\n";
  }
  if (!any) out << "None.\n";
  out << "\n";
}

}  // namespace

std::string report_markdown(const Suite& suite, const SuiteResults& r) {
  std::ostringstream out;
  write_report_markdown(out, suite, r);
  return out.str();
}

void write_report_markdown(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  header(out, suite, r);
  worlds_table(out, suite, r);
  success_table(out, suite, r);
  metric_tables(out, suite, r, false);
  paired_tables(out, suite, r);
  metric_tables(out, suite, r, true);
  failures(out, suite, r);
}

}  // namespace lcform::experiments
