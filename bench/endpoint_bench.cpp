// End-point stage on the paper's scanner (1440 beams over 240 degrees, K = 48).
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "stages/endpoint.h"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A 2 m wide tunnel along the heading with seeded range noise: the usual case, where the
// search stops a few samples below the top.
std::unique_ptr<adit::LaserScan> tunnel_scan(bool blocked) {
  auto scan = std::make_unique<adit::LaserScan>();
  scan->count = 1440;
  scan->angle_min_rad = -120.0 * kDeg;
  scan->angle_increment_rad = 240.0 / 1440.0 * kDeg;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (uint32_t i = 0; i < scan->count; ++i) {
    const double a = scan->angle_min_rad + i * scan->angle_increment_rad;
    const double s = std::fabs(std::sin(a));
    double r = s > 1e-9 ? 1.0 / s : std::numeric_limits<double>::infinity();
    if (blocked) r = std::fmin(r, 2.0);
    scan->ranges_m[i] = r > 20.0 ? std::numeric_limits<float>::infinity()
                                 : static_cast<float>(r + noise(rng));
  }
  return scan;
}

void run(benchmark::State& state, bool blocked) {
  auto stage = adit::EndpointStage::create(adit::EndpointConfig{});
  if (!stage) {
    state.SkipWithError(stage.error().message.c_str());
    return;
  }
  auto scan = tunnel_scan(blocked);
  adit::Pose pose;
  double x = 0.0;
  for (auto _ : state) {
    pose.position_m.x() = x;
    x += 0.01;
    adit::EndpointResult r = stage->step(*scan, pose, 0.1);
    benchmark::DoNotOptimize(r);
  }
}

void BM_Endpoint(benchmark::State& state) { run(state, false); }
// Dead end: no candidate, every one of the K samples is examined.
void BM_EndpointDeadEnd(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_Endpoint);
BENCHMARK(BM_EndpointDeadEnd);

}  // namespace
