// libFuzzer target for the run's CSV and JSON writers with arbitrary robot
// and obstacle names (any bytes, bypassing the loader's name rules): a short
// two-robot run is written (trajectory.csv, formation.csv, summary.json) and
// read back with a strict RFC 4180 reader and nlohmann::json. Every record
// must have its header's width and give back the exact names; the JSON must
// parse, with the exact names where they are valid UTF-8.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../../experiments/src/csv_writers.hpp"
#include "fuzz_common.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"

namespace {

namespace fs = std::filesystem;

const char* kTarget = "fuzz_writers";

/// Every record of an RFC 4180 text; a malformed one is a bug.
std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record(1);
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          record.back() += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        record.back() += c;
      }
      continue;
    }
    if (c == '"') {
      if (!record.back().empty() || was_quoted) lcform::fuzz::bug(kTarget, "a quote inside an unquoted field", text.substr(i > 40 ? i - 40 : 0, 80));
      quoted = was_quoted = true;
    } else if (c == ',') {
      record.emplace_back();
      was_quoted = false;
    } else if (c == '\n') {
      records.push_back(record);
      record.assign(1, std::string());
      was_quoted = false;
    } else {
      if (was_quoted) lcform::fuzz::bug(kTarget, "text after a closing quote", text.substr(i > 40 ? i - 40 : 0, 80));
      record.back() += c;
    }
  }
  if (quoted) lcform::fuzz::bug(kTarget, "an unclosed quote", "");
  if (record.size() > 1 || !record.front().empty()) lcform::fuzz::bug(kTarget, "no newline at the end", "");
  return records;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool valid_utf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

const lcform::Scenario& base() {
  static const lcform::Scenario sc = lcform::load_scenario_text(
      "name: w\nsimulation: {dt: 0.01, duration: 0.05, settling_time: 0.02}\nworld:\n  target: [3, 0]\n"
      "  obstacles: [{type: circle, center: [1.5, -1.0], radius: 0.2}]\nleader:\n  reference: {type: limit_cycle}\n"
      "  tracking: {type: kanayama}\nrobots:\n  - {name: a, pose: [0, 0, 0]}\n  - {name: b, pose: setpoints}\n"
      "formation:\n  followers:\n    - {robot: b, leaders: [a], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}\n",
      "writers.yaml", lcform::fuzz::registry());
  return sc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Three names from the input, split at the first two NUL bytes (the rest may hold NULs too).
  std::vector<std::string> names(3);
  std::size_t part = 0;
  for (char c : text) {
    if (c == '\0' && part < 2) ++part;
    else names[part] += c;
  }
  if (names[0] == names[1]) names[1] += "'";  // robots need distinct names to be told apart
  lcform::Scenario sc = base();
  sc.robots[0].name = names[0];
  sc.robots[1].name = names[1];
  sc.world.obstacles[0].name = names[2];
  static const fs::path dir = fs::temp_directory_path() / ("lcform-fuzz-writers-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  try {
    const lcform::experiments::RunResult run = lcform::experiments::simulate(sc, lcform::fuzz::registry());
    lcform::experiments::write_trajectory_csv(dir / "trajectory.csv", run);
    lcform::experiments::write_formation_csv(dir / "formation.csv", run);
    lcform::experiments::write_leader_csv(dir / "leader.csv", run);
    const std::string json = lcform::experiments::summary_json(run);
    for (const char* file : {"trajectory.csv", "formation.csv", "leader.csv"}) {
      const auto records = read_csv(slurp(dir / file));
      if (records.size() < 2) lcform::fuzz::bug(kTarget, "no rows", file);
      for (const auto& r : records)
        if (r.size() != records.front().size()) lcform::fuzz::bug(kTarget, "a record of another width", file);
    }
    const auto rows = read_csv(slurp(dir / "trajectory.csv"));
    for (std::size_t k = 1; k < rows.size(); ++k)
      if (rows[k][1] != names[0] && rows[k][1] != names[1]) lcform::fuzz::bug(kTarget, "a name that did not read back", rows[k][1]);
    const nlohmann::json j = nlohmann::json::parse(json);  // throws on malformed JSON: a bug
    for (int i = 0; i < 2; ++i)
      if (valid_utf8(names[static_cast<std::size_t>(i)]) && j["robots"][i]["name"] != names[static_cast<std::size_t>(i)])
        lcform::fuzz::bug(kTarget, "a JSON name that did not read back", names[static_cast<std::size_t>(i)]);
    if (valid_utf8(names[2]) && j["world"]["obstacles"][0]["name"] != names[2])
      lcform::fuzz::bug(kTarget, "an obstacle name that did not read back", names[2]);
  } catch (const std::exception& e) {
    lcform::fuzz::bug(kTarget, "exception", e.what());
  }
  return 0;
}
