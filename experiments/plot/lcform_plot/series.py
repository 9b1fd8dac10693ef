"""The time-series figures of one run: the leader's tracking errors (seed
paper Fig. 9), each distance and bearing constraint against its set-point
(Fig. 10), consensus displacement errors, and every robot's speeds."""

import re

import numpy as np
import matplotlib.pyplot as plt

from .output import save
from .readers import run_robots, split_by
from .runs import robot_label, sub

SETTLE_TIME = 2.0          # [s] errors are reported after t0 + SETTLE_TIME


def with_gaps(t, *columns):
    """A constraint's samples with a NaN row wherever it was not held for a
    while (a formation schedule's change gave its follower other leaders,
    and later these again), so that its line breaks there instead of
    joining across the gap: consecutive times further apart than 1.5 times
    the usual step."""
    t = np.asarray(t, dtype=float)
    if len(t) < 3:
        return (t,) + tuple(columns)
    d = np.diff(t)
    cut = np.nonzero(d > 1.5 * np.median(d))[0] + 1
    if len(cut) == 0:
        return (t,) + tuple(columns)
    return tuple(np.insert(np.asarray(c, dtype=float), cut, np.nan)
                 for c in (t,) + tuple(columns))


def wrap_deg(a):
    """Wrap degrees to (-180, 180]."""
    return 180.0 - np.mod(180.0 - a, 360.0)



def constraint_label(kind, leader, follower):
    """Mathtext label like l_{r1 r2} (leader first, as the paper's l12)."""
    ok = all(re.match(r"^[A-Za-z0-9_.\-]+$", n) for n in (leader, follower))
    if not ok:  # odd robot names: plain text, no mathtext
        return "%s(%s,%s)" % ("psi" if kind == "psi" else "l", leader, follower)
    sym = r"\psi" if kind == "psi" else "l"
    esc = [n.replace("_", r"\_") for n in (leader, follower)]
    return r"$%s_{\mathrm{%s}\,\mathrm{%s}}$" % (sym, esc[0], esc[1])



def fig_tracking(leader, out_dir, fmt, written):
    if leader["_n"] == 0:
        print("note: leader.csv has no rows; tracking_errors.png skipped")
        return
    t = leader["t"]
    s = sub(len(t))
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    a1.axhline(0.0, color="k", lw=0.8)
    a1.plot(t[s], leader["e1"][s], color="tab:red", lw=1.2, label="$e_1$")
    a1.plot(t[s], leader["e2"][s], color="tab:blue", lw=1.2, label="$e_2$")
    a1.set_ylabel("$e_1$, $e_2$ [m]")
    a1.legend(loc="best", fontsize=8)
    a1.set_title("Leader tracking errors")
    a2.axhline(0.0, color="k", lw=0.8)
    a2.plot(t[s], np.degrees(leader["e3"][s]), color="tab:green", lw=1.2,
            label="$e_3$")
    a2.set_ylabel("$e_3$ [deg]")
    a2.set_xlabel("t [s]")
    a2.legend(loc="best", fontsize=8)
    # The reference's mode as shaded spans with one legend entry per mode:
    # no text on the axes, so nothing can overprint however often it changes.
    mode = leader["mode"]
    if len(mode):
        change = np.nonzero(mode[1:] != mode[:-1])[0] + 1
        starts = np.concatenate(([0], change))
        ends = np.concatenate((change, [len(mode) - 1]))
        palette = {"to_target": "tab:green", "limit_cycle": "tab:orange",
                   "arrived": "tab:gray", "trajectory": "tab:blue",
                   "stuck": "tab:red"}
        seen = set()
        for a, b in zip(starts, ends):
            m = str(mode[a])
            for ax in (a1, a2):
                ax.axvspan(t[a], t[b], color=palette.get(m, "tab:purple"),
                           alpha=0.10, lw=0,
                           label=("mode: " + m) if (ax is a2 and m not in seen)
                           else None)
            seen.add(m)
        a2.legend(loc="best", fontsize=8)
    for ax in (a1, a2):
        ax.grid(True, lw=0.4, alpha=0.5)
    fig.tight_layout()
    save(fig, out_dir, "tracking_errors.png", fmt, written)


