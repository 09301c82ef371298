#pragma once
// Scan text files for `adit endpoint`: one scan a line,
//   x y yaw angle_min angle_increment n r_0 ... r_{n-1}
// (metres, radians; "inf" and "nan" allowed as ranges). Blank lines and '#' comments skip.
#include <string>
#include <vector>

#include "memory/expected.h"
#include "memory/laser_scan.h"
#include "memory/pose.h"

namespace adit {

struct ScanRecord {
  Pose pose{};
  LaserScan scan{};
  int line = 0;  // 1-based line number in the file
};

// Errors name the file, the line and the field ("scans.txt:12: field n: ...").
Expected<std::vector<ScanRecord>> load_scan_file(const std::string& path);

}  // namespace adit
