#include "runtime/fault_injection.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace adit {

bool parse_stage_name(const std::string& name, StageId& out) {
  const std::size_t i = stage_position(std::string_view(name));
  if (i >= kFrameStageCount) return false;
  out = kFrameStages[i].id;
  return true;
}

Expected<FaultInjection> parse_fault_injection(const std::string& spec) {
  const std::string where = "--inject-overrun \"" + spec + "\": ";
  const std::size_t a = spec.find(':');
  const std::size_t b = a == std::string::npos ? a : spec.find(':', a + 1);
  if (b == std::string::npos || spec.find(':', b + 1) != std::string::npos) {
    return make_error(where + "expected STAGE:EVERY:MS, e.g. esdt:10:50");
  }
  FaultInjection f;
  const std::string stage = spec.substr(0, a);
  if (!parse_stage_name(stage, f.stage)) {
    std::string names;
    for (const StageInfo& st : kFrameStages) names += std::string(names.empty() ? "" : ", ") + st.name;
    return make_error(where + "stage \"" + stage + "\": must be one of " + names);
  }
  const std::string every = spec.substr(a + 1, b - a - 1);
  errno = 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(every.c_str(), &end, 10);
  if (every.empty() || every[0] == '-' || *end != '\0' || errno != 0 || n < 1 || n > UINT32_MAX) {
    return make_error(where + "EVERY \"" + every + "\": must be an integer >= 1");
  }
  f.every = static_cast<uint32_t>(n);
  const std::string ms = spec.substr(b + 1);
  errno = 0;
  const double v = std::strtod(ms.c_str(), &end);
  if (ms.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < 0.0) {
    return make_error(where + "MS \"" + ms + "\": must be a finite number >= 0");
  }
  f.extra_ms = v;
  return f;
}

}  // namespace adit
