// adit profile: a latency profiling run. Runs `adit run` as a child (no DDS, with a summary
// and a per-frame trace), optionally `cyclictest` at the same time on the release thread's
// core and priority, and writes a report directory: profile.json, latency_histograms.png,
// latency_over_time.png and, with --cyclictest, jitter_vs_cyclictest.png.
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/json_io.h"
#include "platform/proc_stats.h"
#include "tools/adit/child_process.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/commands.h"
#include "tools/adit/json_value.h"
#include "tools/adit/pipeline_config_file.h"
#include "tools/adit/report_files.h"
#include "tools/adit/plot.h"
#include "tools/adit/run_records.h"
#include "tools/adit/world_names.h"

namespace adit::cli {
namespace {

// The release thread's defaults (runtime/pipeline_config.h PipelineThreads::release).
constexpr int kReleasePriority = 80;
constexpr int kReleaseCpu = 1;
// cyclictest at 1 kHz: adit's release thread wakes at 10 Hz, too few wake-ups in a short
// run for cyclictest's tail; 1 ms gives 100x the samples of the same wake-up path.
constexpr int kCyclictestIntervalUs = 1000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::atomic<int> g_profile_signal{0};
extern "C" void on_profile_signal(int signo) { g_profile_signal.store(signo); }

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: adit profile [--duration S | --frames N] [--resolution R] [--config FILE]\n"
      "                    [--world W] [--scripted] [--cyclictest] [--hist-max-us US] [--out DIR]\n"
      "  --duration S     run length in seconds (default 60)\n"
      "  --frames N       run N frames instead (10 Hz: N / 10 seconds)\n"
      "  --resolution R   voxel edge in metres (default: the config's, 0.1)\n"
      "  --config FILE    pipeline config passed to adit run\n"
      "  --world W        the world adit run explores (default small: explored in ~90 s, then\n"
      "                   it hovers and still plans every frame; subt explores ~12 min)\n"
      "  --scripted       adit run --scripted: fly the mine centreline (small or subt)\n"
      "  --cyclictest     run cyclictest (rt-tests) alongside: -t1 -p80 -a1 -i1000 -m -q\n"
      "  --hist-max-us US cyclictest histogram range (default 20000)\n"
      "  --out DIR        report directory (default reports/profile-<UTC time>)\n"
      "Writes DIR/profile.json, latency_histograms.png, latency_over_time.png and, with\n"
      "--cyclictest, jitter_vs_cyclictest.png; the child's files run_summary.json, trace.csv,\n"
      "run.log (and cyclictest.txt). Exit 0 when the run succeeded, 1 when a child failed,\n"
      "2 on bad options (also those adit run refuses, e.g. an unknown --world; checked before\n"
      "the report directory is made). SIGINT/SIGTERM stop the run early: the report covers the\n"
      "frames run, with \"interrupted\": true and duration_s the time measured.\n",
      out);
}

struct Options {
  double duration_s = 60.0;
  uint64_t frames = 0;
  std::string resolution;  // passed through as text
  std::string config;
  std::string world;  // passed through; adit run checks it
  bool scripted = false;
  bool cyclictest = false;
  int hist_max_us = 20000;
  std::string out_dir;
  bool help = false;  // --help: print the usage and exit 0
};

