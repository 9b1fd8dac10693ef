// Occupancy maps (world.map, ROS map_server format; occupancy_map.hpp): a
// hand-made 8 x 8 image read back to its cells (PGM and PNG, thresholds,
// negate, colour channels), origin, yaw and resolution honoured; the boxes
// cover exactly the blocked cells; the distance field against the exact
// distance; a scenario on a map (relative paths, obstacles, the resolved file,
// the start check, FCL); the potential field repelled by the map's field.
#include <gtest/gtest.h>

#include <stb_image_write.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "lcform/collision/collision_world.hpp"
#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/potential_field_generator.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "occupancy-map" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The hand-made image, top row first (as in the file). With the default
// thresholds p = (255 - v) / 255: 0 occupied, 254 free, 205 unknown,
// 80 -> p = 0.686 occupied, 100 -> 0.608 unknown, 210 -> 0.176 free.
constexpr int kSide = 8;
const unsigned char kImage[kSide * kSide] = {
    0,   0,   0,   0,   0,   0,   0,   0,    // top row
    0,   254, 254, 254, 254, 254, 254, 0,
    0,   254, 80,  80,  254, 205, 205, 0,
    0,   254, 254, 80,  254, 205, 205, 0,
    0,   210, 254, 254, 254, 254, 100, 0,
    0,   254, 254, 254, 0,   254, 254, 0,
    0,   254, 254, 254, 0,   254, 254, 0,
    0,   0,   0,   254, 0,   0,   0,   0,    // bottom row: a gap at column 3
};

MapCell expected_cell(unsigned char v, bool negate = false) {
  const double p = negate ? v / 255.0 : (255.0 - v) / 255.0;
  return p > 0.65 ? MapCell::occupied : p < 0.196 ? MapCell::free : MapCell::unknown;
}

void write_pgm(const fs::path& path, const unsigned char* pixels, int w, int h) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << w << " " << h << "\n255\n";
  out.write(reinterpret_cast<const char*>(pixels), w * h);
}

void write_map_yaml(const fs::path& path, const std::string& image, const std::string& extra = "") {
  std::ofstream out(path);
  out << "image: " << image << "\nresolution: 0.25\norigin: [1.0, -2.0, 0.0]\n" << extra;
}

TEST(OccupancyMap, HandMadeImageReadsBackToItsCells) {
  const fs::path dir = fresh_dir("eight");
  write_pgm(dir / "eight.pgm", kImage, kSide, kSide);
  write_map_yaml(dir / "eight.yaml", "eight.pgm", "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyMap map = load_map_file((dir / "eight.yaml").string());
  ASSERT_EQ(map.width, kSide);
  ASSERT_EQ(map.height, kSide);
  EXPECT_EQ(map.image_path, (dir / "eight.pgm").string());
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i)
      EXPECT_EQ(map.cell(i, j), expected_cell(kImage[(kSide - 1 - j) * kSide + i])) << i << ", " << j;
  // A few by hand: cell (0, 0) is the image's lower-left pixel.
  EXPECT_EQ(map.cell(0, 0), MapCell::occupied);
  EXPECT_EQ(map.cell(3, 0), MapCell::free);      // the gap in the bottom row
  EXPECT_EQ(map.cell(2, 5), MapCell::occupied);  // 80
  EXPECT_EQ(map.cell(6, 3), MapCell::unknown);   // 100
  EXPECT_EQ(map.cell(1, 3), MapCell::free);      // 210
  EXPECT_EQ(map.cell(5, 4), MapCell::unknown);   // 205
  // Origin and resolution: cell (i, j) spans [1 + 0.25 i, 1 + 0.25 (i + 1)] x [-2 + 0.25 j, ...].
  EXPECT_DOUBLE_EQ(map.cell_center(0, 0).x, 1.125);
  EXPECT_DOUBLE_EQ(map.cell_center(0, 0).y, -1.875);
  EXPECT_DOUBLE_EQ(map.cell_center(3, 7).x, 1.875);
  EXPECT_DOUBLE_EQ(map.cell_center(3, 7).y, -0.125);
  int i = 0, j = 0;
  map.cell_of({1.76, -1.49}, &i, &j);
  EXPECT_EQ(i, 3);
  EXPECT_EQ(j, 2);
  // map.png writes the cells back with map_saver's values, top row first.
  const std::vector<std::uint8_t> back = map_image(map);
  for (int k = 0; k < kSide * kSide; ++k) {
    const MapCell c = expected_cell(kImage[k]);
    EXPECT_EQ(back[static_cast<std::size_t>(k)], c == MapCell::free ? 254 : c == MapCell::occupied ? 0 : 205) << k;
  }
}

