// Slot hand-off latency: from the producer's publish to the consumer running with the
// data, for adit's FrameRing (sequence cursor + futex) and for
// boost::lockfree::spsc_queue with the same wait strategy (bounded spin, then a futex on
// an epoch word: the Notifier below), timed side by side in one benchmark. The producer
// writes now_ns() into the slot (or the queue element) and publishes; the woken consumer
// records now_ns() - stamp.
//
// Paced: one hand-off every 200 us, so the consumer has gone to sleep each time (the
// pipeline's case: a stage sleeps between frames), and the figure is mostly the futex
// wake-up, the same for both; what differs is the publish and the cache lines it moves.
// Both threads SCHED_FIFO 60 when permitted. Arg 0: consumer on the producer's CPU,
// arg 1: on the other CPU.
//
// Fairness: this VM's wake-up latency drifts by more than the two differ, so one block
// after the other cannot rank them. BM_HandoffRingVsBoost runs kRounds rounds; in each,
// one block of kPerRound hand-offs a side, ring first in even rounds and boost first in
// odd ones (AB BA AB ...). Every block has the same setup: a fresh ring or queue of 4
// slots, a fresh consumer thread that pins itself, the producer pinned only once it runs,
// kWarmup hand-offs not recorded. Counters (us): ring_* and boost_* percentiles of the
// pooled blocks; p50_ratio, p99_ratio = boost / ring (> 1: the ring is faster);
// round_p50_diff_us, round_p99_diff_us = median over rounds of that round's boost - ring
// percentile; ring_p50_wins / boost_p50_wins (ring_p99_wins / boost_p99_wins) = rounds whose
// p50 (p99) was lower on that side (the rest are ties). The pooled p99 moves with a single
// disturbed block (100 of its 500 samples are 1 % of the pool); the per-round figures do
// not. A systematic difference shows as a median away from 0 and one side winning most
// rounds; histogram buckets are 0.25 us wide at 16-32 us and 0.5 us at 32-64 us, so a
// per-round difference has that resolution.
//
// BM_HandoffSpinRingVsBoost takes the kernel out: the consumer, on the other CPU, polls
// without ever sleeping (the ring's count, the queue's pop), and the producer paces by
// busy-waiting, so the figure is the structures' own cost: the producer's publish and the
// cache lines one hand-off moves between the cores. Both threads stay SCHED_OTHER (two
// spinning FIFO threads would starve the machine); the same rounds and counters as above.
//   adit_bench --benchmark_filter=Handoff
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/lockfree/spsc_queue.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

#include "memory/cpu_relax.h"
#include "memory/frame_ring.h"
#include "memory/sequence_cursor.h"
#include "platform/rt/clock.h"
#include "runtime/latency_histogram.h"

namespace adit {
namespace {

constexpr std::size_t kRounds = 20;
constexpr uint64_t kPerRound = 500;  // recorded hand-offs per side and round
constexpr uint64_t kWarmup = 16;     // hand-offs before those in every block, not recorded
constexpr int64_t kPaceNs = 200'000;
constexpr int64_t kSpinPaceNs = 20'000;  // spinning blocks: one hand-off every 20 us

// Pins the calling thread and, when permitted, makes it SCHED_FIFO 60 so the figures
// show the hand-off mechanism rather than the normal scheduler's queueing (both threads
// sleep most of the time, so this steals nothing from the machine). Restored by unpin().
void pin(int cpu, bool fifo = true) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (!fifo) return;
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

// The producer pins itself and raises its priority only once the consumer runs with its
// own pinning and priority: before that, a producer spinning at SCHED_FIFO on the
// consumer's CPU could starve it for good.
void wait_until_running(const std::atomic<bool>& ready) {
  while (!ready.load(std::memory_order_acquire)) std::this_thread::yield();
}

// The producer's side of a block, the same for both: once the consumer runs, pin to CPU 0,
// then publish(i) for i = 0 .. kWarmup + kPerRound - 1. Sleeping blocks: SCHED_FIFO, one
// every kPaceNs, sleeping in between; spinning blocks: normal priority, one every
// kSpinPaceNs, busy-waiting in between.
enum class Pace { kSleeping, kSpinning };
template <class Publish>
void produce(Pace pace, const std::atomic<bool>& consumer_ready, Publish publish) {
  wait_until_running(consumer_ready);
  const bool spinning = pace == Pace::kSpinning;
  pin(0, !spinning);
  const int64_t period_ns = spinning ? kSpinPaceNs : kPaceNs;
  int64_t next = rt::now_ns() + period_ns;
  for (uint64_t i = 0; i < kWarmup + kPerRound; ++i) {
    if (spinning) {
      rt::busy_wait_until_ns(next);
    } else {
      rt::sleep_until_ns(next);
    }
    next += period_ns;
    publish(i);
  }
}

struct StampSlot {
  int64_t stamp_ns = 0;
  uint8_t payload[192] = {};
};

// One block through a fresh FrameRing: kWarmup + kPerRound hand-offs, the last kPerRound
// recorded into h.
void ring_block(int consumer_cpu, LatencyHistogram& h) {
  FrameRing<StampSlot> ring(4, 1, [](std::size_t) { return StampSlot{}; });
  std::atomic<bool> consumer_ready{false};
  std::thread consumer([&] {
    pin(consumer_cpu);
    consumer_ready.store(true, std::memory_order_release);
    for (uint64_t seq = 0;; ++seq) {
      if (!ring.wait_upstream(1, seq)) break;
      const int64_t latency_ns = rt::now_ns() - ring.slot(seq).stamp_ns;
      if (seq >= kWarmup) h.record(latency_ns);
      ring.publish(1, seq);
    }
  });
  produce(Pace::kSleeping, consumer_ready, [&](uint64_t seq) {
    // Yield, not spin: on the consumer's CPU at the same FIFO priority a spin never lets
    // it run.
    while (!ring.can_claim(seq)) std::this_thread::yield();
    ring.slot(seq).stamp_ns = rt::now_ns();
    ring.publish(0, seq);
  });
  ring.close(0);
  consumer.join();
  unpin();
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
      cpu_relax();
    }
    for (;;) {
      waiters_.fetch_add(1, std::memory_order_seq_cst);
      const uint32_t e = epoch_.load(std::memory_order_seq_cst);
      const bool ok = ready();
      if (!ok) detail::futex_wait(epoch_, e);
      waiters_.fetch_sub(1, std::memory_order_seq_cst);
      if (ok || ready()) return;  // as SequenceCursor: look once before registering again
    }
  }

