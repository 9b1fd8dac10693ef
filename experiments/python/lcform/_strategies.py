"""Strategies written in Python (issue 14): subclass one of the three bases,
declare the options in ``options`` and register the class under a name
(``lcform.register``). A scenario then names it by its ``type:`` like a
built-in strategy, and run, compare and tune use it.

Units as everywhere in lcform: metres, seconds, radians. A pose is a tuple
(x, y, theta); a leader's state (x, y, theta, v, omega), v and omega being its
applied command of this step.
"""

import math


class Option:
    """One declared option: its default, unit, range and description.

    The kind follows the default: a float is ``real`` (``tunable=True``: the
    tuner may vary it), an int ``integer``, a bool ``boolean``, a str ``text``
    (with ``choices``, one of them), a list of floats ``real_list``, a list
    of [x, y] pairs ``point_list`` (for example a consensus law's offsets).
    ``min``/``max`` bound a number (None: unbounded; ``min_open``: must be > min).
    ``roles``: what the option means to lcform's core, as a built-in law's
    options declare it: ``distance_setpoint`` (l_d [m]) and
    ``bearing_setpoint`` (psi_d, unit ``deg`` or rad) mark a formation law's
    set-points in constraint order, ``displacement_setpoint`` a ``point_list``
    [m] whose points are two set-points each (dx, dy) (a formation schedule moves them through
    ``set_setpoint``); ``decay_rate``, ``distance_gain``, ``bearing_gain``
    mark gains (the k dt <= 1 check). A unit ``deg`` is pi / 180 rad.
    """

    def __init__(self, default, unit="", description="", min=None, max=None, min_open=False, max_open=False,
                 choices=(), tunable=False, kind=None, roles=()):
        self.default = default
        self.unit = unit
        self.description = description
        self.min = min
        self.max = max
        self.min_open = min_open
        self.max_open = max_open
        self.choices = list(choices)
        self.tunable = tunable
        self.kind = kind or self._kind_of(default)
        self.roles = [roles] if isinstance(roles, str) else list(roles)

    @staticmethod
    def _kind_of(default):
        if isinstance(default, bool):
            return "boolean"
        if isinstance(default, int):
            return "integer"
        if isinstance(default, float):
            return "real"
        if isinstance(default, str):
            return "text"
        if isinstance(default, (list, tuple)):
            if default and all(isinstance(p, (list, tuple)) for p in default):
                return "point_list"
            return "real_list"
        raise TypeError(f"an option's default must be a float, int, bool, str or list of floats, got {default!r}")

    def declaration(self, name):
        default = self.default
        if self.kind == "real_list":
            default = [float(x) for x in default]
        elif self.kind == "point_list":
            default = [[float(x), float(y)] for x, y in default]
        return {"name": name, "kind": self.kind, "default": default, "unit": self.unit,
                "description": self.description, "min": self.min, "max": self.max,
                "min_open": bool(self.min_open), "max_open": bool(self.max_open),
                "choices": self.choices, "tunable": bool(self.tunable),
                "list_size": len(default) if self.kind == "real_list" else 0, "roles": self.roles}


class Strategy:
    """Common base: ``options`` declares the options ({name: Option}); an
    instance is made for each robot and run with the validated values
    (defaults filled in) as a dict, kept as ``self.options``."""

    options = {}
    description = ""

    def __init__(self, options):
        self.options = dict(options)


class ReferenceGenerator(Strategy):
    """The leader's reference (lcform/core/reference_generator.hpp).

    ``setup(problem)`` once before the run: problem is a dict with
    leader_start (x, y, theta), target ((x, y) or None), obstacles (a list of
    dicts: name, type circle/box/polygon, center and radius, or center, size
    and angle [rad], or points, and bounding_circle (x, y, r)),
    formation_radius [m], dt [s] and seed; return None (or True) when ready,
    or a message (str) why not. ``reference(t, leader)`` each step returns (x, y, theta, v, omega[,
    mode[, obstacle]]), mode one of to_target, avoiding (going round
    obstacle ``obstacle``; ``limit_cycle`` is taken for it too, and leader.csv
    then writes that name), arrived, trajectory (the default), stuck. ``advance(t, dt)`` moves the generator's
    own state to t + dt after every robot's command of the step.
    """

    reactive = False
    plans_ahead = False
    can_fail = False
    needs_target = False
    uses_leader_pose = True

    def setup(self, problem):
        return None

    def reference(self, t, leader):
        raise NotImplementedError

    def advance(self, t, dt):
        pass

    def clear(self):
        pass


