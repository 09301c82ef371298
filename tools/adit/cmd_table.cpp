// adit table: the paper's exploration table from fast-mode runs (issue 5): each world with
// seeds 1..N in simulated time (run_fast, in process), exploration time Avg/Std/Max/Min
// plus distance, average speed, collisions, explored fraction and returned-home count,
// beside the paper's figures. Exit 0 when every run ran, 1 when interrupted, 2 on bad usage
// or a run error.
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "platform/atomic_file.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/closed_loop.h"
#include "tools/adit/commands.h"
#include "tools/adit/world_names.h"

namespace adit::cli {
namespace {

std::atomic<int> g_table_signal{0};
extern "C" void on_table_signal(int signo) { g_table_signal.store(signo); }

void print_help(std::FILE* out) {
  std::fputs(
      "usage: adit table [--seeds N] [--worlds subt,office,forest] [--markdown PATH]\n"
      "                  [--resolution R] [--max-time S] [--jobs J]\n"
      "  Runs each world with seeds 1..N in fast mode (simulated time) and prints the\n"
      "  paper's exploration table beside the paper's figures.\n"
      "  --seeds N        seeds per world, 1..100 (default 5)\n"
      "  --worlds LIST    comma-separated world names (default subt,office,forest)\n"
      "  --markdown PATH  also write the table as Markdown to PATH\n"
      "  --resolution R   frame voxel edge in metres, 0.05..0.2 (default 0.1)\n"
      "  --max-time S     simulated time limit per run, seconds (default 900)\n"
      "  --jobs J         runs in parallel, 1..2 (default 1)\n"
      "  --pictures DIR   also write DIR/<world>_<seed>.png for every run\n"
      "  Worlds: small, subt, office, forest, or a map file (.yaml, .map).\n"
      "  SIGINT/SIGTERM: the runs in flight stop, the table of the runs done is printed and\n"
      "  written (marked interrupted).\n"
      "Exit codes: 0 every run done; 1 interrupted (the table holds the runs done); 2 bad\n"
      "options (checked before any run: worlds, --markdown, --pictures), a run's error, or\n"
      "--markdown could not be written.\n",
      out);
}

// The paper's simulation results (exploration time, seconds; subt: 864 m in 443 s).
const char* paper_figure(const std::string& world) {
  if (world == "office") return "40.89 s avg";
  if (world == "forest") return "42.19 s avg";
  if (world == "subt") return "226.00 s avg; 864 m in 443 s (1.95 m/s) long run";
  return "-";
}

struct Stats {
  double avg = 0.0, std = 0.0, max = 0.0, min = 0.0;
};

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (double x : v) s.avg += x;
  s.avg /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.avg) * (x - s.avg);
  s.std = v.size() > 1 ? std::sqrt(s.std / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int table_main(int argc, char** argv) {
  ArgReader args("adit table", argc, argv);
  uint64_t seeds = 5;
  std::vector<std::string> worlds = {"subt", "office", "forest"};
  std::string markdown;
  double resolution = 0.1;
  double max_time = 900.0;
  uint64_t jobs = 1;
  std::string pictures;
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      print_help(stdout);
      return 0;
    } else if (args.is("--seeds")) {
      auto v = args.uint_value(1, 100);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      seeds = *v;
    } else if (args.is("--worlds")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      worlds = split(*v);
      if (worlds.empty()) {
        std::fprintf(stderr, "adit table: --worlds '%s' names no world\n", v->c_str());
        return 2;
      }
    } else if (args.is("--markdown")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      markdown = *v;
    } else if (args.is("--resolution")) {
      auto v = args.double_value(0.05, 0.2);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      resolution = *v;
    } else if (args.is("--max-time")) {
      auto v = args.double_value(1.0, 100000.0);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      max_time = *v;
    } else if (args.is("--pictures")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      pictures = *v;
    } else if (args.is("--jobs")) {
      auto v = args.uint_value(1, 2);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      jobs = *v;
    } else {
      std::fprintf(stderr, "%s\n", args.unknown().message.c_str());
      return 2;
    }
  }
  // Every option checked before spending minutes on the runs: the worlds, the markdown
  // path (probed with a temporary file; the old probe left an empty file behind) and the
  // pictures folder.
  for (const std::string& w : worlds) {
    if (Status ok = check_world(w, "--worlds"); !ok) {
      std::fprintf(stderr, "adit table: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
  if (!markdown.empty()) {
    if (Status ok = check_output_path(markdown, "--markdown"); !ok) {
      std::fprintf(stderr, "adit table: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
  if (!pictures.empty()) {
    if (Status ok = check_output_path(pictures + "/" + worlds.front() + "_1.png", "--pictures"); !ok) {
      std::fprintf(stderr, "adit table: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
  // SIGINT/SIGTERM: the runs in flight stop after their current frame, no new run starts,
  // and the table of the runs done so far is printed and written, marked interrupted.
  struct sigaction action {};
  action.sa_handler = on_table_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  struct Job {
    std::string world;
    uint64_t seed = 0;
    bool ok = false;
    bool interrupted = false;
    std::string error;
    ClosedLoopResult result;
  };
  std::vector<Job> all;
  for (const std::string& w : worlds) {
    for (uint64_t s = 1; s <= seeds; ++s) all.push_back(Job{w, s, false, false, "", {}});
  }
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i = next.fetch_add(1); i < all.size() && g_table_signal.load() == 0; i = next.fetch_add(1)) {
      Job& j = all[i];
      FastRunOptions o;
      o.stop = &g_table_signal;
      o.world = j.world;
      o.seed = j.seed;
      o.resolution_m = resolution;
      o.max_time_s = max_time;
      if (!pictures.empty()) o.picture = pictures + "/" + j.world + "_" + std::to_string(j.seed) + ".png";
      Expected<ClosedLoopResult> r = run_fast(o);
      if (!r) {
        j.error = r.error().message;
        std::fprintf(stderr, "table: %s seed %llu: error: %s\n", j.world.c_str(),
                     static_cast<unsigned long long>(j.seed), j.error.c_str());
        continue;
      }
      if (r->interrupted) {
        j.interrupted = true;  // cut short: not a result for the table
        continue;
      }
      j.ok = true;
      j.result = *r;
      std::fprintf(stderr,
                   "table: %s seed %llu: %.1f s%s, %.0f m, %.2f m/s, %llu collisions, explored "
                   "%.3f, home %s, %u dead ends\n",
                   j.world.c_str(), static_cast<unsigned long long>(j.seed),
                   r->exploration_time_s, r->finished ? "" : " (time limit)", r->distance_m,
                   r->avg_speed_mps, static_cast<unsigned long long>(r->collisions),
                   r->explored_fraction, r->returned_home ? "yes" : "no", r->dead_ends);
    }
  };
  std::vector<std::thread> threads;
  for (uint64_t i = 1; i < jobs; ++i) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  const bool interrupted = g_table_signal.load() != 0;
  bool failed = false;
  std::size_t done = 0;
  for (const Job& j : all) {
    failed = failed || (!j.ok && !j.error.empty());
    done += j.ok ? 1 : 0;
  }
  if (failed) return 2;
  if (interrupted) {
    std::fprintf(stderr, "adit table: interrupted (signal %d): %zu of %zu runs done; the table holds those\n",
                 g_table_signal.load(), done, all.size());
  }

  std::ostringstream md;
  md << "| world | runs | time avg (s) | std | max | min | distance avg (m) | speed avg (m/s) "
        "| collisions | explored min | explored avg | returned home | paper |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  std::printf("%-8s %4s %9s %7s %8s %8s %9s %7s %5s %8s %8s %5s  %s\n", "world", "runs",
              "time avg", "std", "max", "min", "dist avg", "speed", "coll", "expl min",
              "expl avg", "home", "paper");
  for (const std::string& w : worlds) {
    std::vector<double> time, dist, speed, expl;
    uint64_t collisions = 0;
    int home = 0;
    for (const Job& j : all) {
      if (j.world != w || !j.ok) continue;
      time.push_back(j.result.exploration_time_s);
      dist.push_back(j.result.distance_m);
      speed.push_back(j.result.avg_speed_mps);
      expl.push_back(j.result.explored_fraction);
      collisions += j.result.collisions;
      home += j.result.returned_home ? 1 : 0;
    }
    const Stats t = stats_of(time);
    const Stats e = stats_of(expl);
    std::printf("%-8s %4zu %9.2f %7.2f %8.2f %8.2f %9.1f %7.2f %5llu %8.3f %8.3f %2d/%-2zu  %s\n",
                w.c_str(), time.size(), t.avg, t.std, t.max, t.min, stats_of(dist).avg,
                stats_of(speed).avg, static_cast<unsigned long long>(collisions), e.min, e.avg,
                home, time.size(), paper_figure(w));
    std::snprintf(line, sizeof line,
                  "| %s | %zu | %.2f | %.2f | %.2f | %.2f | %.1f | %.2f | %llu | %.3f | %.3f | "
                  "%d/%zu | %s |\n",
                  w.c_str(), time.size(), t.avg, t.std, t.max, t.min, stats_of(dist).avg,
                  stats_of(speed).avg, static_cast<unsigned long long>(collisions), e.min, e.avg,
                  home, time.size(), paper_figure(w));
    md << line;
  }
  if (!markdown.empty()) {
    std::ostringstream doc;
    doc << "# Exploration (adit table, fast mode, seeds 1.." << seeds << ", resolution " << resolution << " m)\n\n";
    if (interrupted) doc << "Interrupted: " << done << " of " << all.size() << " runs done.\n\n";
    doc << md.str();
    if (Status written = write_file_atomic(markdown, doc.str()); !written) {
      std::fprintf(stderr, "adit table: --markdown: %s\n", written.error().message.c_str());
      return 2;
    }
    std::printf("markdown: %s\n", markdown.c_str());
  }
  if (interrupted) return 1;
  return 0;
}

}  // namespace adit::cli
