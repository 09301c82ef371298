// adit soak: a long `adit run` (DDS on) with injected faults and, with --stress, stress-ng
// load on both cores; exit 0 only if nothing was lost that should not have been
// (tools/adit/soak_verdict.h). Every child is started and stopped by PID:
//   t = 0       iox-roudi (so that adit run uses shared memory), stress-ng, adit run with
//               --inject-overrun (two stages overrun their budgets within the deadline;
//               with --break-deadline A*'s overrun breaks it instead), --inject-bad-scan,
//               --inject-bad-map, --summary, --trace;
//   per cycle   (one per 300 s of soak, at least one), at fractions of the cycle:
//     0.10  a subscriber (adit monitor --json) joins;      0.30  it is SIGKILLed;
//     0.45  RouDi is SIGKILLed;                            0.55  its stale /dev/shm segments
//           are removed once its lock is free, and a new RouDi is started;
//     0.65  a subscriber joins: in the first, third, ... cycle on shared memory (it finds the
//           planner's writers silent, their RouDi gone, and goes over to UDP), in the others
//           and without RouDi faults over UDP (ADIT_DDS_SHM=off); 0.85  it is SIGKILLed.
// RouDi faults are skipped (and said so) when iox-roudi is missing, adit has no DDS, or a
// RouDi that this soak did not start is running.
#include <dirent.h>
#include <pwd.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/json_io.h"
#include "platform/proc_stats.h"
#include "tools/adit/child_process.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/commands.h"
#include "tools/adit/json_value.h"
#include "tools/adit/report_files.h"
#include "tools/adit/run_records.h"
#include "tools/adit/security_option.h"
#include "tools/adit/soak_verdict.h"
#include "tools/adit/world_names.h"

#ifdef ADIT_WITH_DDS
#include "platform/dds/transport.h"
#endif

namespace adit::cli {
namespace {

std::atomic<int> g_soak_signal{0};
extern "C" void on_soak_signal(int signo) { g_soak_signal.store(signo); }

constexpr double kPeriodS = 0.1;  // adit run's default release period
constexpr double kDeadlineMs = 100.0;

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: adit soak --duration S [--stress] [--resolution R] [--out DIR] [--no-roudi]\n"
      "                 [--break-deadline] [--world W] [--scripted] [--security DIR [--identity NAME]]\n"
      "  --duration S      soak length in seconds (>= 10)\n"
      "  --stress          stress-ng on both cores for the whole soak: --cpu 2 --vm 1\n"
      "                    --vm-bytes 256M --io 1\n"
      "  --resolution R    voxel edge in metres passed to adit run\n"
      "  --world W         the world adit run explores (default small: explored and home in\n"
      "                    ~90 s, then it hovers and plans every frame; subt takes ~12 min)\n"
      "  --scripted        adit run --scripted: fly the mine centreline (small or subt)\n"
      "  --out DIR         report directory (default reports/soak-<UTC time>)\n"
      "  --no-roudi        no iox-roudi (no shared memory, no RouDi kill/restart faults)\n"
      "  --security DIR    adit run and every subscriber with DDS Security (keystore DIR, also\n"
      "                    ADIT_SECURITY=DIR; identities planner, or --identity NAME, and\n"
      "                    monitor): shared memory is off, so no RouDi faults\n"
      "  --break-deadline  A*'s overrun is +130 ms, past the 100 ms deadline: those frames\n"
      "                    must miss (and only those), which tests the miss accounting\n"
      "Injected: stage overruns past their budgets that fit the deadline (endpoint +20 ms,\n"
      "astar +45 ms), malformed scans and maps, a telemetry subscriber joining and being\n"
      "SIGKILLed, RouDi SIGKILLed and restarted. Prints a progress line every 10 s and a\n"
      "summary; writes DIR/soak.json. Exit 0 when every miss/drop/bad frame is explained by the\n"
      "injection (without --break-deadline: 0 misses, 0 drops), no heap allocation after start,\n"
      "RSS growth < 1 MB, adit run exited 0 and every fault was survived; 1 otherwise (with the\n"
      "reasons); 2 on bad options.\n",
      out);
}

struct Options {
  double duration_s = 0.0;
  bool stress = false;
  bool roudi = true;
  bool break_deadline = false;
  bool scripted = false;
  std::string world;
  std::string resolution;
  std::string out_dir;
  bool help = false;  // --help: print the usage and exit 0
  SecurityOptions security;
};

