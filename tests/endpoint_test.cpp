// End-point stage (paper Eq. 1-2): the paper's three tunnel shapes on ray-cast scans,
// random scans against an independent reference, the low-pass filter and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "stages/endpoint.h"
#include "tests/tests_support/test_support.h"

// The project's allocation hooks (every operator new and malloc call counted, per thread),
// so that a test can prove a step allocates nothing.
#include "platform/rt/alloc_hooks.inc"

namespace {
long heap_allocations_here() { return static_cast<long>(adit::rt::thread_heap_allocations()); }
}  // namespace

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// --- A tiny 2D world of wall segments and a ray caster (the test's own sensor model) ---
struct Segment {
  double x0, y0, x1, y1;
};

// Range from (px, py) along angle a to the nearest segment, +inf beyond max_range.
double cast(const std::vector<Segment>& walls, double px, double py, double a, double max_range) {
  const double dx = std::cos(a);
  const double dy = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& w : walls) {
    const double ex = w.x1 - w.x0;
    const double ey = w.y1 - w.y0;
    const double denom = dx * ey - dy * ex;
    if (std::fabs(denom) < 1e-12) continue;
    const double qx = w.x0 - px;
    const double qy = w.y0 - py;
    const double t = (qx * ey - qy * ex) / denom;  // along the ray
    const double u = (qx * dy - qy * dx) / denom;  // along the segment
    if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) best = t;
  }
  return best > max_range ? std::numeric_limits<double>::infinity() : best;
}

// The paper's scanner: 1440 beams over 240 degrees, beam 0 at -120 degrees, 20 m range.
std::unique_ptr<LaserScan> scan_world(const std::vector<Segment>& walls, double px, double py,
                                      double yaw) {
  auto scan = std::make_unique<LaserScan>();
  scan->count = 1440;
  scan->angle_min_rad = -120.0 * kDeg;
  scan->angle_increment_rad = 240.0 / 1440.0 * kDeg;
  for (uint32_t i = 0; i < scan->count; ++i) {
    const double a = yaw + scan->angle_min_rad + i * scan->angle_increment_rad;
    scan->ranges_m[i] = static_cast<float>(cast(walls, px, py, a, 20.0));
  }
  return scan;
}

// Tunnels 2 m wide (y in [-1, 1]) along +x; side branches 2 m wide at x in [1, 3].
std::vector<Segment> straight_tunnel() { return {{-10, 1, 40, 1}, {-10, -1, 40, -1}}; }
std::vector<Segment> right_opening() {
  return {{-10, 1, 40, 1}, {-10, -1, 1, -1}, {3, -1, 40, -1}, {1, -1, 1, -40}, {3, -1, 3, -40}};
}
std::vector<Segment> four_way_junction() {
  return {{-10, 1, 1, 1},   {3, 1, 40, 1},   {1, 1, 1, 40},    {3, 1, 3, 40},
          {-10, -1, 1, -1}, {3, -1, 40, -1}, {1, -1, 1, -40}, {3, -1, 3, -40}};
}

// --- Independent reference: all S_k first, then the candidate set, then its maximum k ---
struct Reference {
  bool found = false;
  int k = -1;
  double s = 0.0;
  double x = 0.0;
  double y = 0.0;
  std::vector<int> candidates;
};

Reference reference(const LaserScan& scan, const Pose& pose, const EndpointConfig& c) {
  Reference ref;
  const int K = static_cast<int>(c.samples);
  const int stride = static_cast<int>(scan.count) / K;
  std::vector<double> S(static_cast<std::size_t>(K), std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < K; ++k) {
    const double sigma = static_cast<double>(scan.ranges_m[static_cast<std::size_t>(k * stride)]);
    if (std::isnan(sigma)) continue;                // invalid beam
    if (sigma <= 0.0) continue;                     // invalid beam (also -inf)
    if (sigma == std::numeric_limits<double>::infinity()) {
      S[static_cast<std::size_t>(k)] = c.horizon_m;
    } else if (c.horizon_m - 1.0 <= sigma && sigma <= c.max_range_m) {
      S[static_cast<std::size_t>(k)] = c.horizon_m - 1.0;
    } else {
      S[static_cast<std::size_t>(k)] = sigma;
    }
  }
  for (int k = 0; k < K; ++k) {
    const double v = S[static_cast<std::size_t>(k)];
    if (!std::isnan(v) && v >= c.horizon_m - 1.0) ref.candidates.push_back(k);
  }
  if (ref.candidates.empty()) return ref;
  ref.found = true;
  ref.k = ref.candidates.back();
  ref.s = S[static_cast<std::size_t>(ref.k)];
  const double a = pose.yaw_rad + scan.angle_min_rad + (ref.k * stride) * scan.angle_increment_rad;
  ref.x = pose.position_m.x() + ref.s * std::cos(a);
  ref.y = pose.position_m.y() + ref.s * std::sin(a);
  return ref;
}

