// Moving AI loaders (formats in ../shared/data/SOURCES.md sections 1-2). Every error names
// the file and, where there is one, the line (1-based) and the field.
#include "platform/movingai.h"

#include <charconv>
#include <cmath>
#include <string_view>
#include <utility>

#include "platform/file_bytes.h"
#include "platform/printable.h"

namespace adit {
namespace {

constexpr uint8_t kFree = 0;
constexpr uint8_t kBlocked = 100;

struct Line {
  int number = 0;         // 1-based
  std::string_view text;  // without '\n' and a trailing '\r'
};

// Reads the whole file and splits it into lines (LF or CRLF).
Expected<std::vector<Line>> read_lines(const std::string& path, std::string& storage) {
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  storage = std::move(*bytes);
  std::vector<Line> lines;
  std::size_t pos = 0;
  int number = 0;
  while (pos < storage.size()) {
    std::size_t end = storage.find('\n', pos);
    if (end == std::string::npos) end = storage.size();
    std::string_view text(storage.data() + pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    lines.push_back(Line{++number, text});
    pos = end + 1;
  }
  return lines;
}

bool is_blank(std::string_view s) {
  for (char c : s) {
    if (c != ' ' && c != '\t' && c != '\r') return false;
  }
  return true;
}

std::vector<std::string_view> split(std::string_view s, bool tabs_only) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i <= s.size()) {
    if (tabs_only) {
      std::size_t end = s.find('\t', i);
      if (end == std::string_view::npos) end = s.size();
      out.push_back(s.substr(i, end - i));
      i = end + 1;
    } else {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
      if (i >= s.size()) break;
      std::size_t end = i;
      while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
      out.push_back(s.substr(i, end - i));
      i = end;
    }
  }
  return out;
}

std::string where(const std::string& path, int line) { return path + ":" + std::to_string(line); }

// A token as written, safe for a one-line message (no raw bytes of a garbage file).
std::string quoted(std::string_view s) { return "'" + printable(s) + "'"; }

// A whole-field non-negative decimal integer that fits int32.
Expected<int32_t> parse_int(const std::string& path, int line, const char* field,
                            std::string_view text) {
  int32_t value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != last) {
    return make_error(where(path, line) + ": field " + field + ": " + quoted(text) +
                      " is not an integer");
  }
  if (ec == std::errc::result_out_of_range) {
    return make_error(where(path, line) + ": field " + field + ": " + quoted(text) +
                      " is out of range");
  }
  if (value < 0) {
    return make_error(where(path, line) + ": field " + field + ": " + quoted(text) +
                      " is negative");
  }
  return value;
}

// A finite non-negative decimal number; *decimals = digits printed after the decimal point
// (reduced by a positive exponent, raised by a negative one, never below 0).
Expected<double> parse_length(const std::string& path, int line, const char* field,
                              std::string_view text, int* decimals) {
  double value = 0.0;
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), last, value);
  if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(value)) {
    return make_error(where(path, line) + ": field " + field + ": " + quoted(text) +
                      " is not a finite number");
  }
  if (value < 0.0) {
    return make_error(where(path, line) + ": field " + field + ": " + quoted(text) +
                      " is negative");
  }
  int frac = 0;
  const std::size_t dot = text.find('.');
  const std::size_t e = text.find_first_of("eE");
  if (dot != std::string_view::npos) {
    const std::size_t end = e == std::string_view::npos ? text.size() : e;
    frac = static_cast<int>(end - dot - 1);
  }
  if (e != std::string_view::npos) {
    int exponent = 0;
    std::string_view exp_text = text.substr(e + 1);
    if (!exp_text.empty() && exp_text.front() == '+') exp_text.remove_prefix(1);
    std::from_chars(exp_text.data(), exp_text.data() + exp_text.size(), exponent);
    frac -= exponent;
  }
  *decimals = frac < 0 ? 0 : frac;
  return value;
}

Status check_in_map(const std::string& path, int line, const char* what, Index3 p,
                    GridShape shape) {
  if (shape.contains(p)) return {};
  return make_error(where(path, line) + ": " + what + " (" + std::to_string(p.x) + ", " +
                    std::to_string(p.y) + (shape.nz > 1 ? ", " + std::to_string(p.z) : "") +
                    ") is outside the " + std::to_string(shape.nx) + "x" +
                    std::to_string(shape.ny) +
                    (shape.nz > 1 ? "x" + std::to_string(shape.nz) : "") + " map");
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         std::string_view(s).substr(s.size() - suffix.size()) == suffix;
}

