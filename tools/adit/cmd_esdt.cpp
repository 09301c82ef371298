// adit esdt IN OUT: the signed Euclidean distance transform of a map file, through the same
// ThresholdStage and EsdtStage the planner runs.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "memory/grid.h"
#include "platform/atomic_file.h"
#include "platform/json_io.h"
#include "platform/map_server.h"
#include "platform/movingai.h"
#include "platform/npy.h"
#include "platform/read_limits.h"
#include "stages/esdt.h"
#include "stages/threshold.h"
#include "tools/adit/commands.h"
#include "tools/sim/frame_kinds.h"

namespace adit::cli {
namespace {

constexpr int kMaxRepeat = 100000;

void print_help(std::FILE* out) {
  std::fputs(
      "usage: adit esdt IN OUT [--resolution R] [--threshold T] [--unknown-occupied] [--repeat N]\n"
      "       adit esdt --kind KIND --size N [--seed S] OUT [options]\n"
      "       adit esdt --list-kinds\n"
      "\n"
      "Signed Euclidean distance transform (metres; + in free space, - inside obstacles) of\n"
      "an occupancy map, written as a float32 .npy of the input's shape.\n"
      "\n"
      "IN   .npy   uint8, 2D (ny, nx) or 3D (nz, ny, nx), C order, values 0-100 or 255 (unknown)\n"
      "     .yaml  ROS map_server map (trinary/scale/raw, negate, thresholds); the grid's y grows\n"
      "            upward, so row 0 of OUT is the bottom row of the image\n"
      "     .map   Moving AI 2D map (passable 0, blocked 100), row y = map line y\n"
      "     .3dmap Moving AI 3D map, OUT shape (z, y, x)\n"
      "OUT  .npy   float32, same shape as IN; +inf everywhere if nothing is occupied, -inf if\n"
      "            nothing is free\n"
      "\n"
      "options:\n"
      "  --resolution R     metres per voxel (> 0). Default: the map's own for .yaml, 1.0 for\n"
      "                     .npy and Moving AI maps (distances then come out in voxels)\n"
      "  --threshold T      occupancy value > T is occupied, T in 0..100 (default 70)\n"
      "  --unknown-occupied treat unknown (255) as occupied (default: free, as the paper)\n"
      "  --repeat N         run threshold + ESDT N times, each from scratch, and print\n"
      "                     {\"median_ms\": X, \"runs\": N, \"shape\": [...]} (no I/O timed)\n"
      "  --dump-occupied P  also write the thresholded grid (uint8, 1 occupied) to P (.npy)\n"
      "  --kind KIND        instead of IN, a synthetic N^3 frame of a 5 m cube (resolution\n"
      "                     5/N m unless --resolution is given) of this kind (--list-kinds;\n"
      "                     tools/sim/frame_kinds.h), values 0 free / 100 occupied\n"
      "  --size N           the --kind frame's voxels per axis, 1..512 (required with --kind)\n"
      "  --seed S           the --kind frame's seed (default 1)\n"
      "  --list-kinds       print the kind names, one a line, and exit\n"
      "\n"
      "Bad input: one line 'adit esdt: ...' on stderr and exit code 2.\n"
      "Exit codes: 0 written; 1 the transform left a voxel unwritten (a bug); 2 bad options,\n"
      "bad or oversized input (limit: ADIT_MAX_INPUT_MB, default 256), OUT = IN, or OUT cannot\n"
      "be written (OUT is written to a temporary beside it and renamed when complete).\n",
      out);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "adit esdt: %s\n", message.c_str());
  return 2;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

bool parse_int(const char* text, long long* out) {
  if (text == nullptr || *text == '\0') return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool parse_double(const char* text, double* out) {
  if (text == nullptr || *text == '\0') return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

std::string shape_json(GridShape s) {
  if (s.nz == 1) return "[" + std::to_string(s.ny) + ", " + std::to_string(s.nx) + "]";
  return "[" + std::to_string(s.nz) + ", " + std::to_string(s.ny) + ", " + std::to_string(s.nx) + "]";
}

// The numpy index of linear voxel i: (y, x) for 2D, (z, y, x) for 3D.
std::string numpy_index(GridShape s, std::size_t i) {
  const Index3 p = s.unindex(i);
  if (s.nz == 1) return "(" + std::to_string(p.y) + ", " + std::to_string(p.x) + ")";
  return "(" + std::to_string(p.z) + ", " + std::to_string(p.y) + ", " + std::to_string(p.x) + ")";
}

const char* esdt_status_text(EsdtStatus s) {
  switch (s) {
    case EsdtStatus::kOk: return "ok";
    case EsdtStatus::kShapeTooLarge: return "shape does not fit max_shape";
    case EsdtStatus::kShapeMismatch: return "input and output shapes differ";
    case EsdtStatus::kBadResolution: return "bad resolution";
  }
  return "unknown status";
}

struct Input {
  GridShape shape{};
  std::vector<uint8_t> occupancy;
  double resolution_m = 1.0;
};

Expected<Input> load_input(const std::string& path) {
  Input in;
  if (ends_with(path, ".npy")) {
    Expected<NpyU8> npy = read_npy_u8(path);
    if (!npy) return npy.error();
    in.shape = npy->shape;
    in.occupancy = std::move(npy->data);
  } else if (ends_with(path, ".yaml") || ends_with(path, ".yml")) {
    Expected<OccupancyMap2D> map = load_map_server(path);
    if (!map) return map.error();
    in.shape = map->shape;
    in.occupancy = std::move(map->occupancy);
    in.resolution_m = map->resolution_m;
  } else if (ends_with(path, ".3dmap")) {
    Expected<MovingAiMap> map = load_movingai_3dmap(path);
    if (!map) return map.error();
    in.shape = map->shape;
    in.occupancy = std::move(map->occupancy);
  } else if (ends_with(path, ".map")) {
    Expected<MovingAiMap> map = load_movingai_map(path);
    if (!map) return map.error();
    in.shape = map->shape;
    in.occupancy = std::move(map->occupancy);
  } else {
    return make_error(path + ": unknown input type (expected .npy, .yaml, .map or .3dmap)");
  }
  if (in.shape.empty() || in.occupancy.size() != in.shape.voxels()) {
    return make_error(path + ": loader returned an inconsistent grid");
  }
  return in;
}

}  // namespace

int esdt_main(int argc, char** argv) {
  std::vector<std::string> positional;
  double resolution_m = std::numeric_limits<double>::quiet_NaN();
  bool have_resolution = false;
  ThresholdConfig threshold_config;
  long long repeat = 0;
  std::string dump_occupied;
  std::string kind_name;
  long long kind_size = 0;
  long long kind_seed = 1;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const char* next = a + 1 < argc ? argv[a + 1] : nullptr;
    if (arg == "--help" || arg == "-h") {
      print_help(stdout);
      return 0;
    } else if (arg == "--resolution") {
      if (!parse_double(next, &resolution_m) || !std::isfinite(resolution_m) || resolution_m <= 0.0) {
        return fail("--resolution '" + std::string(next ? next : "") + "': must be a number > 0 (metres per voxel)");
      }
      have_resolution = true;
      ++a;
    } else if (arg == "--threshold") {
      long long t = 0;
      if (!parse_int(next, &t) || t < 0 || t > 100) {
        return fail("--threshold '" + std::string(next ? next : "") + "': must be an integer in 0..100");
      }
      threshold_config.occupied_above = static_cast<int>(t);
      ++a;
    } else if (arg == "--unknown-occupied") {
      threshold_config.unknown_is_occupied = true;
    } else if (arg == "--repeat") {
      if (!parse_int(next, &repeat) || repeat < 1 || repeat > kMaxRepeat) {
        return fail("--repeat '" + std::string(next ? next : "") + "': must be an integer in 1.." +
                    std::to_string(kMaxRepeat));
      }
      ++a;
    } else if (arg == "--dump-occupied") {
      if (next == nullptr) return fail("--dump-occupied needs a path");
      dump_occupied = next;
      ++a;
    } else if (arg == "--kind") {
      sim::FrameKind kind{};
      if (next == nullptr || !sim::parse_frame_kind(next, &kind)) {
        return fail("--kind '" + std::string(next ? next : "") + "': not a frame kind (see --list-kinds)");
      }
      kind_name = next;
      ++a;
    } else if (arg == "--size") {
      if (!parse_int(next, &kind_size) || kind_size < 1 || kind_size > 512) {
        return fail("--size '" + std::string(next ? next : "") + "': must be an integer in 1..512");
      }
      ++a;
    } else if (arg == "--seed") {
      if (!parse_int(next, &kind_seed) || kind_seed < 0) {
        return fail("--seed '" + std::string(next ? next : "") + "': must be an integer >= 0");
      }
      ++a;
    } else if (arg == "--list-kinds") {
      for (int k = 0; k < sim::kFrameKindCount; ++k) {
        std::printf("%s\n", sim::frame_kind_name(sim::all_frame_kinds()[k]));
      }
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return fail("unknown option '" + arg + "' (see adit esdt --help)");
    } else {
      positional.push_back(arg);
    }
  }
  const bool synthetic = !kind_name.empty();
  if (synthetic != (kind_size > 0)) return fail("--kind and --size go together (see adit esdt --help)");
  const std::size_t want = synthetic ? 1 : 2;
  if (positional.size() != want) {
    return fail(std::string(synthetic ? "expected OUT" : "expected IN and OUT") + ", got " +
                std::to_string(positional.size()) + " arguments (see adit esdt --help)");
  }
  const std::string in_path = synthetic ? "kind " + kind_name : positional[0];
  const std::string& out_path = positional.back();
  if (!ends_with(out_path, ".npy")) return fail(out_path + ": OUT must be a .npy file");
  // Outputs checked before the input is read: never overwrite the input, never fail late.
  for (const std::string* out : std::initializer_list<const std::string*>{&out_path, &dump_occupied}) {
    if (out->empty()) continue;
    if (*out == in_path || same_file(*out, in_path)) {
      return fail(*out + ": is the input file; refusing to overwrite it (give another OUT)");
    }
    if (Status ok = check_output_path(*out); !ok) return fail(ok.error().message);
  }

  Expected<Input> input = synthetic ? Expected<Input>(Input{}) : load_input(in_path);
  if (!input) return fail(input.error().message);
  if (synthetic) {
    sim::FrameKind kind{};
    (void)sim::parse_frame_kind(kind_name, &kind);
    const int n = static_cast<int>(kind_size);
    input->shape = GridShape{n, n, n};
    input->occupancy = sim::make_kind_frame(kind, n, static_cast<uint64_t>(kind_seed));
    for (uint8_t& v : input->occupancy) v = v != 0 ? 100 : 0;
    input->resolution_m = sim::kFrameKindSideM / n;
  }
  if (have_resolution) input->resolution_m = resolution_m;
  const GridShape shape = input->shape;
  // The transform's own grids (occupied u8 + distances f32) against the input limit too.
  if (Status fits = check_input_size(in_path, shape.voxels() * (sizeof(uint8_t) + sizeof(float)),
                                     ("distance grids for shape " + shape_json(shape)).c_str());
      !fits) {
    return fail(fits.error().message);
  }

  Expected<ThresholdStage> threshold = ThresholdStage::create(threshold_config);
  if (!threshold) return fail(threshold.error().message);
  EsdtConfig esdt_config;
  esdt_config.max_shape = shape;
  Expected<EsdtStage> esdt = EsdtStage::create(esdt_config);
  if (!esdt) return fail(in_path + ": " + esdt.error().message);

  Grid<uint8_t> occupied(shape);
  Grid<float> esdf(shape);
  const GridView<const uint8_t> occupancy{input->occupancy.data(), shape};

  // The first run checks the input; its result is what --repeat reruns and OUT receives.
  const ThresholdResult checked = threshold->step(occupancy, occupied.view());
  if (checked.status == ThresholdStatus::kBadValue) {
    return fail(in_path + ": value " + std::to_string(input->occupancy[checked.first_bad_index]) + " at index " +
                numpy_index(shape, checked.first_bad_index) + " is not an occupancy (0-100, or 255 unknown); " +
                std::to_string(checked.bad_values) + " such voxels");
  }
  if (checked.status != ThresholdStatus::kOk) return fail("threshold stage failed");
  if (!dump_occupied.empty()) {
    if (Status ok = write_npy_u8(dump_occupied, shape, occupied.data()); !ok) return fail(ok.error().message);
  }

  const int runs = repeat > 0 ? static_cast<int>(repeat) : 1;
  std::vector<double> run_ms;
  run_ms.reserve(static_cast<std::size_t>(runs));
  const float poison = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < runs; ++r) {
    // From scratch: poison both buffers (untimed) so no result of the previous run can
    // survive into this one, then time threshold + ESDT from the input occupancy.
    occupied.fill(0xAA);
    esdf.fill(poison);
    const auto t0 = std::chrono::steady_clock::now();
    const ThresholdResult tr = threshold->step(occupancy, occupied.view());
    const EsdtStatus status = esdt->step(occupied.view(), input->resolution_m, esdf.view());
    const auto t1 = std::chrono::steady_clock::now();
    if (tr.status != ThresholdStatus::kOk) return fail("threshold stage failed on run " + std::to_string(r + 1));
    if (status != EsdtStatus::kOk) {
      return fail("ESDT stage failed: " + std::string(esdt_status_text(status)) + " (resolution " +
                  std::to_string(input->resolution_m) + " m, shape " + shape_json(shape) + ")");
    }
    run_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  for (std::size_t i = 0; i < esdf.size(); ++i) {
    if (std::isnan(esdf[i])) {
      std::fprintf(stderr, "adit esdt: ESDT left voxel %s unwritten (NaN)\n", numpy_index(shape, i).c_str());
      return 1;
    }
  }
  if (Status ok = write_npy_f32(out_path, shape, esdf.data()); !ok) return fail(ok.error().message);

  if (repeat > 0) {
    std::sort(run_ms.begin(), run_ms.end());
    const std::size_t n = run_ms.size();
    const double median = n % 2 == 1 ? run_ms[n / 2] : 0.5 * (run_ms[n / 2 - 1] + run_ms[n / 2]);
    Json shape_list = Json::array();
    if (shape.nz != 1) shape_list.push_back(shape.nz);
    shape_list.push_back(shape.ny);
    shape_list.push_back(shape.nx);
    const Json line{{"median_ms", median}, {"runs", runs}, {"shape", shape_list}};
    std::printf("%s\n", json_text(line).c_str());
  }
  return 0;
}

}  // namespace adit::cli