EndpointStage make_stage(EndpointConfig config) {
  auto stage = EndpointStage::create(config);
  EXPECT_TRUE(stage.has_value()) << (stage ? "" : stage.error().message);
  return std::move(stage).value();
}

EndpointConfig no_filter() {
  EndpointConfig c;
  c.lpf_time_constant_s = 0.0;
  return c;
}

Pose pose_at(double x, double y, double yaw) {
  Pose p;
  p.position_m = Eigen::Vector3d(x, y, 0.0);
  p.yaw_rad = yaw;
  return p;
}

bool inside_tunnels(const Eigen::Vector2d& p, bool left_branch, bool right_branch) {
  const bool main = p.y() > -1.0 && p.y() < 1.0;
  const bool up = left_branch && p.x() > 1.0 && p.x() < 3.0 && p.y() >= 1.0;
  const bool down = right_branch && p.x() > 1.0 && p.x() < 3.0 && p.y() <= -1.0;
  return main || up || down;
}

// --- The paper's three shapes (Fig. 3), vehicle at the junction centre (2, 0), heading +x ---

TEST(EndpointShapes, StraightTunnelPicksAPointAheadInTheTunnel) {
  auto stage = make_stage(no_filter());
  const Pose pose = pose_at(2.0, 0.0, 0.0);
  auto scan = scan_world(straight_tunnel(), 2.0, 0.0, 0.0);
  const EndpointResult r = stage.step(*scan, pose, 0.1);
  ASSERT_EQ(r.status, EndpointStatus::kOk);
  // Samples are 5 degrees apart (k = 24 is straight ahead). At 10 degrees the wall 1 m to
  // the left is 5.76 m away, within [l - 1, l_max], so S = l - 1 = 4 m; at 15 degrees it is
  // 3.86 m, not a candidate. So the left-most candidate ahead is k = 26.
  EXPECT_EQ(r.sample_index, 26);
  EXPECT_EQ(r.beam_index, 26 * 30);
  EXPECT_DOUBLE_EQ(r.selected_range_m, 4.0);
  EXPECT_NEAR(r.raw_m.x(), 2.0 + 4.0 * std::cos(10.0 * kDeg), 1e-9);
  EXPECT_NEAR(r.raw_m.y(), 4.0 * std::sin(10.0 * kDeg), 1e-9);
  EXPECT_TRUE(inside_tunnels(r.raw_m, false, false));
  EXPECT_GT(r.raw_m.x() - pose.position_m.x(), 3.9);  // ahead, about l - 1 away
  const Reference ref = reference(*scan, pose, no_filter());
  EXPECT_EQ(ref.k, r.sample_index);
  // Candidates are only the samples looking down the tunnel (-10..+10 degrees).
  EXPECT_EQ(ref.candidates, (std::vector<int>{22, 23, 24, 25, 26}));
}

TEST(EndpointShapes, RightOpeningKeepsGoingAhead) {
  auto stage = make_stage(no_filter());
  const Pose pose = pose_at(2.0, 0.0, 0.0);
  auto scan = scan_world(right_opening(), 2.0, 0.0, 0.0);
  const EndpointResult r = stage.step(*scan, pose, 0.1);
  ASSERT_EQ(r.status, EndpointStatus::kOk);
  const Reference ref = reference(*scan, pose, no_filter());
  // The right branch (-100..-80 degrees, k = 4..8) holds candidates too, but the highest k
  // wins: the end-point stays ahead, the same one as in the straight tunnel.
  EXPECT_EQ(ref.candidates, (std::vector<int>{4, 5, 6, 7, 8, 22, 23, 24, 25, 26}));
  EXPECT_EQ(r.sample_index, 26);
  EXPECT_TRUE(inside_tunnels(r.raw_m, false, true));
  EXPECT_GT(r.raw_m.x(), pose.position_m.x());
}

