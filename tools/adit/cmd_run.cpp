// adit run: the main job. A simulated vehicle explores an unknown seeded world: every
// period the release thread cuts the local frame out of the vehicle's own scan-built map,
// the real-time pipeline (runtime/executor.h) plans, and the plan flies the vehicle
// (closed loop). --fast runs the same loop in simulated time as fast as the CPU goes;
// --scripted replaces the closed loop by a vehicle flying the tunnel centreline of the
// ground truth (the steady load of profiling and soak runs). Telemetry goes out over
// Cyclone DDS unless --no-dds. Prints a progress line, a per-stage table at the end, and
// writes the summary JSON.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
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
#include <utility>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/json_io.h"
#include "platform/printable.h"
#include "platform/proc_stats.h"
#include "platform/rt/alloc_counter.h"
#include "platform/rt/core_claim.h"
#include "runtime/executor.h"
#include "runtime/fault_injection.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/closed_loop.h"
#include "tools/adit/commands.h"
#include "tools/adit/pipeline_config_file.h"
#include "tools/adit/sim_frame_source.h"
#include "tools/adit/sim_thread_source.h"
#include "tools/adit/security_option.h"
#include "tools/adit/trace_sink.h"
#include "tools/adit/world_names.h"
#include "tools/sim/scripted_source.h"
#include "tools/sim/sim_world.h"

#ifdef ADIT_WITH_DDS
#include "platform/dds/dds_telemetry_sink.h"
#include "platform/dds/ros_names.h"
#include "platform/dds/telemetry_publisher.h"
#include "platform/dds/vehicle_link.h"
#include "tools/adit/dds_vehicle_source.h"
#endif

