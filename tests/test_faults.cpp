// Faults in the loop (faults.hpp, README "Faults"): each fault happens as
// stated (noise of the given std, a camera that holds its frame, latency of
// exactly latency / dt steps, lost frames and messages at their probability,
// dead band, saturation and delay of the wheels, dropouts with their
// fallbacks), the format validates and round-trips, and the paper's run under
// the README's stated fault level keeps its formation within the stated bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "lcform/core/fault_model.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

/// One robot at the origin heading +x on a line reference at 0.2 m/s, no target.
std::string one_robot(const std::string& faults, double duration = 10.0) {
  std::ostringstream s;
  s << "name: faults\nseed: 3\nsimulation: {dt: 0.01, duration: " << duration
    << "}\nworld: {target: null}\nrobots:\n  - {name: r1, pose: [0, 0, 0]}\nleader:\n"
       "  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\nfaults: "
    << faults << "\n";
  return s.str();
}

std::string paper_path() { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml"; }

experiments::RunResult run_text(const std::string& text) {
  const Scenario sc = load_scenario_text(text, "faults.yaml", experiments::strategies());
  return experiments::simulate(sc, experiments::strategies());
}

experiments::RunResult run_paper(const std::vector<std::string>& sets) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  const Scenario sc = load_scenario_file(paper_path(), experiments::strategies(), options);
  return experiments::simulate(sc, experiments::strategies());
}

/// Rows of one robot, in step order.
std::vector<RobotFrame> frames_of(const experiments::RunResult& run, int robot) {
  std::vector<RobotFrame> out;
  for (const RobotRow& row : run.recorder->robots())
    if (row.robot == robot) out.push_back(row.frame);
  return out;
}

bool same(const Pose& a, const Pose& b) { return a.x == b.x && a.y == b.y && a.theta == b.theta; }

/// An option of fault `type` as the scenario resolved it.
const ParamValue& fault_option(const Scenario& sc, const std::string& type, const std::string& name) {
  for (const StrategyConfig& f : sc.faults)
    if (f.type == type) return f.params.at(name);
  throw std::out_of_range("no fault " + type);
}

double fault_number(const Scenario& sc, const std::string& type, const std::string& name) {
  return std::get<double>(fault_option(sc, type, name));
}

TEST(Faults, OffByDefaultAndNothingActs) {
  const auto run = run_text(one_robot("{}"));
  EXPECT_FALSE(run.simulator->has_faults());
  for (const RobotFrame& f : frames_of(run, 0)) {
    EXPECT_TRUE(same(f.sensed, f.pose));
    EXPECT_EQ(f.fault_flags, 0u);
    EXPECT_EQ(f.applied.v, f.limited.v);
  }
}

TEST(Faults, PoseNoiseHasTheStatedStandardDeviation) {
  const auto run = run_text(one_robot("{sensing: {pose_noise_std: [0.01, 0.02, 0.03]}}", 40.0));
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  const auto frames = frames_of(run, 0);
  for (const RobotFrame& f : frames) {
    const double e[3] = {f.sensed.x - f.pose.x, f.sensed.y - f.pose.y, f.sensed.theta - f.pose.theta};
    for (int k = 0; k < 3; ++k) {
      sum[k] += e[k];
      sq[k] += e[k] * e[k];
    }
    EXPECT_TRUE(f.fault_flags & kFaultSensingNoise);
  }
  const double n = static_cast<double>(frames.size());
  ASSERT_GT(n, 3000);
  const double expected[3] = {0.01, 0.02, 0.03};
  for (int k = 0; k < 3; ++k) {
    const double mean = sum[k] / n;
    const double sd = std::sqrt(sq[k] / n - mean * mean);
    EXPECT_NEAR(sd, expected[k], 0.05 * expected[k]) << k;  // 4000 samples: ~1.1% standard error
    EXPECT_NEAR(mean, 0.0, 4.0 * expected[k] / std::sqrt(n)) << k;
  }
}

TEST(Faults, MapFormOfTheNoiseInDegrees) {
  const Scenario sc = load_scenario_text(one_robot("{sensing: {pose_noise_std: {position: 0.002, heading_deg: 0.5}}}"),
                                         "f.yaml", experiments::strategies());
  const auto& noise = std::get<std::vector<double>>(fault_option(sc, "sensing", "pose_noise_std"));
  ASSERT_EQ(noise.size(), 3u);
  EXPECT_EQ(noise[0], 0.002);
  EXPECT_EQ(noise[1], 0.002);
  EXPECT_DOUBLE_EQ(noise[2], deg_to_rad(0.5));
}