TEST(EndpointShapes, FourWayJunctionTurnsLeft) {
  auto stage = make_stage(no_filter());
  const Pose pose = pose_at(2.0, 0.0, 0.0);
  auto scan = scan_world(four_way_junction(), 2.0, 0.0, 0.0);
  const EndpointResult r = stage.step(*scan, pose, 0.1);
  ASSERT_EQ(r.status, EndpointStatus::kOk);
  const Reference ref = reference(*scan, pose, no_filter());
  // Open left (80..100 degrees, k = 40..44), ahead and right: the left-most one wins.
  EXPECT_EQ(ref.candidates,
            (std::vector<int>{4, 5, 6, 7, 8, 22, 23, 24, 25, 26, 40, 41, 42, 43, 44}));
  EXPECT_EQ(r.sample_index, 44);
  EXPECT_DOUBLE_EQ(r.selected_range_m, 4.0);
  EXPECT_NEAR(r.raw_m.x(), 2.0 + 4.0 * std::cos(100.0 * kDeg), 1e-9);
  EXPECT_NEAR(r.raw_m.y(), 4.0 * std::sin(100.0 * kDeg), 1e-9);
  EXPECT_TRUE(inside_tunnels(r.raw_m, true, true));
  EXPECT_GT(r.raw_m.y(), 1.0);  // inside the left branch
}

TEST(EndpointShapes, RotatedAndTranslatedPoseMovesTheEndPointRigidly) {
  // The same junction seen from a vehicle turned by 30 degrees at another place: the
  // chosen beam is the same and the point transforms with the pose.
  const double yaw = 30.0 * kDeg;
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<Segment> walls;
  for (const Segment& w : four_way_junction()) {
    const double ax = w.x0 - 2.0, bx = w.x1 - 2.0;
    walls.push_back({10.0 + c * ax - s * w.y0, -5.0 + s * ax + c * w.y0,
                     10.0 + c * bx - s * w.y1, -5.0 + s * bx + c * w.y1});
  }
  auto stage = make_stage(no_filter());
  const Pose pose = pose_at(10.0, -5.0, yaw);
  auto scan = scan_world(walls, 10.0, -5.0, yaw);
  const EndpointResult r = stage.step(*scan, pose, 0.1);
  ASSERT_EQ(r.status, EndpointStatus::kOk);
  EXPECT_EQ(r.sample_index, 44);
  EXPECT_NEAR(r.raw_m.x(), 10.0 + 4.0 * std::cos(yaw + 100.0 * kDeg), 1e-9);
  EXPECT_NEAR(r.raw_m.y(), -5.0 + 4.0 * std::sin(yaw + 100.0 * kDeg), 1e-9);
}

TEST(EndpointShapes, DeadEndHasNoCandidate) {
  std::vector<Segment> walls = straight_tunnel();
  walls.push_back({4.5, -1.0, 4.5, 1.0});  // wall 2.5 m ahead
  auto stage = make_stage(no_filter());
  auto scan = scan_world(walls, 2.0, 0.0, 0.0);
  const EndpointResult r = stage.step(*scan, pose_at(2.0, 0.0, 0.0), 0.1);
  EXPECT_EQ(r.status, EndpointStatus::kNoCandidate);
  EXPECT_EQ(r.sample_index, -1);
}

// --- Eq. 1 branch by branch, on hand-made scans ---

std::unique_ptr<LaserScan> uniform_scan(uint32_t n, float value) {
  auto scan = std::make_unique<LaserScan>();
  scan->count = n;
  scan->angle_min_rad = -120.0 * kDeg;
  scan->angle_increment_rad = 240.0 / n * kDeg;
  for (uint32_t i = 0; i < n; ++i) scan->ranges_m[i] = value;
  return scan;
}