namespace adit::cli {
namespace {

constexpr const char* kUsage =
    "usage: adit run [options]\n"
    "  A simulated drone explores an unknown world with the real-time planner in the loop.\n"
    "  --world small|subt|office|forest|FILE   the world (default small; FILE: map_server\n"
    "                           .yaml or Moving AI .map)\n"
    "  --source sim|dds         sim (default): poses and scans from the built-in simulator's\n"
    "                           vehicle, which flies the plans on its own thread; dds: a real\n"
    "                           vehicle (or `adit vehicle`) on DDS: scans from rt/NS/scan,\n"
    "                           odometry from rt/NS/odom; path, setpoint, status and map out\n"
    "                           (README \"Fly it on a vehicle\"). Exits 2 s after DONE\n"
    "  --namespace NS           --source dds: every topic under rt/NS/ (telemetry too)\n"
    "  --px4                    --source dds: odometry from PX4 (rt/NS/fmu/out/vehicle_odometry)\n"
    "                           and offboard_control_mode + trajectory_setpoint to PX4\n"
    "  --explorer adit|frontier where the frames go: adit's explorer (default) or the\n"
    "                           nearest-frontier baseline (Yamauchi 1997)\n"
    "  --fast                   simulated time as fast as the CPU goes (serial stages)\n"
    "  --scripted               fly the tunnel centreline instead of the plans (small|subt)\n"
    "  --picture PATH.png       draw the map, trajectory, end-points and dead ends\n"
    "  --max-time S             closed loop: give up exploring after S simulated s (900)\n"
    "  --frames N               stop after N releases (default: when exploration is done;\n"
    "                           --scripted: one pass of the route)\n"
    "  --duration S             stop after S seconds (instead of --frames)\n"
    "  --resolution R           voxel edge in metres: 0.1 (50^3, default) or 0.05 (100^3)\n"
    "  --config FILE            pipeline config (see --print-config for every key)\n"
    "  --print-config           print the effective config as a file and exit\n"
    "  --summary PATH           write the run summary as JSON\n"
    "  --trace PATH             write one CSV line per frame (stage times, latency, outcome)\n"
    "  --seed S                 world seed (default 1); a map file's start heading turns\n"
    "                           (S - 1) * 137.5 degrees\n"
    "  --inject-overrun STAGE:EVERY:MS   make STAGE take MS longer every EVERY-th frame\n"
    "  --inject-bad-scan EVERY  corrupt the scan of every EVERY-th frame (counted as bad)\n"
    "  --inject-bad-map EVERY   a non-finite pose every EVERY-th frame: the map stage refuses\n"
    "                           it (counted as bad)\n"
    "  --no-dds                 no telemetry middleware\n"
    "  --quiet                  no progress line\n"
    "  SIGINT/SIGTERM stop the run cleanly (also with --fast): the summary of what was run\n"
    "  so far is written, with \"interrupted\": true.\n"
    "Exit codes: 0 the run ended (also when interrupted); 2 bad options, config, world or\n"
    "output path (all checked before the run starts), or an output that could not be\n"
    "written (outputs are written to a temporary beside them and renamed when complete).\n";

struct RunOptions {
  uint64_t frames = 0;
  double duration_s = 0.0;
  double resolution_m = 0.0;  // 0: the config's
  std::string config_path;
  std::string summary_path;
  std::string trace_path;
  uint64_t seed = 1;
  std::string world = "small";
  std::string source = "sim";  // where poses and scans come from (runtime/frame_source.h)
  std::string ros_namespace;   // --source dds (normalised)
  bool px4 = false;
  bool world_given = false;
  ExplorerKind explorer = ExplorerKind::kAdit;
  bool fast = false;
  bool scripted = false;
  std::string picture_path;
  double max_time_s = 900.0;
  std::vector<FaultInjection> overruns;
  FrameCorruption corruption;
  bool no_dds = false;
  bool quiet = false;
  bool print_config = false;
  SecurityOptions security;  // identity planner by default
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

#ifdef ADIT_WITH_DDS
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
#endif

Expected<RunOptions> parse_options(int argc, char** argv) {
  RunOptions o;
  ArgReader args("adit run", argc, argv);
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      std::fputs(kUsage, stdout);
      std::fputs(kSecurityUsage, stdout);
      std::exit(0);
    } else if (auto sec = parse_security_option(args, o.security); !sec) {
      return sec.error();
    } else if (*sec) {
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
      o.world = *v;
      o.world_given = true;
    } else if (args.is("--source")) {
      auto v = args.string_value();
      if (!v) return v.error();
#ifdef ADIT_WITH_DDS
      if (*v != "sim" && *v != "dds") {
        return make_error("adit run: --source '" + *v + "': expected sim or dds");
      }
#else
      if (*v != "sim") {
        return make_error("adit run: --source '" + *v + "': not a source of this build (built without DDS; sources: sim)");
      }
#endif
      o.source = *v;
    } else if (args.is("--namespace")) {
      auto v = args.string_value();
      if (!v) return v.error();
#ifdef ADIT_WITH_DDS
      auto ns = dds::normalize_namespace(*v);
      if (!ns) return make_error("adit run: --namespace: " + ns.error().message);
      o.ros_namespace = *ns;
#else
      return make_error("adit run: --namespace needs DDS (this build has none)");
#endif
    } else if (args.is("--px4")) {
      o.px4 = true;
    } else if (args.is("--explorer")) {
      auto v = args.string_value();
      if (!v) return v.error();
      if (!explorer_kind_from_name(*v, o.explorer)) {
        return make_error("adit run: --explorer '" + printable(*v) + "': not an explorer (adit, frontier)");
      }
    } else if (args.is("--fast")) {
      o.fast = true;
    } else if (args.is("--scripted")) {
      o.scripted = true;
    } else if (args.is("--picture")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.picture_path = *v;
    } else if (args.is("--max-time")) {
      auto v = args.double_value(1.0, 1e6);
      if (!v) return v.error();
      o.max_time_s = *v;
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
  if (Status world = check_world(o.world); !world) return make_error("adit run: " + world.error().message);
  if (o.fast && o.scripted) return make_error("adit run: --fast and --scripted exclude each other");
  if (!o.security.keystore.empty() && (o.fast || o.no_dds)) {
    return make_error("adit run: --security secures DDS: not with --fast or --no-dds (they have none)");
  }
  if (o.source == "dds") {
    if (o.fast || o.scripted || o.world_given || !o.picture_path.empty() || o.corruption.any()) {
      return make_error("adit run: --source dds flies the vehicle on DDS: --fast, --scripted, --world, "
                        "--picture and --inject-bad-* need the simulator (adit vehicle has --world and --picture)");
    }
    if (o.no_dds) return make_error("adit run: --source dds and --no-dds exclude each other");
  } else if (o.px4 || !o.ros_namespace.empty()) {
    return make_error("adit run: --px4 and --namespace need --source dds");
  }
  if (o.scripted && o.world != "small" && o.world != "subt") {
    return make_error("adit run: --scripted flies a mine centreline: --world must be small or subt, not '" +
                      o.world + "'");
  }
  if (o.scripted && !o.picture_path.empty()) {
    return make_error("adit run: --picture needs the closed loop (drop --scripted)");
  }
  if (o.fast && (!o.trace_path.empty() || !o.overruns.empty() || o.corruption.bad_map_every != 0 ||
                 o.corruption.bad_scan_every != 0)) {
    return make_error("adit run: --trace and --inject-* need the real-time pipeline (drop --fast)");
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
  std::printf("\n%-10s %10s %10s %10s %10s\n", "stage", "p50 ms", "p99 ms", "p99.9 ms", "max ms");
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    const Percentiles& p = s.stage_latency_ms[i];
    std::printf("%-10s %10.3f %10.3f %10.3f %10.3f\n", kFrameStages[i].name, p.p50, p.p99, p.p999, p.max);
  }
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    const Percentiles& d = s.deferred_ms[i];
    if (d.count == 0) continue;
    const std::string name = std::string(kFrameStages[i].name) + "+";
    std::printf("%-10s %10.3f %10.3f %10.3f %10.3f   (after the hand-off)\n", name.c_str(), d.p50,
                d.p99, d.p999, d.max);
  }
  if (s.explore_steps > 0) {
    const Percentiles& e = s.explore_latency_ms;
    std::printf("%-10s %10.3f %10.3f %10.3f %10.3f   (off the frame path)\n", kExploreStage.name,
                e.p50, e.p99, e.p999, e.max);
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

// The closed loop's driver for --world/--seed, frames at the pipeline's resolution.
Expected<std::unique_ptr<ClosedLoopDriver>> make_driver(const RunOptions& o, const PipelineConfig& config) {
  sim::ClosedLoopConfig loop;
  loop.world = sim::world_config_from_name(o.world, o.seed);
  return ClosedLoopDriver::create(loop, config, o.max_time_s);
}

void print_closed_loop(const ClosedLoopResult& r) {
  std::printf("\nexploration: %.1f s, %.1f m at %.2f m/s, explored %.1f%%, collisions %llu, "
              "min clearance %.2f m, dead ends %u, returned home %s\n",
              r.exploration_time_s, r.distance_m, r.avg_speed_mps, 100.0 * r.explored_fraction,
              static_cast<unsigned long long>(r.collisions), r.min_clearance_m, r.dead_ends,
              r.returned_home ? "yes" : "no");
}

// The CPUs the real-time (SCHED_FIFO) threads of this config are pinned to.
std::vector<int> realtime_cpus(const PipelineConfig& c) {
  std::vector<int> cpus;
  auto add = [&](const rt::ThreadConfig& t) {
    if (t.policy == rt::SchedPolicy::kFifo && t.cpu >= 0 &&
        std::find(cpus.begin(), cpus.end(), t.cpu) == cpus.end()) {
      cpus.push_back(t.cpu);
    }
  };
  add(c.threads.release);
  for (const rt::ThreadConfig& t : c.threads.stages) add(t);
  if (c.threads.esdt_helper_enabled) {
    rt::ThreadConfig helper = c.threads.stage(StageId::kEsdt);
    helper.cpu = c.threads.esdt_helper_cpu;
    add(helper);
  }
  return cpus;
}

#ifdef ADIT_WITH_DDS
Json percentiles_json(const dds::LinkPercentiles& p) {
  auto r = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  return Json{{"count", p.count}, {"p50", r(p.p50)}, {"p99", r(p.p99)}, {"p999", r(p.p999)}, {"max", r(p.max)}};
}

// The vehicle interface's part of the summary: what came in, what was refused and why,
// what went out, and the latency from a release to the setpoint that answers it.
Json vehicle_link_json(const dds::VehicleLink& link, const RunOptions& o) {
  const dds::VehicleLinkCounters& c = link.counters();
  auto get = [](const std::atomic<uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  Json rejected = Json::object();
  for (std::size_t i = 0; i < vehicle::kRejectReasonCount; ++i) {
    const auto reason = static_cast<vehicle::RejectReason>(i);
    rejected[vehicle::reject_reason_name(reason)] = link.rejects().get(reason);
  }
  return Json{{"namespace", o.ros_namespace},
              {"px4", o.px4},
              {"transport", dds::transport_name(link.shm())},
              {"odometry_accepted", get(c.odometry_accepted)},
              {"scans_accepted", get(c.scans_accepted)},
              {"scans_backlog_lost", get(c.scans_backlog_lost)},
              {"rejected_total", link.rejects().total()},
              {"samples_lost", link.samples_lost()},
              {"rejected", rejected},
              {"stale_frames", get(c.stale_frames)},
              {"hold_setpoints", get(c.hold_setpoints)},
              {"setpoints_written", get(c.setpoints_written)},
              {"paths_written", get(c.paths_written)},
              {"statuses_written", get(c.statuses_written)},
              {"maps_written", get(c.maps_written)},
              {"px4_offboard_written", get(c.px4_offboard_written)},
              {"px4_setpoints_written", get(c.px4_setpoints_written)},
              {"write_failures", get(c.write_failures)},
              {"last_state", dds::planner_state_name(link.published_state())},
              {"setpoint_latency_ms", percentiles_json(link.setpoint_latency_ms())},
              {"scan_age_at_release_ms", percentiles_json(link.scan_age_ms())}};
}

void print_vehicle_link(const dds::VehicleLink& link) {
  const dds::VehicleLinkCounters& c = link.counters();
  const dds::LinkPercentiles l = link.setpoint_latency_ms();
  const dds::LinkPercentiles a = link.scan_age_ms();
  std::printf("\nvehicle: %llu odometry and %llu scans accepted, %llu samples rejected, %llu stale frames, "
              "%llu setpoints (%llu hold)\n",
              static_cast<unsigned long long>(c.odometry_accepted.load()),
              static_cast<unsigned long long>(c.scans_accepted.load()),
              static_cast<unsigned long long>(link.rejects().total()),
              static_cast<unsigned long long>(c.stale_frames.load()),
              static_cast<unsigned long long>(c.setpoints_written.load()),
              static_cast<unsigned long long>(c.hold_setpoints.load()));
  std::printf("release to setpoint: p50 %.2f  p99 %.2f  p99.9 %.2f  max %.2f ms (%llu plans); "
              "scan age at release p50 %.1f  p99 %.1f  max %.1f ms\n",
              l.p50, l.p99, l.p999, l.max, static_cast<unsigned long long>(l.count), a.p50, a.p99, a.max);
  for (std::size_t i = 0; i < vehicle::kRejectReasonCount; ++i) {
    const auto reason = static_cast<vehicle::RejectReason>(i);
    if (link.rejects().get(reason) > 0) {
      std::printf("  rejected %-22s %llu\n", vehicle::reject_reason_name(reason),
                  static_cast<unsigned long long>(link.rejects().get(reason)));
    }
  }
}
#endif

int write_summary(const std::string& path, const Json& summary) {
  if (path.empty()) return 0;
  if (Status written = write_file_atomic(path, json_text(summary, 2) + "\n"); !written) {
    std::fprintf(stderr, "adit run: --summary: %s\n", written.error().message.c_str());
    return 2;
  }
  return 0;
}

// --fast: the closed loop in simulated time, the stages called in order on one thread.
int run_fast_mode(const RunOptions& o, const PipelineConfig& config) {
  FastRunOptions fast;
  fast.world = o.world;
  fast.seed = o.seed;
  fast.resolution_m = config.resolution_m;
  fast.max_time_s = o.frames > 0 ? static_cast<double>(o.frames) * config.period_ms / 1000.0
                    : o.duration_s > 0.0 ? o.duration_s
                                         : o.max_time_s;
  fast.picture = o.picture_path;
  fast.quiet = o.quiet;
  fast.pipeline = config;
  fast.stop = &g_stop_signal;  // SIGINT/SIGTERM: the summary of what was flown so far
  install_signal_handlers();
  auto result = run_fast(fast);
  if (!result) {
    std::fprintf(stderr, "adit run: %s\n", result.error().message.c_str());
    return 2;
  }
  print_closed_loop(*result);
  Json summary{{"mode", "fast"}, {"stop_signal", g_stop_signal.load()}, {"interrupted", result->interrupted}};
  result->world = o.world;
  result->seed = o.seed;
  summary.update(result->to_json());
  return write_summary(o.summary_path, summary);
}

}  // namespace

int run_main(int argc, char** argv) {
  auto parsed = parse_options(argc, argv);
  if (!parsed) {
    std::fprintf(stderr, "%s\n", parsed.error().message.c_str());
    return 2;
  }
  RunOptions& o = *parsed;
  // Output paths are checked before anything runs: a run is never lost to a bad path.
  for (const auto& [path, option] : {std::pair<const std::string&, const char*>{o.summary_path, "--summary"},
                                     {o.trace_path, "--trace"},
                                     {o.picture_path, "--picture"}}) {
    if (path.empty()) continue;
    if (Status ok = check_output_path(path, option); !ok) {
      std::fprintf(stderr, "adit run: %s\n", ok.error().message.c_str());
      return 2;
    }
  }

  // The closed loop's A* keeps a margin beyond the vehicle radius (see closed_loop.h); the
  // scripted source flies the centreline, so it plans with the plain defaults.
  PipelineConfig config = o.scripted ? PipelineConfig{} : closed_loop_pipeline_config();
  if (!o.config_path.empty()) {
    Status loaded = load_pipeline_config(o.config_path, config);
    if (!loaded) {
      std::fprintf(stderr, "adit run: %s\n", loaded.error().message.c_str());
      return 2;
    }
  }
  if (o.resolution_m > 0.0) config.resolution_m = o.resolution_m;
  config.explorer_kind = o.explorer;
  for (const FaultInjection& f : o.overruns) config.inject_overruns.push_back(f);
  if (o.print_config) {
    std::fputs(dump_pipeline_config(config).c_str(), stdout);
    return 0;
  }
  if (Status valid = config.validate(); !valid) {
    std::fprintf(stderr, "adit run: %s\n", valid.error().message.c_str());
    return 2;
  }
  if (o.fast) return run_fast_mode(o, config);
#ifdef ADIT_WITH_DDS
  // DDS Security for both participants (vehicle link and telemetry), checked before either.
  dds::SecurityConfig security;
  if (o.source == "dds" || !o.no_dds) {
    auto resolved = resolve_security("adit run", o.security, "planner", o.px4);
    if (!resolved) {
      std::fprintf(stderr, "%s\n", resolved.error().message.c_str());
      return 2;
    }
    security = *resolved;
  }
#endif

  const double period_s = config.period_ms / 1000.0;
  uint64_t target_frames = o.frames;
  if (o.duration_s > 0.0) target_frames = static_cast<uint64_t>(std::llround(o.duration_s / period_s));

  // The frame source (--source sim): the simulated vehicle on its own thread, flying the
  // closed loop (default) or the scripted centreline.
  std::unique_ptr<sim::ScriptedSource> scripted;
  std::unique_ptr<ScriptedVehicle> scripted_vehicle;
  std::unique_ptr<ClosedLoopDriver> driver;
  SimVehicle* vehicle = nullptr;
#ifdef ADIT_WITH_DDS
  // --source dds: the vehicle's samples and setpoints on DDS (platform/dds/vehicle_link.h).
  std::unique_ptr<dds::VehicleLink> link;
  std::unique_ptr<DdsVehicleSource> dds_source;
  MapGridFiller map_grid;  // rt/NS/adit/map from the executor's map, once it exists
  if (o.source == "dds") {
    dds::VehicleLinkConfig lc;
    lc.ros_namespace = o.ros_namespace;
    lc.px4 = o.px4;
    lc.vehicle = config.vehicle;
    lc.max_path_points = std::max<uint32_t>(config.path_capacity(), config.explorer.max_path_points);
    lc.cpu_core = config.threads.telemetry.cpu;  // the non-real-time core
    lc.domain.security = security;
    auto created = dds::VehicleLink::create(lc, &map_grid);
    if (!created) {
      std::fprintf(stderr, "adit run: vehicle: %s\n", created.error().message.c_str());
      return 2;
    }
    link = std::move(*created);
    dds_source = std::make_unique<DdsVehicleSource>(*link, lc.max_path_points);
    if (Status started = link->start(); !started) {
      std::fprintf(stderr, "adit run: vehicle: %s\n", started.error().message.c_str());
      return 2;
    }
    // The map's height band is set around the vehicle's height at its first odometry.
    install_signal_handlers();
    const char* odom_topic = o.px4 ? "fmu/out/vehicle_odometry" : "odom";
    Pose first;
    for (int waited = 0; !link->wait_for_odometry(1.0, first); ++waited) {
      if (g_stop_signal.load() != 0) {
        std::fprintf(stderr, "adit run: stopped while waiting for odometry\n");
        return 0;
      }
      if (!o.quiet && waited % 5 == 0) {
        std::fprintf(stderr, "adit run: waiting for odometry on %s (frame '%s', child '%s'); rejected %llu samples so far\n",
                     dds::namespaced_topic(o.ros_namespace, odom_topic).c_str(), config.vehicle.odom_frame.c_str(),
                     config.vehicle.base_frame.c_str(), static_cast<unsigned long long>(link->rejects().total()));
      }
    }
    config.map.band_floor_m = first.position_m.z() - config.vehicle.band_half_height_m;
    config.map.band_ceiling_m = first.position_m.z() + config.vehicle.band_half_height_m;
    if (!o.quiet) {
      std::fprintf(stderr, "adit run: first odometry at (%.2f, %.2f, %.2f) m; map band [%.2f, %.2f] m\n",
                   first.position_m.x(), first.position_m.y(), first.position_m.z(), config.map.band_floor_m,
                   config.map.band_ceiling_m);
    }
  } else
#endif
  if (o.scripted) {
    sim::ScriptedSourceConfig world_config;
    world_config.resolution_m = config.resolution_m;
    world_config.frame_size_m = config.local_map_size_m;
    world_config.seed = o.seed;
    world_config.world = o.world == "subt" ? sim::MineKind::kSubt : sim::MineKind::kSmall;
    auto world = sim::ScriptedSource::create(world_config);
    if (!world) {
      std::fprintf(stderr, "adit run: world: %s\n", world.error().message.c_str());
      return 2;
    }
    scripted = std::make_unique<sim::ScriptedSource>(std::move(*world));
    scripted_vehicle = std::make_unique<ScriptedVehicle>(*scripted);
    vehicle = scripted_vehicle.get();
    // The scripted mine's flight band, as the closed loop's (no content of the world).
    const sim::Band band = scripted->world().flyable_band();
    config.map.band_floor_m = static_cast<double>(band.floor_m);
    config.map.band_ceiling_m = static_cast<double>(band.ceiling_m);
    config.map.origin_m = scripted->world().origin_m();
    config.explore_enabled = false;  // the centreline is flown, not explored
    if (target_frames == 0) target_frames = static_cast<uint64_t>(std::ceil(scripted->duration_s() / period_s));
  } else {
    auto created = make_driver(o, config);
    if (!created) {
      std::fprintf(stderr, "adit run: %s\n", created.error().message.c_str());
      return 2;
    }
    driver = std::move(*created);
    driver->configure_pipeline(config);
    vehicle = driver.get();
  }
  std::unique_ptr<SimThreadSource> sim_source;
  FrameSource* source = nullptr;
  PlanSink* plan_sink = driver.get();
  if (vehicle != nullptr) {
    sim_source = std::make_unique<SimThreadSource>(*vehicle, SimThreadConfig{});
    source = sim_source.get();
  }
#ifdef ADIT_WITH_DDS
  if (dds_source) {
    source = dds_source.get();
    plan_sink = dds_source.get();
  }
#endif
  CorruptingSource corrupting(*source, o.corruption);
  if (o.corruption.any()) source = &corrupting;
  // A second planner on the same machine shares the real-time cores and their deadlines.
  for (int cpu : rt::cores_claimed_by_others(realtime_cpus(config))) {
    std::fprintf(stderr,
                 "adit run: warning: another adit planner runs real-time threads on cpu %d: the two share "
                 "its time and deadlines; give this one other [threads.*] cpu (README, \"Several vehicles\")\n",
                 cpu);
  }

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
    tc.ros_namespace = o.ros_namespace;
    tc.poll_ms = 10.0f;  // as the executor's telemetry thread: 100 wake-ups a second
    tc.domain.security = security;
    for (std::size_t i = 0; i < kFrameStageCount; ++i) {
      tc.stage_budget_ms[i] = static_cast<float>(config.budgets_ms.stage_ms[i]);
    }
    tc.stage_budget_ms[kFrameStageCount] = static_cast<float>(config.budgets_ms.explore_ms);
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

  auto executor = Executor::create(config, *source, plan_sink, sinks.empty() ? nullptr : &sinks);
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
#ifdef ADIT_WITH_DDS
  map_grid.set_map(&(*executor)->map());
#endif
  if (!o.quiet && o.source == "dds") {
    std::fprintf(stderr, "adit run: planning for the vehicle on DDS%s%s%s, %.3g m voxels (%d^3), %s at %.0f ms, telemetry %s\n",
                 o.ros_namespace.empty() ? "" : " (namespace ", o.ros_namespace.c_str(),
                 o.ros_namespace.empty() ? "" : ")", config.resolution_m, config.voxels_per_edge(),
                 target_frames > 0 ? (std::to_string(target_frames) + " frames").c_str() : "until done",
                 config.period_ms, transport.c_str());
  } else if (!o.quiet) {
    std::fprintf(stderr, "adit run: %s world '%s' seed %llu, %.3g m voxels (%d^3), %s at %.0f ms, telemetry %s\n",
                 o.scripted ? "scripted flight through" : "exploring", o.world.c_str(),
                 static_cast<unsigned long long>(o.seed), config.resolution_m,
                 config.voxels_per_edge(),
                 target_frames > 0 ? (std::to_string(target_frames) + " frames").c_str() : "until done",
                 config.period_ms, transport.c_str());
  }
  if (sim_source) {
    if (Status started = sim_source->start(); !started) {
      std::fprintf(stderr, "adit run: %s\n", started.error().message.c_str());
      return 2;
    }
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
  bool stopped_when_done = false;
  std::chrono::steady_clock::time_point done_at{};  // --source dds: when the status said DONE
  // The end snapshot is the last one taken while the real-time threads still ran (after
  // join() their per-thread figures are gone), refreshed once a second.
  ProcessSnapshot process_end = take_snapshot();
  auto last_snapshot = t0;
  while ((*executor)->running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (std::chrono::steady_clock::now() - last_snapshot >= std::chrono::seconds(1)) {
      last_snapshot = std::chrono::steady_clock::now();
      ProcessSnapshot snapshot = take_snapshot();
      if ((*executor)->running()) process_end = std::move(snapshot);
    }
    // Without --frames/--duration the closed loop ends when the exploration is done.
    if (driver && target_frames == 0 && !stopped_when_done && sim_source->finished()) {
      stopped_when_done = true;
      (*executor)->request_stop();
    }
#ifdef ADIT_WITH_DDS
    // A real vehicle: 2 s after DONE (the last statuses reach the vehicle), adit stops.
    if (dds_source && target_frames == 0 && !stopped_when_done && dds_source->done()) {
      if (done_at == std::chrono::steady_clock::time_point{}) done_at = std::chrono::steady_clock::now();
      if (std::chrono::steady_clock::now() - done_at >= std::chrono::seconds(2)) {
        stopped_when_done = true;
        (*executor)->request_stop();
      }
    }
#endif
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && now - last_print >= print_every) {
      last_print = now;
      print_progress((*executor)->counters(), target_frames,
                     std::chrono::duration<double>(now - t0).count(), tty);
    }
  }
  (*executor)->join();
  if (sim_source) sim_source->stop();
#ifdef ADIT_WITH_DDS
  if (link) link->stop();
#endif
  g_executor.store(nullptr);
  if (!o.quiet) {
    print_progress((*executor)->counters(), target_frames,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), tty);
    if (tty) std::fputc('\n', stderr);
  }

  const RunSummary summary = (*executor)->summary();
  Expected<Json> doc = parse_json_strict(to_json(summary), "run summary");
  if (!doc) {
    std::fprintf(stderr, "adit run: %s\n", doc.error().message.c_str());
    return 2;
  }
  bool output_failed = false;  // a --picture or --trace that could not be written: exit 2
  Json extra{{"world", o.world},
             {"seed", o.seed},
             {"mode", o.source == "dds" ? "dds" : o.scripted ? "scripted" : "closed_loop"},
             {"source", o.source},
             {"stop_signal", g_stop_signal.load()},
             {"interrupted", g_stop_signal.load() != 0},
             {"expected_bad", o.corruption.expected_bad(summary.frames)}};
  if (driver) {
    ClosedLoopResult result = driver->result((*executor)->map());
    result.world = o.world;
    result.seed = o.seed;
    Json loop = result.to_json();
    // The executor's `frames` counts releases; the closed loop's, the frames it flew on.
    loop["loop_frames"] = loop["frames"];
    loop.erase("frames");
    // The executor counts the plans and their expansions itself (plan_status,
    // astar_expansions), over every good frame: the loop's copies would repeat the keys.
    loop.erase("plan_status");
    loop.erase("astar_expansions");
    extra.update(loop);
    print_closed_loop(result);
    if (!o.picture_path.empty()) {
      if (Status drawn = driver->write_picture(o.picture_path, (*executor)->map()); !drawn) {
        // Reported, and the exit is 2, but the summary of the run is still written.
        std::fprintf(stderr, "adit run: --picture: %s\n", drawn.error().message.c_str());
        output_failed = true;
      }
    }
  }
#ifdef ADIT_WITH_DDS
  if (link) {
    extra.erase("world");
    extra.erase("seed");
    extra["vehicle"] = vehicle_link_json(*link, o);
    print_vehicle_link(*link);
  }
  if (publisher) {
    publisher->stop();
    const dds::TelemetryStatus ts = publisher->status();
    extra["transport"] = transport;
    extra["security"] = security.enabled() ? "on" : "off";
    extra["telemetry"] = Json{{"roudi_lost", ts.roudi_lost},
                              {"events_lost", ts.events_lost},
                              {"write_failures", ts.write_failures},
                              {"stats_written", ts.stats_written},
                              {"misses_written", ts.misses_written},
                              {"plans_written", ts.plans_written},
                              {"stage_stats_written", ts.stage_stats_written},
                              {"roudi_sigterms_ignored", g_ignored_roudi_signals.load()}};
  } else {
    extra["transport"] = "none";
    extra["security"] = "off";
  }
#else
  extra["transport"] = "none";
  extra["security"] = "off";
#endif
  Expected<Json> process = parse_json_strict(to_json(process_start, process_end), "process");
  extra["process"] = process ? *process : Json(nullptr);
  if (trace) {
    if (Status closed = trace->finish(); !closed) {
      std::fprintf(stderr, "adit run: --trace: %s\n", closed.error().message.c_str());
      output_failed = true;
    }
    extra["trace_lines"] = trace->lines();
  }
  if (Status merged = merge_json_fields(*doc, extra); !merged) {
    std::fprintf(stderr, "adit run: summary: %s\n", merged.error().message.c_str());
    return 2;
  }

  print_table(summary);
  const int summary_code = write_summary(o.summary_path, *doc);
  return output_failed ? 2 : summary_code;
}

}  // namespace adit::cli
