// An occupancy map's geometry: cell frames, the greedy box merge and the
// signed distance field (the rules are in occupancy_map.hpp).
#include "lcform/core/occupancy_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcform {

namespace {

constexpr float kFar = 1e20f;  // "no site" in the distance transform [cells^2]

// Felzenszwalb-Huttenlocher 1D squared distance transform of f (length n,
// stride `stride`) in place: f(p) <- min_q (p - q)^2 + f(q), the lower
// envelope of the parabolas rooted at the finite entries. d, v, z: scratch.
void distance_transform_1d(float* f, int n, std::size_t stride, std::vector<double>& d, std::vector<int>& v,
                           std::vector<double>& z) {
  d.resize(static_cast<std::size_t>(n));
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  auto value = [&](int q) { return static_cast<double>(f[static_cast<std::size_t>(q) * stride]); };
  // Where the parabolas rooted at r < q intersect.
  auto intersect = [&](int q, int r) {
    return ((value(q) + static_cast<double>(q) * q) - (value(r) + static_cast<double>(r) * r)) / (2.0 * (q - r));
  };
  int k = -1;  // index of the rightmost parabola of the envelope
  for (int q = 0; q < n; ++q) {
    if (!(value(q) < kFar)) continue;
    double crossing = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      crossing = intersect(q, v[static_cast<std::size_t>(k)]);
      if (crossing > z[static_cast<std::size_t>(k)]) break;
      --k;
      crossing = -std::numeric_limits<double>::infinity();
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = crossing;
    z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) return;  // no finite entry on this line: all stay far
  int j = 0;
  for (int p = 0; p < n; ++p) {
    while (z[static_cast<std::size_t>(j) + 1] < p) ++j;
    const int q = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(p)] = static_cast<double>(p - q) * (p - q) + value(q);
  }
  for (int p = 0; p < n; ++p) f[static_cast<std::size_t>(p) * stride] = static_cast<float>(d[static_cast<std::size_t>(p)]);
}

// Squared distance [cells^2] from every cell of the w x h grid to the nearest
// cell where `site` holds (0 there).
template <class Site>
std::vector<float> squared_distance_to(int w, int h, Site site) {
  std::vector<float> f(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int b = 0; b < h; ++b)
    for (int a = 0; a < w; ++a) f[static_cast<std::size_t>(b) * static_cast<std::size_t>(w) + static_cast<std::size_t>(a)] = site(a, b) ? 0.0f : kFar;
  std::vector<double> d, z;
  std::vector<int> v;
  for (int a = 0; a < w; ++a) distance_transform_1d(f.data() + a, h, static_cast<std::size_t>(w), d, v, z);
  for (int b = 0; b < h; ++b) distance_transform_1d(f.data() + static_cast<std::size_t>(b) * static_cast<std::size_t>(w), w, 1, d, v, z);
  return f;
}

}  // namespace

Vec2 OccupancyMap::cell_center(int i, int j) const {
  const double lx = (i + 0.5) * resolution, ly = (j + 0.5) * resolution;
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  return {origin.x + c * lx - s * ly, origin.y + s * lx + c * ly};
}

void OccupancyMap::cell_of(Vec2 p, int* i, int* j) const {
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  const double dx = p.x - origin.x, dy = p.y - origin.y;
  *i = static_cast<int>(std::floor((c * dx + s * dy) / resolution));
  *j = static_cast<int>(std::floor((-s * dx + c * dy) / resolution));
}