Status check_version(const std::string& path, const std::vector<Line>& lines, std::size_t* next) {
  std::size_t i = 0;
  while (i < lines.size() && is_blank(lines[i].text)) ++i;
  if (i == lines.size()) return make_error(path + ": empty file (expected 'version 1')");
  const std::vector<std::string_view> f = split(lines[i].text, false);
  if (f.size() != 2 || f[0] != "version" || (f[1] != "1" && f[1] != "1.0")) {
    return make_error(where(path, lines[i].number) + ": header " + quoted(lines[i].text) +
                      " is not 'version 1'");
  }
  *next = i + 1;
  return {};
}

Expected<std::vector<MovingAiScenario>> load_scen_2d(const std::string& path, GridShape shape,
                                                     const std::vector<Line>& lines) {
  if (shape.nz != 1) {
    return make_error(path + ": a .scen file is 2D, but the map has " + std::to_string(shape.nz) +
                      " layers");
  }
  std::size_t i = 0;
  if (Status s = check_version(path, lines, &i); !s) return s.error();
  static const char* const kFields[9] = {"bucket", "map_path", "map_width", "map_height", "start_x",
                                         "start_y", "goal_x", "goal_y", "optimal_length"};
  std::vector<MovingAiScenario> out;
  for (; i < lines.size(); ++i) {
    const Line& line = lines[i];
    if (is_blank(line.text)) continue;
    const std::vector<std::string_view> f = split(line.text, true);
    if (f.size() != 9) {
      return make_error(where(path, line.number) + ": " + std::to_string(f.size()) +
                        " tab-separated fields, expected 9 (bucket map_path map_width map_height "
                        "start_x start_y goal_x goal_y optimal_length)");
    }
    int32_t v[8] = {};
    for (int k : {0, 2, 3, 4, 5, 6, 7}) {
      Expected<int32_t> n = parse_int(path, line.number, kFields[k], f[static_cast<std::size_t>(k)]);
      if (!n) return n.error();
      v[k] = *n;
    }
    if (v[2] != shape.nx || v[3] != shape.ny) {
      return make_error(where(path, line.number) + ": fields map_width/map_height: " +
                        std::to_string(v[2]) + "x" + std::to_string(v[3]) +
                        " does not match the map's " + std::to_string(shape.nx) + "x" +
                        std::to_string(shape.ny));
    }
    MovingAiScenario sc;
    sc.start = Index3{v[4], v[5], 0};
    sc.goal = Index3{v[6], v[7], 0};
    Expected<double> len =
        parse_length(path, line.number, kFields[8], f[8], &sc.significant_decimals);
    if (!len) return len.error();
    sc.optimal_length = *len;
    if (Status s = check_in_map(path, line.number, "start", sc.start, shape); !s) return s.error();
    if (Status s = check_in_map(path, line.number, "goal", sc.goal, shape); !s) return s.error();
    out.push_back(sc);
  }
  return out;
}

Expected<std::vector<MovingAiScenario>> load_scen_3d(const std::string& path, GridShape shape,
                                                     const std::vector<Line>& lines) {
  std::size_t i = 0;
  if (Status s = check_version(path, lines, &i); !s) return s.error();
  while (i < lines.size() && is_blank(lines[i].text)) ++i;
  if (i == lines.size()) return make_error(path + ": too short: no map name line after 'version 1'");
  ++i;  // the map name; the caller chose the map
  static const char* const kFields[8] = {"start_x", "start_y", "start_z", "goal_x",
                                         "goal_y",  "goal_z",  "optimal_length",
                                         "heuristic_ratio"};
  std::vector<MovingAiScenario> out;
  for (; i < lines.size(); ++i) {
    const Line& line = lines[i];
    if (is_blank(line.text)) continue;
    const std::vector<std::string_view> f = split(line.text, false);
    if (f.size() != 8) {
      return make_error(where(path, line.number) + ": " + std::to_string(f.size()) +
                        " fields, expected 8 (sx sy sz gx gy gz optimal_length heuristic_ratio)");
    }
    int32_t v[6] = {};
    for (std::size_t k = 0; k < 6; ++k) {
      Expected<int32_t> n = parse_int(path, line.number, kFields[k], f[k]);
      if (!n) return n.error();
      v[k] = *n;
    }
    MovingAiScenario sc;
    sc.start = Index3{v[0], v[1], v[2]};
    sc.goal = Index3{v[3], v[4], v[5]};
    Expected<double> len =
        parse_length(path, line.number, kFields[6], f[6], &sc.significant_decimals);
    if (!len) return len.error();
    sc.optimal_length = *len;
    int unused = 0;
    Expected<double> ratio = parse_length(path, line.number, kFields[7], f[7], &unused);
    if (!ratio) return ratio.error();
    if (Status s = check_in_map(path, line.number, "start", sc.start, shape); !s) return s.error();
    if (Status s = check_in_map(path, line.number, "goal", sc.goal, shape); !s) return s.error();
    out.push_back(sc);
  }
  return out;
}

}  // namespace

