// proc_stats: snapshots of this test process (a named thread appears with its CPU time and
// context switches; touching fresh pages counts minor faults), the /proc parsers on fixed
// text, and the JSON of two snapshots.
#include "platform/proc_stats.h"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/mman.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

namespace adit {
namespace {

TEST(ProcStats, ParsesStatWithSpacesAndParensInTheName) {
  // Fields from a real /proc/PID/stat, name "(a b) c".
  const std::string line =
      "1234 ((a b) c) S 1 1234 1234 0 -1 4194560 517 0 3 0 25 7 0 0 20 0 1 0 100 1000 200";
  uint64_t mn = 0, mj = 0, ut = 0, st = 0;
  ASSERT_TRUE(parse_stat_line(line, mn, mj, ut, st));
  EXPECT_EQ(mn, 517u);
  EXPECT_EQ(mj, 3u);
  EXPECT_EQ(ut, 25u);
  EXPECT_EQ(st, 7u);
  EXPECT_FALSE(parse_stat_line("1234 (x S 1 2", mn, mj, ut, st));
  EXPECT_FALSE(parse_stat_line("1234 (x) S 1 2 3", mn, mj, ut, st));
}

TEST(ProcStats, ParsesStatusFieldsAtLineStart) {
  const std::string status =
      "Name:\tadit\nVmRSS:\t   12345 kB\nvoluntary_ctxt_switches:\t17\n"
      "nonvoluntary_ctxt_switches:\t4\n";
  uint64_t v = 0;
  ASSERT_TRUE(parse_status_field(status, "VmRSS", v));
  EXPECT_EQ(v, 12345u);
  ASSERT_TRUE(parse_status_field(status, "voluntary_ctxt_switches", v));
  EXPECT_EQ(v, 17u);  // not the "nonvoluntary_" line
  ASSERT_TRUE(parse_status_field(status, "nonvoluntary_ctxt_switches", v));
  EXPECT_EQ(v, 4u);
  EXPECT_FALSE(parse_status_field(status, "VmHWM", v));
}

TEST(ProcStats, SelfSnapshotSeesNamedThreadAndFaults) {
  std::atomic<bool> ready{false}, stop{false};
  std::thread worker([&] {
    pthread_setname_np(pthread_self(), "soak-probe");
    // Burn a little CPU and sleep a few times (voluntary switches).
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(60);
    volatile uint64_t x = 0;
    while (std::chrono::steady_clock::now() < until) x = x + 1;
    for (int i = 0; i < 5; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ready = true;
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  const ProcessSnapshot start = take_snapshot();
  ASSERT_TRUE(start.ok) << start.error;
  EXPECT_GT(start.rss_kb, 0u);
  const ThreadStats* probe = nullptr;
  for (const ThreadStats& t : start.threads) {
    if (t.name == "soak-probe") probe = &t;
  }
  ASSERT_NE(probe, nullptr) << "named thread not listed";
  EXPECT_GE(probe->voluntary_ctxt_switches, 5u);
  EXPECT_GE(probe->cpu_s, 0.0);

  // 8 MiB of fresh anonymous pages, each touched once: at least one minor fault a page
  // (fewer with transparent huge pages, so only "some" is asserted).
  const std::size_t bytes = 8u << 20;
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  for (std::size_t i = 0; i < bytes; i += 4096) static_cast<volatile char*>(p)[i] = 1;
  const ProcessSnapshot end = take_snapshot();
  munmap(p, bytes);
  stop = true;
  worker.join();
  ASSERT_TRUE(end.ok) << end.error;
  EXPECT_GT(end.minor_faults, start.minor_faults);
  EXPECT_GE(end.threads.size(), 2u);

  const std::string j = to_json(start, end);
  for (const char* key : {"\"rss_kb_start\"", "\"rss_kb_end\"", "\"minor_faults_after_start\"",
                          "\"major_faults_after_start\"", "\"threads\"", "\"cpu_s\"",
                          "\"voluntary_ctxt_switches\"", "\"involuntary_ctxt_switches\"",
                          "\"name\":\"soak-probe\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " missing in " << j;
  }
}

TEST(ProcStats, StealTimeOfCpus) {
  EXPECT_GE(cpu_steal_s(-1), 0.0);
  EXPECT_GE(cpu_steal_s(0), 0.0);
  EXPECT_EQ(cpu_steal_s(100000), -1.0);
}

TEST(ProcStats, MissingProcessIsAnErrorNotACrash) {
  // PIDs above pid_max (at most 2^22) never exist.
  const ProcessSnapshot s = take_snapshot(1 << 23);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("/proc/"), std::string::npos) << s.error;
  EXPECT_NE(to_json(s, s).find("\"error\""), std::string::npos);
}

}  // namespace
}  // namespace adit
