"""The one reader of lcform's output files.

What writes what (and which script reads it):

    lcform run / lcform plot RUN_DIR  (plot_run.py, animate.py)
        trajectory.csv   one row per robot and recorded step (TRAJ_COLS,
                         optional in_collision)
        leader.csv       the reference and the leader's tracking errors per
                         team and step (LEADER_COLS, optional team)
        formation.csv    every formation constraint per step (FORM_COLS;
                         kind l, psi, dx or dy)
        obstacles.csv    moving obstacles' reference points (t, obstacle, x, y);
                         only with moving obstacles
        summary.json     scenario name, robots, teams, world (obstacles,
                         map, avoidance_circles, target), outcome
        map.png          a map's cells, beside summary.json (world.map.image)
        (scenario.yaml, the resolved scenario, and manifest.json are written
        too; no figure needs them)
    lcform compare / merge  (plot_compare.py)
        results.csv                        one row per episode (RESULTS_COLS)
        paths/<family>_<seed>.world.json   a saved seed's world
        paths/<family>_<seed>_<method>.csv its robots' paths (t, robot, x, y)
    lcform tune  (plot_tuning.py)
        history.csv, report.json
    summary.json's string_stability  (plot_string_stability.py)

Every reader raises InputError naming the file (and the line or key) on a
missing or malformed input; the scripts print it and exit with status 2.
"""

import csv
import glob
import json
import math
import os
import re

import numpy as np

DEFAULT_RADIUS = 0.05      # [m] footprint radius when summary.json has none

TRAJ_COLS = ["t", "robot", "x", "y", "theta", "v_cmd", "omega_cmd", "v",
             "omega", "v_left", "v_right", "singular", "limited"]
LEADER_COLS = ["t", "x_r", "y_r", "theta_r", "v_r", "omega_r", "e1", "e2",
               "e3", "mode", "obstacle"]
FORM_COLS = ["t", "follower", "leader", "kind", "value", "setpoint"]
FORM_KINDS = ("l", "psi", "dx", "dy")
TRACK_COLS = ["t", "obstacle", "x", "y"]
RESULTS_COLS = ["method", "family", "seed_index", "status", "reached", "path_length_m",
                "time_to_target_s", "min_obstacle_clearance_m", "max_formation_error_mm",
                "danger_time_share", "rms_jerk_m_per_s3", "first_collision_x_m",
                "first_collision_y_m", "end_x_m", "end_y_m"]


class InputError(Exception):
    """An input file is missing or malformed; the message names the file."""


# --------------------------------------------------------------------------
# CSV and JSON
# --------------------------------------------------------------------------

def read_csv(path, required, text_cols=()):
    """Read a header-row CSV into {column: np.ndarray}.

    Columns in `text_cols` stay str arrays, the other required columns are
    converted to float. Extra columns are ignored. Raises InputError naming
    the file (and the line) on any problem.
    """
    if not os.path.isfile(path):
        raise InputError("%s: file not found" % path)
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            try:
                header = next(reader)
            except StopIteration:
                raise InputError("%s: empty file (no header row)" % path)
            header = [h.strip() for h in header]
            missing = [c for c in required if c not in header]
            if missing:
                raise InputError("%s: header lacks column(s) %s (header is: %s)"
                                 % (path, ", ".join(missing), ",".join(header)))
            idx = [header.index(c) for c in required]
            ncol = len(header)
            rows, lines = [], []
            for row in reader:
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue  # blank line
                if len(row) != ncol:
                    raise InputError("%s line %d: %d fields, header has %d"
                                     % (path, reader.line_num, len(row), ncol))
                rows.append([row[i].strip() for i in idx])
                lines.append(reader.line_num)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))

    data = {}
    for j, col in enumerate(required):
        values = [r[j] for r in rows]
        if col in text_cols:
            data[col] = np.array(values, dtype=str)
            continue
        try:
            data[col] = np.array(values, dtype=float)
        except ValueError:
            for k, v in enumerate(values):
                try:
                    float(v)
                except ValueError:
                    raise InputError("%s line %d, column '%s': not a number: "
                                     "%r" % (path, lines[k], col, v))
            raise InputError("%s: column '%s' is not numeric" % (path, col))
    data["_n"] = len(rows)
    data["_name"] = os.path.basename(path)
    return data