class TrackingController(Strategy):
    """The leader's tracking law: ``command(pose, reference)`` returns (v, omega);
    reference is (x_r, y_r, theta_r, v_r, omega_r). leader.csv's e1, e2, e3
    are the reference in the robot's frame (seed eq. 2-3), as for Kanayama's law."""

    def command(self, pose, reference):
        raise NotImplementedError


class FormationController(Strategy):
    """A follower's formation law.

    ``leaders``: how many leaders it keeps constraints to (the scenario's
    ``leaders:`` list, in order); ``constraints``: a sequence of (kind,
    leader slot) with kind ``l`` (distance [m]), ``psi`` (bearing [rad]), or
    ``dx``, ``dy`` (a displacement's components in the law's frame [m], as
    the consensus law reports them). ``setup(head_offset)`` gives d [m]
    before the run. ``command(pose, leaders)`` returns (v, omega, [(value,
    setpoint), ...][, singular]) with one sample per constraint (psi wrapped
    to (-pi, pi]). Optionally ``place_on_setpoints(leader_poses, theta,
    mirror)`` returns the pose (x, y, theta) that meets every set-point (for
    ``pose: setpoints``), or None; and ``set_setpoint(index, value)`` takes
    constraint ``index``'s new set-point (formation schedules) and returns
    True, or False if it cannot change.

    What the law needs of the step (the C++ laws' FormationSpecs):
    ``needs_leader_commands`` (default True): it reads its leaders' applied
    commands of this step (v, omega in each leader's state), so its leaders
    are computed before it and it may be part of no cycle; False: it reads
    only their poses (v, omega are then 0) and its leaders (neighbours) may
    form cycles with it, as the built-in ``consensus`` law does.
    ``reads_team_leader`` (default False): ``leaders`` holds one more entry
    after its leaders, the team leader's state of this step.
    """

    leaders = 1
    constraints = (("l", 0), ("psi", 0))
    needs_leader_commands = True
    reads_team_leader = False

    def setup(self, head_offset):
        self.head_offset = head_offset

    def command(self, pose, leaders):
        raise NotImplementedError

    def place_on_setpoints(self, leaders, theta, mirror):
        return None

    def set_setpoint(self, index, value):
        return False


_KINDS = ((ReferenceGenerator, "reference"), (TrackingController, "tracking"), (FormationController, "formation"))

# name -> (class, description) of every Python strategy registered in this
# interpreter, in order: compare(processes=N) registers them again in its workers.
_registered = {}


def register(name, cls, description=None):
    """Registers the Python strategy class ``cls`` under ``name`` (its
    scenario ``type:``). Registering a Python strategy's name again with the
    same kind and options (a notebook cell run twice) puts the new class in
    its place for the runs that follow; any other name that is taken (a
    built-in one, or other options) raises ValueError. Not while a run,
    compare or tune is in progress (RuntimeError)."""
    from . import _lcform
    kind = next((k for base, k in _KINDS if isinstance(cls, type) and issubclass(cls, base)), None)
    if kind is None:
        raise TypeError("lcform.register: the class must subclass lcform.ReferenceGenerator, "
                        "lcform.TrackingController or lcform.FormationController")
    options = [opt.declaration(n) for n, opt in dict(cls.options).items()]
    desc = description if description is not None else (cls.description or (cls.__doc__ or "").strip().split("\n")[0])
    origin = f"python:{cls.__module__}.{cls.__qualname__}"
    _lcform.register_strategy(kind, name, desc or name, origin, cls, options)
    _registered[name] = (cls, description)
    return cls


def wrap_angle(angle):
    """An angle wrapped to (-pi, pi], exactly as lcform's C++ wrap_angle on double."""
    two_pi = 2.0 * math.pi
    if -math.pi < angle <= math.pi:
        return angle
    if math.pi < angle <= 3.0 * math.pi:
        return angle - two_pi
    if -3.0 * math.pi < angle <= -math.pi:
        return angle + two_pi
    wrapped = math.remainder(angle, two_pi)
    if wrapped <= -math.pi:
        wrapped += two_pi
    return wrapped
