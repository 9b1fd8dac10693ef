// Worlds judged by geometry alone: the reachability grid on rooms with doors
// narrower and wider than the formation's disc, the perturbed-scenario
// generator (the same text as the tuner's family), worlds redrawn from the
// episode seed, a world_invalid seed left out of every denominator, and a
// method's own refusal counted against that method only.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "lcform/core/reachability.hpp"
#include "lcform/core/scenario_family.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"

using namespace lcform;
using namespace lcform::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kPaper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path test_dir(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Obstacle box(const std::string& name, Vec2 center, Vec2 size) { return {name, Box{center, size, 0.0}}; }

/// A square room of inner half-width 0.6 m about `c` with walls 0.2 m thick
/// and a door of width `door` [m] in its left wall (0: closed).
World room(Vec2 c, double door) {
  World w;
  w.target = c;
  const double h = 0.6, t = 0.2;
  w.obstacles.push_back(box("top", {c.x, c.y + h + t / 2}, {2 * h + 2 * t, t}));
  w.obstacles.push_back(box("bottom", {c.x, c.y - h - t / 2}, {2 * h + 2 * t, t}));
  w.obstacles.push_back(box("right", {c.x + h + t / 2, c.y}, {t, 2 * h}));
  if (door <= 0.0) {
    w.obstacles.push_back(box("left", {c.x - h - t / 2, c.y}, {t, 2 * h}));
  } else {
    const double piece = h - door / 2;
    w.obstacles.push_back(box("left_low", {c.x - h - t / 2, c.y - h + piece / 2}, {t, piece}));
    w.obstacles.push_back(box("left_high", {c.x - h - t / 2, c.y + h - piece / 2}, {t, piece}));
  }
  return w;
}

/// The paper's scenario with overrides, as a file in `dir`.
fs::path scenario_file(const fs::path& dir, const std::string& name, const std::vector<Override>& overrides) {
  YAML::Node root = YAML::LoadFile(kPaper);
  apply_overrides(root, overrides, name);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << YAML::Dump(root);
  return p;
}

std::string obstacles_yaml(const World& w) {
  std::string s = "[";
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    const Box& b = std::get<Box>(w.obstacles[i].shape);
    std::ostringstream o;
    o.precision(17);
    o << (i > 0 ? ", " : "") << "{name: " << w.obstacles[i].name << ", type: box, center: [" << b.center.x << ", "
      << b.center.y << "], size: [" << b.size.x << ", " << b.size.y << "]}";
    s += o.str();
  }
  return s + "]";
}

}  // namespace

