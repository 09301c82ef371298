// End-to-end tests of the DDS telemetry: transport choice, publish/receive in one process
// and across processes (UDP, and iceoryx shared memory with a RouDi this test starts), a
// late and a crashing subscriber, RouDi killed mid-run, queue overflow, and `adit monitor`
// (JSON output, malformed samples, bad arguments). Each test has its own domain id.
// Assertions are on behaviour (counts, flags, exit codes), never on timing; the waits
// below are generous upper bounds.
#include <fcntl.h>
#include <poll.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/telemetry_publisher.h"
#include "platform/dds/telemetry_subscriber.h"
#include "platform/dds/topics.h"
#include "platform/dds/transport.h"
#include "tests/tests_support/test_support.h"

namespace adit::dds {
namespace {

using Clock = std::chrono::steady_clock;

// Tests choose the transport themselves, whatever the caller's environment says.
void clean_env() {
  unsetenv("CYCLONEDDS_URI");
  unsetenv("ADIT_DDS_SHM");
  unsetenv("ROS_DOMAIN_ID");
}

// ---- a child process whose stdout we read ----------------------------------------------
struct Child {
  pid_t pid = -1;
  int out = -1;
  std::string output;
  int exit_code = -1;
};

// Starts argv with extra environment entries ("K=V"); stdout+stderr into a pipe.
Child spawn(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
  for (const auto& e : env) env_strings.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) return {};
  Child c;
  c.pid = fork();
  if (c.pid == 0) {  // only async-signal-safe calls until exec
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  close(fds[1]);
  c.out = fds[0];
  return c;
}

// Reads the child's output until it contains needle or timeout_s passed.
bool read_until(Child& c, const std::string& needle, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (c.output.find(needle) == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0 || c.out < 0) return false;
    pollfd p{c.out, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char buf[4096];
    const ssize_t n = read(c.out, buf, sizeof buf);
    if (n <= 0) {
      close(c.out);
      c.out = -1;
      return c.output.find(needle) != std::string::npos;
    }
    c.output.append(buf, static_cast<std::size_t>(n));
  }
  return true;
}

// Waits for the child to exit (SIGKILL after timeout_s); collects the rest of its output.
int finish(Child& c, double timeout_s) {
  read_until(c, "\x01never\x01", timeout_s);  // until EOF or timeout
  int status = 0;
  if (waitpid(c.pid, &status, WNOHANG) == 0) {
    kill(c.pid, SIGKILL);
    waitpid(c.pid, &status, 0);
  }
  if (c.out >= 0) close(c.out);
  c.out = -1;
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return c.exit_code;
}

std::string peer() { return ADIT_DDS_TEST_PEER; }

// ---- an in-process publisher fed like the executor feeds it -----------------------------
struct TestPipeline {
  SpscQueue<TelemetryEvent> events{1024};
  SpscQueue<PlanEvent> plans{16};
  PipelineCounters counters;
  std::unique_ptr<TelemetryPublisher> publisher;
  uint64_t next_frame = 0;

