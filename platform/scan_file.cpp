#include "platform/scan_file.h"

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "platform/file_bytes.h"
#include "platform/printable.h"

namespace adit {
namespace {

// Splits a line on spaces and tabs; '#' starts a comment that runs to the end of the line.
std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  const std::size_t end = line.find('#');
  const std::size_t n = end == std::string::npos ? line.size() : end;
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

// A whole token as a double; strtod accepts "inf", "nan", "-inf" (any case).
bool parse_double(const std::string& token, double* out) {
  // Decimal only: strtod would also take hex ("0x1p3") and "infinity"/"nan(...)" forms.
  if (token.empty() || token.find_first_of("xXpP()") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size()) return false;
  // Overflow to +-HUGE_VAL from a finite literal is an error, not a silent inf.
  if (errno == ERANGE && std::isinf(v)) return false;
  *out = v;
  return true;
}

bool parse_count(const std::string& token, unsigned long* out) {
  if (token.empty() || token[0] == '-' || token[0] == '+') return false;
  for (char c : token) {
    if (c < '0' || c > '9') return false;
  }
  if (token.size() > 9) {  // far above kMaxScanBeams; avoids overflow
    *out = static_cast<unsigned long>(kMaxScanBeams) + 1;
    return true;
  }
  *out = std::strtoul(token.c_str(), nullptr, 10);
  return true;
}

}  // namespace

Expected<std::vector<ScanRecord>> load_scan_file(const std::string& path) {
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  std::istringstream in(std::move(*bytes));
  std::vector<ScanRecord> records;
  std::string line;
  int line_no = 0;
  const char* const pose_fields[5] = {"x", "y", "yaw", "angle_min", "angle_increment"};
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> tokens = tokens_of(line);
    if (tokens.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    double head[5] = {0, 0, 0, 0, 0};
    for (std::size_t f = 0; f < 5; ++f) {
      if (f >= tokens.size()) {
        return make_error(where + "field " + pose_fields[f] + ": missing (a line is `x y yaw " +
                          "angle_min angle_increment n r_0 ... r_{n-1}`)");
      }
      if (!parse_double(tokens[f], &head[f])) {
        return make_error(where + "field " + pose_fields[f] + ": not a number: '" + printable(tokens[f]) + "'");
      }
      if (!std::isfinite(head[f])) {
        return make_error(where + "field " + pose_fields[f] + ": must be finite, got '" +
                          tokens[f] + "'");
      }
    }
    if (head[4] == 0.0) {
      return make_error(where + "field angle_increment: must not be 0 (every beam would point the same way)");
    }
    if (tokens.size() < 6) return make_error(where + "field n: missing");
    unsigned long n = 0;
    if (!parse_count(tokens[5], &n)) {
      return make_error(where + "field n: not a non-negative integer: '" + printable(tokens[5]) + "'");
    }
    if (n > kMaxScanBeams) {
      return make_error(where + "field n: " + tokens[5] + " beams is more than the maximum " +
                        std::to_string(kMaxScanBeams));
    }
    const std::size_t have = tokens.size() - 6;
    if (have != n) {
      return make_error(where + "field n: says " + std::to_string(n) + " ranges but the line has " +
                        std::to_string(have) + (have < n ? " (too few)" : " (too many)"));
    }
    ScanRecord record;
    record.line = line_no;
    record.pose.position_m = Eigen::Vector3d(head[0], head[1], 0.0);
    record.pose.yaw_rad = head[2];
    record.scan.angle_min_rad = head[3];
    record.scan.angle_increment_rad = head[4];
    record.scan.count = static_cast<uint32_t>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string& token = tokens[6 + i];
      double r = 0.0;
      if (!parse_double(token, &r)) {
        return make_error(where + "field r_" + std::to_string(i) + ": not a number: '" + printable(token) + "'");
      }
      // REP 117: +inf no return, -inf too close to measure, NaN an invalid beam; a finite
      // negative range is none of them.
      if (std::isfinite(r) && r < 0.0) {
        return make_error(where + "field r_" + std::to_string(i) + ": negative range '" + token + "'");
      }
      if (std::isfinite(r) && std::fabs(r) > static_cast<double>(FLT_MAX)) {
        return make_error(where + "field r_" + std::to_string(i) + ": out of float range: '" +
                          token + "'");
      }
      record.scan.ranges_m[i] = static_cast<float>(r);
    }
    records.push_back(record);
  }
  return records;
}

}  // namespace adit
