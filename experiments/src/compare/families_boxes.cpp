// The box families: a wall with a gap across the line (corridor) and a U
// open towards the start (u_trap). Boxes are axis-aligned here; their angle
// is 0 rad. Wall thickness is along the line; see family_knob_problems for
// the knob combinations that are refused.
#include <random>

#include "lcform/experiments/compare_families.hpp"

namespace lcform::experiments {

namespace {

/// A box from its lower-left and upper-right corners [m].
Obstacle box_between(const std::string& name, Vec2 low, Vec2 high) {
  return {name, Box{{0.5 * (low.x + high.x), 0.5 * (low.y + high.y)}, {high.x - low.x, high.y - low.y}, 0.0}};
}

double symmetric(std::mt19937_64& rng, double half_range) { return (2.0 * uniform01(rng()) - 1.0) * half_range; }

}  // namespace

FamilyWorld corridor_world(const std::map<std::string, double>& knobs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double length = knobs.at("length");
  const double gap = knobs.at("gap");
  const double thickness = knobs.at("thickness");
  const double span = knobs.at("half_span");
  FamilyWorld w;
  w.start = {0.0, 0.0, 0.0};
  w.target = {length, 0.0};
  // Draws in a fixed order: wall position along the line, then gap centre across it.
  const double wall_x = 0.5 * length + symmetric(rng, knobs.at("wall_jitter"));
  const double gap_y = symmetric(rng, knobs.at("gap_offset"));
  const double x0 = wall_x - 0.5 * thickness;
  const double x1 = wall_x + 0.5 * thickness;
  w.obstacles.push_back(box_between("wall_low", {x0, -span}, {x1, gap_y - 0.5 * gap}));
  w.obstacles.push_back(box_between("wall_high", {x0, gap_y + 0.5 * gap}, {x1, span}));
  w.requested_obstacles = 2;
  return w;
}

FamilyWorld u_trap_world(const std::map<std::string, double>& knobs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double length = knobs.at("length");
  const double depth = knobs.at("depth");
  const double width = knobs.at("width");
  const double t = knobs.at("thickness");
  FamilyWorld w;
  w.start = {0.0, 0.0, 0.0};
  w.target = {length, 0.0};
  // Draws in a fixed order: along, then across.
  const double shift = symmetric(rng, knobs.at("along"));
  const double yc = symmetric(rng, knobs.at("lateral"));
  const double base_outer = length - knobs.at("behind") + shift;  // outer face of the base [m]
  const double base_inner = base_outer - t;
  const double open_end = base_inner - depth;
  const double half_in = 0.5 * width;
  // The arms run the full outer depth so that they meet the base at its corners.
  w.obstacles.push_back(box_between("u_base", {base_inner, yc - half_in - t}, {base_outer, yc + half_in + t}));
  w.obstacles.push_back(box_between("u_arm_low", {open_end, yc - half_in - t}, {base_inner, yc - half_in}));
  w.obstacles.push_back(box_between("u_arm_high", {open_end, yc + half_in}, {base_inner, yc + half_in + t}));
  w.requested_obstacles = 3;
  return w;
}

}  // namespace lcform::experiments