TEST(Faults, TenHertzCameraHoldsItsFrameForTenSteps) {
  const auto run = run_text(one_robot("{sensing: {rate: 10}}"));
  const auto frames = frames_of(run, 0);
  ASSERT_GT(frames.size(), 900u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::size_t taken = k / 10 * 10;
    EXPECT_TRUE(same(frames[k].sensed, frames[taken].pose)) << k;
    EXPECT_EQ((frames[k].fault_flags & kFaultSensingStale) != 0, k % 10 != 0) << k;
  }
}

TEST(Faults, SensingLatencyShiftsByExactlyLatencyOverDtSteps) {
  const auto run = run_text(one_robot("{sensing: {latency: 0.05}}"));
  const auto frames = frames_of(run, 0);
  ASSERT_EQ(fault_number(run.simulator->scenario(), "sensing", "latency"), 0.05);  // 5 steps of 0.01 s
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Pose expected = k >= 5 ? frames[k - 5].pose : run.simulator->scenario().robots[0].initial_pose;
    EXPECT_TRUE(same(frames[k].sensed, expected)) << k;
  }
  // The leader tracks a pose 50 ms old: it lags its reference, but still follows it.
  EXPECT_EQ(run.summary.status, RunStatus::completed);
}

TEST(Faults, LostFramesAtTheirProbabilityAndTheLastIsHeld) {
  const auto run = run_text(one_robot("{sensing: {drop_probability: 0.3}}", 40.0));
  const auto frames = frames_of(run, 0);
  int lost = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].fault_flags & kFaultFrameLost) {
      ++lost;
      EXPECT_TRUE(same(frames[k].sensed, frames[k - 1].sensed)) << k;
    } else {
      EXPECT_TRUE(same(frames[k].sensed, frames[k].pose)) << k;
    }
  }
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(frames.size()), 0.3, 0.03);
}

TEST(Faults, DeadBandZeroesSmallWheelSpeeds) {
  // The line asks for 0.2 m/s on both wheels: below a 0.3 m/s dead band the
  // robot does not move until its tracking error makes the law ask for more.
  const auto run = run_text(one_robot("{actuation: {dead_band: 0.3}}", 3.0));
  const auto frames = frames_of(run, 0);
  const double r = run.simulator->scenario().robots[0].half_wheel_separation();
  int zeroed = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const WheelSpeeds asked = to_wheels(frames[k].limited, r);
    EXPECT_EQ(frames[k].wheels.left, std::abs(asked.left) < 0.3 ? 0.0 : asked.left) << k;
    EXPECT_EQ(frames[k].wheels.right, std::abs(asked.right) < 0.3 ? 0.0 : asked.right) << k;
    zeroed += std::abs(asked.left) < 0.3 && asked.left != 0.0 ? 1 : 0;
  }
  EXPECT_GT(zeroed, 10);
  EXPECT_EQ(frames[10].pose.x, 0.0);  // it stood still at first
  EXPECT_GE(run.summary.faults.fault_steps[0], zeroed);
}

TEST(Faults, WheelSaturationClampsEachWheel) {
  const auto run = run_text(one_robot("{actuation: {wheel_speed_max: 0.1}}", 5.0));
  const auto frames = frames_of(run, 0);
  for (const RobotFrame& f : frames) {
    EXPECT_LE(std::abs(f.wheels.left), 0.1);
    EXPECT_LE(std::abs(f.wheels.right), 0.1);
  }
  // Half the asked speed: the path is about half as long.
  EXPECT_NEAR(run.summary.robots[0].path_length, 0.1 * 5.0, 0.02);
}

TEST(Faults, ActuationDelayShiftsTheWheelsByExactlyDelayOverDtSteps) {
  const auto run = run_text(one_robot("{actuation: {delay: 0.05}}", 5.0));
  const auto frames = frames_of(run, 0);
  const double r = run.simulator->scenario().robots[0].half_wheel_separation();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const WheelSpeeds expected = k >= 5 ? to_wheels(frames[k - 5].limited, r) : WheelSpeeds{};
    EXPECT_EQ(frames[k].wheels.left, expected.left) << k;
    EXPECT_EQ(frames[k].wheels.right, expected.right) << k;
  }
}

