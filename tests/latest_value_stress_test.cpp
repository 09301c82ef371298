// LatestValue with two real threads (also run under ThreadSanitizer: label concurrency):
// the writer publishes a record whose every word is its sequence number; the reader, on
// another thread, must only ever see whole records (no torn reads) and sequence numbers
// that never go backwards, and must end on the last one published.
#include "memory/latest_value.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

namespace adit {
namespace {

struct Record {
  uint64_t seq = 0;
  std::array<uint64_t, 61> words{};  // about 500 bytes: a copy takes a while
};

TEST(LatestValueStress, WholeRecordsInOrderUnderTwoThreads) {
  constexpr uint64_t kRecords = 200000;
  LatestValue<Record> value;
  std::atomic<bool> done{false};
  uint64_t taken = 0;
  uint64_t last = 0;
  bool torn = false;
  bool backwards = false;
  std::thread reader([&] {
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      if (value.take()) {
        const Record& r = value.front();
        for (uint64_t w : r.words) torn = torn || w != r.seq;
        backwards = backwards || r.seq < last;
        last = r.seq;
        ++taken;
      }
      if (finished && !value.take()) break;
    }
    // A take after `finished` may have found one more; check it too.
    const Record& r = value.front();
    for (uint64_t w : r.words) torn = torn || w != r.seq;
    if (r.seq > last) last = r.seq;
  });
  for (uint64_t s = 1; s <= kRecords; ++s) {
    Record& r = value.back();
    r.seq = s;
    r.words.fill(s);
    value.publish();
  }
  done.store(true, std::memory_order_release);
  reader.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, kRecords);
  EXPECT_GT(taken, 0U);
  EXPECT_EQ(value.published(), kRecords);
}

}  // namespace
}  // namespace adit
