// adit plan-bench MAP SCEN: adit's A* on a Moving AI benchmark (.map + .scen or
// .3dmap + .3dscen), checked against the published optimal lengths. Moving AI cells are
// unit cubes, so the grid is planned at resolution 1 m: ESDF values and radii are in cells.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "memory/grid.h"
#include "memory/path.h"
#include "platform/json_io.h"
#include "platform/movingai.h"
#include "stages/astar.h"
#include "stages/esdt.h"
#include "tools/adit/commands.h"

namespace adit::cli {
namespace {

void usage(std::FILE* out) {
  std::fputs(
      "usage: adit plan-bench MAP SCEN [options]\n"
      "  MAP   Moving AI map: .map (2D, 8-connected) or .3dmap (3D, 26-connected)\n"
      "  SCEN  its scenarios: .scen or .3dscen\n"
      "options:\n"
      "  --epsilon E        Pohl's dynamic-weighting epsilon (default 0)\n"
      "  --weight W         obstacle-cost weight of f_dist (default 0; > 0 needs the ESDF)\n"
      "  --radius R         robot radius in cells (default 0: traversable = free)\n"
      "  --clearance-ref C  f_dist reference clearance in cells (default 1)\n"
      "  --limit N          only the first N scenarios\n"
      "  --sample N         N scenarios evenly spaced over the (limited) set\n"
      "  --help             this text\n"
      "Prints one JSON line: scenarios, optimal (|length - published| <= one unit in the last\n"
      "printed digit + 1e-6), max_abs_error, median_us, p99_us, max_us, failures.\n"
      "Exit codes: 0 every scenario optimal; 1 some scenario not optimal (the planner's\n"
      "failure); 2 bad options or input (unreadable or malformed MAP or SCEN, a start or goal\n"
      "outside the map or in a wall).\n",
      out);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "adit plan-bench: %s\n", message.c_str());
  return 2;
}

bool parse_double(const char* text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parse_count(const char* text, long* out) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 1) return false;
  *out = v;
  return true;
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double t = rank - static_cast<double>(lo);
  return v[lo] * (1.0 - t) + v[hi] * t;
}


}  // namespace

