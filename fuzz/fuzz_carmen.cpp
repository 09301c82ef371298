// libFuzzer target: CARMEN FLASER log reader.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/carmen_log.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = adit::fuzz::write_file("input.log", data, size);
  adit::Expected<adit::CarmenLog> log = adit::load_carmen_log(path);
  if (log) {
    for (const adit::CarmenScan& s : log->scans) {
      if (s.scan.count < 2 || s.scan.count > adit::kMaxScanBeams || !std::isfinite(s.timestamp_s)) {
        __builtin_trap();
      }
      for (uint32_t i = 0; i < s.scan.count; ++i) {
        if (!(s.scan.ranges_m[i] >= 0.0F)) __builtin_trap();  // finite >= 0 or +inf
      }
    }
  }
  return 0;
}
