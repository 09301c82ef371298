// Slot hand-off latency: from the producer's publish to the consumer running with the
// data, for adit's FrameRing (sequence cursor + futex) and for
// boost::lockfree::spsc_queue with the same wait strategy (bounded spin, then a futex on
// an epoch word), in the same run. The producer writes now_ns() into the slot (or the
// queue element) and publishes; the woken consumer records now_ns() - stamp.
//
// Paced: one hand-off every 200 us, so the consumer has gone to sleep each time (the
// pipeline's case: a stage sleeps between frames). Both threads SCHED_FIFO 60 when
// permitted. Arg 0: consumer on the producer's CPU,
// arg 1: on the other CPU. Counters are hand-off latency percentiles in microseconds.
//   adit_bench --benchmark_filter=Handoff
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstdint>
#include <thread>

#include "memory/frame_ring.h"
#include "memory/sequence_cursor.h"
#include "platform/rt/clock.h"
#include "runtime/latency_histogram.h"

namespace adit {
namespace {

constexpr uint64_t kHandoffs = 5000;
constexpr int64_t kPaceNs = 200'000;

// Pins the calling thread and, when permitted, makes it SCHED_FIFO 60 so the figures
// show the hand-off mechanism rather than the normal scheduler's queueing (both threads
// sleep most of the time, so this steals nothing from the machine). Restored by unpin().
void pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  sched_param param{};
  param.sched_priority = 60;
  pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);  // best effort
}
void unpin() {
  sched_param param{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int i = 0; i < CPU_SETSIZE; ++i) CPU_SET(static_cast<std::size_t>(i), &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
}

void report(benchmark::State& state, const LatencyHistogram& h) {
  state.counters["p50_us"] = static_cast<double>(h.percentile(50)) / 1e3;
  state.counters["p99_us"] = static_cast<double>(h.percentile(99)) / 1e3;
  state.counters["p999_us"] = static_cast<double>(h.percentile(99.9)) / 1e3;
  state.counters["max_us"] = static_cast<double>(h.max()) / 1e3;
  state.counters["handoffs"] = static_cast<double>(h.count());
}

// The producer pins itself and raises its priority only once the consumer runs with its
// own pinning and priority: before that, a producer spinning at SCHED_FIFO on the
// consumer's CPU could starve it for good.
void wait_until_running(const std::atomic<bool>& ready) {
  while (!ready.load(std::memory_order_acquire)) std::this_thread::yield();
}

struct StampSlot {
  int64_t stamp_ns = 0;
  uint8_t payload[192] = {};
};

void BM_HandoffFrameRing(benchmark::State& state) {
  const int consumer_cpu = static_cast<int>(state.range(0));
  LatencyHistogram h;
  for (auto _ : state) {
    FrameRing<StampSlot> ring(4, 1, [](std::size_t) { return StampSlot{}; });
    std::atomic<bool> consumer_ready{false};
    std::thread consumer([&] {
      pin(consumer_cpu);
      consumer_ready.store(true, std::memory_order_release);
      for (uint64_t seq = 0;; ++seq) {
        if (!ring.wait_upstream(1, seq)) break;
        h.record(rt::now_ns() - ring.slot(seq).stamp_ns);
        ring.publish(1, seq);
      }
    });
    wait_until_running(consumer_ready);
    pin(0);
    int64_t next = rt::now_ns() + kPaceNs;
    for (uint64_t seq = 0; seq < kHandoffs; ++seq) {
      rt::sleep_until_ns(next);
      next += kPaceNs;
      // Yield, not spin: on the consumer's CPU at the same FIFO priority a spin never lets
      // it run.
      while (!ring.can_claim(seq)) std::this_thread::yield();
      ring.slot(seq).stamp_ns = rt::now_ns();
      ring.publish(0, seq);
    }
    ring.close(0);
    consumer.join();
    unpin();
  }
  report(state, h);
}

// The same spin-then-futex wait as SequenceCursor, around a queue that has no wake-up.
class Notifier {
 public:
  void notify() noexcept {
    epoch_.fetch_add(1, std::memory_order_seq_cst);
    if (waiters_.load(std::memory_order_seq_cst) != 0) detail::futex_wake_all(epoch_);
  }
  template <class Ready>
  void wait(Ready ready) noexcept {
    for (int i = 0; i < SequenceCursor::kSpinIterations; ++i) {
      if (ready()) return;
#if defined(__x86_64__)
      __builtin_ia32_pause();
#endif
    }
    for (;;) {
      waiters_.fetch_add(1, std::memory_order_seq_cst);
      const uint32_t e = epoch_.load(std::memory_order_seq_cst);
      const bool ok = ready();
      if (!ok) detail::futex_wait(epoch_, e);
      waiters_.fetch_sub(1, std::memory_order_seq_cst);
      if (ok) return;
    }
  }

 private:
  alignas(kCacheLine) std::atomic<uint32_t> epoch_{0};
  alignas(kCacheLine) std::atomic<uint32_t> waiters_{0};
};

void BM_HandoffBoostSpsc(benchmark::State& state) {
  const int consumer_cpu = static_cast<int>(state.range(0));
  LatencyHistogram h;
  for (auto _ : state) {
    boost::lockfree::spsc_queue<StampSlot, boost::lockfree::capacity<4>> queue;
    Notifier notifier;
    std::atomic<bool> done{false};
    std::atomic<bool> consumer_ready{false};
    std::thread consumer([&] {
      pin(consumer_cpu);
      consumer_ready.store(true, std::memory_order_release);
      StampSlot item;
      for (;;) {
        bool got = false;
        notifier.wait([&] {
          got = queue.pop(item);
          return got || done.load(std::memory_order_seq_cst);
        });
        if (!got) break;
        h.record(rt::now_ns() - item.stamp_ns);
      }
    });
    wait_until_running(consumer_ready);
    pin(0);
    int64_t next = rt::now_ns() + kPaceNs;
    for (uint64_t i = 0; i < kHandoffs; ++i) {
      rt::sleep_until_ns(next);
      next += kPaceNs;
      StampSlot item;
      item.stamp_ns = rt::now_ns();
      while (!queue.push(item)) std::this_thread::yield();  // as above
      notifier.notify();
    }
    // Wait for the consumer to drain, then tell it to leave.
    while (queue.read_available() != 0) std::this_thread::yield();
    done.store(true, std::memory_order_seq_cst);
    notifier.notify();
    consumer.join();
    unpin();
  }
  report(state, h);
}

// Interleaved registration so the two run side by side for each placement.
BENCHMARK(BM_HandoffFrameRing)->Arg(0)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HandoffBoostSpsc)->Arg(0)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HandoffFrameRing)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HandoffBoostSpsc)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace adit