TEST(WorldValidity, GridFindsADoorWiderThanTheDiscAndNoneNarrower) {
  const double radius = 0.3;  // the disc: 0.6 m across
  const Vec2 start{0.0, 0.0}, goal{4.0, 0.0};
  // Wider than the disc: a path exists, and a complete test must find it.
  EXPECT_EQ(disc_path_problem(room(goal, 0.66), start, goal, radius, radius / 8), DiscPathProblem::none);
  // Narrower than the disc less the grid's margin (2 (r - h / sqrt 2)): no path.
  EXPECT_EQ(disc_path_problem(room(goal, 0.5), start, goal, radius, radius / 8), DiscPathProblem::no_path);
  EXPECT_EQ(disc_path_problem(room(goal, 0.0), start, goal, radius, radius / 8), DiscPathProblem::no_path);
  // A small disc goes through the narrow door.
  EXPECT_EQ(disc_path_problem(room(goal, 0.5), start, goal, 0.2, 0.025), DiscPathProblem::none);
  // Start and goal are checked exactly.
  World w;
  w.obstacles.push_back({"near", Circle{{0.5, 0.0}, 0.21}});
  EXPECT_EQ(disc_path_problem(w, start, goal, 0.3, 0.03), DiscPathProblem::start_blocked);
  w.obstacles[0] = {"near", Circle{{3.5, 0.0}, 0.21}};
  EXPECT_EQ(disc_path_problem(w, start, goal, 0.3, 0.03), DiscPathProblem::goal_blocked);
  // The way round everything is found (the grid's outer ring is free).
  World wall;
  wall.obstacles.push_back(box("wall", {2.0, 0.0}, {0.2, 6.0}));
  EXPECT_EQ(disc_path_problem(wall, start, goal, 0.3, 0.04), DiscPathProblem::none);
  // The closed room: two parts, the room's inside and the rest; component() and connected() agree.
  const World closed = room(goal, 0.0);
  const Vec2 both[] = {start, goal};
  const FreeSpaceGrid parts(closed, both, radius, radius / 8);
  EXPECT_FALSE(parts.connected(start, goal));
  EXPECT_EQ(parts.components(), 2);
  EXPECT_NE(parts.component(start), parts.component(goal));
  EXPECT_GE(parts.component(goal), 0);
  EXPECT_EQ(parts.component({goal.x - 0.7, goal.y}), -1);  // inside the left wall
  EXPECT_FALSE(parts.connected(start, goal));               // the same once labelled
  EXPECT_TRUE(parts.connected(start, {4.0, 1.14}));           // just above the room, inside the grid
  EXPECT_FALSE(parts.connected(start, {0.0, 50.0}));          // outside the grid: not known free
  // The grid enlarges its cell rather than exceed its budget of cells.
  const Vec2 points[] = {start, goal};
  const FreeSpaceGrid coarse(wall, points, 0.3, 1e-4, 10000);
  EXPECT_LE(static_cast<std::int64_t>(coarse.nx()) * coarse.ny(), 10000);
  EXPECT_TRUE(coarse.connected(start, goal));
}

TEST(WorldValidity, GridIsCompleteWhereTheStraightSegmentIsClear) {
  // Random disc fields: whenever the straight segment keeps the disc clear,
  // a path exists, so the grid must connect start and goal.
  std::mt19937_64 rng(7);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  int clear_cases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    World w;
    for (int i = 0; i < 6; ++i) w.obstacles.push_back({"d", Circle{{6.0 * u(), 3.0 * (u() - 0.5)}, 0.05 + 0.3 * u()}});
    const Vec2 a{0.0, 3.0 * (u() - 0.5)}, b{6.0, 3.0 * (u() - 0.5)};
    const double r = 0.1 + 0.2 * u();
    bool clear = true;
    for (int k = 0; k <= 400 && clear; ++k) {
      const Vec2 p = a + (k / 400.0) * (b - a);
      for (const Obstacle& o : w.obstacles) clear = clear && surface_distance(o, p) > r + 1e-3;
    }
    if (!clear) continue;
    ++clear_cases;
    EXPECT_EQ(disc_path_problem(w, a, b, r, r / 8), DiscPathProblem::none) << "trial " << trial;
  }
  EXPECT_GT(clear_cases, 10);
}

TEST(WorldValidity, PerturbedScenarioIsTheTunersFamilyText) {
  tuning::TuningSpec spec;
  spec.source = "test.yaml";
  spec.base_dir = fs::path(kPaper).parent_path().string();
  tuning::FamilySpec family;
  family.base = "paper.yaml";
  family.seeds = {1, 2, 77};
  family.obstacle_offset = 0.2;
  family.start_offset = 0.1;
  family.start_heading_deg = 5.0;
  family.follower_offset = 0.01;
  family.follower_heading_deg = 3.0;
  tuning::ScenarioSetSpec set;
  set.family = family;
  set.set = {{"simulation.duration", "40"}};
  const auto members = tuning::build_members(set, "train", spec, strategies());
  ASSERT_EQ(members.size(), 3u);
  ScenarioPerturbation p{0.2, 0.1, 5.0, 0.01, 3.0};
  const std::string base = read_text(kPaper);
  for (std::size_t i = 0; i < members.size(); ++i) {
    const std::string text = perturbed_scenario_yaml(base, fs::path(kPaper).lexically_normal().string(), set.set, p,
                                                     family.seeds[i], strategies());
    EXPECT_EQ(text, members[i].text) << "seed " << family.seeds[i];
  }
  // Deterministic, and the seed matters.
  EXPECT_EQ(perturbed_scenario_yaml(base, "paper.yaml", {}, p, 5, strategies()),
            perturbed_scenario_yaml(base, "paper.yaml", {}, p, 5, strategies()));
  EXPECT_NE(perturbed_scenario_yaml(base, "paper.yaml", {}, p, 5, strategies()),
            perturbed_scenario_yaml(base, "paper.yaml", {}, p, 6, strategies()));
  // Zero offsets move nothing: the leader keeps its pose and the obstacle its centre.
  const Scenario still =
      load_scenario_text(perturbed_scenario_yaml(base, "paper.yaml", {}, ScenarioPerturbation{}, 5, strategies()),
                         "still", strategies());
  const Scenario paper = load_scenario_text(base, "paper", strategies());
  EXPECT_EQ(still.robots[0].initial_pose.x, paper.robots[0].initial_pose.x);
  EXPECT_EQ(std::get<Circle>(still.world.obstacles[0].shape).center.y,
            std::get<Circle>(paper.world.obstacles[0].shape).center.y);
  EXPECT_NEAR(still.robots[2].initial_pose.y, paper.robots[2].initial_pose.y, 1e-12);
}

