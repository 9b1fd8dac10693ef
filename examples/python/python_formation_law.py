#!/usr/bin/env python3
"""A formation law written in Python, registered and compared with the
built-in l-psi law (separation_bearing) on the paper's run.

The law here is the l-psi law of Desai et al. (seed eq. 7-11) in its
textbook form: the follower's head is driven by the two outputs' errors,
solved with numpy's 2x2 solver, i.e. not the built-in law's closed form
(tests/python/lpsi_law.py has one that follows the built-in arithmetic to
the bit). Both hold the formation to within a fraction of a millimetre; the
figure shows their distance and bearing errors side by side.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/python_formation_law.py [OUT_DIR]
"""

import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import lcform  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent


class TextbookSeparationBearing(lcform.FormationController):
    """l-psi to one leader, solved with numpy (seed eq. 7-11)"""

    options = {
        "l": lcform.Option(0.2, "m", "distance set-point", min=0.0, min_open=True, tunable=True),
        "psi_deg": lcform.Option(180.0, "deg", "bearing set-point", min=-360.0, max=360.0),
        "k_l": lcform.Option(2.0, "1/s", "decay rate of the distance error", min=0.0, min_open=True, tunable=True),
        "k_psi": lcform.Option(2.0, "1/s", "decay rate of the bearing error", min=0.0, min_open=True, tunable=True),
    }
    leaders = 1
    constraints = (("l", 0), ("psi", 0))

    def __init__(self, options):
        super().__init__(options)
        self.psi_d = math.radians(options["psi_deg"])

    def setup(self, head_offset):
        self.d = head_offset  # [m], before place_on_setpoints and the run

    def command(self, pose, leaders):
        x, y, theta = pose
        xl, yl, thl, vl, wl = leaders[0]
        # outputs (equations.md section 3): l from the leader's centre to the follower's head, psi its bearing
        r = np.array([xl - x - self.d * math.cos(theta), yl - y - self.d * math.sin(theta)])
        l = float(np.hypot(*r))
        psi = lcform.wrap_angle(math.atan2(r[1], r[0]) - thl + math.pi)
        gamma = thl - theta + psi
        # z' = G u + F u1 = p, with p the exponential decay of each error
        G = np.array([[math.cos(gamma), self.d * math.sin(gamma)],
                      [-math.sin(gamma) / l, self.d * math.cos(gamma) / l]])
        F = np.array([-vl * math.cos(psi), vl * math.sin(psi) / l - wl])
        p = np.array([self.options["k_l"] * (self.options["l"] - l),
                      self.options["k_psi"] * lcform.wrap_angle(self.psi_d - psi)])
        v, omega = np.linalg.solve(G, p - F)
        return float(v), float(omega), ((l, self.options["l"]), (psi, lcform.wrap_angle(self.psi_d)))

    def place_on_setpoints(self, leaders, theta, mirror):
        """The pose with heading theta whose head is at (l, psi) from the leader (`pose: setpoints`)."""
        xl, yl, thl = leaders[0]
        direction = self.psi_d + thl - math.pi
        hx, hy = xl - self.options["l"] * math.cos(direction), yl - self.options["l"] * math.sin(direction)
        return hx - self.d * math.cos(theta), hy - self.d * math.sin(theta), theta


def errors(run):
    fm = run.formation
    rows = (fm["follower"] == "r2") & (fm["leader"] == "r1")
    t = fm["t"][rows & (fm["kind"] == "l")]
    e_l = (fm["value"] - fm["setpoint"])[rows & (fm["kind"] == "l")] * 1e3
    e_psi = np.degrees([lcform.wrap_angle(a) for a in (fm["value"] - fm["setpoint"])[rows & (fm["kind"] == "psi")]])
    return t, e_l, e_psi


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python_formation_law")
    out.mkdir(parents=True, exist_ok=True)
    lcform.register("textbook_lpsi", TextbookSeparationBearing)
    scenario = ROOT / "examples" / "python" / "paper_graph.yaml"  # the paper's formation as a graph
    built_in = lcform.run(scenario)
    python = lcform.run(scenario, set={"formation.followers[r2].law.type": "textbook_lpsi"})
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for run, label in ((built_in, "built-in separation_bearing"), (python, "Python textbook l-psi")):
        t, e_l, e_psi = errors(run)
        settled = t >= 2.0
        print(f"{label}: {run.status}, max |l12 - 0.2 m| after 2 s {np.abs(e_l[settled]).max():.4f} mm, "
              f"max |psi12 - 260 deg| {np.abs(e_psi[settled]).max():.5f} deg, "
              f"trajectory hash {run.trajectory_hash}")
        axes[0].plot(t, e_l, label=label)
        axes[1].plot(t, e_psi, label=label)
    axes[0].set_ylabel("l12 error [mm]")
    axes[1].set_ylabel("psi12 error [deg]")
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize=8)
    fig.savefig(out / "lpsi_python_vs_built_in.png", dpi=120, bbox_inches="tight")
    print(f"figure in {out}/lpsi_python_vs_built_in.png")


if __name__ == "__main__":
    main()
