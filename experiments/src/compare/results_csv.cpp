// results.csv (one row per method x family x seed) and the world files of the
// path overlay.
#include <sstream>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"

namespace lcform::experiments {

using detail::num;

namespace {

/// RFC 4180 quoting for free text.
std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

const std::vector<std::string>& timing_columns() {
  static const std::vector<std::string> columns = {"planning_time_s", "mean_step_time_s", "max_step_time_s", "wall_time_s"};
  return columns;
}

std::string results_csv(const Suite& suite, const SuiteResults& results) {
  std::ostringstream out;
  out << "method,family,seed_index,seed,status,reached,time_to_target_s,end_time_s,path_length_m,"
         "min_obstacle_clearance_m,min_robot_clearance_m,collision_steps,rms_formation_error_m,"
         "max_formation_error_m,max_bearing_error_deg,rms_tracking_error_m,obstacles,steps,"
         "planning_time_s,mean_step_time_s,max_step_time_s,wall_time_s,trajectory_hash,reason\n";
  for (const EpisodeResult& e : results.episodes) {
    out << suite.methods[static_cast<std::size_t>(e.method)].name << ','
        << suite.families[static_cast<std::size_t>(e.family)].name << ',' << e.seed_index << ',' << e.seed << ','
        << to_string(e.status) << ',' << (e.reached() ? 1 : 0) << ',' << num(e.time_to_target) << ','
        << num(e.end_time) << ',' << num(e.path_length) << ',' << num(e.min_obstacle_clearance) << ','
        << num(e.min_robot_clearance) << ',' << e.collision_steps << ',' << num(e.rms_formation_error) << ','
        << num(e.max_formation_error) << ',' << num(e.max_bearing_error) << ',' << num(e.rms_tracking_error) << ','
        << e.obstacles << ',' << e.steps << ',' << num(e.planning_time) << ',' << num(e.mean_step_time) << ','
        << num(e.max_step_time) << ',' << num(e.wall_time) << ',' << e.trajectory_hash << ',' << csv_text(e.reason)
        << '\n';
  }
  return out.str();
}

std::string world_json(const FamilyWorld& world) {
  std::ostringstream out;
  out << "{\"start\": [" << num(world.start.x) << ", " << num(world.start.y) << ", " << num(world.start.theta)
      << "], \"target\": [" << num(world.target.x) << ", " << num(world.target.y) << "], \"obstacles\": [";
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const Obstacle& o = world.obstacles[i];
    out << (i > 0 ? ", " : "") << "{\"name\": \"" << o.name << "\", ";
    if (const auto* c = std::get_if<Circle>(&o.shape)) {
      out << "\"type\": \"circle\", \"center\": [" << num(c->center.x) << ", " << num(c->center.y)
          << "], \"radius\": " << num(c->radius) << "}";
    } else {
      // Boxes and polygons as their corners, counter-clockwise.
      const std::vector<Vec2> corners =
          std::holds_alternative<Box>(o.shape) ? box_corners(std::get<Box>(o.shape)) : std::get<ConvexPolygon>(o.shape).vertices;
      out << "\"type\": \"polygon\", \"points\": [";
      for (std::size_t k = 0; k < corners.size(); ++k)
        out << (k > 0 ? ", " : "") << "[" << num(corners[k].x) << ", " << num(corners[k].y) << "]";
      out << "]}";
    }
  }
  out << "]}\n";
  return out.str();
}

}  // namespace lcform::experiments
