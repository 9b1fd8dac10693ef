// The simulator's view of the moving world (simulator.hpp; docs/equations.md
// sections 13 and 14): the moving obstacles' exact states and what the
// sensors give of them, what each team's generator perceives, and the
// neighbours and the command of each robot's safety filter; the replanning
// between steps. Members of BasicSimulator<T>, instantiated here for double and Jet.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/moving_world.hpp"
#include "lcform/core/simulator.hpp"

namespace lcform {

template <class T>
void BasicSimulator<T>::update_obstacles(double t) {
  const bool faulty = !faults_.empty();
  for (std::size_t m = 0; m < moving_.size(); ++m) {
    const std::size_t o = static_cast<std::size_t>(moving_[m]);
    const MotionState state = motion_state(*scenario_.world.obstacles[o].motion, moving_origin_[m], t);
    ObstacleFrame& f = frame_.obstacles[m];
    // Displaced from where it is declared by its motion since t = 0 (as obstacle_displacement).
    f.state = MotionState{moving_origin_[m] + (state.position - moving_start_[m]), state.velocity, state.heading};
    ObstacleObservation seen{f.state.position, f.state.velocity};
    if (faulty) {
      SenseResult result{kFaultNone, step_};
      for (auto& fault : faults_) fault->sense_obstacle(m, step_, seen, result);
    }
    f.seen = seen;
    moving_seen_[m] = seen;
    obstacle_offset_[o] = seen.position - moving_origin_[m];
  }
}

template <class T>
void BasicSimulator<T>::perceive(std::size_t k) {
  Team& team = teams_[k];
  // Keeps its capacity, reserved in the constructor for PlanningProblem::max_moving
  // (planning_problem: every moving obstacle and every other team's robot, what this fills).
  team.perceived.clear();
  for (std::size_t m = 0; m < moving_.size(); ++m) {
    const std::size_t o = static_cast<std::size_t>(moving_[m]);
    push_reserved(team.perceived,
        MovingObstacle{moving_seen_[m].position, moving_seen_[m].velocity, obstacle_circle_[o].radius, moving_[m], -1, -1});
  }
  for (std::size_t j = 0; j < poses_.size(); ++j) {
    if (team_of_[j] == static_cast<int>(k) || left(j)) continue;
    const Pose_<T>& p = seen_pose(j);
    const double v = value_of(previous_applied_[j].v), theta = value_of(p.theta);
    push_reserved(team.perceived, MovingObstacle{Vec2{value_of(p.x), value_of(p.y)},
                                            Vec2{v * std::cos(theta), v * std::sin(theta)},
                                            scenario_.robots[j].radius, -1, static_cast<int>(j), team_of_[j]});
  }
  team.reference->observe(time(), team.perceived);
}

template <class T>
std::size_t BasicSimulator<T>::gather_neighbours(std::size_t i, const SafetyFilter_<T>& filter) {
  using std::cos;
  using std::sin;
  const double range = filter.sensing_range();
  // neighbours_ holds the most max_neighbours() of any filter (make_filters); this one keeps its own.
  const std::size_t capacity =
      std::min(neighbours_.size(), static_cast<std::size_t>(std::max(filter.max_neighbours(), 1)));
  std::size_t count = 0;
  // Keeps the `capacity` nearest by surface distance, nearest first (ties: the earlier candidate).
  auto insert = [&](double distance, const FilterNeighbour_<T>& nb) {
    if (count == capacity && !(distance < neighbour_distance_[count - 1])) return;
    std::size_t at = count < capacity ? count++ : count - 1;
    LCFORM_ASSERT_FITS(at, neighbours_);
    LCFORM_ASSERT_FITS(at, neighbour_distance_);
    while (at > 0 && distance < neighbour_distance_[at - 1]) {
      neighbours_[at] = neighbours_[at - 1];
      neighbour_distance_[at] = neighbour_distance_[at - 1];
      --at;
    }
    neighbours_[at] = nb;
    neighbour_distance_[at] = distance;
  };
  const RobotSpec& self = scenario_.robots[i];
  const Pose_<T>& pose = seen_pose(i);
  const Vec2 centre{value_of(pose.x), value_of(pose.y)};
  const Vec2 head = centre + self.head_offset * Vec2{std::cos(value_of(pose.theta)), std::sin(value_of(pose.theta))};

  // Other robots: the disc of radius r + d about the head point, moving with the head's velocity.
  for (std::size_t j = 0; j < poses_.size(); ++j) {
    if (j == i || left(j)) continue;
    const bool mates = team_of_[j] == team_of_[i];
    if (mates && !filter.sees_team_mates()) continue;
    const RobotSpec& other = scenario_.robots[j];
    const Pose_<T>& q = seen_pose(j);
    const double distance = std::hypot(centre.x - value_of(q.x), centre.y - value_of(q.y)) - self.radius - other.radius;
    if (distance > range) continue;
    const T c = cos(q.theta), s = sin(q.theta);
    const Twist_<T>& u = previous_applied_[j];
    FilterNeighbour_<T> nb;
    nb.x = q.x + other.head_offset * c;
    nb.y = q.y + other.head_offset * s;
    nb.vx = u.v * c - other.head_offset * u.omega * s;
    nb.vy = u.v * s + other.head_offset * u.omega * c;
    nb.radius = other.radius + other.head_offset;
    nb.robot = static_cast<int>(j);
    const SafetyFilter_<T>* theirs = filters_[j].get();
    nb.reciprocal = theirs != nullptr && !dropped(j) && (!mates || theirs->sees_team_mates()) &&
                    distance <= theirs->sensing_range();
    insert(distance, nb);
  }
  // Obstacles, where the sensors see them: a disc as itself, another shape as the nearest point of its outline.
  const auto& obstacles = scenario_.world.obstacles;
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    const Vec2 offset = obstacle_offset_[o];
    const Circle& cover = obstacle_circle_[o];
    if (norm(centre - (cover.center + offset)) - cover.radius - self.radius > range) continue;
    FilterNeighbour_<T> nb;
    double distance = 0.0;
    Vec2 at;
    if (const auto* disc = std::get_if<Circle>(&obstacles[o].shape)) {
      at = disc->center + offset;
      nb.radius = disc->radius;
      distance = norm(centre - at) - disc->radius - self.radius;
    } else {
      at = nearest_outline_point(obstacles[o], head - offset) + offset;
      distance = surface_distance(obstacles[o], centre - offset) - self.radius;
    }
    if (distance > range) continue;
    nb.x = T(at.x);
    nb.y = T(at.y);
    if (const int m = moving_index_[o]; m >= 0) {
      nb.vx = T(moving_seen_[static_cast<std::size_t>(m)].velocity.x);
      nb.vy = T(moving_seen_[static_cast<std::size_t>(m)].velocity.y);
    }
    nb.obstacle = static_cast<int>(o);
    insert(distance, nb);
  }
  return count;
}