 private:
  alignas(kCacheLine) std::atomic<uint32_t> epoch_{0};
  alignas(kCacheLine) std::atomic<uint32_t> waiters_{0};
};

// The same block through a fresh boost::lockfree::spsc_queue of 4 elements + Notifier.
void boost_block(int consumer_cpu, LatencyHistogram& h) {
  boost::lockfree::spsc_queue<StampSlot, boost::lockfree::capacity<4>> queue;
  Notifier notifier;
  std::atomic<bool> done{false};
  std::atomic<bool> consumer_ready{false};
  std::thread consumer([&] {
    pin(consumer_cpu);
    consumer_ready.store(true, std::memory_order_release);
    StampSlot item;
    for (uint64_t i = 0;; ++i) {
      bool got = false;
      notifier.wait([&] {
        got = queue.pop(item);
        return got || done.load(std::memory_order_seq_cst);
      });
      if (!got) break;
      const int64_t latency_ns = rt::now_ns() - item.stamp_ns;
      if (i >= kWarmup) h.record(latency_ns);
    }
  });
  produce(Pace::kSleeping, consumer_ready, [&](uint64_t) {
    StampSlot item;
    item.stamp_ns = rt::now_ns();
    while (!queue.push(item)) std::this_thread::yield();  // as above
    notifier.notify();
  });
  // Wait for the consumer to drain, then tell it to leave.
  while (queue.read_available() != 0) std::this_thread::yield();
  done.store(true, std::memory_order_seq_cst);
  notifier.notify();
  consumer.join();
  unpin();
}

// Spinning blocks: the same hand-offs, nobody sleeps.
void ring_spin_block(int consumer_cpu, LatencyHistogram& h) {
  FrameRing<StampSlot> ring(4, 1, [](std::size_t) { return StampSlot{}; });
  std::atomic<bool> consumer_ready{false};
  std::thread consumer([&] {
    pin(consumer_cpu, false);
    consumer_ready.store(true, std::memory_order_release);
    for (uint64_t seq = 0; seq < kWarmup + kPerRound; ++seq) {
      while (ring.cursor(0).value() <= seq) cpu_relax();
      const int64_t latency_ns = rt::now_ns() - ring.slot(seq).stamp_ns;
      if (seq >= kWarmup) h.record(latency_ns);
      ring.publish(1, seq);
    }
  });
  produce(Pace::kSpinning, consumer_ready, [&](uint64_t seq) {
    while (!ring.can_claim(seq)) cpu_relax();
    ring.slot(seq).stamp_ns = rt::now_ns();
    ring.publish(0, seq);
  });
  consumer.join();
  unpin();
}