Expected<MovingAiMap> load_movingai_map(const std::string& path) {
  std::string storage;
  Expected<std::vector<Line>> read = read_lines(path, storage);
  if (!read) return read.error();
  const std::vector<Line>& lines = *read;
  // Header: "type octile", then "height H" and "width W" (either order), then "map".
  int32_t height = -1;
  int32_t width = -1;
  bool have_type = false;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const Line& line = lines[i];
    if (is_blank(line.text)) continue;
    const std::vector<std::string_view> f = split(line.text, false);
    if (f.size() == 1 && f[0] == "map") break;
    if (f.size() != 2) {
      return make_error(where(path, line.number) + ": header line " + quoted(line.text) +
                        " is not 'type T', 'height H', 'width W' or 'map'");
    }
    if (f[0] == "type") {
      if (have_type) return make_error(where(path, line.number) + ": field type: given twice");
      if (f[1] != "octile") {
        return make_error(where(path, line.number) + ": field type: " + quoted(f[1]) +
                          " is not 'octile'");
      }
      have_type = true;
    } else if (f[0] == "height" || f[0] == "width") {
      int32_t& slot = f[0] == "height" ? height : width;
      const char* field = f[0] == "height" ? "height" : "width";
      if (slot >= 0) return make_error(where(path, line.number) + ": field " + field + ": given twice");
      Expected<int32_t> n = parse_int(path, line.number, field, f[1]);
      if (!n) return n.error();
      if (*n < 1) {
        return make_error(where(path, line.number) + ": field " + field + ": " + quoted(f[1]) +
                          " must be >= 1");
      }
      slot = *n;
    } else {
      return make_error(where(path, line.number) + ": unknown header field " + quoted(f[0]));
    }
  }
  if (i == lines.size()) return make_error(path + ": too short: no 'map' line");
  if (!have_type) return make_error(where(path, lines[i].number) + ": header has no 'type' line");
  if (height < 0) return make_error(where(path, lines[i].number) + ": header has no 'height' line");
  if (width < 0) return make_error(where(path, lines[i].number) + ": header has no 'width' line");
  if (static_cast<int64_t>(width) * height > (int64_t{1} << 31)) {
    return make_error(path + ": map " + std::to_string(width) + "x" + std::to_string(height) +
                      " is too large");
  }
  // Every cell is one character of the file: a header promising more cells than the file
  // has bytes is truncated, and is rejected before the grid is allocated (a 40-byte file
  // must not allocate 2 GB).
  if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) > storage.size()) {
    return make_error(path + ": too short: map " + std::to_string(width) + "x" +
                      std::to_string(height) + " needs " +
                      std::to_string(static_cast<uint64_t>(width) * static_cast<uint64_t>(height)) +
                      " map characters, the file has " + std::to_string(storage.size()) + " bytes");
  }
  MovingAiMap map;
  map.shape = GridShape{width, height, 1};
  map.occupancy.assign(map.shape.voxels(), kFree);
  ++i;
  for (int32_t y = 0; y < height; ++y, ++i) {
    if (i >= lines.size()) {
      return make_error(path + ": too short: " + std::to_string(y) + " map rows, header says height " +
                        std::to_string(height));
    }
    const Line& line = lines[i];
    if (line.text.size() != static_cast<std::size_t>(width)) {
      return make_error(where(path, line.number) + ": map row " + std::to_string(y) + " has " +
                        std::to_string(line.text.size()) + " characters, header says width " +
                        std::to_string(width));
    }
    for (int32_t x = 0; x < width; ++x) {
      const char c = line.text[static_cast<std::size_t>(x)];
      uint8_t value = kFree;
      switch (c) {
        case '.': case 'G': case 'S': value = kFree; break;
        case '@': case 'O': case 'T': case 'W': value = kBlocked; break;
        default:
          return make_error(where(path, line.number) + ": column " + std::to_string(x + 1) +
                            ": unknown map character " + quoted(std::string_view(&c, 1)));
      }
      map.occupancy[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                    static_cast<std::size_t>(x)] = value;
    }
  }
  for (; i < lines.size(); ++i) {
    if (!is_blank(lines[i].text)) {
      return make_error(where(path, lines[i].number) + ": more than height = " +
                        std::to_string(height) + " map rows");
    }
  }
  return map;
}