Expected<Options> parse(int argc, char** argv) {
  Options o;
  ArgReader args("adit soak", argc, argv);
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      o.help = true;
      return o;
    } else if (auto sec = parse_security_option(args, o.security); !sec) {
      return sec.error();
    } else if (*sec) {
    } else if (args.is("--stress")) {
      o.stress = true;
    } else if (args.is("--no-roudi")) {
      o.roudi = false;
    } else if (args.is("--break-deadline")) {
      o.break_deadline = true;
    } else if (args.is("--scripted")) {
      o.scripted = true;
    } else if (args.is("--duration")) {
      auto v = args.double_value(10.0, 1e6);
      if (!v) return v.error();
      o.duration_s = *v;
    } else if (args.is("--resolution")) {
      auto v = args.positive_double_value(10.0);
      if (!v) return v.error();
      o.resolution = args.current();  // the text as given, for adit run
    } else if (args.is("--out")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.out_dir = *v;
    } else if (args.is("--world")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.world = *v;  // checked before the report directory is made (world_names.h)
    } else {
      return args.unknown();
    }
  }
  if (o.duration_s <= 0.0) return make_error("adit soak: --duration S is required");
  return o;
}

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// The last progress line of adit run ("adit run: ... frame N ... misses M drops D bad B").
struct Progress {
  uint64_t frames = 0, misses = 0, drops = 0, bad = 0;
  double at_s = 0.0;  // adit run's own elapsed time on that line
  bool seen = false;
};
Progress last_progress(const std::string& log) {
  Progress p;
  std::size_t pos = log.rfind("  frame ");
  if (pos == std::string::npos) return p;
  const std::size_t line_end = log.find('\n', pos);
  const std::string line = log.substr(pos, line_end == std::string::npos ? std::string::npos : line_end - pos);
  const auto field = [&](const char* key, uint64_t& out) {
    const std::size_t k = line.find(key);
    if (k != std::string::npos) out = std::strtoull(line.c_str() + k + std::strlen(key), nullptr, 10);
  };
  const std::size_t line_start = log.rfind('\n', pos);
  const std::size_t colon = log.find("adit run: ", line_start == std::string::npos ? 0 : line_start);
  if (colon != std::string::npos && colon < pos) p.at_s = std::strtod(log.c_str() + colon + 10, nullptr);
  field("frame ", p.frames);
  field("misses ", p.misses);
  field("drops ", p.drops);
  field("bad ", p.bad);
  p.seen = true;
  return p;
}

uint64_t count_lines_with(const std::string& text, const char* needle) {
  uint64_t n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
  return n;
}

#ifdef ADIT_WITH_DDS
// A RouDi this soak owns: started with a config that fits adit's samples, SIGKILLed on
// schedule, its stale segments removed only once nobody holds its lock.
class OwnedRoudi {
 public:
  explicit OwnedRoudi(std::string dir) : dir_(std::move(dir)) {}
  ~OwnedRoudi() { stop(); }

  bool start(std::string& why) {
    const std::string toml = dir_ + "/roudi.toml";
    // Pools for every adit sample (Plan_ is 3.1 KB: a chunk needs the sample + 64 B).
    if (Status written = write_file_atomic(toml, "[general]\nversion = 1\n[[segment]]\nmempool = [ { size = 256, count = 1024 }, "
                                                 "{ size = 4096, count = 256 }, { size = 16384, count = 32 } ]\n");
        !written) {
      why = written.error().message;
      return false;
    }
    ++starts_;
    const std::string log = dir_ + "/roudi-" + std::to_string(starts_) + ".log";
    Expected<ChildProcess> c = ChildProcess::start({"iox-roudi", "-c", toml}, log, log);
    if (!c) {
      why = c.error().message;
      return false;
    }
    child_ = std::move(*c);
    for (int i = 0; i < 150; ++i) {
      if (read_text_file(log).find("RouDi is ready for clients") != std::string::npos) return true;
      if (!child_->running()) break;
      usleep(100000);
    }
    why = "iox-roudi did not get ready: " + read_text_file(log).substr(0, 300);
    child_->stop(SIGKILL, 2.0);
    cleanup_after_kill();
    return false;
  }

  void kill_hard() {
    if (child_ && child_->running()) {
      child_->signal(SIGKILL);
      child_->wait(5.0);
      cleanup_after_kill();
    }
  }

  void stop() {
    if (child_ && child_->running()) {
      child_->stop(SIGTERM, 15.0);
      if (child_->killed_by_signal() && child_->exit_code() == 128 + SIGKILL) cleanup_after_kill();
    }
  }

  bool running() { return child_ && child_->running(); }
  pid_t pid() const { return child_ ? child_->pid() : -1; }

 private:
  // A SIGKILLed RouDi leaves /dev/shm/iceoryx_mgmt and /dev/shm/<user> behind; remove only
  // those, and only once its unique lock is free (no RouDi alive).
  void cleanup_after_kill() {
    for (int i = 0; i < 50 && dds::roudi_alive(); ++i) usleep(100000);
    if (dds::roudi_alive()) return;
    std::remove("/dev/shm/iceoryx_mgmt");
    if (const passwd* pw = getpwuid(geteuid())) std::remove(("/dev/shm/" + std::string(pw->pw_name)).c_str());
  }