Expected<Options> parse(int argc, char** argv) {
  Options o;
  bool have_duration = false;
  ArgReader args("adit profile", argc, argv);
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      o.help = true;
      return o;
    } else if (args.is("--cyclictest")) {
      o.cyclictest = true;
    } else if (args.is("--scripted")) {
      o.scripted = true;
    } else if (args.is("--duration")) {
      auto v = args.positive_double_value(1e6);
      if (!v) return v.error();
      o.duration_s = *v;
      have_duration = true;
    } else if (args.is("--frames")) {
      auto v = args.uint_value(1, 1000000000);
      if (!v) return v.error();
      o.frames = *v;
    } else if (args.is("--resolution")) {
      auto v = args.positive_double_value(10.0);
      if (!v) return v.error();
      o.resolution = args.current();  // the text as given, for adit run
    } else if (args.is("--hist-max-us")) {
      auto v = args.uint_value(100, 1000000);
      if (!v) return v.error();
      o.hist_max_us = static_cast<int>(*v);
    } else if (args.is("--config")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.config = *v;
    } else if (args.is("--world")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.world = *v;
    } else if (args.is("--out")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.out_dir = *v;
    } else {
      return args.unknown();
    }
  }
  if (have_duration && o.frames > 0) {
    return make_error("adit profile: --duration and --frames exclude each other");
  }
  return o;
}

Json pct_json(const SamplePercentiles& p) {
  return Json{{"p50", p.p50}, {"p99", p.p99}, {"p999", p.p999}, {"max", p.max}, {"count", p.count}};
}

Json member_or_null(const JsonValue& root, const char* key) {
  const JsonValue* v = root.find(key);
  return v != nullptr ? as_json(*v) : Json(nullptr);
}

// The frame stages (memory/stage_table.h) and, after them, the whole frame.
constexpr int kStageRows = static_cast<int>(kFrameStageCount);
const char* row_name(int s) { return s < kStageRows ? kFrameStages[static_cast<std::size_t>(s)].name : "frame"; }

bool good(const TraceRow& r) { return r.outcome == FrameOutcome::kCompleted || r.outcome == FrameOutcome::kMiss; }

