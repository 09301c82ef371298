#include "platform/read_limits.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace adit {
namespace {

uint64_t read_knob() {
  const char* v = std::getenv(kMaxInputEnv);
  if (v == nullptr || *v == '\0') return kDefaultMaxInputMb;
  char* end = nullptr;
  const unsigned long long mb = std::strtoull(v, &end, 10);
  if (end == v || *end != '\0' || mb == 0 || mb > 65536) {
    std::fprintf(stderr, "adit: %s=%s is not a whole number of MB in 1..65536; using %llu\n", kMaxInputEnv, v,
                 static_cast<unsigned long long>(kDefaultMaxInputMb));
    return kDefaultMaxInputMb;
  }
  return mb;
}

std::string megabytes(uint64_t bytes) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

uint64_t max_input_bytes() {
  static const uint64_t mb = read_knob();
  return mb * 1024 * 1024;
}

Status check_input_size(const std::string& path, uint64_t bytes, const char* what) {
  const uint64_t limit = max_input_bytes();
  if (bytes <= limit) return {};
  return make_error(path + ": " + what + " of " + megabytes(bytes) + " is over the " +
                    std::to_string(limit / (1024 * 1024)) + " MB input limit (raise it with " + kMaxInputEnv +
                    "=MB)");
}

}  // namespace adit