  std::string dir_;
  std::optional<ChildProcess> child_;
  int starts_ = 0;
};
#endif

// iceoryx leaves iceoryx_rt_<pid>_<n> and its .lock in its fixed socket directory (the
// system temp directory, IOX_UDS_SOCKET_PATH_PREFIX) behind for a process that ended
// without tearing down (SIGKILL, or RouDi gone at its exit). Removes those of one dead PID.
void remove_iceoryx_files_of(pid_t pid) {
  if (pid <= 0 || kill(pid, 0) == 0) return;  // still there (or reused): leave them
  const std::string prefix = "iceoryx_rt_" + std::to_string(pid) + "_";
  if (DIR* d = opendir("/tmp")) {
    std::vector<std::string> names;
    while (const dirent* e = readdir(d)) {
      if (std::strncmp(e->d_name, prefix.c_str(), prefix.size()) == 0) names.push_back(e->d_name);
    }
    closedir(d);
    for (const std::string& n : names) std::remove(("/tmp/" + n).c_str());
  }
}

// Frames so far from the newest deadline_stats line of a monitor's JSON output.
uint64_t frames_from_monitor(const std::string& jsonl) {
  const std::size_t pos = jsonl.rfind("\"type\":\"deadline_stats\"");
  if (pos == std::string::npos) return 0;
  const std::size_t k = jsonl.find("\"frames\":", pos);
  return k == std::string::npos ? 0 : std::strtoull(jsonl.c_str() + k + 9, nullptr, 10);
}

struct Event {
  double at_s;
  enum Kind { kMonitorJoin, kMonitorKill, kRoudiKill, kRoudiRestart } kind;
  bool udp = false;  // monitor over UDP (ADIT_DDS_SHM=off)
  bool done = false;
};

}  // namespace