  Status open(int domain, ShmMode shm, std::size_t = 0) {
    TelemetryConfig cfg;
    cfg.domain.domain_id = domain;
    cfg.domain.shm = shm;
    cfg.window_s = 0.2f;
    cfg.roudi_check_s = 0.2f;
    cfg.cpu_core = -1;
    auto p = TelemetryPublisher::create(cfg, {&events}, &plans, &counters);
    if (!p) return p.error();
    publisher = std::move(p.value());
    return publisher->start();
  }
  bool push_miss() {
    TelemetryEvent e;
    e.kind = TelemetryKind::kDeadlineMiss;
    e.stage = StageId::kAstar;
    e.frame = next_frame++;
    e.latency_ns = 130'000'000;
    e.budget_ns = 100'000'000;
    PipelineCounters::add(counters.frames);
    PipelineCounters::add(counters.misses);
    return push_or_count_lost(events, e, counters);
  }
  bool push_plan(uint64_t frame) {
    PlanEvent p;
    p.frame = frame;
    p.count = 3;
    for (uint32_t i = 0; i < 3; ++i) {
      p.points_m[i][0] = static_cast<float>(i);
      p.points_m[i][1] = 2.0f;
      p.points_m[i][2] = -1.5f;
    }
    p.end_point_m[0] = 2.0f;
    return push_or_count_lost(plans, p, counters);
  }
  // Waits until the miss writer matched `readers` readers.
  bool wait_matched(int32_t readers, double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      if (publisher->matched_readers(Topic::kDeadlineMiss) >= readers) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
};

struct Collect : TelemetryHandler {
  std::vector<adit_msg_dds__DeadlineMiss_> misses;
  std::vector<adit_msg_dds__DeadlineStats_> stats;
  std::vector<adit_msg_dds__Plan_> plans;
  std::vector<adit_msg_dds__StageStats_> stage_stats;
  void on_stats(const adit_msg_dds__DeadlineStats_& s) override { stats.push_back(s); }
  void on_stage_stats(const adit_msg_dds__StageStats_& s) override { stage_stats.push_back(s); }
  void on_miss(const adit_msg_dds__DeadlineMiss_& m) override { misses.push_back(m); }
  void on_plan(const adit_msg_dds__Plan_& p) override { plans.push_back(p); }
};

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// ---- transport ---------------------------------------------------------------------------
TEST(DdsTransport, DomainIdParsing) {
  EXPECT_EQ(*parse_domain_id("0", "x"), 0);
  EXPECT_EQ(*parse_domain_id("232", "x"), 232);
  EXPECT_FALSE(parse_domain_id("233", "x").has_value());
  EXPECT_FALSE(parse_domain_id("-1", "x").has_value());
  EXPECT_FALSE(parse_domain_id("7a", "x").has_value());
  EXPECT_FALSE(parse_domain_id("", "x").has_value());
  setenv("ROS_DOMAIN_ID", "banana", 1);
  Expected<int> bad = domain_id_from_env();
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("ROS_DOMAIN_ID='banana'"), std::string::npos);
  setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(*domain_id_from_env(), 42);
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(*domain_id_from_env(), 0);
}

TEST(DdsTransport, BuiltinConfigAddsSharedMemoryOnlyWhenAsked) {
  EXPECT_EQ(builtin_config_xml(false).find("SharedMemory"), std::string::npos);
  const std::string with = builtin_config_xml(true);
  EXPECT_NE(with.find("<SharedMemory><Enable>true</Enable>"), std::string::npos);
  EXPECT_NE(with.find("<NetworkInterface name=\"lo\" multicast=\"true\"/>"), std::string::npos);
  EXPECT_NE(with.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(with.find("<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"), std::string::npos);
}

// RouDi liveness from a private prefix directory: stale files prove nothing, a held lock
// plus a bound socket mean alive.
TEST(DdsTransport, RoudiLivenessIgnoresStaleFiles) {
  const std::string dir = test::make_temp_dir() + "/";
  EXPECT_FALSE(roudi_alive(dir.c_str()));  // nothing there
  const std::string lock_path = dir + "iox-unique-roudi.lock";
  const std::string sock_path = dir + "roudi";
  const int lock_fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(lock_fd, 0);
  int s = socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock_path.c_str());
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  close(s);  // a socket file nobody is bound to any more: stale
  EXPECT_FALSE(roudi_alive(dir.c_str()));  // lock file free, socket stale
  ASSERT_EQ(flock(lock_fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_FALSE(roudi_alive(dir.c_str()));  // lock held, socket stale
  unlink(sock_path.c_str());
  s = socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_TRUE(roudi_alive(dir.c_str()));  // lock held, socket bound
  close(s);
  close(lock_fd);
  unlink(sock_path.c_str());
  unlink(lock_path.c_str());
  rmdir(dir.c_str());
}

TEST(DdsTransport, ShmOffGivesUdpWriters) {
  clean_env();
  TestPipeline p;
  ASSERT_TRUE(p.open(101, ShmMode::kOff).has_value());
  const TelemetryStatus st = p.publisher->status();
  EXPECT_FALSE(st.shm);
  EXPECT_EQ(st.source, ConfigSource::kBuiltin);
  EXPECT_EQ(st.domain_id, 101);
}

// CYCLONEDDS_URI replaces the built-in configuration and is reported as "user".
TEST(DdsTransport, UserConfigFromCycloneddsUri) {
  clean_env();
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface "
         "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer "
         "address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>",
         1);
  TestPipeline p;
  const Status ok = p.open(112, ShmMode::kAuto);
  unsetenv("CYCLONEDDS_URI");
  ASSERT_TRUE(ok.has_value()) << ok.error().message;
  const TelemetryStatus st = p.publisher->status();
  EXPECT_EQ(st.source, ConfigSource::kUser);
  EXPECT_FALSE(p.publisher->participant().shm_configured());
  EXPECT_FALSE(st.shm);
  EXPECT_STREQ(config_source_name(st.source), "user");
}

// ---- one process, UDP -------------------------------------------------------------------
TEST(DdsTelemetry, PublishAndReceiveInOneProcess) {
  clean_env();
  TestPipeline p;
  ASSERT_TRUE(p.open(102, ShmMode::kOff).has_value());
  DomainConfig dc;
  dc.domain_id = 102;
  dc.shm = ShmMode::kOff;
  auto sub = TelemetrySubscriber::create(dc);
  ASSERT_TRUE(sub.has_value()) << sub.error().message;
  ASSERT_TRUE(p.wait_matched(1, 10.0));
  constexpr int kMisses = 20;
  for (int i = 0; i < kMisses; ++i) ASSERT_TRUE(p.push_miss());
  TelemetryEvent done;
  done.kind = TelemetryKind::kFrameDone;
  done.latency_ns = 40'000'000;
  done.stage_ns[stage_position(StageId::kEndpoint)] = 7'000'000;  // wire index 2
  ASSERT_TRUE(p.events.try_push(done));
  ASSERT_TRUE(p.push_plan(7));

  Collect got;
  const auto end = Clock::now() + std::chrono::seconds(10);
  TelemetryEvent explored;
  explored.kind = TelemetryKind::kExploreStep;
  explored.stage = StageId::kExplore;
  explored.latency_ns = 3'000'000;
  explored.budget_ns = 2'000'000;  // over budget: one overrun
  ASSERT_TRUE(p.events.try_push(explored));
  while (Clock::now() < end &&
         (got.misses.size() < kMisses || got.plans.empty() || got.stats.empty() ||
          got.stats.back().misses < kMisses || got.stage_stats.empty())) {
    (*sub)->poll(DDS_MSECS(50), got);
  }
  ASSERT_EQ(got.misses.size(), static_cast<std::size_t>(kMisses));
  for (int i = 0; i < kMisses; ++i) {
    EXPECT_EQ(got.misses[static_cast<std::size_t>(i)].frame, static_cast<uint64_t>(i));
    EXPECT_EQ(got.misses[static_cast<std::size_t>(i)].stage, 3);
    EXPECT_FLOAT_EQ(got.misses[static_cast<std::size_t>(i)].latency_ms, 130.0f);
    EXPECT_FLOAT_EQ(got.misses[static_cast<std::size_t>(i)].budget_ms, 100.0f);
  }
  ASSERT_FALSE(got.plans.empty());
  EXPECT_EQ(got.plans.back().frame, 7u);
  EXPECT_EQ(got.plans.back().count, 3u);
  EXPECT_FLOAT_EQ(got.plans.back().points_m[3], 1.0f);  // point 1, x
  EXPECT_FLOAT_EQ(got.plans.back().points_m[8], -1.5f);  // point 2, z
  ASSERT_FALSE(got.stats.empty());
  EXPECT_EQ(got.stats.back().misses, static_cast<uint64_t>(kMisses));  // from the counters
  EXPECT_EQ(got.stats.back().frames, static_cast<uint64_t>(kMisses));
  bool saw_done = false;
  for (const auto& s : got.stats) {
    if (s.latency_max_ms > 0.0f) {
      saw_done = true;
      EXPECT_FLOAT_EQ(s.latency_max_ms, 40.0f);
      EXPECT_FLOAT_EQ(s.stage_max_ms[2], 7.0f);
    }
  }
  EXPECT_TRUE(saw_done);
  // rt/adit/stage_stats: every stage of the stage table by name, then the explorer.
  ASSERT_FALSE(got.stage_stats.empty());
  bool saw_stage_figures = false;
  for (const adit_msg_dds__StageStats_& st : got.stage_stats) {
    ASSERT_EQ(st.count, kFrameStageCount + 1);
    for (std::size_t i = 0; i < kFrameStageCount; ++i) {
      EXPECT_STREQ(st.stages[i].name, kFrameStages[i].name);
      EXPECT_EQ(st.stages[i].stage, static_cast<uint8_t>(kFrameStages[i].id));
    }
    EXPECT_STREQ(st.stages[kFrameStageCount].name, "explore");
    const adit_msg_dds__StageFigure_& endpoint = st.stages[stage_position(StageId::kEndpoint)];
    if (endpoint.runs > 0) {
      saw_stage_figures = true;
      EXPECT_FLOAT_EQ(endpoint.max_ms, 7.0f);
    }
    if (st.stages[kFrameStageCount].runs > 0) {
      EXPECT_FLOAT_EQ(st.stages[kFrameStageCount].max_ms, 3.0f);
      EXPECT_EQ(st.stages[kFrameStageCount].overruns, 1u);
    }
  }
  EXPECT_TRUE(saw_stage_figures);
  EXPECT_EQ((*sub)->counts().malformed, 0u);
  p.publisher->stop();
  EXPECT_EQ(p.publisher->status().write_failures, 0u);
  EXPECT_GT(p.publisher->status().stage_stats_written, 0u);
}

// Sink mode (the Executor drains its own queues and calls on_event/on_plan): no borrowed
// queues or counters; totals are counted from the events.
TEST(DdsTelemetry, SinkModeCountsFromEvents) {
  clean_env();
  TelemetryConfig cfg;
  cfg.domain.domain_id = 111;
  cfg.domain.shm = ShmMode::kOff;
  cfg.cpu_core = -1;
  cfg.window_s = 0.2f;
  cfg.period_ms = 100.0f;
  auto pub = TelemetryPublisher::create(cfg, {}, nullptr, nullptr);
  ASSERT_TRUE(pub.has_value()) << pub.error().message;
  DomainConfig dc = cfg.domain;
  auto sub = TelemetrySubscriber::create(dc);
  ASSERT_TRUE(sub.has_value()) << sub.error().message;
  ASSERT_TRUE((*pub)->start().has_value());
  for (int i = 0; i < 2000 && (*pub)->matched_readers(Topic::kDeadlineStats) < 1; ++i) sleep_ms(5);
  ASSERT_GE((*pub)->matched_readers(Topic::kDeadlineStats), 1);
  TelemetryEvent e;
  for (uint64_t f = 0; f < 10; ++f) {  // 8 on time, 1 late (+ its miss), 1 dropped
    e = TelemetryEvent{};
    e.frame = f;
    e.kind = f == 9 ? TelemetryKind::kFrameDropped : TelemetryKind::kFrameDone;
    e.stage = f == 9 ? StageId::kRelease : StageId::kAstar;
    e.latency_ns = f == 8 ? 150'000'000 : 50'000'000;
    (*pub)->on_event(e);
    if (f == 8) {
      e.kind = TelemetryKind::kDeadlineMiss;
      e.budget_ns = 100'000'000;
      (*pub)->on_event(e);
    }
  }
  PlanEvent plan;
  plan.frame = 3;
  (*pub)->on_plan(plan);
  Collect got;
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < end && (got.stats.empty() || got.stats.back().frames < 10 ||
                                got.misses.size() < 2 || got.plans.empty())) {
    (*sub)->poll(DDS_MSECS(50), got);
  }
  ASSERT_FALSE(got.stats.empty());
  const auto& last = got.stats.back();
  EXPECT_EQ(last.frames, 10u);
  EXPECT_EQ(last.completed, 8u);
  EXPECT_EQ(last.misses, 1u);
  EXPECT_EQ(last.drops, 1u);
  ASSERT_EQ(got.misses.size(), 2u);  // the miss and the drop
  EXPECT_EQ(got.misses[0].frame, 8u);
  EXPECT_EQ(got.misses[1].stage, 4u);
  ASSERT_FALSE(got.plans.empty());
  EXPECT_EQ(got.plans.back().frame, 3u);
}

// ---- two processes ----------------------------------------------------------------------
// The child subscribes with `extra_env`; the parent publishes with the built-in config.
void two_process_run(int domain, ShmMode parent_shm, const std::vector<std::string>& extra_env,
                     bool expect_shm) {
  TestPipeline p;
  ASSERT_TRUE(p.open(domain, parent_shm).has_value());
  EXPECT_EQ(p.publisher->status().shm, expect_shm);
  constexpr int kMisses = 30;
  Child c = spawn({peer(), "sub", std::to_string(domain), "15", std::to_string(kMisses)}, extra_env);
  ASSERT_TRUE(read_until(c, "ready", 15.0)) << c.output;
  ASSERT_TRUE(p.wait_matched(1, 10.0)) << "the child's reader was not matched";
  for (int i = 0; i < kMisses; ++i) {
    ASSERT_TRUE(p.push_miss());
    sleep_ms(2);
  }
  EXPECT_EQ(finish(c, 20.0), 0) << c.output;
  EXPECT_NE(c.output.find("misses=" + std::to_string(kMisses)), std::string::npos) << c.output;
  EXPECT_NE(c.output.find(expect_shm ? "shm=1" : "shm=0"), std::string::npos) << c.output;
}

TEST(DdsTelemetry, TwoProcessesOverUdp) {
  clean_env();
  two_process_run(103, ShmMode::kOff, {"ADIT_DDS_SHM=off"}, false);
}

// A subscriber configured with the DDS notes' loopback config (127.0.0.1, no multicast)
// discovers adit's built-in configuration.
TEST(DdsTelemetry, InteroperatesWithTheNotesLoopbackConfig) {
  clean_env();
  const std::string notes_xml =
      "CYCLONEDDS_URI=<CycloneDDS><Domain Id=\"any\"><General><Interfaces>"
      "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General><Discovery>"
      "<ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
  two_process_run(104, ShmMode::kOff, {notes_xml}, false);
}

TEST(DdsTelemetry, LateJoiningSubscriberGetsTheNewSamples) {
  clean_env();
  TestPipeline p;
  ASSERT_TRUE(p.open(105, ShmMode::kOff).has_value());
  std::atomic<bool> run{true};
  std::thread producer([&] {
    while (run.load()) {
      p.push_miss();
      sleep_ms(20);
    }
  });
  sleep_ms(800);  // published to nobody
  Child c = spawn({peer(), "sub", "105", "15", "10"}, {"ADIT_DDS_SHM=off"});
  const int rc = finish(c, 20.0);
  run.store(false);
  producer.join();
  EXPECT_EQ(rc, 0) << c.output;
  EXPECT_NE(c.output.find("misses=10"), std::string::npos) << c.output;
}

TEST(DdsTelemetry, CrashingSubscriberDoesNotStallThePublisher) {
  clean_env();
  TestPipeline p;
  ASSERT_TRUE(p.open(106, ShmMode::kOff).has_value());
  Child c = spawn({peer(), "sub", "106", "60", "0"}, {"ADIT_DDS_SHM=off"});
  ASSERT_TRUE(read_until(c, "ready", 15.0)) << c.output;
  ASSERT_TRUE(p.wait_matched(1, 10.0));
  uint64_t pushed = 0;
  for (int i = 0; i < 50; ++i, sleep_ms(5)) pushed += p.push_miss() ? 1u : 0u;
  kill(c.pid, SIGKILL);
  finish(c, 5.0);
  // Keep publishing while the dead reader is still matched (until its lease expires).
  for (int i = 0; i < 300; ++i, sleep_ms(5)) pushed += p.push_miss() ? 1u : 0u;
  p.publisher->stop();
  const TelemetryStatus st = p.publisher->status();
  EXPECT_EQ(st.events, pushed);  // everything queued was drained
  EXPECT_EQ(st.misses_written + st.write_failures, pushed);
  EXPECT_GT(st.misses_written, 50u);  // kept writing after the crash
  EXPECT_EQ(st.events_lost + pushed, p.next_frame);
}

// A full queue loses events and counts them; the producer never waits.
TEST(DdsTelemetry, QueueOverflowCountsLostEventsAndNeverBlocks) {
  clean_env();
  TestPipeline p;
  SpscQueue<TelemetryEvent> tiny(8);
  TelemetryConfig cfg;
  cfg.domain.domain_id = 107;
  cfg.domain.shm = ShmMode::kOff;
  cfg.cpu_core = -1;
  cfg.poll_ms = 20.0f;  // a slow consumer
  auto pub = TelemetryPublisher::create(cfg, {&tiny}, nullptr, &p.counters);
  ASSERT_TRUE(pub.has_value()) << pub.error().message;
  ASSERT_TRUE((*pub)->start().has_value());
  constexpr uint64_t kEvents = 20000;
  uint64_t queued = 0;
  TelemetryEvent e;
  e.kind = TelemetryKind::kFrameDone;
  for (uint64_t i = 0; i < kEvents; ++i) {
    e.frame = i;
    queued += push_or_count_lost(tiny, e, p.counters) ? 1u : 0u;
  }
  (*pub)->stop();
  const TelemetryStatus st = (*pub)->status();
  EXPECT_GT(st.events_lost, 0u);
  EXPECT_EQ(st.events_lost + queued, kEvents);
  EXPECT_EQ(st.events, queued);
}

// ---- adit monitor -----------------------------------------------------------------------
std::string monitor_command(int domain, const std::string& args) {
  return "ADIT_DDS_SHM=off '" + test::adit_binary() + "' monitor --domain " +
         std::to_string(domain) + " " + args + " 2>/dev/null";
}

TEST(DdsMonitor, JsonPrintsThePublishedSamples) {
  clean_env();
  if (test::adit_binary().empty()) GTEST_SKIP() << "ADIT_BIN is not set (run through ctest)";
  TestPipeline p;
  ASSERT_TRUE(p.open(108, ShmMode::kOff).has_value());
  std::atomic<bool> run{true};
  std::thread producer([&] {
    while (run.load()) {
      p.push_miss();
      p.push_plan(p.next_frame);
      sleep_ms(50);
    }
  });
  const test::CommandResult r = test::run_command(monitor_command(108, "--json --duration 2"));
  run.store(false);
  producer.join();
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("{\"type\":\"deadline_miss\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("{\"type\":\"deadline_stats\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("{\"type\":\"plan\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"stage\":3,\"latency_ms\":130,\"budget_ms\":100"), std::string::npos);
  EXPECT_NE(r.output.find("{\"type\":\"summary\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"malformed\":0"), std::string::npos) << r.output;
  // One line per sample: every line is a JSON object.
  std::size_t start = 0;
  while (start < r.output.size()) {
    const std::size_t nl = r.output.find('\n', start);
    const std::string line = r.output.substr(start, nl - start);
    EXPECT_TRUE(line.size() >= 2 && line.front() == '{' && line.back() == '}') << line;
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
}

// Garbage in valid types (NaN, infinities, impossible stage and point count) on all three
// topics: the monitor keeps running, ignores them, counts them and still shows good ones.
TEST(DdsMonitor, IgnoresMalformedSamples) {
  clean_env();
  if (test::adit_binary().empty()) GTEST_SKIP() << "ADIT_BIN is not set (run through ctest)";
  DomainConfig dc;
  dc.domain_id = 109;
  dc.shm = ShmMode::kOff;
  auto pp = DdsParticipant::open(dc);
  ASSERT_TRUE(pp.has_value()) << pp.error().message;
  dds_entity_t w[kTopicCount];
  for (int i = 0; i < kTopicCount; ++i) {
    const auto t = static_cast<Topic>(i);
    dds_qos_t* q = create_topic_qos(t);
    w[i] = dds_create_writer(pp->handle(), create_topic(pp->handle(), t), q, nullptr);
    dds_delete_qos(q);
    ASSERT_GT(w[i], 0);
  }
  std::atomic<bool> run{true};
  std::thread garbage([&] {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    uint64_t k = 0;
    while (run.load()) {
      adit_msg_dds__DeadlineStats_ s{};
      s.frames = 5;
      s.completed = 500;  // contradicts frames
      s.period_ms = nan;
      s.latency_p99_ms = inf;
      dds_write(w[0], &s);
      adit_msg_dds__DeadlineMiss_ m{};
      m.frame = k;
      m.stage = 200;
      m.latency_ms = -inf;
      dds_write(w[1], &m);
      adit_msg_dds__Plan_ pl{};
      pl.count = 0xffffffffu;
      pl.vehicle_m[0] = nan;
      dds_write(w[2], &pl);
      adit_msg_dds__DeadlineMiss_ good{};
      good.frame = 1000 + k;
      good.stage = 1;
      good.latency_ms = 12.5f;
      good.budget_ms = 10.0f;
      dds_write(w[1], &good);
      ++k;
      sleep_ms(30);
    }
  });
  const test::CommandResult json = test::run_command(monitor_command(109, "--json --duration 1.5"));
  const test::CommandResult plain = test::run_command(monitor_command(109, "--duration 1"));
  run.store(false);
  garbage.join();
  EXPECT_EQ(json.exit_code, 0) << json.output;
  EXPECT_EQ(json.output.find("nan"), std::string::npos) << json.output;
  EXPECT_EQ(json.output.find("inf"), std::string::npos) << json.output;
  EXPECT_EQ(json.output.find("\"stage\":200"), std::string::npos) << json.output;
  EXPECT_NE(json.output.find("\"stage\":1,\"latency_ms\":12.5"), std::string::npos) << json.output;
  EXPECT_EQ(json.output.find("\"malformed\":0"), std::string::npos) << json.output;
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_NE(plain.output.find("MISS frame"), std::string::npos) << plain.output;
  EXPECT_NE(plain.output.find("malformed samples ignored"), std::string::npos) << plain.output;
}

TEST(DdsMonitor, BadArgumentsExitTwoWithOneLine) {
  if (test::adit_binary().empty()) GTEST_SKIP() << "ADIT_BIN is not set (run through ctest)";
  const std::string bin = "'" + test::adit_binary() + "' monitor ";
  for (const char* args : {"--duration -1", "--duration", "--domain 999", "--bogus"}) {
    const test::CommandResult r = test::run_command(bin + args + " 2>&1");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << ": " << r.output;
  }
  const test::CommandResult env = test::run_command("ROS_DOMAIN_ID=x " + bin + "--duration 1 2>&1");
  EXPECT_EQ(env.exit_code, 2);
  EXPECT_NE(env.output.find("ROS_DOMAIN_ID='x'"), std::string::npos) << env.output;
  EXPECT_EQ(test::run_command(bin + "--help").exit_code, 0);
}

// ---- shared memory through a RouDi this test starts -------------------------------------
class Roudi {
 public:
  // Starts iox-roudi with pools for every adit sample (Plan_ is 3.1 KB: chunk >= 3.2 KB).
  bool start(std::string& why) {
    const char* path_env = std::getenv("PATH");
    std::string exe;
    for (std::string dirs = path_env ? path_env : ""; !dirs.empty();) {
      const std::size_t colon = dirs.find(':');
      const std::string d = dirs.substr(0, colon);
      dirs = colon == std::string::npos ? "" : dirs.substr(colon + 1);
      if (!d.empty() && access((d + "/iox-roudi").c_str(), X_OK) == 0) {
        exe = d + "/iox-roudi";
        break;
      }
    }
    if (exe.empty()) {
      why = "iox-roudi is not installed (Debian package iceoryx)";
      return false;
    }
    if (roudi_alive()) {
      why = "a RouDi is already running; this test must start and kill its own";
      return false;
    }
    remove_stale_segments();  // of a RouDi SIGKILLed before (the lock is free: nobody uses them)
    dir_ = test::make_temp_dir();
    const std::string toml = dir_ + "/roudi.toml";
    std::ofstream(toml) << "[general]\nversion = 1\n[[segment]]\nmempool = [ "
                           "{ size = 256, count = 1024 }, { size = 4096, count = 256 }, "
                           "{ size = 16384, count = 32 } ]\n";
    child_ = spawn({exe, "-c", toml});
    if (!read_until(child_, "RouDi is ready for clients", 15.0)) {
      why = "iox-roudi did not get ready: " + child_.output;
      finish(child_, 5.0);
      return false;
    }
    return true;
  }
  void kill_hard() {
    if (child_.pid > 0) {
      kill(child_.pid, SIGKILL);
      finish(child_, 5.0);
      child_.pid = -1;
      killed_ = true;
    }
  }
  ~Roudi() {
    if (child_.pid > 0) {
      kill(child_.pid, SIGTERM);
      finish(child_, 15.0);
    }
    if (killed_ && !roudi_alive()) remove_stale_segments();
    if (!dir_.empty()) {
      std::remove((dir_ + "/roudi.toml").c_str());
      rmdir(dir_.c_str());
    }
  }

 private:
  // A SIGKILLed RouDi leaves its shared-memory segments (~70 MB) behind; remove only those,
  // and only while nobody holds the RouDi lock (the IPC files are reused by the next one).
  static void remove_stale_segments() {
    std::remove("/dev/shm/iceoryx_mgmt");
    if (const passwd* pw = getpwuid(geteuid())) std::remove(("/dev/shm/" + std::string(pw->pw_name)).c_str());
  }
  Child child_;
  std::string dir_;
  bool killed_ = false;
};

// One test, because there is one RouDi per machine: SHM across two processes, then RouDi
// SIGKILLed while publishing: the publisher keeps going, reports roudi_lost, stops cleanly.
// With a new RouDi up, `adit monitor` on shared memory matches the publisher's writers but
// gets nothing through the dead RouDi, and goes over to UDP, where it gets the samples.
TEST(DdsShm, TwoProcessesThenRoudiKilledMidRun) {
  clean_env();
  Roudi roudi;
  std::string why;
  if (!roudi.start(why)) GTEST_SKIP() << why;
  ASSERT_TRUE(roudi_alive());

  TestPipeline p;
  ASSERT_TRUE(p.open(110, ShmMode::kAuto).has_value());
  ASSERT_TRUE(p.publisher->status().shm) << "writers did not get shared memory";
  EXPECT_TRUE(p.publisher->participant().shm_configured());
  constexpr int kMisses = 30;
  Child c = spawn({peer(), "sub", "110", "15", std::to_string(kMisses)});
  ASSERT_TRUE(read_until(c, "ready", 15.0)) << c.output;
  ASSERT_TRUE(p.wait_matched(1, 10.0));
  sleep_ms(200);  // the iceoryx subscription is connected asynchronously after matching
  for (int i = 0; i < kMisses; ++i, sleep_ms(2)) ASSERT_TRUE(p.push_miss());
  for (uint64_t f = 0; f < 5; ++f, sleep_ms(2)) p.push_plan(f);
  EXPECT_EQ(finish(c, 20.0), 0) << c.output;
  EXPECT_NE(c.output.find("shm=1"), std::string::npos) << c.output;

  std::atomic<bool> run{true};
  std::atomic<uint64_t> pushed{0};
  std::thread producer([&] {
    while (run.load()) {
      pushed += p.push_miss() ? 1u : 0u;
      p.push_plan(p.next_frame);
      sleep_ms(5);
    }
  });
  sleep_ms(300);
  roudi.kill_hard();
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (!p.publisher->status().roudi_lost && Clock::now() < end) sleep_ms(50);
  const uint64_t written_at_loss = p.publisher->status().misses_written;
  sleep_ms(500);
  if (!test::adit_binary().empty()) {
    Roudi again;
    ASSERT_TRUE(again.start(why)) << why;
    const test::CommandResult r = test::run_command(
        "'" + test::adit_binary() + "' monitor --domain 110 --json --duration 6 2>&1");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("nothing came over shared memory"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"transport\":\"udp\",\"shm_fallback\":true"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("{\"type\":\"deadline_miss\""), std::string::npos) << r.output;
  }
  run.store(false);
  producer.join();
  p.publisher->stop();
  const TelemetryStatus st = p.publisher->status();
  EXPECT_TRUE(st.roudi_lost);
  EXPECT_GT(st.misses_written, written_at_loss);  // still publishing without RouDi
  EXPECT_EQ(st.events, pushed.load() + kMisses);
  p.publisher.reset();  // dds_delete of SHM endpoints after RouDi died must not hang
}

}  // namespace
}  // namespace adit::dds