TEST(EndpointEquation, BranchesOfEq1) {
  auto stage = make_stage(no_filter());
  const Pose pose = pose_at(0, 0, 0);
  struct Case {
    float range;
    bool candidate;
    double s;
  };
  const Case cases[] = {
      {kInf, true, 5.0},          // no return: l
      {4.0F, true, 4.0},          // l - 1 exactly
      {9.0F, true, 4.0},          // inside [l - 1, l_max]
      {15.0F, true, 4.0},         // l_max exactly
      {15.5F, true, 15.5},        // the last branch as written: beyond l_max keeps its value
      {3.999F, false, 0.0},       // short of l - 1
      {0.5F, false, 0.0},
      {0.0F, false, 0.0},         // invalid
      {-1.0F, false, 0.0},        // invalid
      {-kInf, false, 0.0},        // invalid
      {kNaN, false, 0.0},         // invalid
  };
  for (const Case& c : cases) {
    auto scan = uniform_scan(1440, 0.1F);
    scan->ranges_m[30 * 7] = c.range;  // only sample 7 can be a candidate
    scan->ranges_m[30 * 7 + 1] = kInf;  // a non-sampled beam never matters
    const EndpointResult r = stage.step(*scan, pose, 0.1);
    if (c.candidate) {
      ASSERT_EQ(r.status, EndpointStatus::kOk) << c.range;
      EXPECT_EQ(r.sample_index, 7);
      EXPECT_EQ(r.beam_index, 210);
      EXPECT_DOUBLE_EQ(r.selected_range_m, c.s) << c.range;
      const double a = -120.0 * kDeg + 210.0 * (240.0 / 1440.0 * kDeg);
      EXPECT_NEAR(r.raw_m.x(), c.s * std::cos(a), 1e-9);
      EXPECT_NEAR(r.raw_m.y(), c.s * std::sin(a), 1e-9);
      EXPECT_EQ(r.filtered_m, r.raw_m);
    } else {
      EXPECT_EQ(r.status, EndpointStatus::kNoCandidate) << c.range;
    }
  }
}

TEST(EndpointEquation, StrideIsIntegerDivisionAndHighestKWins) {
  EndpointConfig config = no_filter();
  config.samples = 7;
  auto stage = make_stage(config);
  auto scan = uniform_scan(100, 0.2F);  // stride 100 / 7 = 14; samples at 0, 14, ..., 84
  scan->ranges_m[84] = kInf;
  scan->ranges_m[85] = kInf;  // not a sample
  scan->ranges_m[14] = kInf;
  const EndpointResult r = stage.step(*scan, pose_at(0, 0, 0), 0.1);
  ASSERT_EQ(r.status, EndpointStatus::kOk);
  EXPECT_EQ(r.sample_index, 6);
  EXPECT_EQ(r.beam_index, 84);
  scan->ranges_m[84] = 1.0F;
  const EndpointResult r2 = stage.step(*scan, pose_at(0, 0, 0), 0.1);
  EXPECT_EQ(r2.sample_index, 1);
  EXPECT_EQ(r2.beam_index, 14);
}

TEST(EndpointEquation, UsesTheScansOwnAngles) {
  auto stage = make_stage(no_filter());
  auto scan = uniform_scan(1440, 0.3F);
  scan->angle_min_rad = 0.25;
  scan->angle_increment_rad = -0.001;  // clockwise scanner
  scan->ranges_m[300] = kInf;
  const EndpointResult r = stage.step(*scan, pose_at(1.0, 2.0, 0.5), 0.1);
  ASSERT_EQ(r.status, EndpointStatus::kOk);
  const double a = 0.5 + 0.25 - 300 * 0.001;
  EXPECT_NEAR(r.raw_m.x(), 1.0 + 5.0 * std::cos(a), 1e-12);
  EXPECT_NEAR(r.raw_m.y(), 2.0 + 5.0 * std::sin(a), 1e-12);
}

// --- Random scans and configs against the reference ---