def optional_column(path, column, text=False):
    """One column that older files lack: its array, or None."""
    try:
        return read_csv(path, [column], {column} if text else ())[column]
    except InputError:
        return None


def read_json(path):
    """A JSON file's top-level object."""
    if not os.path.isfile(path):
        raise InputError("%s: file not found" % path)
    try:
        with open(path) as f:
            s = json.load(f)
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))
    except ValueError as exc:
        raise InputError("%s: invalid JSON: %s" % (path, exc))
    if not isinstance(s, dict):
        raise InputError("%s: top level is not a JSON object" % path)
    return s


def _point(p):
    return (float(p[0]), float(p[1]))


# --------------------------------------------------------------------------
# The world, as figures draw it
# --------------------------------------------------------------------------
#
# A world is a dict with
#     obstacles          [{name, center (x, y), radius, avoidance_radius (or
#                        None), points ([(x, y), ...] or None), moving}]
#     map                None or {image, width, height, resolution, origin
#                        [x, y, yaw], first_obstacle} (obstacles from
#                        first_obstacle on are the map's boxes: the image
#                        shows them)
#     avoidance_circles  [{obstacle, center, radius, r_v}]: the circles the
#                        limit cycle keeps out of, one per covering disc, or
#                        one per cluster (its enclosing cycle)
#     target, arrival_radius, teams [{name, target, arrival_radius}]
#     start              (x, y) or None
#     tracks             {obstacle name: {t, x, y}} from obstacles.csv
# summary.json's reader returns these keys with the run's own (scenario,
# robots, status, time_to_target); a compare's world.json reader the same
# world keys.

def _obstacles(entries, where, bad):
    obstacles = []
    if not isinstance(entries, list):
        bad("%s must be a list" % where)
    for i, o in enumerate(entries):
        if not isinstance(o, dict):
            bad("%s[%d] is not an object" % (where, i))
        typ = o.get("type", "circle")
        points = None
        if typ in ("box", "polygon"):
            try:
                points = [_point(p) for p in o["points"]]
            except (TypeError, ValueError, IndexError, KeyError):
                bad("%s[%d] (%s) needs points [[x, y], ...]" % (where, i, typ))
        elif typ != "circle":
            print("note: obstacle %d (%s) has type %r; not drawn" % (i, o.get("name", "?"), typ))
            continue
        try:
            if "center" in o or points is None:
                c, rad = _point(o["center"]), float(o["radius"])
            else:  # a compare world's polygon: no covering circle given
                xs, ys = [p[0] for p in points], [p[1] for p in points]
                c = (0.5 * (min(xs) + max(xs)), 0.5 * (min(ys) + max(ys)))
                rad = max(math.hypot(p[0] - c[0], p[1] - c[1]) for p in points)
            rv = o.get("avoidance_radius")
            rv = float(rv) if rv is not None else None
        except (TypeError, ValueError, IndexError, KeyError):
            bad("%s[%d] needs center [x, y], radius and avoidance_radius "
                "(number or null)" % (where, i))
        obstacles.append({"name": str(o.get("name", "obstacle %d" % i)),
                          "center": c, "radius": rad, "avoidance_radius": rv,
                          "points": points, "moving": o.get("motion") is not None})
    return obstacles


