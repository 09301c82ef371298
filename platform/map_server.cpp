// ROS map_server map loading. The YAML is parsed by yaml-cpp (any YAML that map files use:
// block or flow lists, comments, quoted paths); this file checks the map_server keys.
//
// Per-pixel rules (nav2 map_io.cpp loadMapFromFile, which keeps ROS1 map_server's behaviour):
//   v = grey value; colour images: (R + G + B) / 3 in double precision; in trinary mode an
//       image with alpha also averages the alpha in: (R + G + B + A) / 4 (grey + alpha:
//       (3 g + A) / 4), "to preserve existing behavior", as nav2 does
//   p = (255 - v) / 255, or v / 255 when negate is 1
//   trinary (default): p > occupied_thresh -> 100, p < free_thresh -> 0, else 255 (unknown)
//   scale: alpha < 255 -> unknown; else as trinary at both ends and
//          round(99 (p - free) / (occ - free)) in between, so 0..99 (SOURCES.md's rule; nav2
//          multiplies by 100, ROS1 uses 1 + 98 ratio)
//   raw:   round(v), ignoring negate and alpha. nav2 turns anything outside 0..100 into
//          unknown; adit keeps 255 as unknown but rejects 101..254 with an error naming the
//          pixel rather than hiding bad data.
#include "platform/map_server.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "platform/file_bytes.h"
#include "platform/image_io.h"
#include "platform/printable.h"