TEST(WorldValidity, ImpossibleWorldsAreRedrawnFromTheEpisodeSeed) {
  // An obstacle next to the start, moved by up to 0.6 m: some draws put it
  // on the formation's disc (r_f + 0.05 = 0.35 m), which are drawn again.
  const std::string suite_text =
      "name: redraw\nseed: 3\nbase_scenario: " + kPaper +
      "\nset: ['world.obstacles=[{name: o, type: circle, center: [0.85, 0.0], radius: 0.15}]']\n"
      "methods:\n  - {name: pf, reference: {type: potential_field}}\n"
      "families:\n  - {type: perturbed, seeds: 40, obstacle_offset: 0.6, start_offset: 0, start_heading_deg: 0}\n";
  const Suite suite = load_suite_text(suite_text, "redraw.yaml", ".", strategies());
  int redrawn = 0;
  for (int k = 0; k < 40; ++k) {
    const FamilyWorld w = episode_world(suite, 0, k, strategies());
    ASSERT_TRUE(w.valid) << w.invalid_reason;
    const FamilyWorld again = episode_world(suite, 0, k, strategies());
    EXPECT_EQ(again.attempt, w.attempt);
    EXPECT_EQ(again.scenario_yaml, w.scenario_yaml);
    if (w.attempt == 0) continue;
    ++redrawn;
    // The first draw was impossible, and the one used is the episode seed's draw `attempt`.
    const std::uint64_t es = episode_seed(suite.seed, suite.families[0].name, k);
    FamilyWorld first = draw_world(suite, 0, k, world_seed(es, 0), strategies());
    EXPECT_NE(world_problem(suite, first, strategies()), "");
    EXPECT_EQ(w.world_seed, world_seed(es, w.attempt));
    EXPECT_EQ(draw_world(suite, 0, k, w.world_seed, strategies()).scenario_yaml, w.scenario_yaml);
  }
  EXPECT_GT(redrawn, 0);
  EXPECT_LT(redrawn, 40);
}

