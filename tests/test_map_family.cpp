// The map family (families_map.cpp): start-target pairs on the shipped maps
// that are free for the disc (exact distances), at the stated straight-line
// distance, connected for the disc, the leader facing the target;
// deterministic for a seed; the episode's scenario takes the map as
// world.map; a suite with a map family loads and its episodes are possible
// worlds; impossible knobs are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/reachability.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_families.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::experiments {
namespace {

std::string map_path(const char* name) { return std::string(LCFORM_SOURCE_DIR) + "/experiments/maps/" + name; }

FamilySpec map_family(const std::string& file, std::map<std::string, double> knobs = {}) {
  FamilySpec f;
  f.type = FamilyType::map;
  f.name = "floor";
  f.map_file = file;
  for (const FamilyKnob& k : family_info(FamilyType::map).knobs) f.knobs[k.name] = k.default_value;
  for (const auto& [k, v] : knobs) f.knobs[k] = v;
  return f;
}

TEST(MapFamily, PairsAreFreeAtTheirDistanceConnectedAndFacing) {
  for (const char* name : {"office.yaml", "warehouse.yaml"}) {
    SCOPED_TRACE(name);
    const FamilySpec f = map_family(map_path(name), {{"min_distance", 4.0}, {"max_distance", 7.0}});
    const OccupancyMap map = load_map_file(map_path(name));
    World world;
    for (const Box& b : map.boxes) world.obstacles.push_back({"b", b});
    const double radius = f.knobs.at("disc_radius");
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const FamilyWorld w = generate_family(f, seed);
      const Vec2 start{w.start.x, w.start.y};
      EXPECT_EQ(w.map_file, map_path(name));
      EXPECT_EQ(w.obstacles.size(), map.boxes.size());
      const double d = norm(w.target - start);
      EXPECT_GE(d, 4.0);
      EXPECT_LE(d, 7.0);
      for (const Obstacle& o : world.obstacles) {
        EXPECT_GT(surface_distance(o, start), radius);
        EXPECT_GT(surface_distance(o, w.target), radius);
      }
      EXPECT_EQ(disc_path_problem(world, start, w.target, radius, radius / 8.0), DiscPathProblem::none);
      EXPECT_NEAR(w.start.theta, std::atan2(w.target.y - start.y, w.target.x - start.x), 1e-15);
      // Inside the image.
      EXPECT_GT(start.x, map.origin.x);
      EXPECT_LT(start.x, map.origin.x + map.width * map.resolution);
    }
    // Deterministic for a seed, and varies with it.
    const FamilyWorld a = generate_family(f, 77), b = generate_family(f, 77), c = generate_family(f, 78);
    EXPECT_EQ(a.start.x, b.start.x);
    EXPECT_EQ(a.target.y, b.target.y);
    EXPECT_NE(a.start.x, c.start.x);
  }
}

TEST(MapFamily, TheEpisodeScenarioTakesTheMapAsWorldMap) {
  const FamilyWorld w = generate_family(map_family(map_path("office.yaml")), 5);
  const std::vector<Override> overrides = world_overrides(w);
  ASSERT_FALSE(overrides.empty());
  EXPECT_EQ(overrides[0].path, "world.map");
  EXPECT_EQ(overrides[1].path, "world.obstacles");
  EXPECT_EQ(overrides[1].value, "[]");  // the base's own obstacle goes
  LoadOptions o;
  o.overrides = overrides;
  o.check_reference = false;  // the paper's r_v = 1 m would hold a target near a wall: the world, whatever the method
  const Scenario sc =
      load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml", strategies(), o);
  ASSERT_NE(sc.world.map, nullptr);
  EXPECT_EQ(sc.world.map->yaml_path, map_path("office.yaml"));
  EXPECT_EQ(sc.world.map_first_obstacle, 0u);
  EXPECT_EQ(sc.world.obstacles.size(), w.obstacles.size());
  EXPECT_DOUBLE_EQ(sc.world.target->x, w.target.x);
  EXPECT_DOUBLE_EQ(sc.robots[0].initial_pose.theta, w.start.theta);
}

TEST(MapFamily, ASuiteWithMapFamiliesLoadsAndItsWorldsArePossible) {
  const std::string text = R"(name: maps
seed: 3
base_scenario: ../experiments/scenarios/paper.yaml
set: [simulation.duration=60]
methods:
  - {name: limit_cycle_cluster, reference: {type: limit_cycle, cluster: true}}
families:
  - {name: office, type: map, map: ../experiments/maps/office.yaml, seeds: 3, max_distance: 6}
  - {name: warehouse, type: map, map: ../experiments/maps/warehouse.yaml, seeds: 3}
)";
  const std::string dir = std::string(LCFORM_SOURCE_DIR) + "/tests";
  const Suite suite = load_suite_text(text, dir + "/maps_suite.yaml", dir, strategies());
  ASSERT_EQ(suite.families.size(), 2u);
  EXPECT_EQ(suite.families[0].map_file, map_path("office.yaml"));
  EXPECT_DOUBLE_EQ(suite.families[0].knobs.at("max_distance"), 6.0);
  EXPECT_NEAR(suite.families[0].knobs.at("disc_radius"), 1.25 * suite.formation_radius, 1e-12);
  for (int family = 0; family < 2; ++family) {
    for (int seed = 0; seed < 3; ++seed) {
      const FamilyWorld w = episode_world(suite, family, seed, strategies());
      EXPECT_TRUE(w.valid) << w.invalid_reason;
      EXPECT_EQ(w.attempt, 0);
    }
  }
  // Knobs that cannot go together, and a family without its map.
  for (const std::string& family :
       {std::string("{type: map, map: ../experiments/maps/office.yaml, seeds: 1, min_distance: 8, max_distance: 5}"),
        std::string("{type: map, seeds: 1}")}) {
    std::string bad = text;
    bad.replace(bad.find("  - {name: office"), bad.find("\n", bad.find("  - {name: office")) - bad.find("  - {name: office"),
                "  - " + family);
    try {
      load_suite_text(bad, dir + "/bad.yaml", dir, strategies());
      ADD_FAILURE() << "accepted " << family;
    } catch (const ScenarioError& e) {
      const std::string key = e.issues().front().key;
      EXPECT_TRUE(key == "families[0].min_distance" || key == "families[0].map") << e.what();
    }
  }
}

}  // namespace
}  // namespace lcform::experiments
