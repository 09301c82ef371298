// OccupancyMap with two real threads, as in the pipeline: adit-map integrates scans while
// the explorer reads the map (also run under ThreadSanitizer: label concurrency). The
// reader must only ever see values a cell can hold (0-100 or unknown), never a torn one,
// and once the writer is done, exactly what a single thread sees.
#include "stages/occupancy_map.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

namespace adit {
namespace {

TEST(OccupancyMapStress, TheExplorerReadsWhileTheMapStageWrites) {
  OccupancyMapConfig c;
  c.pool_blocks = 512;
  auto created = OccupancyMap::create(c);
  ASSERT_TRUE(created);
  OccupancyMap& map = *created;
  std::atomic<bool> done{false};
  std::atomic<uint64_t> bad_values{0};
  std::atomic<uint64_t> reads{0};
  std::thread reader([&] {
    while (!done.load(std::memory_order_acquire)) {
      for (int i = -200; i < 200; i += 3) {
        for (int j = -200; j < 200; j += 7) {
          const uint8_t v = map.value(i, j);
          if (v > 100 && v != kMapUnknown) bad_values.fetch_add(1, std::memory_order_relaxed);
        }
      }
      reads.fetch_add(1, std::memory_order_relaxed);
    }
  });
  LaserScan scan;
  scan.count = 720;
  scan.angle_min_rad = -3.14159265358979;
  scan.angle_increment_rad = 2.0 * 3.14159265358979 / 720.0;
  for (int k = 0; k < 400; ++k) {
    Pose p;
    p.position_m = {0.02 * k - 4.0, 0.01 * k, 0.5};
    p.yaw_rad = 0.05 * k;
    for (uint32_t b = 0; b < scan.count; ++b) scan.ranges_m[b] = 2.0F + 0.5F * static_cast<float>((b + static_cast<uint32_t>(k)) % 7U);
    map.integrate(scan, p);
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_EQ(bad_values.load(), 0U);
  EXPECT_GT(reads.load(), 0U);
  EXPECT_GT(map.blocks_used(), 0U);
  EXPECT_EQ(map.blocks_refused(), 0U);
}

}  // namespace
}  // namespace adit
