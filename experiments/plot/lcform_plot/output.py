"""Figure format and saving: every figure goes through save()."""

import os

import matplotlib.pyplot as plt

DPI = 150
FORMATS = ("png", "pdf", "svg")   # --format of every figure script


def save(fig, out_dir, fname, fmt="png", written=None, dpi=DPI, tight=False):
    """Save fig as fname with the format's extension (paths.png -> paths.svg
    for fmt svg), close it and note the path in `written`. tight: cropped to
    what is drawn (a legend outside the axes included)."""
    path = os.path.join(out_dir, os.path.splitext(fname)[0] + "." + fmt)
    fig.savefig(path, dpi=dpi, format=fmt, **(dict(bbox_inches="tight", pad_inches=0.1) if tight else {}))
    plt.close(fig)
    if written is not None:
        written.append(path)
    return path


def colour_cycle():
    """matplotlib's default colour cycle (robots, in their order)."""
    return plt.rcParams["axes.prop_cycle"].by_key()["color"]
