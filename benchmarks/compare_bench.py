#!/usr/bin/env python3
"""Compares two benchmark JSON files (benchmarks/run_all.sh) and flags regressions.

    benchmarks/compare_bench.py BASE.json NEW.json [--threshold 0.10] [--metric real_time]

For every benchmark in both files it prints the base and new figure and their
change. A benchmark regresses when its time grows by more than the threshold
(a fraction; 0.10 = 10 %); counters that must not grow at all (allocs_per_step)
regress on any increase; `ratio` (framework / hand-written step) regresses
like a time. Exit status: 0 none regressed, 1 some did, 2 bad input.
Only the Python standard library is used.
"""
import argparse
import json
import sys

# Counters compared as well as the time: name -> (higher is worse, tolerance as a fraction or None for exact).
COUNTERS = {
    "allocs_per_step": (True, None),
    "ratio": (True, "threshold"),
    "robot_step_ns": (True, "threshold"),
    "speedup": (False, "threshold"),
}


def load(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"compare_bench: cannot read {path}: {e}")
    out = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"]) if b.get("run_type") == "aggregate" else b["name"]
        out[name] = b
    return data.get("context", {}), out


def to_ns(b, metric):
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    return float(b[metric]) * scale


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("base")
    ap.add_argument("new")
    ap.add_argument("--threshold", type=float, default=0.10, help="allowed growth of a time, as a fraction (0.10)")
    ap.add_argument("--metric", default="real_time", choices=["real_time", "cpu_time"])
    ap.add_argument("--filter", default="", help="only benchmarks whose name contains this")
    args = ap.parse_args()
    base_ctx, base = load(args.base)
    new_ctx, new = load(args.new)
    if base_ctx.get("host_name") != new_ctx.get("host_name"):
        print(f"note: different machines ({base_ctx.get('host_name')} vs {new_ctx.get('host_name')})")
    regressions = []
    print(f"{'benchmark':60s} {'base':>12s} {'new':>12s} {'change':>8s}")
    for name in sorted(set(base) & set(new)):
        if args.filter not in name:
            continue
        b, n = base[name], new[name]
        if args.metric in b and args.metric in n:
            tb, tn = to_ns(b, args.metric), to_ns(n, args.metric)
            change = (tn - tb) / tb if tb > 0 else 0.0
            flag = change > args.threshold
            print(f"{name:60s} {tb:10.1f}ns {tn:10.1f}ns {100 * change:+7.1f}%{'  REGRESSION' if flag else ''}")
            if flag:
                regressions.append(f"{name}: time {100 * change:+.1f}%")
        for counter, (higher_worse, tol) in COUNTERS.items():
            if counter not in b or counter not in n:
                continue
            cb, cn = float(b[counter]), float(n[counter])
            worse = (cn - cb) if higher_worse else (cb - cn)
            limit = 0.0 if tol is None else args.threshold * abs(cb)
            flag = worse > limit + 1e-12
            print(f"  {counter:58s} {cb:12.4g} {cn:12.4g}{'  REGRESSION' if flag else ''}")
            if flag:
                regressions.append(f"{name}: {counter} {cb:.4g} -> {cn:.4g}")
    missing = sorted(set(base) - set(new))
    if missing:
        print(f"note: {len(missing)} benchmark(s) only in the base file: {', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}")
    if regressions:
        print(f"\n{len(regressions)} regression(s) over {100 * args.threshold:.0f}%:")
        for r in regressions:
            print("  " + r)
        return 1
    print("\nno regressions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
