#!/usr/bin/env python3
"""The seed paper's figures (its Figs. 7-10) from Python: run
experiments/scenarios/paper.yaml with lcform.run and draw the paths, the
leader's tracking errors, the three distances and the bearing with
matplotlib from the run's arrays (no CSV files).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/paper_figures.py [OUT_DIR]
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


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python_paper_figures")
    out.mkdir(parents=True, exist_ok=True)
    run = lcform.run(ROOT / "experiments" / "scenarios" / "paper.yaml")
    print(run.report(), end="")
    tr, ld, fm = run.trajectory, run.leader, run.formation

    # Figs. 7-8: the paths round the obstacle, with the reference.
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name in run.robot_names:
        rows = tr["robot"] == name
        ax.plot(tr["x"][rows], tr["y"][rows], label=name)
    ax.plot(ld["x_r"], ld["y_r"], "k--", lw=0.8, label="reference")
    for ob in run.summary["world"]["obstacles"]:
        if ob.get("type") == "circle":
            ax.add_patch(plt.Circle(ob["center"], ob["radius"], color="0.6"))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper left", fontsize=8)
    fig.savefig(out / "paths.png", dpi=120, bbox_inches="tight")

    # Fig. 9: the leader's tracking errors.
    fig, ax = plt.subplots(figsize=(8, 3))
    for e in ("e1", "e2", "e3"):
        ax.plot(ld["t"], ld[e], label=e + (" [rad]" if e == "e3" else " [m]"))
    ax.set_xlabel("t [s]")
    ax.legend(fontsize=8)
    fig.savefig(out / "tracking_errors.png", dpi=120, bbox_inches="tight")

    # Fig. 10 a-d: l12, l13, l23 and psi12 against their set-points.
    fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
    pairs = [("r2", "r1", "l"), ("r3", "r1", "l"), ("r3", "r2", "l"), ("r2", "r1", "psi")]
    for ax, (follower, leader, kind) in zip(axes, pairs):
        rows = (fm["follower"] == follower) & (fm["leader"] == leader) & (fm["kind"] == kind)
        scale = 180.0 / math.pi if kind == "psi" else 1.0
        value = np.mod(fm["value"][rows] * scale, 360.0) if kind == "psi" else fm["value"][rows]
        setpoint = np.mod(fm["setpoint"][rows] * scale, 360.0) if kind == "psi" else fm["setpoint"][rows]
        ax.plot(fm["t"][rows], value, label="measured")
        ax.plot(fm["t"][rows], setpoint, "k--", lw=0.8, label="set-point")
        ax.set_ylabel(f"{kind}({leader[1]}{follower[1]}) " + ("[deg]" if kind == "psi" else "[m]"))
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.savefig(out / "formation.png", dpi=120, bbox_inches="tight")
    print(f"figures in {out}/ (paths.png, tracking_errors.png, formation.png)")


if __name__ == "__main__":
    main()
