#!/usr/bin/env python3
"""A comparison read into pandas, with a plot: the smoke suite (three
methods on four families, two seeds each) through lcform.compare, its
results table as a DataFrame, success rates and path lengths per method
and family, and a box plot of the maximum formation error.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/compare_pandas.py [OUT_DIR]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import lcform  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python_compare")
    out.mkdir(parents=True, exist_ok=True)
    comparison = lcform.compare(ROOT / "experiments" / "suites" / "smoke.yaml", jobs=2,
                                progress=lambda done, total: print(f"\r{done}/{total} episodes", end="", flush=True))
    print()
    df = comparison.to_pandas()
    df["success"] = df["status"] == "reached"
    table = df.groupby(["family", "method"]).agg(success=("success", "mean"), path_m=("path_length_m", "median"),
                                                 max_formation_error_mm=("max_formation_error_mm", "median"))
    print(table.to_string(float_format=lambda v: f"{v:.3f}"))
    ax = df.boxplot(column="max_formation_error_mm", by="method", figsize=(6, 4))
    ax.set_yscale("log")
    ax.set_ylabel("max formation error after settling [mm]")
    ax.figure.suptitle("")
    ax.figure.savefig(out / "formation_error_by_method.png", dpi=120, bbox_inches="tight")
    plt.close("all")
    print(f"plot in {out}/formation_error_by_method.png")


if __name__ == "__main__":
    main()