def read_summary(path):
    """summary.json of a run: its world (the keys above) and its outcome."""
    s = read_json(path)

    def bad(what):
        raise InputError("%s: malformed: %s" % (path, what))

    robots = s.get("robots")
    if not isinstance(robots, list) or not robots:
        bad("'robots' must be a non-empty list")
    out_robots = []
    for i, r in enumerate(robots):
        if not isinstance(r, dict) or not isinstance(r.get("name"), str):
            bad("robots[%d] needs a string 'name'" % i)
        try:
            rad = float(r.get("radius") if r.get("radius") is not None else DEFAULT_RADIUS)
            off = float(r.get("head_offset") if r.get("head_offset") is not None else 0.0)
        except (TypeError, ValueError):
            bad("robots[%d] radius/head_offset not numbers" % i)
        out_robots.append({"name": r["name"], "radius": rad, "head_offset": off})

    scen = s.get("scenario") or {}
    if not isinstance(scen, dict):
        bad("'scenario' must be an object")
    world = s.get("world") or {}
    if not isinstance(world, dict):
        bad("'world' must be an object")
    outcome = s.get("outcome") or {}
    if not isinstance(outcome, dict):
        bad("'outcome' must be an object")

    target = world.get("target")
    if target is not None:
        try:
            target = _point(target)
        except (TypeError, ValueError, IndexError, KeyError):
            bad("world.target must be [x, y] or null")
    try:
        arrival = float(world.get("arrival_radius") or 0.0)
    except (TypeError, ValueError):
        bad("world.arrival_radius must be a number")

    obstacles = _obstacles(world.get("obstacles") or [], "world.obstacles", bad)

    # world.map (a ROS map_server map): its cells as map.png beside summary.json;
    # obstacles from first_obstacle on are its boxes (the image shows them).
    omap = world.get("map")
    if omap is not None:
        try:
            omap = {"image": os.path.join(os.path.dirname(path), str(omap["image"])),
                    "width": int(omap["width"]), "height": int(omap["height"]),
                    "resolution": float(omap["resolution"]),
                    "origin": [float(v) for v in omap["origin"]][:3],
                    "first_obstacle": int(omap["first_obstacle"])}
        except (TypeError, ValueError, IndexError, KeyError):
            bad("world.map needs image, width, height, resolution, origin "
                "[x, y, yaw] and first_obstacle")
    circles = []
    for i, c in enumerate(world.get("avoidance_circles") or []):
        try:
            circles.append({"obstacle": str(c.get("obstacle", "")), "center": _point(c["center"]),
                            "radius": float(c["radius"]), "r_v": float(c["r_v"])})
        except (TypeError, ValueError, IndexError, KeyError, AttributeError):
            bad("world.avoidance_circles[%d] needs center [x, y], radius and r_v" % i)

    # teams (summary.json's `teams`): each team's own target and arrival radius
    teams = []
    for i, t in enumerate(s.get("teams") or []):
        if not isinstance(t, dict):
            bad("teams[%d] is not an object" % i)
        tt = t.get("target")
        if tt is None:
            continue
        try:
            tt = _point(tt)
            ar = float(t.get("arrival_radius") if t.get("arrival_radius") is not None else arrival)
        except (TypeError, ValueError, IndexError, KeyError):
            bad("teams[%d].target must be [x, y] or null and arrival_radius a number" % i)
        teams.append({"name": str(t.get("name", "team%d" % (i + 1))), "target": tt, "arrival_radius": ar})

    ttt = outcome.get("time_to_target")
    try:
        ttt = float(ttt) if ttt is not None else None
    except (TypeError, ValueError):
        bad("outcome.time_to_target must be a number or null")

    return {
        "scenario": str(scen.get("name", "?")),
        "robots": out_robots,
        "target": target,
        "arrival_radius": arrival,
        "teams": teams,
        "obstacles": obstacles,
        "map": omap,
        "avoidance_circles": circles,
        "start": None,
        "tracks": {},
        "status": str(outcome.get("status", "?")),
        "time_to_target": ttt,
    }


def read_tracks(path):
    """obstacles.csv: {obstacle name: {t, x, y}} (each in time order)."""
    obs = read_csv(path, TRACK_COLS, {"obstacle"})
    return {name: {"t": obs["t"][rows], "x": obs["x"][rows], "y": obs["y"][rows]}
            for name, rows in split_by(obs["obstacle"]).items()}


