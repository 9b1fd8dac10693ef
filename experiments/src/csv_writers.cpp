// The run's CSV files (RFC 4180). Numbers are printed with 12 significant
// digits (sub-nanometre for positions); a value that is not finite (the last
// frame of a run that diverged) is an empty field, never "nan". Text fields
// (robot names) are quoted by the format's rules (csv_field).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "csv_writers.hpp"

namespace lcform::experiments {

namespace {

class CsvFile {
 public:
  explicit CsvFile(const std::filesystem::path& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) throw std::runtime_error("cannot write " + path.string());
  }
  ~CsvFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  void text(const char* s) { std::fputs(s, file_); }
  void number(double v, bool last = false) {
    if (std::isfinite(v)) std::fprintf(file_, "%.12g", v);
    std::fputc(last ? '\n' : ',', file_);
  }
  void integer(long long v, bool last = false) { std::fprintf(file_, "%lld%c", v, last ? '\n' : ','); }
  void field(const std::string& s, bool last = false) {
    const std::string quoted = csv_field(s);
    std::fwrite(quoted.data(), 1, quoted.size(), file_);
    std::fputc(last ? '\n' : ',', file_);
  }
  void close() {
    const bool failed = std::ferror(file_) != 0;
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (failed || rc != 0) throw std::runtime_error("error while writing " + path_.string());
  }

 private:
  std::filesystem::path path_;
  std::FILE* file_;
};

}  // namespace

std::string csv_field(const std::string& text) {
  // RFC 4180: a field with a comma, a double quote or a line break (and, so
  // that readers that trim do not change it, one with outer spaces) is
  // enclosed in double quotes, each double quote doubled.
  const bool plain = text.find_first_of(",\"\r\n") == std::string::npos &&
                     (text.empty() || (text.front() != ' ' && text.back() != ' '));
  if (plain) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void write_trajectory_csv(const std::filesystem::path& path, const RunResult& run) {
  const Scenario& sc = run.simulator->scenario();
  CsvFile f(path);
  // clearance_*: signed [m] from the safety monitor, empty when there is nothing to clear.
  // team: the robot's team (TeamConfig::name); v_filtered, omega_filtered: the
  // command after the safety filter (= v_cmd, omega_cmd without one); filter:
  // 0 the filter left the command, 1 it changed it, 2 it used its fallback (infeasible).
  f.text("t,robot,x,y,theta,v_cmd,omega_cmd,v,omega,v_left,v_right,singular,limited,clearance_obstacle,clearance_robot,"
         "in_collision,team,v_filtered,omega_filtered,filter\n");
  for (const RobotRow& row : run.recorder->robots()) {
    const RobotFrame& r = row.frame;
    f.number(row.t);
    f.field(sc.robots[static_cast<std::size_t>(row.robot)].name);
    f.number(r.pose.x);
    f.number(r.pose.y);
    f.number(r.pose.theta);
    f.number(r.command.v);
    f.number(r.command.omega);
    f.number(r.applied.v);
    f.number(r.applied.omega);
    f.number(r.wheels.left);
    f.number(r.wheels.right);
    f.integer(r.singular ? 1 : 0);
    f.integer(r.limit_flags != 0 ? 1 : 0);
    f.number(r.safety.obstacle_clearance);
    f.number(r.safety.robot_clearance);
    f.integer(r.safety.in_collision ? 1 : 0);
    f.field(sc.teams[static_cast<std::size_t>(sc.team_of(row.robot))].name);
    f.number(r.filtered.v);
    f.number(r.filtered.omega);
    f.integer((r.filter_flags & kFilterInfeasible) ? 2 : (r.filter_flags & kFilterActed) ? 1 : 0, true);
  }
  f.close();
}

void write_leader_csv(const std::filesystem::path& path, const RunResult& run) {
  const Scenario& sc = run.simulator->scenario();
  CsvFile f(path);
  // One row per team and step (team: its name); a single formation has one team.
  f.text("t,x_r,y_r,theta_r,v_r,omega_r,e1,e2,e3,mode,obstacle,team\n");
  for (const LeaderRow& row : run.recorder->leader()) {
    const Reference& ref = row.frame.reference;
    const TrackingError& e = row.frame.error;
    f.number(row.t);
    f.number(ref.pose.x);
    f.number(ref.pose.y);
    f.number(ref.pose.theta);
    f.number(ref.v);
    f.number(ref.omega);
    f.number(e.e1);
    f.number(e.e2);
    f.number(e.e3);
    f.field(std::string(run.simulator->mode_name(static_cast<std::size_t>(row.team), ref.mode)));
    f.integer(ref.obstacle);
    f.field(sc.teams[static_cast<std::size_t>(row.team)].name, true);
  }
  f.close();
}

void write_formation_csv(const std::filesystem::path& path, const RunResult& run) {
  const Scenario& sc = run.simulator->scenario();
  const auto& labels = run.simulator->constraint_labels();
  CsvFile f(path);
  f.text("t,follower,leader,kind,value,setpoint,team\n");
  for (const ConstraintRow& row : run.recorder->constraints()) {
    const ConstraintLabel& label = labels[static_cast<std::size_t>(row.constraint)];
    f.number(row.t);
    f.field(sc.robots[static_cast<std::size_t>(label.follower)].name);
    f.field(sc.robots[static_cast<std::size_t>(label.leader)].name);
    f.field(std::string(to_string(label.kind)));
    f.number(row.sample.value);
    f.number(row.sample.setpoint);
    f.field(sc.teams[static_cast<std::size_t>(sc.team_of(label.follower))].name, true);
  }
  f.close();
}

void write_obstacles_csv(const std::filesystem::path& path, const RunResult& run) {
  const Scenario& sc = run.simulator->scenario();
  CsvFile f(path);
  // Every moving obstacle at every recorded step: its reference point [m]
  // and its direction of motion [rad] (the shape translates, it does not turn).
  f.text("t,obstacle,x,y,theta\n");
  for (const ObstacleRow& row : run.recorder->obstacles()) {
    f.number(row.t);
    f.field(sc.world.obstacles[static_cast<std::size_t>(row.obstacle)].name);
    f.number(row.state.position.x);
    f.number(row.state.position.y);
    f.number(row.state.heading, true);
  }
  f.close();
}

}  // namespace lcform::experiments
