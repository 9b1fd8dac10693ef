// Strategies written in Python: a subclass of lcform.ReferenceGenerator,
// lcform.TrackingController or lcform.FormationController, registered under
// a name (lcform.register) into the one registry every command reads
// (experiments::strategies()), beside the built-in ones. Each is a thin C++
// shell that calls the Python object's methods with the interpreter lock
// (the simulator runs without it), so run, compare (any number of worker
// threads, one at a time in Python; or worker processes, one interpreter
// each: lcform.compare(processes=N)) and tune use it as a built-in one. A
// Python strategy has no Jet instance: the tuner differentiates it by
// central differences (and says so in report.json).
//
// In the step: a Python call allocates (tuples, floats) -- the price of a law
// in Python, stated in benchmarks/README.md -- and an exception is caught in
// the shell (none leaves a step): the command becomes NaN, the divergence
// check ends the run as invalid, and lcform.run raises the exception.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "binding.hpp"
#include "strategy_options.hpp"
#include "lcform/controllers/kanayama_law.hpp"
#include "lcform/experiments/strategies.hpp"
#include "strategies_internal.hpp"

namespace lcform::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// True when `cls` overrides `name` of its lcform base class (else the shell skips the call).
bool overrides(const py::object& instance, const py::object& base, const char* name) {
  return !py::type::of(instance).attr(name).is(base.attr(name));
}

/// Calls fn() under the GIL; a Python exception goes to the sink and gives false.
template <class Fn>
bool guarded(Fn&& fn) {
  if (python_errors().failed()) return false;
  const py::gil_scoped_acquire gil;
  try {
    fn();
    return true;
  } catch (py::error_already_set& e) {
    python_errors().capture(e);
  } catch (const std::exception& e) {  // a return value of the wrong shape (py::cast_error)
    PyErr_SetString(PyExc_TypeError, e.what());
    py::error_already_set error;
    python_errors().capture(error);
  }
  return false;
}

/// Python objects held by a C++ shell: released under the GIL.
class PythonObject {
 public:
  explicit PythonObject(py::object o) : object_(std::move(o)) {}
  ~PythonObject() {
    if (!Py_IsInitialized()) {  // the registry ends after the interpreter: nothing to release then
      object_.release();
      return;
    }
    const py::gil_scoped_acquire gil;
    object_ = py::object();
  }
  PythonObject(const PythonObject&) = delete;
  PythonObject& operator=(const PythonObject&) = delete;
  const py::object& get() const { return object_; }

 private:
  py::object object_;
};

// ---- the shells --------------------------------------------------------------

// A Python generator's name for ReferenceMode::avoiding that the module has
// always taken (the paper's generator calls that state so in leader.csv), beside
// the generic "avoiding"; leader.csv then writes the name the generator used.
constexpr const char* kAvoidingAlias = "limit_cycle";

ReferenceMode mode_of(const std::string& name) {
  for (ReferenceMode m : kReferenceModes)
    if (to_string(m) == name) return m;
  if (name == kAvoidingAlias) return ReferenceMode::avoiding;
  throw py::value_error("reference mode '" + name + "': expected to_target, avoiding (or " + kAvoidingAlias +
                        "), arrived, trajectory or stuck");
}

/// An obstacle as a reference generator written in Python sees it: name,
/// type, the shape's own figures, and a covering circle [m, rad].
py::dict obstacle_dict(const Obstacle& o) {
  py::dict d;
  d["name"] = o.name;
  d["type"] = std::string(shape_name(o.shape));
  if (const auto* c = std::get_if<Circle>(&o.shape)) {
    d["center"] = py::make_tuple(c->center.x, c->center.y);
    d["radius"] = c->radius;
  } else if (const auto* b = std::get_if<Box>(&o.shape)) {
    d["center"] = py::make_tuple(b->center.x, b->center.y);
    d["size"] = py::make_tuple(b->size.x, b->size.y);
    d["angle"] = b->angle;
  } else if (const auto* g = std::get_if<Polygon>(&o.shape)) {
    py::list vertices;
    for (const Vec2& v : g->vertices) vertices.append(py::make_tuple(v.x, v.y));
    d["points"] = vertices;
  }
  const Circle cover = bounding_circle(o);
  d["bounding_circle"] = py::make_tuple(cover.center.x, cover.center.y, cover.radius);
  return d;
}

