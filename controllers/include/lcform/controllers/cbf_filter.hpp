// Strategy shell "cbf": the control-barrier-function safety filter for
// unicycles on the head point (docs/equations.md section 14). The law is the
// pure function cbf_filter_command (cbf_law.hpp); this class holds the
// options and the storage of the constraint lines, sized in setup. Written on
// the scalar T (double for runs, Jet for the tuner: the barrier gain and the
// safety distance are tunable and carry derivatives).
#pragma once

#include <vector>

#include "lcform/controllers/cbf_law.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/safety_filter.hpp"

namespace lcform::controllers {

template <class T>
class CbfFilter_ final : public SafetyFilter_<T> {
 public:
  struct Options {
    T safety_distance = T(0.05);  // delta [m]: the footprint's clearance the filter keeps
    T gain = T(3.0);              // gamma [1/s]: the barrier may fall at most as exp(-gamma t)
    double sensing_range = 1.0;   // [m] neighbours whose surface is this close to the footprint
    int max_neighbours = 10;      // the nearest this many
    bool team_mates = false;      // also the robots of the robot's own team
    double max_speed = 1.0;       // [m/s] bound on |(v, d omega)| where the robot has no drive limits
  };

  static const ParamTable<Options>& param_table();

  explicit CbfFilter_(Options options) : o_(std::move(options)) {}

  void setup(const SafetyFilterSetup& setup) override;
  double sensing_range() const override { return o_.sensing_range; }
  int max_neighbours() const override { return o_.max_neighbours; }
  bool sees_team_mates() const override { return o_.team_mates; }
  SafetyFilterOutput_<T> filter(const SafetyFilterInput_<T>& input) override;

 private:
  Options o_;
  SafetyFilterSetup robot_;
  // Sized in setup: cbf_line_capacity(max_neighbours) and least_violating_scratch_capacity of it.
  std::vector<QpLine<T>> lines_, scratch_;
};
using CbfFilter = CbfFilter_<double>;

extern template class CbfFilter_<double>;
extern template class CbfFilter_<Jet>;

}  // namespace lcform::controllers
