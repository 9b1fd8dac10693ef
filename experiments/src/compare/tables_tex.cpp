// tables.tex: the report's main tables as LaTeX booktabs tables, ready for
// \input (the document needs \usepackage{booktabs}): success rates, every
// metric's median per family, and the paired tests per family with Holm's
// correction. Formation errors in mm, bearings in degrees, n/a where a
// figure was not measured.
#include <sstream>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_stats.hpp"
#include "paired_tests.hpp"

namespace lcform::experiments {

using detail::episode_cell;
using detail::fixed;

namespace {

std::string tex(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '_': out += "\\_"; break;
      case '&': out += "\\&"; break;
      case '%': out += "\\%"; break;
      case '$': out += "\\$"; break;
      case '#': out += "\\#"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

/// A unit in text mode: m/s^2 as m/s$^2$.
std::string tex_unit(const std::string& unit) {
  std::string out;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    if (unit[i] == '^' && i + 1 < unit.size()) {
      out += "$^" + std::string(1, unit[i + 1]) + "$";
      ++i;
    } else {
      out += tex(std::string(1, unit[i]));
    }
  }
  return out;
}

std::string p_tex(const std::optional<double>& p) {
  if (!p) return "n/a";
  if (*p < 1e-3) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1e", *p);
    std::string s = buf;
    const auto e = s.find('e');
    return "$" + s.substr(0, e) + "\\times 10^{" + std::to_string(std::stoi(s.substr(e + 1))) + "}$";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", *p);
  return buf;
}

std::string label(const Suite& suite, const std::string& what) {
  std::string s = "tab:lcform-" + suite.name + "-" + what;
  for (char& c : s)
    if (c == '_' || c == '.' || c == '+') c = '-';
  return s;
}

void success(std::ostream& out, const Suite& suite, const SuiteResults& r) {
  out << "\\begin{table}[htbp]\n\\centering\n\\small\n\\caption{Success rates of suite " << tex(suite.name)
      << ": reached without collision, over the seeds with a possible world, with Wilson 95\\% intervals.}\n"
      << "\\label{" << label(suite, "success") << "}\n\\begin{tabular}{llrrl}\n\\toprule\n"
      << "family & method & reached / n & rate & 95\\% interval \\\\\n\\midrule\n";
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    if (j > 0) out << "\\midrule\n";
    for (std::size_t i = 0; i < suite.methods.size(); ++i) {
      int n = 0, ok = 0;
      for (const EpisodeResult* e : episode_cell(r, static_cast<int>(i), static_cast<int>(j), suite.families[j].seeds)) {
        if (e == nullptr || e->world_invalid) continue;
        ++n;
        ok += e->reached() ? 1 : 0;
      }
      const Interval ci = wilson_interval(ok, n);
      out << tex(suite.families[j].name) << " & " << tex(suite.methods[i].name) << " & " << ok << " / " << n << " & "
          << (n > 0 ? fixed(static_cast<double>(ok) / n, 2) : "n/a") << " & [" << fixed(ci.low, 2) << ", "
          << fixed(ci.high, 2) << "] \\\\\n";
    }
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
}

void metrics(std::ostream& out, const Suite& suite, const SuiteResults& r, std::size_t j) {
  const std::string& family = suite.families[j].name;
  out << "\\begin{table}[htbp]\n\\centering\n\\small\n\\caption{Medians of every metric on family " << tex(family)
      << " of suite " << tex(suite.name)
      << " (time and path length over reached episodes; n/a: not measured).}\n\\label{"
      << label(suite, "metrics-" + family) << "}\n\\begin{tabular}{l" << std::string(suite.methods.size(), 'r')
      << "}\n\\toprule\nmetric";
  for (const MethodSpec& m : suite.methods) out << " & " << tex(m.name);
  out << " \\\\\n\\midrule\n";
  std::vector<std::vector<const EpisodeResult*>> cells;
  for (std::size_t i = 0; i < suite.methods.size(); ++i)
    cells.push_back(episode_cell(r, static_cast<int>(i), static_cast<int>(j), suite.families[j].seeds));
  for (const detail::MetricColumn& m : detail::metric_columns()) {
    if (m.timing) continue;
    out << tex(m.title) << (m.unit[0] != '\0' ? " [" + tex_unit(m.unit) + "]" : "");
    for (const auto& cell : cells) {
      std::vector<double> values;
      for (const EpisodeResult* e : cell)
        if (e != nullptr)
          if (const auto v = detail::metric_value(m, *e)) values.push_back(*v);
      const auto q = quantile(values, 0.5);
      out << " & " << (q ? fixed(*q, m.decimals) : "n/a");
    }
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
}

void tests(std::ostream& out, const Suite& suite, const std::vector<detail::PairedTestRow>& rows, std::size_t j) {
  const std::string& family = suite.families[j].name;
  out << "\\begin{table}[htbp]\n\\centering\n\\small\n\\caption{Paired tests on family " << tex(family) << " of suite "
      << tex(suite.name)
      << ": exact McNemar on success, Wilcoxon signed-rank on each metric (A $-$ B), Hodges-Lehmann estimate with "
         "its 95\\% interval, $p$ with Holm's correction within each metric over the method pairs.}\n\\label{"
      << label(suite, "tests-" + family) << "}\n\\begin{tabular}{lllrrrrl}\n\\toprule\n"
      << "metric & A & B & $n$ & statistic & $p$ & $p_\\mathrm{Holm}$ & A $-$ B [95\\%] \\\\\n\\midrule\n";
  for (const detail::PairedTestRow& row : rows) {
    if (row.family != static_cast<int>(j)) continue;
    const std::string metric = row.column != nullptr
                                   ? tex(row.column->title) + (row.column->unit[0] != '\0' ? " [" + tex_unit(row.column->unit) + "]" : "")
                                   : "success";
    out << metric << " & " << tex(suite.methods[static_cast<std::size_t>(row.method_a)].name) << " & "
        << tex(suite.methods[static_cast<std::size_t>(row.method_b)].name) << " & " << row.n << " & "
        << (row.statistic ? fixed(*row.statistic, row.column != nullptr ? 1 : 0) : "n/a") << " & " << p_tex(row.p_value)
        << " & " << p_tex(row.p_holm) << " & ";
    if (row.column == nullptr) {
      out << "+" << row.positive << " / $-$" << row.negative << " \\\\\n";
      continue;
    }
    const int d = row.column->decimals + 1;
    if (row.shift.hodges_lehmann) {
      out << fixed(*row.shift.hodges_lehmann, d);
      if (row.shift.interval) out << " [" << fixed(row.shift.interval->low, d) << ", " << fixed(row.shift.interval->high, d) << "]";
    } else {
      out << "n/a";
    }
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
}

}  // namespace

std::string tables_tex(const Suite& suite, const SuiteResults& results) {
  std::ostringstream out;
  out << "% lcform compare: tables of suite " << suite.name << " (" << suite.file
      << "). \\input{tables.tex} after \\usepackage{booktabs}.\n\n";
  success(out, suite, results);
  const auto rows = detail::paired_tests(suite, results);
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    metrics(out, suite, results, j);
    if (suite.methods.size() >= 2) tests(out, suite, rows, j);
  }
  return out.str();
}

}  // namespace lcform::experiments