TEST(OccupancyMap, PngColourAlphaNegateAndYaw) {
  const fs::path dir = fresh_dir("png");
  // RGBA: the grey value in every colour channel, alpha 255 (alpha is not read),
  // except pixel 9 = (0, 254, 254, 0): mean 169.3, p = 0.336, unknown.
  std::vector<unsigned char> rgba;
  for (int k = 0; k < kSide * kSide; ++k) {
    const unsigned char v = kImage[k];
    if (k == 9) rgba.insert(rgba.end(), {0, 254, 254, 0});
    else rgba.insert(rgba.end(), {v, v, v, 255});
  }
  ASSERT_TRUE(stbi_write_png((dir / "eight.png").c_str(), kSide, kSide, 4, rgba.data(), kSide * 4));
  write_map_yaml(dir / "eight.yaml", "eight.png");
  const OccupancyMap map = load_map_file((dir / "eight.yaml").string());
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      const int k = (kSide - 1 - j) * kSide + i;
      EXPECT_EQ(map.cell(i, j), k == 9 ? MapCell::unknown : expected_cell(kImage[k])) << i << ", " << j;
    }
  // negate: 1 reads white as occupied.
  write_map_yaml(dir / "negated.yaml", "eight.png", "negate: 1\n");
  const OccupancyMap negated = load_map_file((dir / "negated.yaml").string());
  EXPECT_EQ(negated.cell(0, 0), MapCell::free);
  EXPECT_EQ(negated.cell(3, 0), MapCell::occupied);
  // A quarter turn: the map's x axis is the world's y axis.
  std::ofstream((dir / "turned.yaml").string()) << "image: eight.png\nresolution: 0.25\norigin: [1.0, -2.0, 1.5707963267948966]\n";
  const OccupancyMap turned = load_map_file((dir / "turned.yaml").string());
  EXPECT_NEAR(turned.cell_center(0, 0).x, 1.0 - 0.125, 1e-12);
  EXPECT_NEAR(turned.cell_center(0, 0).y, -2.0 + 0.125, 1e-12);
  EXPECT_NEAR(turned.cell_center(3, 0).y, -2.0 + 0.875, 1e-12);
  for (const Box& b : turned.boxes) EXPECT_DOUBLE_EQ(b.angle, 1.5707963267948966);
}

// A random map in memory, its cells blocked with probability q.
OccupancyMap random_map(int w, int h, double q, std::uint64_t seed, Pose origin = {0.3, -0.2, 0.0}) {
  OccupancyMap map;
  map.width = w;
  map.height = h;
  map.resolution = 0.1;
  map.origin = origin;
  std::mt19937_64 rng(seed);
  map.cells.resize(static_cast<std::size_t>(w * h));
  for (MapCell& c : map.cells) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    c = u < q ? MapCell::occupied : u < q + 0.03 ? MapCell::unknown : MapCell::free;
  }
  build_map_geometry(map);
  return map;
}

