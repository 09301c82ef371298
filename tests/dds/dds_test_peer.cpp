// adit_dds_test_peer: the other process of the two-process DDS tests.
//   adit_dds_test_peer sub DOMAIN SECONDS MIN_MISSES
// Subscribes to adit's telemetry topics (transport chosen as adit does: environment,
// CYCLONEDDS_URI, RouDi), prints "ready" once its readers exist, then receives until
// MIN_MISSES deadline-miss samples arrived (MIN_MISSES > 0) or SECONDS passed, and prints
//   received stats=S misses=M plans=P malformed=X shm=0|1 last_frame=F
// Exit 0 when at least MIN_MISSES misses arrived, 1 otherwise, 2 on bad usage or error.
#include <time.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "platform/dds/telemetry_subscriber.h"

namespace {
int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}
struct LastMiss : adit::dds::TelemetryHandler {
  void on_miss(const adit_msg_dds__DeadlineMiss_& m) override { last_frame = m.frame; }
  uint64_t last_frame = 0;
};
}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 || std::strcmp(argv[1], "sub") != 0) {
    std::fprintf(stderr, "usage: adit_dds_test_peer sub DOMAIN SECONDS MIN_MISSES\n");
    return 2;
  }
  adit::dds::DomainConfig dc;
  dc.domain_id = std::atoi(argv[2]);
  const double seconds = std::atof(argv[3]);
  const auto min_misses = static_cast<uint64_t>(std::atoll(argv[4]));
  auto sub = adit::dds::TelemetrySubscriber::create(dc);
  if (!sub) {
    std::fprintf(stderr, "peer: %s\n", sub.error().message.c_str());
    return 2;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  LastMiss handler;
  const int64_t end = mono_ns() + static_cast<int64_t>(seconds * 1e9);
  while (mono_ns() < end && (min_misses == 0 || (*sub)->counts().misses < min_misses)) {
    (*sub)->poll(DDS_MSECS(50), handler);
  }
  const auto& c = (*sub)->counts();
  std::printf("received stats=%" PRIu64 " misses=%" PRIu64 " plans=%" PRIu64 " malformed=%" PRIu64
              " shm=%d last_frame=%" PRIu64 "\n",
              c.stats, c.misses, c.plans, c.malformed, (*sub)->shm() ? 1 : 0, handler.last_frame);
  std::fflush(stdout);
  return c.misses >= min_misses ? 0 : 1;
}
