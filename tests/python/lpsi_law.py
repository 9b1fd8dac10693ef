"""The l-psi law (seed eq. 7-11, docs/equations.md section 4) written in
Python, operation for operation as the built-in separation_bearing
(controllers/include/lcform/controllers/formation_laws.hpp) does it in its
regular branch, so that a run with it is the built-in run bit for bit."""

import math

import lcform


class PythonSeparationBearing(lcform.FormationController):
    """l-psi to one leader, in Python"""

    options = {
        "l": lcform.Option(0.2, "m", "distance set-point, leader centre to follower head", min=0.0, min_open=True,
                           tunable=True, roles="distance_setpoint"),
        "psi_deg": lcform.Option(180.0, "deg", "bearing set-point", min=-360.0, max=360.0, roles="bearing_setpoint"),
        "k_l": lcform.Option(2.0, "1/s", "decay rate of the distance error", min=0.0, min_open=True, tunable=True),
        "k_psi": lcform.Option(2.0, "1/s", "decay rate of the bearing error", min=0.0, min_open=True, tunable=True),
    }
    leaders = 1
    constraints = (("l", 0), ("psi", 0))

    def __init__(self, options):
        super().__init__(options)
        self.l_d = options["l"]
        self.psi_d = options["psi_deg"] * math.pi / 180.0
        self.k_l = options["k_l"]
        self.k_psi = options["k_psi"]
        self.d = 0.05

    def setup(self, head_offset):
        self.d = head_offset

    def command(self, pose, leaders):
        x, y, theta = pose
        xl, yl, thl, vl, wl = leaders[0]
        d = self.d
        rx = xl - (x + d * math.cos(theta))
        ry = yl - (y + d * math.sin(theta))
        l = math.sqrt(rx * rx + ry * ry)
        psi = lcform.wrap_angle(math.atan2(ry, rx) - thl + math.pi)
        gamma = thl - theta + psi
        cg, sg = math.cos(gamma), math.sin(gamma)
        c0 = self.k_l * (self.l_d - l) + vl * math.cos(psi)
        c1 = l * (self.k_psi * lcform.wrap_angle(self.psi_d - psi) + wl) - vl * math.sin(psi)
        det = cg * cg - sg * -sg
        v = (c0 * cg - sg * c1) / det
        d_omega = (cg * c1 - c0 * -sg) / det
        return v, d_omega / d, ((l, self.l_d), (psi, lcform.wrap_angle(self.psi_d)))

    def set_setpoint(self, index, value):
        # a formation schedule's transition (as separation_bearing: l_d, then psi_d [rad])
        if index == 0:
            self.l_d = value
        elif index == 1:
            self.psi_d = value
        else:
            return False
        return True

    def place_on_setpoints(self, leaders, theta, mirror):

        # as place_separation_bearing (formation_placement.hpp): the head at l from the leader along psi
        xl, yl, thl = leaders[0]
        direction = self.psi_d + thl - math.pi
        hx, hy = xl - self.l_d * math.cos(direction), yl - self.l_d * math.sin(direction)
        return hx - self.d * math.cos(theta), hy - self.d * math.sin(theta), theta
