// Scenario families of the comparison suites: pure functions from a family's
// knobs and a seed to a world (obstacles, the leader's start, the target), so
// that an episode's scenario is a function of the suite file alone.
//
// Every family works in one frame: the leader starts at the origin heading
// along +x and the target is at (length, 0); obstacles lie between.
//   single_obstacle  the paper's disc, its centre drawn about the middle of
//                    the line (difficulty: radius [m])
//   disc_field       random discs at a density [1/m^2] in a band about the
//                    line, a minimum gap between any two, start and target
//                    kept clear (difficulty: density)
//   corridor         a wall across the line, two long boxes with a gap of
//                    given width [m] at a random offset (difficulty: gap)
//   u_trap           three boxes forming a U open towards the start, the
//                    target behind its base (difficulty: depth [m])
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/types.hpp"
#include "lcform/core/world.hpp"
#include "lcform/experiments/compare_suite.hpp"

namespace lcform::experiments {

/// A knob of a family, declared once for the suite loader and `lcform compare --help`.
struct FamilyKnob {
  std::string name;
  std::string unit;
  double default_value = 0.0;
  Range range;
  std::string description;
};

struct FamilyInfo {
  FamilyType type;
  std::string description;
  std::string difficulty;          // the knob that `difficulty:` sets
  std::vector<FamilyKnob> knobs;
};

/// Every family type, in FamilyType order.
const std::vector<FamilyInfo>& family_infos();
const FamilyInfo& family_info(FamilyType type);

/// Knob values that are each in range but impossible together (a gap wider
/// than the wall, a U that covers the start): (knob name, reason) pairs.
std::vector<std::pair<std::string, std::string>> family_knob_problems(const FamilySpec& family);

/// What a family gives one episode.
struct FamilyWorld {
  std::vector<Obstacle> obstacles;
  Pose start;                      // the leader's start [m, m, rad]
  Vec2 target;                     // [m]
  int requested_obstacles = 0;     // disc_field: how many the density asked for (placed may be fewer)
};

/// The world of `family` for an episode seed. Deterministic: the same knobs
/// and seed give the same world on every machine (own uniform draws from
/// std::mt19937_64, no std::*_distribution, whose output is unspecified).
FamilyWorld generate_family(const FamilySpec& family, std::uint64_t seed);

/// The seed of episode `seed_index` of the family named `family_name`:
/// splitmix64 chain of the suite seed, a hash of the name and the index,
/// cut to 32 bits (OMPL's setLocalSeed takes uint_fast32_t) and never 0.
/// Keyed by name, so adding or reordering families leaves others' seeds alone.
std::uint64_t episode_seed(std::uint64_t suite_seed, const std::string& family_name, int seed_index);

/// splitmix64's finaliser (Steele, Lea, Flood 2014).
std::uint64_t splitmix64(std::uint64_t x);

/// A uniform draw in [0, 1) from 53 random bits.
double uniform01(std::uint64_t bits);

/// Overrides that put `world` into a scenario: world.obstacles, world.target
/// and robots[0].pose (followers keep `pose: setpoints` of the base).
std::vector<Override> world_overrides(const FamilyWorld& world);

// The families themselves (families_*.cpp); `knobs` has every knob of the type.
FamilyWorld single_obstacle_world(const std::map<std::string, double>& knobs, std::uint64_t seed);
FamilyWorld disc_field_world(const std::map<std::string, double>& knobs, std::uint64_t seed);
FamilyWorld corridor_world(const std::map<std::string, double>& knobs, std::uint64_t seed);
FamilyWorld u_trap_world(const std::map<std::string, double>& knobs, std::uint64_t seed);

}  // namespace lcform::experiments
