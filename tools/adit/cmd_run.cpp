// adit run: the main job. The built-in seeded mine world and a vehicle flying its tunnel
// centreline feed the real-time pipeline (runtime/executor.h) every period; telemetry
// goes out over Cyclone DDS unless --no-dds. Prints a progress line, a per-stage table at
// the end, and writes the summary JSON.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "platform/proc_stats.h"
#include "platform/rt/alloc_counter.h"
#include "runtime/executor.h"
#include "runtime/fault_injection.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/commands.h"
#include "tools/adit/pipeline_config_file.h"
#include "tools/adit/sim_frame_source.h"
#include "tools/adit/trace_sink.h"
#include "tools/sim/scripted_source.h"

#ifdef ADIT_WITH_DDS
#include "platform/dds/dds_telemetry_sink.h"
#include "platform/dds/telemetry_publisher.h"
#endif

namespace adit::cli {
namespace {

constexpr const char* kUsage =
    "usage: adit run [options]\n"
    "  Flies the built-in seeded mine world through the real-time planner.\n"
    "  --frames N               stop after N releases (default: one pass of the route)\n"
    "  --duration S             stop after S seconds (instead of --frames)\n"
    "  --resolution R           voxel edge in metres: 0.1 (50^3, default) or 0.05 (100^3)\n"
    "  --config FILE            pipeline config (see --print-config for every key)\n"
    "  --print-config           print the effective config as a file and exit\n"
    "  --summary PATH           write the run summary as JSON\n"
    "  --trace PATH             write one CSV line per frame (stage times, latency, outcome)\n"
    "  --seed S                 world seed (default 1)\n"
    "  --world small|subt       built-in mine (default small, ~220 m of tunnels)\n"
    "  --inject-overrun STAGE:EVERY:MS   make STAGE take MS longer every EVERY-th frame\n"
    "  --inject-bad-scan EVERY  corrupt the scan of every EVERY-th frame (counted as bad)\n"
    "  --inject-bad-map EVERY   corrupt the map of every EVERY-th frame (counted as bad)\n"
    "  --no-dds                 no telemetry middleware\n"
    "  --quiet                  no progress line\n";

struct RunOptions {
  uint64_t frames = 0;
  double duration_s = 0.0;
  double resolution_m = 0.0;  // 0: the config's
  std::string config_path;
  std::string summary_path;
  std::string trace_path;
  uint64_t seed = 1;
  sim::MineKind world = sim::MineKind::kSmall;
  std::vector<FaultInjection> overruns;
  FrameCorruption corruption;
  bool no_dds = false;
  bool quiet = false;
  bool print_config = false;
};

// Signal handling: SIGINT/SIGTERM ask the executor to stop (async-signal-safe). A SIGTERM
// sent by iox-roudi is ignored: RouDi sends it to every client when it is itself stopped
// normally, and losing the shared-memory daemon must not stop the pipeline.
std::atomic<Executor*> g_executor{nullptr};
std::atomic<int> g_stop_signal{0};
std::atomic<pid_t> g_roudi_pid{0};
std::atomic<uint32_t> g_ignored_roudi_signals{0};

void on_stop_signal(int signo, siginfo_t* info, void* /*context*/) {
  const pid_t roudi = g_roudi_pid.load();
  if (signo == SIGTERM && info != nullptr && roudi != 0 && info->si_pid == roudi) {
    g_ignored_roudi_signals.fetch_add(1);
    return;
  }
  g_stop_signal.store(signo);
  Executor* executor = g_executor.load();
  if (executor != nullptr) executor->request_stop();
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_sigaction = on_stop_signal;
  action.sa_flags = SA_SIGINFO | SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The pid of a running iox-roudi, or 0 (read from /proc at start-up).
pid_t find_roudi_pid() {
  for (pid_t pid = 1; pid < 4194304; ++pid) {
    char path[64];
    std::snprintf(path, sizeof(path), "/proc/%d/comm", static_cast<int>(pid));
    std::FILE* f = std::fopen(path, "r");
    if (f == nullptr) {
      if (errno == ENOENT && pid > 65536) break;
      continue;
    }
    char name[32] = {};
    const bool ok = std::fgets(name, sizeof(name), f) != nullptr;
    std::fclose(f);
    if (ok && std::strncmp(name, "iox-roudi", 9) == 0) return pid;
  }
  return 0;
}

Expected<RunOptions> parse_options(int argc, char** argv) {
  RunOptions o;
  ArgReader args("adit run", argc, argv);
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (args.is("--frames")) {
      auto v = args.uint_value(1, uint64_t{1} << 40);
      if (!v) return v.error();
      o.frames = *v;
    } else if (args.is("--duration")) {
      auto v = args.double_value(0.001, 1e7);
      if (!v) return v.error();
      o.duration_s = *v;
    } else if (args.is("--resolution")) {
      auto v = args.double_value(0.01, 1.0);
      if (!v) return v.error();
      o.resolution_m = *v;
    } else if (args.is("--config")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.config_path = *v;
    } else if (args.is("--summary")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.summary_path = *v;
    } else if (args.is("--trace")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.trace_path = *v;
    } else if (args.is("--seed")) {
      auto v = args.uint_value(0, ~uint64_t{0} >> 1);
      if (!v) return v.error();
      o.seed = *v;
    } else if (args.is("--world")) {
      auto v = args.string_value();
      if (!v) return v.error();
      if (*v == "small") {
        o.world = sim::MineKind::kSmall;
      } else if (*v == "subt") {
        o.world = sim::MineKind::kSubt;
      } else {
        return make_error("adit run: --world '" + *v + "': expected small or subt");
      }
    } else if (args.is("--inject-overrun")) {
      auto v = args.string_value();
      if (!v) return v.error();
      auto fault = parse_fault_injection(*v);
      if (!fault) return make_error("adit run: --inject-overrun: " + fault.error().message);
      o.overruns.push_back(*fault);
    } else if (args.is("--inject-bad-scan")) {
      auto v = args.uint_value(1, 1u << 30);
      if (!v) return v.error();
      o.corruption.bad_scan_every = static_cast<uint32_t>(*v);
    } else if (args.is("--inject-bad-map")) {
      auto v = args.uint_value(1, 1u << 30);
      if (!v) return v.error();
      o.corruption.bad_map_every = static_cast<uint32_t>(*v);
    } else if (args.is("--no-dds")) {
      o.no_dds = true;
    } else if (args.is("--quiet")) {
      o.quiet = true;
    } else if (args.is("--print-config")) {
      o.print_config = true;
    } else {
      return args.unknown();
    }
  }
  if (o.frames != 0 && o.duration_s != 0.0) {
    return make_error("adit run: --frames and --duration exclude each other");
  }
  return o;
}

void print_progress(const PipelineCounters& c, uint64_t target, double elapsed_s, bool tty) {
  const uint64_t frames = PipelineCounters::get(c.frames);
  char line[200];
  if (target > 0) {
    std::snprintf(line, sizeof(line),
                  "adit run: %6.1f s  frame %llu/%llu (%3.0f%%)  completed %llu  misses %llu  drops %llu  bad %llu",
                  elapsed_s, static_cast<unsigned long long>(frames),
                  static_cast<unsigned long long>(target),
                  100.0 * static_cast<double>(frames) / static_cast<double>(target),
                  static_cast<unsigned long long>(PipelineCounters::get(c.completed)),
                  static_cast<unsigned long long>(PipelineCounters::get(c.misses)),
                  static_cast<unsigned long long>(PipelineCounters::get(c.drops)),
                  static_cast<unsigned long long>(PipelineCounters::get(c.bad)));
  } else {
    std::snprintf(line, sizeof(line),
                  "adit run: %6.1f s  frame %llu  completed %llu  misses %llu  drops %llu  bad %llu",
                  elapsed_s, static_cast<unsigned long long>(frames),
                  static_cast<unsigned long long>(PipelineCounters::get(c.completed)),
                  static_cast<unsigned long long>(PipelineCounters::get(c.misses)),
                  static_cast<unsigned long long>(PipelineCounters::get(c.drops)),
                  static_cast<unsigned long long>(PipelineCounters::get(c.bad)));
  }
  if (tty) {
    std::fprintf(stderr, "\r%s\033[K", line);
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

void print_table(const RunSummary& s) {
  static const char* const kNames[kStageCount] = {"threshold", "esdt", "endpoint", "astar"};
  std::printf("\n%-10s %10s %10s %10s %10s\n", "stage", "p50 ms", "p99 ms", "p99.9 ms", "max ms");
  for (int i = 0; i < kStageCount; ++i) {
    const Percentiles& p = s.stage_latency_ms[static_cast<std::size_t>(i)];
    std::printf("%-10s %10.3f %10.3f %10.3f %10.3f\n", kNames[i], p.p50, p.p99, p.p999, p.max);
  }
  const Percentiles& f = s.frame_latency_ms;
  std::printf("%-10s %10.3f %10.3f %10.3f %10.3f   (release to plan)\n", "frame", f.p50, f.p99,
              f.p999, f.max);
  const Percentiles& j = s.jitter_us;
  std::printf("%-10s %10.1f %10.1f %10.1f %10.1f   (us, release wake-up)\n", "jitter", j.p50,
              j.p99, j.p999, j.max);
  std::printf("frames %llu  completed %llu  misses %llu  drops %llu  bad %llu  realtime %s  heap allocs after start %llu\n",
              static_cast<unsigned long long>(s.frames),
              static_cast<unsigned long long>(s.completed),
              static_cast<unsigned long long>(s.misses), static_cast<unsigned long long>(s.drops),
              static_cast<unsigned long long>(s.bad), s.realtime ? "yes" : "no",
              static_cast<unsigned long long>(s.heap_allocs_after_start));
}

// Inserts `"key": value,` pairs after the opening brace of the executor's summary object.
std::string with_extra_fields(const std::string& json, const std::string& fields) {
  const std::size_t brace = json.find('{');
  if (brace == std::string::npos || fields.empty()) return json;
  return json.substr(0, brace + 1) + fields + "," + json.substr(brace + 1);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

int run_main(int argc, char** argv) {
  auto parsed = parse_options(argc, argv);
  if (!parsed) {
    std::fprintf(stderr, "%s\n", parsed.error().message.c_str());
    return 2;
  }
  RunOptions& o = *parsed;

  PipelineConfig config;
  if (!o.config_path.empty()) {
    Status loaded = load_pipeline_config(o.config_path, config);
    if (!loaded) {
      std::fprintf(stderr, "adit run: %s\n", loaded.error().message.c_str());
      return 2;
    }
  }
  if (o.resolution_m > 0.0) config.resolution_m = o.resolution_m;
  for (const FaultInjection& f : o.overruns) config.inject_overruns.push_back(f);
  if (o.print_config) {
    std::fputs(dump_pipeline_config(config).c_str(), stdout);
    return 0;
  }
  if (Status valid = config.validate(); !valid) {
    std::fprintf(stderr, "adit run: %s\n", valid.error().message.c_str());
    return 2;
  }

  sim::ScriptedSourceConfig world_config;
  world_config.resolution_m = config.resolution_m;
  world_config.frame_size_m = config.local_map_size_m;
  world_config.seed = o.seed;
  world_config.world = o.world;
  auto world = sim::ScriptedSource::create(world_config);
  if (!world) {
    std::fprintf(stderr, "adit run: world: %s\n", world.error().message.c_str());
    return 2;
  }
  const double period_s = config.period_ms / 1000.0;
  uint64_t target_frames = o.frames;
  if (o.duration_s > 0.0) target_frames = static_cast<uint64_t>(std::llround(o.duration_s / period_s));
  if (target_frames == 0) target_frames = static_cast<uint64_t>(std::ceil(world->duration_s() / period_s));
  if (target_frames == 0) target_frames = 1;

  SimFrameSource source(*world, period_s, o.corruption);

  // Sinks on the executor's telemetry thread: the CSV trace and the DDS publisher.
  FanoutSink sinks;
  std::unique_ptr<TraceSink> trace;
  if (!o.trace_path.empty()) {
    auto created = TraceSink::create(o.trace_path, config.deadline_ms);
    if (!created) {
      std::fprintf(stderr, "adit run: %s\n", created.error().message.c_str());
      return 2;
    }
    trace = std::move(*created);
    sinks.add(trace.get());
  }
  std::string transport = "none";
#ifdef ADIT_WITH_DDS
  std::unique_ptr<dds::TelemetryPublisher> publisher;
  std::unique_ptr<dds::DdsTelemetrySink> dds_sink;
  if (!o.no_dds) {
    dds::TelemetryConfig tc;
    tc.period_ms = static_cast<float>(config.period_ms);
    tc.deadline_ms = static_cast<float>(config.deadline_ms);
    tc.cpu_core = config.threads.telemetry.cpu;
    auto created = dds::TelemetryPublisher::create(tc, {}, nullptr, nullptr);
    if (!created) {
      std::fprintf(stderr, "adit run: telemetry: %s\n", created.error().message.c_str());
      return 2;
    }
    publisher = std::move(*created);
    transport = dds::transport_name(publisher->status().shm);
    if (publisher->status().shm) g_roudi_pid.store(find_roudi_pid());
    dds_sink = std::make_unique<dds::DdsTelemetrySink>(*publisher);
    sinks.add(dds_sink.get());
  }
#else
  if (!o.no_dds) std::fprintf(stderr, "adit run: built without DDS; running without telemetry\n");
#endif

  auto executor = Executor::create(config, source, sinks.empty() ? nullptr : &sinks);
  if (!executor) {
    std::fprintf(stderr, "adit run: %s\n", executor.error().message.c_str());
    return 2;
  }
  install_signal_handlers();
  g_executor.store(executor->get());
#ifdef ADIT_WITH_DDS
  if (publisher) {
    if (Status started = publisher->start(); !started) {
      std::fprintf(stderr, "adit run: telemetry: %s\n", started.error().message.c_str());
      return 2;
    }
  }
#endif
  if (!o.quiet) {
    std::fprintf(stderr, "adit run: %s world seed %llu, %.3g m voxels (%d^3), %llu frames at %.0f ms, telemetry %s\n",
                 o.world == sim::MineKind::kSmall ? "small" : "subt",
                 static_cast<unsigned long long>(o.seed), config.resolution_m,
                 config.voxels_per_edge(), static_cast<unsigned long long>(target_frames),
                 config.period_ms, transport.c_str());
  }
  if (Status started = (*executor)->start(target_frames); !started) {
    std::fprintf(stderr, "adit run: %s\n", started.error().message.c_str());
    return 2;
  }
  // Process statistics from the moment the real-time threads run.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const ProcessSnapshot process_start = take_snapshot();

  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0;
  const auto print_every = tty ? std::chrono::milliseconds(500) : std::chrono::seconds(10);
  while ((*executor)->running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && now - last_print >= print_every) {
      last_print = now;
      print_progress((*executor)->counters(), target_frames,
                     std::chrono::duration<double>(now - t0).count(), tty);
    }
  }
  (*executor)->join();
  const ProcessSnapshot process_end = take_snapshot();
  g_executor.store(nullptr);
  if (!o.quiet) {
    print_progress((*executor)->counters(), target_frames,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), tty);
    if (tty) std::fputc('\n', stderr);
  }

  std::string extra = "\"world\":" + json_string(o.world == sim::MineKind::kSmall ? "small" : "subt") +
                      ",\"seed\":" + std::to_string(o.seed) +
                      ",\"stop_signal\":" + std::to_string(g_stop_signal.load()) +
                      ",\"expected_bad\":" + std::to_string(o.corruption.expected_bad(target_frames));
#ifdef ADIT_WITH_DDS
  if (publisher) {
    publisher->stop();
    const dds::TelemetryStatus ts = publisher->status();
    extra += ",\"transport\":" + json_string(transport) +
             ",\"telemetry\":{\"roudi_lost\":" + (ts.roudi_lost ? "true" : "false") +
             ",\"events_lost\":" + std::to_string(ts.events_lost) +
             ",\"write_failures\":" + std::to_string(ts.write_failures) +
             ",\"stats_written\":" + std::to_string(ts.stats_written) +
             ",\"misses_written\":" + std::to_string(ts.misses_written) +
             ",\"plans_written\":" + std::to_string(ts.plans_written) +
             ",\"roudi_sigterms_ignored\":" + std::to_string(g_ignored_roudi_signals.load()) + "}";
  } else {
    extra += ",\"transport\":\"none\"";
  }
#else
  extra += ",\"transport\":\"none\"";
#endif
  extra += ",\"process\":" + to_json(process_start, process_end);
  if (trace) {
    trace->flush();
    extra += ",\"trace_lines\":" + std::to_string(trace->lines());
  }

  const RunSummary summary = (*executor)->summary();
  print_table(summary);
  if (!o.summary_path.empty()) {
    std::ofstream out(o.summary_path);
    out << with_extra_fields(to_json(summary), extra) << "\n";
    if (!out) {
      std::fprintf(stderr, "adit run: cannot write summary '%s'\n", o.summary_path.c_str());
      return 2;
    }
  }
  return 0;
}

}  // namespace adit::cli