Expected<MovingAiMap> load_movingai_3dmap(const std::string& path) {
  std::string storage;
  Expected<std::vector<Line>> read = read_lines(path, storage);
  if (!read) return read.error();
  const std::vector<Line>& lines = *read;
  std::size_t i = 0;
  while (i < lines.size() && is_blank(lines[i].text)) ++i;
  if (i == lines.size()) return make_error(path + ": empty file (expected 'voxel X Y Z')");
  const std::vector<std::string_view> h = split(lines[i].text, false);
  if (h.size() != 4 || h[0] != "voxel") {
    return make_error(where(path, lines[i].number) + ": header " + quoted(lines[i].text) +
                      " is not 'voxel X Y Z'");
  }
  static const char* const kDims[3] = {"X", "Y", "Z"};
  int32_t dims[3] = {};
  for (std::size_t k = 0; k < 3; ++k) {
    Expected<int32_t> n = parse_int(path, lines[i].number, kDims[k], h[k + 1]);
    if (!n) return n.error();
    if (*n < 1) {
      return make_error(where(path, lines[i].number) + ": field " + kDims[k] + ": " +
                        quoted(h[k + 1]) + " must be >= 1");
    }
    dims[k] = *n;
  }
  MovingAiMap map;
  map.shape = GridShape{dims[0], dims[1], dims[2]};
  // A .3dmap lists only blocked voxels, so the file size does not bound the grid: cap it.
  // 2^28 voxels (256 MB) is 3x the largest benchmark map (A1, 896x390x255).
  // X * Y < 2^62 cannot wrap; the full product could (GridShape::voxels() would wrap to a
  // small number and the grid would be allocated too small), so divide instead.
  constexpr uint64_t kMaxVoxels3d = uint64_t{1} << 28;
  const uint64_t xy = static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]);
  if (xy > kMaxVoxels3d / static_cast<uint64_t>(dims[2])) {
    return make_error(where(path, lines[i].number) + ": map " + std::to_string(dims[0]) + "x" +
                      std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                      " is too large (at most " + std::to_string(kMaxVoxels3d) + " voxels)");
  }
  map.occupancy.assign(map.shape.voxels(), kFree);
  static const char* const kFields[3] = {"x", "y", "z"};
  for (++i; i < lines.size(); ++i) {
    const Line& line = lines[i];
    if (is_blank(line.text)) continue;
    const std::vector<std::string_view> f = split(line.text, false);
    if (f.size() != 3) {
      return make_error(where(path, line.number) + ": " + std::to_string(f.size()) +
                        " fields, expected 3 (x y z of a blocked voxel)");
    }
    int32_t v[3] = {};
    for (std::size_t k = 0; k < 3; ++k) {
      Expected<int32_t> n = parse_int(path, line.number, kFields[k], f[k]);
      if (!n) return n.error();
      v[k] = *n;
    }
    const Index3 p{v[0], v[1], v[2]};
    if (Status s = check_in_map(path, line.number, "blocked voxel", p, map.shape); !s) {
      return s.error();
    }
    map.occupancy[map.shape.index(p)] = kBlocked;
  }
  return map;
}

Expected<std::vector<MovingAiScenario>> load_movingai_scenarios(const std::string& path,
                                                                GridShape shape) {
  const bool is_3d = ends_with(path, ".3dscen");
  if (!is_3d && !ends_with(path, ".scen")) {
    return make_error(path + ": unknown scenario file extension (expected .scen or .3dscen)");
  }
  if (shape.empty()) return make_error(path + ": the map shape is empty");
  std::string storage;
  Expected<std::vector<Line>> read = read_lines(path, storage);
  if (!read) return read.error();
  return is_3d ? load_scen_3d(path, shape, *read) : load_scen_2d(path, shape, *read);
}

}  // namespace adit
