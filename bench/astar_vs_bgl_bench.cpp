// adit's AstarStage against Boost Graph's astar_search on the same Moving AI 2D queries, in
// the same run. Both solve the same problem: 8-connected grid, no corner cutting (a diagonal
// move needs both side cells free, the Moving AI rule), step costs 1 and sqrt(2), octile
// heuristic, stop when the goal is taken off the open list. adit plans with radius 0,
// obstacle weight 0 and epsilon 0 (an exact shortest path), on a +1/-1 stand-in for the ESDF
// as `adit plan-bench` does.
//
// The BGL side gets its fastest ordinary form: the legal moves are precomputed once into a
// compressed_sparse_row_graph (a filtered grid graph would test the corner rule on every
// edge relaxation and only slow BGL down), every property map is a vector allocated once,
// and the early exit is BGL's documented idiom (the visitor throws when the goal is
// examined). astar_search itself initialises its maps over all vertices per query: that is
// the library's interface, and it is timed.
//
// Each iteration plans every sampled query of the map (kQueriesPerMap scenarios evenly spaced
// over the .scen file, so every bucket length is represented). Before timing, both planners
// solve every query once and their lengths are compared: counters length_mismatches (|adit
// - BGL| >= 1e-6 or either found no path) and max_abs_diff, queries, and the mean nodes
// expanded per query, adit_expansions and bgl_expansions (BGL breaks f ties arbitrarily, adit
// by the larger g: on open maps like arena BGL expands about 3 times as many). Counter
// us_per_query is the mean CPU time of one query. Each side makes one untimed pass first, and
// adit's stage is prefaulted as in the pipeline, so neither side is timed on first-touch page
// faults.
//
// Data: $ADIT_SHARED_DATA_DIR/movingai2d/{maps,scen}, else the compiled-in default
// ADIT_DEFAULT_SHARED_DATA_DIR; a missing map skips the benchmark with a message.
//   adit_bench --benchmark_filter='AstarVsBgl'
#include <benchmark/benchmark.h>

#include <boost/graph/astar_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/property_map.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <utility>
#include <vector>

#include "memory/grid.h"
#include "memory/path.h"
#include "platform/movingai.h"
#include "stages/astar.h"

namespace {

constexpr std::size_t kQueriesPerMap = 100;
constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kLengthTolerance = 1e-6;

// The maps of the pair, by benchmark argument: small rooms, a cave-like dungeon, a large
// open game map, random obstacles and a maze (long paths through most of the map).
const char* const kMaps[] = {"arena", "den312d", "brc202d", "random512-10-0", "maze512-4-0"};
constexpr int kMapCount = static_cast<int>(sizeof(kMaps) / sizeof(kMaps[0]));

std::string data_dir() {
  const char* env = std::getenv("ADIT_SHARED_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
#ifdef ADIT_DEFAULT_SHARED_DATA_DIR
  return ADIT_DEFAULT_SHARED_DATA_DIR;
#else
  return "";
#endif
}

bool is_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

struct EdgeProps {
  double weight = 0.0;
};
using CsrGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeProps>;
using Vertex = boost::graph_traits<CsrGraph>::vertex_descriptor;

struct FoundGoal {};  // thrown by the visitor: BGL's early-exit idiom for astar_search

class GoalVisitor : public boost::default_astar_visitor {
 public:
  // examined: counts the vertices taken off the open list (the verification pass only).
  GoalVisitor(Vertex goal, uint32_t* examined) : goal_(goal), examined_(examined) {}
  void examine_vertex(Vertex u, const CsrGraph&) const {
    if (u == goal_) throw FoundGoal{};
    if (examined_ != nullptr) ++*examined_;
  }

 private:
  Vertex goal_;
  uint32_t* examined_;
};

class OctileHeuristic : public boost::astar_heuristic<CsrGraph, double> {
 public:
  OctileHeuristic(int32_t nx, Vertex goal)
      : nx_(static_cast<Vertex>(nx)), gx_(static_cast<int64_t>(goal % nx_)),
        gy_(static_cast<int64_t>(goal / nx_)) {}
  double operator()(Vertex v) const {
    const int64_t dx = std::llabs(static_cast<int64_t>(v % nx_) - gx_);
    const int64_t dy = std::llabs(static_cast<int64_t>(v / nx_) - gy_);
    const int64_t lo = dx < dy ? dx : dy;
    const int64_t hi = dx < dy ? dy : dx;
    return static_cast<double>(lo) * kSqrt2 + static_cast<double>(hi - lo);
  }

 private:
  Vertex nx_;
  int64_t gx_;
  int64_t gy_;
};

// One map: the adit input, the BGL graph and its property maps, the queries, and the lengths
// each planner found (filled once, outside timing).
struct Case {
  std::string error;  // non-empty: skip with this message
  std::string name;
  adit::GridShape shape{};
  std::unique_ptr<adit::Grid<float>> esdf;
  std::vector<adit::MovingAiScenario> queries;
  std::unique_ptr<CsrGraph> graph;
  std::vector<Vertex> pred;
  std::vector<double> dist, cost;
  std::vector<boost::default_color_type> color;
  std::vector<double> adit_length, bgl_length;
  double adit_expansions = 0.0;  // mean AstarResult::expansions per query
  double bgl_expansions = 0.0;   // mean vertices BGL examined (goal excluded) per query
  std::size_t mismatches = 0;
  double max_abs_diff = 0.0;
};

std::unique_ptr<CsrGraph> build_graph(const adit::MovingAiMap& map) {
  const int32_t nx = map.shape.nx, ny = map.shape.ny;
  auto free_at = [&](int32_t x, int32_t y) {
    return x >= 0 && y >= 0 && x < nx && y < ny &&
           map.occupancy[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) +
                         static_cast<std::size_t>(x)] == 0;
  };
  std::vector<std::pair<Vertex, Vertex>> edges;
  std::vector<EdgeProps> props;
  for (int32_t y = 0; y < ny; ++y) {
    for (int32_t x = 0; x < nx; ++x) {
      if (!free_at(x, y)) continue;
      for (int32_t dy = -1; dy <= 1; ++dy) {
        for (int32_t dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !free_at(x + dx, y + dy)) continue;
          const bool diagonal = dx != 0 && dy != 0;
          if (diagonal && (!free_at(x + dx, y) || !free_at(x, y + dy))) continue;  // corner
          const auto v = [nx](int32_t cx, int32_t cy) {
            return static_cast<Vertex>(cy) * static_cast<Vertex>(nx) + static_cast<Vertex>(cx);
          };
          edges.emplace_back(v(x, y), v(x + dx, y + dy));
          props.push_back(EdgeProps{diagonal ? kSqrt2 : 1.0});
        }
      }
    }
  }
  // Edges are generated in source order, as the sorted-edges constructor requires.
  return std::make_unique<CsrGraph>(boost::edges_are_sorted, edges.begin(), edges.end(),
                                    props.begin(), map.shape.voxels());
}

