// adit_dds_latency: one-way publish-to-receive latency of rt/adit/deadline_miss samples
// between two processes, with the topic's real QoS and adit's transport choice (iceoryx
// shared memory when a RouDi is alive, else UDP on loopback; --shm off forces UDP).
// The writer puts CLOCK_MONOTONIC (ns) in stamp_ns; the reader (a forked child, waitset +
// dds_take) subtracts it on receipt. Prints median and p99 in microseconds.
//   adit_dds_latency [--samples N] [--rate HZ] [--domain D] [--shm auto|off] [--security DIR]
// --security DIR: both ends secured with the keystore of `adit keys init DIR` (writer
// identity planner, reader monitor; shared memory off, as DDS Security needs), to measure
// what authentication and signing cost the telemetry.
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "platform/dds/telemetry_publisher.h"
#include "platform/dds/telemetry_subscriber.h"
#include "platform/dds/topics.h"
#include "platform/dds/transport.h"

namespace {

using namespace adit::dds;

struct Options {
  long samples = 5000;
  double rate_hz = 1000.0;
  int domain = 150;
  ShmMode shm = ShmMode::kAuto;
  long warmup = 50;
  std::string keystore;  // --security: empty = open participants
};

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    char* end = nullptr;
    if (a == "--samples" && v) {
      o.samples = std::strtol(v, &end, 10);
      if (*end != '\0' || o.samples < 1 || o.samples > 10000000) return false;
    } else if (a == "--rate" && v) {
      o.rate_hz = std::strtod(v, &end);
      if (*end != '\0' || !(o.rate_hz > 0.0 && o.rate_hz <= 100000.0)) return false;
    } else if (a == "--domain" && v) {
      auto id = parse_domain_id(v, "--domain");
      if (!id) return false;
      o.domain = *id;
    } else if (a == "--security" && v) {
      o.keystore = v;
      o.shm = ShmMode::kOff;
    } else if (a == "--shm" && v) {
      if (std::strcmp(v, "auto") == 0) o.shm = ShmMode::kAuto;
      else if (std::strcmp(v, "off") == 0) o.shm = ShmMode::kOff;
      else return false;
    } else {
      return false;
    }
    ++i;
  }
  return true;
}

class LatencyHandler : public TelemetryHandler {
 public:
  LatencyHandler(long warmup, long samples) : warmup_(warmup) {
    latencies_ns_.reserve(static_cast<std::size_t>(samples));
  }
  void on_miss(const adit_msg_dds__DeadlineMiss_& m) override {
    const int64_t now = mono_ns();
    last_frame_ = m.frame;
    if (m.frame < static_cast<uint64_t>(warmup_)) return;
    latencies_ns_.push_back(now - static_cast<int64_t>(m.stamp_ns));
  }
  std::vector<int64_t> latencies_ns_;
  uint64_t last_frame_ = 0;

 private:
  long warmup_;
};

int run_reader(const Options& o, int ready_fd) {
  DomainConfig dc;
  dc.domain_id = o.domain;
  dc.shm = o.shm;
  dc.log = false;
  if (!o.keystore.empty()) dc.security = SecurityConfig{o.keystore, "monitor"};
  auto sub = TelemetrySubscriber::create(dc);
  if (!sub) {
    std::fprintf(stderr, "adit_dds_latency: reader: %s\n", sub.error().message.c_str());
    return 2;
  }
  const char one = '1';
  if (write(ready_fd, &one, 1) != 1) return 2;
  close(ready_fd);
  LatencyHandler h(o.warmup, o.samples);
  const int64_t deadline =
      mono_ns() + static_cast<int64_t>((static_cast<double>(o.samples + o.warmup) / o.rate_hz + 15.0) * 1e9);
  while (static_cast<long>(h.latencies_ns_.size()) < o.samples && mono_ns() < deadline) {
    (*sub)->poll(DDS_MSECS(100), h);
  }
  std::vector<int64_t>& v = h.latencies_ns_;
  std::sort(v.begin(), v.end());
  auto pct = [&](double p) {
    if (v.empty()) return 0.0;
    std::size_t k = static_cast<std::size_t>(p * static_cast<double>(v.size()) + 0.999999);
    k = std::clamp<std::size_t>(k, 1, v.size());
    return static_cast<double>(v[k - 1]) * 1e-3;
  };
  std::printf("transport %s%s: %zu/%ld samples at %.0f Hz, one-way latency median %.1f us, "
              "p99 %.1f us, max %.1f us\n",
              transport_name((*sub)->shm()), o.keystore.empty() ? "" : " (secured)", v.size(), o.samples, o.rate_hz, pct(0.5), pct(0.99),
              v.empty() ? 0.0 : static_cast<double>(v.back()) * 1e-3);
  return static_cast<long>(v.size()) == o.samples ? 0 : 1;
}