# --------------------------------------------------------------------------
# A run folder
# --------------------------------------------------------------------------

def read_run(run_dir, formation=True):
    """Everything a run's figures read: {summary, traj, leader, form}.

    trajectory.csv's in_collision and leader.csv's team are optional (older
    run folders lack them); obstacles.csv (moving obstacles) goes into
    summary["tracks"]. formation=False skips formation.csv (the animation
    does not draw it).
    """
    if not os.path.isdir(run_dir):
        raise InputError("%s: run directory not found" % run_dir)
    summary = read_summary(os.path.join(run_dir, "summary.json"))
    traj_csv = os.path.join(run_dir, "trajectory.csv")
    traj = read_csv(traj_csv, TRAJ_COLS, {"robot"})
    hit = optional_column(traj_csv, "in_collision")
    if hit is not None:
        traj["in_collision"] = hit
    leader_csv = os.path.join(run_dir, "leader.csv")
    leader = read_csv(leader_csv, LEADER_COLS, {"mode"})
    team = optional_column(leader_csv, "team", text=True)
    if team is not None:
        leader["team"] = team
    tracks_csv = os.path.join(run_dir, "obstacles.csv")
    if os.path.isfile(tracks_csv):
        summary["tracks"] = read_tracks(tracks_csv)
    form = None
    if formation:
        form_csv = os.path.join(run_dir, "formation.csv")
        form = read_csv(form_csv, FORM_COLS, {"follower", "leader", "kind"})
        bad_kind = sorted(set(form["kind"]) - set(FORM_KINDS))
        if bad_kind:
            raise InputError("%s: unknown constraint kind(s) %s (expected l, psi, dx or dy)"
                             % (form_csv, ", ".join(bad_kind)))
    # the leader row of summary.json must exist in the trajectory data
    if traj["_n"] and summary["robots"][0]["name"] not in set(traj["robot"]):
        print("note: leader %s of summary.json has no rows in trajectory.csv"
              % summary["robots"][0]["name"])
    return {"summary": summary, "traj": traj, "leader": leader, "form": form}


def split_by(keys):
    """Group row indices by key, in first-appearance order."""
    groups = {}
    for i, k in enumerate(keys):
        groups.setdefault(k, []).append(i)
    return {k: np.array(v, dtype=int) for k, v in groups.items()}


def run_robots(traj, summary):
    """Each robot's recorded path, in summary.json's order (then any other
    robot trajectory.csv has): [{name, t, x, y, theta, radius, rows}], each
    sorted by t; rows are its rows of trajectory.csv."""
    groups = split_by(traj["robot"])
    names = [r["name"] for r in summary["robots"]]
    names += [n for n in groups if n not in names]
    radius = {r["name"]: r["radius"] for r in summary["robots"]}
    robots = []
    for n in names:
        if n not in groups:
            continue
        g = groups[n]
        g = g[np.argsort(traj["t"][g], kind="stable")]
        robots.append({"name": n, "t": traj["t"][g], "x": traj["x"][g], "y": traj["y"][g],
                       "theta": traj["theta"][g], "radius": radius.get(n, DEFAULT_RADIUS), "rows": g})
    return robots


def team_rows(leader):
    """leader.csv's rows of each team, in first-appearance order: [(team, rows)]
    (one team, None, for files without the team column)."""
    if leader.get("team") is None or leader["_n"] == 0:
        return [(None, np.arange(leader["_n"]))]
    return list(split_by(leader["team"]).items())


def rows_of(table, rows):
    """The given rows of a read_csv table."""
    out = {k: (v[rows] if isinstance(v, np.ndarray) else v) for k, v in table.items()}
    out["_n"] = len(rows)
    return out


# --------------------------------------------------------------------------
# A compare folder
# --------------------------------------------------------------------------

def read_results(path):
    """results.csv as a list of dicts, with the columns the plots need checked."""
    if not os.path.isfile(path):
        raise InputError("%s: missing (run `lcform compare` first)" % path)
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in RESULTS_COLS if c not in (reader.fieldnames or [])]
            if missing:
                raise InputError("%s: missing columns %s" % (path, ", ".join(missing)))
            rows = list(reader)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError("%s: cannot read: %s" % (path, exc))
    if not rows:
        raise InputError("%s: no episodes" % path)
    return rows