TEST(EndpointRandom, MatchesReference) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked_ok = 0, checked_none = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    EndpointConfig config = no_filter();
    config.samples = 1 + static_cast<uint32_t>(unit(rng) * 100.0);
    config.horizon_m = 1.0 + unit(rng) * 9.0;
    config.max_range_m = config.horizon_m + unit(rng) * 20.0;
    if (trial % 10 == 0) config.max_range_m = config.horizon_m;
    auto stage = make_stage(config);
    auto scan = std::make_unique<LaserScan>();
    scan->count = config.samples + static_cast<uint32_t>(unit(rng) * (kMaxScanBeams - config.samples));
    scan->angle_min_rad = (unit(rng) - 0.5) * 2.0 * kPi;
    scan->angle_increment_rad = (unit(rng) - 0.5) * 0.02;
    const double p_long = unit(rng) * 0.3;  // some scans have no candidate at all
    for (uint32_t i = 0; i < scan->count; ++i) {
      const double u = unit(rng);
      float v;
      if (u < 0.05) v = kInf;
      else if (u < 0.08) v = kNaN;
      else if (u < 0.10) v = -kInf;
      else if (u < 0.12) v = 0.0F;
      else if (u < 0.14) v = -static_cast<float>(unit(rng));
      else if (u < 0.16) v = static_cast<float>(config.horizon_m - 1.0);
      else if (u < 0.18) v = static_cast<float>(config.max_range_m);
      else if (u < 0.18 + p_long) v = static_cast<float>(unit(rng) * 30.0);
      else v = static_cast<float>(unit(rng) * (config.horizon_m - 1.0));
      scan->ranges_m[i] = v;
    }
    const Pose pose = pose_at((unit(rng) - 0.5) * 100.0, (unit(rng) - 0.5) * 100.0,
                              (unit(rng) - 0.5) * 4.0 * kPi);
    const EndpointResult r = stage.step(*scan, pose, 0.1);
    const Reference ref = reference(*scan, pose, config);
    ASSERT_EQ(r.status == EndpointStatus::kOk, ref.found) << "trial " << trial;
    if (!ref.found) {
      EXPECT_EQ(r.status, EndpointStatus::kNoCandidate);
      ++checked_none;
      continue;
    }
    ++checked_ok;
    ASSERT_EQ(r.sample_index, ref.k) << "trial " << trial;
    ASSERT_EQ(r.beam_index, ref.k * static_cast<int>(scan->count / config.samples));
    ASSERT_DOUBLE_EQ(r.selected_range_m, ref.s);
    ASSERT_NEAR(r.raw_m.x(), ref.x, 1e-9);
    ASSERT_NEAR(r.raw_m.y(), ref.y, 1e-9);
  }
  EXPECT_GT(checked_ok, 1000);
  EXPECT_GT(checked_none, 20);
}

// --- The low-pass filter ---

TEST(EndpointFilter, StepResponseFollowsTheTimeConstant) {
  EndpointConfig config;
  config.lpf_time_constant_s = 0.2;
  auto stage = make_stage(config);
  auto scan = uniform_scan(1440, kInf);
  const double dt = 0.01;
  const EndpointResult first = stage.step(*scan, pose_at(0, 0, 0), dt);
  ASSERT_EQ(first.status, EndpointStatus::kOk);
  EXPECT_EQ(first.filtered_m, first.raw_m);  // first step: no history, the raw point
  const Eigen::Vector2d a = first.raw_m;
  // Step: the vehicle jumps by (1, -2) m, so the raw end-point does too.
  const Eigen::Vector2d b = a + Eigen::Vector2d(1.0, -2.0);
  const double alpha = dt / (0.2 + dt);
  EndpointResult r;
  for (int n = 1; n <= 20; ++n) {
    r = stage.step(*scan, pose_at(1.0, -2.0, 0), dt);
    ASSERT_EQ(r.status, EndpointStatus::kOk);
    EXPECT_NEAR((r.raw_m - b).norm(), 0.0, 1e-12);
    const Eigen::Vector2d expected = b + std::pow(1.0 - alpha, n) * (a - b);
    EXPECT_NEAR((r.filtered_m - expected).norm(), 0.0, 1e-9) << n;
  }
  // After one time constant (20 steps of 10 ms) about 1/e of the step remains.
  const double remaining = (r.filtered_m - b).norm() / (a - b).norm();
  EXPECT_NEAR(remaining, std::exp(-1.0), 0.02);
  for (int n = 0; n < 200; ++n) r = stage.step(*scan, pose_at(1.0, -2.0, 0), dt);
  EXPECT_LT((r.filtered_m - b).norm(), 1e-4);  // converged after 11 time constants
}

