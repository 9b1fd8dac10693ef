#!/usr/bin/python3
"""Write a synthetic lcform RUN_DIR so plot_run.py can be tried without the
C++ program.

Usage:
    /usr/bin/python3 experiments/plot/make_sample_run.py OUT_DIR
        [--duration 60] [--dt 0.01] [--no-psi]

Three unicycles (r1 leader, r2 and r3 followers) go round one circular
obstacle: the leader tracks a reference that runs straight, follows the
avoidance circle (r_v = 1 m) over the obstacle and runs on to the target,
with a Kanayama tracking law; r2 keeps l12 = 0.2 m, psi12 = 260 deg and r3
keeps l13 = l23 = 0.2 m, both with a head-offset (d = 0.05 m) point
controller. Speeds are saturated, which sets the `limited` flag. Nothing
here is the framework's algorithm; it only produces plausible files in the
documented format (trajectory.csv, leader.csv, formation.csv, summary.json).
"""

import argparse
import json
import math
import os
import sys

from lcform_plot import readers


RADIUS = 0.05        # robot footprint radius [m]
HEAD = 0.05          # head offset d [m]
WHEELBASE = 0.10     # [m]
V_MAX, W_MAX = 0.30, 3.0
V_REF = 0.15
OBST_C = (3.0, 0.0)
OBST_R = 0.3
R_V = 1.0
TARGET = (6.0, 0.0)
ARRIVAL = 0.1
L12, PSI12, L13, L23 = 0.2, math.radians(260.0), 0.2, 0.2


def wrap(a):
    """Wrap radians to (-pi, pi]."""
    return math.pi - math.fmod(math.pi - a + 8 * math.pi, 2 * math.pi)


def reference(s):
    """Reference pose, curvature and mode at arc length s along the path."""
    cx, cy = OBST_C
    s1 = cx - R_V                     # straight part to (2, 0)
    s2 = s1 + math.pi * R_V           # half circle over the obstacle
    s3 = s2 + (TARGET[0] - (cx + R_V)) - ARRIVAL
    if s < s1:
        return s, 0.0, 0.0, 0.0, "to_target", -1, False
    if s < s2:
        a = math.pi - (s - s1) / R_V  # angle on the circle, pi -> 0
        return (cx + R_V * math.cos(a), cy + R_V * math.sin(a),
                wrap(a - math.pi / 2), -1.0 / R_V, "limit_cycle", 0, False)
    s = min(s, s3)
    return (cx + R_V + (s - s2), 0.0, 0.0, 0.0, "to_target", -1, s >= s3)


def saturate(v, w):
    vs = max(-V_MAX, min(V_MAX, v))
    ws = max(-W_MAX, min(W_MAX, w))
    return vs, ws, (vs != v or ws != w)


def head_control(pose, p_des, pd_dot, k=1.5):
    """Head-offset point controller: returns (v, omega) commanded."""
    x, y, th = pose
    hx, hy = x + HEAD * math.cos(th), y + HEAD * math.sin(th)
    ux = pd_dot[0] + k * (p_des[0] - hx)
    uy = pd_dot[1] + k * (p_des[1] - hy)
    v = math.cos(th) * ux + math.sin(th) * uy
    w = (-math.sin(th) * ux + math.cos(th) * uy) / HEAD
    return v, w