template <class T>
Twist_<T> BasicSimulator<T>::filter_command(std::size_t i, const Twist_<T>& command, RobotFrame_<T>& rf) {
  SafetyFilter_<T>* filter = filters_[i].get();
  rf.filter_flags = kFilterNone;
  rf.filter_margin = std::numeric_limits<double>::infinity();
  if (filter == nullptr || dropped(i)) return command;
  const std::size_t count = gather_neighbours(i, *filter);
  SafetyFilterInput_<T> in;
  in.pose = seen_pose(i);
  in.nominal = command;
  in.previous = previous_applied_[i];
  in.neighbours = std::span<const FilterNeighbour_<T>>(neighbours_.data(), count);
  const SafetyFilterOutput_<T> out = filter->filter(in);
  rf.filter_flags = out.flags;
  rf.filter_margin = out.min_margin;
  return out.command;
}

// Between steps (not real-time): every team whose generator declares a
// replan_period and whose time has reached the next multiple of it replans on
// the world as it stands now -- its obstacles where they are at t (true
// poses: world_at, no sensing faults, as the t = 0 plan sees them) and every
// other team's robot still there as a circle of its footprint.
template <class T>
void BasicSimulator<T>::replan_due() {
  if (status_ != RunStatus::running) return;
  const double t = time();
  for (std::size_t k = 0; k < teams_.size(); ++k) {
    Team& team = teams_[k];
    if (team.ended || !(team.replan_period > 0.0)) continue;
    // The k-th multiple, with a tolerance of round-off in step * dt.
    const double passed = std::floor((t + 1e-9 * dt_) / team.replan_period);
    if (passed < static_cast<double>(team.replans + 1)) continue;
    team.replans = static_cast<int>(passed);  // a period below dt: one replan a step, at the latest multiple
    World world = world_at(team.world, t);
    for (std::size_t j = 0; j < poses_.size(); ++j) {
      if (team_of_[j] == static_cast<int>(k) || left(j)) continue;
      Obstacle robot;
      robot.name = scenario_.robots[j].name;
      robot.shape = Circle{Vec2{value_of(poses_[j].x), value_of(poses_[j].y)}, scenario_.robots[j].radius};
      world.obstacles.push_back(std::move(robot));
    }
    ReplanProblem problem;
    problem.world = &world;
    problem.t = t;
    const Pose_<T>& leader = poses_[static_cast<std::size_t>(team.leader)];
    problem.leader = Pose{value_of(leader.x), value_of(leader.y), value_of(leader.theta)};
    problem.formation_radius = formation_radius(scenario_, k);
    problem.seed = scenario_.seed;
    problem.index = team.replans;
    team.reference->replan(problem);
  }
}

#define LCFORM_INSTANTIATE(T)                                                                          \
  template void BasicSimulator<T>::update_obstacles(double);                                          \
  template void BasicSimulator<T>::replan_due();                                                      \
  template void BasicSimulator<T>::perceive(std::size_t);                                             \
  template std::size_t BasicSimulator<T>::gather_neighbours(std::size_t, const SafetyFilter_<T>&);    \
  template Twist_<T> BasicSimulator<T>::filter_command(std::size_t, const Twist_<T>&, RobotFrame_<T>&);
LCFORM_INSTANTIATE(double)
LCFORM_INSTANTIATE(Jet)
#undef LCFORM_INSTANTIATE

}  // namespace lcform
