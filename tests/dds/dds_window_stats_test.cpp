// WindowStats (percentiles of one DeadlineStats_ window) and the sample checks, against
// values computed by hand. No DDS traffic.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <limits>

#include "platform/dds/sample_check.h"
#include "platform/dds/window_stats.h"

namespace adit::dds {
namespace {

TelemetryEvent done(int64_t latency_ms, int64_t jitter_us) {
  TelemetryEvent e;
  e.kind = TelemetryKind::kFrameDone;
  e.latency_ns = latency_ms * 1000000;
  e.jitter_ns = jitter_us * 1000;
  e.stage_ns[stage_position(StageId::kEsdt)] = latency_ms * 100000;  // a tenth of the latency in esdt
  return e;
}

TEST(WindowStats, EmptyWindowIsAllZero) {
  WindowStats w(16);
  const WindowSummary s = w.summarize();
  EXPECT_EQ(s.frames, 0u);
  EXPECT_EQ(s.latency_p50_ms, 0.0f);
  EXPECT_EQ(s.latency_max_ms, 0.0f);
  EXPECT_EQ(s.jitter_max_us, 0.0f);
}

TEST(WindowStats, NearestRankPercentilesOverOneToHundred) {
  WindowStats w(128);
  // 1..100 ms in a scrambled order; jitter -k us (absolute value counts).
  for (int i = 0; i < 100; ++i) {
    const int v = (i * 37) % 100 + 1;
    w.add(done(v, -v));
  }
  const WindowSummary s = w.summarize();
  EXPECT_EQ(s.frames, 100u);
  EXPECT_FLOAT_EQ(s.latency_p50_ms, 50.0f);
  EXPECT_FLOAT_EQ(s.latency_p99_ms, 99.0f);
  EXPECT_FLOAT_EQ(s.latency_max_ms, 100.0f);
  EXPECT_FLOAT_EQ(s.jitter_p99_us, 99.0f);
  EXPECT_FLOAT_EQ(s.jitter_max_us, 100.0f);
  EXPECT_FLOAT_EQ(s.stage_max_ms[stage_position(StageId::kEsdt)], 10.0f);
  EXPECT_EQ(s.stage_max_ms[stage_position(StageId::kThreshold)], 0.0f);
  EXPECT_EQ(s.stages[stage_position(StageId::kEsdt)].runs, s.frames);
}

TEST(WindowStats, ResetStartsANewWindowAndOverflowKeepsExactMaximum) {
  WindowStats w(4);
  for (int i = 1; i <= 10; ++i) w.add(done(i, 0));
  WindowSummary s = w.summarize();
  EXPECT_EQ(s.frames, 10u);
  EXPECT_FLOAT_EQ(s.latency_max_ms, 10.0f);  // exact although only 4 are stored
  EXPECT_EQ(w.truncated(), 6u);
  w.reset();
  w.add(done(3, 0));
  s = w.summarize();
  EXPECT_EQ(s.frames, 1u);
  EXPECT_FLOAT_EQ(s.latency_p50_ms, 3.0f);
  EXPECT_FLOAT_EQ(s.latency_max_ms, 3.0f);
}

TEST(WindowStats, DropsCountForJitterAndMissesForStageTimes) {
  WindowStats w(8);
  TelemetryEvent drop;
  drop.kind = TelemetryKind::kFrameDropped;
  drop.jitter_ns = 250000;
  w.add(drop);
  TelemetryEvent miss;
  miss.kind = TelemetryKind::kDeadlineMiss;
  miss.stage_ns[stage_position(StageId::kAstar)] = 42000000;
  w.add(miss);
  const WindowSummary s = w.summarize();
  EXPECT_EQ(s.frames, 0u);
  EXPECT_FLOAT_EQ(s.jitter_max_us, 250.0f);
  EXPECT_FLOAT_EQ(s.stage_max_ms[stage_position(StageId::kAstar)], 42.0f);
}

TEST(SampleCheck, RejectsNaNInfiniteNegativeAndOutOfRange) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  adit_msg_dds__DeadlineStats_ s{};
  s.frames = 10;
  s.completed = 9;
  s.period_ms = 100.0f;
  s.window_s = 1.0f;
  s.latency_p50_ms = 1.0f;
  s.latency_p99_ms = 2.0f;
  s.latency_max_ms = 3.0f;
  EXPECT_TRUE(stats_sample_ok(s));
  auto bad = s;
  bad.latency_p99_ms = nan;
  EXPECT_FALSE(stats_sample_ok(bad));
  bad = s;
  bad.jitter_max_us = -1.0f;
  EXPECT_FALSE(stats_sample_ok(bad));
  bad = s;
  bad.stage_max_ms[2] = inf;
  EXPECT_FALSE(stats_sample_ok(bad));
  bad = s;
  bad.completed = 11;  // more completed than frames
  EXPECT_FALSE(stats_sample_ok(bad));

  adit_msg_dds__StageStats_ st{};
  st.window_s = 1.0f;
  st.count = 2;
  std::snprintf(st.stages[0].name, sizeof st.stages[0].name, "map");
  std::snprintf(st.stages[1].name, sizeof st.stages[1].name, "explore");
  EXPECT_TRUE(stage_stats_sample_ok(st));
  st.stages[1].p99_ms = nan;
  EXPECT_FALSE(stage_stats_sample_ok(st));
  st.stages[1].p99_ms = 1.0f;
  st.stages[1].name[0] = '\0';  // an entry in use without a name
  EXPECT_FALSE(stage_stats_sample_ok(st));
  st.count = 9;  // more entries than the type holds
  EXPECT_FALSE(stage_stats_sample_ok(st));

  adit_msg_dds__DeadlineMiss_ m{};
  m.stage = 4;
  m.latency_ms = 120.0f;
  m.budget_ms = 100.0f;
  EXPECT_TRUE(miss_sample_ok(m));
  m.stage = 5;  // map, the stage added after the first version
  EXPECT_TRUE(miss_sample_ok(m));
  m.stage = 6;  // explore: never a frame's miss
  EXPECT_FALSE(miss_sample_ok(m));
  m.stage = 7;
  EXPECT_FALSE(miss_sample_ok(m));
  m.stage = 0;
  m.budget_ms = nan;
  EXPECT_FALSE(miss_sample_ok(m));

  adit_msg_dds__Plan_ p{};
  p.count = 256;
  EXPECT_TRUE(plan_sample_ok(p));
  p.count = 257;
  EXPECT_FALSE(plan_sample_ok(p));
  p.count = 2;
  p.points_m[5] = nan;
  EXPECT_FALSE(plan_sample_ok(p));
  p.points_m[5] = 0.0f;
  p.points_m[6] = nan;  // beyond count: not looked at
  EXPECT_TRUE(plan_sample_ok(p));
}

}  // namespace
}  // namespace adit::dds
