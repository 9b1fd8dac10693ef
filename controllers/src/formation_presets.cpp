// The three topologies of the seed's Fig. 3 as formation presets:
//   SB12C_SB13C       robots 2 and 3 each keep (l, psi) to robot 1;
//   SB12C_SB23C       robot 2 keeps (l, psi) to robot 1, robot 3 (l, psi) to robot 2;
//   SB12C_SB13SB23C   robot 2 keeps (l, psi) to robot 1, robot 3 keeps (l, l) to
//                     robots 1 and 2 -- the seed's choice (its eq. 7-11).
// Solving robot 2's l-psi law first and robot 3's l-l law with robot 2's
// command of the same step is exactly u23 = G2^-1 (p - F2 u1) of seed eq. 11,
// because G2 is block lower-triangular (docs/equations.md section 4).
#include <limits>

#include "lcform/controllers/formation_presets.hpp"

namespace lcform::controllers {

namespace {

struct PresetOptions {
  double l12 = 0.2;                   // [m] robot 1's centre to robot 2's head
  double psi12_deg = 260.0;           // [deg] bearing of robot 2 from robot 1
  double l13 = 0.2;                   // [m]
  double psi13_deg = 100.0;           // [deg]
  double l23 = 0.2;                   // [m]
  double psi23_deg = 180.0;           // [deg]
  double k_l = 2.0;                   // [1/s] decay rate of every distance error
  double k_psi = 2.0;                 // [1/s] decay rate of every bearing error
};

ParamInfo real(const char* name, const char* unit, const char* description, Range range, double value,
               unsigned roles = kRoleNone) {
  ParamInfo p;
  p.name = name;
  p.kind = ParamKind::real;
  p.unit = unit;
  p.description = description;
  p.range = range;
  p.default_value = value;
  p.tunable = true;
  p.roles = roles;
  return p;
}

double get(const ParamValues& v, const char* name) { return std::get<double>(v.at(name)); }

FollowerConfig bearing_follower(int robot, int leader, double l, double psi_deg, const ParamValues& preset,
                                const FormationRegistry& laws) {
  FollowerConfig f;
  f.robot = robot;
  f.leaders = {leader};
  f.law.type = "separation_bearing";
  f.law.params = default_values(laws.find("separation_bearing")->params);
  f.law.params["l"] = l;
  f.law.params["psi_deg"] = psi_deg;
  f.law.params["k_l"] = get(preset, "k_l");
  f.law.params["k_psi"] = get(preset, "k_psi");
  return f;
}

FollowerConfig distance_follower(int robot, int a, int b, double l_a, double l_b, const ParamValues& preset,
                                 const FormationRegistry& laws) {
  FollowerConfig f;
  f.robot = robot;
  f.leaders = {a, b};
  f.law.type = "separation_separation";
  f.law.params = default_values(laws.find("separation_separation")->params);
  f.law.params["l_a"] = l_a;
  f.law.params["l_b"] = l_b;
  f.law.params["k_a"] = get(preset, "k_l");
  f.law.params["k_b"] = get(preset, "k_l");
  return f;
}

std::vector<ParamInfo> preset_params(bool psi13, bool l13, bool l23, bool psi23) {
  const PresetOptions d;
  const Range angle = Range::closed(-360.0, 360.0);
  std::vector<ParamInfo> p = {
      real("l12", "m", "distance set-point, robot 1's centre to robot 2's head", Range::positive(), d.l12),
      real("psi12_deg", "deg", "bearing set-point of robot 2 seen from robot 1", angle, d.psi12_deg)};
  if (l13) p.push_back(real("l13", "m", "distance set-point, robot 1's centre to robot 3's head", Range::positive(), d.l13));
  if (psi13) p.push_back(real("psi13_deg", "deg", "bearing set-point of robot 3 seen from robot 1", angle, d.psi13_deg));
  if (l23) p.push_back(real("l23", "m", "distance set-point, robot 2's centre to robot 3's head", Range::positive(), d.l23));
  if (psi23) p.push_back(real("psi23_deg", "deg", "bearing set-point of robot 3 seen from robot 2", angle, d.psi23_deg));
  p.push_back(real("k_l", "1/s", "decay rate of every distance error", Range::positive(), d.k_l,
                   kRoleDecayRate | kRoleDistanceGain));
  p.push_back(real("k_psi", "1/s", "decay rate of every bearing error", Range::positive(), d.k_psi,
                   kRoleDecayRate | kRoleBearingGain));
  return p;
}

}  // namespace

void register_formation_presets(StrategyRegistry& registry) {
  FormationPreset a;
  a.name = "SB12C_SB13C";
  a.description = "seed Fig. 3a: robots 2 and 3 each keep (l, psi) to robot 1";
  a.params = preset_params(true, true, false, false);
  a.expand = [](const ParamValues& v, const FormationRegistry& laws) {
    return std::vector<FollowerConfig>{bearing_follower(1, 0, get(v, "l12"), get(v, "psi12_deg"), v, laws),
                                       bearing_follower(2, 0, get(v, "l13"), get(v, "psi13_deg"), v, laws)};
  };
  registry.formation_presets[a.name] = a;

  FormationPreset b;
  b.name = "SB12C_SB23C";
  b.description = "seed Fig. 3b: robot 2 keeps (l, psi) to robot 1, robot 3 keeps (l, psi) to robot 2";
  b.params = preset_params(false, false, true, true);
  b.expand = [](const ParamValues& v, const FormationRegistry& laws) {
    return std::vector<FollowerConfig>{bearing_follower(1, 0, get(v, "l12"), get(v, "psi12_deg"), v, laws),
                                       bearing_follower(2, 1, get(v, "l23"), get(v, "psi23_deg"), v, laws)};
  };
  registry.formation_presets[b.name] = b;

  FormationPreset c;
  c.name = "SB12C_SB13SB23C";
  c.description = "seed Fig. 3c (the paper's): robot 2 keeps (l, psi) to robot 1, robot 3 keeps (l, l) to robots 1 and 2";
  c.params = preset_params(false, true, true, false);
  c.expand = [](const ParamValues& v, const FormationRegistry& laws) {
    return std::vector<FollowerConfig>{bearing_follower(1, 0, get(v, "l12"), get(v, "psi12_deg"), v, laws),
                                       distance_follower(2, 0, 1, get(v, "l13"), get(v, "l23"), v, laws)};
  };
  registry.formation_presets[c.name] = c;
}

}  // namespace lcform::controllers