def _constraint_groups(form, kind):
    sel = np.nonzero(form["kind"] == kind)[0]
    keys = [(form["follower"][i], form["leader"][i]) for i in sel]
    groups = split_by(keys)
    return [(k, sel[v]) for k, v in groups.items()]


def _max_err_after(t, err, unit_scale):
    t0 = float(np.min(t))
    m = t >= t0 + SETTLE_TIME
    note = "t > %g s" % SETTLE_TIME
    if not np.any(m):
        m = np.ones_like(t, dtype=bool)
        note = "all t"
    e = np.abs(err[m])
    e = e[np.isfinite(e)]
    if len(e) == 0:
        return float("nan"), note
    return float(np.max(e)) * unit_scale, note


def fig_distances(form, out_dir, fmt, written):
    groups = _constraint_groups(form, "l") if form["_n"] else []
    if not groups:
        print("note: formation.csv has no 'l' constraints; distances.png skipped")
        return
    n = len(groups)
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.3 * n + 0.8),
                             squeeze=False)
    for ax, ((fol, lea), idx) in zip(axes[:, 0], groups):
        t, v, sp = form["t"][idx], form["value"][idx], form["setpoint"][idx]
        s = sub(len(t))
        lab = constraint_label("l", lea, fol)
        tg, vg, spg = with_gaps(t[s], v[s], sp[s])
        ax.plot(tg, vg, color="red", lw=1.2, label="measured " + lab)
        ax.plot(tg, spg, color="blue", lw=1.0, ls="--",
                label="set-point")
        emax, note = _max_err_after(t, v - sp, 1000.0)
        ax.set_title("%s (%s follows %s): max |error| (%s) = %.3g mm"
                     % (lab, fol, lea, note, emax), fontsize=10)
        ax.set_ylabel(lab + " [m]")
        # Errors are sub-millimetre: plain tick labels, not an offset.
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, out_dir, "distances.png", fmt, written)


def fig_bearing(form, out_dir, fmt, written):
    groups = _constraint_groups(form, "psi") if form["_n"] else []
    if not groups:
        print("note: formation.csv has no 'psi' constraints; bearing.png skipped")
        return
    n = len(groups)
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 2.6 * n + 0.8),
                             squeeze=False)
    for ax, ((fol, lea), idx) in zip(axes[:, 0], groups):
        t = form["t"][idx]
        v = np.degrees(form["value"][idx])
        # set-point shown in [0, 360) (the paper's psi12 = 260 deg), kept
        # continuous over time; the measured angle is drawn as set-point
        # plus the wrapped error so it never jumps by 360 deg near it.
        sp = np.mod(np.degrees(form["setpoint"][idx]), 360.0)
        if len(sp) > 1:
            sp = np.degrees(np.unwrap(np.radians(sp)))
        err = wrap_deg(v - sp)
        shown = sp + err
        s = sub(len(t))
        lab = constraint_label("psi", lea, fol)
        tg, shown_g, sp_g = with_gaps(t[s], shown[s], sp[s])
        ax.plot(tg, shown_g, color="red", lw=1.2, label="measured " + lab)
        ax.plot(tg, sp_g, color="blue", lw=1.0, ls="--", label="set-point")
        emax, note = _max_err_after(t, err, 1.0)
        ax.set_title("%s (%s follows %s): max |error| (%s) = %.3g deg"
                     % (lab, fol, lea, note, emax), fontsize=10)
        ax.set_ylabel(lab + " [deg]")
        ax.ticklabel_format(axis="y", useOffset=False, style="plain")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(loc="best", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, out_dir, "bearing.png", fmt, written)


