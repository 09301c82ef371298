#include "platform/carmen_log.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <limits>

#include "platform/file_bytes.h"
#include "platform/printable.h"

namespace adit {
namespace {

constexpr double kMaxPositionM = 1e6;

constexpr double kPi = 3.14159265358979323846;

struct Token {
  const char* begin;
  const char* end;
  std::string str() const { return std::string(begin, end); }
};

void split(const std::string& line, std::vector<Token>* tokens) {
  tokens->clear();
  const char* p = line.c_str();
  const char* const e = p + line.size();
  while (p < e) {
    while (p < e && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    const char* start = p;
    while (p < e && *p != ' ' && *p != '\t' && *p != '\r') ++p;
    if (p > start) tokens->push_back(Token{start, p});
  }
}

// The whole token as a finite double (strtod stops at the blank that ends the token).
bool parse_finite(const Token& t, double* out) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.begin, &end);
  if (end != t.end || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parse_count(const Token& t, long* out) {
  if (t.end - t.begin > 9) return false;
  for (const char* p = t.begin; p < t.end; ++p) {
    if (*p < '0' || *p > '9') return false;
  }
  *out = std::strtol(t.begin, nullptr, 10);
  return true;
}

}  // namespace

Expected<CarmenLog> load_carmen_log(const std::string& path, const CarmenLogConfig& config) {
  if (!std::isfinite(config.no_return_m) || config.no_return_m <= 0.0) {
    return make_error("carmen.no_return_m = " + std::to_string(config.no_return_m) +
                      ": must be finite and > 0");
  }
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  if (bytes->size() >= 2 && static_cast<unsigned char>((*bytes)[0]) == 0x1f &&
      static_cast<unsigned char>((*bytes)[1]) == 0x8b) {
    return make_error(path + ": gzip not supported, gunzip first");
  }
  std::istringstream in(std::move(*bytes));
  CarmenLog log;
  std::string line;
  std::vector<Token> tokens;
  int line_no = 0;
  const char* const pose_fields[6] = {"x", "y", "theta", "odom_x", "odom_y", "odom_theta"};
  while (std::getline(in, line)) {
    ++line_no;
    split(line, &tokens);
    if (tokens.empty()) continue;
    const std::string keyword = tokens[0].str();
    if (keyword != "FLASER") {
      ++log.skipped_lines;
      continue;
    }
    const std::string where = path + ":" + std::to_string(line_no) + ": FLASER field ";
    if (tokens.size() < 2) return make_error(where + "n: missing");
    long n = 0;
    if (!parse_count(tokens[1], &n)) {
      return make_error(where + "n: not a count: '" + printable(tokens[1].str()) + "'");
    }
    if (n < 2 || n > static_cast<long>(kMaxScanBeams)) {
      return make_error(where + "n: " + tokens[1].str() + " beams, must be in 2.." +
                        std::to_string(kMaxScanBeams));
    }
    const std::size_t beams = static_cast<std::size_t>(n);
    if (tokens.size() != beams + 11) {
      return make_error(where + "n: says " + std::to_string(n) + " beams, so the line needs " +
                        std::to_string(beams + 11) + " tokens, it has " +
                        std::to_string(tokens.size()));
    }
    log.scans.emplace_back();
    CarmenScan& s = log.scans.back();
    s.line = line_no;
    s.scan.count = static_cast<uint32_t>(n);
    s.scan.angle_min_rad = -0.5 * kPi;
    s.scan.angle_increment_rad = kPi / static_cast<double>(n % 2 == 0 ? n : n - 1);
    for (std::size_t i = 0; i < beams; ++i) {
      double r = 0.0;
      if (!parse_finite(tokens[2 + i], &r) || r < 0.0) {
        return make_error(where + "r_" + std::to_string(i) + ": not a finite range >= 0: '" +
                          printable(tokens[2 + i].str()) + "'");
      }
      if (r >= config.no_return_m) {
        s.scan.ranges_m[i] = std::numeric_limits<float>::infinity();
        ++log.no_return_readings;
      } else {
        s.scan.ranges_m[i] = static_cast<float>(r);
      }
    }
    double pose[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t f = 0; f < 6; ++f) {
      const Token& t = tokens[2 + beams + f];
      if (!parse_finite(t, &pose[f])) {
        return make_error(where + pose_fields[f] + ": not a finite number: '" + printable(t.str()) + "'");
      }
      // Positions beyond 1000 km are no laser log's; they would overflow the map's cells.
      if (f != 2 && f != 5 && std::fabs(pose[f]) > kMaxPositionM) {
        return make_error(where + pose_fields[f] + ": " + printable(t.str()) + " m is beyond +-" +
                          std::to_string(static_cast<long>(kMaxPositionM)) + " m");
      }
    }
    s.pose.position_m = Eigen::Vector3d(pose[0], pose[1], 0.0);
    s.pose.yaw_rad = pose[2];
    const Token& ts = tokens[2 + beams + 6];
    if (!parse_finite(ts, &s.timestamp_s)) {
      return make_error(where + "ipc_timestamp: not a finite number: '" + printable(ts.str()) + "'");
    }
    double logger_ts = 0.0;
    const Token& lts = tokens[2 + beams + 8];
    if (!parse_finite(lts, &logger_ts)) {
      return make_error(where + "logger_timestamp: not a finite number: '" + printable(lts.str()) + "'");
    }
  }
  return log;
}

}  // namespace adit
