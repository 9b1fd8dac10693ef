"""The displacement-based consensus law (docs/equations.md section 16)
written in Python, operation for operation as the built-in `consensus`
(controllers/src/consensus_controller.cpp, consensus_law.hpp) does it in
its regular branch, so that a run with it is the built-in run bit for bit.
It needs only its neighbours' poses (so its graph may have cycles) and
reads the team leader's state (the frame and the feed-forward)."""

import math

import lcform


class PythonConsensus(lcform.FormationController):
    """displacement consensus through the head point, in Python"""

    options = {
        "k": lcform.Option(1.0, "1/s", "consensus gain", min=0.0, min_open=True, tunable=True, roles="decay_rate"),
        "offsets": lcform.Option([[0.0, 0.0]], "m", "desired p_self - p_neighbour per neighbour, in the frame"),
        "frame": lcform.Option("world", "", "frame of the offsets", choices=("world", "leader")),
        "feedforward": lcform.Option(True, "", "add the team leader's head-point velocity"),
        "d_min": lcform.Option(1e-3, "m", "head offset below which the step is singular", min=0.0, min_open=True),
        "v_bound": lcform.Option(0.5, "m/s", "bound on |v| of a singular step", min=0.0, min_open=True),
        "omega_bound": lcform.Option(5.0, "rad/s", "bound on |omega| of a singular step", min=0.0, min_open=True),
    }
    needs_leader_commands = False
    reads_team_leader = True

    def __init__(self, options):
        super().__init__(options)
        self.k = options["k"]
        self.offsets = [tuple(p) for p in options["offsets"]]
        self.leader_frame = options["frame"] == "leader"
        self.feedforward = options["feedforward"]
        self.d = 0.05
        # one neighbour per offset, a dx and a dy constraint to each
        self.leaders = len(self.offsets)
        self.constraints = tuple((kind, j) for j in range(self.leaders) for kind in ("dx", "dy"))

    def setup(self, head_offset):
        self.d = head_offset

    def command(self, pose, leaders):
        x, y, theta = pose
        d = self.d
        m = len(self.offsets)
        team = leaders[m] if len(leaders) > m else None
        c, s = 1.0, 0.0
        if self.leader_frame:
            phi = team[2] if team is not None else leaders[0][2]
            c, s = math.cos(phi), math.sin(phi)
        ffx, ffy = 0.0, 0.0
        if self.feedforward and team is not None:
            tc, ts = math.cos(team[2]), math.sin(team[2])
            ffx = team[3] * tc - d * team[4] * ts
            ffy = team[3] * ts + d * team[4] * tc
        px, py = x + d * math.cos(theta), y + d * math.sin(theta)
        ex, ey = 0.0, 0.0
        samples = []
        for (nx, ny, nth, _, _), (ox, oy) in zip(leaders[:m], self.offsets):
            wx = px - (nx + d * math.cos(nth))
            wy = py - (ny + d * math.sin(nth))
            rx, ry = c * wx + s * wy, -s * wx + c * wy
            ex += rx - ox
            ey += ry - oy
            samples += [(rx, ox), (ry, oy)]
        ux = ffx - self.k * (c * ex - s * ey)
        uy = ffy - self.k * (s * ex + c * ey)
        tc, ts = math.cos(theta), math.sin(theta)
        v = tc * ux + ts * uy
        d_omega = -ts * ux + tc * uy
        return v, d_omega / d, samples
