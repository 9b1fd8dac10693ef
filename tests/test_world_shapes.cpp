// Obstacle shapes: exact signed distances, covering circles, and their
// scenario format (circle, box, polygon).
#include <gtest/gtest.h>

#include <cmath>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

TEST(WorldShapes, CircleDistance) {
  const Obstacle o{"c", Circle{{1.0, 2.0}, 0.5}};
  EXPECT_NEAR(surface_distance(o, {4.0, 6.0}), 4.5, 1e-15);
  EXPECT_NEAR(surface_distance(o, {1.0, 2.0}), -0.5, 1e-15);
}

TEST(WorldShapes, RotatedBoxDistance) {
  const Obstacle o{"b", Box{{1.0, 1.0}, {2.0, 1.0}, kPi / 2}};  // 1 m wide along x, 2 m along y after rotation
  EXPECT_NEAR(surface_distance(o, {1.0, 3.0}), 1.0, 1e-12);       // above: 2 - 1
  EXPECT_NEAR(surface_distance(o, {2.5, 1.0}), 1.0, 1e-12);       // right: 1.5 - 0.5
  EXPECT_NEAR(surface_distance(o, {2.5, 3.0}), std::hypot(1.0, 1.0), 1e-12);  // off the corner
  EXPECT_NEAR(surface_distance(o, {1.0, 1.0}), -0.5, 1e-12);      // centre: nearest side 0.5 away
  EXPECT_NEAR(bounding_circle(o).radius, 0.5 * std::sqrt(5.0), 1e-15);
}

TEST(WorldShapes, PolygonDistanceAndCover) {
  const Obstacle o{"p", ConvexPolygon{{{0, 0}, {2, 0}, {0, 2}}}};
  EXPECT_NEAR(surface_distance(o, {1, -1}), 1.0, 1e-15);
  EXPECT_NEAR(surface_distance(o, {-1, -1}), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(surface_distance(o, {2, 2}), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(surface_distance(o, {0.25, 0.5}), -0.25, 1e-15);
  const Circle c = bounding_circle(o);
  for (const Vec2& v : std::get<ConvexPolygon>(o.shape).vertices) EXPECT_LE(norm(v - c.center), c.radius + 1e-15);
}

const char* kScenario = R"(name: shapes
world:
  target: [5, 0]
  obstacles:
    - {type: box, center: [2.5, -1.0], size: [1.0, 0.4], angle_deg: 30}
    - {type: polygon, points: [[3, 1], [4, 1], [3.5, 2]]}
robots:
  - {pose: [0, 0, 0]}
leader:
  reference: {type: line}
  tracking: {type: kanayama}
)";

TEST(WorldShapes, ScenarioFormatRoundTrips) {
  const auto& reg = experiments::strategies();
  const Scenario s = load_scenario_text(kScenario, "shapes.yaml", reg);
  ASSERT_EQ(s.world.obstacles.size(), 2u);
  const Box& b = std::get<Box>(s.world.obstacles[0].shape);
  EXPECT_NEAR(b.angle, deg_to_rad(30.0), 1e-15);
  const Scenario again = load_scenario_text(write_scenario_yaml(s), "resolved.yaml", reg);
  EXPECT_EQ(write_scenario_yaml(again), write_scenario_yaml(s));
  const Box& b2 = std::get<Box>(again.world.obstacles[0].shape);
  EXPECT_EQ(b2.angle, b.angle);
  EXPECT_EQ(std::get<ConvexPolygon>(again.world.obstacles[1].shape).vertices.size(), 3u);
}

TEST(WorldShapes, BadShapesAreRejected) {
  const auto& reg = experiments::strategies();
  auto issue_for = [&](const std::string& obstacle) {
    std::string text = kScenario;
    const std::string from = "    - {type: polygon, points: [[3, 1], [4, 1], [3.5, 2]]}";
    text.replace(text.find(from), from.size(), "    - " + obstacle);
    try {
      load_scenario_text(text, "bad.yaml", reg);
    } catch (const ScenarioError& e) {
      return e.issues().front();
    }
    return ScenarioIssue{};
  };
  // A concave polygon is accepted (test_concave_polygons.cpp); a self-intersecting one is not.
  const ScenarioIssue bow_tie = issue_for("{type: polygon, points: [[0, 3], [1, 4], [1, 3], [0, 4]]}");
  EXPECT_EQ(bow_tie.key, "world.obstacles[1].points");
  EXPECT_EQ(bow_tie.kind, ErrorKind::infeasible);
  EXPECT_NE(bow_tie.reason.find("intersects itself"), std::string::npos) << bow_tie.reason;
  const ScenarioIssue flat = issue_for("{type: box, center: [3, 3], size: [1, 0]}");
  EXPECT_EQ(flat.key, "world.obstacles[1].size");
  EXPECT_EQ(flat.kind, ErrorKind::out_of_range);
  const ScenarioIssue unknown = issue_for("{type: ellipse, center: [3, 3]}");
  EXPECT_EQ(unknown.key, "world.obstacles[1].type");
  const ScenarioIssue extra = issue_for("{type: box, center: [3, 3], size: [1, 1], radius: 2}");
  EXPECT_EQ(extra.key, "world.obstacles[1].radius");
  EXPECT_EQ(extra.kind, ErrorKind::unknown_key);
}

}  // namespace
}  // namespace lcform
