// The conformance kit (tests/kit, lcform::testing) catches what it claims to:
// a strategy that breaks a rule fails the test that checks it. (Also the
// guard against a kit that reports to a GoogleTest of its own: its failures
// would then vanish, and these expectations of a failure would fail.)
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/testing/conformance.hpp"

namespace lcform {
namespace {

// A proportional tracker, v = v_r + k e1, omega = omega_r + k e3, written on
// the scalar template. kDropDerivative: its Jet instance uses the gain's value
// only, so the derivative with respect to k is lost (a classic slip: a cast
// to double inside the law). kNoDescription: the gain has no description.
enum Flaw { kNone, kDropDerivative, kNoDescription };

template <Flaw flaw>
struct Flawed {
  template <class T>
  class Tracker final : public TrackingController_<T> {
   public:
    struct Options {
      T k = T(2.0);  // [1/s]
    };
    static const ParamTable<Options>& param_table() {
      static const ParamTable<Options> table = [] {
        ParamTable<Options> t;
        t.tunable("k", &Options::k, "1/s", flaw == kNoDescription ? "" : "gain", Range::positive());
        return t;
      }();
      return table;
    }
    explicit Tracker(Options o) : k_(flaw == kDropDerivative ? T(value_of(o.k)) : o.k) {}
    TrackingOutput_<T> command(const Pose_<T>& pose, const Reference_<T>& ref) override {
      using std::cos;
      using std::sin;
      const T dx = ref.pose.x - pose.x, dy = ref.pose.y - pose.y;
      const T e1 = cos(pose.theta) * dx + sin(pose.theta) * dy;
      const T e2 = -sin(pose.theta) * dx + cos(pose.theta) * dy;
      const T e3 = wrap_angle(T(ref.pose.theta - pose.theta));
      return {Twist_<T>{ref.v + k_ * e1, ref.omega + k_ * e3}, TrackingError_<T>{e1, e2, e3}};
    }

   private:
    T k_;
  };
};

StrategyRegistry registry_with(bool drop_derivative, bool no_description) {
  StrategyRegistry r;
  r.trackers.add_templated<Flawed<kNone>::Tracker>("sound", "sound tracker");
  if (drop_derivative) r.trackers.add_templated<Flawed<kDropDerivative>::Tracker>("flawed", "loses dk");
  if (no_description) r.trackers.add_templated<Flawed<kNoDescription>::Tracker>("flawed", "undescribed gain");
  return r;
}

const testing::ConformanceOptions kFew{50, 7};

/// The failures `check` reports (intercepted: they do not fail this test),
/// and how many of them contain `part`.
struct Failures {
  int total = 0;
  int matching = 0;
  std::vector<std::string> files;     // file_name() of each failure (null: "")
  std::vector<std::string> messages;  // message() of each failure
};
Failures failures_of(const std::function<void()>& check, const std::string& part) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    check();
  }
  Failures f;
  for (int i = 0; i < results.size(); ++i) {
    if (!results.GetTestPartResult(i).failed()) continue;
    ++f.total;
    const char* file = results.GetTestPartResult(i).file_name();
    f.files.push_back(file == nullptr ? "" : file);
    f.messages.push_back(results.GetTestPartResult(i).message());
    if (f.messages.back().find(part) != std::string::npos) ++f.matching;
  }
  return f;
}

TEST(ConformanceKit, PassesASoundTemplatedTracker) {
  const StrategyRegistry r = registry_with(false, false);
  EXPECT_EQ(failures_of([&] { testing::expect_tracker_conforms(r, "sound", kFew); }, "").total, 0);
}

TEST(ConformanceKit, FailsAJetInstanceThatDropsTheDerivative) {
  const StrategyRegistry r = registry_with(true, false);
  const Failures f = failures_of([&] { testing::expect_tracker_conforms(r, "flawed", kFew); },
                                 "flawed d v / d k: Jet derivative 0,");
  EXPECT_GT(f.matching, 0);
  EXPECT_GT(f.total, f.matching);  // d omega / d k too
}

TEST(ConformanceKit, FailsAnOptionWithoutADescription) {
  const StrategyRegistry r = registry_with(false, true);
  const Failures one = failures_of([&] { testing::expect_tracker_conforms(r, "flawed", kFew); },
                                   "flawed.k has no description");
  EXPECT_EQ(one.matching, 1);
  EXPECT_EQ(one.total, 1);
  // expect_registry_conforms checks every strategy of the registry, and counts them.
  int checked = 0;
  const Failures all = failures_of([&] { checked = testing::expect_registry_conforms(r, "", kFew); },
                                   "flawed.k has no description");
  EXPECT_EQ(all.matching, 1);
  EXPECT_EQ(checked, 2);
}

