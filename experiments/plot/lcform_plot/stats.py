"""The statistics figures of an `lcform compare` folder (results.csv):
success rates with their Wilson 95% intervals and box plots of the
episodes' metrics, each box with its n."""

import math

import numpy as np
import matplotlib.pyplot as plt

from .output import save
from .readers import number

Z95 = 1.959963984540054


def valid(rows):
    """The episodes with a possible world (world_invalid ones are in no denominator)."""
    return [r for r in rows if r["status"] != "world_invalid"]


def ordered(values):
    """Unique values in first-seen order (the suite's order)."""
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def wilson(k, n):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    z2 = Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def colours(methods):
    cmap = plt.get_cmap("tab10")
    return {m: cmap(i % 10) for i, m in enumerate(methods)}


def plot_success(rows, methods, families, out, fmt):
    colour = colours(methods)
    fig, ax = plt.subplots(figsize=(1.8 + 1.4 * len(families), 4))
    width = 0.8 / len(methods)
    x = np.arange(len(families))
    for i, m in enumerate(methods):
        rates, low, high = [], [], []
        for fam in families:
            cell = [r for r in valid(rows) if r["method"] == m and r["family"] == fam]
            k = sum(1 for r in cell if r["reached"] == "1")
            n = len(cell)
            lo, hi = wilson(k, n)
            rate = k / n if n else 0.0  # no possible world: an empty bar
            rates.append(rate)
            # Rounding may put the rate a hair outside its interval.
            low.append(max(0.0, rate - lo) if n else 0.0)
            high.append(max(0.0, hi - rate) if n else 0.0)
        ax.bar(x + (i - (len(methods) - 1) / 2) * width, rates, width, yerr=[low, high], capsize=3,
               color=colour[m], label=m)
    ax.set_xticks(x)
    ax.set_xticklabels(families)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (Wilson 95% interval)")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out, "success_rates.png", fmt)


def plot_box(rows, methods, families, column, reached_only, ylabel, name, out, fmt):
    colour = colours(methods)
    fig, ax = plt.subplots(figsize=(1.8 + 1.4 * len(families), 4.3))
    width = 0.8 / len(methods)
    label_size = max(5.0, min(8.0, 40.0 / (len(methods) * len(families))))
    for i, m in enumerate(methods):
        data, positions, counts = [], [], []
        for j, fam in enumerate(families):
            vals = [number(r[column]) for r in valid(rows) if r["method"] == m and r["family"] == fam
                    and (r["reached"] == "1" or not reached_only)]
            vals = [v for v in vals if math.isfinite(v)]
            pos = j + (i - (len(methods) - 1) / 2) * width
            counts.append((pos, len(vals)))
            if vals:
                data.append(vals)
                positions.append(pos)
        if data:
            bp = ax.boxplot(data, positions=positions, widths=width * 0.85, patch_artist=True,
                            manage_ticks=False, flierprops={"markersize": 3})
            for patch in bp["boxes"]:
                patch.set_facecolor(colour[m])
                patch.set_alpha(0.6)
        # n under every box, rotated so that neighbours never overprint.
        for pos, n in counts:
            ax.text(pos, 0.01, "n=%d" % n, transform=ax.get_xaxis_transform(), rotation=90,
                    ha="center", va="bottom", fontsize=label_size, color="0.25")
        ax.plot([], [], color=colour[m], linewidth=6, alpha=0.6, label=m)
    ax.set_xticks(range(len(families)))
    ax.set_xticklabels(families)
    ax.set_xlim(-0.5, len(families) - 0.5)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo - 0.12 * (hi - lo), hi)  # room for the n labels
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    save(fig, out, name, fmt)