double OccupancyMap::distance(Vec2 p) const {
  if (field.empty()) return std::numeric_limits<double>::infinity();
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  const double dx = p.x - origin.x, dy = p.y - origin.y;
  // Continuous index of the field's grid, whose node (a, b) is the centre of
  // cell (a - 1, b - 1): u = x / res - 1/2 + 1.
  const double u = (c * dx + s * dy) / resolution + 0.5;
  const double v = (-s * dx + c * dy) / resolution + 0.5;
  const double cu = std::clamp(u, 0.0, static_cast<double>(field_width - 1));
  const double cv = std::clamp(v, 0.0, static_cast<double>(field_height - 1));
  // Beyond the frame: deeper inside the blocked outside.
  const double beyond = std::hypot(u - cu, v - cv) * resolution;
  const int a = std::min(static_cast<int>(cu), field_width - 2);
  const int b = std::min(static_cast<int>(cv), field_height - 2);
  const double tu = cu - a, tv = cv - b;
  const std::size_t w = static_cast<std::size_t>(field_width);
  const std::size_t k = static_cast<std::size_t>(b) * w + static_cast<std::size_t>(a);
  const double f00 = field[k], f10 = field[k + 1], f01 = field[k + w], f11 = field[k + w + 1];
  const double value = (1.0 - tv) * ((1.0 - tu) * f00 + tu * f10) + tv * ((1.0 - tu) * f01 + tu * f11);
  return value - beyond;
}

void build_map_geometry(OccupancyMap& map) {
  map.boxes.clear();
  map.field.clear();
  const int w = map.width + 2, h = map.height + 2;  // with the frame
  map.field_width = w;
  map.field_height = h;
  auto blocked = [&map](int a, int b) { return map.blocked(a - 1, b - 1); };

  // Greedy rectangles over the blocked cells of the framed grid.
  std::vector<char> used(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  auto at = [w](int a, int b) { return static_cast<std::size_t>(b) * static_cast<std::size_t>(w) + static_cast<std::size_t>(a); };
  const double c = std::cos(map.origin.theta), s = std::sin(map.origin.theta), res = map.resolution;
  for (int b = 0; b < h; ++b) {
    for (int a = 0; a < w; ++a) {
      if (used[at(a, b)] || !blocked(a, b)) continue;
      int a1 = a;
      while (a1 + 1 < w && !used[at(a1 + 1, b)] && blocked(a1 + 1, b)) ++a1;
      int b1 = b;
      for (bool grow = true; grow && b1 + 1 < h;) {
        for (int x = a; x <= a1 && grow; ++x) grow = !used[at(x, b1 + 1)] && blocked(x, b1 + 1);
        if (grow) ++b1;
      }
      for (int y = b; y <= b1; ++y)
        for (int x = a; x <= a1; ++x) used[at(x, y)] = 1;
      // Framed cell a is image cell a - 1, spanning [a - 1, a] res along the map's x.
      const double lx = 0.5 * ((a - 1) + a1) * res, ly = 0.5 * ((b - 1) + b1) * res;
      map.boxes.push_back({{map.origin.x + c * lx - s * ly, map.origin.y + s * lx + c * ly},
                           {(a1 - a + 1) * res, (b1 - b + 1) * res},
                           map.origin.theta});
      if (map.boxes.size() > kMaxMapBoxes) {
        map.boxes.clear();  // refused by the reader: too fragmented
        return;
      }
    }
  }

  // The signed distance field at the framed grid's cell centres.
  std::vector<float> to_blocked = squared_distance_to(w, h, blocked);
  const std::vector<float> to_free = squared_distance_to(w, h, [&](int a, int b) { return !blocked(a, b); });
  for (int b = 0; b < h; ++b) {
    for (int a = 0; a < w; ++a) {
      float& f = to_blocked[at(a, b)];
      f = blocked(a, b) ? static_cast<float>(-(std::sqrt(static_cast<double>(to_free[at(a, b)])) - 0.5) * res)
                        : static_cast<float>((std::sqrt(static_cast<double>(f)) - 0.5) * res);
    }
  }
  map.field = std::move(to_blocked);
}

std::vector<std::uint8_t> map_image(const OccupancyMap& map) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height));
  for (int r = 0; r < map.height; ++r) {
    const int j = map.height - 1 - r;
    for (int i = 0; i < map.width; ++i) {
      const MapCell cell = map.cell(i, j);
      pixels[static_cast<std::size_t>(r) * static_cast<std::size_t>(map.width) + static_cast<std::size_t>(i)] =
          cell == MapCell::free ? 254 : cell == MapCell::occupied ? 0 : 205;
    }
  }
  return pixels;
}

}  // namespace lcform