def number(text):
    """A CSV cell as a float; NaN when empty or not a number."""
    try:
        return float(text) if text != "" else math.nan
    except ValueError:
        return math.nan


def saved_worlds(paths_dir, family):
    """[(seed, path)] of paths/<family>_<seed>.world.json, by seed."""
    found = []
    for p in glob.glob(os.path.join(paths_dir, glob.escape(family) + "_*.world.json")):
        m = re.search(r"_(\d+)\.world\.json$", p)
        if m:
            found.append((int(m.group(1)), p))
    return [(str(seed), p) for seed, p in sorted(found)]


def read_compare_world(path):
    """paths/<family>_<seed>.world.json as a world (the keys above), with
    robots [{name, radius}] and valid."""
    w = read_json(path)

    def bad(what):
        raise InputError("%s: malformed: %s" % (path, what))

    try:
        start = _point(w["start"])
        target = _point(w["target"])
        robots = [{"name": str(i), "radius": float(r.get("radius", DEFAULT_RADIUS))}
                  for i, r in enumerate(w.get("robots") or [])]
    except (TypeError, ValueError, IndexError, KeyError, AttributeError):
        bad("needs start [x, y, theta], target [x, y] and robots [{pose, radius}]")
    return {"obstacles": _obstacles(w.get("obstacles") or [], "obstacles", bad),
            "map": None, "avoidance_circles": [], "target": target, "arrival_radius": 0.0,
            "teams": [], "start": start, "tracks": {}, "robots": robots,
            "valid": bool(w.get("valid", True))}


def read_compare_path(path, world):
    """paths/<family>_<seed>_<method>.csv: the robots' paths as run_robots
    gives them (name: the robot's index; no heading), the leader first."""
    table = read_csv(path, ["t", "robot", "x", "y"], {"robot"})
    if not all(re.match(r"^\d+$", k) for k in set(table["robot"])):
        raise InputError("%s: column 'robot' must hold robot indices 0, 1, ..." % path)
    radii = [r["radius"] for r in world["robots"]]
    robots = []
    for name, g in sorted(split_by(table["robot"]).items(), key=lambda kv: int(kv[0])):
        g = g[np.argsort(table["t"][g], kind="stable")]
        k = int(name)
        robots.append({"name": str(k), "t": table["t"][g], "x": table["x"][g], "y": table["y"][g],
                       "theta": None, "radius": radii[k] if k < len(radii) else DEFAULT_RADIUS, "rows": g})
    return robots


# --------------------------------------------------------------------------
# A tune folder, and string stability
# --------------------------------------------------------------------------

def read_tuning(folder):
    """history.csv (rows as dicts) and report.json of an `lcform tune` folder."""
    path = os.path.join(folder, "history.csv")
    table = read_csv(path, ["evaluation", "train_cost", "best_train_cost", "test_cost"], {"test_cost"})
    report = read_json(os.path.join(folder, "report.json"))
    for key in ("name", "backend", "algorithm", "wall_time_s"):
        if key not in report:
            raise InputError("%s: lacks '%s'" % (os.path.join(folder, "report.json"), key))
    test = [(int(e), float(c)) for e, c in zip(table["evaluation"], table["test_cost"]) if c != ""]
    return {"evaluation": table["evaluation"].astype(int), "train": table["train_cost"],
            "best": table["best_train_cost"], "test": test, "report": report}


def read_chain(folder):
    """A run's summary.json (raw) and its first chain-like team's
    string_stability entry."""
    path = os.path.join(folder, "summary.json")
    summary = read_json(path)
    for team in summary.get("string_stability") or []:
        if isinstance(team, dict) and team.get("chain_like"):
            return summary, team
    raise InputError("%s: no chain-like team in string_stability" % path)