TEST(OccupancyMap, BoxesCoverExactlyTheBlockedCellsAndTheFrame) {
  for (const Pose origin : {Pose{0.3, -0.2, 0.0}, Pose{-1.0, 2.0, 0.7}}) {
    const OccupancyMap map = random_map(37, 23, 0.3, 9, origin);
    double area = 0.0;
    for (const Box& b : map.boxes) area += b.size.x * b.size.y;
    int blocked = 0;
    for (int j = -1; j <= map.height; ++j)
      for (int i = -1; i <= map.width; ++i) {
        const bool is_blocked = map.blocked(i, j);
        blocked += is_blocked ? 1 : 0;
        int holders = 0;
        for (const Box& b : map.boxes) holders += surface_distance(Obstacle{"", b}, map.cell_center(i, j)) < 0.0 ? 1 : 0;
        EXPECT_EQ(holders, is_blocked ? 1 : 0) << i << ", " << j;  // covered once, free cells not at all
      }
    EXPECT_NEAR(area, blocked * 0.01, 1e-9);                      // disjoint, nothing more
    EXPECT_LT(map.boxes.size(), static_cast<std::size_t>(blocked));  // merged
  }
}

// The exact distance from p to the union of the blocked squares (frame included).
double exact_distance(const OccupancyMap& map, Vec2 p) {
  int ci = 0, cj = 0;
  map.cell_of(p, &ci, &cj);
  const bool inside = map.blocked(ci, cj);
  double best = 1e300;
  for (int j = -1; j <= map.height; ++j)
    for (int i = -1; i <= map.width; ++i) {
      if (map.blocked(i, j) == inside) continue;
      // Distance to the square of cell (i, j), in the map's frame.
      const Vec2 c = map.cell_center(i, j);
      const double d = surface_distance(Obstacle{"", Box{c, {map.resolution, map.resolution}, map.origin.theta}}, p);
      best = std::min(best, d);  // p lies outside every square of the other kind
    }
  return inside ? -best : best;
}

TEST(OccupancyMap, DistanceFieldIsWithinACellOfTheExactDistance) {
  const OccupancyMap map = random_map(30, 20, 0.08, 4);
  std::mt19937_64 rng(2);
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 p{uniform(0.3, 0.3 + 3.0), uniform(-0.2, -0.2 + 2.0)};
    const double exact = exact_distance(map, p);
    worst = std::max(worst, std::abs(map.distance(p) - exact));
  }
  EXPECT_LE(worst, map.resolution);
  // At cell centres the sign is the cell's, and a free centre is at least half a cell from the blocked squares.
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i) {
      const double d = map.distance(map.cell_center(i, j));
      if (map.blocked(i, j)) EXPECT_LT(d, 0.0);
      else EXPECT_GE(d, 0.5 * map.resolution - 1e-6);
    }
}

const char* kScenario = R"(name: on_a_map
simulation: {dt: 0.01, duration: 60}
world:
  map: maps/eight.yaml
  target: [2.38, -1.12]
  obstacles:
    - {type: circle, center: [10.0, 10.0], radius: 0.2}
robots:
  - {name: r1, pose: [1.62, -1.37, 0.0], radius: 0.05}
leader:
  reference: {type: line, speed: 0.2}
  tracking: {type: kanayama}
)";

