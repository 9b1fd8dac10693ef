// The map file (ROS map_server's YAML) and its image, decoded with stb_image
// (Debian's libstb); the keys, the thresholds and the cell rules are in
// occupancy_map.hpp.
#include "occupancy_map_reader.hpp"

#include <stb_image.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "lcform/core/yaml_reader.hpp"

namespace lcform::detail {

namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxMapFileBytes = 1u << 20;        // the YAML
constexpr std::uintmax_t kMaxImageBytes = 512u << 20;        // the image file

/// Why `path` cannot be read as a file of at most `limit` bytes (empty: it can).
std::string file_problem(const fs::path& path, std::uintmax_t limit) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "no such file: " + path.string();
  if (!fs::is_regular_file(st)) return "not a regular file: " + path.string();
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return "cannot read " + path.string();
  if (size > limit) return path.string() + " is larger than " + std::to_string(limit >> 20) + " MiB";
  return {};
}

/// The image kinds map_server users have and stb reads: PNG and binary PGM
/// (P5; also P6 colour). Empty if the header is one, else what it is not.
std::string image_kind_problem(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  const std::streamsize n = in.gcount();
  const bool png = n >= 8 && std::string(magic, 8) == "\x89PNG\r\n\x1a\n";
  const bool pnm = n >= 2 && magic[0] == 'P' && (magic[1] == '5' || magic[1] == '6');
  if (png || pnm) return {};
  if (n >= 2 && magic[0] == 'P' && (magic[1] == '2' || magic[1] == '3'))
    return "an ASCII PGM/PPM (P2/P3): save it as binary PGM (P5) or PNG";
  return "not a PNG or binary PGM image";
}

}  // namespace

