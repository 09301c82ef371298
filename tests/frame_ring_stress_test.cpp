// FrameRing + SequenceCursor under real threads: a producer and a chain of stages hand
// slots on by sequence numbers. Every slot carries a payload derived from its sequence
// and a stamp per stage; each stage checks what came before, the last stage checks it
// all, so a lost, duplicated, reordered or torn frame fails the test.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "memory/frame_ring.h"

namespace adit {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr uint64_t kFrames = 100'000;
#else
constexpr uint64_t kFrames = 300'000;
#endif

constexpr std::size_t kWords = 61;  // a slot spans several cache lines

struct TestSlot {
  uint64_t seq = 0;
  std::array<uint64_t, kWords> payload{};
  std::array<uint64_t, 5> stamps{};  // stage i (1..4) writes seq * 31 + i
};

uint64_t word(uint64_t seq, std::size_t i) { return seq * 0x9E3779B97F4A7C15ull + i; }

struct Outcome {
  uint64_t bad = 0;
  uint64_t processed = 0;
  uint64_t checksum = 0;
};

// Runs the producer + `stages` stage threads over `frames` sequences through `slots` slots.
std::vector<Outcome> run_chain(std::size_t slots, std::size_t stages, uint64_t frames) {
  FrameRing<TestSlot> ring(slots, stages, [](std::size_t) { return TestSlot{}; });
  std::vector<Outcome> outcome(stages);
  std::vector<std::thread> threads;
  for (std::size_t st = 1; st <= stages; ++st) {
    threads.emplace_back([&, st] {
      Outcome& out = outcome[st - 1];
      for (uint64_t seq = 0;; ++seq) {
        if (!ring.wait_upstream(st, seq)) break;
        TestSlot& s = ring.slot(seq);
        bool ok = s.seq == seq;
        for (std::size_t i = 0; i < kWords; ++i) ok = ok && s.payload[i] == word(seq, i);
        for (std::size_t j = 1; j < st; ++j) ok = ok && s.stamps[j] == seq * 31 + j;
        if (!ok) ++out.bad;
        s.stamps[st] = seq * 31 + st;
        out.checksum += s.payload[seq % kWords];
        ++out.processed;
        ring.publish(st, seq);
      }
      ring.close(st);
    });
  }
  uint64_t full_spins = 0;
  for (uint64_t seq = 0; seq < frames; ++seq) {
    while (!ring.can_claim(seq)) {
      // The test producer waits (the real release thread drops instead).
      ring.cursor(stages).value();
      std::this_thread::yield();
      ++full_spins;
    }
    TestSlot& s = ring.slot(seq);
    s.seq = seq;
    for (std::size_t i = 0; i < kWords; ++i) s.payload[i] = word(seq, i);
    s.stamps = {};
    ring.publish(0, seq);
  }
  ring.close(0);
  for (auto& t : threads) t.join();
  EXPECT_EQ(ring.cursor(stages).value(), frames);
  (void)full_spins;
  return outcome;
}

uint64_t expected_checksum(uint64_t frames) {
  uint64_t sum = 0;
  for (uint64_t seq = 0; seq < frames; ++seq) sum += word(seq, seq % kWords);
  return sum;
}

class FrameRingStress : public ::testing::TestWithParam<std::size_t> {};

TEST_P(FrameRingStress, FourStagesSeeEveryFrameOnceIntact) {
  const std::size_t slots = GetParam();
  const uint64_t frames = slots == 4 ? kFrames : kFrames / 3;
  const auto outcome = run_chain(slots, 4, frames);
  const uint64_t sum = expected_checksum(frames);
  for (std::size_t st = 0; st < outcome.size(); ++st) {
    EXPECT_EQ(outcome[st].bad, 0u) << "stage " << st + 1;
    EXPECT_EQ(outcome[st].processed, frames) << "stage " << st + 1;
    EXPECT_EQ(outcome[st].checksum, sum) << "stage " << st + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(Slots, FrameRingStress, ::testing::Values(1, 2, 4, 7));

TEST(FrameRing, CanClaimOnlyWhenLastStageIsKBehind) {
  FrameRing<int> ring(2, 2, [](std::size_t) { return 0; });
  EXPECT_TRUE(ring.can_claim(0));
  EXPECT_TRUE(ring.can_claim(1));
  EXPECT_FALSE(ring.can_claim(2));  // slot 0 still holds sequence 0
  ring.publish(0, 0);
  ring.publish(1, 0);
  EXPECT_FALSE(ring.can_claim(2));  // stage 1 done is not enough
  ring.publish(2, 0);
  EXPECT_TRUE(ring.can_claim(2));
  EXPECT_FALSE(ring.can_claim(3));
}

TEST(FrameRing, CloseDrainsDownstreamThenStops) {
  FrameRing<int> ring(4, 1, [](std::size_t) { return 0; });
  ring.publish(0, 0);
  ring.publish(0, 1);
  ring.close(0);
  EXPECT_TRUE(ring.wait_upstream(1, 0));
  EXPECT_TRUE(ring.wait_upstream(1, 1));
  EXPECT_FALSE(ring.wait_upstream(1, 2));
}

TEST(FrameRing, AbortWakesASleepingWaiter) {
  FrameRing<int> ring(4, 1, [](std::size_t) { return 0; });
  std::atomic<int> result{-1};
  std::thread waiter([&] { result = ring.wait_upstream(1, 0) ? 1 : 0; });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // let it reach the futex
  ring.abort();
  waiter.join();
  EXPECT_EQ(result.load(), 0);
}

TEST(SequenceCursor, ManyWaitersAllWakeOnPublish) {
  SequenceCursor cursor;
  std::atomic<int> woken{0};
  std::vector<std::thread> waiters;
  for (int i = 0; i < 4; ++i) {
    waiters.emplace_back([&] {
      if (cursor.wait_greater(0)) woken.fetch_add(1);
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  cursor.publish(1);
  for (auto& t : waiters) t.join();
  EXPECT_EQ(woken.load(), 4);
}

// Ping-pong: two threads alternate through two cursors, so every hand-off goes through
// the sleep/wake path as often as the scheduler allows.
TEST(SequenceCursor, PingPongNeverLosesAWakeup) {
  SequenceCursor ping;
  SequenceCursor pong;
  const uint64_t rounds = kFrames / 10;
  std::thread other([&] {
    for (uint64_t i = 0; i < rounds; ++i) {
      ASSERT_TRUE(ping.wait_greater(i));
      pong.publish(i + 1);
    }
  });
  for (uint64_t i = 0; i < rounds; ++i) {
    ping.publish(i + 1);
    ASSERT_TRUE(pong.wait_greater(i));
  }
  other.join();
  EXPECT_EQ(pong.value(), rounds);
}

}  // namespace
}  // namespace adit