void write_plots(const std::string& dir, const std::vector<TraceRow>& rows,
                 const std::vector<double>& adit_jitter_us, const CyclictestResult* ct,
                 std::vector<std::string>& written, std::vector<std::string>& errors) {
  // 1. Latency histograms, log-spaced bins from 1 us to 1 s.
  {
    plot::Chart h;
    h.title = "latency per stage and frame";
    h.x = plot::Axis{"latency (ms, log)", true, 1e-3, 1e3};
    h.y = plot::Axis{"frames (log)", true, 0.5, 0.0};
    for (int s = 0; s <= kStageRows; ++s) {
      std::vector<double> ms;
      for (const TraceRow& r : rows) {
        if (!good(r)) continue;
        ms.push_back(static_cast<double>(s < kStageRows ? r.stage_ns[s] : r.latency_ns) * 1e-6);
      }
      h.series.push_back(plot::histogram_series(row_name(s), ms, 1e-3, 1e3, 120, true));
    }
    double peak = 1.0;
    for (const plot::Series& s : h.series) {
      for (double y : s.y) peak = std::max(peak, y);
    }
    h.y.max = std::pow(10.0, std::ceil(std::log10(peak * 1.5)));
    plot::Canvas c(1000, 560);
    plot::draw_chart(c, plot::Rect{0, 0, 1000, 560}, h);
    const std::string path = dir + "/latency_histograms.png";
    if (Status st = plot::write_png(c, path); st) written.push_back(path);
    else errors.push_back(st.error().message);
  }
  // 2. Latency over time: frame latency and stage times per frame.
  {
    plot::Chart t;
    t.title = "latency over time";
    t.x = plot::Axis{"frame", false, 0.0, 0.0};
    t.y = plot::Axis{"ms (log)", true, 0.0, 0.0};
    std::vector<plot::Series> series(kFrameStageCount + 1);
    for (int s = 0; s <= kStageRows; ++s) {
      series[static_cast<std::size_t>(s)].name = row_name(s);
      series[static_cast<std::size_t>(s)].style = plot::SeriesStyle::kLine;
    }
    for (const TraceRow& r : rows) {
      for (int s = 0; s <= kStageRows; ++s) {
        plot::Series& se = series[static_cast<std::size_t>(s)];
        se.x.push_back(static_cast<double>(r.frame));
        // Bad or dropped frames break the lines.
        se.y.push_back(good(r) ? static_cast<double>(s < kStageRows ? r.stage_ns[s] : r.latency_ns) * 1e-6 : kNaN);
      }
    }
    t.series = series;
    plot::Canvas c(1200, 560);
    plot::draw_chart(c, plot::Rect{0, 0, 1200, 560}, t);
    const std::string path = dir + "/latency_over_time.png";
    if (Status st = plot::write_png(c, path); st) written.push_back(path);
    else errors.push_back(st.error().message);
  }
  // 3. Jitter side by side with cyclictest: share of samples per bin, and percentiles.
  if (ct != nullptr) {
    plot::Chart h;
    h.title = "release jitter vs cyclictest";
    h.x = plot::Axis{"wake-up latency (us, log)", true, 1.0, 1e5};
    h.y = plot::Axis{"percent of samples (log)", true, 0.001, 100.0};
    plot::Series a = plot::histogram_series("adit-release (10 Hz)", adit_jitter_us, 1.0, 1e5, 60, true);
    std::vector<double> ct_samples;  // expanded from the 1-us histogram, bin centres
    plot::Series b;
    b.name = "cyclictest (1 kHz)";
    b.style = plot::SeriesStyle::kStep;
    {
      // The same 60 log bins as `a`, filled from cyclictest's histogram counts.
      std::vector<double> counts(60, 0.0);
      for (std::size_t us = 0; us < ct->histogram_us.size(); ++us) {
        const double v = std::max(1.0, static_cast<double>(us));
        const int i = std::clamp(static_cast<int>(std::floor(std::log10(v) / 5.0 * 60.0)), 0, 59);
        counts[static_cast<std::size_t>(i)] += static_cast<double>(ct->histogram_us[us]);
      }
      counts[59] += static_cast<double>(ct->overflows);
      for (int i = 0; i <= 60; ++i) {
        b.x.push_back(std::pow(10.0, 5.0 * i / 60.0));
        b.y.push_back(counts[static_cast<std::size_t>(std::min(i, 59))]);
      }
    }
    for (plot::Series* s : {&a, &b}) {
      double total = 0.0;
      for (std::size_t i = 0; i + 1 < s->y.size(); ++i) total += s->y[i];
      for (double& y : s->y) y = total > 0.0 ? 100.0 * y / total : 0.0;
    }
    h.series = {a, b};
    plot::Canvas c(1000, 900);
    plot::draw_chart(c, plot::Rect{0, 0, 1000, 480}, h);
    const SamplePercentiles pa = percentiles_of(adit_jitter_us), pb = ct->percentiles();
    plot::BarChart bars;
    bars.title = "jitter percentiles (us)";
    bars.y_label = "us (log)";
    bars.log_y = true;
    bars.categories = {"p50", "p99", "p99.9", "max"};
    bars.series_names = {"adit-release", "cyclictest"};
    bars.values = {{pa.p50, pa.p99, pa.p999, pa.max}, {pb.p50, pb.p99, pb.p999, pb.max}};
    for (auto& row : bars.values) {
      for (double& v : row) v = std::max(v, 0.5);  // a 0 us bar on a log axis
    }
    plot::draw_bars(c, plot::Rect{0, 480, 1000, 420}, bars);
    const std::string path = dir + "/jitter_vs_cyclictest.png";
    if (Status st = plot::write_png(c, path); st) written.push_back(path);
    else errors.push_back(st.error().message);
  }
}

}  // namespace

