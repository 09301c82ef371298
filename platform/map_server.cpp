// ROS map_server map loading: a small reader for the flat YAML that map_server writes
// (one `key: value` a line, flow lists, comments, quoted strings), not a general YAML parser.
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

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "platform/image_io.h"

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

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// Removes a '#' comment that starts the line or follows whitespace, outside quotes.
std::string strip_comment(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return line.substr(0, i);
    }
  }
  return line;
}

// A scalar: a quoted string (quotes removed) or the bare text.
bool unquote(const std::string& text, std::string* out) {
  if (!text.empty() && (text[0] == '\'' || text[0] == '"')) {
    if (text.size() < 2 || text.back() != text[0]) return false;
    *out = text.substr(1, text.size() - 2);
    return true;
  }
  *out = text;
  return true;
}

bool parse_double(const std::string& text, double* out) {
  std::string s;
  if (!unquote(trim(text), &s) || s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

Expected<YamlFields> parse_yaml(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return make_error(path + ": cannot open: " + std::strerror(errno));
  std::string text;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0 && text.size() < (1u << 20)) text.append(buffer, n);
  std::fclose(file);
  if (text.size() >= (1u << 20)) return make_error(path + ": too large for a map_server YAML");

  YamlFields f;
  bool seen_image = false, seen_resolution = false, seen_origin = false, seen_negate = false,
       seen_occ = false, seen_free = false, seen_mode = false;
  std::size_t line_no = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string raw = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    const std::string line = trim(strip_comment(raw));
    if (line.empty() || line == "---") continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (raw[0] == ' ' || raw[0] == '\t') {
      return make_error(where + "indented line '" + line + "': only flat 'key: value' lines are read");
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) return make_error(where + "expected 'key: value', got '" + line + "'");
    const std::string key = trim(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    auto once = [&](bool* seen) -> bool {
      if (*seen) return false;
      *seen = true;
      return true;
    };
    if (key == "image") {
      if (!once(&seen_image)) return make_error(where + "duplicate key 'image'");
      if (!unquote(value, &f.image) || f.image.empty()) return make_error(where + "image: empty or badly quoted path");
    } else if (key == "resolution") {
      if (!once(&seen_resolution)) return make_error(where + "duplicate key 'resolution'");
      if (!parse_double(value, &f.resolution) || f.resolution <= 0.0) {
        return make_error(where + "resolution '" + value + "' is not a positive number (metres per pixel)");
      }
    } else if (key == "origin") {
      if (!once(&seen_origin)) return make_error(where + "duplicate key 'origin'");
      if (value.size() < 2 || value.front() != '[' || value.back() != ']') {
        return make_error(where + "origin '" + value + "' is not a list [x, y, yaw]");
      }
      const std::string inner = value.substr(1, value.size() - 2);
      std::vector<std::string> items;
      std::size_t s = 0;
      for (;;) {
        const std::size_t comma = inner.find(',', s);
        items.push_back(inner.substr(s, comma == std::string::npos ? std::string::npos : comma - s));
        if (comma == std::string::npos) break;
        s = comma + 1;
      }
      if (items.size() != 3) return make_error(where + "origin '" + value + "' does not have 3 numbers [x, y, yaw]");
      for (std::size_t i = 0; i < 3; ++i) {
        if (!parse_double(items[i], &f.origin[i])) {
          return make_error(where + "origin item '" + trim(items[i]) + "' is not a number");
        }
      }
      if (f.origin[2] != 0.0) {
        return make_error(where + "origin yaw " + trim(items[2]) + " is not supported (adit grids are axis-aligned; use 0)");
      }
    } else if (key == "negate") {
      if (!once(&seen_negate)) return make_error(where + "duplicate key 'negate'");
      std::string v;
      (void)unquote(value, &v);
      if (v == "0" || v == "false" || v == "False") {
        f.negate = 0;
      } else if (v == "1" || v == "true" || v == "True") {
        f.negate = 1;
      } else {
        return make_error(where + "negate '" + value + "' is not 0 or 1");
      }
    } else if (key == "occupied_thresh") {
      if (!once(&seen_occ)) return make_error(where + "duplicate key 'occupied_thresh'");
      if (!parse_double(value, &f.occupied_thresh) || f.occupied_thresh < 0.0 || f.occupied_thresh > 1.0) {
        return make_error(where + "occupied_thresh '" + value + "' is not a number in [0, 1]");
      }
    } else if (key == "free_thresh") {
      if (!once(&seen_free)) return make_error(where + "duplicate key 'free_thresh'");
      if (!parse_double(value, &f.free_thresh) || f.free_thresh < 0.0 || f.free_thresh > 1.0) {
        return make_error(where + "free_thresh '" + value + "' is not a number in [0, 1]");
      }
    } else if (key == "mode") {
      if (!once(&seen_mode)) return make_error(where + "duplicate key 'mode'");
      std::string v;
      (void)unquote(value, &v);
      if (v == "trinary") {
        f.mode = MapMode::kTrinary;
      } else if (v == "scale") {
        f.mode = MapMode::kScale;
      } else if (v == "raw") {
        f.mode = MapMode::kRaw;
      } else {
        return make_error(where + "mode '" + value + "' is not trinary, scale or raw");
      }
    } else {
      return make_error(where + "unknown key '" + key + "'");
    }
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
