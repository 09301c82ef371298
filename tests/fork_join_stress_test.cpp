// ForkJoin (stress; label "concurrency", so the tsan preset runs it): every chunk runs
// exactly once per run, phases in order, on the owner and the
// helper thread; a stopped or never-started ForkJoin runs everything on the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "runtime/fork_join.h"

namespace adit {
namespace {

// Three phases; each chunk checks that the previous phase was complete when it started and
// counts its own runs.
class CheckingTask final : public ChunkedTask {
 public:
  explicit CheckingTask(std::vector<int> chunks) : chunks_(std::move(chunks)) {
    for (int n : chunks_) runs_.emplace_back(static_cast<std::size_t>(n));
    phase_done_ = std::vector<std::atomic<int>>(chunks_.size());
  }
  int phases() const noexcept override { return static_cast<int>(chunks_.size()); }
  int chunks(int phase) const noexcept override { return chunks_[static_cast<std::size_t>(phase)]; }
  void run_chunk(int phase, int chunk, uint32_t participant) noexcept override {
    const auto p = static_cast<std::size_t>(phase);
    if (phase > 0 && phase_done_[p - 1].load() != chunks_[p - 1]) order_errors.fetch_add(1);
    if (participant >= ForkJoin::kParticipants) bad_participant.fetch_add(1);
    runs_[p][static_cast<std::size_t>(chunk)].fetch_add(1);
    phase_done_[p].fetch_add(1);
  }
  // Every chunk ran exactly `times` times.
  bool each_ran(int times) const {
    for (const auto& phase : runs_) {
      for (const auto& r : phase) {
        if (r.load() != times) return false;
      }
    }
    return true;
  }
  void reset_phase_counts() {
    for (auto& d : phase_done_) d.store(0);
  }
  std::atomic<int> order_errors{0};
  std::atomic<int> bad_participant{0};

 private:
  std::vector<int> chunks_;
  std::vector<std::vector<std::atomic<int>>> runs_;
  std::vector<std::atomic<int>> phase_done_;
};

rt::ThreadConfig helper_config() {
  // Normal scheduling, unpinned: tests share the machine.
  return rt::ThreadConfig{"fj-test-help", -1, rt::SchedPolicy::kOther, 0};
}

TEST(ForkJoin, EveryChunkOnceAndPhasesInOrderOverManyRuns) {
  ForkJoin fj;
  ASSERT_TRUE(fj.start(helper_config()));
  CheckingTask task({7, 1, 13});
  constexpr int kRuns = 3000;
  for (int r = 0; r < kRuns; ++r) {
    task.reset_phase_counts();
    ASSERT_TRUE(fj.run(task));
  }
  EXPECT_TRUE(task.each_ran(kRuns));
  EXPECT_EQ(task.order_errors.load(), 0);
  EXPECT_EQ(task.bad_participant.load(), 0);
  EXPECT_LE(fj.helper_chunks(), uint64_t{kRuns} * 21);
  fj.stop_and_join();
  EXPECT_FALSE(fj.started());
  EXPECT_EQ(fj.helper_heap_allocs(), 0u);
}

TEST(ForkJoin, WithoutHelperTheCallerRunsEverything) {
  ForkJoin fj;
  CheckingTask task({3, 4});
  ASSERT_TRUE(fj.run(task));
  EXPECT_TRUE(task.each_ran(1));
  EXPECT_EQ(task.order_errors.load(), 0);
  EXPECT_EQ(fj.helper_chunks(), 0u);
}

TEST(ForkJoin, EmptyPhasesAndEmptyTasks) {
  ForkJoin fj;
  ASSERT_TRUE(fj.start(helper_config()));
  CheckingTask empty({0, 0});
  EXPECT_TRUE(fj.run(empty));
  CheckingTask gaps({0, 5, 0, 2});
  for (int r = 0; r < 100; ++r) {
    gaps.reset_phase_counts();
    ASSERT_TRUE(fj.run(gaps));
  }
  EXPECT_TRUE(gaps.each_ran(100));
  EXPECT_EQ(gaps.order_errors.load(), 0);
}

TEST(ForkJoin, RefusesTooManyChunksOrPhases) {
  ForkJoin fj;
  ASSERT_TRUE(fj.start(helper_config()));
  CheckingTask big({ForkJoin::kMaxChunks, 1});
  EXPECT_FALSE(fj.run(big));
  EXPECT_TRUE(big.each_ran(0));
  CheckingTask many(std::vector<int>(ForkJoin::kMaxPhases + 1, 1));
  EXPECT_FALSE(fj.run(many));
  EXPECT_TRUE(many.each_ran(0));
}

TEST(ForkJoin, StartTwiceIsAnError) {
  ForkJoin fj;
  ASSERT_TRUE(fj.start(helper_config()));
  const Status again = fj.start(helper_config());
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("twice"), std::string::npos);
}

}  // namespace
}  // namespace adit
