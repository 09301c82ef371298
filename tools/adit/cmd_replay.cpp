// adit replay LOG: the end-point stage and the occupancy mapping on a real CARMEN laser
// log with the log's own poses (issue 5), and a picture of the map with the end-points
// chosen along the way (green) and the dead ends (red). Exit 0 done, 2 bad usage or log.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "platform/atomic_file.h"
#include "platform/carmen_log.h"
#include "platform/read_limits.h"
#include "stages/endpoint.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/commands.h"
#include "tools/sim/map_picture.h"
#include "stages/occupancy_map.h"

namespace adit::cli {
namespace {

void print_help(std::FILE* out) {
  std::fputs(
      "usage: adit replay LOG [--picture P] [--no-return M] [--samples K] [--max-scans N]\n"
      "  Replays a CARMEN log (FLASER messages, the log's poses) through the occupancy\n"
      "  mapping and the end-point stage, and writes the map with the end-points.\n"
      "  --picture P     PNG to write (default ./replay.png)\n"
      "  --no-return M   ranges >= M metres are no return (default 80; aces uses 50)\n"
      "  --samples K     end-point samples (default 36 when it divides the beam count,\n"
      "                  else the largest divisor <= 36 that is >= 12, else 36)\n"
      "  --max-scans N   replay only the first N scans (default all)\n"
      "Exit codes: 0 done; 2 bad options, an unreadable, malformed or oversized log (limit:\n"
      "ADIT_MAX_INPUT_MB), or a picture that cannot be written (checked before the log is\n"
      "read; written to a temporary beside it and renamed when complete).\n",
      out);
}

uint32_t default_samples(uint32_t beams) {
  if (beams % 36 == 0) return 36;
  for (uint32_t k = 36; k >= 12; --k) {
    if (beams % k == 0) return k;
  }
  return std::min<uint32_t>(36, beams);
}

}  // namespace

int replay_main(int argc, char** argv) {
  ArgReader args("adit replay", argc, argv);
  std::string log_path;
  std::string picture = "replay.png";
  CarmenLogConfig log_config;
  uint64_t samples = 0;
  uint64_t max_scans = 0;
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      print_help(stdout);
      return 0;
    } else if (args.is("--picture")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      picture = *v;
    } else if (args.is("--no-return")) {
      auto v = args.double_value(0.1, 1000.0);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      log_config.no_return_m = *v;
    } else if (args.is("--samples")) {
      auto v = args.uint_value(1, kMaxScanBeams);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      samples = *v;
    } else if (args.is("--max-scans")) {
      auto v = args.uint_value(1, 100000000);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      max_scans = *v;
    } else if (!args.current().empty() && args.current()[0] == '-') {
      std::fprintf(stderr, "%s\n", args.unknown().message.c_str());
      return 2;
    } else if (log_path.empty()) {
      log_path = args.current();
    } else {
      std::fprintf(stderr, "adit replay: one LOG only ('%s' is extra)\n", args.current().c_str());
      return 2;
    }
  }
  if (log_path.empty()) {
    print_help(stderr);
    return 2;
  }
  if (Status ok = check_output_path(picture, "--picture"); !ok) {
    std::fprintf(stderr, "adit replay: %s\n", ok.error().message.c_str());
    return 2;
  }
  Expected<CarmenLog> log = load_carmen_log(log_path, log_config);
  if (!log) {
    std::fprintf(stderr, "adit replay: %s\n", log.error().message.c_str());
    return 2;
  }
  std::size_t n = log->scans.size();
  if (max_scans > 0) n = std::min<std::size_t>(n, max_scans);
  if (n == 0) {
    std::fprintf(stderr, "adit replay: %s has no FLASER scans\n", log_path.c_str());
    return 2;
  }
  const uint32_t beams = log->scans[0].scan.count;
  const uint32_t k = samples > 0 ? static_cast<uint32_t>(samples) : default_samples(beams);
  if (k > beams) {
    std::fprintf(stderr, "adit replay: --samples %u exceeds the log's %u beams\n", k, beams);
    return 2;
  }
  EndpointConfig ec;
  ec.samples = k;
  auto stage = EndpointStage::create(ec);
  if (!stage) {
    std::fprintf(stderr, "adit replay: %s\n", stage.error().message.c_str());
    return 2;
  }

  // The map needs no extent; its block pool holds at most every block within the
  // mapping range of the poses.
  OccupancyMapConfig mc;
  mc.max_range_m = 30.0;
  mc.no_return_free_m = 0.0;  // a logged max-range reading says nothing reliable
  const double margin = mc.max_range_m + 1.0;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = log->scans[i].pose.position_m;
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  // The block pool from the poses' extent (the map itself is sparse: only blocks scans
  // reach are used), checked (in double: no int overflow) against the input limit before
  // anything is allocated.
  const double block_m = OccupancyMap::kBlockCells * mc.resolution_m;
  const double blocks = (std::ceil((x1 - x0 + 2.0 * margin) / block_m) + 1.0) *
                        (std::ceil((y1 - y0 + 2.0 * margin) / block_m) + 1.0);
  constexpr double kBytesPerBlock = OccupancyMap::kBlockCells * OccupancyMap::kBlockCells * 6.0;
  if (!(blocks * kBytesPerBlock <= static_cast<double>(max_input_bytes())) || !(blocks <= double{1 << 20})) {
    std::fprintf(stderr,
                 "adit replay: %s: the poses span %.0f m x %.0f m, up to %.0f map blocks, over the %llu MB "
                 "input limit (raise it with %s=MB)\n",
                 log_path.c_str(), x1 - x0, y1 - y0, blocks,
                 static_cast<unsigned long long>(max_input_bytes() >> 20), kMaxInputEnv);
    return 2;
  }
  mc.pool_blocks = static_cast<uint32_t>(blocks);
  auto mapper = OccupancyMap::create(mc);
  if (!mapper) {
    std::fprintf(stderr, "adit replay: %s\n", mapper.error().message.c_str());
    return 2;
  }
  std::printf("replay %s: %zu scans of %u beams, K = %u samples (stride %u)\n", log_path.c_str(),
              n, beams, k, beams / k);

  sim::PictureMarks marks;
  std::size_t endpoints = 0, dead_ends = 0, bad = 0;
  double previous_t = log->scans[0].timestamp_s;
  for (std::size_t i = 0; i < n; ++i) {
    const CarmenScan& s = log->scans[i];
    mapper->integrate(s.scan, s.pose);
    const double dt = s.timestamp_s - previous_t;  // a negative step restarts the filter
    previous_t = s.timestamp_s;
    const EndpointResult r = stage->step(s.scan, s.pose, dt);
    marks.trajectory_m.push_back(s.pose.position_m.head<2>());
    if (r.status == EndpointStatus::kOk) {
      ++endpoints;
      marks.endpoints_m.push_back(r.filtered_m);
    } else if (r.status == EndpointStatus::kNoCandidate) {
      ++dead_ends;
      marks.dead_ends_m.push_back(s.pose.position_m.head<2>());
    } else {
      ++bad;
    }
    if ((i + 1) % 100 == 0) {
      std::printf("  scan %zu (line %d): %zu end-points, %zu dead ends\n", i + 1, s.line,
                  endpoints, dead_ends);
    }
  }
  marks.start_m = log->scans[0].pose.position_m.head<2>();
  if (Status st = sim::write_map_picture(picture, *mapper, marks); !st) {
    std::fprintf(stderr, "adit replay: %s\n", st.error().message.c_str());
    return 2;
  }
  std::printf("summary: scans %zu, end-points %zu, dead ends %zu, bad scans %zu, K %u, "
              "picture %s\n",
              n, endpoints, dead_ends, bad, k, picture.c_str());
  return 0;
}

}  // namespace adit::cli