TEST(WorldValidity, InvalidWorldsAreLeftOutAndRefusalsCountAgainstTheMethod) {
  const fs::path dir = test_dir("world-validity");
  const World enclosed = room({6.0, 0.0}, 0.0);
  World near_target;
  const std::vector<Override> quick = {{"simulation.duration", "40"}};
  std::vector<Override> o1 = quick, o2 = quick;
  o1.push_back({"world.obstacles", obstacles_yaml(enclosed)});
  // An obstacle 0.94 m from the target: inside the limit cycle's r_v = 1 m circle, nothing else.
  o2.push_back({"world.obstacles", "[{name: near, type: circle, center: [5.5, 0.8], radius: 0.2}]"});
  scenario_file(dir, "ok", quick);
  scenario_file(dir, "enclosed", o1);
  scenario_file(dir, "refused", o2);
  const std::string suite_text =
      "name: validity\nseed: 5\nbase_scenario: " + kPaper +
      "\nmethods:\n  - {name: lc, reference: {type: limit_cycle, r_v: 1.0}}\n"
      "  - {name: pf, reference: {type: potential_field}}\n"
      "  - {name: op, reference: {type: ompl_path, clearance: 0.6, iterations: 500}}\n"
      "families:\n  - {name: mine, type: fixed, scenarios: [ok.yaml, enclosed.yaml, refused.yaml]}\n";
  const Suite suite = load_suite_text(suite_text, (dir / "validity.yaml").string(), dir.string(), strategies());
  ASSERT_EQ(suite.families[0].seeds, 3);
  const SuiteResults r = run_suite(suite, strategies(), 2);
  ASSERT_EQ(r.episodes.size(), 9u);
  // Order: method, family, seed index.
  const EpisodeResult& lc_ok = r.episodes[0];
  const EpisodeResult& lc_enclosed = r.episodes[1];
  const EpisodeResult& lc_refused = r.episodes[2];
  const EpisodeResult& pf_enclosed = r.episodes[4];
  const EpisodeResult& pf_refused = r.episodes[5];
  EXPECT_TRUE(lc_ok.reached());
  // The enclosed target: impossible whatever the method, for both.
  EXPECT_TRUE(lc_enclosed.world_invalid);
  EXPECT_TRUE(pf_enclosed.world_invalid);
  EXPECT_NE(lc_enclosed.reason.find("no collision-free path"), std::string::npos) << lc_enclosed.reason;
  EXPECT_FALSE(lc_enclosed.path_length.has_value());
  // The limit cycle refuses the target inside its r_v circle: its failure, with the reason; the field runs.
  EXPECT_FALSE(lc_refused.world_invalid);
  EXPECT_EQ(lc_refused.status, RunStatus::invalid);
  EXPECT_NE(lc_refused.reason.find("r_v"), std::string::npos) << lc_refused.reason;
  EXPECT_FALSE(lc_refused.path_length.has_value());
  EXPECT_FALSE(lc_refused.min_obstacle_clearance.has_value());
  EXPECT_TRUE(pf_refused.ran());
  // A planner's set-up failure is its own too: with 0.6 m of clearance OMPL
  // finds the target's disc blocked (0.74 m from the obstacle) and ends no_path.
  const EpisodeResult& op_refused = r.episodes[8];
  EXPECT_FALSE(op_refused.world_invalid);
  EXPECT_EQ(op_refused.status, RunStatus::no_path) << op_refused.reason;
  EXPECT_FALSE(op_refused.path_length.has_value());
  EXPECT_TRUE(op_refused.planning_time.has_value());  // measured: the planner ran

  // results.csv: world_invalid with nothing measured, the refusal's metrics empty, never 0 or inf.
  const std::string csv = results_csv(suite, r);
  EXPECT_EQ(csv.find(",inf"), std::string::npos);
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows[1].rfind("lc,mine,1,", 0), 0u);
  EXPECT_NE(rows[1].find(",world_invalid,,,,,,,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2].find(",invalid,0,,,,,,"), std::string::npos) << rows[2];
  // The success table and the McNemar test count 2 seeds (the possible worlds), the refusal as a failure.
  const std::string report = report_markdown(suite, r);
  EXPECT_NE(report.find("| mine | lc | 2 | 1 | 0.50 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| mine | 3 | 2 | 0 | 1 |"), std::string::npos);
  EXPECT_NE(report.find("| mine | op | 2 | 1 | 0.50 |"), std::string::npos) << report;
  const std::string stats = stats_csv(suite, r);
  EXPECT_NE(stats.find("mine,reached,lc,pf,2,mcnemar,0,"), std::string::npos) << stats;
  // benchmark.log has no run for the impossible world.
  const std::string log = benchmark_log(suite, r);
  EXPECT_NE(log.find("\n2 runs\n"), std::string::npos);
  EXPECT_EQ(log.find("\n3 runs\n"), std::string::npos);
}
