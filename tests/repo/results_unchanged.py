#!/usr/bin/env python3
"""Checks that lcform's shipped examples give the results recorded before a change.

Every scenario under experiments/scenarios/ is run (`lcform run`) and its
trajectory hash (summary.json, provenance.trajectory_hash) compared with the
recorded one; with --suites, every suite under experiments/suites/ is run too
(`lcform compare`) and each row of its results.csv compared, the columns that
time the machine aside (planning_time_s and the step and wall times). A change
that must not move any result (a refactoring, a speed-up) passes this check
unchanged; one that moves results on purpose records new values (--record) and
says why in its commit.

  tests/repo/results_unchanged.py [--lcform build/lcform] [--suites] [--jobs 2]
  tests/repo/results_unchanged.py --record [--suites]     # write the values anew

Exit status: 0 all the same, 1 something differs (each difference printed),
2 bad use (no lcform program, a command that failed: exit 1 or 2).
"""
import argparse
import csv
import hashlib
import json
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
RECORD = pathlib.Path(__file__).resolve().with_name("results_recorded.json")
# Columns of results.csv that measure the machine, not the run.
TIMING_COLUMNS = {"planning_time_s", "mean_step_time_s", "p99_step_time_s", "max_step_time_s", "wall_time_s"}


def run(command):
    """Runs one lcform command; 3 (a run that ended otherwise than reached) is a result, not a failure."""
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode not in (0, 3):
        print(f"error: {' '.join(command)} exited {done.returncode}:\n{done.stderr}", file=sys.stderr)
        sys.exit(2)


def scenario_hashes(lcform, scratch):
    out = {}
    for scenario in sorted((ROOT / "experiments" / "scenarios").glob("*.yaml")):
        folder = scratch / "scenarios" / scenario.stem
        run([lcform, "run", str(scenario), "--no-plots", "--quiet", "--out", str(folder)])
        summary = json.loads((folder / "summary.json").read_text())
        out[scenario.name] = summary["provenance"]["trajectory_hash"]
    return out


def suite_rows(lcform, scratch, jobs):
    out = {}
    for suite in sorted((ROOT / "experiments" / "suites").glob("*.yaml")):
        folder = scratch / "suites" / suite.stem
        run([lcform, "compare", str(suite), "--no-plots", "--quiet", "--jobs", str(jobs), "--out", str(folder)])
        rows = {}
        with open(folder / "results.csv", newline="") as f:
            for row in csv.DictReader(f):
                key = f"{row['method']}/{row['family']}/{row['seed_index']}"
                kept = "\x1f".join(f"{k}={v}" for k, v in row.items() if k not in TIMING_COLUMNS)
                rows[key] = hashlib.sha256(kept.encode()).hexdigest()[:16]
        out[suite.name] = rows
    return out


def compare(kind, recorded, measured):
    differences = 0
    for name in sorted(set(recorded) | set(measured)):
        if name not in measured:
            print(f"{kind} {name}: recorded, not measured (removed?)")
            differences += 1
        elif name not in recorded:
            print(f"{kind} {name}: measured, not recorded (new: --record)")
            differences += 1
        elif isinstance(measured[name], dict):
            changed = [k for k in sorted(set(recorded[name]) | set(measured[name]))
                       if recorded[name].get(k) != measured[name].get(k)]
            if changed:
                print(f"{kind} {name}: {len(changed)} of {len(recorded[name])} rows differ, e.g. {', '.join(changed[:5])}")
                differences += 1
        elif recorded[name] != measured[name]:
            print(f"{kind} {name}: trajectory hash {measured[name]}, recorded {recorded[name]}")
            differences += 1
    return differences


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lcform", default=str(ROOT / "build" / "lcform"), help="the lcform program")
    parser.add_argument("--suites", action="store_true", help="run the shipped suites too (minutes)")
    parser.add_argument("--jobs", type=int, default=2, help="compare's --jobs (results do not depend on it)")
    parser.add_argument("--record", action="store_true", help=f"write the values measured to {RECORD.name}")
    args = parser.parse_args()
    if not pathlib.Path(args.lcform).is_file():
        print(f"error: no lcform program at {args.lcform} (--lcform)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="lcform-results-") as scratch:
        scratch = pathlib.Path(scratch)
        measured = {"scenarios": scenario_hashes(args.lcform, scratch)}
        if args.suites:
            measured["suites"] = suite_rows(args.lcform, scratch, args.jobs)
    recorded = json.loads(RECORD.read_text()) if RECORD.exists() else {}
    if args.record:
        recorded.update(measured)
        RECORD.write_text(json.dumps(recorded, indent=1, sort_keys=True) + "\n")
        print(f"recorded {len(measured['scenarios'])} scenarios"
              + (f" and {len(measured['suites'])} suites" if args.suites else "") + f" in {RECORD}")
        return 0
    differences = 0
    for kind in measured:
        if kind not in recorded:
            print(f"error: nothing recorded for {kind} in {RECORD} (--record)", file=sys.stderr)
            return 2
        differences += compare(kind[:-1], recorded[kind], measured[kind])
    count = sum(len(v) for v in measured.values())
    print(f"{count} results checked, {differences} differ")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