// Plans query q with BGL; returns the length or -1 when the goal was not reached.
double bgl_plan(Case& c, std::size_t q, uint32_t* examined = nullptr) {
  const adit::MovingAiScenario& s = c.queries[q];
  const auto nx = static_cast<Vertex>(c.shape.nx);
  const Vertex start = static_cast<Vertex>(s.start.y) * nx + static_cast<Vertex>(s.start.x);
  const Vertex goal = static_cast<Vertex>(s.goal.y) * nx + static_cast<Vertex>(s.goal.x);
  const auto index = get(boost::vertex_index, *c.graph);
  try {
    boost::astar_search(
        *c.graph, start, OctileHeuristic(c.shape.nx, goal),
        boost::visitor(GoalVisitor(goal, examined))
            .predecessor_map(boost::make_iterator_property_map(c.pred.begin(), index))
            .distance_map(boost::make_iterator_property_map(c.dist.begin(), index))
            .rank_map(boost::make_iterator_property_map(c.cost.begin(), index))
            .color_map(boost::make_iterator_property_map(c.color.begin(), index))
            .weight_map(get(&EdgeProps::weight, *c.graph)));
  } catch (const FoundGoal&) {
    return c.dist[goal];
  }
  return -1.0;
}

double adit_plan(adit::AstarStage& stage, const Case& c, std::size_t q,
                 std::vector<adit::Index3>& storage, uint32_t* expansions = nullptr) {
  adit::PathView path{storage.data(), static_cast<uint32_t>(storage.size()), 0};
  const adit::AstarResult r = stage.plan(c.esdf->view(), 1.0, c.queries[q].start,
                                         c.queries[q].goal, adit::AstarBudget{}, path);
  if (expansions != nullptr) *expansions = r.expansions;
  return r.status == adit::AstarStatus::kFound ? r.length : -1.0;
}

adit::AstarConfig adit_config(adit::GridShape shape) {
  adit::AstarConfig config;
  config.max_shape = shape;
  config.robot_radius_m = 0.0;        // traversable = free
  config.epsilon = 0.0;               // exact shortest path
  config.obstacle_weight = 0.0;
  config.goal_search_radius_m = 0.0;  // benchmark goals are free; never move them
  config.prefault = true;             // as in the pipeline: no first-touch page faults timed
  return config;
}

