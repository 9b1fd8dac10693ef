// Each law alone: Kanayama, l-psi, l-l, the limit-cycle field with its
// curvature, the potential field; and one step of each reference generator.
// Inputs cycle through a small table of poses so nothing is folded away.
#include <array>

#include "bench_common.hpp"
#include "lcform/controllers/formation_laws.hpp"
#include "lcform/controllers/kanayama_law.hpp"
#include "lcform/planners/limit_cycle_field.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"
#include "lcform/planners/potential_field_generator.hpp"

namespace lcform::bench {
namespace {

constexpr std::size_t kInputs = 64;  // a power of two

std::array<Pose, kInputs> poses_near(Pose centre, double spread) {
  std::array<Pose, kInputs> out;
  for (std::size_t i = 0; i < kInputs; ++i) {
    const double a = 0.37 * static_cast<double>(i);
    out[i] = {centre.x + spread * std::cos(a), centre.y + spread * std::sin(1.3 * a), centre.theta + 0.1 * std::sin(a)};
  }
  return out;
}

void BM_Law_Kanayama(benchmark::State& state) {
  const auto robots = poses_near({0.0, 0.0, 0.0}, 0.01);
  const controllers::KanayamaGains gains{2.0, 25.0, 10.0};
  const Pose ref{0.005, 0.0, 0.02};
  std::size_t i = 0;
  for (auto _ : state) {
    auto c = controllers::kanayama_command(robots[i++ & (kInputs - 1)], ref, 0.2, -0.2, gains);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_Law_Kanayama);

void BM_Law_SeparationBearing(benchmark::State& state) {
  const auto followers = poses_near({-0.25, -0.05, 0.0}, 0.01);
  controllers::SeparationBearingLaw law;
  law.l_d = 0.2;
  law.psi_d = deg_to_rad(260.0);
  const Pose leader{0.0, 0.0, 0.0};
  const Twist u{0.2, 0.1};
  std::size_t i = 0;
  for (auto _ : state) {
    auto c = controllers::separation_bearing_command(leader, u, followers[i++ & (kInputs - 1)], 0.05, law);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_Law_SeparationBearing);

void BM_Law_SeparationSeparation(benchmark::State& state) {
  const auto followers = poses_near({-0.3, 0.1, 0.0}, 0.01);
  const controllers::SeparationSeparationLaw law;
  const Pose a{0.0, 0.0, 0.0};
  const Pose b{-0.1, -0.18, 0.0};
  const Twist u{0.2, 0.1};
  std::size_t i = 0;
  for (auto _ : state) {
    auto c = controllers::separation_separation_command(a, u, b, u, followers[i++ & (kInputs - 1)], 0.05, law);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_Law_SeparationSeparation);

// The unit field direction and the analytic curvature at the reference point (what one reference step evaluates).
void BM_Law_LimitCycleFieldAndCurvature(benchmark::State& state) {
  const auto points = poses_near({3.0, 0.7, 0.0}, 0.3);
  const Vec2 q{3.0, -0.3};
  std::size_t i = 0;
  for (auto _ : state) {
    const Pose& p = points[i++ & (kInputs - 1)];
    const Vec2 along = planners::unit_field_direction({p.x, p.y}, q, planners::kClockwise, 1.0, {3.0, 0.3});
    const double kappa = planners::limit_cycle_curvature(p.x - q.x, p.y - q.y, planners::kClockwise, 1.0);
    benchmark::DoNotOptimize(along);
    benchmark::DoNotOptimize(kappa);
  }
}
BENCHMARK(BM_Law_LimitCycleFieldAndCurvature);

void BM_Law_PotentialFieldGradient(benchmark::State& state) {
  const Scenario s = paper_scenario();
  planners::PotentialFieldGenerator gen{planners::PotentialFieldGenerator::Options{}};
  PlanningProblem problem;
  problem.world = &s.world;
  problem.leader_start = s.robots[0].initial_pose;
  problem.formation_radius = 0.35;
  problem.dt = s.simulation.dt;
  if (!gen.setup(problem).ok) state.SkipWithError("potential field setup failed");
  const auto points = poses_near({2.4, 0.3, 0.0}, 0.3);
  std::size_t i = 0;
  for (auto _ : state) {
    const Pose& p = points[i++ & (kInputs - 1)];
    benchmark::DoNotOptimize(gen.gradient({p.x, p.y}));
  }
}
BENCHMARK(BM_Law_PotentialFieldGradient);

// One step of a reference generator through its interface (advance + reference), over the paper's world.
template <class Generator>
void reference_step(benchmark::State& state) {
  const Scenario s = paper_scenario();
  Generator gen{typename Generator::Options{}};
  PlanningProblem problem;
  problem.world = &s.world;
  problem.leader_start = s.robots[0].initial_pose;
  problem.formation_radius = 0.35;
  problem.dt = s.simulation.dt;
  if (!gen.setup(problem).ok) state.SkipWithError("setup failed");
  double t = 0.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    gen.advance(t, s.simulation.dt);
    benchmark::DoNotOptimize(gen.reference(t, problem.leader_start));
    t += s.simulation.dt;
    if (++steps == 3000) {  // the paper's run, then again from the start
      state.PauseTiming();
      gen.setup(problem);
      t = 0.0;
      steps = 0;
      state.ResumeTiming();
    }
  }
}
void BM_ReferenceStep_LimitCycle(benchmark::State& state) { reference_step<planners::LimitCycleGenerator>(state); }
void BM_ReferenceStep_PotentialField(benchmark::State& state) { reference_step<planners::PotentialFieldGenerator>(state); }
BENCHMARK(BM_ReferenceStep_LimitCycle);
BENCHMARK(BM_ReferenceStep_PotentialField);

}  // namespace
}  // namespace lcform::bench
