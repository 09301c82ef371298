// adit monitor: live view of the deadline telemetry (rt/adit/deadline_stats, deadline_miss,
// plan) on a DDS domain. A refreshing terminal view on a TTY (at most 2 redraws/s), plain
// lines otherwise, or one JSON line per sample with --json. Samples that fail the checks
// of platform/dds/sample_check.h are counted and skipped.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tools/adit/commands.h"

#ifdef ADIT_WITH_DDS
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdint>
#include <string>

#include <set>

#include "platform/dds/ros_names.h"
#include "platform/dds/telemetry_publisher.h"
#include "platform/dds/telemetry_subscriber.h"
#include "platform/dds/transport.h"
#include "tools/adit/security_option.h"
#endif

namespace adit::cli {

#ifndef ADIT_WITH_DDS
int monitor_main(int /*argc*/, char** /*argv*/) {
  std::fprintf(stderr, "adit monitor: this adit was built without DDS (ADIT_WITH_DDS=OFF)\n");
  return 2;
}
#else
namespace {

volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int /*sig*/) { g_stop = 1; }

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: adit monitor [--duration S] [--json] [--domain N] [--namespace NS | --list]\n"
      "                    [--security DIR [--identity NAME]]\n"
      "  --duration S  stop after S seconds (default: until SIGINT/SIGTERM)\n"
      "  --json        one JSON line per sample received, and a final summary line\n"
      "  --domain N    DDS domain 0..232 (default: ROS_DOMAIN_ID, or 0)\n"
      "  --namespace NS  the planner of `adit run --namespace NS` (default: the root one);\n"
      "                each planner's telemetry is under its namespace, never mixed\n"
      "  --list        list the planners on the domain by namespace (for 2 s, or --duration)\n"
      "  --security DIR  DDS Security with the keystore DIR (also ADIT_SECURITY=DIR), as the\n"
      "                keystore identity monitor (or --identity NAME); shared memory off\n"
      "Transport: CYCLONEDDS_URI if set, else adit's loopback configuration, with iceoryx\n"
      "shared memory when a RouDi is running (ADIT_DDS_SHM=off disables it). When a\n"
      "planner's writers match but nothing comes over shared memory in 3 s (the planner\n"
      "started before RouDi was restarted), the monitor says so and goes over to UDP.\n"
      "SIGINT/SIGTERM end it normally (with --json the summary line is printed).\n"
      "Exit codes: 0 ended (duration over, signal, or the reader of stdout went away);\n"
      "1 the UDP fall-back subscriber could not be created; 2 bad options or DDS start-up.\n",
      out);
}

struct Options {
  double duration_s = -1.0;  // < 0: until a signal
  bool json = false;
  int domain = -1;
  std::string ros_namespace;  // normalised
  bool list = false;
  SecurityOptions security;
};

// Returns 0 to run, 1 for --help, 2 for a usage error (already reported).
int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) return 1;
    if (std::strcmp(a, "--json") == 0) {
      o.json = true;
      continue;
    }
    if (std::strcmp(a, "--list") == 0) {
      o.list = true;
      continue;
    }
    const bool is_duration = std::strcmp(a, "--duration") == 0;
    const bool is_domain = std::strcmp(a, "--domain") == 0;
    const bool is_namespace = std::strcmp(a, "--namespace") == 0;
    const bool is_security = std::strcmp(a, "--security") == 0 || std::strcmp(a, "--identity") == 0;
    if (!is_duration && !is_domain && !is_namespace && !is_security) {
      std::fprintf(stderr, "adit monitor: unknown option '%s' (see adit monitor --help)\n", a);
      return 2;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "adit monitor: %s needs a value\n", a);
      return 2;
    }
    const char* v = argv[++i];
    if (is_security) {
      if (*v == '\0') {
        std::fprintf(stderr, "adit monitor: %s: empty value\n", a);
        return 2;
      }
      (std::strcmp(a, "--security") == 0 ? o.security.keystore : o.security.identity) = v;
    } else if (is_namespace) {
      Expected<std::string> ns = dds::normalize_namespace(v);
      if (!ns) {
        std::fprintf(stderr, "adit monitor: --namespace: %s\n", ns.error().message.c_str());
        return 2;
      }
      o.ros_namespace = *ns;
    } else if (is_duration) {
      char* end = nullptr;
      const double d = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(d > 0.0 && d <= 1e7)) {
        std::fprintf(stderr, "adit monitor: --duration '%s': expected seconds > 0\n", v);
        return 2;
      }
      o.duration_s = d;
    } else {
      Expected<int> id = dds::parse_domain_id(v, "--domain");
      if (!id) {
        std::fprintf(stderr, "adit monitor: %s\n", id.error().message.c_str());
        return 2;
      }
      o.domain = *id;
    }
  }
  return 0;
}