class PythonReference final : public ReferenceGenerator {
 public:
  explicit PythonReference(py::object instance) : self_(instance) {
    const py::object base = py::module_::import("lcform._strategies").attr("ReferenceGenerator");
    specs_.reactive = instance.attr("reactive").cast<bool>();
    specs_.plans_ahead = instance.attr("plans_ahead").cast<bool>();
    specs_.can_fail = instance.attr("can_fail").cast<bool>();
    specs_.needs_target = instance.attr("needs_target").cast<bool>();
    specs_.uses_leader_pose = instance.attr("uses_leader_pose").cast<bool>();
    reference_ = std::make_unique<PythonObject>(instance.attr("reference"));
    if (overrides(instance, base, "advance")) advance_ = std::make_unique<PythonObject>(instance.attr("advance"));
  }
  GeneratorSpecs specs() const override { return specs_; }
  SetupResult setup(const PlanningProblem& problem) override {
    SetupResult result;
    const bool ok = guarded([&] {
      py::dict p;
      p["leader_start"] = py::make_tuple(problem.leader_start.x, problem.leader_start.y, problem.leader_start.theta);
      p["formation_radius"] = problem.formation_radius;
      p["dt"] = problem.dt;
      p["seed"] = problem.seed;
      py::list obstacles;
      if (problem.world != nullptr)
        for (const Obstacle& o : problem.world->obstacles) obstacles.append(obstacle_dict(o));
      p["obstacles"] = obstacles;
      p["target"] = problem.world != nullptr && problem.world->target
                        ? py::object(py::make_tuple(problem.world->target->x, problem.world->target->y))
                        : py::object(py::none());
      const py::object r = self_.get().attr("setup")(p);
      if (py::isinstance<py::str>(r)) {
        result.ok = false;
        result.message = r.cast<std::string>();
      } else if (!r.is_none() && !r.cast<bool>()) {
        result.ok = false;
        result.message = "the Python generator's setup returned False";
      }
    });
    if (!ok) {
      result.ok = false;
      result.message = "the Python generator's setup raised: " + python_errors().message();
    }
    return result;
  }
  Reference reference(double t, const Pose& leader) override {
    Reference r;
    r.pose = Pose{kNaN, kNaN, kNaN};
    r.v = r.omega = kNaN;
    guarded([&] {
      const py::tuple out = (reference_->get())(t, py::make_tuple(leader.x, leader.y, leader.theta));
      if (out.size() < 5 || out.size() > 7)
        throw py::value_error("reference() must return (x, y, theta, v, omega[, mode[, obstacle]])");
      r.pose = Pose{out[0].cast<double>(), out[1].cast<double>(), out[2].cast<double>()};
      r.v = out[3].cast<double>();
      r.omega = out[4].cast<double>();
      if (out.size() > 5) {
        const std::string mode = out[5].cast<std::string>();
        r.mode = mode_of(mode);
        if (r.mode == ReferenceMode::avoiding) avoiding_name_ = mode == kAvoidingAlias ? kAvoidingAlias : "avoiding";
      } else {
        r.mode = ReferenceMode::trajectory;
      }
      r.obstacle = out.size() > 6 ? out[6].cast<int>() : -1;
    });
    return r;
  }
  void advance(double t, double dt) override {
    if (advance_) guarded([&] { (advance_->get())(t, dt); });
  }
  void clear() override {
    guarded([&] { self_.get().attr("clear")(); });
  }
  std::string_view mode_name(ReferenceMode mode) const override {
    return mode == ReferenceMode::avoiding ? std::string_view(avoiding_name_) : to_string(mode);
  }

 private:
  PythonObject self_;
  GeneratorSpecs specs_;
  const char* avoiding_name_ = "avoiding";  // what the generator called ReferenceMode::avoiding (static)
  std::unique_ptr<PythonObject> reference_, advance_;
};

class PythonTracking final : public TrackingController {
 public:
  explicit PythonTracking(py::object instance)
      : self_(instance), command_(std::make_unique<PythonObject>(instance.attr("command"))) {}
  TrackingOutput command(const Pose& pose, const Reference& reference) override {
    TrackingOutput out;
    const controllers::KanayamaError_<double> e = controllers::kanayama_error(pose, reference.pose);
    out.error = TrackingError{e.e1, e.e2, e.e3};
    out.command = Twist{kNaN, kNaN};
    guarded([&] {
      const py::tuple r = (command_->get())(py::make_tuple(pose.x, pose.y, pose.theta),
                                            py::make_tuple(reference.pose.x, reference.pose.y, reference.pose.theta,
                                                           reference.v, reference.omega));
      if (r.size() != 2) throw py::value_error("command() must return (v, omega)");
      out.command = Twist{r[0].cast<double>(), r[1].cast<double>()};
    });
    return out;
  }

