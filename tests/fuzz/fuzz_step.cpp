// libFuzzer target for the simulation step: the bytes choose a scenario
// (step_scenario.hpp: every registered strategy, options within their
// declarations, drive limits, faults, filters, teams, moving obstacles,
// schedules, polygons and maps), the loader accepts or refuses it (refused:
// skipped), and an accepted one is stepped for at most kMaxSteps steps, twice.
// A bug is:
//   - a report of AddressSanitizer or UndefinedBehaviorSanitizer;
//   - an exception out of set-up or a step;
//   - a pose or applied command that is not finite in a frame whose run goes
//     on, or a run that ends `invalid` without a reason (divergence.hpp);
//   - a heap allocation inside a step (phase 1 with the safety probe, or
//     phase 2): operator new, and under a sanitizer malloc too, are counted
//     while a step runs (the step is real-time code: simulator.hpp);
//   - two runs of the same scenario and seed with different trajectory hashes.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>

#include "fuzz_common.hpp"
#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/core/trajectory_hash.hpp"
#include "step_scenario.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LCFORM_FUZZ_MALLOC_HOOK 1
#include <sanitizer/allocator_interface.h>
#endif
#endif
#include <sanitizer/common_interface_defs.h>

namespace {

const char* kTarget = "fuzz_step";
constexpr int kMaxSteps = 200;

// --- allocations inside a step ------------------------------------------------

// Armed only on the stepping thread, only while a step runs; what it was
// doing names the finding. A thread_local keeps libFuzzer's own threads out.
thread_local const char* armed_in = nullptr;

void allocation_in_step(std::size_t bytes) {
  const char* where = armed_in;
  if (where == nullptr) return;
  armed_in = nullptr;  // reporting allocates
  std::fprintf(stderr, "%s: heap allocation of %zu bytes inside the step (%s):\n", kTarget, bytes, where);
  __sanitizer_print_stack_trace();
  std::abort();
}

/// Arms the allocation check for one part of a step.
class StepArmed {
 public:
  explicit StepArmed(const char* what) { armed_in = what; }
  ~StepArmed() { armed_in = nullptr; }
  StepArmed(const StepArmed&) = delete;
  StepArmed& operator=(const StepArmed&) = delete;
};

#ifdef LCFORM_FUZZ_MALLOC_HOOK
// malloc, calloc and realloc too (Eigen's and C code's allocations do not go
// through operator new). The hook runs on every allocation the sanitizer makes.
void malloc_hook(const volatile void*, std::size_t bytes) { allocation_in_step(bytes); }
void free_hook(const volatile void*) {}
[[maybe_unused]] const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook);
#endif

void* allocate(std::size_t bytes) {
  allocation_in_step(bytes);
  void* p = std::malloc(bytes ? bytes : 1);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* allocate(std::size_t bytes, std::align_val_t align) {
  allocation_in_step(bytes);
  const std::size_t a = static_cast<std::size_t>(align);
  void* p = std::aligned_alloc(a, (std::max<std::size_t>(bytes, 1) + a - 1) / a * a);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

// The global allocation functions, replaced (every form, so that none of the
// runtime's is linked beside them). Memory still comes from malloc, which
// AddressSanitizer checks; its new/delete mismatch check is given up here.
void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) { return allocate(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate(n, a);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept { return operator new(n, a, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace {

bool finite(const lcform::Pose& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }
bool finite(const lcform::Twist& u) { return std::isfinite(u.v) && std::isfinite(u.omega); }

/// Why a finished run is `invalid` (a divergence's reason, else a team's set-up message).
std::string invalid_reason(const lcform::Simulator& sim) {
  std::string reason = sim.end_reason();
  for (std::size_t k = 0; k < sim.num_teams() && reason.empty(); ++k) reason = sim.setup_result(k).message;
  return reason;
}

/// Steps the scenario as simulate() does (the FCL safety monitor attached),
/// at most kMaxSteps steps, checking each frame; its trajectory hash.
std::string step(const lcform::Scenario& sc) {
  lcform::Simulator sim(sc, lcform::fuzz::registry());
  const lcform::collision::CollisionWorld world(sc.world);
  lcform::collision::SafetyMonitor monitor(world, sc);
  sim.set_safety_probe(&monitor);
  lcform::TrajectoryHasher hash(sim);
  for (int k = 0; k < kMaxSteps && sim.status() == lcform::RunStatus::running; ++k) {
    {
      const StepArmed armed("phase 1: every robot's law, filter, faults and limits (compute_controls)");
      sim.compute_controls();
    }
    {
      const StepArmed armed("after phase 1: the safety probe and the end of the run (conclude_step)");
      sim.conclude_step();
      hash.on_step(sim, sim.frame());
    }
    for (const lcform::RobotFrame& rf : sim.frame().robots) {
      if ((finite(rf.pose) && finite(rf.applied)) || sim.status() == lcform::RunStatus::invalid) continue;
      lcform::fuzz::bug(kTarget, "a non-finite pose or command in a run that goes on",
                        "t = " + std::to_string(sim.time()) + ", status " + std::string(lcform::to_string(sim.status())));
    }
    if (sim.status() != lcform::RunStatus::running) break;
    {
      const StepArmed armed("phase 2: integrate");
      sim.integrate();
    }
    // Replanning (a generator's replan_period) happens here, between steps,
    // and may allocate (simulator.hpp, between_steps): not armed.
    sim.between_steps();
  }
  if (sim.status() == lcform::RunStatus::invalid && invalid_reason(sim).empty())
    lcform::fuzz::bug(kTarget, "a run ended invalid without a reason", "t = " + std::to_string(sim.time()));
  return hash.hex();
}

/// Whether two runs of the scenario must agree bit for bit: not with a
/// planner documented as irreproducible even in its reproducible mode
/// (prm_star checks for solutions on a second thread with timed sub-budgets:
/// ompl_path_generator.hpp).
bool reproducible(const lcform::Scenario& sc) {
  for (const lcform::TeamConfig& team : sc.teams)
    if (team.reference.type == "ompl_prm_star") return false;
  return true;
}

/// A folder of this process for the scenario's map files.
const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("lcform-fuzz-step-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  lcform::fuzz::ByteReader bytes(data, size);
  const lcform::fuzz::BuiltScenario built = lcform::fuzz::StepScenarioBuilder(bytes, lcform::fuzz::registry()).build();
  if (built.map) {
    write_file(work_dir() / lcform::fuzz::kMapFile, built.map->yaml);
    write_file(work_dir() / lcform::fuzz::kMapImage, built.map->pgm);
  }
  if (std::getenv("LCFORM_FUZZ_STEP_PRINT")) std::fprintf(stderr, "%s\n", built.yaml.c_str());
  lcform::Scenario sc;
  try {
    sc = lcform::load_scenario_text(built.yaml, (work_dir() / "step.yaml").string(), lcform::fuzz::registry());
  } catch (const lcform::ScenarioError&) {
    return 0;  // not a valid scenario: nothing to step
  }
  try {
    const std::string first = step(sc), second = step(sc);
    if (first != second && reproducible(sc))
      lcform::fuzz::bug(kTarget, "the same scenario and seed gave two trajectories", first + " != " + second + "\n" + built.yaml);
  } catch (const std::exception& e) {
    lcform::fuzz::bug(kTarget, "exception", std::string(e.what()) + "\n" + built.yaml);
  }
  return 0;
}
