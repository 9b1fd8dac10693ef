// Interface of a per-robot safety filter (docs/equations.md section 14): a
// strategy that sits between a robot's law and its drive limits, sees the
// obstacles and robots within its sensing range (positions and velocities,
// as sensed) and changes the law's command as little as it can to keep a
// safety distance. Chosen per robot (`robot_defaults.safety_filter`,
// `robots[i].safety_filter`); none by default, and then the step is the
// unfiltered one bit for bit.
//
// Written on the scalar T like the laws (double for runs, Jet for the
// tuner's derivatives; registry.hpp: add_templated). A filter registered as a
// double class makes a scenario that uses it one the tuner differentiates
// numerically (jet_blocker says why).
//
// The simulator gathers the neighbours (the nearest max_neighbours() within
// sensing_range() of the robot, by surface distance) into storage sized
// before the run; filter() runs inside the step: no allocation, no I/O, no
// exceptions, never NaN.
#pragma once

#include <span>

#include "lcform/core/drive.hpp"
#include "lcform/core/scalar.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

/// What the filter did in one step (bit flags in RobotFrame::filter_flags).
enum FilterFlags : unsigned {
  kFilterNone = 0u,
  kFilterActed = 1u << 0,       // the command was changed (a barrier bound the law's command)
  kFilterInfeasible = 1u << 1,  // no command met every barrier: the stated fallback was used
};

/// One thing the filter must keep clear of, as a disc moving with a velocity:
/// another robot as the disc about its head point that covers its footprint
/// (radius r + d), a disc obstacle as itself, a box or polygon as the nearest
/// point of its outline (radius 0). Robots' positions carry the tuner's derivatives.
template <class T>
struct FilterNeighbour_ {
  T x{}, y{};    // centre [m]
  T vx{}, vy{};  // velocity [m/s]
  double radius = 0.0;  // [m]
  /// A robot whose own filter also keeps clear of this robot: each of the
  /// two takes half of the barrier's budget and ignores the other's velocity
  /// (the reciprocal barrier certificate). Else this robot takes all of it.
  bool reciprocal = false;
  int robot = -1;       // robot index, or -1 for an obstacle
  int obstacle = -1;    // index into World::obstacles, or -1 for a robot
};

/// The robot's fixed description, given once before the run.
struct SafetyFilterSetup {
  double radius = 0.05;           // footprint [m]
  double head_offset = 0.05;      // d [m]
  double half_wheel_separation = 0.05;  // r [m]
  DriveLimits limits;             // the robot's drive limits (section 8)
  double dt = 0.01;               // control period [s]
};

template <class T>
struct SafetyFilterInput_ {
  Pose_<T> pose;        // the robot's pose as its laws see it (sensed)
  Twist_<T> nominal;    // the law's command
  Twist_<T> previous;   // the robot's limited command of the step before (the acceleration limits' reference)
  std::span<const FilterNeighbour_<T>> neighbours;  // nearest first
};

template <class T>
struct SafetyFilterOutput_ {
  Twist_<T> command;      // what goes on to the drive limits
  unsigned flags = kFilterNone;
  /// The smallest safety margin over the neighbours, as the filter measures
  /// it, before filtering [m] (+infinity with none): negative means the
  /// robot was already closer than its safety distance.
  double min_margin = 0.0;
};

template <class T>
class SafetyFilter_ {
 public:
  virtual ~SafetyFilter_() = default;
  virtual void setup(const SafetyFilterSetup& setup) = 0;
  /// Neighbours whose surface is within this of the robot's footprint are passed [m] (> 0).
  virtual double sensing_range() const = 0;
  /// At most this many neighbours, the nearest (>= 1).
  virtual int max_neighbours() const = 0;
  /// Whether the robots of the robot's own team are among its neighbours
  /// (else its formation's laws alone keep them apart).
  virtual bool sees_team_mates() const = 0;
  virtual SafetyFilterOutput_<T> filter(const SafetyFilterInput_<T>& input) = 0;
};
using SafetyFilter = SafetyFilter_<double>;

}  // namespace lcform