Case load_case(int which) {
  Case c;
  c.name = kMaps[which];
  const std::string dir = data_dir();
  const std::string map_path = dir + "/movingai2d/maps/" + c.name + ".map";
  const std::string scen_path = dir + "/movingai2d/scen/" + c.name + ".map.scen";
  if (dir.empty() || !is_file(map_path) || !is_file(scen_path)) {
    c.error = "Moving AI data missing (" + map_path + " / .scen): set ADIT_SHARED_DATA_DIR";
    return c;
  }
  adit::Expected<adit::MovingAiMap> map = adit::load_movingai_map(map_path);
  if (!map) {
    c.error = map.error().message;
    return c;
  }
  adit::Expected<std::vector<adit::MovingAiScenario>> all =
      adit::load_movingai_scenarios(scen_path, map->shape);
  if (!all) {
    c.error = all.error().message;
    return c;
  }
  if (all->empty()) {
    c.error = scen_path + ": no scenarios";
    return c;
  }
  c.shape = map->shape;
  const std::size_t n = all->size() < kQueriesPerMap ? all->size() : kQueriesPerMap;
  for (std::size_t i = 0; i < n; ++i) c.queries.push_back((*all)[i * all->size() / n]);
  c.esdf = std::make_unique<adit::Grid<float>>(c.shape);
  for (std::size_t i = 0; i < c.esdf->size(); ++i) {
    (*c.esdf)[i] = map->occupancy[i] != 0 ? -1.0f : 1.0f;
  }
  c.graph = build_graph(*map);
  const std::size_t v = c.shape.voxels();
  c.pred.resize(v);
  c.dist.resize(v);
  c.cost.resize(v);
  c.color.resize(v);

  // Both planners once over every query, outside timing: the lengths must agree.
  adit::Expected<adit::AstarStage> stage = adit::AstarStage::create(adit_config(c.shape));
  if (!stage) {
    c.error = stage.error().message;
    return c;
  }
  std::vector<adit::Index3> storage(v);
  for (std::size_t q = 0; q < c.queries.size(); ++q) {
    uint32_t expansions = 0;
    c.adit_length.push_back(adit_plan(*stage, c, q, storage, &expansions));
    c.adit_expansions += static_cast<double>(expansions) / static_cast<double>(c.queries.size());
    uint32_t examined = 0;
    c.bgl_length.push_back(bgl_plan(c, q, &examined));
    c.bgl_expansions += static_cast<double>(examined) / static_cast<double>(c.queries.size());
    const double diff = std::fabs(c.adit_length.back() - c.bgl_length.back());
    if (c.adit_length.back() < 0 || c.bgl_length.back() < 0 || !(diff < kLengthTolerance)) {
      ++c.mismatches;
    }
    if (diff > c.max_abs_diff) c.max_abs_diff = diff;
  }
  return c;
}

Case& get_case(int which) {
  static std::map<int, Case> cases;  // loaded once per map, shared by the pair
  auto it = cases.find(which);
  if (it == cases.end()) it = cases.emplace(which, load_case(which)).first;
  return it->second;
}

void report(benchmark::State& state, const Case& c) {
  state.SetLabel(c.name);
  const auto queries = static_cast<double>(c.queries.size());
  state.counters["queries"] = queries;
  state.counters["length_mismatches"] = static_cast<double>(c.mismatches);
  state.counters["max_abs_diff"] = c.max_abs_diff;
  state.counters["adit_expansions"] = c.adit_expansions;
  state.counters["bgl_expansions"] = c.bgl_expansions;
  state.counters["us_per_query"] = benchmark::Counter(
      queries * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_AstarVsBgl_Adit(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  adit::Expected<adit::AstarStage> stage = adit::AstarStage::create(adit_config(c.shape));
  if (!stage) {
    state.SkipWithError(stage.error().message.c_str());
    return;
  }
  std::vector<adit::Index3> storage(c.shape.voxels());
  // One untimed pass (both sides do one) so caches and pages are warm, not first-touched.
  for (std::size_t q = 0; q < c.queries.size(); ++q) adit_plan(*stage, c, q, storage);
  for (auto _ : state) {
    for (std::size_t q = 0; q < c.queries.size(); ++q) {
      benchmark::DoNotOptimize(adit_plan(*stage, c, q, storage));
    }
  }
  report(state, c);
}

void BM_AstarVsBgl_Boost(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  for (std::size_t q = 0; q < c.queries.size(); ++q) bgl_plan(c, q);  // untimed warm pass
  for (auto _ : state) {
    for (std::size_t q = 0; q < c.queries.size(); ++q) benchmark::DoNotOptimize(bgl_plan(c, q));
  }
  report(state, c);
}

// Interleaved registration so each map's pair runs back to back.
void register_pairs() {
  for (int i = 0; i < kMapCount; ++i) {
    benchmark::RegisterBenchmark("BM_AstarVsBgl_Adit", BM_AstarVsBgl_Adit)
        ->Arg(i)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_AstarVsBgl_Boost", BM_AstarVsBgl_Boost)
        ->Arg(i)->Unit(benchmark::kMillisecond);
  }
}
[[maybe_unused]] const bool kRegistered = (register_pairs(), true);

}  // namespace
