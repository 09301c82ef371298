#include "tools/adit/report_files.h"

#include <time.h>

#include <cmath>
#include <cstdio>

#include "tools/adit/child_process.h"

namespace adit::cli {

std::string utc_stamp() {
  const time_t now = time(nullptr);
  tm t{};
  gmtime_r(&now, &t);
  char buf[32];
  strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &t);
  return buf;
}

Expected<std::string> make_report_dir(const std::string& out_dir, const char* kind) {
  const std::string dir = out_dir.empty() ? std::string("reports/") + kind + "-" + utc_stamp() : out_dir;
  if (Status made = make_dirs(dir); !made) return make_error(made.error().message);
  return dir;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace adit::cli