 private:
  PythonObject self_;
  std::unique_ptr<PythonObject> command_;
};

class PythonFormation final : public FormationController {
 public:
  explicit PythonFormation(py::object instance)
      : self_(instance), command_(std::make_unique<PythonObject>(instance.attr("command"))) {
    const py::object base = py::module_::import("lcform._strategies").attr("FormationController");
    leaders_ = instance.attr("leaders").cast<int>();
    for (const py::handle& c : instance.attr("constraints").cast<py::sequence>()) {
      const py::tuple t = c.cast<py::tuple>();
      const std::string kind = t[0].cast<std::string>();
      const ConstraintKind k = kind == "l"    ? ConstraintKind::distance
                               : kind == "psi" ? ConstraintKind::bearing
                               : kind == "dx"  ? ConstraintKind::displacement_x
                               : kind == "dy"  ? ConstraintKind::displacement_y
                                               : throw py::value_error("a constraint's kind is 'l', 'psi', 'dx' or 'dy', got '" +
                                                                       kind + "'");
      const int slot = t[1].cast<int>();
      if (slot < 0 || slot >= leaders_) throw py::value_error("a constraint's leader slot must be 0 .. leaders - 1");
      constraints_.push_back({k, slot});
    }
    specs_.needs_leader_commands = instance.attr("needs_leader_commands").cast<bool>();
    specs_.reads_team_leader = instance.attr("reads_team_leader").cast<bool>();
    if (overrides(instance, base, "place_on_setpoints"))
      place_ = std::make_unique<PythonObject>(instance.attr("place_on_setpoints"));
    if (overrides(instance, base, "set_setpoint"))
      set_setpoint_ = std::make_unique<PythonObject>(instance.attr("set_setpoint"));
  }
  FormationSpecs specs() const override { return specs_; }
  int num_leaders() const override { return leaders_; }
  int num_constraints() const override { return static_cast<int>(constraints_.size()); }
  ConstraintInfo constraint(int index) const override { return constraints_[static_cast<std::size_t>(index)]; }
  void setup(const FollowerGeometry& geometry) override {
    guarded([&] { self_.get().attr("setup")(geometry.head_offset); });
  }
  FormationOutput command(const Pose& self, std::span<const LeaderState> leaders,
                          std::span<ConstraintSample> constraints) override {
    FormationOutput out{Twist{kNaN, kNaN}, false};
    for (ConstraintSample& c : constraints) c = {kNaN, kNaN};
    guarded([&] {
      py::list ls(leaders.size());
      for (std::size_t i = 0; i < leaders.size(); ++i) {
        const LeaderState& l = leaders[i];
        ls[i] = py::make_tuple(l.pose.x, l.pose.y, l.pose.theta, l.applied.v, l.applied.omega);
      }
      const py::tuple r = (command_->get())(py::make_tuple(self.x, self.y, self.theta), ls);
      if (r.size() < 3 || r.size() > 4)
        throw py::value_error("command() must return (v, omega, [(value, setpoint), ...][, singular])");
      const py::sequence samples = r[2].cast<py::sequence>();
      if (samples.size() != constraints.size())
        throw py::value_error("command() returned " + std::to_string(samples.size()) + " constraint samples, the law declares " +
                              std::to_string(constraints.size()));
      for (std::size_t k = 0; k < constraints.size(); ++k) {
        const py::tuple s = samples[k].cast<py::tuple>();
        constraints[k] = {s[0].cast<double>(), s[1].cast<double>()};
      }
      out.command = Twist{r[0].cast<double>(), r[1].cast<double>()};
      out.singular = r.size() > 3 && r[3].cast<bool>();
    });
    return out;
  }
  bool set_setpoint(int index, double value) override {
    if (!set_setpoint_) return false;
    bool taken = false;
    guarded([&] { taken = (set_setpoint_->get())(index, value).cast<bool>(); });
    return taken;
  }
  std::optional<Pose> place_on_setpoints(std::span<const Pose> leaders, double theta, bool mirror) const override {
    if (!place_) return std::nullopt;
    std::optional<Pose> pose;
    guarded([&] {
      py::list ls;
      for (const Pose& p : leaders) ls.append(py::make_tuple(p.x, p.y, p.theta));
      const py::object r = (place_->get())(ls, theta, mirror);
      if (r.is_none()) return;
      const py::tuple t = r.cast<py::tuple>();
      pose = Pose{t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>()};
    });
    return pose;
  }

