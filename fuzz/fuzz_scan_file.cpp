// libFuzzer target: scan text file loader (`adit endpoint` input).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/scan_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = adit::fuzz::write_file("input.scans", data, size);
  adit::Expected<std::vector<adit::ScanRecord>> scans = adit::load_scan_file(path);
  if (scans) {
    for (const adit::ScanRecord& r : *scans) {
      if (r.scan.count > adit::kMaxScanBeams || r.line < 1 || !std::isfinite(r.pose.yaw_rad) ||
          !std::isfinite(r.scan.angle_min_rad) || !std::isfinite(r.scan.angle_increment_rad)) {
        __builtin_trap();
      }
    }
  }
  return 0;
}