TEST(OccupancyMap, ScenarioOnAMap) {
  const fs::path dir = fresh_dir("scenario");
  fs::create_directories(dir / "maps");
  write_pgm(dir / "maps" / "eight.pgm", kImage, kSide, kSide);
  write_map_yaml(dir / "maps" / "eight.yaml", "eight.pgm");
  std::ofstream((dir / "on_a_map.yaml").string()) << kScenario;
  const auto& registry = experiments::strategies();
  const Scenario sc = load_scenario_file((dir / "on_a_map.yaml").string(), registry);
  ASSERT_NE(sc.world.map, nullptr);
  EXPECT_EQ(sc.world.map_first_obstacle, 1u);  // the scenario's own circle first
  EXPECT_EQ(sc.world.obstacles.size(), 1 + sc.world.map->boxes.size());
  EXPECT_EQ(sc.world.obstacles[1].name, "map_1");
  EXPECT_TRUE(sc.world.from_map(1));
  EXPECT_FALSE(sc.world.from_map(0));
  // FCL sees the boxes: the leader's disc distance is the exact distance to the blocked squares.
  const collision::CollisionWorld cw(sc.world);
  const Vec2 p{1.62, -1.37};
  double exact = 1e300;
  for (std::size_t k = 1; k < sc.world.obstacles.size(); ++k) exact = std::min(exact, surface_distance(sc.world.obstacles[k], p));
  EXPECT_NEAR(cw.disc_distance(p, 0.05).distance, exact - 0.05, 1e-12);
  EXPECT_NEAR(exact, exact_distance(*sc.world.map, p), 1e-12);
  // The resolved file names the map by its absolute path, not its boxes, and reloads from anywhere.
  const std::string resolved = write_scenario_yaml(sc);
  EXPECT_NE(resolved.find("map: " + (dir / "maps" / "eight.yaml").string()), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("map_1"), std::string::npos);
  const Scenario again = load_scenario_text(resolved, "/nowhere/resolved.yaml", registry);
  EXPECT_EQ(again.world.obstacles.size(), sc.world.obstacles.size());
  EXPECT_EQ(write_scenario_yaml(again), resolved);
  // A start in an occupied cell is refused with the cell's box named.
  std::string text = kScenario;
  text.replace(text.find("[1.62, -1.37, 0.0]"), 18, "[1.62, -0.63, 0.0]");  // cell (2, 5): 80, occupied
  try {
    load_scenario_text(text, (dir / "bad.yaml").string(), registry);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.issues().front().key, "robots[0].pose");
    EXPECT_NE(e.issues().front().reason.find("map_"), std::string::npos) << e.what();
  }
}

TEST(OccupancyMap, PotentialFieldIsRepelledAlongTheMapsDistanceField) {
  // A map with one wall: column 10 of a 20 x 20 map at 0.1 m blocked from row 0 to 19.
  OccupancyMap map;
  map.width = 20;
  map.height = 20;
  map.resolution = 0.1;
  map.cells.assign(400, MapCell::free);
  for (int j = 0; j < 20; ++j) map.cells[static_cast<std::size_t>(j * 20 + 10)] = MapCell::occupied;
  build_map_geometry(map);
  World world;
  world.target = Vec2{0.5, 1.0};
  world.map = std::make_shared<const OccupancyMap>(map);
  world.map_first_obstacle = 0;
  for (const Box& b : map.boxes) world.obstacles.push_back({"map", b});
  planners::PotentialFieldGenerator::Options o;
  planners::PotentialFieldGenerator gen(o);
  PlanningProblem problem;
  problem.world = &world;
  problem.formation_radius = 0.1;
  ASSERT_TRUE(gen.setup(problem).ok);
  // At (0.75, 1.03): 0.25 m left of the wall's face x = 1.0, within rho0 + r_r.
  const Vec2 p{0.75, 1.03};
  EXPECT_NEAR(map.distance(p), 0.25, 1e-6);  // exact where the nearest blocked centre is straight across
  const Vec2 to_target = p - *world.target;
  const double d = norm(to_target);
  int dominant = -2;
  const Vec2 g = gen.gradient(p, &dominant);
  EXPECT_EQ(dominant, 0);
  // Attraction is quadratic within 1 m (k_att = 1): grad = p - target; the rest is the wall's, along -x.
  const Vec2 repulsion = g - to_target;
  ASSERT_LT(d, o.conic_distance);
  const double rho = 0.25 - 0.1;
  EXPECT_NEAR(repulsion.x, o.k_rep * (1.0 / rho - 1.0 / o.rho0) / (rho * rho), 1e-6);
  EXPECT_NEAR(repulsion.y, 0.0, 1e-6);
}

}  // namespace
}  // namespace lcform
