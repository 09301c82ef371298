// The synthetic frame kinds (tools/sim/frame_kinds.h): names round-trip, frames are
// seeded and of the requested size, and each kind has the content its name promises.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "tools/sim/frame_kinds.h"

namespace adit::sim {
namespace {

double occupied_fraction(const std::vector<uint8_t>& occ) {
  std::size_t n = 0;
  for (uint8_t v : occ) n += v != 0 ? 1 : 0;
  return occ.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(occ.size());
}

TEST(FrameKinds, NamesRoundTripAndAreDistinct) {
  std::vector<std::string> seen;
  for (int k = 0; k < kFrameKindCount; ++k) {
    const FrameKind kind = all_frame_kinds()[k];
    const std::string name = frame_kind_name(kind);
    FrameKind back{};
    ASSERT_TRUE(parse_frame_kind(name, &back)) << name;
    EXPECT_EQ(back, kind) << name;
    for (const std::string& s : seen) EXPECT_NE(s, name);
    seen.push_back(name);
  }
  FrameKind untouched = FrameKind::kOffice;
  EXPECT_FALSE(parse_frame_kind("no_such_kind", &untouched));
  EXPECT_EQ(untouched, FrameKind::kOffice);
}

TEST(FrameKinds, SizedSeededAndOnlyZeroOrOne) {
  for (int k = 0; k < kFrameKindCount; ++k) {
    const FrameKind kind = all_frame_kinds()[k];
    const std::vector<uint8_t> a = make_kind_frame(kind, 20, 7);
    ASSERT_EQ(a.size(), 20u * 20u * 20u) << frame_kind_name(kind);
    EXPECT_EQ(a, make_kind_frame(kind, 20, 7)) << frame_kind_name(kind);
    for (uint8_t v : a) ASSERT_LE(v, 1) << frame_kind_name(kind);
  }
  EXPECT_NE(make_kind_frame(FrameKind::kRandom20, 20, 1), make_kind_frame(FrameKind::kRandom20, 20, 2));
  EXPECT_TRUE(make_kind_frame(FrameKind::kForest, 0).empty());
}

TEST(FrameKinds, ContentMatchesTheName) {
  EXPECT_EQ(occupied_fraction(make_kind_frame(FrameKind::kAllFree, 30)), 0.0);
  EXPECT_EQ(occupied_fraction(make_kind_frame(FrameKind::kAllOccupied, 30)), 1.0);
  EXPECT_NEAR(occupied_fraction(make_kind_frame(FrameKind::kRandom5, 50)), 0.05, 0.01);
  EXPECT_NEAR(occupied_fraction(make_kind_frame(FrameKind::kRandom20, 50)), 0.20, 0.01);
  EXPECT_NEAR(occupied_fraction(make_kind_frame(FrameKind::kRandom50, 50)), 0.50, 0.01);
  // Blobs lose a little at the faces of the cube: only roughly the named fraction.
  EXPECT_NEAR(occupied_fraction(make_kind_frame(FrameKind::kBlobs1, 50)), 0.01, 0.005);
  EXPECT_NEAR(occupied_fraction(make_kind_frame(FrameKind::kBlobs10, 50)), 0.10, 0.03);
  EXPECT_NEAR(occupied_fraction(make_kind_frame(FrameKind::kBlobs40, 50)), 0.40, 0.06);
  // The three tunnels are one shape turned: the same number of free voxels.
  const double tx = occupied_fraction(make_kind_frame(FrameKind::kTunnelX, 40));
  EXPECT_DOUBLE_EQ(tx, occupied_fraction(make_kind_frame(FrameKind::kTunnelY, 40)));
  EXPECT_DOUBLE_EQ(tx, occupied_fraction(make_kind_frame(FrameKind::kTunnelZ, 40)));
  EXPECT_GT(tx, 0.5);
}

// Office walls are one voxel thick at every resolution: no 2x2 block of wall voxels in a
// horizontal slice between floor and ceiling, except where two walls cross.
TEST(FrameKinds, OfficeWallsAreOneVoxelThick) {
  for (int n : {50, 100}) {
    const std::vector<uint8_t> occ = make_kind_frame(FrameKind::kOffice, n);
    const auto at = [&](int x, int y, int z) {
      return occ[(static_cast<std::size_t>(z) * static_cast<std::size_t>(n) + static_cast<std::size_t>(y)) *
                     static_cast<std::size_t>(n) + static_cast<std::size_t>(x)] != 0;
    };
    const int z = n / 2;
    int thick = 0;
    for (int y = 0; y + 1 < n; ++y) {
      for (int x = 0; x + 1 < n; ++x) {
        thick += at(x, y, z) && at(x + 1, y, z) && at(x, y + 1, z) && at(x + 1, y + 1, z) ? 1 : 0;
      }
    }
    EXPECT_EQ(thick, 0) << n;
    EXPECT_GT(occupied_fraction(occ), 0.02) << n;
  }
}

}  // namespace
}  // namespace adit::sim
