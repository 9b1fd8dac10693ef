// Occupancy maps in the ROS map_server format (`world.map: FILE.yaml`):
// the cells an image says, and what lcform makes of them (docs/maps.md).
//
// The map file is YAML with the keys of ROS's map_server:
//   image: office.pgm          # PGM (binary P5) or PNG, relative to the YAML file
//   resolution: 0.05           # [m] side of a cell, > 0
//   origin: [x, y, yaw]        # [m, m, rad] pose of the image's lower-left corner
//   negate: 0                  # 1: white is occupied
//   occupied_thresh: 0.65      # p > this: occupied
//   free_thresh: 0.196         # p < this: free; in between: unknown
//   mode: trinary              # or scale (read the same: a cell is occupied or not); raw is refused
// p = (255 - v) / 255 for the mean v of a pixel's colour channels (alpha
// ignored), or v / 255 with negate: 1, as map_server computes it.
//
// What lcform makes of them:
// - blocked cells are the occupied ones AND the unknown ones (a formation
//   must not drive where the map does not know), and every cell outside the
//   image: a one-cell frame of blocked cells closes the image's border, so
//   the world ends where the map does;
// - boxes: the blocked cells (frame included) merged into rectangles,
//   greedily in scan order (from the lower-left cell, widest run along a row
//   first, then as many rows up as the whole run stays blocked); they become
//   obstacles of the world (box obstacles: FCL, OMPL validity, the limit
//   cycle's covering discs, the start and target checks);
// - a signed distance field for the potential field: at every cell centre,
//   res * (d - 1/2) with d the Euclidean distance in cells (exact transform,
//   Felzenszwalb and Huttenlocher 2012) from a free cell's centre to the
//   nearest blocked cell's centre, negated from a blocked cell's to the
//   nearest free one; between centres bilinear. It is within one cell (res)
//   of the exact distance to the blocked squares (tested against brute force).
// Units: metres, radians.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lcform/core/types.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

enum class MapCell : std::uint8_t { free = 0, occupied = 1, unknown = 2 };

/// The largest image lcform reads (cells); beyond it the map is refused.
inline constexpr long kMaxMapCells = 25'000'000;
/// The most boxes a map may make (a noisy map makes one per few cells).
inline constexpr std::size_t kMaxMapBoxes = 100'000;

struct OccupancyMap {
  std::string yaml_path;    // the map file, absolute
  std::string image_path;   // its image, absolute
  int width = 0;            // cells along the image's rows
  int height = 0;           // cells along its columns
  double resolution = 0.0;  // [m] side of a cell
  Pose origin;              // [m, m, rad] the image's lower-left corner and the map's yaw
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  /// Row-major from the BOTTOM row: cell (i, j), i from the left, j from the
  /// bottom, is cells[j * width + i] (image row height - 1 - j).
  std::vector<MapCell> cells;

  // Made by build_map_geometry:
  std::vector<Box> boxes;    // blocked cells (and the frame) as rectangles, world frame
  int field_width = 0;       // width + 2: the field's grid includes the frame
  int field_height = 0;
  std::vector<float> field;  // signed distance [m] at cell centres, frame included

  MapCell cell(int i, int j) const { return cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)]; }
  /// Occupied, unknown, or outside the image.
  bool blocked(int i, int j) const { return i < 0 || j < 0 || i >= width || j >= height || cell(i, j) != MapCell::free; }
  /// Centre of cell (i, j) in the world [m].
  Vec2 cell_center(int i, int j) const;
  /// The cell that holds world point p, as (i, j) (may lie outside the image).
  void cell_of(Vec2 p, int* i, int* j) const;
  /// The signed distance field at p [m] (negative in blocked cells; see above).
  double distance(Vec2 p) const;
};

/// Fills boxes and field from the cells (the reader calls it; tests and
/// benchmarks may build a map in memory and call it).
void build_map_geometry(OccupancyMap& map);

/// Reads a map file (and its image) and builds its geometry. Throws
/// ScenarioError naming the map file, the key and the reason.
OccupancyMap load_map_file(const std::string& yaml_path);

/// The cells as an 8-bit grey image, top row first (map_saver's values:
/// free 254, occupied 0, unknown 205): what lcform wrote as map.png.
std::vector<std::uint8_t> map_image(const OccupancyMap& map);

}  // namespace lcform
