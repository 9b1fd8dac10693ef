// The tuner's evaluations (issue 10): one double evaluation of a scenario
// (the simulator's run over the fixed horizon with the cost observer)
// against `lcform run` of the same resolved scenario without outputs
// (experiments::simulate: simulator, FCL safety monitor, recorder, metrics),
// and one evaluation with exact derivatives for 1, 5 and 11 gains (the
// double run plus ceil(p / kJetSize) runs on Jets) of the five-robot wedge.
#include <filesystem>

#include "bench_common.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::bench {
namespace {

const char* kWedgeGains[] = {"leader.tracking.k1",
                             "leader.tracking.k2",
                             "leader.tracking.k3",
                             "'formation.followers[r2].law.k_l'",
                             "'formation.followers[r2].law.k_psi'",
                             "'formation.followers[r3].law.k_l'",
                             "'formation.followers[r3].law.k_psi'",
                             "'formation.followers[r4].law.k_l'",
                             "'formation.followers[r4].law.k_psi'",
                             "'formation.followers[r5].law.k_a'",
                             "'formation.followers[r5].law.k_b'"};

/// A one-scenario tuning problem on `scenario` (a file under experiments/scenarios) with the first `gains` keys.
tuning::TuningProblem problem(const std::string& scenario, int gains) {
  std::string text = "name: bench\nhorizon_tail: 3\nbackend: {threads: 1}\nparameters:\n";
  for (int i = 0; i < gains; ++i) text += "  - {key: " + std::string(kWedgeGains[i]) + ", min: 0.2, max: 100}\n";
  const std::string file = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/" + scenario;
  text += "train: {scenarios: [" + file + "]}\ntest: {scenarios: [" + file + "]}\n"
          "cost: {tracking: 1, formation: 1, effort: 0.01}\n";
  const tuning::TuningSpec spec = tuning::load_tuning_text(text, "bench.yaml", ".");
  return tuning::build_problem(spec, experiments::strategies());
}

std::vector<double> initial(const tuning::TuningProblem& p) {
  std::vector<double> x;
  for (const auto& q : p.parameters) x.push_back(q.initial);
  return x;
}

void BM_TuneDoubleEvaluation(benchmark::State& state) {
  tuning::TuningProblem p = problem(state.range(0) == 0 ? "paper.yaml" : "wedge5.yaml", 1);
  const std::vector<double> x = initial(p);
  std::vector<double> r;
  tuning::MemberOutcome o;
  for (auto _ : state) {
    p.train->evaluate_member(0, x.data(), &r, nullptr, &o);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["steps"] = static_cast<double>(p.train->members()[0].cost.steps);
  state.SetLabel(state.range(0) == 0 ? "paper" : "wedge5");
}
BENCHMARK(BM_TuneDoubleEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// `lcform run` of the evaluation's own resolved scenario, in memory, without writing.
void BM_TuneLcformRunOfTheSameScenario(benchmark::State& state) {
  tuning::TuningProblem p = problem(state.range(0) == 0 ? "paper.yaml" : "wedge5.yaml", 1);
  const Scenario s = p.train->members()[0].scenario;
  for (auto _ : state) {
    const experiments::RunResult run = experiments::simulate(s, experiments::strategies());
    benchmark::DoNotOptimize(&run.recorder->robots().back());
  }
  state.SetLabel(state.range(0) == 0 ? "paper" : "wedge5");
}
BENCHMARK(BM_TuneLcformRunOfTheSameScenario)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_TuneEvaluationWithDerivatives(benchmark::State& state) {
  const int gains = static_cast<int>(state.range(0));
  tuning::TuningProblem p = problem("wedge5.yaml", gains);
  const std::vector<double> x = initial(p);
  std::vector<double> r, j;
  tuning::MemberOutcome o;
  for (auto _ : state) {
    p.train->evaluate_member(0, x.data(), &r, &j, &o);
    benchmark::DoNotOptimize(j.data());
  }
  state.counters["gains"] = gains;
  state.counters["jet_runs"] = static_cast<double>((gains + kJetSize - 1) / kJetSize);
}
BENCHMARK(BM_TuneEvaluationWithDerivatives)->Arg(1)->Arg(5)->Arg(11)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lcform::bench