 private:
  PythonObject self_;
  std::unique_ptr<PythonObject> command_, place_, set_setpoint_;
  int leaders_ = 1;
  std::vector<ConstraintInfo> constraints_;
  FormationSpecs specs_;
};

/// The instance of the Python class for validated options; its constructor's
/// exception propagates (this is set-up, not a step).
template <class Shell>
auto make_shell(const std::shared_ptr<PythonObject>& cls, const std::vector<ParamInfo>& infos,
                const ParamValues& values) {
  const py::gil_scoped_acquire gil;
  py::object instance = cls->get()(options_dict(infos, values));
  return std::make_unique<Shell>(std::move(instance));
}

/// The class behind a Python entry: registering the same name again with
/// the same kind and the same declared options (a notebook cell run twice)
/// swaps the class; anything else keeps the name taken.
struct PythonEntry {
  std::string signature;  // kind and the options' declarations
  std::shared_ptr<PythonObject> cls;
};

std::map<std::string, PythonEntry>& python_entries() {
  static auto* entries = new std::map<std::string, PythonEntry>;  // never destroyed: see PythonObject
  return *entries;
}

template <class Registry, class Shell, class Interface>
void add_entry(Registry& registry, const std::string& name, const std::string& description, const std::string& origin,
               const py::object& cls, const std::vector<ParamInfo>& infos, const std::string& signature,
               const std::string& key) {
  const auto known = python_entries().find(key);
  if (registry.find(name) != nullptr) {
    if (known == python_entries().end() || known->second.signature != signature)
      throw py::value_error("a strategy named '" + name + "' is registered already" +
                            (known == python_entries().end() ? std::string(" (lcform.strategies() lists them)")
                                                             : " with other options or of another kind; "
                                                               "restart the interpreter to change them"));
    known->second.cls = std::make_shared<PythonObject>(cls);  // runs made from now on use the new class
    return;
  }
  typename Registry::Entry e;
  e.name = name;
  e.description = description;
  e.origin = origin;
  e.params = infos;
  e.create = [key, infos](const ParamValues& values) -> std::unique_ptr<Interface> {
    std::shared_ptr<PythonObject> cls;
    {
      const py::gil_scoped_acquire gil;
      cls = python_entries().at(key).cls;
    }
    return make_shell<Shell>(cls, infos, values);
  };
  python_entries()[key] = PythonEntry{signature, std::make_shared<PythonObject>(cls)};
  if (!registry.add(std::move(e))) {
    python_entries().erase(key);
    throw py::value_error("a strategy named '" + name + "' is registered already (lcform.strategies() lists them)");
  }
}

void register_python(const std::string& kind, const std::string& name, const std::string& description,
                     const std::string& origin, const py::object& cls, const py::list& options) {
  if (runs_in_flight().load() > 0)
    throw std::runtime_error("lcform.register: not while a run, compare or tune is in progress");
  const std::vector<ParamInfo> infos = param_infos(options);
  const std::string signature = kind + py::repr(options).cast<std::string>();
  StrategyRegistry& registry = experiments::detail::mutable_strategies();
  if (kind == "reference")
    add_entry<ReferenceRegistry, PythonReference, ReferenceGenerator>(registry.references, name, description, origin,
                                                                      cls, infos, signature, kind + "/" + name);
  else if (kind == "tracking")
    add_entry<TrackerRegistry, PythonTracking, TrackingController>(registry.trackers, name, description, origin, cls,
                                                                   infos, signature, kind + "/" + name);
  else if (kind == "formation")
    add_entry<FormationRegistry, PythonFormation, FormationController>(registry.formations, name, description, origin,
                                                                       cls, infos, signature, kind + "/" + name);
  else
    throw py::value_error("kind '" + kind + "': expected reference, tracking or formation");
}

}  // namespace

void bind_strategies(py::module_& m) {
  m.def("register_strategy", &register_python, py::arg("kind"), py::arg("name"), py::arg("description"),
        py::arg("origin"), py::arg("cls"), py::arg("options"));
  m.def("strategies", &strategies_dict);
}

}  // namespace lcform::python