int run_writer(const Options& o) {
  DomainConfig dc;
  dc.domain_id = o.domain;
  dc.shm = o.shm;
  if (!o.keystore.empty()) dc.security = SecurityConfig{o.keystore, "planner"};
  auto pp = DdsParticipant::open(dc);
  if (!pp) {
    std::fprintf(stderr, "adit_dds_latency: writer: %s\n", pp.error().message.c_str());
    return 2;
  }
  const dds_entity_t topic = create_topic(pp->handle(), Topic::kDeadlineMiss);
  dds_qos_t* qos = create_topic_qos(Topic::kDeadlineMiss);
  const dds_entity_t w = dds_create_writer(pp->handle(), topic, qos, nullptr);
  dds_delete_qos(qos);
  if (topic < 0 || w < 0) {
    std::fprintf(stderr, "adit_dds_latency: cannot create the writer\n");
    return 2;
  }
  std::fprintf(stderr, "adit_dds_latency: writer transport %s\n",
               transport_name(dds_is_shared_memory_available(w)));
  const int64_t match_deadline = mono_ns() + 10'000'000'000;
  dds_publication_matched_status_t st{};
  while (mono_ns() < match_deadline) {
    if (dds_get_publication_matched_status(w, &st) == DDS_RETCODE_OK && st.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(5));
  }
  if (st.current_count == 0) {
    std::fprintf(stderr, "adit_dds_latency: the reader was not matched within 10 s\n");
    return 1;
  }
  dds_sleepfor(DDS_MSECS(200));  // let the reader's side of the match settle too
  const auto period_ns = static_cast<int64_t>(1e9 / o.rate_hz);
  int64_t next = mono_ns();
  long failures = 0;
  for (long i = 0; i < o.samples + o.warmup; ++i) {
    next += period_ns;
    const timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    adit_msg_dds__DeadlineMiss_ m{};
    m.frame = static_cast<uint64_t>(i);
    m.stage = 3;
    m.budget_ms = 1.0f;
    m.stamp_ns = static_cast<uint64_t>(mono_ns());
    if (dds_write(w, &m) != DDS_RETCODE_OK) ++failures;
  }
  if (failures > 0) std::fprintf(stderr, "adit_dds_latency: %ld writes failed\n", failures);
  dds_sleepfor(DDS_MSECS(500));  // let the last samples (and their acks) go
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr,
                 "usage: adit_dds_latency [--samples N] [--rate HZ] [--domain 0..232] "
                 "[--shm auto|off] [--security DIR]\n");
    return 2;
  }
  int fds[2];
  if (pipe(fds) != 0) return 2;
  const pid_t child = fork();  // before any DDS call: the child starts with a clean library
  if (child < 0) return 2;
  if (child == 0) {
    close(fds[0]);
    const int rc = run_reader(o, fds[1]);
    // exit, not _exit: iceoryx's runtime deregisters from RouDi in a static destructor.
    std::exit(rc);
  }
  close(fds[1]);
  char c = 0;
  if (read(fds[0], &c, 1) != 1) {
    std::fprintf(stderr, "adit_dds_latency: the reader failed to start\n");
    waitpid(child, nullptr, 0);
    return 2;
  }
  close(fds[0]);
  const int wrc = run_writer(o);
  int status = 0;
  waitpid(child, &status, 0);
  const int rrc = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  return wrc != 0 ? wrc : rrc;
}