std::optional<OccupancyMap> read_map(const std::string& yaml_path, const std::string& context,
                                     std::vector<ScenarioIssue>* issues) {
  std::error_code ec;
  fs::path path = fs::absolute(fs::path(yaml_path), ec).lexically_normal();
  if (ec) path = fs::path(yaml_path);
  YamlReader r(path.string(), {});
  auto finish = [&]() -> std::optional<OccupancyMap> {
    for (ScenarioIssue& i : r.issues()) {
      i.reason += context;
      issues->push_back(std::move(i));
    }
    return std::nullopt;
  };
  if (const std::string why = file_problem(path, kMaxMapFileBytes); !why.empty()) {
    r.error("", ErrorKind::io, "cannot read the map file: " + why);
    return finish();
  }
  YAML::Node root;
  try {
    // The one YAML reader, strict as for every file (yaml_reader.hpp).
    root = parse_yaml(read_input_file(path.string(), kMaxMapFileBytes), path.string());
  } catch (const ScenarioError& e) {
    for (const ScenarioIssue& issue : e.issues()) r.issues().push_back(issue);
    return finish();
  } catch (const YAML::Exception& e) {
    r.error("", ErrorKind::syntax, "cannot read the map file as YAML: " + e.msg);
    return finish();
  }
  OccupancyMap map;
  map.yaml_path = path.string();
  try {
    if (!r.check_map(root, "", {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"}))
      return finish();
    std::optional<std::string> image;
    if (const YAML::Node n = root["image"]) {
      image = r.text(n, "image");
    } else {
      r.error("image", ErrorKind::missing_key, "required: the image file (PGM or PNG), relative to the map file", &root);
    }
    if (const auto v = r.required_number(root, "", "resolution", Range::positive())) map.resolution = *v;
    if (const YAML::Node n = root["origin"]) {
      if (const auto v = r.numbers(n, "origin", 3)) map.origin = {(*v)[0], (*v)[1], (*v)[2]};
    } else {
      r.error("origin", ErrorKind::missing_key, "required: [x, y, yaw] of the image's lower-left corner [m, m, rad]", &root);
    }
    if (const YAML::Node n = root["negate"]) {
      // map_server writes 0 or 1; true and false are read too.
      double as_number = 0.0;
      if (n.IsScalar() && YAML::convert<double>::decode(n, as_number) && (as_number == 0.0 || as_number == 1.0)) {
        map.negate = as_number == 1.0;
      } else if (const auto b = r.boolean(n, "negate")) {
        map.negate = *b;
      }
    }
    r.optional_number(root, "", "occupied_thresh", Range::closed(0.0, 1.0), &map.occupied_thresh);
    r.optional_number(root, "", "free_thresh", Range::closed(0.0, 1.0), &map.free_thresh);
    if (!(map.free_thresh < map.occupied_thresh))
      r.error("free_thresh", ErrorKind::out_of_range, "must be below occupied_thresh", &root);
    if (const YAML::Node n = root["mode"]) {
      if (const auto v = r.text(n, "mode")) {
        if (*v != "trinary" && *v != "scale")
          r.error("mode", ErrorKind::out_of_range,
                  "must be trinary or scale (read alike: a cell is free, occupied or unknown), got '" + *v + "'", &n);
      }
    }
    if (!r.ok() || !image) return finish();

    // The image, relative to the map file.
    const fs::path image_path = (path.parent_path() / fs::path(*image)).lexically_normal();
    map.image_path = image_path.string();
    const YAML::Node image_node = root["image"];
    if (const std::string why = file_problem(image_path, kMaxImageBytes); !why.empty()) {
      r.error("image", ErrorKind::io, "cannot read the image: " + why, &image_node);
      return finish();
    }
    if (const std::string why = image_kind_problem(image_path); !why.empty()) {
      r.error("image", ErrorKind::io, image_path.string() + " is " + why, &image_node);
      return finish();
    }
    int w = 0, h = 0, channels = 0;
    if (!stbi_info(image_path.c_str(), &w, &h, &channels)) {
      r.error("image", ErrorKind::io, image_path.string() + " is not a readable image (" + stbi_failure_reason() + ")",
              &image_node);
      return finish();
    }
    if (static_cast<long>(w) * static_cast<long>(h) > kMaxMapCells) {
      r.error("image", ErrorKind::out_of_range,
              "the image has " + std::to_string(w) + " x " + std::to_string(h) + " cells, more than " +
                  std::to_string(kMaxMapCells),
              &image_node);
      return finish();
    }
    std::unique_ptr<unsigned char, void (*)(void*)> pixels(stbi_load(image_path.c_str(), &w, &h, &channels, 0),
                                                           stbi_image_free);
    if (!pixels) {
      r.error("image", ErrorKind::io,
              image_path.string() + " cannot be decoded (" + std::string(stbi_failure_reason()) + ")", &image_node);
      return finish();
    }
    map.width = w;
    map.height = h;
    map.cells.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    // Mean of the colour channels (the last of 2 or 4 is alpha), as map_server.
    const int colours = channels == 2 || channels == 4 ? channels - 1 : channels;
    for (int row = 0; row < h; ++row) {
      const int j = h - 1 - row;
      const unsigned char* p = pixels.get() + static_cast<std::size_t>(row) * static_cast<std::size_t>(w) * static_cast<std::size_t>(channels);
      for (int i = 0; i < w; ++i, p += channels) {
        int sum = 0;
        for (int k = 0; k < colours; ++k) sum += p[k];
        const double v = static_cast<double>(sum) / colours;
        const double occupancy = map.negate ? v / 255.0 : (255.0 - v) / 255.0;
        map.cells[static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)] =
            occupancy > map.occupied_thresh ? MapCell::occupied
            : occupancy < map.free_thresh   ? MapCell::free
                                            : MapCell::unknown;
      }
    }
  } catch (const YAML::Exception& e) {
    r.error("", ErrorKind::wrong_type, "unexpected YAML structure: " + e.msg);
    return finish();
  }
  build_map_geometry(map);
  if (map.boxes.empty()) {
    r.error("image", ErrorKind::out_of_range,
            "the map is too fragmented: its blocked cells make more than " + std::to_string(kMaxMapBoxes) +
                " boxes (clean it or coarsen the resolution)",
            nullptr);
    return finish();
  }
  return map;
}

}  // namespace lcform::detail

namespace lcform {

OccupancyMap load_map_file(const std::string& yaml_path) {
  std::vector<ScenarioIssue> issues;
  std::optional<OccupancyMap> map = detail::read_map(yaml_path, "", &issues);
  if (!map) throw ScenarioError(issues);
  return std::move(*map);
}

}  // namespace lcform