// JSON numbers for floats that passed sample_check (finite).
void json_floats(std::string& out, const float* v, int n) {
  char buf[32];
  out += '[';
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.6g", i ? "," : "", static_cast<double>(v[i]));
    out += buf;
  }
  out += ']';
}

class MonitorView : public dds::TelemetryHandler {
 public:
  MonitorView(bool json, bool tty, const char* transport)
      : json_(json), tty_(tty), transport_(transport) {}
  void set_transport(const char* transport) noexcept {
    transport_ = transport;
    dirty_ = true;
  }

  void on_stats(const adit_msg_dds__DeadlineStats_& s) override {
    last_ = s;
    have_stats_ = true;
    if (json_) {
      std::string line;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "{\"type\":\"deadline_stats\",\"stamp_ns\":%" PRIu64 ",\"frames\":%" PRIu64
                    ",\"completed\":%" PRIu64 ",\"misses\":%" PRIu64 ",\"drops\":%" PRIu64
                    ",\"period_ms\":%.6g,\"window_s\":%.6g,\"latency_p50_ms\":%.6g,"
                    "\"latency_p99_ms\":%.6g,\"latency_max_ms\":%.6g,\"jitter_p99_us\":%.6g,"
                    "\"jitter_max_us\":%.6g,\"stage_max_ms\":",
                    s.stamp_ns, s.frames, s.completed, s.misses, s.drops,
                    static_cast<double>(s.period_ms), static_cast<double>(s.window_s),
                    static_cast<double>(s.latency_p50_ms), static_cast<double>(s.latency_p99_ms),
                    static_cast<double>(s.latency_max_ms), static_cast<double>(s.jitter_p99_us),
                    static_cast<double>(s.jitter_max_us));
      line = buf;
      json_floats(line, s.stage_max_ms, 4);
      line += "}\n";
      std::fputs(line.c_str(), stdout);
      std::fflush(stdout);
    } else if (!tty_) {
      std::printf("stats: frames %" PRIu64 " completed %" PRIu64 " misses %" PRIu64
                  " drops %" PRIu64 " | latency p50 %.2f p99 %.2f max %.2f ms | jitter p99 %.1f"
                  " max %.1f us | stage max ms: threshold %.2f esdt %.2f endpoint %.2f astar %.2f"
                  " | transport %s\n",
                  s.frames, s.completed, s.misses, s.drops, static_cast<double>(s.latency_p50_ms),
                  static_cast<double>(s.latency_p99_ms), static_cast<double>(s.latency_max_ms),
                  static_cast<double>(s.jitter_p99_us), static_cast<double>(s.jitter_max_us),
                  static_cast<double>(s.stage_max_ms[0]), static_cast<double>(s.stage_max_ms[1]),
                  static_cast<double>(s.stage_max_ms[2]), static_cast<double>(s.stage_max_ms[3]),
                  transport_);
      std::fflush(stdout);
    }
    dirty_ = true;
  }

  // Every stage by name (rt/adit/stage_stats): the frame stages and the explorer.
  void on_stage_stats(const adit_msg_dds__StageStats_& s) override {
    last_stages_ = s;
    have_stages_ = true;
    if (json_ || !tty_) {
      std::string line = json_ ? "{\"type\":\"stage_stats\",\"stamp_ns\":" + std::to_string(s.stamp_ns) +
                                     ",\"stages\":{"
                               : "stages:";
      char buf[256];
      for (uint32_t i = 0; i < s.count; ++i) {
        const adit_msg_dds__StageFigure_& f = s.stages[i];
        if (json_) {
          std::snprintf(buf, sizeof buf,
                        "%s\"%s\":{\"runs\":%u,\"p50_ms\":%.6g,\"p99_ms\":%.6g,\"max_ms\":%.6g,"
                        "\"overruns\":%u,\"budget_ms\":%.6g}",
                        i ? "," : "", f.name, f.runs, static_cast<double>(f.p50_ms),
                        static_cast<double>(f.p99_ms), static_cast<double>(f.max_ms), f.overruns,
                        static_cast<double>(f.budget_ms));
        } else {
          std::snprintf(buf, sizeof buf, "%s %s p99 %.2f max %.2f ms", i ? " |" : "", f.name,
                        static_cast<double>(f.p99_ms), static_cast<double>(f.max_ms));
        }
        line += buf;
      }
      line += json_ ? "}}\n" : "\n";
      std::fputs(line.c_str(), stdout);
      std::fflush(stdout);
    }
    dirty_ = true;
  }

  void on_miss(const adit_msg_dds__DeadlineMiss_& m) override {
    char line[160];
    if (json_) {
      std::snprintf(line, sizeof line,
                    "{\"type\":\"deadline_miss\",\"stamp_ns\":%" PRIu64 ",\"frame\":%" PRIu64
                    ",\"stage\":%u,\"latency_ms\":%.6g,\"budget_ms\":%.6g}\n",
                    m.stamp_ns, m.frame, unsigned{m.stage}, static_cast<double>(m.latency_ms),
                    static_cast<double>(m.budget_ms));
      std::fputs(line, stdout);
      std::fflush(stdout);
      return;
    }
    // A miss carries the frame's latency and the deadline it missed (not a stage budget:
    // overruns of a stage's own budget are counted in the statistics, not sent here).
    if (m.stage == static_cast<uint8_t>(StageId::kRelease)) {
      std::snprintf(line, sizeof line, "DROP frame %" PRIu64 ": no free slot at release", m.frame);
    } else {
      std::snprintf(line, sizeof line, "MISS frame %" PRIu64 ": latency %.2f ms over the %.2f ms deadline (late stage: %s)",
                    m.frame, static_cast<double>(m.latency_ms), static_cast<double>(m.budget_ms),
                    stage_name(static_cast<StageId>(m.stage)));
    }
    if (tty_) {
      recent_[recent_next_ % kRecent] = line;
      ++recent_next_;
      dirty_ = true;
    } else {
      std::printf("%s\n", line);
      std::fflush(stdout);
    }
  }

  void on_plan(const adit_msg_dds__Plan_& p) override {
    ++plans_;
    last_plan_frame_ = p.frame;
    last_plan_points_ = p.count;
    if (json_) {
      std::string line;
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "{\"type\":\"plan\",\"stamp_ns\":%" PRIu64 ",\"frame\":%" PRIu64
                    ",\"plan_status\":%u,\"endpoint_status\":%u,\"count\":%u,\"vehicle_m\":",
                    p.stamp_ns, p.frame, unsigned{p.plan_status}, unsigned{p.endpoint_status},
                    p.count);
      line = buf;
      json_floats(line, p.vehicle_m, 3);
      line += ",\"end_point_m\":";
      json_floats(line, p.end_point_m, 3);
      line += ",\"points_m\":";
      json_floats(line, p.points_m, static_cast<int>(3 * p.count));
      line += "}\n";
      std::fputs(line.c_str(), stdout);
      std::fflush(stdout);
    }
    dirty_ = true;
  }

  // TTY only: clear and redraw, at most every 500 ms.
  void maybe_redraw(const dds::SubscriberCounts& c, int64_t now) {
    if (!tty_ || json_ || (!dirty_ && now - last_draw_ < 1'000'000'000) ||
        now - last_draw_ < 500'000'000) {
      return;
    }
    last_draw_ = now;
    dirty_ = false;
    std::string s = "\033[H\033[2J";
    char buf[256];
    std::snprintf(buf, sizeof buf, "adit monitor  (transport %s; Ctrl-C to quit)\n\n", transport_);
    s += buf;
    if (!have_stats_) {
      s += "waiting for rt/adit/deadline_stats ...\n";
    } else {
      const auto& t = last_;
      std::snprintf(buf, sizeof buf,
                    "frames    %12" PRIu64 "   completed %12" PRIu64 "\nmisses    %12" PRIu64
                    "   drops     %12" PRIu64 "\n",
                    t.frames, t.completed, t.misses, t.drops);
      s += buf;
      std::snprintf(buf, sizeof buf,
                    "period %.1f ms, window %.2f s\nlatency   p50 %8.2f  p99 %8.2f  max %8.2f ms\n"
                    "jitter    p99 %8.1f  max %8.1f us\n",
                    static_cast<double>(t.period_ms), static_cast<double>(t.window_s),
                    static_cast<double>(t.latency_p50_ms), static_cast<double>(t.latency_p99_ms),
                    static_cast<double>(t.latency_max_ms), static_cast<double>(t.jitter_p99_us),
                    static_cast<double>(t.jitter_max_us));
      s += buf;
      if (!have_stages_) {
        std::snprintf(buf, sizeof buf,
                      "stage max threshold %.2f  esdt %.2f  endpoint %.2f  astar %.2f ms\n",
                      static_cast<double>(t.stage_max_ms[0]), static_cast<double>(t.stage_max_ms[1]),
                      static_cast<double>(t.stage_max_ms[2]), static_cast<double>(t.stage_max_ms[3]));
        s += buf;
      }
    }
    if (have_stages_) {
      std::snprintf(buf, sizeof buf, "\n%-10s %6s %9s %9s %9s %9s %8s\n", "stage", "runs", "p50 ms",
                    "p99 ms", "max ms", "budget", "overrun");
      s += buf;
      for (uint32_t i = 0; i < last_stages_.count; ++i) {
        const adit_msg_dds__StageFigure_& f = last_stages_.stages[i];
        std::snprintf(buf, sizeof buf, "%-10s %6u %9.3f %9.3f %9.3f %9.1f %8u\n", f.name, f.runs,
                      static_cast<double>(f.p50_ms), static_cast<double>(f.p99_ms),
                      static_cast<double>(f.max_ms), static_cast<double>(f.budget_ms), f.overruns);
        s += buf;
      }
    }
    std::snprintf(buf, sizeof buf,
                  "plans received %" PRIu64 " (last frame %" PRIu64 ", %u points)\n"
                  "samples: stats %" PRIu64 "  misses %" PRIu64 "  ignored malformed %" PRIu64
                  "\n\nrecent misses and drops:\n",
                  plans_, last_plan_frame_, last_plan_points_, c.stats, c.misses, c.malformed);
    s += buf;
    const uint64_t first = recent_next_ > kRecent ? recent_next_ - kRecent : 0;
    for (uint64_t i = first; i < recent_next_; ++i) {
      s += "  " + recent_[i % kRecent] + "\n";
    }
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
  }

 private:
  static constexpr uint64_t kRecent = 10;
  bool json_, tty_;
  const char* transport_;
  adit_msg_dds__DeadlineStats_ last_{};
  bool have_stats_ = false;
  adit_msg_dds__StageStats_ last_stages_{};
  bool have_stages_ = false;
  bool dirty_ = true;
  int64_t last_draw_ = 0;
  uint64_t plans_ = 0, last_plan_frame_ = 0;
  uint32_t last_plan_points_ = 0;
  std::string recent_[kRecent];
  uint64_t recent_next_ = 0;
};


