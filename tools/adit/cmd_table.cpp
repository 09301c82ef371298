// adit table: the paper's exploration table from fast-mode runs (issue 5): each world with
// seeds 1..N in simulated time (run_fast, in process), exploration time Avg/Std/Max/Min
// plus distance, average speed, collisions, explored fraction and returned-home count,
// beside the paper's figures; with --explorers, each explorer on each world, and the
// explorers side by side (issue 16); with --maps DIR, every map file of a folder as a
// world. Exit 0 when every run ran, 1 when interrupted, 2 on bad usage or a run error.
#include <dirent.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/printable.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/closed_loop.h"
#include "tools/adit/commands.h"
#include "tools/adit/pipeline_config_file.h"
#include "tools/adit/world_names.h"
#include "tools/sim/sim_world.h"

namespace adit::cli {
namespace {

std::atomic<int> g_table_signal{0};
extern "C" void on_table_signal(int signo) { g_table_signal.store(signo); }

void print_help(std::FILE* out) {
  std::fputs(
      "usage: adit table [--seeds N] [--worlds subt,office,forest] [--maps DIR] [--cell-size M]\n"
      "                  [--explorers adit,frontier] [--markdown PATH] [--resolution R]\n"
      "                  [--max-time S] [--jobs J] [--pictures DIR] [--config FILE]\n"
      "  Runs each world with seeds 1..N in fast mode (simulated time) and prints the\n"
      "  paper's exploration table beside the paper's figures.\n"
      "  --seeds N        seeds per world, 1..100 (default 5); a map file's seed turns its\n"
    "                   start heading (S - 1) * 137.5 degrees\n"
      "  --worlds LIST    comma-separated world names (default subt,office,forest; with\n"
      "                   --maps and no --worlds: the maps only)\n"
      "  --maps DIR       every map_server .yaml/.yml and Moving AI .map in DIR (sorted by\n"
      "                   name) as a world, after the --worlds\n"
      "  --cell-size M    cell edge of a Moving AI .map in metres, 0.01..10 (default 0.1)\n"
      "  --explorers LIST adit (the default), frontier (nearest-frontier baseline, Yamauchi\n"
      "                   1997) or both, comma-separated: each flies every world and seed;\n"
      "                   with two, a side-by-side table follows\n"
      "  --markdown PATH  also write the table as Markdown to PATH\n"
      "  --resolution R   frame voxel edge in metres, 0.05..0.2 (default 0.1)\n"
      "  --max-time S     simulated time limit per run, seconds (default 900)\n"
      "  --jobs J         runs in parallel, 1..2 (default 1)\n"
      "  --pictures DIR   also write DIR/<world>_<seed>.png for every run (the baseline's:\n"
      "                   DIR/<world>_frontier_<seed>.png; a map file's world is its file name)\n"
      "  --config FILE    pipeline config for every run, over the closed loop's defaults (the\n"
      "                   keys of adit run --print-config; checked before any run)\n"
      "  Worlds: small, subt, office, forest, or a map file (.yaml, .map). A map on which the\n"
      "  vehicle cannot fly from its start is refused before any run (exit 2).\n"
      "  SIGINT/SIGTERM: the runs in flight stop, the table of the runs done is printed and\n"
      "  written (marked interrupted).\n"
      "Exit codes: 0 every run done; 1 interrupted (the table holds the runs done); 2 bad\n"
      "options (checked before any run: worlds and maps, --markdown, --pictures), a run's error, or\n"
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

bool has_suffix(const std::string& s, const char* suffix) {
  const std::string t(suffix);
  return s.size() > t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

// The map files of a folder, sorted by name; an error naming the folder when it cannot be
// read or holds none.
Expected<std::vector<std::string>> map_files_in(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) {
    return make_error("--maps '" + printable(dir) + "': cannot read the folder: " + std::strerror(errno));
  }
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.empty() || name[0] == '.') continue;
    if (has_suffix(name, ".yaml") || has_suffix(name, ".yml") || has_suffix(name, ".map")) names.push_back(name);
  }
  ::closedir(d);
  if (names.empty()) {
    return make_error("--maps '" + printable(dir) + "': no map file in it (map_server .yaml/.yml, Moving AI .map)");
  }
  std::sort(names.begin(), names.end());
  const std::string prefix = dir.back() == '/' ? dir : dir + "/";
  for (std::string& n : names) n = prefix + n;
  return names;
}

// How a world is named in the table and in picture file names: a map file by its file name.
std::string world_label(const std::string& world) {
  const std::size_t slash = world.find_last_of('/');
  return slash == std::string::npos ? world : world.substr(slash + 1);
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
  bool worlds_given = false;
  std::string maps_dir;
  double cell_size = 0.1;
  std::vector<ExplorerKind> explorers = {ExplorerKind::kAdit};
  std::string config_path;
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
      worlds_given = true;
      if (worlds.empty()) {
        std::fprintf(stderr, "adit table: --worlds '%s' names no world\n", v->c_str());
        return 2;
      }
    } else if (args.is("--maps")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      if (v->empty()) return std::fprintf(stderr, "adit table: --maps needs a folder\n"), 2;
      maps_dir = *v;
    } else if (args.is("--cell-size")) {
      auto v = args.double_value(0.01, 10.0);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      cell_size = *v;
    } else if (args.is("--explorers")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      explorers.clear();
      for (const std::string& name : split(*v)) {
        ExplorerKind kind = ExplorerKind::kAdit;
        if (!explorer_kind_from_name(name, kind)) {
          std::fprintf(stderr, "adit table: --explorers: '%s' is not an explorer (adit, frontier)\n",
                       printable(name).c_str());
          return 2;
        }
        if (std::find(explorers.begin(), explorers.end(), kind) == explorers.end()) explorers.push_back(kind);
      }
      if (explorers.empty()) {
        std::fprintf(stderr, "adit table: --explorers '%s' names no explorer (adit, frontier)\n",
                     printable(*v).c_str());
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
    } else if (args.is("--config")) {
      auto v = args.string_value();
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      config_path = *v;
    } else if (args.is("--jobs")) {
      auto v = args.uint_value(1, 2);
      if (!v) return std::fprintf(stderr, "%s\n", v.error().message.c_str()), 2;
      jobs = *v;
    } else {
      std::fprintf(stderr, "%s\n", args.unknown().message.c_str());
      return 2;
    }
  }
  // Every option checked before spending minutes on the runs: the worlds and maps (each map
  // loaded and its start checked for the vehicle's disc), the markdown path (probed with a
  // temporary file; the old probe left an empty file behind) and the pictures folder.
  if (!maps_dir.empty()) {
    Expected<std::vector<std::string>> maps = map_files_in(maps_dir);
    if (!maps) return std::fprintf(stderr, "adit table: %s\n", maps.error().message.c_str()), 2;
    if (!worlds_given) worlds.clear();
    worlds.insert(worlds.end(), maps->begin(), maps->end());
  }
  // Every run's pipeline: the closed loop's defaults, the config file over them.
  PipelineConfig base = closed_loop_pipeline_config();
  if (!config_path.empty()) {
    if (Status loaded = load_pipeline_config(config_path, base); !loaded) {
      std::fprintf(stderr, "adit table: %s\n", loaded.error().message.c_str());
      return 2;
    }
  }
  {
    PipelineConfig pipeline = base;
    pipeline.resolution_m = resolution;
    if (Status valid = pipeline.validate(); !valid) {
      std::fprintf(stderr, "adit table: %s\n", valid.error().message.c_str());
      return 2;
    }
    for (const std::string& w : worlds) {
      if (Status ok = check_world(w, "--worlds"); !ok) {
        std::fprintf(stderr, "adit table: %s\n", ok.error().message.c_str());
        return 2;
      }
      if (sim::world_config_from_name(w, 1).kind != sim::WorldKind::kFile) continue;
      if (Status ok = check_world_flyable(w, cell_size, pipeline); !ok) {
        std::fprintf(stderr, "adit table: %s\n", ok.error().message.c_str());
        return 2;
      }
    }
  }
  if (!markdown.empty()) {
    if (Status ok = check_output_path(markdown, "--markdown"); !ok) {
      std::fprintf(stderr, "adit table: %s\n", ok.error().message.c_str());
      return 2;
    }
  }
  if (!pictures.empty()) {
    if (Status ok = check_output_path(pictures + "/" + world_label(worlds.front()) + "_1.png", "--pictures"); !ok) {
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
    ExplorerKind explorer = ExplorerKind::kAdit;
    uint64_t seed = 0;
    bool ok = false;
    bool interrupted = false;
    std::string error;
    ClosedLoopResult result;
  };
  std::vector<Job> all;
  for (const std::string& w : worlds) {
    for (ExplorerKind e : explorers) {
      for (uint64_t s = 1; s <= seeds; ++s) all.push_back(Job{w, e, s, false, false, "", {}});
    }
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
      o.movingai_cell_m = cell_size;
      o.pipeline = base;
      o.pipeline.explorer_kind = j.explorer;
      const std::string label = world_label(j.world);
      const std::string tag = j.explorer == ExplorerKind::kAdit ? "" : std::string("_") + explorer_kind_name(j.explorer);
      if (!pictures.empty()) o.picture = pictures + "/" + label + tag + "_" + std::to_string(j.seed) + ".png";
      Expected<ClosedLoopResult> r = run_fast(o);
      if (!r) {
        j.error = r.error().message;
        std::fprintf(stderr, "table: %s seed %llu: %s: error: %s\n", label.c_str(),
                     static_cast<unsigned long long>(j.seed), explorer_kind_name(j.explorer), j.error.c_str());
        continue;
      }
      if (r->interrupted) {
        j.interrupted = true;  // cut short: not a result for the table
        continue;
      }
      j.ok = true;
      j.result = *r;
      std::fprintf(stderr,
                   "table: %s seed %llu: %s, %.1f s%s, %.0f m, %.2f m/s, %llu collisions, explored "
                   "%.3f, home %s, %u dead ends\n",
                   label.c_str(), static_cast<unsigned long long>(j.seed), explorer_kind_name(j.explorer),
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

  // Per world and explorer: the paper's columns.
  struct Row {
    std::size_t runs = 0;
    Stats time, dist, speed, expl;
    uint64_t collisions = 0;
    int home = 0;
  };
  auto row_of = [&all](const std::string& w, ExplorerKind e) {
    std::vector<double> time, dist, speed, expl;
    Row r;
    for (const Job& j : all) {
      if (j.world != w || j.explorer != e || !j.ok) continue;
      time.push_back(j.result.exploration_time_s);  // a run cut by the limit: the limit
      dist.push_back(j.result.distance_m);
      speed.push_back(j.result.avg_speed_mps);
      expl.push_back(j.result.explored_fraction);
      r.collisions += j.result.collisions;
      r.home += j.result.returned_home ? 1 : 0;
    }
    r.runs = time.size();
    r.time = stats_of(time);
    r.dist = stats_of(dist);
    r.speed = stats_of(speed);
    r.expl = stats_of(expl);
    return r;
  };
  std::ostringstream md;
  md << "| world | explorer | runs | time avg (s) | std | max | min | distance avg (m) | speed avg (m/s) "
        "| collisions | explored min | explored avg | returned home | paper |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char line[768];
  std::printf("%-18s %-8s %4s %9s %7s %8s %8s %9s %7s %5s %8s %8s %5s  %s\n", "world", "explorer", "runs",
              "time avg", "std", "max", "min", "dist avg", "speed", "coll", "expl min",
              "expl avg", "home", "paper");
  for (const std::string& w : worlds) {
    const std::string label = world_label(w);
    for (ExplorerKind e : explorers) {
      const Row r = row_of(w, e);
      const char* paper = e == ExplorerKind::kAdit ? paper_figure(w) : "-";
      std::printf("%-18s %-8s %4zu %9.2f %7.2f %8.2f %8.2f %9.1f %7.2f %5llu %8.3f %8.3f %2d/%-2zu  %s\n",
                  label.c_str(), explorer_kind_name(e), r.runs, r.time.avg, r.time.std, r.time.max,
                  r.time.min, r.dist.avg, r.speed.avg, static_cast<unsigned long long>(r.collisions),
                  r.expl.min, r.expl.avg, r.home, r.runs, paper);
      std::snprintf(line, sizeof line,
                    "| %s | %s | %zu | %.2f | %.2f | %.2f | %.2f | %.1f | %.2f | %llu | %.3f | %.3f | "
                    "%d/%zu | %s |\n",
                    label.c_str(), explorer_kind_name(e), r.runs, r.time.avg, r.time.std, r.time.max,
                    r.time.min, r.dist.avg, r.speed.avg, static_cast<unsigned long long>(r.collisions),
                    r.expl.min, r.expl.avg, r.home, r.runs, paper);
      md << line;
    }
  }
  // Two explorers or more: side by side per world (averages over the seeds), the first
  // explorer's time over each other's, and the times summed over all worlds.
  if (explorers.size() > 1) {
    std::ostringstream head;
    std::ostringstream rule;
    head << "| world |";
    rule << "|---|";
    for (ExplorerKind e : explorers) {
      const char* n = explorer_kind_name(e);
      head << ' ' << n << " time (s) | " << n << " dist (m) | " << n << " speed | " << n << " explored | "
           << n << " coll | " << n << " home |";
      rule << "---|---|---|---|---|---|";
    }
    for (std::size_t k = 1; k < explorers.size(); ++k) {
      head << " time " << explorer_kind_name(explorers[0]) << " / " << explorer_kind_name(explorers[k]) << " |";
      rule << "---|";
    }
    std::ostringstream side;
    side << "\n" << head.str() << "\n" << rule.str() << "\n";
    std::vector<double> total(explorers.size(), 0.0);
    for (const std::string& w : worlds) {
      side << "| " << world_label(w) << " |";
      std::vector<double> avg;
      for (std::size_t k = 0; k < explorers.size(); ++k) {
        const Row r = row_of(w, explorers[k]);
        std::snprintf(line, sizeof line, " %.1f | %.0f | %.2f | %.3f | %llu | %d/%zu |", r.time.avg, r.dist.avg,
                      r.speed.avg, r.expl.avg, static_cast<unsigned long long>(r.collisions), r.home, r.runs);
        side << line;
        avg.push_back(r.time.avg);
        total[k] += r.time.avg;
      }
      for (std::size_t k = 1; k < explorers.size(); ++k) {
        std::snprintf(line, sizeof line, " %.2f |", avg[k] > 0.0 ? avg[0] / avg[k] : 0.0);
        side << line;
      }
      side << "\n";
    }
    side << "| all (time summed) |";
    for (double t : total) {
      std::snprintf(line, sizeof line, " %.1f | | | | | |", t);
      side << line;
    }
    for (std::size_t k = 1; k < explorers.size(); ++k) {
      std::snprintf(line, sizeof line, " %.2f |", total[k] > 0.0 ? total[0] / total[k] : 0.0);
      side << line;
    }
    side << "\n";
    std::fputs(side.str().c_str(), stdout);
    md << side.str();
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