TEST(EndpointFilter, LongerTimeConstantIsSlower) {
  auto remaining_after = [](double tau) {
    EndpointConfig config;
    config.lpf_time_constant_s = tau;
    auto stage = make_stage(config);
    auto scan = uniform_scan(1440, kInf);
    (void)stage.step(*scan, pose_at(0, 0, 0), 0.1);
    EndpointResult r;
    for (int i = 0; i < 5; ++i) r = stage.step(*scan, pose_at(1, 0, 0), 0.1);
    return (r.filtered_m - r.raw_m).norm();
  };
  EXPECT_LT(remaining_after(0.1), remaining_after(0.5));
  EXPECT_LT(remaining_after(0.5), remaining_after(2.0));
}

TEST(EndpointFilter, OffPassesRaw) {
  auto stage = make_stage(no_filter());
  auto scan = uniform_scan(1440, kInf);
  for (int i = 0; i < 5; ++i) {
    const EndpointResult r = stage.step(*scan, pose_at(i * 3.0, -i * 1.0, i * 0.3), 0.1);
    ASSERT_EQ(r.status, EndpointStatus::kOk);
    EXPECT_EQ(r.filtered_m, r.raw_m);
  }
}

TEST(EndpointFilter, ResetsOnResetCallAndAfterNoEndPoint) {
  EndpointConfig config;
  config.lpf_time_constant_s = 1.0;
  auto stage = make_stage(config);
  auto open = uniform_scan(1440, kInf);
  auto blocked = uniform_scan(1440, 1.0F);
  (void)stage.step(*open, pose_at(0, 0, 0), 0.1);
  EndpointResult r = stage.step(*open, pose_at(5, 0, 0), 0.1);
  EXPECT_GT((r.filtered_m - r.raw_m).norm(), 1.0);  // filtering
  stage.reset();
  r = stage.step(*open, pose_at(10, 0, 0), 0.1);
  EXPECT_EQ(r.filtered_m, r.raw_m);  // restarted by reset()

  r = stage.step(*blocked, pose_at(10, 0, 0), 0.1);
  EXPECT_EQ(r.status, EndpointStatus::kNoCandidate);
  r = stage.step(*open, pose_at(20, 0, 0), 0.1);
  EXPECT_EQ(r.filtered_m, r.raw_m);  // restarted after a step with no end-point

  (void)stage.step(*open, pose_at(25, 0, 0), 0.1);
  LaserScan bad;  // count 0: bad scan
  EXPECT_EQ(stage.step(bad, pose_at(25, 0, 0), 0.1).status, EndpointStatus::kBadScan);
  r = stage.step(*open, pose_at(30, 0, 0), 0.1);
  EXPECT_EQ(r.filtered_m, r.raw_m);  // and after a bad frame

  (void)stage.step(*open, pose_at(35, 0, 0), 0.1);
  r = stage.step(*open, pose_at(40, 0, 0), std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(r.filtered_m, r.raw_m);  // a NaN dt restarts instead of poisoning the state
  r = stage.step(*open, pose_at(41, 0, 0), 0.1);
  EXPECT_TRUE(std::isfinite(r.filtered_m.x()));
  EXPECT_GT((r.filtered_m - r.raw_m).norm(), 0.5);
  r = stage.step(*open, pose_at(41, 0, 0), 0.0);  // dt 0: the filter holds
  EXPECT_TRUE(std::isfinite(r.filtered_m.x()));
}

TEST(EndpointRealTime, StepAllocatesNothing) {
  EndpointConfig config;
  auto stage = make_stage(config);
  auto open = scan_world(four_way_junction(), 2.0, 0.0, 0.0);
  auto blocked = uniform_scan(1440, 1.0F);
  LaserScan bad;
  const long before = heap_allocations_here();
  double sum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Pose pose = pose_at(i * 0.01, 0.0, 0.0);
    sum += stage.step(*open, pose, 0.1).filtered_m.x();
    sum += static_cast<double>(stage.step(*blocked, pose, 0.1).sample_index);
    sum += static_cast<double>(stage.step(bad, pose, 0.1).sample_index);
  }
  const long after = heap_allocations_here();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  // The counter works: a vector allocates.
  std::vector<int> v(10);
  EXPECT_GT(heap_allocations_here(), after);
}

