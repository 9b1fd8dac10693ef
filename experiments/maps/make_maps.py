#!/usr/bin/python3
"""Draws the project's two occupancy maps in the ROS map_server format.

    /usr/bin/python3 experiments/maps/make_maps.py [OUT_DIR]   (default: this folder)

office.pgm + office.yaml      an office floor, 24 x 16 m at 0.05 m/cell (480 x 320)
warehouse.png + warehouse.yaml a warehouse aisle layout, 30 x 20 m at 0.05 m/cell (600 x 400)

Pixel values are map_saver's: free 254, occupied 0, unknown 205. Everything
is drawn from fixed numbers (no randomness), and both files are written by
hand (binary PGM, and an 8-bit grey PNG through zlib) so that the bytes do
not depend on an imaging library's version: running the script again gives
the same files.
"""
import os
import struct
import sys
import zlib

import numpy as np

FREE, OCCUPIED, UNKNOWN = 254, 0, 205
RES = 0.05  # [m] per cell


class Floor:
    """A map in metres: x to the right, y up, origin at the lower-left corner."""

    def __init__(self, width_m, height_m):
        self.w = int(round(width_m / RES))
        self.h = int(round(height_m / RES))
        self.cells = np.full((self.h, self.w), FREE, dtype=np.uint8)  # [row from the bottom, column]

    def _span(self, lo, hi, n):
        a = max(0, int(round(lo / RES)))
        b = min(n, int(round(hi / RES)))
        return a, b

    def box(self, x0, y0, x1, y1, value=OCCUPIED):
        i0, i1 = self._span(x0, x1, self.w)
        j0, j1 = self._span(y0, y1, self.h)
        self.cells[j0:j1, i0:i1] = value

    def disc(self, cx, cy, r, value=OCCUPIED):
        j, i = np.mgrid[0:self.h, 0:self.w]
        x, y = (i + 0.5) * RES, (j + 0.5) * RES
        self.cells[(x - cx) ** 2 + (y - cy) ** 2 <= r * r] = value

    def wall_x(self, y, x0, x1, t=0.15, doors=()):
        """A wall along x at height y from x0 to x1, with door gaps (centre, width)."""
        cuts = sorted((c - w / 2, c + w / 2) for c, w in doors)
        start = x0
        for a, b in cuts:
            self.box(start, y - t / 2, a, y + t / 2)
            start = b
        self.box(start, y - t / 2, x1, y + t / 2)

    def wall_y(self, x, y0, y1, t=0.15, doors=()):
        cuts = sorted((c - w / 2, c + w / 2) for c, w in doors)
        start = y0
        for a, b in cuts:
            self.box(x - t / 2, start, x + t / 2, a)
            start = b
        self.box(x - t / 2, start, x + t / 2, y1)

    def image(self):
        return self.cells[::-1, :]  # top row first


def office():
    f = Floor(24.0, 16.0)
    t = 0.2
    # Outer walls.
    f.box(0, 0, 24, t)
    f.box(0, 16 - t, 24, 16)
    f.box(0, 0, t, 16)
    f.box(24 - t, 0, 24, 16)
    # A corridor along x between y = 6.5 and 9.5, rooms above and below; doors 1.2 m.
    f.wall_x(6.5, 0, 24, doors=[(3.0, 1.2), (9.0, 1.2), (15.0, 1.2), (21.0, 1.2)])
    f.wall_x(9.5, 0, 24, doors=[(3.0, 1.2), (10.5, 1.2), (16.5, 1.2), (21.0, 1.2)])
    for x in (6.0, 12.0, 18.0):
        f.wall_y(x, 0, 6.5)
    for x in (7.5, 13.5):
        f.wall_y(x, 9.5, 16)
    # Desks (0.8 x 1.6 m) in the lower rooms, a meeting table and columns.
    for x0 in (1.2, 7.2, 13.2):
        f.box(x0, 1.5, x0 + 1.6, 2.3)
        f.box(x0 + 2.6, 1.5, x0 + 4.2, 2.3)
        f.box(x0, 4.0, x0 + 1.6, 4.8)
    f.box(19.5, 1.0, 20.3, 4.5)                       # a long bench in the last lower room
    f.disc(4.0, 12.5, 1.0)                            # the round meeting table
    f.box(9.5, 11.5, 11.5, 13.5)                      # a square table
    f.box(15.5, 11.0, 21.5, 11.8)                     # a row of cabinets
    for x in (6.0, 12.0, 18.0):                       # corridor columns
        f.box(x - 0.2, 7.8, x + 0.2, 8.2)
    # A storage room the robot never mapped: unknown cells (blocked for lcform).
    f.box(21.6, 13.0, 23.8, 15.8, UNKNOWN)
    return f


def warehouse():
    f = Floor(30.0, 20.0)
    t = 0.3
    f.box(0, 0, 30, t)
    f.box(0, 20 - t, 30, 20)
    f.box(0, 0, t, 20)
    f.box(30 - t, 0, 30, 20)
    # Rack rows along y: 1.0 m deep, aisles 2.6 m, two blocks with a 3 m cross aisle.
    x = 3.0
    while x + 1.0 < 24.0:
        f.box(x, 2.5, x + 1.0, 9.0)
        f.box(x, 12.0, x + 1.0, 17.5)
        x += 3.6
    # Columns of the hall in the cross aisle and the dock area.
    for cx in (6.3, 13.5, 20.7):
        f.box(cx - 0.2, 10.3, cx + 0.2, 10.7)
    for cy in (4.0, 10.0, 16.0):
        f.box(26.8, cy - 0.2, 27.2, cy + 0.2)
    # Pallets waiting at the dock (x > 25), and a charging station.
    f.box(28.0, 6.0, 29.2, 7.2)
    f.box(28.0, 12.5, 29.2, 13.7)
    f.box(1.0, 18.5, 2.5, 19.5)
    return f


def write_pgm(path, image):
    h, w = image.shape
    with open(path, "wb") as out:
        out.write(b"P5\n%d %d\n255\n" % (w, h))
        out.write(image.astype(np.uint8).tobytes())


def write_png(path, image):
    h, w = image.shape
    raw = b"".join(b"\x00" + image[r].astype(np.uint8).tobytes() for r in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n")
        out.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)))
        out.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        out.write(chunk(b"IEND", b""))


def write_yaml(path, image_name, description):
    with open(path, "w") as out:
        out.write("# %s\n# Made by experiments/maps/make_maps.py (ROS map_server format).\n" % description)
        out.write("image: %s\nresolution: %.2f\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n" % (image_name, RES))
        out.write("occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out_dir, exist_ok=True)
    write_pgm(os.path.join(out_dir, "office.pgm"), office().image())
    write_yaml(os.path.join(out_dir, "office.yaml"), "office.pgm",
               "An office floor, 24 x 16 m: a corridor, eight rooms with 1.2 m doors, desks, tables, columns, "
               "an unmapped storage room (unknown cells)")
    write_png(os.path.join(out_dir, "warehouse.png"), warehouse().image())
    write_yaml(os.path.join(out_dir, "warehouse.yaml"), "warehouse.png",
               "A warehouse, 30 x 20 m: two blocks of rack rows with 2.6 m aisles, a 3 m cross aisle, columns, a dock")


if __name__ == "__main__":
    main()