// A generator that heads straight for the target at 0.2 m/s, through
// whatever stands in the way. kDeclaresAvoiding: it says it is reactive (it
// decides from the world), which the kit holds it to among obstacles; else it
// declares neither reactive nor plans_ahead, as an analytic curve, and is not.
template <bool kDeclaresAvoiding>
class StraightToTarget final : public ReferenceGenerator {
 public:
  struct Options {
    double speed = 0.2;  // [m/s]
  };
  static const ParamTable<Options>& param_table() {
    static const ParamTable<Options> table = [] {
      ParamTable<Options> t;
      t.real("speed", &Options::speed, "m/s", "reference speed", Range::positive());
      return t;
    }();
    return table;
  }
  explicit StraightToTarget(Options o) : speed_(o.speed) {}
  GeneratorSpecs specs() const override {
    GeneratorSpecs s;
    s.reactive = kDeclaresAvoiding;
    s.needs_target = true;
    s.uses_leader_pose = false;
    return s;
  }
  SetupResult setup(const PlanningProblem& problem) override {
    SetupResult r;
    if (problem.world == nullptr || !problem.world->target) {
      r.ok = false;
      r.message = "needs a target";
      return r;
    }
    target_ = *problem.world->target;
    point_ = {problem.leader_start.x, problem.leader_start.y};
    heading_ = std::atan2(target_.y - point_.y, target_.x - point_.x);
    return r;
  }
  Reference reference(double /*t*/, const Pose& /*leader*/) override {
    Reference r;
    r.pose = {point_.x, point_.y, heading_};
    r.v = norm(target_ - point_) > 0.0 ? speed_ : 0.0;
    return r;
  }
  void advance(double /*t*/, double dt) override {
    const double left = norm(target_ - point_);
    if (left <= speed_ * dt) {
      point_ = target_;
      return;
    }
    point_ = point_ + (speed_ * dt / left) * (target_ - point_);
  }
  void clear() override { point_ = target_ = {}; }

 private:
  double speed_;
  Vec2 target_, point_;
  double heading_ = 0.0;
};

StrategyRegistry straight_registry() {
  StrategyRegistry r;
  r.references.add<StraightToTarget<true>>("claims_avoiding", "straight to the target, declared reactive");
  r.references.add<StraightToTarget<false>>("curve_like", "straight to the target, declared neither");
  return r;
}

TEST(ConformanceKit, FailsAGeneratorThatDeclaresAvoidanceAndRunsIntoAnObstacle) {
  const StrategyRegistry r = straight_registry();
  const Failures f = failures_of([&] { testing::expect_reference_conforms(r, "claims_avoiding", kFew); },
                                 "the reference entered an obstacle it declares it avoids (specs: reactive)");
  EXPECT_EQ(f.matching, 1);
  EXPECT_EQ(f.total, 1);
  // The message says which obstacle, and where the check is explained.
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_NE(f.messages[0].find("inside 'across_1'"), std::string::npos) << f.messages[0];
  EXPECT_NE(f.messages[0].find("docs/extending.md#kit-reference-generators-among-obstacles"), std::string::npos)
      << f.messages[0];
}

TEST(ConformanceKit, DoesNotHoldAGeneratorThatDeclaresNoAvoidanceToIt) {
  const StrategyRegistry r = straight_registry();
  EXPECT_EQ(failures_of([&] { testing::expect_reference_conforms(r, "curve_like", kFew); }, "").total, 0);
}

// A plugin author's failure names files that exist in the install (the
// kit's sources, installed as LCFORM_KIT_INSTALLED_SOURCES under the
// prefix), never lcform's source tree, which their machine does not have.
TEST(ConformanceKit, FailureMessagesNameNoPathOfTheSourceTree) {
  const StrategyRegistry trackers = registry_with(true, true);
  const StrategyRegistry generators = straight_registry();
  Failures f = failures_of([&] { testing::expect_tracker_conforms(trackers, "flawed", kFew); }, "");
  const Failures g = failures_of([&] { testing::expect_reference_conforms(generators, "claims_avoiding", kFew); }, "");
  f.files.insert(f.files.end(), g.files.begin(), g.files.end());
  f.messages.insert(f.messages.end(), g.messages.begin(), g.messages.end());
  ASSERT_GT(f.files.size(), 1u);
  const std::string installed = std::string(LCFORM_KIT_INSTALLED_SOURCES) + "/conformance.cpp";
  for (std::size_t i = 0; i < f.files.size(); ++i) {
    EXPECT_EQ(f.files[i], installed);
    for (const std::string& text : {f.files[i], f.messages[i]}) {
      EXPECT_EQ(text.find(LCFORM_SOURCE_DIR), std::string::npos) << text;
      EXPECT_EQ(text.find("tests/kit"), std::string::npos) << text;
    }
    EXPECT_NE(f.messages[i].find("docs/extending.md#kit-"), std::string::npos) << f.messages[i];
  }
}

}  // namespace
}  // namespace lcform