// --- Bad input ---

TEST(EndpointBadInput, CreateRejectsBadConfigs) {
  auto bad = [](EndpointConfig c) { return !EndpointStage::create(c).has_value(); };
  EndpointConfig c;
  EXPECT_FALSE(bad(c));
  c = {}; c.samples = 0; EXPECT_TRUE(bad(c));
  c = {}; c.samples = kMaxScanBeams + 1; EXPECT_TRUE(bad(c));
  c = {}; c.horizon_m = 0.5; EXPECT_TRUE(bad(c));
  c = {}; c.horizon_m = std::nan(""); EXPECT_TRUE(bad(c));
  c = {}; c.max_range_m = 4.0; EXPECT_TRUE(bad(c));
  c = {}; c.max_range_m = std::numeric_limits<double>::infinity(); EXPECT_TRUE(bad(c));
  c = {}; c.lpf_time_constant_s = -0.1; EXPECT_TRUE(bad(c));
  c = {}; c.lpf_time_constant_s = std::nan(""); EXPECT_TRUE(bad(c));
  c = {}; c.horizon_m = 1.0; c.max_range_m = 1.0; EXPECT_FALSE(bad(c));
  c = {}; c.max_range_m = 0.5;
  auto e = EndpointStage::create(c);
  ASSERT_FALSE(e.has_value());
  EXPECT_NE(e.error().message.find("max_range_m"), std::string::npos) << e.error().message;
}

TEST(EndpointBadInput, BadScans) {
  auto stage = make_stage(EndpointConfig{});
  const Pose pose = pose_at(0, 0, 0);
  auto scan = uniform_scan(47, kInf);  // fewer beams than the 48 samples
  EXPECT_EQ(stage.step(*scan, pose, 0.1).status, EndpointStatus::kBadScan);
  scan = uniform_scan(48, kInf);       // exactly K beams is fine (stride 1)
  EXPECT_EQ(stage.step(*scan, pose, 0.1).status, EndpointStatus::kOk);
  scan = uniform_scan(1440, kInf);
  scan->count = kMaxScanBeams + 1;
  EXPECT_EQ(stage.step(*scan, pose, 0.1).status, EndpointStatus::kBadScan);
  scan->count = kMaxScanBeams;
  EXPECT_EQ(stage.step(*scan, pose, 0.1).status, EndpointStatus::kOk);
  scan->count = 1440;
  for (double v : {std::nan(""), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    scan->angle_min_rad = v;
    EXPECT_EQ(stage.step(*scan, pose, 0.1).status, EndpointStatus::kBadScan);
    scan->angle_min_rad = -1.0;
    scan->angle_increment_rad = v;
    EXPECT_EQ(stage.step(*scan, pose, 0.1).status, EndpointStatus::kBadScan);
    scan->angle_increment_rad = 0.001;
  }
  auto invalid = uniform_scan(1440, kNaN);  // every beam invalid: no candidate, not a crash
  EXPECT_EQ(stage.step(*invalid, pose, 0.1).status, EndpointStatus::kNoCandidate);
}

TEST(EndpointBadInput, BadPoses) {
  auto stage = make_stage(EndpointConfig{});
  auto scan = uniform_scan(1440, kInf);
  const double bad_values[] = {std::nan(""), std::numeric_limits<double>::infinity()};
  for (double v : bad_values) {
    for (int field = 0; field < 4; ++field) {
      Pose p = pose_at(0, 0, 0);
      if (field < 3) p.position_m[field] = v; else p.yaw_rad = v;
      const EndpointResult r = stage.step(*scan, p, 0.1);
      EXPECT_EQ(r.status, EndpointStatus::kBadPose) << field;
      EXPECT_EQ(r.sample_index, -1);
    }
  }
}

// --- The `adit endpoint` command ---

class EndpointCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = test::adit_binary();
    if (bin_.empty()) {
      // The adit program is built next to the test executables (bin/).
      char self[4096] = {};
      const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
      if (n > 0) {
        std::string dir(self, static_cast<std::size_t>(n));
        dir = dir.substr(0, dir.rfind('/'));
        if (access((dir + "/adit").c_str(), X_OK) == 0) bin_ = dir + "/adit";
      }
    }
    if (bin_.empty()) GTEST_SKIP() << "adit program not found (ADIT_BIN unset, not next to the test)";
    dir_ = test::make_temp_dir();
  }
  void TearDown() override {
    if (!dir_.empty()) (void)test::run_command("rm -rf '" + dir_ + "'");
  }
  std::string write(const std::string& text) {
    const std::string path = dir_ + "/scans.txt";
    std::ofstream(path) << text;
    return path;
  }
  test::CommandResult run(const std::string& args) {
    return test::run_command("'" + bin_ + "' endpoint " + args + " 2>&1");
  }
  std::string bin_, dir_;
};