def fig_displacements(form, out_dir, fmt, written):
    """Consensus laws' dx, dy constraints: per follower and neighbour, the
    norm of the displacement error |(dx, dy) - set-point| on a log scale (an
    exponential decay is a straight line), and its two components."""
    if not form["_n"]:
        return
    gx = dict(_constraint_groups(form, "dx"))
    gy = dict(_constraint_groups(form, "dy"))
    pairs = [k for k in gx if k in gy]
    if not pairs:
        return
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5.6), squeeze=False)
    worst = 0.0
    for (fol, lea) in pairs:
        ix, iy = gx[(fol, lea)], gy[(fol, lea)]
        n = min(len(ix), len(iy))
        ix, iy = ix[:n], iy[:n]
        t = form["t"][ix]
        ex = form["value"][ix] - form["setpoint"][ix]
        ey = form["value"][iy] - form["setpoint"][iy]
        norm = np.hypot(ex, ey)
        s = sub(len(t))
        lab = "%s-%s" % (fol, lea)
        line, = axes[0, 0].plot(t[s], np.maximum(norm[s], 1e-12), lw=1.0, label=lab)
        axes[1, 0].plot(t[s], 1000.0 * ex[s], lw=1.0, color=line.get_color())
        axes[1, 0].plot(t[s], 1000.0 * ey[s], lw=1.0, ls="--", color=line.get_color())
        emax, note = _max_err_after(t, norm, 1000.0)
        if np.isfinite(emax):
            worst = max(worst, emax)
    axes[0, 0].set_yscale("log")
    axes[0, 0].set_ylabel("|(dx, dy) - set-point| [m]")
    axes[0, 0].set_title("consensus displacement errors, follower-neighbour: max (%s) = %.3g mm"
                         % (note, worst), fontsize=10)
    if len(pairs) <= 12:
        axes[0, 0].legend(loc="best", fontsize=7, ncol=3)
    axes[1, 0].set_ylabel("dx (solid), dy (dashed) error [mm]")
    axes[1, 0].set_xlabel("t [s]")
    for ax in axes[:, 0]:
        ax.grid(True, lw=0.4, alpha=0.5)
    fig.tight_layout()
    save(fig, out_dir, "displacements.png", fmt, written)


def _shade(ax, t, flag, color, label):
    """Shade the time spans where flag is true (full-resolution data)."""
    if not np.any(flag):
        return
    ax.fill_between(t, 0, 1, where=flag, transform=ax.get_xaxis_transform(),
                    color=color, alpha=0.15, lw=0, step="mid", label=label)


def fig_speeds(traj, summary, out_dir, fmt, written):
    if traj["_n"] == 0:
        print("note: trajectory.csv has no rows; speeds.png skipped")
        return
    robots = run_robots(traj, summary)
    names = [r["name"] for r in robots]
    groups = {r["name"]: r["rows"] for r in robots}
    lead_name = summary["robots"][0]["name"]
    n = len(names)
    fig, axes = plt.subplots(n, 3, sharex=True, figsize=(13, 2.4 * n + 0.9),
                             squeeze=False)
    for row, name in zip(axes, names):
        g = groups[name]
        t = traj["t"][g]
        s = sub(len(g))
        lim = traj["limited"][g] > 0.5
        sing = traj["singular"][g] > 0.5
        av, aw, aws = row
        av.plot(t[s], traj["v"][g][s], color="tab:blue", lw=1.2,
                label="v applied")
        av.plot(t[s], traj["v_cmd"][g][s], color="tab:blue", lw=1.2, ls=":",
                label="v commanded")
        aw.plot(t[s], traj["omega"][g][s], color="tab:orange", lw=1.2,
                label=r"$\omega$ applied")
        aw.plot(t[s], traj["omega_cmd"][g][s], color="tab:orange", lw=1.2,
                ls=":", label=r"$\omega$ commanded")
        aws.plot(t[s], traj["v_left"][g][s], color="tab:green", lw=1.1,
                 label="$v_{left}$")
        aws.plot(t[s], traj["v_right"][g][s], color="tab:purple", lw=1.1,
                 label="$v_{right}$")
        for ax in row:
            ax.axhline(0.0, color="k", lw=0.6)
            ylim = ax.get_ylim()   # shading must not rescale the y axis
            _shade(ax, t, lim, "red", "limited")
            _shade(ax, t, sing, "black", "singular")
            ax.set_ylim(ylim)
            ax.grid(True, lw=0.4, alpha=0.5)
            ax.legend(loc="best", fontsize=7)
        lbl = robot_label(name, lead_name)
        av.set_ylabel("%s\nv [m/s]" % lbl)
        aw.set_ylabel(r"$\omega$ [rad/s]")
        aws.set_ylabel("wheel speed [m/s]")
    axes[0, 0].set_title("linear speed")
    axes[0, 1].set_title("angular speed")
    axes[0, 2].set_title("wheel speeds")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    save(fig, out_dir, "speeds.png", fmt, written)