// --list: the namespaces of the planners whose deadline_stats writers are discovered on
// the domain (DDS builtin topic DCPSPublication), as they appear for `seconds`.
int list_planners(const dds::DomainConfig& dc, double seconds, bool json) {
  auto participant = dds::DdsParticipant::open(dc);
  if (!participant) {
    std::fprintf(stderr, "adit monitor: %s\n", participant.error().message.c_str());
    return 2;
  }
  const dds_entity_t reader = dds_create_reader(participant->handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (reader < 0) {
    std::fprintf(stderr, "adit monitor: DCPSPublication reader: %s\n", dds_strretcode(reader));
    return 2;
  }
  const std::string leaf = std::string("/") + dds::topic_spec(dds::Topic::kDeadlineStats).leaf;
  std::set<std::string> found;
  const int64_t end = mono_ns() + static_cast<int64_t>(seconds * 1e9);
  while (g_stop == 0 && mono_ns() < end) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t got = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < got; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (ep->topic_name == nullptr) continue;
      const std::string name = ep->topic_name;
      // rt/adit/deadline_stats (root) or rt/NS/adit/deadline_stats.
      if (name.rfind("rt", 0) != 0 || name.size() < leaf.size() + 2 || (name.size() > leaf.size() + 2 && name[2] != '/') ||
          name.compare(name.size() - leaf.size(), leaf.size(), leaf) != 0) {
        continue;
      }
      const std::size_t head = name.size() - leaf.size();  // "rt" (root) or "rt/NS"
      found.insert(head <= 3 ? std::string() : name.substr(3, head - 3));
    }
    if (got > 0) dds_return_loan(reader, samples, got);
    struct timespec ts{0, 50000000};
    nanosleep(&ts, nullptr);
  }
  if (json) {
    std::string line = "{\"type\":\"planners\",\"domain\":" + std::to_string(participant->domain_id()) + ",\"namespaces\":[";
    bool first = true;
    for (const std::string& ns : found) {
      line += (first ? "\"" : ",\"") + ns + "\"";
      first = false;
    }
    std::printf("%s]}\n", line.c_str());
  } else {
    std::printf("adit monitor: %zu planner(s) on domain %d%s\n", found.size(), participant->domain_id(),
                found.empty() ? "" : ":");
    for (const std::string& ns : found) {
      std::printf("  %s   (adit monitor --namespace %s)\n", ns.empty() ? "(root)" : ns.c_str(),
                  ns.empty() ? "/" : ns.c_str());
    }
  }
  return 0;
}

}  // namespace