// One scan line of the paper's scanner with every beam `value`.
std::string scan_line(double x, double y, double yaw, const char* value) {
  char head[200];
  std::snprintf(head, sizeof head, "%.17g %.17g %.17g %.17g %.17g 1440", x, y, yaw, -120.0 * kDeg,
                240.0 / 1440.0 * kDeg);
  std::string line = head;
  for (int i = 0; i < 1440; ++i) line += std::string(" ") + value;
  return line + "\n";
}

TEST_F(EndpointCommand, PrintsKAndPointNoneAndBad) {
  const std::string path = write("# two open scans, a blocked one, a short one\n" +
                                 scan_line(0, 0, 0, "inf") + scan_line(1, 0, 0, "inf") +
                                 scan_line(0, 0, 0, "1") + "0 0 0 0 0.1 3 inf inf inf\n");
  // Sample 47 is beam 1410 at +115 degrees; l = 5 m for no return.
  const double a = 115.0 * kDeg;
  char expected[400];
  std::snprintf(expected, sizeof expected, "47 %.6f %.6f\n47 %.6f %.6f\nnone\nbad\n",
                5.0 * std::cos(a), 5.0 * std::sin(a), 1.0 + 5.0 * std::cos(a), 5.0 * std::sin(a));
  test::CommandResult r = run("'" + path + "' --lpf off");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, expected);
  // Filter on (tau 0.2 s, dt 0.1 s: alpha = 1/3): the second point moves a third of the way.
  std::snprintf(expected, sizeof expected, "47 %.6f %.6f\n47 %.6f %.6f\nnone\nbad\n",
                5.0 * std::cos(a), 5.0 * std::sin(a), 1.0 / 3.0 + 5.0 * std::cos(a),
                5.0 * std::sin(a));
  r = run("'" + path + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, expected);
  r = run("'" + path + "' --lpf 0.4 --dt 0.4");  // alpha = 1/2
  std::snprintf(expected, sizeof expected, "47 %.6f %.6f\n", 0.5 + 5.0 * std::cos(a), 5.0 * std::sin(a));
  EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  r = run("'" + path + "' --lpf off --horizon 3 --samples 4");  // sample 3 = beam 1080, +60 deg
  std::snprintf(expected, sizeof expected, "3 %.6f %.6f\n", 3.0 * std::cos(60.0 * kDeg),
                3.0 * std::sin(60.0 * kDeg));
  EXPECT_EQ(r.output.substr(0, r.output.find('\n') + 1), expected);
}

TEST_F(EndpointCommand, BadInputIsOneLineAndExitTwo) {
  const std::string bad = write(scan_line(0, 0, 0, "inf") + "0 0 0 0 0.1 2 1\n");
  test::CommandResult r = run("'" + bad + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output.rfind("adit endpoint: " + bad + ":2: field n:", 0), 0u) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  r = run("'" + dir_ + "/missing.txt'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("missing.txt"), std::string::npos);
  const std::string ok = write(scan_line(0, 0, 0, "inf"));
  for (const char* args : {"", " --lpf", " --lpf -1", " --lpf x", " --samples 0", " --samples 2.5",
                           " --horizon 0.5", " --max-range 2", " --dt -1", " --bogus"}) {
    const std::string cmd = std::string(args).empty() ? std::string() : "'" + ok + "'" + args;
    r = run(cmd);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_EQ(r.output.rfind("adit endpoint: ", 0), 0u) << args << ": " << r.output;
  }
  r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("usage: adit endpoint SCANS"), std::string::npos);
}

}  // namespace
}  // namespace adit
