// The NLopt backend: derivative-free local (bobyqa, sbplx), constrained
// (cobyla) and global (crs2_lm, isres, direct_l, then a local polish)
// methods, chosen by name. Parameters are scaled to u in [0, 1] per
// parameter (x = min + u (max - min)), so one initial step (0.1: a tenth of
// each range) and one tolerance fit gains of different magnitudes.
#include <nlopt.hpp>

#include <cmath>

#include "lcform/tuning/tuner.hpp"

namespace lcform::tuning::detail {

namespace {

struct Context {
  Objective* objective = nullptr;
  const std::vector<TunedParameter>* parameters = nullptr;
  std::vector<double> x;
  int budget = 0;
  int used = 0;
  ConstraintSpec constraint;
};

void to_x(Context& c, const double* u) {
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const ParameterSpec& p = (*c.parameters)[i].spec;
    c.x[i] = std::clamp(p.min + u[i] * (p.max - p.min), p.min, p.max);
  }
}

double objective_fn(unsigned /*n*/, const double* u, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  if (grad != nullptr) throw std::runtime_error("nlopt asked for a gradient: only derivative-free methods are used");
  to_x(c, u);
  ++c.used;
  const double cost = c.objective->evaluate(c.x.data(), false).cost;
  c.objective->maybe_checkpoint(c.x.data());
  return std::isfinite(cost) ? cost : 1e300;
}

/// g(x) <= 0. Objective::evaluate caches the last point, so a constraint at
/// the objective's point costs no extra runs.
double constraint_fn(unsigned /*n*/, const double* u, double* /*grad*/, void* data) {
  auto& c = *static_cast<Context*>(data);
  to_x(c, u);
  const SetEvaluation& e = c.objective->evaluate(c.x.data(), false);
  return c.constraint.kind == ConstraintSpec::Kind::min_clearance ? c.constraint.bound - e.min_clearance
                                                                   : e.peak_wheel_speed - c.constraint.bound;
}

std::string result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached: relative change of the cost below function_tolerance";
    case nlopt::XTOL_REACHED: return "xtol reached: relative change of the parameters below parameter_tolerance";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached: max_evaluations used";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff limited";
    case nlopt::FORCED_STOP: return "forced stop";
    default: return "failure (" + std::to_string(static_cast<int>(r)) + ")";
  }
}

nlopt::algorithm algorithm_of(const std::string& name) {
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "crs2_lm") return nlopt::GN_CRS2_LM;
  if (name == "isres") return nlopt::GN_ISRES;
  if (name == "direct_l") return nlopt::GN_DIRECT_L;
  return nlopt::LN_BOBYQA;
}

/// One NLopt run from u with `evaluations` at most; returns its result code.
nlopt::result run_one(Context& c, nlopt::algorithm a, std::vector<double>& u, int evaluations,
                      const std::vector<ConstraintSpec>& constraints, std::vector<Context>& constraint_contexts) {
  const BackendOptions& b = c.objective->problem().spec.backend;
  nlopt::opt opt(a, static_cast<unsigned>(u.size()));
  opt.set_lower_bounds(std::vector<double>(u.size(), 0.0));
  opt.set_upper_bounds(std::vector<double>(u.size(), 1.0));
  opt.set_min_objective(objective_fn, &c);
  opt.set_maxeval(std::max(1, evaluations));
  if (a != nlopt::GN_CRS2_LM && a != nlopt::GN_ISRES && a != nlopt::GN_DIRECT_L) {
    opt.set_xtol_rel(b.parameter_tolerance);
    opt.set_ftol_rel(b.function_tolerance);
    opt.set_initial_step(std::vector<double>(u.size(), 0.1));
  } else {
    opt.set_ftol_rel(b.function_tolerance);
  }
  constraint_contexts.clear();
  constraint_contexts.reserve(constraints.size());
  if (a == nlopt::LN_COBYLA || a == nlopt::GN_ISRES) {
    for (const ConstraintSpec& s : constraints) {
      constraint_contexts.push_back(c);
      constraint_contexts.back().constraint = s;
      opt.add_inequality_constraint(constraint_fn, &constraint_contexts.back(), 1e-6);
    }
  }
  double value = 0.0;
  try {
    return opt.optimize(u, value);
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    return nlopt::FORCED_STOP;
  }
}

}  // namespace

void run_nlopt(Objective& objective, std::vector<double>& x) {
  TuningProblem& p = objective.problem();
  const BackendOptions& b = p.spec.backend;
  const std::string name = b.algorithm.empty() ? "bobyqa" : b.algorithm;
  Context c;
  c.objective = &objective;
  c.parameters = &p.parameters;
  c.x = x;
  std::vector<ConstraintSpec> constraints = b.constraints;
  if (constraints.empty()) constraints.push_back({ConstraintSpec::Kind::min_clearance, p.spec.cost.safety_distance});
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const ParameterSpec& s = p.parameters[i].spec;
    u[i] = (x[i] - s.min) / (s.max - s.min);
  }
  nlopt::srand(p.spec.seed);  // the global methods' sampling: same seed, same run
  std::vector<Context> constraint_contexts;
  const nlopt::algorithm a = algorithm_of(name);
  const bool global = a == nlopt::GN_CRS2_LM || a == nlopt::GN_ISRES || a == nlopt::GN_DIRECT_L;
  TuningResult& r = objective.result();
  const int total = b.max_evaluations;
  if (!global) {
    objective.set_phase(name);
    const nlopt::result res = run_one(c, a, u, total, constraints, constraint_contexts);
    r.termination = result_text(res);
  } else {
    const int polish = static_cast<int>(std::lround(b.polish_fraction * total));
    objective.set_phase(name);
    const nlopt::result res = run_one(c, a, u, total - polish, constraints, constraint_contexts);
    r.termination = name + ": " + result_text(res);
    if (polish > 0) {
      // Polish from the best point the global phase found.
      const std::vector<double>& best = objective.best_x();
      for (std::size_t i = 0; i < x.size(); ++i) {
        const ParameterSpec& s = p.parameters[i].spec;
        u[i] = (best[i] - s.min) / (s.max - s.min);
      }
      const bool constrained = a == nlopt::GN_ISRES;  // it kept the constraints: so does its polish
      const nlopt::algorithm local = constrained ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA;
      objective.set_phase(std::string(constrained ? "cobyla" : "bobyqa") + " polish");
      const nlopt::result pr = run_one(c, local, u, total - c.used, constraints, constraint_contexts);
      r.termination += "; polish: " + result_text(pr);
    }
  }
  r.solver_report = "nlopt " + name + ", " + std::to_string(c.used) + " objective evaluations";
  to_x(c, u.data());
  x = c.x;
}

}  // namespace lcform::tuning::detail