void boost_spin_block(int consumer_cpu, LatencyHistogram& h) {
  boost::lockfree::spsc_queue<StampSlot, boost::lockfree::capacity<4>> queue;
  std::atomic<bool> consumer_ready{false};
  std::thread consumer([&] {
    pin(consumer_cpu, false);
    consumer_ready.store(true, std::memory_order_release);
    StampSlot item;
    for (uint64_t i = 0; i < kWarmup + kPerRound; ++i) {
      while (!queue.pop(item)) cpu_relax();
      const int64_t latency_ns = rt::now_ns() - item.stamp_ns;
      if (i >= kWarmup) h.record(latency_ns);
    }
  });
  produce(Pace::kSpinning, consumer_ready, [&](uint64_t) {
    StampSlot item;
    item.stamp_ns = rt::now_ns();
    while (!queue.push(item)) cpu_relax();
  });
  consumer.join();
  unpin();
}

double us(int64_t ns) { return static_cast<double>(ns) / 1e3; }

// Median of the per-round values (sorts its argument).
double median(std::array<double, kRounds>& v) {
  std::sort(v.begin(), v.end());
  return kRounds % 2 == 1 ? v[kRounds / 2] : (v[kRounds / 2 - 1] + v[kRounds / 2]) / 2;
}

void report(benchmark::State& state, const char* side, const LatencyHistogram& h) {
  const std::string s(side);
  state.counters[s + "_p50_us"] = us(h.percentile(50));
  state.counters[s + "_p99_us"] = us(h.percentile(99));
  state.counters[s + "_p999_us"] = us(h.percentile(99.9));
  state.counters[s + "_max_us"] = us(h.max());
  state.counters[s + "_handoffs"] = static_cast<double>(h.count());
}

// kRounds rounds of one ring block and one boost block (AB BA AB ...), then the counters.
template <class RingBlock, class BoostBlock>
void compare_in_rounds(benchmark::State& state, int consumer_cpu, RingBlock ring_block,
                       BoostBlock boost_block) {
  LatencyHistogram ring_all, boost_all, ring_round, boost_round;
  std::array<double, kRounds> p50_diff{}, p99_diff{};
  std::size_t ring_p50_wins = 0, boost_p50_wins = 0, ring_p99_wins = 0, boost_p99_wins = 0;
  for (auto _ : state) {
    ring_all.reset();
    boost_all.reset();
    ring_p50_wins = boost_p50_wins = ring_p99_wins = boost_p99_wins = 0;
    for (std::size_t r = 0; r < kRounds; ++r) {
      ring_round.reset();
      boost_round.reset();
      if (r % 2 == 0) {
        ring_block(consumer_cpu, ring_round);
        boost_block(consumer_cpu, boost_round);
      } else {
        boost_block(consumer_cpu, boost_round);
        ring_block(consumer_cpu, ring_round);
      }
      ring_all.merge(ring_round);
      boost_all.merge(boost_round);
      const int64_t ring_p50 = ring_round.percentile(50);
      const int64_t boost_p50 = boost_round.percentile(50);
      const int64_t ring_p99 = ring_round.percentile(99);
      const int64_t boost_p99 = boost_round.percentile(99);
      p50_diff[r] = us(boost_p50 - ring_p50);
      p99_diff[r] = us(boost_p99 - ring_p99);
      if (ring_p50 < boost_p50) ++ring_p50_wins;
      if (boost_p50 < ring_p50) ++boost_p50_wins;
      if (ring_p99 < boost_p99) ++ring_p99_wins;
      if (boost_p99 < ring_p99) ++boost_p99_wins;
    }
  }
  report(state, "ring", ring_all);
  report(state, "boost", boost_all);
  const auto ratio = [](int64_t boost_ns, int64_t ring_ns) {
    return ring_ns > 0 ? static_cast<double>(boost_ns) / static_cast<double>(ring_ns) : 0.0;
  };
  state.counters["p50_ratio"] = ratio(boost_all.percentile(50), ring_all.percentile(50));
  state.counters["p99_ratio"] = ratio(boost_all.percentile(99), ring_all.percentile(99));
  state.counters["round_p50_diff_us"] = median(p50_diff);
  state.counters["round_p99_diff_us"] = median(p99_diff);
  state.counters["ring_p50_wins"] = static_cast<double>(ring_p50_wins);
  state.counters["boost_p50_wins"] = static_cast<double>(boost_p50_wins);
  state.counters["ring_p99_wins"] = static_cast<double>(ring_p99_wins);
  state.counters["boost_p99_wins"] = static_cast<double>(boost_p99_wins);
  state.counters["rounds"] = static_cast<double>(kRounds);
}

void BM_HandoffRingVsBoost(benchmark::State& state) {
  compare_in_rounds(state, static_cast<int>(state.range(0)), ring_block, boost_block);
}

void BM_HandoffSpinRingVsBoost(benchmark::State& state) {
  compare_in_rounds(state, 1, ring_spin_block, boost_spin_block);
}

BENCHMARK(BM_HandoffSpinRingVsBoost)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(BM_HandoffRingVsBoost)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace adit
