// Scanner: exact grid ray casting against a brute-force ray march written here, the ROS
// angle convention, max range, and seeded noise.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tools/sim/mine_world.h"
#include "tools/sim/scanner.h"
#include "tools/sim/world.h"

namespace adit::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A box of free cells with random rock blobs, band [0, 2).
World random_world(uint32_t seed, int32_t n, double res) {
  auto w = World::create({-1.0, -2.0}, n, n, res);
  std::mt19937 rng(seed);
  for (int32_t y = 2; y < n - 2; ++y)
    for (int32_t x = 2; x < n - 2; ++x) w->set_free(x, y, 0.0F, 2.0F);
  std::uniform_int_distribution<int32_t> pos(0, n - 1);
  std::uniform_int_distribution<int32_t> size(0, 3);
  for (int b = 0; b < n / 3; ++b) {
    const int32_t cx = pos(rng), cy = pos(rng), r = size(rng);
    for (int32_t y = cy - r; y <= cy + r; ++y)
      for (int32_t x = cx - r; x <= cx + r; ++x) w->set_rock(x, y);
  }
  return std::move(*w);
}

// Brute force: march in tiny steps until the world says rock.
double march(const World& w, double x, double y, double z, double dx, double dy, double max_r) {
  constexpr double kStep = 1e-4;
  for (double t = 0.0; t <= max_r; t += kStep) {
    if (w.is_occupied(x + t * dx, y + t * dy, z)) return t;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(SimScanner, CreateRejectsBadConfig) {
  ScannerConfig c;
  c.beams = 0;
  EXPECT_FALSE(Scanner::create(c));
  c = {};
  c.beams = kMaxScanBeams + 1;
  EXPECT_FALSE(Scanner::create(c));
  c = {};
  c.fov_deg = 0.0;
  EXPECT_FALSE(Scanner::create(c));
  c = {};
  c.max_range_m = -1.0;
  EXPECT_FALSE(Scanner::create(c));
  c = {};
  c.range_noise_stddev_m = std::nan("");
  auto r = Scanner::create(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("range_noise_stddev_m"), std::string::npos);
}

TEST(SimScanner, RaysMatchBruteForceMarchOnRandomWorlds) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (uint32_t s = 0; s < 20; ++s) {
    const double res = (s % 2) ? 0.05 : 0.1;
    const World w = random_world(s, 60, res);
    for (int i = 0; i < 200; ++i) {
      const double x = -1.0 + 60 * res * u(rng);
      const double y = -2.0 + 60 * res * u(rng);
      const double a = 2.0 * kPi * u(rng);
      const double z = 2.5 * u(rng) - 0.25;
      const double dx = std::cos(a), dy = std::sin(a);
      const double max_r = 1.0 + 3.0 * u(rng);
      const double fast = Scanner::cast_ray(w, x, y, z, dx, dy, max_r);
      const double slow = march(w, x, y, z, dx, dy, max_r);
      if (std::isinf(slow)) {
        // The march may miss a corner clipped by less than its step; the exact cast not.
        if (!std::isinf(fast)) {
          EXPECT_GE(fast, max_r - res) << s << " " << i;
        }
        continue;
      }
      ASSERT_TRUE(std::isfinite(fast)) << s << " " << i << " slow " << slow;
      EXPECT_LE(fast, slow + 1e-9);
      EXPECT_NEAR(fast, slow, res) << "seed " << s << " ray " << i;
    }
  }
}

TEST(SimScanner, BeamAnglesFollowRosConvention) {
  // Free 4 m x 4 m box around the origin (cells of 0.05 m), walls all round.
  auto w = World::create({-2.0, -2.0}, 80, 80, 0.05);
  ASSERT_TRUE(w);
  for (int32_t y = 0; y < 80; ++y)
    for (int32_t x = 0; x < 80; ++x)
      if (x > 0 && y > 0 && x < 79 && y < 79) w->set_free(x, y, 0.0F, 3.0F);
  auto scanner = Scanner::create({});
  ASSERT_TRUE(scanner);
  LaserScan scan;
  Pose p;
  p.position_m = {0.0, -1.0, 1.0};
  p.yaw_rad = kPi / 2;  // facing +y
  scanner->scan(*w, p, scan);
  ASSERT_EQ(scan.count, 1440U);
  EXPECT_NEAR(scan.angle_min_rad, -120.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(scan.angle_increment_rad, 240.0 / 1440.0 * kPi / 180.0, 1e-15);
  // Beam 720 points straight ahead (+y): the wall at y = 1.95 is 2.95 m away.
  EXPECT_NEAR(scan.ranges_m[720], 2.95, 1e-4);
  // Beam at +90 deg (left, CCW) points to -x: the wall at x = -1.95 is 1.95 m away.
  EXPECT_NEAR(scan.ranges_m[720 + 540], 1.95, 1e-4);
  // Beam at -90 deg (right) points to +x: wall at x = 1.95.
  EXPECT_NEAR(scan.ranges_m[720 - 540], 1.95, 1e-4);
}

TEST(SimScanner, NoHitWithinRangeIsInfinity) {
  auto w = World::create({0.0, 0.0}, 1000, 20, 0.05);  // 50 m x 1 m corridor
  for (int32_t y = 1; y < 19; ++y)
    for (int32_t x = 1; x < 999; ++x) w->set_free(x, y, 0.0F, 2.0F);
  ScannerConfig c;
  c.max_range_m = 20.0;
  auto scanner = Scanner::create(c);
  LaserScan scan;
  Pose p;
  p.position_m = {1.0, 0.5, 1.0};
  scanner->scan(*w, p, scan);
  EXPECT_TRUE(std::isinf(scan.ranges_m[720]));
  EXPECT_GT(scan.ranges_m[720], 0.0F);
  // A vehicle inside rock reads 0 (invalid beams), never garbage.
  p.position_m = {-5.0, 0.5, 1.0};
  scanner->scan(*w, p, scan);
  EXPECT_EQ(scan.ranges_m[0], 0.0F);
}

TEST(SimScanner, ScanAtVehicleHeightSeesLowCeilings) {
  // Corridor along +x; beyond x = 2 m the ceiling drops to 0.8 m: a scan at 1 m hits it.
  auto w = World::create({0.0, 0.0}, 100, 20, 0.05);
  for (int32_t y = 1; y < 19; ++y)
    for (int32_t x = 1; x < 99; ++x) w->set_free(x, y, 0.0F, x < 40 ? 2.0F : 0.8F);
  Pose p;
  p.position_m = {0.5, 0.5, 1.0};
  EXPECT_NEAR(Scanner::cast_ray(*w, 0.5, 0.5, 1.0, 1.0, 0.0, 20.0), 1.5, 1e-9);
  EXPECT_NEAR(Scanner::cast_ray(*w, 0.5, 0.5, 0.5, 1.0, 0.0, 20.0), 4.45, 1e-9);
}

TEST(SimScanner, NoiseIsSeededAndCentred) {
  MineWorldConfig mc;
  auto m = build_mine_world(mc);
  ASSERT_TRUE(m);
  ScannerConfig exact_c;
  ScannerConfig noisy_c;
  noisy_c.range_noise_stddev_m = 0.03;
  noisy_c.noise_seed = 9;
  auto exact = Scanner::create(exact_c);
  auto noisy_a = Scanner::create(noisy_c);
  auto noisy_b = Scanner::create(noisy_c);
  LaserScan e, a, b;
  const Pose p = m->world.start();
  exact->scan(m->world, p, e);
  noisy_a->scan(m->world, p, a);
  noisy_b->scan(m->world, p, b);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (uint32_t i = 0; i < e.count; ++i) {
    EXPECT_EQ(a.ranges_m[i], b.ranges_m[i]);  // same seed, same noise
    if (!std::isfinite(e.ranges_m[i])) continue;
    const double d = static_cast<double>(a.ranges_m[i]) - static_cast<double>(e.ranges_m[i]);
    sum += d;
    sum2 += d * d;
    ++n;
  }
  ASSERT_GT(n, 500);
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.03, 0.006);
}

}  // namespace
}  // namespace adit::sim
