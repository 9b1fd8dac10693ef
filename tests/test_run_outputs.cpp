// What a run writes, and that it is reproducible: the resolved scenario runs
// again to the same numbers bit for bit; --set reaches any key; outputs are
// written completely or not at all.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

std::string paper() { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml"; }

// Each test gets a parent folder of its own (ctest runs tests in parallel).
fs::path fresh_dir(const std::string& name) {
  const fs::path parent = fs::path(LCFORM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(parent);
  fs::create_directories(parent);
  return parent / "run";
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool same_trajectories(const experiments::RunResult& a, const experiments::RunResult& b) {
  const auto& ra = a.recorder->robots();
  const auto& rb = b.recorder->robots();
  if (ra.size() != rb.size()) return false;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    if (std::memcmp(&ra[i].frame.pose, &rb[i].frame.pose, sizeof(Pose)) != 0) return false;
    if (std::memcmp(&ra[i].frame.applied, &rb[i].frame.applied, sizeof(Twist)) != 0) return false;
  }
  return true;
}

TEST(RunOutputs, ResolvedScenarioRunsAgainToTheSameNumbers) {
  const auto& reg = experiments::strategies();
  const Scenario original = load_scenario_file(paper(), reg);
  const auto first = experiments::simulate(original, reg);
  const Scenario reloaded = load_scenario_text(first.resolved_yaml, "scenario.resolved.yaml", reg);
  const auto second = experiments::simulate(reloaded, reg);
  EXPECT_EQ(write_scenario_yaml(reloaded), first.resolved_yaml);  // a fixed point
  EXPECT_EQ(second.scenario_hash, first.scenario_hash);
  EXPECT_TRUE(same_trajectories(first, second));
  EXPECT_EQ(first.summary.time_to_target, second.summary.time_to_target);
}

TEST(RunOutputs, SameSeedSameNumbers) {
  const auto& reg = experiments::strategies();
  LoadOptions options;
  options.seed = 42;
  const Scenario s = load_scenario_file(paper(), reg, options);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_TRUE(same_trajectories(experiments::simulate(s, reg), experiments::simulate(s, reg)));
}

TEST(RunOutputs, SetReachesAnyKey) {
  const auto& reg = experiments::strategies();
  LoadOptions options;
  options.overrides = {parse_override("simulation.dt=0.02"), parse_override("robots[0].pose=[0,0.5,1.57]"),
                       parse_override("leader.tracking.k1=3"), parse_override("formation.psi12_deg=250")};
  const Scenario s = load_scenario_file(paper(), reg, options);
  EXPECT_EQ(s.simulation.dt, 0.02);
  EXPECT_EQ(s.robots[0].initial_pose.y, 0.5);
  EXPECT_EQ(s.robots[0].initial_pose.theta, 1.57);
  EXPECT_EQ(std::get<double>(s.teams[0].tracking.params.at("k1")), 3.0);
  EXPECT_EQ(std::get<double>(s.teams[0].followers[0].law.params.at("psi_deg")), 250.0);
}

TEST(RunOutputs, RunWritesEveryFileWithTheDocumentedColumns) {
  const fs::path dir = fresh_dir("paper");
  experiments::RunArgs args;
  args.scenario = paper();
  args.out = dir.string();
  std::ostringstream out, err;
  ASSERT_EQ(experiments::run_command(args, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("reached"), std::string::npos);
  EXPECT_EQ(read(dir / "trajectory.csv").rfind("t,robot,x,y,theta,v_cmd,omega_cmd,v,omega,v_left,v_right", 0), 0u);
  EXPECT_EQ(read(dir / "leader.csv").rfind("t,x_r,y_r,theta_r,v_r,omega_r,e1,e2,e3,mode,obstacle,team\n", 0), 0u);
  EXPECT_EQ(read(dir / "formation.csv").rfind("t,follower,leader,kind,value,setpoint,team\n", 0), 0u);
  for (const char* png : {"paths.png", "tracking_errors.png", "distances.png", "bearing.png"})
    EXPECT_TRUE(fs::exists(dir / png)) << png;
  const std::string csv = read(dir / "trajectory.csv") + read(dir / "leader.csv") + read(dir / "formation.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);

  const auto summary = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_EQ(summary["schema_version"], 1);
  EXPECT_EQ(summary["outcome"]["status"], "reached");
  EXPECT_TRUE(summary["outcome"]["time_to_target"].is_number());
  EXPECT_EQ(summary["formation"].size(), 4u);
  EXPECT_TRUE(summary["provenance"]["lcform_commit"].is_string());
  EXPECT_TRUE(summary["provenance"]["libraries"]["eigen"].is_string());
  EXPECT_EQ(summary["provenance"]["seed"], 1);
  EXPECT_EQ(summary["provenance"]["scenario_hash"].get<std::string>().size(), 16u);
  EXPECT_TRUE(summary["timing"]["mean_step_time"].is_number());
  EXPECT_EQ(summary["world"]["obstacles"][0]["avoidance_radius"], 1.0);

  // The resolved scenario is itself a valid scenario.
  std::ostringstream vout, verr;
  EXPECT_EQ(experiments::validate_command((dir / "scenario.resolved.yaml").string(), {}, vout, verr), 0) << verr.str();
}

TEST(RunOutputs, ABadScenarioWritesNothingAndKeepsAnEarlierRun) {
  const fs::path dir = fresh_dir("keep");
  experiments::RunArgs args;
  args.scenario = paper();
  args.out = dir.string();
  args.figures = false;
  std::ostringstream out, err;
  ASSERT_EQ(experiments::run_command(args, out, err), 0) << err.str();
  const std::string before = read(dir / "summary.json");

  args.sets = {"simulation.dt=-0.01"};
  std::ostringstream out2, err2;
  EXPECT_EQ(experiments::run_command(args, out2, err2), 2);
  EXPECT_NE(err2.str().find("simulation.dt"), std::string::npos);
  EXPECT_EQ(read(dir / "summary.json"), before);

  const fs::path never = dir.parent_path() / "never";
  args.out = never.string();
  std::ostringstream out3, err3;
  EXPECT_EQ(experiments::run_command(args, out3, err3), 2);
  EXPECT_FALSE(fs::exists(never));
  for (const auto& entry : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos) << entry.path();
}

TEST(RunOutputs, FailedFiguresLeaveNothingBehind) {
  const fs::path dir = fresh_dir("no-figures");
  ::setenv("LCFORM_PLOT_SCRIPT", "/nonexistent/plot.py", 1);
  experiments::RunArgs args;
  args.scenario = paper();
  args.out = dir.string();
  std::ostringstream out, err;
  EXPECT_EQ(experiments::run_command(args, out, err), 1);
  ::unsetenv("LCFORM_PLOT_SCRIPT");
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_NE(err.str().find("nothing was written"), std::string::npos);
}

TEST(RunOutputs, ListNamesEveryStrategyWithItsOptions) {
  std::ostringstream out;
  EXPECT_EQ(experiments::list_command(out), 0);
  for (const char* name : {"limit_cycle", "kanayama", "separation_bearing", "separation_separation", "SB12C_SB13SB23C",
                           "SB12C_SB13C", "SB12C_SB23C", "k1", "psi_deg", "r_v", "m/s"})
    EXPECT_NE(out.str().find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace lcform
