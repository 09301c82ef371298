#include "runtime/fork_join.h"

#include "memory/cpu_relax.h"
#include "platform/rt/alloc_counter.h"

namespace adit {
namespace {

// Pause iterations (tens of ns each) before a wait sleeps: the chunk being waited for is
// already running on the other core and takes ~0.1 ms, so a sleep is only worth it when
// that thread was preempted.
constexpr int kSpinIterations = 20000;

constexpr uint64_t pack(uint32_t gen, uint64_t total, uint64_t next) noexcept {
  return (uint64_t{gen} << 32) | (total << 16) | next;
}
constexpr uint32_t gen_of(uint64_t w) noexcept { return static_cast<uint32_t>(w >> 32); }
constexpr uint64_t total_of(uint64_t w) noexcept { return (w >> 16) & 0xFFFF; }
constexpr uint64_t next_of(uint64_t w) noexcept { return w & 0xFFFF; }

}  // namespace

ForkJoin::~ForkJoin() { stop_and_join(); }

Status ForkJoin::start(const rt::ThreadConfig& helper) {
  if (started_) return make_error("fork_join: start() called twice");
  Status s = helper_.start(helper, [this] { helper_loop(); });
  if (s) started_ = true;
  return s;
}

void ForkJoin::stop_and_join() {
  if (!started_) return;
  runs_.close();
  helper_.join();
  started_ = false;
}

void ForkJoin::helper_loop() noexcept {
  const uint64_t allocs_at_start = rt::thread_heap_allocations();
  uint64_t seen = 0;
  while (runs_.wait_greater(seen)) {
    seen = runs_.value();
    ChunkedTask* task = task_.load(std::memory_order_acquire);
    if (task != nullptr) {
      const uint64_t n = work(*task, static_cast<uint32_t>(seen), 1);
      helper_chunks_.store(helper_chunks_.load(std::memory_order_relaxed) + n,
                           std::memory_order_relaxed);
    }
  }
  helper_allocs_.store(rt::thread_heap_allocations() - allocs_at_start, std::memory_order_relaxed);
}

// Why a claim is safe without a lock: a successful compare-and-swap of run `gen`'s word
// means that run's chunk `next` was not yet claimed, so its owner is still inside run()
// (it returns only once every chunk is done) and `task` is still that run's task. A helper
// holding a stale task pointer or generation fails the swap, since run() writes a new word
// (new generation) before it publishes.
uint64_t ForkJoin::work(ChunkedTask& task, uint32_t gen, uint32_t participant) noexcept {
  uint64_t ran = 0;
  for (;;) {
    uint64_t w = claim_.load(std::memory_order_acquire);
    for (;;) {
      if (gen_of(w) != gen || next_of(w) >= total_of(w)) return ran;
      if (claim_.compare_exchange_weak(w, w + 1, std::memory_order_acq_rel,
                                       std::memory_order_acquire)) {
        break;
      }
    }
    // Which phase the chunk is in, and how many chunks come before that phase.
    const int c = static_cast<int>(next_of(w));
    int phase = 0;
    int before = 0;
    const int phases = task.phases();
    while (phase < phases && c >= before + task.chunks(phase)) before += task.chunks(phase++);
    if (phase >= phases) return ran;  // cannot happen: total_of(w) is the sum of chunks
    if (before > 0) wait_done(static_cast<uint64_t>(before));
    task.run_chunk(phase, c - before, participant);
    ++ran;
    done_.fetch_add(1, std::memory_order_seq_cst);
    progress_.fetch_add(1, std::memory_order_seq_cst);
    if (sleepers_.load(std::memory_order_seq_cst) != 0) detail::futex_wake_all(progress_);
  }
}

void ForkJoin::wait_done(uint64_t count) noexcept {
  for (int i = 0; i < kSpinIterations; ++i) {
    if (done_.load(std::memory_order_acquire) >= count) return;
    cpu_relax();
  }
  for (;;) {
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    const uint32_t seen = progress_.load(std::memory_order_seq_cst);
    const bool ready = done_.load(std::memory_order_seq_cst) >= count;
    if (!ready) detail::futex_wait(progress_, seen);
    sleepers_.fetch_sub(1, std::memory_order_seq_cst);
    if (ready) return;
  }
}

bool ForkJoin::run(ChunkedTask& task) noexcept {
  const int phases = task.phases();
  if (phases < 0 || phases > kMaxPhases) return false;
  int total = 0;
  for (int p = 0; p < phases; ++p) {
    const int n = task.chunks(p);
    if (n < 0 || n > kMaxChunks - total) return false;
    total += n;
  }
  if (total == 0) return true;
  if (!started_) {
    for (int p = 0; p < phases; ++p) {
      for (int c = 0; c < task.chunks(p); ++c) task.run_chunk(p, c, 0);
    }
    return true;
  }
  ++runs_published_;
  const auto gen = static_cast<uint32_t>(runs_published_);
  task_.store(&task, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  claim_.store(pack(gen, static_cast<uint64_t>(total), 0), std::memory_order_seq_cst);
  runs_.publish(runs_published_);  // a release of the three stores above
  work(task, gen, 0);
  wait_done(static_cast<uint64_t>(total));
  return true;
}

}  // namespace adit
