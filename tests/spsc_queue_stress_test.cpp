// SpscQueue (memory/spsc_queue.h) under two real threads: every value arrives once, in
// order, intact, across many wrap-arounds of small and large capacities.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "memory/spsc_queue.h"

namespace adit {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr uint64_t kItems = 300'000;
#else
constexpr uint64_t kItems = 5'000'000;
#endif

struct Item {
  uint64_t seq = 0;
  uint64_t check = 0;  // ~seq * constant: a torn element shows as a mismatch
  uint8_t pad[40] = {};
};

class SpscStress : public ::testing::TestWithParam<std::size_t> {};

TEST_P(SpscStress, EveryItemOnceInOrder) {
  SpscQueue<Item> queue(GetParam());
  uint64_t bad = 0;
  uint64_t received = 0;
  std::thread consumer([&] {
    Item item;
    uint64_t expect = 0;
    while (expect < kItems) {
      if (!queue.try_pop(item)) {
        std::this_thread::yield();
        continue;
      }
      if (item.seq != expect || item.check != ~(item.seq * 0x2545F4914F6CDD1Dull) ||
          item.pad[item.seq % 40] != static_cast<uint8_t>(item.seq)) {
        ++bad;
      }
      expect = item.seq + 1;  // resynchronise so one error is counted once
      ++received;
    }
  });
  for (uint64_t i = 0; i < kItems; ++i) {
    Item item;
    item.seq = i;
    item.check = ~(i * 0x2545F4914F6CDD1Dull);
    item.pad[i % 40] = static_cast<uint8_t>(i);
    while (!queue.try_push(item)) std::this_thread::yield();
  }
  consumer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(received, kItems);
  Item left;
  EXPECT_FALSE(queue.try_pop(left));
}

INSTANTIATE_TEST_SUITE_P(Capacities, SpscStress, ::testing::Values(1, 2, 3, 64, 1024));

TEST(SpscQueue, FullAndEmptyAreReported) {
  SpscQueue<int> queue(2);
  EXPECT_EQ(queue.capacity(), 2u);
  int v = 0;
  EXPECT_FALSE(queue.try_pop(v));
  EXPECT_TRUE(queue.try_push(1));
  EXPECT_TRUE(queue.try_push(2));
  EXPECT_FALSE(queue.try_push(3));
  EXPECT_EQ(queue.size_approx(), 2u);
  EXPECT_TRUE(queue.try_pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(queue.try_push(3));
  EXPECT_TRUE(queue.try_pop(v));
  EXPECT_EQ(v, 2);
  EXPECT_TRUE(queue.try_pop(v));
  EXPECT_EQ(v, 3);
  EXPECT_FALSE(queue.try_pop(v));
}

}  // namespace
}  // namespace adit