int soak_main(int argc, char** argv) {
  Expected<Options> parsed = parse(argc, argv);
  if (!parsed) {
    std::fprintf(stderr, "%s\n", parsed.error().message.c_str());
    return 2;
  }
  const Options& o = *parsed;
  if (o.help) {
    print_usage(stdout);
    return 0;
  }
  if (o.stress && !program_on_path("stress-ng")) {
    std::fprintf(stderr, "adit soak: --stress: stress-ng is not on PATH (Debian package stress-ng)\n");
    return 2;
  }
  if (!o.world.empty()) {
    if (Status ok = check_world(o.world); !ok) {
      std::fprintf(stderr, "adit soak: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
#ifdef ADIT_WITH_DDS
  // Both children's identities are checked here, before anything starts.
  auto security = resolve_security("adit soak", o.security, "planner");
  if (security && security->enabled()) {
    SecurityOptions monitor_security{security->keystore, "monitor"};
    if (auto m = resolve_security("adit soak", monitor_security, "monitor"); !m) security = m.error();
  }
  if (!security) {
    std::fprintf(stderr, "%s\n", security.error().message.c_str());
    return 2;
  }
  const bool secured = security->enabled();
#else
  const bool secured = false;
#endif
  Expected<std::string> report_dir = make_report_dir(o.out_dir, "soak");
  if (!report_dir) {
    std::fprintf(stderr, "adit soak: --out: %s\n", report_dir.error().message.c_str());
    return 2;
  }
  const std::string dir = *report_dir;
  struct sigaction sa {};
  sa.sa_handler = on_soak_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);

  // ---- the injection plan ----------------------------------------------------------------
  const uint64_t frames = static_cast<uint64_t>(std::llround(o.duration_s / kPeriodS));
  SoakPlan plan;
  plan.min_frames = frames > 2 ? frames - 2 : 0;
  // About 8 of each in any soak, never more often than the primes below.
  const auto every = [&](uint64_t floor_every, uint64_t offset) {
    return static_cast<uint32_t>(std::max<uint64_t>(floor_every, frames / 8 + offset));
  };
  plan.bad_scan_every = every(23, 1);
  plan.bad_map_every = every(31, 3);
  // Endpoint +20 ms is over its 5 ms budget, A* +45 ms over its 40 ms one; a frame takes
  // under 10 ms, so both fit the 100 ms deadline. A* +130 ms does not.
  OverrunInjection endpoint, astar;
  endpoint.fault = FaultInjection{StageId::kEndpoint, every(29, 5), 20.0};
  astar.fault = FaultInjection{StageId::kAstar, every(37, 7), o.break_deadline ? 130.0 : 45.0};
  for (OverrunInjection* ov : {&endpoint, &astar}) ov->breaks_deadline = ov->fault.extra_ms > kDeadlineMs;
  plan.overruns = {endpoint, astar};
  const auto spec = [](const FaultInjection& f) {
    return std::string(stage_name(f.stage)) + ":" + std::to_string(f.every) + ":" + json_number(f.extra_ms);
  };

  std::vector<FaultRecord> faults;
  const double t_begin = mono_s();
  const auto now_s = [&] { return mono_s() - t_begin; };

  // ---- RouDi ------------------------------------------------------------------------------
  bool roudi_faults = false;
#ifdef ADIT_WITH_DDS
  OwnedRoudi roudi(dir);
  if (secured) {
    std::fprintf(stderr, "adit soak: --security: shared memory off (Cyclone 0.10's bypasses DDS Security), no RouDi faults\n");
  } else if (!o.roudi) {
    std::fprintf(stderr, "adit soak: --no-roudi: no shared memory, no RouDi faults\n");
  } else if (!program_on_path("iox-roudi")) {
    std::fprintf(stderr, "adit soak: iox-roudi not on PATH (Debian package iceoryx): no RouDi faults\n");
  } else if (dds::roudi_alive()) {
    std::fprintf(stderr, "adit soak: a RouDi this soak did not start is running: no RouDi faults (it is left alone)\n");
  } else {
    std::string why;
    if (roudi.start(why)) {
      roudi_faults = true;
    } else {
      std::fprintf(stderr, "adit soak: %s: no RouDi faults\n", why.c_str());
    }
  }
#else
  std::fprintf(stderr, "adit soak: adit built without DDS: no telemetry or RouDi faults\n");
  (void)roudi_faults;
#endif

  // ---- stress-ng ----------------------------------------------------------------------------
  std::optional<ChildProcess> stress;
  if (o.stress) {
    const std::string t = std::to_string(static_cast<long>(std::ceil(o.duration_s)) + 30) + "s";
    Expected<ChildProcess> s = ChildProcess::start(
        {"stress-ng", "--cpu", "2", "--vm", "1", "--vm-bytes", "256M", "--io", "1", "--timeout", t},
        dir + "/stress-ng.log", dir + "/stress-ng.log");
    if (!s) {
      std::fprintf(stderr, "adit soak: %s\n", s.error().message.c_str());
      return 1;
    }
    stress = std::move(*s);
  }

  // ---- adit run -----------------------------------------------------------------------------
  std::vector<std::string> run_argv = {self_exe(), "run", "--duration", json_number(o.duration_s),
                                       "--summary", dir + "/run_summary.json", "--trace", dir + "/trace.csv",
                                       "--inject-bad-scan", std::to_string(plan.bad_scan_every),
                                       "--inject-bad-map", std::to_string(plan.bad_map_every)};
  for (const OverrunInjection& ov : plan.overruns) run_argv.insert(run_argv.end(), {"--inject-overrun", spec(ov.fault)});
  if (!o.resolution.empty()) run_argv.insert(run_argv.end(), {"--resolution", o.resolution});
  if (!o.world.empty()) run_argv.insert(run_argv.end(), {"--world", o.world});
  if (o.scripted) run_argv.push_back("--scripted");
#ifdef ADIT_WITH_DDS
  if (secured) run_argv.insert(run_argv.end(), {"--security", security->keystore, "--identity", security->identity});
#endif
  std::remove((dir + "/run_summary.json").c_str());
  Expected<ChildProcess> run = ChildProcess::start(run_argv, dir + "/run.out", dir + "/run.log");
  if (!run) {
    std::fprintf(stderr, "adit soak: %s\n", run.error().message.c_str());
    if (stress) stress->stop(SIGINT, 10.0);
    return 1;
  }
  const double t_run = now_s();
  std::string cmd;
  for (std::size_t i = 1; i < run_argv.size(); ++i) cmd += " " + run_argv[i];
  std::fprintf(stderr, "adit soak: %.0f s%s; adit%s\nadit soak: report in %s\n", o.duration_s,
               o.stress ? " under stress-ng" : "", cmd.c_str(), dir.c_str());

  // ---- the fault schedule -------------------------------------------------------------------
  std::vector<Event> events;
  const int cycles = std::max(1, static_cast<int>(o.duration_s / 300.0));
  const double cycle_s = o.duration_s / cycles;
  for (int c = 0; c < cycles; ++c) {
    const double t0 = t_run + c * cycle_s;
#ifdef ADIT_WITH_DDS
    events.push_back({t0 + 0.10 * cycle_s, Event::kMonitorJoin, false});
    events.push_back({t0 + 0.30 * cycle_s, Event::kMonitorKill, false});
    if (roudi_faults) {
      events.push_back({t0 + 0.45 * cycle_s, Event::kRoudiKill, false});
      events.push_back({t0 + 0.55 * cycle_s, Event::kRoudiRestart, false});
    }
    // After a RouDi restart: every other cycle on shared memory (the monitor finds it silent,
    // this planner's writers predating the new RouDi, and goes over to UDP), else on UDP.
    events.push_back({t0 + 0.65 * cycle_s, Event::kMonitorJoin, c % 2 == 1 || !roudi_faults});
    events.push_back({t0 + 0.85 * cycle_s, Event::kMonitorKill, true});
#else
    (void)t0;
#endif
  }

  std::optional<ChildProcess> monitor;
  std::vector<pid_t> dead_children;  // whose iceoryx files are removed at the end
  std::string monitor_out;  // its stdout (JSON lines)
  std::string monitor_log;  // its stderr
  double monitor_joined_at = 0.0;
  int monitors = 0;
  int64_t rss_first = -1, rss_last = -1, anon_first = -1, anon_last = -1;
  // Steal time of the release core (cpu 1), sampled once a second: (CLOCK_MONOTONIC s, steal s).
  std::vector<std::pair<double, double>> steal;
  double next_progress = t_run + 10.0, next_sample = t_run + 3.0;
  bool interrupted = false;
  const double limit = t_run + o.duration_s + 120.0;

  while (run->running()) {
    const double t = now_s();
    if (g_soak_signal.load() != 0 && !interrupted) {
      interrupted = true;
      std::fprintf(stderr, "adit soak: signal %d: stopping adit run and every child\n", g_soak_signal.load());
      run->signal(SIGINT);
    }
    if (t > limit) {
      std::fprintf(stderr, "adit soak: adit run still running %.0f s after its end: stopping it\n", t - t_run - o.duration_s);
      run->stop(SIGINT, 10.0);
      break;
    }
    for (Event& e : events) {
      if (e.done || t < e.at_s || interrupted) continue;
      e.done = true;
      switch (e.kind) {
        case Event::kMonitorJoin: {
          ++monitors;
          monitor_out = dir + "/monitor-" + std::to_string(monitors) + ".jsonl";
          monitor_log = dir + "/monitor-" + std::to_string(monitors) + ".log";
          std::vector<std::string> env;
          if (e.udp) env.push_back("ADIT_DDS_SHM=off");
          std::vector<std::string> monitor_argv = {self_exe(), "monitor", "--json", "--duration",
                                                   json_number(o.duration_s + 60.0)};
#ifdef ADIT_WITH_DDS
          if (secured) monitor_argv.insert(monitor_argv.end(), {"--security", security->keystore});
#endif
          Expected<ChildProcess> m = ChildProcess::start(monitor_argv, monitor_out, monitor_log, env);
          FaultRecord r{std::string("telemetry subscriber joined") + (e.udp ? " (UDP)" : " (SHM if RouDi)"), t, false, ""};
          if (m) {
            monitor = std::move(*m);
            monitor_joined_at = t;
            r.survived = true;  // settled at the kill: adit still running then
          } else {
            r.detail = m.error().message;
          }
          faults.push_back(r);
          break;
        }
        case Event::kMonitorKill: {
          FaultRecord r{"telemetry subscriber SIGKILLed", t, false, ""};
          if (monitor) {
            const bool was_running = monitor->running();
            monitor->signal(SIGKILL);
            monitor->wait(5.0);
            const std::string out = read_text_file(monitor_out);
            const uint64_t stats = count_lines_with(out, "\"deadline_stats\"");
            r.detail = "it received " + std::to_string(stats) + " deadline_stats samples in " +
                       json_number(t - monitor_joined_at) + " s";
            if (read_text_file(monitor_log).find(kMonitorShmSilent) != std::string::npos) {
              r.detail += " (over UDP, after shared memory stayed silent)";
            }
            if (!was_running) r.detail += "; it had exited by itself (status " + std::to_string(monitor->exit_code()) + ")";
            r.survived = run->running();
            if (!r.survived) r.detail += "; adit run was gone";
            dead_children.push_back(monitor->pid());
            monitor.reset();
          } else {
            r.detail = "no subscriber to kill";
          }
          faults.push_back(r);
          break;
        }
        case Event::kRoudiKill: {
#ifdef ADIT_WITH_DDS
          FaultRecord r{"RouDi SIGKILLed", t, false, ""};
          roudi.kill_hard();
          usleep(500000);
          r.survived = run->running();
          r.detail = r.survived ? "adit run kept running" : "adit run was gone";
          faults.push_back(r);
#endif
          break;
        }
        case Event::kRoudiRestart: {
#ifdef ADIT_WITH_DDS
          FaultRecord r{"RouDi restarted", t, false, ""};
          std::string why;
          if (roudi.start(why)) {
            r.survived = run->running();
            r.detail = "ready; adit run " + std::string(r.survived ? "kept running" : "was gone");
          } else {
            r.detail = why;
          }
          faults.push_back(r);
#endif
          break;
        }
      }
    }
    if (t >= next_sample) {
      next_sample = t + 1.0;
      if (const double st = cpu_steal_s(1); st >= 0.0) steal.emplace_back(mono_s(), st);
      // Only while the real-time threads exist: not during start-up or teardown.
      const ProcessSnapshot snap = take_snapshot(run->pid());
      bool rt_alive = false;
      for (const ThreadStats& th : snap.threads) rt_alive = rt_alive || th.name == "adit-release";
      if (snap.ok && rt_alive) {
        if (rss_first < 0) {
          rss_first = static_cast<int64_t>(snap.rss_kb);
          anon_first = static_cast<int64_t>(snap.rss_anon_kb);
        }
        rss_last = static_cast<int64_t>(snap.rss_kb);
        anon_last = static_cast<int64_t>(snap.rss_anon_kb);
      }
    }
    if (t >= next_progress) {
      next_progress += 10.0;
      // adit run prints its progress every 10 s (it may be up to 10 s old); a subscriber's
      // deadline_stats, when one is up, are at most 1 s old.
      const Progress p = last_progress(read_text_file(dir + "/run.log"));
      const uint64_t monitor_frames = monitor ? frames_from_monitor(read_text_file(monitor_out)) : 0;
      std::printf("soak: %6.0f s / %.0f s  frames %" PRIu64 " (%s)  misses %" PRIu64 "  drops %" PRIu64
                  "  bad %" PRIu64 "  faults injected %zu  RouDi %s  subscriber %s  rss %" PRId64 " kB\n",
                  t - t_run, o.duration_s, std::max(p.frames, monitor_frames),
                  monitor_frames > p.frames ? "from the subscriber"
                                            : (p.seen ? ("adit's line at " + json_number(p.at_s) + " s").c_str() : "no line yet"),
                  p.misses, p.drops, p.bad, faults.size(),
#ifdef ADIT_WITH_DDS
                  roudi_faults ? (roudi.running() ? "up" : "down") : "-",
#else
                  "-",
#endif
                  monitor && monitor->running() ? "up" : "-", rss_last);
      std::fflush(stdout);
    }
    usleep(50000);
  }

  // ---- stop everything, by PID --------------------------------------------------------------
  if (monitor) {
    monitor->stop(SIGINT, 5.0);
    dead_children.push_back(monitor->pid());
    monitor.reset();
  }
  dead_children.push_back(run->pid());
  if (stress) stress->stop(SIGINT, 15.0);
#ifdef ADIT_WITH_DDS
  roudi.stop();
#endif
  for (pid_t pid : dead_children) remove_iceoryx_files_of(pid);

  // ---- collect the facts --------------------------------------------------------------------
  SoakFacts f;
  f.child_started = true;
  f.child_exit_code = run->exit_code();
  if (f.child_exit_code != 0) {
    // Say why in adit run's own words: the first lines of its log.
    const std::string log = read_text_file(dir + "/run.log");
    std::size_t end = 0;
    for (int line = 0; line < 3 && end != std::string::npos; ++line) end = log.find('\n', end + (line ? 1 : 0));
    std::fprintf(stderr, "adit soak: adit run exited with status %d; %s/run.log begins:\n%s\n", f.child_exit_code,
                 dir.c_str(), log.substr(0, end).c_str());
    // Status 2: adit run refused its options (e.g. --world): a usage error of the soak too.
    if (f.child_exit_code == 2) return 2;
  }
  f.faults = faults;
  Expected<JsonValue> summary = read_json_file(dir + "/run_summary.json");
  JsonValue s;
  if (summary) {
    s = *summary;
    f.summary_read = true;
    f.frames = static_cast<uint64_t>(s.number_at("frames"));
    f.completed = static_cast<uint64_t>(s.number_at("completed"));
    f.misses = static_cast<uint64_t>(s.number_at("misses"));
    f.drops = static_cast<uint64_t>(s.number_at("drops"));
    f.bad = static_cast<uint64_t>(s.number_at("bad"));
    f.heap_allocs_after_start = static_cast<uint64_t>(s.number_at("heap_allocs_after_start"));
    const JsonValue* ac = s.find("alloc_counting");
    f.alloc_counting = ac != nullptr && ac->boolean;
  } else {
    std::fprintf(stderr, "adit soak: %s\n", summary.error().message.c_str());
  }
  std::string rss_source = "none";
  if (const JsonValue* p = s.find("process"); p != nullptr && p->find("rss_kb_start") != nullptr) {
    // Start: adit run's own snapshot once its executor runs. End: the larger of its end
    // snapshot and the soak's last sample while it ran (its end snapshot can come after the
    // real-time threads and their stacks are gone, which would hide growth).
    f.rss_known = true;
    f.rss_kb_start = static_cast<int64_t>(p->number_at("rss_kb_start"));
    f.rss_kb_end = std::max(static_cast<int64_t>(p->number_at("rss_kb_end")), rss_last);
    rss_source = "start: adit run summary; end: max(summary, last sample while running)";
  } else if (rss_first >= 0) {
    f.rss_known = true;
    f.rss_kb_start = rss_first;
    f.rss_kb_end = rss_last;
    rss_source = "sampled by the soak from /proc (3 s after start, last second)";
  }
  Expected<std::vector<TraceRow>> trace = read_trace(dir + "/trace.csv");
  if (trace) {
    f.trace_read = true;
    for (const TraceRow& r : *trace) {
      if (r.outcome == FrameOutcome::kMiss) f.miss_frames.push_back(r.frame);
      if (r.outcome == FrameOutcome::kDrop) f.drop_frames.push_back(r.frame);
      if (r.outcome == FrameOutcome::kBad) f.bad_frames.push_back(r.frame);
    }
  } else {
    std::fprintf(stderr, "adit soak: %s (judging by the summary's counts)\n", trace.error().message.c_str());
  }
  // The overruns and malformed frames are faults too: survived when accounted exactly.
  const std::vector<uint64_t> want_bad = expected_bad_frames(plan, f.frames);
  const std::vector<uint64_t> want_miss = expected_miss_frames(plan, f.frames);
  // Survived: every injected frame was accounted as it must be (a stage overrun, a miss, a bad
  // frame). Misses or bad frames the injection does not explain are the verdict's business.
  const auto all_in = [](const std::vector<uint64_t>& want, std::vector<uint64_t> got) {
    std::sort(got.begin(), got.end());
    return std::includes(got.begin(), got.end(), want.begin(), want.end());
  };
  for (const OverrunInjection& ov : plan.overruns) {
    if (ov.breaks_deadline) {
      faults.push_back({"stage overrun breaking the deadline (" + spec(ov.fault) + "), " +
                            std::to_string(want_miss.size()) + " good frames",
                        0.0,
                        f.summary_read && (f.trace_read ? all_in(want_miss, f.miss_frames) : f.misses >= want_miss.size()),
                        "misses counted " + std::to_string(f.misses)});
      continue;
    }
    uint64_t hits = 0;
    for (uint64_t fr = 0; fr < f.frames; ++fr) hits += ov.fault.hits(fr) ? 1u : 0u;
    const std::string stage = stage_name(ov.fault.stage);
    const uint64_t counted = static_cast<uint64_t>(s.number_at("overruns." + stage));
    faults.push_back({"stage overrun within the deadline (" + spec(ov.fault) + "), " + std::to_string(hits) +
                          " frames",
                      0.0, f.summary_read && counted >= hits, stage + " overruns counted " + std::to_string(counted)});
  }
  faults.push_back({"malformed scans (every " + std::to_string(plan.bad_scan_every) + ") and maps (every " +
                        std::to_string(plan.bad_map_every) + "), " + std::to_string(want_bad.size()) + " frames",
                    0.0, f.summary_read && (f.trace_read ? all_in(want_bad, f.bad_frames) : f.bad >= want_bad.size()),
                    "bad counted " + std::to_string(f.bad)});
  f.faults = faults;
  SoakVerdict v = judge_soak(plan, f);
  if (interrupted) {
    v.pass = false;
    v.reasons.insert(v.reasons.begin(), "interrupted by signal " + std::to_string(g_soak_signal.load()));
  }

  // ---- report -------------------------------------------------------------------------------
  std::printf("\nsoak summary (%s)\n", dir.c_str());
  std::printf("  frames %" PRIu64 "  completed %" PRIu64 "  misses %" PRIu64 " (injected %" PRIu64
              ", unexplained %" PRIu64 ")  drops %" PRIu64 "  bad %" PRIu64 " (injected %" PRIu64 ")\n",
              f.frames, f.completed, f.misses, v.expected_misses, v.unexplained_misses, f.drops, f.bad, v.expected_bad);
  std::printf("  faults injected %zu, survived %" PRIu64 "\n", f.faults.size(), v.faults_survived);
  for (const FaultRecord& r : f.faults) {
    std::printf("    %-8s %s%s%s\n", r.survived ? "ok" : "FAILED", r.what.c_str(), r.detail.empty() ? "" : ": ",
                r.detail.c_str());
  }
  std::printf("  RSS start %" PRId64 " kB, end %" PRId64 " kB (growth %" PRId64 " kB; %s)\n", f.rss_kb_start,
              f.rss_kb_end, f.rss_kb_end - f.rss_kb_start, rss_source.c_str());
  if (anon_first >= 0) {
    std::printf("  sampled by the soak: RSS %" PRId64 " -> %" PRId64 " kB, of it private (RssAnon) %" PRId64
                " -> %" PRId64 " kB\n", rss_first, rss_last, anon_first, anon_last);
  }
  std::printf("  heap allocations after start %" PRIu64 "%s; adit run exit status %d\n", f.heap_allocs_after_start,
              f.alloc_counting ? "" : " (not counted)", f.child_exit_code);
  double steal_total_ms = 0.0, steal_worst_ms = 0.0, steal_worst_at = 0.0;
  for (std::size_t i = 1; i < steal.size(); ++i) {
    const double d = (steal[i].second - steal[i - 1].second) * 1e3;
    steal_total_ms += d;
    if (d > steal_worst_ms) {
      steal_worst_ms = d;
      steal_worst_at = steal[i].first - t_begin - t_run;
    }
  }
  std::printf("  cpu1 steal time (hypervisor) %.0f ms in all, worst 1-s sample %.0f ms at %.0f s\n", steal_total_ms,
              steal_worst_ms, steal_worst_at);
  if (trace) {
    // Each miss/drop the injection does not explain, with the steal time around its release.
    const std::vector<uint64_t> explained = want_miss;
    for (const TraceRow& r : *trace) {
      if (r.outcome != FrameOutcome::kMiss && r.outcome != FrameOutcome::kDrop) continue;
      if (r.outcome == FrameOutcome::kMiss && std::binary_search(explained.begin(), explained.end(), r.frame)) continue;
      const double at = static_cast<double>(r.release_ns) * 1e-9;
      double around = -1.0;
      for (std::size_t i = 1; i < steal.size(); ++i) {
        if (steal[i - 1].first <= at + 1.0 && steal[i].first >= at) {
          around = std::max(around, (steal[i].second - steal[i - 1].second) * 1e3);
        }
      }
      std::printf("  unexplained %s at frame %" PRIu64 ": release jitter %.1f ms, latency %.1f ms, cpu1 steal in the "
                  "1-s samples around it %.0f ms\n",
                  r.outcome == FrameOutcome::kMiss ? "miss" : "drop", r.frame, static_cast<double>(r.jitter_ns) * 1e-6,
                  static_cast<double>(r.latency_ns) * 1e-6, around);
    }
  }
  std::printf("  verdict: %s\n", v.pass ? "PASS" : "FAIL");
  for (const std::string& r : v.reasons) std::printf("    - %s\n", r.c_str());

  const auto member = [&s](const char* key) -> Json {
    const JsonValue* m = s.find(key);
    return m != nullptr ? as_json(*m) : Json(nullptr);
  };
  Json j;
  j["duration_s"] = o.duration_s;
  j["stress"] = o.stress;
  j["pass"] = v.pass;
  j["interrupted"] = interrupted;
  j["reasons"] = v.reasons;
  j["frames"] = f.frames;
  j["completed"] = f.completed;
  j["misses"] = f.misses;
  j["drops"] = f.drops;
  j["bad"] = f.bad;
  j["expected_misses"] = v.expected_misses;
  j["unexplained_misses"] = v.unexplained_misses;
  j["expected_bad"] = v.expected_bad;
  j["heap_allocs_after_start"] = f.heap_allocs_after_start;
  j["rss_kb_start"] = f.rss_kb_start;
  j["rss_kb_end"] = f.rss_kb_end;
  j["rss_source"] = rss_source;
  j["child_exit_code"] = f.child_exit_code;
  j["cpu1_steal_ms"] = steal_total_ms;
  j["cpu1_steal_worst_1s_ms"] = steal_worst_ms;
  j["adit_run"] = cmd;
  Json fault_list = Json::array();
  for (const FaultRecord& r : f.faults) {
    fault_list.push_back(Json{{"what", r.what}, {"at_s", r.at_s}, {"survived", r.survived}, {"detail", r.detail}});
  }
  j["faults"] = fault_list;
  j["transport"] = member("transport");
  j["security"] = secured ? "on" : "off";
  j["telemetry"] = member("telemetry");
  if (Status written = write_file_atomic(dir + "/soak.json", json_text(j, 2) + "\n"); !written) {
    std::fprintf(stderr, "adit soak: %s\n", written.error().message.c_str());
    return 1;
  }
  return v.pass ? 0 : 1;
}

}  // namespace adit::cli