int profile_main(int argc, char** argv) {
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
  if (o.cyclictest && !program_on_path("cyclictest")) {
    std::fprintf(stderr, "adit profile: --cyclictest: cyclictest is not on PATH (Debian package rt-tests)\n");
    return 2;
  }
  // What adit run would refuse is refused here, before a report directory exists.
  if (!o.world.empty()) {
    if (Status ok = check_world(o.world); !ok) {
      std::fprintf(stderr, "adit profile: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
  if (!o.config.empty()) {
    PipelineConfig probe;
    if (Status ok = load_pipeline_config(o.config, probe); !ok) {
      std::fprintf(stderr, "adit profile: --config: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
  Expected<std::string> report_dir = make_report_dir(o.out_dir, "profile");
  if (!report_dir) {
    std::fprintf(stderr, "adit profile: --out: %s\n", report_dir.error().message.c_str());
    return 2;
  }
  const std::string dir = *report_dir;
  const double run_s = o.frames > 0 ? static_cast<double>(o.frames) * 0.1 : o.duration_s;

  std::vector<std::string> run_argv = {self_exe(), "run"};
  if (o.frames > 0) {
    run_argv.insert(run_argv.end(), {"--frames", std::to_string(o.frames)});
  } else {
    run_argv.insert(run_argv.end(), {"--duration", json_number(o.duration_s)});
  }
  if (!o.resolution.empty()) run_argv.insert(run_argv.end(), {"--resolution", o.resolution});
  if (!o.config.empty()) run_argv.insert(run_argv.end(), {"--config", o.config});
  if (!o.world.empty()) run_argv.insert(run_argv.end(), {"--world", o.world});
  if (o.scripted) run_argv.push_back("--scripted");
  run_argv.insert(run_argv.end(), {"--summary", dir + "/run_summary.json", "--trace", dir + "/trace.csv",
                                   "--quiet", "--no-dds"});

  struct sigaction sa {};
  sa.sa_handler = on_profile_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::remove((dir + "/run_summary.json").c_str());
  const double steal_start_s = cpu_steal_s(kReleaseCpu);
  Expected<ChildProcess> run = ChildProcess::start(run_argv, dir + "/run.out", dir + "/run.log");
  if (!run) {
    std::fprintf(stderr, "adit profile: %s\n", run.error().message.c_str());
    return 1;
  }
  std::vector<std::string> ct_argv;
  Expected<ChildProcess> ct = make_error("not started");
  if (o.cyclictest) {
    // Whole seconds, at least 1: cyclictest's -D takes an integer with an optional unit.
    const long ct_s = std::max(1L, std::lround(run_s));
    ct_argv = {"cyclictest", "-t1", "-p" + std::to_string(kReleasePriority), "-a" + std::to_string(kReleaseCpu),
               "-i" + std::to_string(kCyclictestIntervalUs), "-m", "-q", "-h" + std::to_string(o.hist_max_us),
               "-D" + std::to_string(ct_s)};
    ct = ChildProcess::start(ct_argv, dir + "/cyclictest.txt", dir + "/cyclictest.log");
    if (!ct) std::fprintf(stderr, "adit profile: %s\n", ct.error().message.c_str());
  }
  std::fprintf(stderr, "adit profile: adit run for %.0f s%s, report in %s\n", run_s,
               o.cyclictest ? " with cyclictest alongside" : "", dir.c_str());

  // Wait for the run; a signal stops both children (SIGINT: adit run writes its summary,
  // cyclictest prints its histogram).
  const double limit_s = run_s + 120.0;
  bool forwarded = false;
  // The child's threads sampled from /proc once a second while its real-time threads run:
  // the first and the last sample give CPU time and context switches per thread over the
  // run (the summary's end snapshot may be taken after those threads have been joined).
  ProcessSnapshot first_sample, last_sample;
  const auto has_rt_threads = [](const ProcessSnapshot& snap) {
    for (const ThreadStats& t : snap.threads) {
      if (t.name == "adit-release") return true;
    }
    return false;
  };
  for (double waited = 0.0, next_sample = 0.0; run->running(); waited += 0.1) {
    if (waited >= next_sample) {
      next_sample += 1.0;
      ProcessSnapshot snap = take_snapshot(run->pid());
      if (snap.ok && has_rt_threads(snap)) {
        if (!first_sample.ok) first_sample = snap;
        else last_sample = std::move(snap);
      }
    }
    if (g_profile_signal.load() != 0 && !forwarded) {
      run->signal(SIGINT);
      if (ct) ct->signal(SIGINT);
      forwarded = true;
    }
    if (waited > limit_s) {
      std::fprintf(stderr, "adit profile: adit run still running after %.0f s: stopping it\n", limit_s);
      run->stop(SIGINT, 10.0);
      break;
    }
    usleep(100000);
  }
  if (ct) {
    if (!ct->wait(10.0)) ct->stop(SIGINT, 5.0);
  }

  const double steal_end_s = cpu_steal_s(kReleaseCpu);
  const double steal_ms = steal_start_s >= 0.0 && steal_end_s >= 0.0 ? (steal_end_s - steal_start_s) * 1e3 : kNaN;
  const int run_code = run->exit_code();
  if (run_code != 0) {
    std::fprintf(stderr, "adit profile: adit run exited with status %d; its log: %s/run.log\n%s", run_code,
                 dir.c_str(), read_text_file(dir + "/run.log").substr(0, 2000).c_str());
    return run_code == 2 ? 2 : 1;  // 2: adit run refused its options, a usage error here too
  }
  Expected<JsonValue> summary = read_json_file(dir + "/run_summary.json");
  if (!summary) {
    std::fprintf(stderr, "adit profile: %s\n", summary.error().message.c_str());
    return 1;
  }
  Expected<std::vector<TraceRow>> trace = read_trace(dir + "/trace.csv");
  if (!trace) {
    std::fprintf(stderr, "adit profile: %s\n", trace.error().message.c_str());
    return 1;
  }
  const JsonValue& s = *summary;
  const std::vector<TraceRow>& rows = *trace;
  // A SIGINT/SIGTERM cut the run short: the report says so and gives the time measured.
  const bool interrupted = g_profile_signal.load() != 0 || s.number_at("stop_signal") != 0.0;
  const double measured_s = s.number_at("frames") * s.number_at("period_ms", 100.0) / 1000.0;

  // Exact percentiles from the trace (the summary's come from log-linear histograms).
  std::vector<double> stage_ms[kFrameStageCount + 1], jitter_us;
  for (const TraceRow& r : rows) {
    if (r.outcome != FrameOutcome::kDrop) jitter_us.push_back(static_cast<double>(r.jitter_ns) * 1e-3);
    if (!good(r)) continue;
    for (std::size_t i = 0; i < kFrameStageCount; ++i) stage_ms[i].push_back(static_cast<double>(r.stage_ns[i]) * 1e-6);
    stage_ms[kFrameStageCount].push_back(static_cast<double>(r.latency_ns) * 1e-6);
  }
  SamplePercentiles lat[kFrameStageCount + 1];
  for (std::size_t i = 0; i <= kFrameStageCount; ++i) lat[i] = percentiles_of(stage_ms[i]);
  const SamplePercentiles jit = percentiles_of(jitter_us);
  // The first release pays one-off costs (first touch of the release path): shown apart.
  const SamplePercentiles jit_steady =
      percentiles_of(jitter_us.size() > 1 ? std::vector<double>(jitter_us.begin() + 1, jitter_us.end()) : jitter_us);

  CyclictestResult ct_result;
  bool have_ct = false;
  std::string ct_error;
  if (o.cyclictest) {
    if (!ct) {
      ct_error = ct.error().message;
    } else if (ct->exit_code() != 0) {
      ct_error = "cyclictest exited with status " + std::to_string(ct->exit_code()) + ": " +
                 read_text_file(dir + "/cyclictest.log").substr(0, 500);
    } else {
      Expected<CyclictestResult> parsed_ct = parse_cyclictest(read_text_file(dir + "/cyclictest.txt"));
      if (parsed_ct) {
        ct_result = *parsed_ct;
        have_ct = true;
      } else {
        ct_error = parsed_ct.error().message;
      }
    }
    if (!ct_error.empty()) std::fprintf(stderr, "adit profile: %s\n", ct_error.c_str());
  }
  const SamplePercentiles ctp = have_ct ? ct_result.percentiles() : SamplePercentiles{};

  std::vector<std::string> pngs, plot_errors;
  write_plots(dir, rows, jitter_us, have_ct ? &ct_result : nullptr, pngs, plot_errors);
  for (const std::string& e : plot_errors) std::fprintf(stderr, "adit profile: %s\n", e.c_str());

  // profile.json
  Json j;
  j["duration_s"] = measured_s;
  j["requested_duration_s"] = run_s;
  j["interrupted"] = interrupted;
  j["resolution_m"] = member_or_null(s, "resolution_m");
  j["period_ms"] = member_or_null(s, "period_ms");
  j["deadline_ms"] = member_or_null(s, "deadline_ms");
  for (const char* k : {"frames", "completed", "misses", "drops", "bad", "heap_allocs_after_start",
                        "realtime", "memory_locked", "events_lost", "misses_by_stage", "overruns"}) {
    j[k] = member_or_null(s, k);
  }
  Json latency = Json::object();
  for (int i = 0; i <= kStageRows; ++i) latency[row_name(i)] = pct_json(lat[i]);
  // The explorer runs off the frame path: the run summary's histogram figures.
  if (const JsonValue* summary_latency = s.find("latency_ms")) {
    if (const JsonValue* e = summary_latency->find(kExploreStage.name)) latency[kExploreStage.name] = as_json(*e);
  }
  j["latency_ms"] = latency;
  j["latency_source"] = "trace.csv, good frames (completed or miss), nearest-rank percentiles";
  j["jitter_us"] = pct_json(jit);
  j["jitter_us_after_first_frame"] = pct_json(jit_steady);
  j["summary_latency_ms"] = member_or_null(s, "latency_ms");
  j["summary_jitter_us"] = member_or_null(s, "jitter_us");
  j["threads"] = member_or_null(s, "threads");
  j["release_cpu_steal_ms"] = steal_ms;
  j["release_cpu_steal_note"] = "steal time of cpu " + std::to_string(kReleaseCpu) +
                                " from /proc/stat over the run: the hypervisor ran something else while it wanted to run";
  j["process"] = member_or_null(s, "process");
  j["process_sampled"] = nullptr;
  if (first_sample.ok && last_sample.ok) {
    Expected<Json> sampled = parse_json_strict(to_json(first_sample, last_sample), "process_sampled");
    if (sampled) j["process_sampled"] = *sampled;
  }
  j["process_sampled_note"] =
      "the child's /proc figures sampled by adit profile: first and last 1-s sample in which adit-release existed";
  if (o.cyclictest) {
    if (have_ct) {
      std::string cmd;
      for (const std::string& a : ct_argv) cmd += (cmd.empty() ? "" : " ") + a;
      j["cyclictest"] = Json{{"command", cmd},
                             {"interval_us", kCyclictestIntervalUs},
                             {"priority", kReleasePriority},
                             {"cpu", kReleaseCpu},
                             {"latency_us", pct_json(ctp)},
                             {"min_us", ct_result.min_us},
                             {"avg_us", ct_result.avg_us},
                             {"overflows", ct_result.overflows},
                             {"note", "adit's jitter is the release thread's wake-up lateness at its 100 ms period; "
                                      "cyclictest ran at a 1 ms interval for enough samples, same core and priority, "
                                      "at the same time"}};
      j["jitter_ratio"] = Json{{"p99", ctp.p99 > 0 ? jit.p99 / ctp.p99 : kNaN},
                               {"p999", ctp.p999 > 0 ? jit.p999 / ctp.p999 : kNaN},
                               {"p99_after_first_frame", ctp.p99 > 0 ? jit_steady.p99 / ctp.p99 : kNaN},
                               {"p999_after_first_frame", ctp.p999 > 0 ? jit_steady.p999 / ctp.p999 : kNaN},
                               {"definition", "adit jitter_us / cyclictest latency_us"}};
    } else {
      j["cyclictest"] = Json{{"error", ct_error}};
    }
  }
  j["files"] = pngs;
  if (Status written = write_file_atomic(dir + "/profile.json", json_text(j, 2) + "\n"); !written) {
    std::fprintf(stderr, "adit profile: %s\n", written.error().message.c_str());
    return 1;
  }

  // The short table.
  std::printf("%-10s %10s %10s %10s %10s\n", "ms", "p50", "p99", "p99.9", "max");
  for (int i = 0; i <= kStageRows; ++i) {
    std::printf("%-10s %10.3f %10.3f %10.3f %10.3f\n", row_name(i), lat[i].p50, lat[i].p99,
                lat[i].p999, lat[i].max);
  }
  std::printf("%-10s %10.1f %10.1f %10.1f %10.1f   (us, %llu wake-ups at 10 Hz)\n", "jitter", jit.p50, jit.p99,
              jit.p999, jit.max, static_cast<unsigned long long>(jit.count));
  if (have_ct) {
    std::printf("%-10s %10.1f %10.1f %10.1f %10.1f   (us, %llu wake-ups at 1 kHz)\n", "cyclictest", ctp.p50,
                ctp.p99, ctp.p999, ctp.max, static_cast<unsigned long long>(ctp.count));
    std::printf("jitter ratio adit/cyclictest: p99 %.2f  p99.9 %.2f  (after the first frame: p99 %.2f  p99.9 %.2f)\n",
                ctp.p99 > 0 ? jit.p99 / ctp.p99 : kNaN, ctp.p999 > 0 ? jit.p999 / ctp.p999 : kNaN,
                ctp.p99 > 0 ? jit_steady.p99 / ctp.p99 : kNaN, ctp.p999 > 0 ? jit_steady.p999 / ctp.p999 : kNaN);
  }
  std::printf("frames %.0f  completed %.0f  misses %.0f  drops %.0f  bad %.0f  heap allocs after start %.0f\n",
              s.number_at("frames"), s.number_at("completed"), s.number_at("misses"), s.number_at("drops"),
              s.number_at("bad"), s.number_at("heap_allocs_after_start"));
  if (const JsonValue* p = s.find("process")) {
    std::printf("RSS %.0f -> %.0f kB  page faults after start: minor %.0f major %.0f\n", p->number_at("rss_kb_start"),
                p->number_at("rss_kb_end"), p->number_at("minor_faults_after_start"),
                p->number_at("major_faults_after_start"));
  }
  if (first_sample.ok && last_sample.ok) {
    std::printf("thread          cpu s   vol cs  invol cs   (sampled over %.0f s)\n",
                static_cast<double>(last_sample.taken_ns - first_sample.taken_ns) * 1e-9);
    for (const ThreadStats& t : last_sample.threads) {
      if (t.name.rfind("adit-", 0) != 0) continue;
      const ThreadStats* b = nullptr;
      for (const ThreadStats& x : first_sample.threads) {
        if (x.tid == t.tid) b = &x;
      }
      if (b == nullptr) continue;
      std::printf("%-15s %6.2f %8llu %9llu\n", t.name.c_str(), t.cpu_s - b->cpu_s,
                  static_cast<unsigned long long>(t.voluntary_ctxt_switches - b->voluntary_ctxt_switches),
                  static_cast<unsigned long long>(t.involuntary_ctxt_switches - b->involuntary_ctxt_switches));
    }
  }
  std::printf("cpu %d steal time during the run: %.0f ms\n", kReleaseCpu, steal_ms);
  std::printf("report: %s\n", dir.c_str());
  return plot_errors.empty() && (!o.cyclictest || have_ct) ? 0 : 1;
}

}  // namespace adit::cli
