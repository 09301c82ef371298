// The signed EDT's split form (prepare + run_chunk, stages/esdt.h) on two real threads that
// claim chunks as they come, as runtime/fork_join.h does: the result must be step()'s on the
// reference kernel, bit for bit, on every frame kind, round after round. The sweeps read a
// block `pitch` lanes wide past the end of its rows (masked off), so this also checks that
// no worker reads what the other is writing: under ThreadSanitizer (label "concurrency",
// the tsan preset) such a read is a reported race.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "stages/esdt.h"
#include "tools/sim/frame_kinds.h"

namespace adit {
namespace {

EsdtStage make_stage(int n, EsdtKernel kernel, uint32_t workers) {
  EsdtConfig config;
  config.max_shape = {n, n, n};
  config.kernel = kernel;
  config.workers = workers;
  auto created = EsdtStage::create(config);
  EXPECT_TRUE(created) << created.error().message;
  return std::move(*created);
}

// Every chunk of every phase once, two threads taking the next unclaimed chunk; a phase
// starts when both threads have finished the one before (they are joined).
void run_on_two_threads(EsdtStage& stage) {
  for (int phase = 0; phase < EsdtStage::kPhases; ++phase) {
    std::atomic<int> next{0};
    auto work = [&stage, &next, phase](uint32_t worker) {
      for (int c = next.fetch_add(1); c < stage.chunks(phase); c = next.fetch_add(1)) {
        stage.run_chunk(phase, c, worker);
      }
    };
    std::thread helper(work, 1u);
    work(0u);
    helper.join();
  }
}

TEST(EsdtSplitStress, TwoThreadsMatchTheReferenceOnEveryKind) {
  struct Size {
    int n;
    int rounds;
  };
  for (const Size size : {Size{50, 4}, Size{100, 1}}) {
    const int n = size.n;
    EsdtStage split = make_stage(n, EsdtKernel::kVector, 2);
    EsdtStage ref = make_stage(n, EsdtKernel::kReference, 1);
    const GridShape shape{n, n, n};
    const float res = static_cast<float>(sim::kFrameKindSideM / n);
    for (int k = 0; k < sim::kFrameKindCount; ++k) {
      const sim::FrameKind kind = sim::all_frame_kinds()[k];
      const std::vector<uint8_t> occ = sim::make_kind_frame(kind, n, 7);
      std::vector<float> want(occ.size());
      ASSERT_EQ(ref.step({occ.data(), shape}, res, {want.data(), shape}), EsdtStatus::kOk);
      for (int round = 0; round < size.rounds; ++round) {
        std::vector<float> got(occ.size(), std::numeric_limits<float>::quiet_NaN());
        ASSERT_EQ(split.prepare({occ.data(), shape}, res, {got.data(), shape}), EsdtStatus::kOk);
        run_on_two_threads(split);
        for (std::size_t i = 0; i < got.size(); ++i) {
          ASSERT_EQ(std::memcmp(&got[i], &want[i], sizeof(float)), 0)
              << sim::frame_kind_name(kind) << " n " << n << " round " << round << " voxel "
              << i << ": split " << got[i] << ", reference " << want[i];
        }
      }
    }
  }
}

}  // namespace
}  // namespace adit