namespace adit {
namespace {

enum class MapMode { kTrinary, kScale, kRaw };

struct YamlFields {
  std::string image;
  double resolution = 0.0;
  double origin[3] = {0.0, 0.0, 0.0};
  int negate = 0;
  double occupied_thresh = 0.0;
  double free_thresh = 0.0;
  MapMode mode = MapMode::kTrinary;
};

// The largest map_server YAML read: real ones are a few hundred bytes.
constexpr std::size_t kMaxYamlBytes = 1u << 20;

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// A finite number in plain decimal notation (no hex, no YAML .inf/.nan).
bool parse_double(const std::string& text, double* out) {
  const std::string s = trim(text);
  if (s.empty() || s.find_first_of("xXpP") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::string line_of(const YAML::Mark& mark) { return std::to_string(mark.line + 1); }

Expected<YamlFields> parse_yaml(const std::string& path) {
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  const std::string& text = *bytes;
  if (text.size() > kMaxYamlBytes) {
    return make_error(path + ": " + std::to_string(text.size()) + " bytes is too large for a map_server YAML (limit " +
                      std::to_string(kMaxYamlBytes) + ")");
  }
  if (text.find('\0') != std::string::npos) return make_error(path + ": NUL byte: not a YAML text file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return make_error(path + ":" + line_of(e.mark) + ": YAML: " + printable(e.msg));
  }
  if (!root.IsMap()) return make_error(path + ": expected a YAML mapping of map_server keys (image, resolution, ...)");

  YamlFields f;
  bool seen_image = false, seen_resolution = false, seen_origin = false, seen_negate = false,
       seen_occ = false, seen_free = false, seen_mode = false;
  try {
    for (const auto& item : root) {
      const YAML::Node& k = item.first;
      const YAML::Node& node = item.second;
      const std::string where = path + ":" + line_of(k.Mark()) + ": ";
      if (!k.IsScalar()) return make_error(where + "expected a plain key");
      const std::string key = k.Scalar();
      const std::string value = node.IsScalar() ? node.Scalar() : std::string();
      const std::string shown = printable(value);
      auto once = [&](bool* seen) -> bool {
        if (*seen) return false;
        *seen = true;
        return true;
      };
      bool known = true;
      bool* seen = key == "image"             ? &seen_image
                   : key == "resolution"      ? &seen_resolution
                   : key == "origin"          ? &seen_origin
                   : key == "negate"          ? &seen_negate
                   : key == "occupied_thresh" ? &seen_occ
                   : key == "free_thresh"     ? &seen_free
                   : key == "mode"            ? &seen_mode
                                              : (known = false, nullptr);
      if (!known) return make_error(where + "unknown key '" + printable(key) + "'");
      if (!once(seen)) return make_error(where + "duplicate key '" + key + "'");
      if (key != "origin" && !node.IsScalar()) return make_error(where + key + ": expected a single value");
      if (key == "image") {
        f.image = value;
        if (f.image.empty()) return make_error(where + "image: empty path");
      } else if (key == "resolution") {
        if (!parse_double(value, &f.resolution) || f.resolution <= 0.0) {
          return make_error(where + "resolution '" + shown + "' is not a positive number (metres per pixel)");
        }
      } else if (key == "origin") {
        if (!node.IsSequence()) return make_error(where + "origin is not a list [x, y, yaw]");
        if (node.size() != 3) return make_error(where + "origin does not have 3 numbers [x, y, yaw]");
        for (std::size_t i = 0; i < 3; ++i) {
          const YAML::Node& item_i = node[i];
          if (!item_i.IsScalar() || !parse_double(item_i.Scalar(), &f.origin[i])) {
            return make_error(where + "origin item '" +
                              printable(item_i.IsScalar() ? item_i.Scalar() : std::string("(a list)")) +
                              "' is not a number (item " + std::to_string(i + 1) + " of [x, y, yaw])");
          }
        }
        if (f.origin[2] != 0.0) {
          return make_error(where + "origin yaw " + printable(node[2].Scalar()) +
                            " is not supported (adit grids are axis-aligned; use 0)");
        }
      } else if (key == "negate") {
        if (value == "0" || value == "false" || value == "False") {
          f.negate = 0;
        } else if (value == "1" || value == "true" || value == "True") {
          f.negate = 1;
        } else {
          return make_error(where + "negate '" + shown + "' is not 0 or 1");
        }
      } else if (key == "occupied_thresh") {
        if (!parse_double(value, &f.occupied_thresh) || f.occupied_thresh < 0.0 || f.occupied_thresh > 1.0) {
          return make_error(where + "occupied_thresh '" + shown + "' is not a number in [0, 1]");
        }
      } else if (key == "free_thresh") {
        if (!parse_double(value, &f.free_thresh) || f.free_thresh < 0.0 || f.free_thresh > 1.0) {
          return make_error(where + "free_thresh '" + shown + "' is not a number in [0, 1]");
        }
      } else if (key == "mode") {
        if (value == "trinary") {
          f.mode = MapMode::kTrinary;
        } else if (value == "scale") {
          f.mode = MapMode::kScale;
        } else if (value == "raw") {
          f.mode = MapMode::kRaw;
        } else {
          return make_error(where + "mode '" + shown + "' is not trinary, scale or raw");
        }
      }
    }
  } catch (const YAML::Exception& e) {
    return make_error(path + ":" + line_of(e.mark) + ": YAML: " + printable(e.msg));
  }
  const char* missing = !seen_image ? "image"
                        : !seen_resolution ? "resolution"
                        : !seen_origin ? "origin"
                        : !seen_negate ? "negate"
                        : !seen_occ ? "occupied_thresh"
                        : !seen_free ? "free_thresh"
                        : nullptr;
  if (missing != nullptr) return make_error(path + ": missing required key '" + missing + "'");
  if (f.mode != MapMode::kRaw && !(f.free_thresh < f.occupied_thresh)) {
    return make_error(path + ": free_thresh " + std::to_string(f.free_thresh) +
                      " must be below occupied_thresh " + std::to_string(f.occupied_thresh));
  }
  return f;
}

std::string resolve_image_path(const std::string& yaml_path, const std::string& image) {
  if (!image.empty() && image[0] == '/') return image;
  const std::size_t slash = yaml_path.rfind('/');
  if (slash == std::string::npos) return image;
  return yaml_path.substr(0, slash + 1) + image;
}

}  // namespace

Expected<OccupancyMap2D> load_map_server(const std::string& yaml_path) {
  Expected<YamlFields> fields = parse_yaml(yaml_path);
  if (!fields) return fields.error();
  const YamlFields& f = *fields;
  const std::string image_path = resolve_image_path(yaml_path, f.image);
  // A device or FIFO named as the image could block or never end.
  struct stat st {};
  if (::stat(image_path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return make_error(yaml_path + ": image: " + printable(image_path) + " is not a regular file");
  }
  Expected<GrayImage> image = read_gray_image(image_path);
  if (!image) return make_error(yaml_path + ": image: " + image.error().message);

  OccupancyMap2D map;
  map.shape = GridShape{image->width, image->height, 1};
  map.resolution_m = f.resolution;
  map.origin_m = Eigen::Vector2d(f.origin[0], f.origin[1]);
  map.occupancy.resize(map.shape.voxels());
  const auto w = static_cast<std::size_t>(image->width);
  const auto h = static_cast<std::size_t>(image->height);
  const bool has_alpha = !image->alpha.empty();
  const bool has_colour = !image->rgb_sum.empty();
  for (std::size_t row = 0; row < h; ++row) {
    const std::size_t j = h - 1 - row;  // the grid's y grows upward from the bottom image row
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t px = row * w + i;
      // Sum of R, G and B (grey: 3 g), exact in double.
      double sum = has_colour ? static_cast<double>(image->rgb_sum[px]) : 3.0 * image->value[px];
      double channels = 3.0;
      uint8_t cell = 255;
      if (f.mode == MapMode::kRaw) {
        const long v = std::lround(sum / channels);
        if (v > 100 && v != 255) {
          return make_error(image_path + ": raw mode pixel (row " + std::to_string(row) + ", column " +
                            std::to_string(i) + ") has value " + std::to_string(v) +
                            "; raw maps must hold 0..100 or 255 (unknown)");
        }
        cell = static_cast<uint8_t>(v);
      } else {
        if (f.mode == MapMode::kTrinary && has_alpha) {
          sum += image->alpha[px];
          channels = 4.0;
        }
        const double v = sum / channels;
        const double p = f.negate ? v / 255.0 : (255.0 - v) / 255.0;
        if (f.mode == MapMode::kScale && has_alpha && image->alpha[px] < 255) {
          cell = 255;
        } else if (p > f.occupied_thresh) {
          cell = 100;
        } else if (p < f.free_thresh) {
          cell = 0;
        } else if (f.mode == MapMode::kScale) {
          cell = static_cast<uint8_t>(std::lround(99.0 * (p - f.free_thresh) / (f.occupied_thresh - f.free_thresh)));
        }
      }
      map.occupancy[j * w + i] = cell;
    }
  }
  return map;
}

}  // namespace adit
