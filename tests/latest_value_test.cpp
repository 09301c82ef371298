// LatestValue: the reader sees nothing before the first publish, then always the newest
// value published before its take(); values it never took are skipped, not queued; a
// prototype sizes all three buffers; writer and reader never see the same buffer.
#include "memory/latest_value.h"

#include <gtest/gtest.h>

#include <vector>

namespace adit {
namespace {

TEST(LatestValue, NothingToTakeBeforeTheFirstPublish) {
  LatestValue<int> v;
  EXPECT_FALSE(v.take());
  EXPECT_FALSE(v.has_value());
  EXPECT_EQ(v.published(), 0U);
}

TEST(LatestValue, TakesTheNewestAndSkipsTheOnesNeverTaken) {
  LatestValue<int> v;
  for (int i = 1; i <= 5; ++i) {
    v.back() = i;
    v.publish();
  }
  ASSERT_TRUE(v.take());
  EXPECT_EQ(v.front(), 5);
  EXPECT_FALSE(v.take());  // nothing new: front() kept
  EXPECT_EQ(v.front(), 5);
  v.back() = 6;
  v.publish();
  ASSERT_TRUE(v.take());
  EXPECT_EQ(v.front(), 6);
  EXPECT_EQ(v.published(), 6U);
  EXPECT_TRUE(v.has_value());
}

TEST(LatestValue, WriterAndReaderNeverShareABuffer) {
  LatestValue<int> v;
  for (int i = 0; i < 100; ++i) {
    v.back() = i;
    v.publish();
    if (i % 3 == 0) {
      ASSERT_TRUE(v.take());
      EXPECT_NE(&v.front(), &v.back());
      EXPECT_EQ(v.front(), i);
    }
  }
}

TEST(LatestValue, EveryBufferIsACopyOfThePrototype) {
  const std::vector<float> prototype(1440, 0.0F);
  LatestValue<std::vector<float>> v(prototype);
  EXPECT_EQ(v.back().size(), 1440U);
  EXPECT_EQ(v.front().size(), 1440U);
  const float* storage = v.back().data();
  v.back()[7] = 3.0F;
  v.publish();
  ASSERT_TRUE(v.take());
  EXPECT_EQ(v.front()[7], 3.0F);
  EXPECT_EQ(v.front().data(), storage);  // the same buffer handed over, not a copy
}

}  // namespace
}  // namespace adit