TEST(Faults, LostCommandsAtTheirProbabilityHoldOrEstimate) {
  for (const char* mode : {"hold", "estimate"}) {
    const auto run = run_paper({std::string("faults={communication: {drop_probability: 0.5, on_loss: ") + mode + "}}"});
    EXPECT_EQ(run.summary.status, RunStatus::reached) << mode;
    const auto r2 = frames_of(run, 1);
    int lost = 0;
    for (const RobotFrame& f : r2) lost += (f.fault_flags & kFaultCommandLost) ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(r2.size()), 0.5, 0.04) << mode;
    for (const ConstraintMetrics& c : run.summary.constraints)
      if (c.label.kind == ConstraintKind::distance) {
        EXPECT_LT(c.max_error.value(), 0.01) << mode;
      }
  }
}

TEST(Faults, CommandLatencyAndLossAsTheFollowerHearsIt) {
  // The model itself: leader r1 sends k / 100 m/s at step k; r2 hears it 3 steps late,
  // and with every message lost holds zero (nothing ever arrived) or estimates from poses.
  for (const char* mode : {"latency", "hold", "estimate"}) {
    std::string faults = std::string(mode) == "latency" ? "{communication: {latency: 0.03}}"
                         : std::string(mode) == "hold"  ? "{communication: {drop_probability: 1}}"
                                                        : "{communication: {drop_probability: 1, on_loss: estimate}}";
    const std::string text = "name: c\nsimulation: {dt: 0.01, duration: 1, settling_time: 0.5}\nworld: {target: null}\nrobots:\n"
                             "  - {name: r1, pose: [0, 0, 0]}\n  - {name: r2, pose: [-0.3, 0, 0]}\nleader:\n"
                             "  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\nformation:\n"
                             "  followers: [{robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.25, psi_deg: 180}}]\n"
                             "faults: " + faults + "\n";
    const Scenario sc = load_scenario_text(text, "c.yaml", experiments::strategies());
    // The communication fault as a strategy on its own (fault_model.hpp), with
    // the sensed history the simulator would keep: two frames of r1, one step apart.
    const StrategyConfig& config = sc.faults.front();
    auto model = experiments::strategies().faults.find(config.type)->create(config.params);
    const std::vector<std::string> names = {"r1", "r2"};
    FaultContext context;
    context.seed = sc.seed;
    context.dt = sc.simulation.dt;
    context.robots = sc.robots;
    context.robot_names = names;
    model->setup(context);
    std::vector<Pose> last = {sc.robots[0].initial_pose, sc.robots[1].initial_pose}, previous = last;
    std::vector<std::int64_t> last_step = {-1, -1}, previous_step = {-1, -1};
    for (std::int64_t k = 0; k < 20; ++k) {
      previous = last;
      previous_step = last_step;
      last[0].x = 0.001 * static_cast<double>(k);  // r1 moves 1 mm per step along x
      last_step = {k, k};
      const SensedHistory_<double> history{last, previous, last_step, previous_step};
      const Twist sent{0.01 * static_cast<double>(k), 0.0};
      model->sent(0, k, sent);
      Twist heard = sent;
      const unsigned flags = model->hear(1, 0, k, history, heard);
      if (std::string(mode) == "latency") {
        EXPECT_EQ(heard.v, k >= 3 ? 0.01 * static_cast<double>(k - 3) : 0.0) << k;
        EXPECT_EQ((flags & kFaultCommandLost) != 0, k < 3) << k;
      } else if (std::string(mode) == "hold") {
        EXPECT_EQ(heard.v, 0.0) << k;
        EXPECT_TRUE(flags & kFaultCommandLost);
      } else {
        // The estimate from the two latest frames: 0.1 m/s from the second step on.
        EXPECT_NEAR(heard.v, k >= 1 ? 0.1 : 0.0, 1e-12) << k;
      }
    }
  }
  // On the paper's run, 200 ms late commands still keep the formation.
  const auto late = run_paper({"faults={communication: {latency: 0.2}}"});
  EXPECT_EQ(late.summary.status, RunStatus::reached);
  EXPECT_EQ(fault_number(late.simulator->scenario(), "communication", "latency"), 0.2);
  EXPECT_NE(late.trajectory_hash, run_paper({}).trajectory_hash);
}

