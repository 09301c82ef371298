#pragma once
// ForkJoin: one frame's work shared by its owner thread and one pinned helper thread, with
// no lock and no allocation per run.
//
// A ChunkedTask is a few phases of independent chunks (every chunk of a phase must finish
// before any chunk of the next starts: the signed EDT's slice passes, then its z pass).
// run() publishes the task to the helper (a futex wake only when the helper sleeps), then
// both threads claim chunks one at a time from one shared counter (compare-and-swap on a
// word that also carries the run's generation, so a helper that wakes after the run is over
// finds nothing to claim and goes back to sleep) until none is left; run() returns once
// every chunk is done. The owner never waits for the helper to wake up: if the helper is
// late, or not running at all, the owner simply claims every chunk itself. The only waits
// are for a chunk another thread has claimed and is running (phase boundary, end of run):
// a bounded spin, then a futex sleep on a progress word that each finished chunk bumps.
//
// Participant 0 is the owner, 1 the helper: a task keeps one scratch set per participant.
//
// Thread-safety: start/stop_and_join from the controlling thread; run() from one owner
// thread at a time. The helper runs chunks only between run()'s publish and its return.
#include <atomic>
#include <cstdint>

#include "memory/cache_line.h"
#include "memory/expected.h"
#include "memory/sequence_cursor.h"
#include "platform/rt/rt_thread.h"

namespace adit {

class ChunkedTask {
 public:
  virtual ~ChunkedTask() = default;
  virtual int phases() const noexcept = 0;
  virtual int chunks(int phase) const noexcept = 0;
  // Runs one chunk; `participant` (0 owner, 1 helper) selects the caller's scratch.
  virtual void run_chunk(int phase, int chunk, uint32_t participant) noexcept = 0;
};

class ForkJoin {
 public:
  static constexpr uint32_t kParticipants = 2;
  // Most chunks in one run (over all phases) and most phases; run() refuses larger tasks.
  static constexpr int kMaxChunks = 0xFFFF;
  static constexpr int kMaxPhases = 8;

  ForkJoin() = default;
  ForkJoin(const ForkJoin&) = delete;
  ForkJoin& operator=(const ForkJoin&) = delete;
  ~ForkJoin();  // stop_and_join()

  // Starts the helper thread (start-up only: allocates). Errors: started twice, thread
  // config or creation.
  Status start(const rt::ThreadConfig& helper);
  // Makes the helper leave and joins it. A run() in progress must have returned.
  void stop_and_join();
  bool started() const noexcept { return started_; }

  // Runs every chunk of `task`, phase after phase, on this thread and the helper (if
  // started). Returns false, running nothing, when the task has more than kMaxChunks.
  bool run(ChunkedTask& task) noexcept;

  // Chunks the helper has run so far (relaxed; for tests and summaries).
  uint64_t helper_chunks() const noexcept { return helper_chunks_.load(std::memory_order_relaxed); }
  // Heap allocations the helper made after it started; valid after stop_and_join().
  uint64_t helper_heap_allocs() const noexcept { return helper_allocs_.load(std::memory_order_relaxed); }

 private:
  void helper_loop() noexcept;
  // Claims and runs chunks of run `gen` until none is left; returns the number run.
  uint64_t work(ChunkedTask& task, uint32_t gen, uint32_t participant) noexcept;
  // Waits until at least `count` chunks of the current run are done.
  void wait_done(uint64_t count) noexcept;

  // Bits 0-15: next chunk to claim; 16-31: the run's chunk count; 32-63: its generation.
  // One word, so that a claim checks all three at once (see the .cpp).
  alignas(kCacheLine) std::atomic<uint64_t> claim_{0};
  // Chunks finished in the current run (reset by run() before it publishes).
  alignas(kCacheLine) std::atomic<uint64_t> done_{0};
  std::atomic<uint32_t> progress_{0};  // futex word: bumped after every finished chunk
  std::atomic<uint32_t> sleepers_{0};  // threads inside wait_done's futex part
  alignas(kCacheLine) std::atomic<ChunkedTask*> task_{nullptr};
  std::atomic<uint64_t> helper_chunks_{0};
  std::atomic<uint64_t> helper_allocs_{0};
  SequenceCursor runs_;  // value() = generation of the last published run
  uint64_t runs_published_ = 0;  // owner only
  bool started_ = false;
  rt::RtThread helper_;
};

}  // namespace adit