def circle_intersection(pa, pb, ra, rb, side_ref):
    """Intersection of circles (pa, ra), (pb, rb) nearest to side_ref."""
    dx, dy = pb[0] - pa[0], pb[1] - pa[1]
    d = math.hypot(dx, dy)
    if d < 1e-9:
        return side_ref
    d = min(d, ra + rb - 1e-9)
    a = (ra * ra - rb * rb + d * d) / (2 * d)
    h = math.sqrt(max(ra * ra - a * a, 0.0))
    mx, my = pa[0] + a * dx / d, pa[1] + a * dy / d
    c1 = (mx + h * dy / d, my - h * dx / d)
    c2 = (mx - h * dy / d, my + h * dx / d)
    d1 = math.hypot(c1[0] - side_ref[0], c1[1] - side_ref[1])
    d2 = math.hypot(c2[0] - side_ref[0], c2[1] - side_ref[1])
    return c1 if d1 <= d2 else c2


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out_dir")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--no-psi", action="store_true",
                    help="omit the psi constraint rows (tests skipping)")
    args = ap.parse_args(argv)
    os.makedirs(args.out_dir, exist_ok=True)
    dt = args.dt
    steps = int(round(args.duration / dt)) + 1

    poses = {"r1": [-0.10, -0.12, 0.4],
             "r2": [-0.15, -0.35, 0.0],
             "r3": [-0.35, -0.05, -0.3]}
    names = ["r1", "r2", "r3"]
    prev_des = {}
    s_ref = 0.0
    t_arrived = None
    traj_rows, lead_rows, form_rows = [], [], []

    for k in range(steps):
        t = k * dt
        xr, yr, thr, curv, mode, obst, done = reference(s_ref)
        vr = 0.0 if done else V_REF
        wr = vr * curv
        if done:
            mode = "arrived"
            if t_arrived is None:
                t_arrived = t

        # leader: Kanayama tracking law
        x, y, th = poses["r1"]
        e1 = math.cos(th) * (xr - x) + math.sin(th) * (yr - y)
        e2 = -math.sin(th) * (xr - x) + math.cos(th) * (yr - y)
        e3 = wrap(thr - th)
        vc = vr * math.cos(e3) + 1.0 * e1
        wc = wr + vr * (12.0 * e2 + 3.0 * math.sin(e3)) + 1.5 * e3
        if done and abs(e1) < 2e-3:
            vc, wc = 0.0, 0.0
        cmds = {"r1": (vc, wc)}
        lead_rows.append((t, xr, yr, thr, vr, wr, e1, e2, e3, mode, obst))

        # followers: desired head points
        l_th = poses["r1"][2]
        p1 = poses["r1"][:2]
        d2 = (p1[0] + L12 * math.cos(l_th + PSI12),
              p1[1] + L12 * math.sin(l_th + PSI12))
        p2 = poses["r2"][:2]
        ref3 = (p1[0] + L13 * math.cos(l_th + math.radians(200)),
                p1[1] + L13 * math.sin(l_th + math.radians(200)))
        d3 = circle_intersection(p1, p2, L13, L23, ref3)
        for n, d in (("r2", d2), ("r3", d3)):
            pd = prev_des.get(n, d)
            pd_dot = ((d[0] - pd[0]) / dt, (d[1] - pd[1]) / dt)
            prev_des[n] = d
            cmds[n] = head_control(poses[n], d, pd_dot)

        # formation measurements (follower head vs leader centre)
        def head(n):
            x_, y_, th_ = poses[n]
            return x_ + HEAD * math.cos(th_), y_ + HEAD * math.sin(th_)

        h2, h3 = head("r2"), head("r3")
        l12 = math.hypot(h2[0] - p1[0], h2[1] - p1[1])
        psi12 = wrap(math.atan2(h2[1] - p1[1], h2[0] - p1[0]) - l_th)
        l13 = math.hypot(h3[0] - p1[0], h3[1] - p1[1])
        l23 = math.hypot(h3[0] - p2[0], h3[1] - p2[1])
        form_rows.append((t, "r2", "r1", "l", l12, L12))
        if not args.no_psi:
            form_rows.append((t, "r2", "r1", "psi", psi12, wrap(PSI12)))
        form_rows.append((t, "r3", "r1", "l", l13, L13))
        form_rows.append((t, "r3", "r2", "l", l23, L23))

        # apply, log, integrate
        for n in names:
            vc, wc = cmds[n]
            v, w, lim = saturate(vc, wc)
            x, y, th = poses[n]
            vl, vrw = v - w * WHEELBASE / 2, v + w * WHEELBASE / 2
            traj_rows.append((t, n, x, y, th, vc, wc, v, w, vl, vrw,
                              0, int(lim)))
            poses[n] = [x + v * math.cos(th) * dt, y + v * math.sin(th) * dt,
                        wrap(th + w * dt)]
        s_ref += vr * dt

    def write(name, header, rows):
        with open(os.path.join(args.out_dir, name), "w") as f:
            f.write(header + "\n")
            for r in rows:
                f.write(",".join(x if isinstance(x, str) else
                                 ("%d" % x if isinstance(x, int) else
                                  "%.6g" % x) for x in r) + "\n")

    # the columns the readers require (lcform_plot.readers)
    write("trajectory.csv", ",".join(readers.TRAJ_COLS), traj_rows)
    write("leader.csv", ",".join(readers.LEADER_COLS), lead_rows)
    write("formation.csv", ",".join(readers.FORM_COLS), form_rows)
    summary = {
        "scenario": {"name": "sample_limit_cycle"},
        "robots": [{"name": n, "radius": RADIUS, "head_offset": HEAD}
                   for n in names],
        "world": {"target": list(TARGET), "arrival_radius": ARRIVAL,
                  "obstacles": [{"name": "o1", "type": "circle",
                                 "center": list(OBST_C), "radius": OBST_R,
                                 "avoidance_radius": R_V}]},
        "outcome": {"status": "arrived" if t_arrived is not None else "timeout",
                    "time_to_target": t_arrived},
    }
    with open(os.path.join(args.out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(args.out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
