// Placeholder; the scan file loader replaces this file.
#include "platform/scan_file.h"

namespace adit {
Expected<std::vector<ScanRecord>> load_scan_file(const std::string& path) {
  return make_error(path + ": scan loader not built yet");
}
}  // namespace adit