int plan_bench_main(int argc, char** argv) {
  std::vector<std::string> positional;
  double epsilon = 0.0;
  double weight = 0.0;
  double radius = 0.0;
  double clearance_ref = 1.0;
  long limit = 0;
  long sample = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(stdout);
      return 0;
    }
    if (arg.rfind("--", 0) == 0) {
      if (i + 1 >= argc) return fail("option " + arg + " needs a value");
      const char* value = argv[++i];
      bool ok = false;
      if (arg == "--epsilon") {
        ok = parse_double(value, &epsilon) && epsilon >= 0.0;
      } else if (arg == "--weight") {
        ok = parse_double(value, &weight) && weight >= 0.0;
      } else if (arg == "--radius") {
        ok = parse_double(value, &radius) && radius >= 0.0;
      } else if (arg == "--clearance-ref") {
        ok = parse_double(value, &clearance_ref) && clearance_ref > 0.0;
      } else if (arg == "--limit") {
        ok = parse_count(value, &limit);
      } else if (arg == "--sample") {
        ok = parse_count(value, &sample);
      } else {
        return fail("unknown option " + arg + " (see --help)");
      }
      if (!ok) return fail("option " + arg + ": bad value '" + value + "'");
      continue;
    }
    positional.push_back(arg);
  }
  if (positional.size() != 2) {
    return fail("expected MAP and SCEN, got " + std::to_string(positional.size()) +
                " positional arguments (see --help)");
  }
  const std::string& map_path = positional[0];
  const std::string& scen_path = positional[1];

  Expected<MovingAiMap> map = ends_with(map_path, ".3dmap") ? load_movingai_3dmap(map_path)
                              : ends_with(map_path, ".map")
                                  ? load_movingai_map(map_path)
                                  : Expected<MovingAiMap>(make_error(
                                        map_path + ": unknown map extension (expected .map or .3dmap)"));
  if (!map) return fail(map.error().message);
  const bool map_3d = ends_with(map_path, ".3dmap");
  if (map_3d != ends_with(scen_path, ".3dscen")) {
    return fail(scen_path + ": a " + (map_3d ? ".3dmap needs a .3dscen" : ".map needs a .scen") +
                " scenario file");
  }
  Expected<std::vector<MovingAiScenario>> all = load_movingai_scenarios(scen_path, map->shape);
  if (!all) return fail(all.error().message);

  std::vector<MovingAiScenario> scenarios = *all;
  // A start or goal in a wall is bad input (exit 2), not a path the planner failed to find.
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (const auto& [cell, which] : {std::pair<Index3, const char*>{scenarios[i].start, "start"},
                                      {scenarios[i].goal, "goal"}}) {
      if (map->occupancy[map->shape.index(cell)] != 0) {
        return fail(scen_path + ": scenario " + std::to_string(i) + ": " + which + " (" + std::to_string(cell.x) +
                    ", " + std::to_string(cell.y) + ", " + std::to_string(cell.z) + ") is blocked in " + map_path);
      }
    }
  }
  if (limit > 0 && static_cast<std::size_t>(limit) < scenarios.size()) {
    scenarios.resize(static_cast<std::size_t>(limit));
  }
  if (sample > 0 && static_cast<std::size_t>(sample) < scenarios.size()) {
    std::vector<MovingAiScenario> picked;
    const std::size_t total = scenarios.size();
    const std::size_t n = static_cast<std::size_t>(sample);
    for (std::size_t i = 0; i < n; ++i) picked.push_back(scenarios[i * total / n]);
    scenarios.swap(picked);
  }

  // The A* input: for radius 0 and weight 0 only free/blocked matters, so +1 / -1 stands in
  // for the ESDF. Otherwise the real signed EDT (metres = cells at resolution 1).
  const GridShape shape = map->shape;
  Grid<float> esdf(shape);
  if (radius == 0.0 && weight == 0.0) {
    for (std::size_t i = 0; i < esdf.size(); ++i) esdf[i] = map->occupancy[i] != 0 ? -1.0f : 1.0f;
  } else {
    Expected<EsdtStage> esdt = EsdtStage::create(EsdtConfig{shape});
    if (!esdt) return fail("ESDT: " + esdt.error().message);
    Grid<uint8_t> occupied(shape);
    for (std::size_t i = 0; i < occupied.size(); ++i) occupied[i] = map->occupancy[i] != 0 ? 1 : 0;
    const EsdtStatus st = esdt->step(occupied.view(), 1.0, esdf.view());
    if (st != EsdtStatus::kOk) {
      return fail("ESDT stage failed with status " + std::to_string(static_cast<int>(st)) +
                  " (needed for --radius > 0 or --weight > 0)");
    }
  }

  AstarConfig config;
  config.max_shape = shape;
  config.robot_radius_m = radius;
  config.epsilon = epsilon;
  config.obstacle_weight = weight;
  config.clearance_ref_m = clearance_ref;
  config.goal_search_radius_m = 0.0;  // benchmark goals are free; never move them
  config.prefault = false;            // only the searched region of a huge map gets touched
  Expected<AstarStage> stage = AstarStage::create(config);
  if (!stage) return fail(stage.error().message);

  std::vector<Index3> path_storage(std::size_t{1} << 16);
  std::vector<double> times_us;
  times_us.reserve(scenarios.size());
  std::size_t optimal = 0;
  std::size_t failures = 0;
  double max_abs_error = 0.0;
  uint64_t expansions = 0;
  int reported = 0;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const MovingAiScenario& sc = scenarios[i];
    AstarResult r;
    double us = 0.0;
    for (;;) {
      PathView path{path_storage.data(), static_cast<uint32_t>(path_storage.size()), 0};
      const auto t0 = std::chrono::steady_clock::now();
      r = stage->plan(esdf.view(), 1.0, sc.start, sc.goal, AstarBudget{}, path);
      const auto t1 = std::chrono::steady_clock::now();
      us = std::chrono::duration<double, std::micro>(t1 - t0).count();
      if (r.status != AstarStatus::kPathTooLong) break;
      path_storage.resize(path_storage.size() * 4);  // rare; time the successful run only
    }
    times_us.push_back(us);
    expansions += r.expansions;
    const bool found = r.status == AstarStatus::kFound;
    const double tolerance = std::pow(10.0, -sc.significant_decimals) + 1e-6;
    const double error = found ? std::fabs(r.length - sc.optimal_length)
                               : std::numeric_limits<double>::infinity();
    if (!found) ++failures;
    if (found) max_abs_error = std::max(max_abs_error, error);
    if (error <= tolerance) {
      ++optimal;
    } else if (reported < 5) {
      ++reported;
      std::fprintf(stderr,
                   "adit plan-bench: scenario %zu (%d,%d,%d)->(%d,%d,%d): %s, length %.8f, "
                   "published %.8f\n",
                   i, sc.start.x, sc.start.y, sc.start.z, sc.goal.x, sc.goal.y, sc.goal.z,
                   astar_status_name(r.status), r.length, sc.optimal_length);
    }
  }
  const double mean_expansions =
      scenarios.empty() ? 0.0 : static_cast<double>(expansions) / static_cast<double>(scenarios.size());
  const Json line{{"map", map_path.substr(map_path.find_last_of('/') + 1)},
                  {"scenarios", scenarios.size()},
                  {"optimal", optimal},
                  {"failures", failures},
                  {"max_abs_error", max_abs_error},
                  {"median_us", percentile(times_us, 0.5)},
                  {"p99_us", percentile(times_us, 0.99)},
                  {"max_us", times_us.empty() ? 0.0 : *std::max_element(times_us.begin(), times_us.end())},
                  {"mean_expansions", mean_expansions},
                  {"epsilon", epsilon},
                  {"weight", weight},
                  {"radius", radius}};
  std::printf("%s\n", json_text(line).c_str());
  return optimal == scenarios.size() ? 0 : 1;
}

}  // namespace adit::cli
