// The safety monitor: at every frame, each robot's signed clearance to the
// nearest obstacle (FCL, through the shared CollisionWorld) and to the
// nearest other robot (analytic for discs), plus a continuous check of the
// motion since the previous frame, written into the frame's SafetySample.
#pragma once

#include <cstdint>
#include <vector>

#include "lcform/collision/collision_world.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/simulator.hpp"

namespace lcform::collision {

/// A SafetyProbe for the simulator (Simulator::set_safety_probe): it runs
/// inside the step after phase 1, so the simulator can end a run on a
/// collision (simulation.stop_on_collision), and its per-frame samples go to
/// the recorder (trajectory.csv) and to MetricsObserver (the run's minima),
/// identically for every method.
///
/// Continuous check, obstacles: over one step a robot follows a path of
/// length L = |v| dt (its applied speed, held over the step) from the previous
/// centre p0 to the new one p1, |p1 - p0| = c. Every point q of such a path
/// has |q - p0| + |q - p1| <= L, so it lies in the ellipse with foci p0, p1,
/// within b = sqrt(L^2 - c^2) / 2 of the segment p0 p1. The capsule about
/// that segment of radius r + b therefore covers everything the disc swept,
/// whatever its turn (b is ~3e-6 m for 0.2 m/s, 1 rad/s, dt = 0.01 s): a
/// contact cannot be missed, however large the step. Between robots the check
/// is the closest approach of the two centres moved in straight lines.
///
/// Moving obstacles (docs/equations.md section 13.3): each is queried alone,
/// in its own frame, where it stands still: the robot's centre relative to
/// the obstacle's displacement, q = p - D(t). Over a step the relative path
/// is at most L_rel = |v| dt + the obstacle's own path length (exact for the
/// motions of motion.hpp), so the same ellipse argument covers it with the
/// capsule about q0 q1 of radius r + sqrt(L_rel^2 - |q1 - q0|^2) / 2: an
/// obstacle cannot pass through a robot between two frames, whatever dt.
class SafetyMonitor : public SafetyProbe {
 public:
  /// `world` is shared (e.g. with a planner's validity checker) and must outlive the monitor.
  SafetyMonitor(const CollisionWorld& world, const Scenario& scenario);

  bool measure(StepFrame& frame) override;

 private:
  struct RobotMeasure {
    double clearance;  // to the nearest other footprint [m]
    int nearest;       // its index, -1 if none
    bool swept;        // the straight-line check found a contact since the previous frame
  };
  /// Robot i against every other robot: a plain scan for a few robots, the
  /// grid of the frame's centres (built per frame into reserved storage) for
  /// many. Both give the same result (ties: the lower index).
  RobotMeasure measure_robot(const StepFrame& frame, std::size_t i, bool has_previous) const;
  void consider(const StepFrame& frame, std::size_t i, std::size_t j, bool has_previous, RobotMeasure& m) const;
  void build_robot_grid(const StepFrame& frame, bool has_previous);
  std::size_t bucket(int ix, int iy) const;
  std::size_t bucket_of(const Pose& p) const;
  static constexpr std::size_t kGridMinRobots = 16;

  /// The nearest moving obstacle and the continuous check against every one.
  void measure_moving(std::size_t i, Vec2 p, double path, bool has_previous, SafetySample& s, bool& swept) const;

  const CollisionWorld& world_;
  double dt_ = 0.0;
  // Moving obstacles: their index in World::obstacles, the obstacle itself
  // (its motion), its bounding circle where declared, and its displacement
  // at this frame and at the previous one [m].
  std::vector<int> moving_;
  std::vector<Obstacle> moving_obstacle_;
  std::vector<Circle> moving_circle_;
  std::vector<Vec2> moving_offset_, previous_moving_offset_;
  double previous_time_ = 0.0, current_time_ = 0.0;  // [s]
  std::vector<double> radius_;
  // The previous frame, per robot: centre, applied speed, and whether the
  // disc itself touched something there.
  std::vector<Vec2> previous_centre_;
  std::vector<double> previous_speed_;
  std::vector<char> previous_touching_;
  std::int64_t previous_step_ = -1;
  // The grid of robot centres of the current frame (many robots only),
  // its cells hashed into buckets.
  double max_radius_ = 0.0;
  double max_motion_ = 0.0;        // largest centre displacement since the previous frame [m]
  Vec2 grid_origin_;
  double grid_cell_ = 0.0;
  int grid_nx_ = 0, grid_ny_ = 0;
  bool grid_usable_ = true;         // false: the frame is too spread out for a grid (measure_robot scans)
  double mean_spacing_ = 0.0;      // mean centre distance to the nearest robot at the previous frame [m]
  std::size_t bucket_mask_ = 0;    // buckets - 1 (a power of two, 2n..4n buckets)
  // Reserved in the constructor from grid_buckets(n), the count build_robot_grid hashes into.
  std::vector<int> cell_first_;    // per bucket + 1, into cell_items_
  std::vector<int> cell_items_;    // robot indices, ascending within a cell (n)
  std::vector<int> cell_fill_;     // per bucket
};

}  // namespace lcform::collision
