// Strategy shell "cbf" (docs/equations.md section 14): options and storage.
#include "lcform/controllers/cbf_filter.hpp"

namespace lcform::controllers {

template <class T>
const ParamTable<typename CbfFilter_<T>::Options>& CbfFilter_<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("safety_distance", &Options::safety_distance, "m",
              "clearance kept between the footprint and every neighbour (measured from the head point, "
              "which the footprint lies within r + d of)",
              Range::non_negative())
        .tunable("gain", &Options::gain, "1/s",
                 "barrier gain gamma: B' >= -gamma B, the barrier falls at most as exp(-gamma t)", Range::positive(),
                 kRoleDecayRate)
        .real("sensing_range", &Options::sensing_range, "m",
              "neighbours (robots, obstacles) whose surface is within this of the footprint", Range::positive())
        .integer("max_neighbours", &Options::max_neighbours, "the nearest this many neighbours",
                 Range::closed(1, 64))
        .flag("team_mates", &Options::team_mates,
              "also keep clear of the robots of the own team (off: the formation laws keep their set-points, "
              "which may be closer than the head-point barrier allows)")
        .real("max_speed", &Options::max_speed, "m/s",
              "bound on |(v, d omega)| of a filtered command where the robot has no drive limits",
              Range::positive());
    return t;
  }();
  return table;
}

template <class T>
void CbfFilter_<T>::setup(const SafetyFilterSetup& setup) {
  robot_ = setup;
  // filter() passes at most max_neighbours neighbours: the law's capacity for that many.
  const std::size_t capacity = cbf_line_capacity(static_cast<std::size_t>(o_.max_neighbours));
  lines_.assign(capacity, QpLine<T>{});
  scratch_.assign(least_violating_scratch_capacity(capacity), QpLine<T>{});
}

template <class T>
SafetyFilterOutput_<T> CbfFilter_<T>::filter(const SafetyFilterInput_<T>& input) {
  const CbfParams_<T> params{o_.safety_distance, o_.gain, o_.max_speed};
  SafetyFilterInput_<T> in = input;
  if (in.neighbours.size() > static_cast<std::size_t>(o_.max_neighbours))
    in.neighbours = in.neighbours.first(static_cast<std::size_t>(o_.max_neighbours));
  return cbf_filter_command<T>(params, robot_, in, lines_, scratch_);
}

template class CbfFilter_<double>;
template class CbfFilter_<Jet>;

}  // namespace lcform::controllers