TEST(Faults, AStoppedFollowerStaysAndTheOthersGoOnWithAFallback) {
  const auto run = run_paper({"faults={dropouts: [{robot: r2, time: 10, mode: stop}]}"});
  EXPECT_EQ(run.summary.status, RunStatus::reached);  // r1 reaches the target without r2
  const auto r2 = frames_of(run, 1);
  ASSERT_GT(r2.size(), 1100u);
  for (std::size_t k = 1000; k < r2.size(); ++k) {
    EXPECT_TRUE(same(r2[k].pose, r2[1000].pose)) << k;
    EXPECT_EQ(r2[k].applied.v, 0.0);
    EXPECT_TRUE(r2[k].fault_flags & kFaultDropped);
  }
  EXPECT_FALSE(r2[999].fault_flags & kFaultDropped);
  const FaultMetrics& f = run.summary.faults;
  ASSERT_EQ(f.dropouts.size(), 1u);
  EXPECT_EQ(f.dropouts[0].robot, 1);
  EXPECT_NEAR(f.dropouts[0].time, 10.0, 1e-9);
  // r3 (l-l to r1 and r2) loses r2 and keeps its start (l, psi) to r1.
  ASSERT_EQ(f.fallbacks.size(), 1u);
  EXPECT_EQ(f.fallbacks[0].event.follower, 2);
  EXPECT_EQ(f.fallbacks[0].event.lost, 1);
  EXPECT_EQ(f.fallbacks[0].event.leader, 0);
  EXPECT_NEAR(f.fallbacks[0].event.l, 0.2, 1e-9);
  EXPECT_LT(f.fallbacks[0].max_l_error, 0.005);
  EXPECT_LT(f.fallbacks[0].max_psi_error, deg_to_rad(2.0));
  // r3 still moves with r1: its distance to r1 stays ~0.2 m at the end.
  const auto r1 = frames_of(run, 0);
  const auto r3 = frames_of(run, 2);
  const Pose& a = r1.back().pose;
  const Pose& b = r3.back().pose;
  EXPECT_NEAR(std::hypot(a.x - (b.x + 0.05 * std::cos(b.theta)), a.y - (b.y + 0.05 * std::sin(b.theta))), 0.2, 0.005);
  // The constraints of r2 and r3's old ones left the metrics at 10 s.
  for (const ConstraintMetrics& c : run.summary.constraints) {
    ASSERT_TRUE(c.ended.has_value());
    EXPECT_NEAR(*c.ended, 10.0, 1e-9);
  }
  EXPECT_NE(run.summary.brief_report(run.simulator->scenario()).find("fallback"), std::string::npos);
  EXPECT_NE(experiments::summary_json(run).find("\"fallbacks\""), std::string::npos);
}

TEST(Faults, AFollowerThatLeavesIsNoLongerAnObstacle) {
  const auto run = run_paper({"faults={dropouts: [{robot: r2, time: 5, mode: leave}]}"});
  EXPECT_EQ(run.summary.status, RunStatus::reached);
  for (const RobotRow& row : run.recorder->robots()) {
    if (row.t < 5.0 - 1e-9) continue;
    if (row.robot == 1) {
      EXPECT_EQ(row.frame.safety.robot, -1);
      EXPECT_FALSE(row.frame.safety.in_collision);
    } else {
      EXPECT_NE(row.frame.safety.robot, 1);
    }
  }
  EXPECT_EQ(run.summary.faults.dropouts.at(0).mode, Availability::left);
}

TEST(Faults, LosingTheOnlyLeaderFallsBackToItsLeader) {
  // SB12C_SB23C: r3 keeps (l, psi) to r2; r2 stops, r3 goes on with r1.
  const auto run = run_paper({"formation={preset: SB12C_SB23C, l12: 0.2, psi12_deg: 260, l23: 0.2, psi23_deg: 260}",
                              "faults={dropouts: [{robot: r2, time: 8}]}"});
  EXPECT_EQ(run.summary.status, RunStatus::reached);
  ASSERT_EQ(run.summary.faults.fallbacks.size(), 1u);
  EXPECT_EQ(run.summary.faults.fallbacks[0].event.leader, 0);
  EXPECT_LT(run.summary.faults.fallbacks[0].max_l_error, 0.005);
}

