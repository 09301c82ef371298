// adit endpoint SCANS: the end-point stage (paper Eq. 1-2 and its low-pass filter) on a
// text file of scans, one output line per scan.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "platform/scan_file.h"
#include "stages/endpoint.h"
#include "tools/adit/commands.h"

namespace adit::cli {
namespace {

void print_help(std::FILE* out) {
  std::fputs(
      "usage: adit endpoint SCANS [--lpf off|TAU_S] [--horizon L] [--max-range LMAX]\n"
      "                           [--samples K] [--dt S]\n"
      "\n"
      "Runs the end-point selection (paper Eq. 1-2) on every scan of SCANS, a text file with\n"
      "one scan a line: x y yaw angle_min angle_increment n r_0 ... r_{n-1} (metres, radians;\n"
      "'inf' = no return, 'nan' = invalid beam; '#' comments and blank lines are skipped).\n"
      "\n"
      "Prints one line per scan, in file order:\n"
      "  k X Y   the chosen sample index and the end-point in the world frame (%.6f)\n"
      "  none    no sample reaches l - 1 (a dead end)\n"
      "  bad     the stage rejected the scan (fewer beams than K, or more than 4096)\n"
      "With the low-pass filter on (the default), X Y are the filtered point; the filter runs\n"
      "over consecutive scans, dt apart, and restarts after a 'none' or 'bad' line.\n"
      "\n"
      "options:\n"
      "  --lpf off|TAU_S     filter time constant in seconds, or off (default 0.2)\n"
      "  --horizon L         planning range l in metres (default 5)\n"
      "  --max-range LMAX    l_max in metres (default 15)\n"
      "  --samples K         number of samples K (default 48)\n"
      "  --dt S              time between consecutive scans in seconds (default 0.1)\n"
      "\n"
      "Exit codes: 0 done, 2 bad usage or bad input (one-line error naming file:line:field;\n"
      "a SCANS file over the input limit, ADIT_MAX_INPUT_MB (default 256), is refused unread).\n",
      out);
}

bool parse_number(const char* text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

int endpoint_main(int argc, char** argv) {
  EndpointConfig config;
  double dt_s = 0.1;
  const char* scans_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    const char* arg = argv[i];
    if (std::strcmp(arg, "--help") == 0 || std::strcmp(arg, "-h") == 0) {
      print_help(stdout);
      return 0;
    }
    const bool takes_value = std::strcmp(arg, "--lpf") == 0 || std::strcmp(arg, "--horizon") == 0 ||
                             std::strcmp(arg, "--max-range") == 0 ||
                             std::strcmp(arg, "--samples") == 0 || std::strcmp(arg, "--dt") == 0;
    if (takes_value) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "adit endpoint: %s needs a value\n", arg);
        return 2;
      }
      const char* value = argv[++i];
      double v = 0.0;
      if (std::strcmp(arg, "--lpf") == 0 && std::strcmp(value, "off") == 0) {
        config.lpf_time_constant_s = 0.0;
        continue;
      }
      if (!parse_number(value, &v)) {
        std::fprintf(stderr, "adit endpoint: %s: not a finite number: '%s'\n", arg, value);
        return 2;
      }
      if (std::strcmp(arg, "--lpf") == 0) {
        config.lpf_time_constant_s = v;
      } else if (std::strcmp(arg, "--horizon") == 0) {
        config.horizon_m = v;
      } else if (std::strcmp(arg, "--max-range") == 0) {
        config.max_range_m = v;
      } else if (std::strcmp(arg, "--samples") == 0) {
        if (v < 1.0 || v > static_cast<double>(kMaxScanBeams) || v != std::floor(v)) {
          std::fprintf(stderr, "adit endpoint: --samples: must be an integer in 1..%u, got '%s'\n",
                       kMaxScanBeams, value);
          return 2;
        }
        config.samples = static_cast<uint32_t>(v);
      } else {
        if (v < 0.0) {
          std::fprintf(stderr, "adit endpoint: --dt: must be >= 0, got '%s'\n", value);
          return 2;
        }
        dt_s = v;
      }
      continue;
    }
    if (arg[0] == '-' && arg[1] != '\0') {
      std::fprintf(stderr, "adit endpoint: unknown option '%s' (see --help)\n", arg);
      return 2;
    }
    if (scans_path != nullptr) {
      std::fprintf(stderr, "adit endpoint: more than one SCANS file ('%s')\n", arg);
      return 2;
    }
    scans_path = arg;
  }
  if (scans_path == nullptr) {
    std::fprintf(stderr, "adit endpoint: missing SCANS (usage: adit endpoint SCANS, see --help)\n");
    return 2;
  }
  auto stage = EndpointStage::create(config);
  if (!stage) {
    std::fprintf(stderr, "adit endpoint: %s\n", stage.error().message.c_str());
    return 2;
  }
  auto records = load_scan_file(scans_path);
  if (!records) {
    std::fprintf(stderr, "adit endpoint: %s\n", records.error().message.c_str());
    return 2;
  }
  for (const ScanRecord& record : *records) {
    const EndpointResult r = stage->step(record.scan, record.pose, dt_s);
    switch (r.status) {
      case EndpointStatus::kOk:
        std::printf("%d %.6f %.6f\n", r.sample_index, r.filtered_m.x(), r.filtered_m.y());
        break;
      case EndpointStatus::kNoCandidate:
        std::printf("none\n");
        break;
      case EndpointStatus::kBadScan:
      case EndpointStatus::kBadPose:
        std::printf("bad\n");
        break;
    }
  }
  return std::fflush(stdout) == 0 ? 0 : 2;
}

}  // namespace adit::cli
