// Threshold stage (paper Eq. 3): every input value against the rule, edges and bad input.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "memory/grid.h"
#include "stages/threshold.h"

namespace adit {
namespace {

// The rule, written out independently of the stage's lookup table.
uint8_t expected_flag(unsigned v, int t, bool unknown_occupied) {
  if (v == 255) return unknown_occupied ? 1 : 0;
  if (v > 100) return 1;  // bad input: the safe side
  return static_cast<int>(v) > t ? 1 : 0;
}

// One voxel per value 0..255 in a 16 x 4 x 4 grid.
Grid<uint8_t> all_values() {
  Grid<uint8_t> grid(GridShape{16, 4, 4});
  for (unsigned v = 0; v < 256; ++v) grid[v] = static_cast<uint8_t>(v);
  return grid;
}

ThresholdStage make(int t, bool unknown_occupied) {
  ThresholdConfig c;
  c.occupied_above = t;
  c.unknown_is_occupied = unknown_occupied;
  auto s = ThresholdStage::create(c);
  EXPECT_TRUE(s.has_value());
  return std::move(s).value();
}

TEST(Threshold, EveryValueAgainstTheRule) {
  const Grid<uint8_t> in = all_values();
  for (int t : {0, 1, 50, 70, 99, 100}) {
    for (bool unknown_occupied : {false, true}) {
      const ThresholdStage stage = make(t, unknown_occupied);
      Grid<uint8_t> out(in.shape());
      out.fill(7);
      const ThresholdResult r = stage.step(in.view(), out.view());
      std::size_t occupied = 0;
      for (unsigned v = 0; v < 256; ++v) {
        const uint8_t want = expected_flag(v, t, unknown_occupied);
        ASSERT_EQ(out[v], want) << "value " << v << " T " << t << " unknown_occ " << unknown_occupied;
        occupied += want;
      }
      EXPECT_EQ(r.status, ThresholdStatus::kBadValue);  // 101..254 are present
      EXPECT_EQ(r.bad_values, 154u);                    // 101..254
      EXPECT_EQ(r.first_bad_index, 101u);
      EXPECT_EQ(r.occupied, occupied);
    }
  }
}

TEST(Threshold, DefaultIsPapersSeventyAndUnknownFree) {
  const ThresholdConfig c;
  EXPECT_EQ(c.occupied_above, 70);
  EXPECT_FALSE(c.unknown_is_occupied);
  const ThresholdStage stage = make(70, false);
  Grid<uint8_t> in(GridShape{4, 1, 1});
  in[0] = 70; in[1] = 71; in[2] = 255; in[3] = 0;
  Grid<uint8_t> out(in.shape());
  const ThresholdResult r = stage.step(in.view(), out.view());
  EXPECT_EQ(r.status, ThresholdStatus::kOk);
  EXPECT_EQ(r.bad_values, 0u);
  EXPECT_EQ(r.occupied, 1u);
  EXPECT_EQ(out[0], 0);  // 70 is not > 70
  EXPECT_EQ(out[1], 1);
  EXPECT_EQ(out[2], 0);  // unknown is free, as in the paper
  EXPECT_EQ(out[3], 0);
}

TEST(Threshold, EdgeThresholds) {
  Grid<uint8_t> in(GridShape{101, 1, 1});
  for (unsigned v = 0; v <= 100; ++v) in[v] = static_cast<uint8_t>(v);
  Grid<uint8_t> out(in.shape());
  // T = 0: everything but 0 is occupied.
  ThresholdResult r = make(0, false).step(in.view(), out.view());
  EXPECT_EQ(r.status, ThresholdStatus::kOk);
  EXPECT_EQ(r.occupied, 100u);
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 1);
  // T = 100: nothing in 0..100 is occupied.
  r = make(100, false).step(in.view(), out.view());
  EXPECT_EQ(r.status, ThresholdStatus::kOk);
  EXPECT_EQ(r.occupied, 0u);
}

TEST(Threshold, CreateRejectsOutOfRange) {
  for (int t : {-1, 101, -100, 1000}) {
    ThresholdConfig c;
    c.occupied_above = t;
    auto s = ThresholdStage::create(c);
    ASSERT_FALSE(s.has_value()) << t;
    EXPECT_NE(s.error().message.find("occupied_above"), std::string::npos);
    EXPECT_NE(s.error().message.find(std::to_string(t)), std::string::npos);
  }
  for (int t : {0, 100}) {
    ThresholdConfig c;
    c.occupied_above = t;
    EXPECT_TRUE(ThresholdStage::create(c).has_value()) << t;
  }
}

TEST(Threshold, ShapeMismatch) {
  const ThresholdStage stage = make(70, false);
  Grid<uint8_t> in(GridShape{4, 4, 2});
  Grid<uint8_t> out(GridShape{4, 4, 3});
  out.fill(9);
  const ThresholdResult r = stage.step(in.view(), out.view());
  EXPECT_EQ(r.status, ThresholdStatus::kShapeMismatch);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], 9);  // untouched
  Grid<uint8_t> same_voxels(GridShape{8, 4, 1});  // 32 voxels like `in`, other shape
  EXPECT_EQ(stage.step(in.view(), same_voxels.view()).status, ThresholdStatus::kShapeMismatch);
}

TEST(Threshold, SingleBadValueIsCountedAndMarkedOccupied) {
  const ThresholdStage stage = make(70, false);
  Grid<uint8_t> in(GridShape{5, 5, 5});
  in.fill(10);
  in[77] = 180;
  in[99] = 101;
  Grid<uint8_t> out(in.shape());
  const ThresholdResult r = stage.step(in.view(), out.view());
  EXPECT_EQ(r.status, ThresholdStatus::kBadValue);
  EXPECT_EQ(r.bad_values, 2u);
  EXPECT_EQ(r.first_bad_index, 77u);
  EXPECT_EQ(r.occupied, 2u);
  EXPECT_EQ(out[77], 1);
  EXPECT_EQ(out[99], 1);
}

}  // namespace
}  // namespace adit
