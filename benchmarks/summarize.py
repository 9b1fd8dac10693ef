#!/usr/bin/env python3
"""Merges lcform_bench's JSON with the compare/tune wall times, adds the fitted
growth exponents and the parallel speed-ups, writes one JSON file and prints
the table of benchmarks/README.md.

    summarize.py BENCH.json THROUGHPUT.txt OUT.json

Standard library only. Fits: least squares of log(time per step) on log(N)
or log(M) over the benchmark's arguments; the exponent of the time per
robot-step is that minus 1.
"""
import json
import math
import sys
from collections import defaultdict


def median_runs(data):
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") != "median":
                continue
            runs[b["run_name"]] = b
        else:
            runs.setdefault(b["name"], b)
    return runs


def ns(b, key="real_time"):
    return float(b[key]) * {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]


def fit(points):
    xs = [math.log(x) for x, _ in points]
    ys = [math.log(y) for _, y in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def main():
    bench_path, throughput_path, out_path = sys.argv[1:4]
    with open(bench_path) as f:
        data = json.load(f)
    runs = median_runs(data)
    extra = []

    # Growth exponents of the time per step.
    families = defaultdict(list)
    for name, b in runs.items():
        if name.startswith(("BM_Formation_", "BM_Obstacles")) and "/" in name:
            family, arg = name.split("/", 1)
            families[family].append((int(arg.split("/")[0]), ns(b)))
    fits = {}
    for family, pts in sorted(families.items()):
        pts.sort()
        whole = fit(pts)
        large = fit([p for p in pts if p[0] >= 100]) if sum(1 for p in pts if p[0] >= 100) >= 2 else float("nan")
        fits[family] = (whole, large)
        extra.append({"name": f"Fit_{family}", "run_name": f"Fit_{family}", "run_type": "derived",
                      "exponent": whole, "exponent_from_100": large, "points": pts})

    # compare / tune throughput.
    times = defaultdict(list)
    try:
        with open(throughput_path) as f:
            for line in f:
                what, jobs, secs = line.split()
                times[(what, int(jobs))].append(float(secs))
    except FileNotFoundError:
        pass
    speedups = {}
    for what in ("compare", "tune"):
        best = {j: min(times[(what, j)]) for j in (1, 2) if times[(what, j)]}
        for j, t in best.items():
            extra.append({"name": f"Throughput_{what}/jobs:{j}", "run_name": f"Throughput_{what}/jobs:{j}",
                          "run_type": "iteration", "real_time": t, "cpu_time": t, "time_unit": "s",
                          "all": times[(what, j)]})
        if 1 in best and 2 in best:
            speedups[what] = best[1] / best[2]
            extra.append({"name": f"Throughput_{what}/speedup", "run_name": f"Throughput_{what}/speedup",
                          "run_type": "derived", "speedup": speedups[what]})
    data["benchmarks"].extend(extra)
    with open(out_path, "w") as f:
        json.dump(data, f, indent=1)

    # The README's table.
    ctx = data.get("context", {})
    print(f"\nmachine: {ctx.get('host_name')}, {ctx.get('num_cpus')} x {ctx.get('mhz_per_cpu')} MHz, "
          f"load {ctx.get('load_avg')}, {ctx.get('date')}\n")
    print("| benchmark | time | counters |\n|---|---|---|")
    for name, b in runs.items():
        counters = {k: v for k, v in b.items() if k in ("allocs_per_step", "ratio", "framework_ns", "handwritten_ns",
                                                         "robot_step_ns", "steps_per_s", "x_real_time", "restarts")}
        shown = ", ".join(f"{k} {v:.4g}" for k, v in counters.items())
        print(f"| {name} | {ns(b) / 1e3:.3f} us | {shown} |")
    for family, (whole, large) in fits.items():
        print(f"| fit {family} | exponent {whole:.3f} (from 100: {large:.3f}) | per robot-step / per step |")
    for what, s in speedups.items():
        t1 = min(times[(what, 1)])
        t2 = min(times[(what, 2)])
        print(f"| {what} 1 vs 2 threads | {t1:.2f} s vs {t2:.2f} s | speed-up {s:.2f} |")
    print(f"\nwrote {out_path}")


if __name__ == "__main__":
    main()
