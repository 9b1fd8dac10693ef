// The map family: start-target pairs on an occupancy map, as MovingAI's
// scenario files give them for their maps. From the world seed, in a fixed
// order: a start uniform over the map's image, until the disc of
// `disc_radius` about it is free (exact distance to every box of the map);
// then targets uniform over the image until one is free the same way, a
// straight-line distance in [min_distance, max_distance] from the start, and
// connected to it for the disc (core's FreeSpaceGrid, cells of disc_radius / 8);
// `max_attempts` draws for each. The leader starts facing the target. A
// world without such a pair throws ScenarioError, which the world check
// reports and answers by drawing again from the episode seed.
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <random>

#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/reachability.hpp"
#include "lcform/experiments/compare_families.hpp"

namespace lcform::experiments {

namespace {

// Each map file is read once per process (the suite loader has read it
// already, so it loads); the workers share it.
std::shared_ptr<const OccupancyMap> cached_map(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const OccupancyMap>> maps;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = maps[file];
  if (!slot) slot = std::make_shared<const OccupancyMap>(load_map_file(file));
  return slot;
}

[[noreturn]] void no_pair(const std::string& file, const std::string& why) {
  throw ScenarioError({ScenarioIssue{file, "", ErrorKind::infeasible, why, -1, -1}});
}

}  // namespace

FamilyWorld map_world(const std::string& map_file, const std::map<std::string, double>& knobs, std::uint64_t seed) {
  const std::shared_ptr<const OccupancyMap> map = cached_map(map_file);
  const double radius = knobs.at("disc_radius");
  const double lo = knobs.at("min_distance"), hi = knobs.at("max_distance");
  const auto attempts = static_cast<long>(knobs.at("max_attempts"));
  FamilyWorld w;
  w.map_file = map_file;
  World world;
  for (std::size_t k = 0; k < map->boxes.size(); ++k) w.obstacles.push_back({"map_" + std::to_string(k + 1), map->boxes[k]});
  world.obstacles = w.obstacles;
  w.requested_obstacles = static_cast<int>(w.obstacles.size());

  std::mt19937_64 rng(seed);
  const double c = std::cos(map->origin.theta), s = std::sin(map->origin.theta);
  const double width = map->width * map->resolution, height = map->height * map->resolution;
  // A point uniform over the image (two draws: along its x, then its y).
  auto draw_point = [&] {
    const double u = uniform01(rng()) * width, v = uniform01(rng()) * height;
    return Vec2{map->origin.x + c * u - s * v, map->origin.y + s * u + c * v};
  };
  auto disc_free = [&](Vec2 p) {
    if (map->distance(p) < radius - map->resolution) return false;  // the field is within a cell: surely blocked
    for (const Obstacle& o : world.obstacles)
      if (surface_distance(o, p) <= radius) return false;
    return true;
  };
  Vec2 start{};
  bool found = false;
  for (long k = 0; k < attempts && !found; ++k) {
    start = draw_point();
    found = disc_free(start);
  }
  if (!found) no_pair(map_file, "no start where a disc of " + std::to_string(radius) + " m is free within max_attempts draws");
  const Vec2 start_point = start;
  const FreeSpaceGrid grid(world, std::span<const Vec2>(&start_point, 1), radius, radius / 8.0);
  Vec2 target{};
  found = false;
  for (long k = 0; k < attempts && !found; ++k) {
    target = draw_point();
    const double d = norm(target - start);
    found = d >= lo && d <= hi && disc_free(target) && grid.connected(start, target);
  }
  if (!found)
    no_pair(map_file, "no target free for the disc, connected to the start and " + std::to_string(lo) + " to " +
                          std::to_string(hi) + " m from it within max_attempts draws");
  w.start = {start.x, start.y, std::atan2(target.y - start.y, target.x - start.x)};
  w.target = target;
  return w;
}

}  // namespace lcform::experiments
