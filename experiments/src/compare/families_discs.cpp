// The disc_field family: rejection sampling of discs in a band about the
// start-target line. A candidate disc is kept only if its surface is at
// least min_gap from every kept disc's surface and at least clear_radius from
// the start and the target; draws stop after max_attempts per disc asked for,
// so a density the gap cannot hold gives fewer discs (FamilyWorld::obstacles
// against requested_obstacles says how many).
#include <cmath>
#include <random>

#include "lcform/experiments/compare_families.hpp"

namespace lcform::experiments {

FamilyWorld disc_field_world(const std::map<std::string, double>& knobs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double length = knobs.at("length");
  const double width = knobs.at("width");
  const double r_min = knobs.at("radius_min");
  const double r_max = knobs.at("radius_max");
  const double min_gap = knobs.at("min_gap");
  const double clear = knobs.at("clear_radius");
  FamilyWorld w;
  w.start = {0.0, 0.0, 0.0};
  w.target = {length, 0.0};
  const int wanted = static_cast<int>(std::lround(knobs.at("density") * length * width));
  w.requested_obstacles = wanted;
  const auto attempts = static_cast<long>(std::lround(knobs.at("max_attempts"))) * wanted;
  std::vector<Circle> kept;
  for (long a = 0; a < attempts && static_cast<int>(kept.size()) < wanted; ++a) {
    // Three draws per candidate in a fixed order: x, y, radius.
    const Vec2 c{length * uniform01(rng()), width * (uniform01(rng()) - 0.5)};
    const double r = r_min + (r_max - r_min) * uniform01(rng());
    const Vec2 start{w.start.x, w.start.y};
    if (norm(c - start) - r < clear || norm(c - w.target) - r < clear) continue;
    bool fits = true;
    for (const Circle& k : kept) {
      if (norm(c - k.center) - r - k.radius < min_gap) {
        fits = false;
        break;
      }
    }
    if (fits) kept.push_back({c, r});
  }
  for (std::size_t i = 0; i < kept.size(); ++i) w.obstacles.push_back({"d" + std::to_string(i + 1), kept[i]});
  return w;
}

}  // namespace lcform::experiments
