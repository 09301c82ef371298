// RtThread, clocks and memory locking: what a thread asked for versus what it got.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <atomic>
#include <cstring>
#include <string>

#include "platform/rt/clock.h"
#include "platform/rt/memory_lock.h"
#include "platform/rt/rt_thread.h"

namespace adit::rt {
namespace {

TEST(RtThread, NamesAndPinsItself) {
  RtThread t;
  char name[16] = {};
  int cpu = -2;
  ASSERT_TRUE(t.start({"adit-test", 0, SchedPolicy::kOther, 0}, [&] {
    pthread_getname_np(pthread_self(), name, sizeof(name));
    cpu = sched_getcpu();
  }));
  t.join();
  EXPECT_STREQ(name, "adit-test");
  EXPECT_EQ(cpu, 0);
  EXPECT_EQ(t.applied().cpu, 0);
  EXPECT_EQ(t.applied().policy, SchedPolicy::kOther);
  EXPECT_FALSE(t.applied().realtime);
}

TEST(RtThread, RejectsBadConfigWithFieldAndValue) {
  RtThread t;
  const Status s = t.start({"a-name-longer-than-15", -1, SchedPolicy::kOther, 0}, [] {});
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("a-name-longer-than-15"), std::string::npos);
  const Status p = t.start({"x", -1, SchedPolicy::kFifo, 120}, [] {});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("120"), std::string::npos);
}

TEST(RtThread, FifoIsAppliedOrFallsBackToOther) {
  RtThread t;
  int policy = -1;
  ASSERT_TRUE(t.start({"adit-fifo", -1, SchedPolicy::kFifo, 10}, [&] {
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
  }));
  t.join();
  // Whatever the machine allows, applied() tells the truth.
  if (t.applied().realtime) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(t.applied().priority, 10);
  } else {
    EXPECT_EQ(policy, SCHED_OTHER);
    EXPECT_EQ(realtime_warning_count(), 1);
  }
}

TEST(RtThread, DeniedRealtimeWarnsOnceAndRunsAsOther) {
  set_realtime_denied(true);
  for (int i = 0; i < 3; ++i) {
    RtThread t;
    int policy = -1;
    ASSERT_TRUE(t.start({"adit-denied", -1, SchedPolicy::kFifo, 70}, [&] {
      sched_param param{};
      pthread_getschedparam(pthread_self(), &policy, &param);
    }));
    t.join();
    EXPECT_EQ(policy, SCHED_OTHER);
    EXPECT_FALSE(t.applied().realtime);
    EXPECT_EQ(t.applied().policy, SchedPolicy::kOther);
  }
  EXPECT_EQ(realtime_warning_count(), 1);
  set_realtime_denied(false);
}

TEST(RtThread, BadCpuIsReportedNotFatal) {
  RtThread t;
  ASSERT_TRUE(t.start({"adit-cpu", 4096, SchedPolicy::kOther, 0}, [] {}));
  t.join();
  EXPECT_EQ(t.applied().cpu, -1);
}

TEST(Clock, SleepUntilIsAbsoluteAndMonotonic) {
  const int64_t t0 = now_ns();
  const int64_t target = t0 + 2 * kNsPerMs;
  sleep_until_ns(target);
  EXPECT_GE(now_ns(), target);
  sleep_until_ns(t0);  // in the past: returns at once
  busy_wait_until_ns(now_ns() + 1000);
  EXPECT_GT(now_ns(), t0);
}

TEST(MemoryLock, PrefaultAndLockDoNotCrash) {
  prefault_stack(512 * 1024);
  // mlockall may be refused here; either way it returns and the process keeps going.
  (void)lock_memory();
  munlockall();
  SUCCEED();
}

}  // namespace
}  // namespace adit::rt