TEST(Faults, StatedFaultLevelOnThePaperRun) {
  // README "Faults": 2 mm / 0.5 deg noise, a 20 Hz camera, 50 ms latency.
  const auto run = run_paper(
      {"faults={sensing: {pose_noise_std: {position: 0.002, heading_deg: 0.5}, rate: 20, latency: 0.05}}"});
  EXPECT_EQ(run.summary.status, RunStatus::reached);
  double max_l = 0.0, max_psi = 0.0;
  for (const ConstraintMetrics& c : run.summary.constraints) {
    if (c.label.kind == ConstraintKind::distance) max_l = std::max(max_l, c.max_error.value());
    else max_psi = std::max(max_psi, c.max_error.value());
  }
  EXPECT_LT(max_l, 0.02);
  EXPECT_LT(max_psi, deg_to_rad(5.0));
  EXPECT_GT(max_l, 0.001);  // the faults did act
  EXPECT_EQ(run.summary.safety.collision_steps, 0);
}

TEST(Faults, ValidationNamesTheKeyAndTheReason) {
  auto message = [](const std::string& faults) {
    try {
      load_scenario_text(one_robot(faults), "bad.yaml", experiments::strategies());
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("{sensing: {rate: 200}}").find("faults.sensing.rate"), std::string::npos);
  EXPECT_NE(message("{sensing: {drop_probability: 1.5}}").find("faults.sensing.drop_probability"), std::string::npos);
  EXPECT_NE(message("{sensing: {pose_noise_std: [0.1, -1, 0]}}").find("faults.sensing.pose_noise_std[1]"), std::string::npos);
  EXPECT_NE(message("{sensing: {laterncy: 0.1}}").find("did you mean 'latency'"), std::string::npos);
  EXPECT_NE(message("{actuation: {dead_band: 0.5, wheel_speed_max: 0.2}}").find("faults.actuation.dead_band"), std::string::npos);
  EXPECT_NE(message("{communication: {on_loss: guess}}").find("hold, estimate"), std::string::npos);
  EXPECT_NE(message("{dropouts: [{robot: r1, time: 1}]}").find("cannot drop out"), std::string::npos);
  EXPECT_NE(message("{dropouts: [{robot: r9, time: 1}]}").find("no robot named 'r9'"), std::string::npos);
  EXPECT_NE(message("{dropouts: [{robot: r1}]}").find("faults.dropouts[0].time"), std::string::npos);
  EXPECT_NE(message("{dropouts: [{robot: r1, time: 1, mode: vanish}]}").find("stop, leave"), std::string::npos);
  EXPECT_EQ(message("{sensing: {rate: 100}}"), "");  // exactly the control rate is fine
}

TEST(Faults, ResolvedFileRoundTrips) {
  LoadOptions options;
  options.overrides.push_back(parse_override(
      "faults={sensing: {pose_noise_std: {position: 0.002, heading_deg: 0.5}, rate: 20, latency: 0.05, "
      "drop_probability: 0.1}, actuation: {wheel_speed_max: 0.5, dead_band: 0.001, delay: 0.03}, "
      "communication: {latency: 0.02, drop_probability: 0.2, on_loss: estimate}, "
      "dropouts: [{robot: r3, time: 12.5, mode: leave}, {robot: r2, time: 20}]}"));
  const Scenario a = load_scenario_file(paper_path(), experiments::strategies(), options);
  const std::string text = write_scenario_yaml(a);
  const Scenario b = load_scenario_text(text, "resolved.yaml", experiments::strategies());
  EXPECT_EQ(write_scenario_yaml(b), text);
  EXPECT_EQ(std::get<std::vector<double>>(fault_option(b, "sensing", "pose_noise_std")),
            std::get<std::vector<double>>(fault_option(a, "sensing", "pose_noise_std")));
  EXPECT_EQ(fault_number(b, "actuation", "delay"), fault_number(a, "actuation", "delay"));
  EXPECT_EQ(std::get<std::string>(fault_option(b, "communication", "on_loss")), "estimate");
  const auto& drops = record_items(std::get<ParamRecords>(fault_option(b, "dropouts", "dropouts")));
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(std::get<std::string>(drops[0].at("robot")), "r3");
  EXPECT_EQ(std::get<std::string>(drops[0].at("mode")), "leave");
  EXPECT_EQ(std::get<std::string>(drops[1].at("mode")), "stop");
  // Without faults the resolved file has no faults section (and so the same scenario hash as before).
  const Scenario clean = load_scenario_file(paper_path(), experiments::strategies());
  EXPECT_EQ(write_scenario_yaml(clean).find("faults"), std::string::npos);
}

}  // namespace
}  // namespace lcform