int monitor_main(int argc, char** argv) {
  Options o;
  const int parsed = parse(argc, argv, o);
  if (parsed == 1) {
    print_usage(stdout);
    return 0;
  }
  if (parsed != 0) return 2;

  dds::DomainConfig dc;
  dc.domain_id = o.domain;
  auto security = resolve_security("adit monitor", o.security, "monitor");
  if (!security) {
    std::fprintf(stderr, "%s\n", security.error().message.c_str());
    return 2;
  }
  dc.security = *security;
  if (o.list) {
    struct sigaction sl {};
    sl.sa_handler = on_signal;
    sigemptyset(&sl.sa_mask);
    sigaction(SIGINT, &sl, nullptr);
    sigaction(SIGTERM, &sl, nullptr);
    return list_planners(dc, o.duration_s > 0 ? o.duration_s : 2.0, o.json);
  }
  auto sub = dds::TelemetrySubscriber::create(dc, o.ros_namespace);
  if (!sub) {
    std::fprintf(stderr, "adit monitor: %s\n", sub.error().message.c_str());
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A closed pipe (adit monitor --json | head) ends the monitor normally, not by SIGPIPE.
  signal(SIGPIPE, SIG_IGN);

  const bool tty = isatty(STDOUT_FILENO) == 1;
  const char* transport = dds::transport_name((*sub)->shm());
  MonitorView view(o.json, tty, transport);
  const int64_t start = mono_ns();
  const int64_t end = o.duration_s > 0 ? start + static_cast<int64_t>(o.duration_s * 1e9) : INT64_MAX;
  // A planner started before the running RouDi (RouDi restarted since) still offers shared
  // memory, but through the RouDi that died: a shared-memory reader matches its writers and
  // gets nothing, while UDP readers get everything. So when writers are matched and not one
  // sample came over shared memory in the kShmSilence since they matched, the monitor starts
  // over on UDP (which receives from every planner, so a wrong guess costs nothing).
  constexpr int64_t kShmSilence = 3'000'000'000;
  int64_t matched_at = -1;  // when a deadline_stats writer was first seen matched
  bool fell_back = false;
  auto received = [](const dds::SubscriberCounts& c) {
    return c.stats + c.misses + c.plans + c.invalid + c.malformed + c.errors;
  };
  while (g_stop == 0) {
    const int64_t now = mono_ns();
    if (now >= end) break;
    // Short waits so that a signal or the end of --duration is seen within 100 ms.
    const int64_t wait = std::min<int64_t>(DDS_MSECS(100), end - now);
    (*sub)->poll(wait, view);
    if (!fell_back && (*sub)->shm() && matched_at < 0 && (*sub)->matched_writers(dds::Topic::kDeadlineStats) > 0) {
      matched_at = mono_ns();
    }
    if (!fell_back && matched_at >= 0 && mono_ns() - matched_at >= kShmSilence && received((*sub)->counts()) == 0) {
      fell_back = true;
      std::fprintf(stderr,
                   "adit monitor: a planner's writers are matched but %s in %.0f s, as when the planner "
                   "started before the running RouDi; receiving over UDP instead\n",
                   kMonitorShmSilent, static_cast<double>(kShmSilence) * 1e-9);
      sub->reset();  // it received nothing: no count is lost with it
      dc.shm = dds::ShmMode::kOff;
      dc.log = false;  // the line above says why
      auto udp = dds::TelemetrySubscriber::create(dc, o.ros_namespace);
      if (!udp) {
        std::fprintf(stderr, "adit monitor: %s\n", udp.error().message.c_str());
        return 1;
      }
      *sub = std::move(*udp);
      transport = dds::transport_name(false);
      view.set_transport(transport);
    }
    view.maybe_redraw((*sub)->counts(), mono_ns());
    if (std::ferror(stdout)) return 0;  // the reader of our output went away
  }
  const dds::SubscriberCounts& c = (*sub)->counts();
  if (o.json) {
    std::printf("{\"type\":\"summary\",\"domain\":%d,\"namespace\":\"%s\",\"transport\":\"%s\",\"shm_fallback\":%s,"
                "\"stats\":%" PRIu64 ",\"misses\":%" PRIu64 ",\"plans\":%" PRIu64 ",\"malformed\":%" PRIu64
                ",\"invalid\":%" PRIu64 ",\"errors\":%" PRIu64 ",\"security\":\"%s\"}\n",
                (*sub)->participant().domain_id(), o.ros_namespace.c_str(), transport, fell_back ? "true" : "false", c.stats, c.misses,
                c.plans, c.malformed, c.invalid, c.errors, dc.security.enabled() ? "on" : "off");
  } else {
    std::printf("adit monitor: %" PRIu64 " stats, %" PRIu64 " misses, %" PRIu64
                " plans received; %" PRIu64 " malformed samples ignored; transport %s%s\n",
                c.stats, c.misses, c.plans, c.malformed, transport, fell_back ? " (after shared memory stayed silent)" : "");
  }
  std::fflush(stdout);
  return 0;
}
#endif

}  // namespace adit::cli
