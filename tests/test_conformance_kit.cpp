// The conformance kit (tests/kit, lcform::testing) catches what it claims to:
// a strategy that breaks a rule fails the test that checks it. (Also the
// guard against a kit that reports to a GoogleTest of its own: its failures
// would then vanish, and these expectations of a failure would fail.)
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "lcform/core/params.hpp"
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
    if (std::string(results.GetTestPartResult(i).message()).find(part) != std::string::npos) ++f.matching;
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

}  // namespace
}  // namespace lcform
