// Moving AI: adit's A* (epsilon 0, weight 0, radius 0) reproduces the published optimal
// lengths of the benchmark sets in ../shared/data; every loader error path names the file,
// line and field; `adit plan-bench` exit codes.
//
// Which scenarios run (fixed, documented samples; no timing decides anything):
//   Release (NDEBUG): every scenario of every 2D map and of Simple and Complex, except
//     maze512-1-0, maze512-4-0 and maze512-32-9 (every 20th: their 1-32 cell corridors make
//     A* expand most of the maze, ~60-140 k nodes a query) and A1 (every 100th: 89 M voxels,
//     a few queries expand millions of nodes). Set ADIT_MOVINGAI_FULL=1 to run every
//     scenario of every set (about 10 minutes on one core); `adit plan-bench` does the same.
//   Debug / sanitizer builds: every 50th scenario (A1: every 1000th).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "memory/grid.h"
#include "memory/path.h"
#include "platform/movingai.h"
#include "stages/astar.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

bool full_run() {
  const char* v = std::getenv("ADIT_MOVINGAI_FULL");
  return v != nullptr && std::string(v) == "1";
}

struct Set {
  const char* map;   // relative to the shared data dir
  const char* scen;
  int release_stride;
  int debug_stride;
};

int stride_of(const Set& s) {
  if (full_run()) return 1;
#ifdef NDEBUG
  return s.release_stride;
#else
  return s.debug_stride;
#endif
}

void PrintTo(const Set& s, std::ostream* os) { *os << s.map; }

class MovingAiOptimal : public ::testing::TestWithParam<Set> {};

TEST_P(MovingAiOptimal, LengthsMatchThePublishedOptimum) {
  const std::string dir = test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing: no Moving AI data";
  const Set& set = GetParam();
  const std::string map_path = dir + "/" + set.map;
  const std::string scen_path = dir + "/" + set.scen;
  if (!std::ifstream(map_path) || !std::ifstream(scen_path)) {
    GTEST_SKIP() << "missing " << map_path << " or " << scen_path;
  }
  const bool is_3d = std::string(set.map).find(".3dmap") != std::string::npos;
  Expected<MovingAiMap> map = is_3d ? load_movingai_3dmap(map_path) : load_movingai_map(map_path);
  ASSERT_TRUE(map.has_value()) << map.error().message;
  Expected<std::vector<MovingAiScenario>> scenarios = load_movingai_scenarios(scen_path, map->shape);
  ASSERT_TRUE(scenarios.has_value()) << scenarios.error().message;
  ASSERT_FALSE(scenarios->empty());

  Grid<float> esdf(map->shape);  // +1 free / -1 blocked stands in for the ESDF at radius 0
  for (std::size_t i = 0; i < esdf.size(); ++i) esdf[i] = map->occupancy[i] != 0 ? -1.0f : 1.0f;
  AstarConfig config;
  config.max_shape = map->shape;
  config.robot_radius_m = 0.0;
  config.goal_search_radius_m = 0.0;
  config.prefault = false;
  Expected<AstarStage> stage = AstarStage::create(config);
  ASSERT_TRUE(stage.has_value()) << stage.error().message;
  std::vector<Index3> storage(1u << 17);

  const int stride = stride_of(set);
  int checked = 0;
  int wrong = 0;
  for (std::size_t i = 0; i < scenarios->size(); i += static_cast<std::size_t>(stride)) {
    const MovingAiScenario& sc = (*scenarios)[i];
    PathView path{storage.data(), static_cast<uint32_t>(storage.size()), 0};
    const AstarResult r = stage->plan(esdf.view(), 1.0, sc.start, sc.goal, AstarBudget{}, path);
    const double tolerance = std::pow(10.0, -sc.significant_decimals) + 1e-6;
    ++checked;
    if (r.status != AstarStatus::kFound || std::fabs(r.length - sc.optimal_length) > tolerance) {
      if (++wrong <= 5) {
        ADD_FAILURE() << set.scen << " scenario " << i << ": status " << static_cast<int>(r.status)
                      << ", length " << r.length << ", published " << sc.optimal_length
                      << " (tolerance " << tolerance << ")";
      }
    }
    // Every published path starts and ends on free cells and has the published length, so the
    // path itself must be a real walk: spot-check its ends.
    if (path.count > 0) {
      EXPECT_EQ(path.voxels[0], sc.start);
      EXPECT_EQ(path.voxels[path.count - 1], sc.goal);
    }
  }
  EXPECT_EQ(wrong, 0) << "of " << checked << " scenarios checked (every " << stride << "th)";
  RecordProperty("scenarios_checked", checked);
}

INSTANTIATE_TEST_SUITE_P(
    Sets, MovingAiOptimal,
    ::testing::Values(
        Set{"movingai2d/maps/arena.map", "movingai2d/scen/arena.map.scen", 1, 1},
        Set{"movingai2d/maps/den312d.map", "movingai2d/scen/den312d.map.scen", 1, 50},
        Set{"movingai2d/maps/brc202d.map", "movingai2d/scen/brc202d.map.scen", 1, 50},
        Set{"movingai2d/maps/ca_cave.map", "movingai2d/scen/ca_cave.map.scen", 1, 50},
        Set{"movingai2d/maps/ca_caverns1_mines.map", "movingai2d/scen/ca_caverns1_mines.map.scen", 1, 50},
        Set{"movingai2d/maps/dr_0_deeproads.map", "movingai2d/scen/dr_0_deeproads.map.scen", 1, 50},
        Set{"movingai2d/maps/maze512-1-0.map", "movingai2d/scen/maze512-1-0.map.scen", 20, 50},
        Set{"movingai2d/maps/maze512-4-0.map", "movingai2d/scen/maze512-4-0.map.scen", 20, 50},
        Set{"movingai2d/maps/maze512-32-9.map", "movingai2d/scen/maze512-32-9.map.scen", 20, 50},
        Set{"movingai2d/maps/random512-10-0.map", "movingai2d/scen/random512-10-0.map.scen", 1, 50},
        Set{"movingai2d/maps/8room_000.map", "movingai2d/scen/8room_000.map.scen", 1, 50},
        Set{"movingai2d/maps/Berlin_0_256.map", "movingai2d/scen/Berlin_0_256.map.scen", 1, 50},
        Set{"movingai3d/Simple.3dmap", "movingai3d/Simple.3dmap.3dscen", 1, 50},
        Set{"movingai3d/Complex.3dmap", "movingai3d/Complex.3dmap.3dscen", 1, 50},
        Set{"movingai3d/A1.3dmap", "movingai3d/A1.3dmap.3dscen", 100, 1000}),
    [](const ::testing::TestParamInfo<Set>& param_info) {
      std::string name = std::string(param_info.param.map);
      name = name.substr(name.find_last_of('/') + 1);
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

// ---- loaders: good files -------------------------------------------------------------------

class MovingAiFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { test::run_command("rm -rf '" + dir_ + "'"); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // The error message of a failing load, or "" when it loaded.
  template <class T>
  static std::string error_of(const Expected<T>& e) {
    return e.has_value() ? std::string() : e.error().message;
  }
  std::string dir_;
};

constexpr const char* kSmallMap =
    "type octile\nheight 3\nwidth 4\nmap\n"
    "..@.\n"
    ".T..\n"
    "GSWO\n";

TEST_F(MovingAiFiles, MapLoadsCharactersAndLayout) {
  Expected<MovingAiMap> m = load_movingai_map(write("small.map", kSmallMap));
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->shape, (GridShape{4, 3, 1}));
  const std::vector<uint8_t> expected = {0, 0, 100, 0, 0, 100, 0, 0, 0, 0, 100, 100};
  EXPECT_EQ(m->occupancy, expected);
}

TEST_F(MovingAiFiles, CrlfBlankLinesAndDecimals) {
  const std::string map = write("crlf.map", "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n...\r\n.@.\r\n\r\n");
  Expected<MovingAiMap> m = load_movingai_map(map);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->shape, (GridShape{3, 2, 1}));
  const std::string scen = write("crlf.map.scen",
                                 "version 1\r\n"
                                 "0\tcrlf.map\t3\t2\t0\t0\t2\t0\t2\r\n"
                                 "\r\n"
                                 "0\tcrlf.map\t3\t2\t0\t0\t2\t1\t2.41421\r\n"
                                 "0\tcrlf.map\t3\t2\t0\t1\t2\t1\t2.82842712\r\n\r\n");
  Expected<std::vector<MovingAiScenario>> s = load_movingai_scenarios(scen, m->shape);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  ASSERT_EQ(s->size(), 3u);
  EXPECT_EQ((*s)[0].significant_decimals, 0);
  EXPECT_EQ((*s)[1].significant_decimals, 5);
  EXPECT_EQ((*s)[2].significant_decimals, 8);
  EXPECT_EQ((*s)[1].goal, (Index3{2, 1, 0}));
  EXPECT_DOUBLE_EQ((*s)[1].optimal_length, 2.41421);
}

TEST_F(MovingAiFiles, ThreeDMapAndScenarios) {
  const std::string map = write("box.3dmap", "voxel 3 4 5\n0 0 0\n2 3 4\r\n\n1 2 3\n");
  Expected<MovingAiMap> m = load_movingai_3dmap(map);
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->shape, (GridShape{3, 4, 5}));
  EXPECT_EQ(m->occupancy[m->shape.index({2, 3, 4})], 100);
  EXPECT_EQ(m->occupancy[m->shape.index({1, 2, 3})], 100);
  EXPECT_EQ(m->occupancy[m->shape.index({1, 1, 1})], 0);
  const std::string scen =
      write("box.3dmap.3dscen", "version 1\nbox.3dmap\n0 1 0 2 2 4 5.12345678 1.005\n\n");
  Expected<std::vector<MovingAiScenario>> s = load_movingai_scenarios(scen, m->shape);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  ASSERT_EQ(s->size(), 1u);
  EXPECT_EQ((*s)[0].start, (Index3{0, 1, 0}));
  EXPECT_EQ((*s)[0].goal, (Index3{2, 2, 4}));
  EXPECT_EQ((*s)[0].significant_decimals, 8);
}

// ---- loaders: every error path ---------------------------------------------------------------

struct BadCase {
  const char* name;      // file name (extension selects the loader)
  const char* text;
  const char* expected;  // a piece of the error message
};

TEST_F(MovingAiFiles, MapErrorsNameFileLineAndField) {
  const BadCase cases[] = {
      {"a.map", "", "too short"},
      {"b.map", "type octile\nheight 3\nwidth 4\n", "too short: no 'map' line"},
      {"c.map", "type hex\nheight 1\nwidth 1\nmap\n.\n", "c.map:1: field type: 'hex'"},
      {"d.map", "type octile\nheight abc\nwidth 1\nmap\n.\n", "d.map:2: field height: 'abc' is not an integer"},
      {"e.map", "type octile\nheight 1\nmap\n.\n", "no 'width'"},
      {"f.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "f.map:6: map row 1 has 2 characters, header says width 3"},
      {"g.map", "type octile\nheight 1\nwidth 3\nmap\n.x.\n", "g.map:5: column 2: unknown map character 'x'"},
      {"h.map", "type octile\nheight 3\nwidth 1\nmap\n.\n.\n", "too short: 2 map rows, header says height 3"},
      {"i.map", "type octile\nheight 1\nwidth 1\nmap\n.\n.\n", "i.map:6: more than height = 1 map rows"},
      {"j.map", "type octile\nheight 1\nheight 1\nwidth 1\nmap\n.\n", "j.map:3: field height: given twice"},
      {"k.map", "type octile\ncolour 1\nwidth 1\nmap\n.\n", "k.map:2: unknown header field 'colour'"},
      {"l.map", "type octile\nheight 0\nwidth 1\nmap\n", "l.map:2: field height: '0' must be >= 1"},
      {"m.map", "type octile\nheight -2\nwidth 1\nmap\n", "m.map:2: field height: '-2' is negative"},
  };
  for (const BadCase& c : cases) {
    const std::string path = write(c.name, c.text);
    const std::string error = error_of(load_movingai_map(path));
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": got '" << error << "'";
    EXPECT_NE(error.find(path), std::string::npos) << "error does not name the file: " << error;
  }
  EXPECT_NE(error_of(load_movingai_map(dir_ + "/missing.map")).find("cannot open"), std::string::npos);
}

TEST_F(MovingAiFiles, ThreeDMapErrors) {
  const BadCase cases[] = {
      {"a.3dmap", "", "empty file"},
      {"b.3dmap", "voxels 1 2 3\n", "b.3dmap:1: header 'voxels 1 2 3' is not 'voxel X Y Z'"},
      {"c.3dmap", "voxel 1 two 3\n", "c.3dmap:1: field Y: 'two' is not an integer"},
      {"d.3dmap", "voxel 1 2 0\n", "d.3dmap:1: field Z: '0' must be >= 1"},
      {"e.3dmap", "voxel 2 2 2\n1 1\n", "e.3dmap:2: 2 fields, expected 3"},
      {"f.3dmap", "voxel 2 2 2\n0 0 0\n1 1 z\n", "f.3dmap:3: field z: 'z' is not an integer"},
      {"g.3dmap", "voxel 2 2 2\n0 2 0\n", "g.3dmap:2: blocked voxel (0, 2, 0) is outside the 2x2x2 map"},
  };
  for (const BadCase& c : cases) {
    const std::string error = error_of(load_movingai_3dmap(write(c.name, c.text)));
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": got '" << error << "'";
  }
}

TEST_F(MovingAiFiles, ScenarioErrors) {
  const GridShape shape{49, 49, 1};
  const std::string row = "0\tmaps/dao/arena.map\t49\t49\t1\t11\t1\t12\t1\n";
  const BadCase cases[] = {
      {"a.map.scen", "", "empty file"},
      {"b.map.scen", "version 2\n", "b.map.scen:1: header 'version 2' is not 'version 1'"},
      {"c.map.scen", "version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\n",
       "c.map.scen:2: 8 tab-separated fields, expected 9"},
      {"d.map.scen", "version 1\n\n0\tarena.map\t49\t49\tabc\t11\t1\t12\t1\n",
       "d.map.scen:3: field start_x: 'abc' is not an integer"},
      {"e.map.scen", "version 1\n0\tarena.map\t48\t49\t1\t11\t1\t12\t1\n",
       "e.map.scen:2: fields map_width/map_height: 48x49 does not match the map's 49x49"},
      {"f.map.scen", "version 1\n0\tarena.map\t49\t49\t49\t11\t1\t12\t1\n",
       "f.map.scen:2: start (49, 11) is outside the 49x49 map"},
      {"g.map.scen", "version 1\n0\tarena.map\t49\t49\t1\t11\t1\t50\t1\n",
       "g.map.scen:2: goal (1, 50) is outside the 49x49 map"},
      {"h.map.scen", "version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\tfar\n",
       "h.map.scen:2: field optimal_length: 'far' is not a finite number"},
      {"i.map.scen", "version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\t-3\n",
       "i.map.scen:2: field optimal_length: '-3' is negative"},
      {"j.map.scen", "version 1\n0\tarena.map\t49\t49\t1\t11\t1\t12\tnan\n",
       "j.map.scen:2: field optimal_length: 'nan' is not a finite number"},
      {"k.txt", "version 1\n", "unknown scenario file extension"},
  };
  for (const BadCase& c : cases) {
    const std::string error = error_of(load_movingai_scenarios(write(c.name, c.text), shape));
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": got '" << error << "'";
  }
  // A good row loads; a 2D .scen against a 3D map is refused.
  EXPECT_EQ(error_of(load_movingai_scenarios(write("ok.map.scen", "version 1\n" + row), shape)), "");
  EXPECT_NE(error_of(load_movingai_scenarios(write("ok2.map.scen", "version 1\n" + row), {49, 49, 3}))
                .find("is 2D"),
            std::string::npos);
  EXPECT_NE(error_of(load_movingai_scenarios(dir_ + "/none.map.scen", shape)).find("cannot open"),
            std::string::npos);
}

TEST_F(MovingAiFiles, ThreeDScenarioErrors) {
  const GridShape shape{10, 10, 10};
  const BadCase cases[] = {
      {"a.3dscen", "version 1\n", "too short: no map name line"},
      {"b.3dscen", "version one\nm.3dmap\n", "b.3dscen:1: header 'version one' is not 'version 1'"},
      {"c.3dscen", "version 1\nm.3dmap\n1 2 3 4 5 6 7\n", "c.3dscen:3: 7 fields, expected 8"},
      {"d.3dscen", "version 1\nm.3dmap\n1 2 3 4 5 6 7 r\n",
       "d.3dscen:3: field heuristic_ratio: 'r' is not a finite number"},
      {"e.3dscen", "version 1\nm.3dmap\n1 2 10 4 5 6 7 1\n", "e.3dscen:3: start (1, 2, 10) is outside the 10x10x10 map"},
      {"f.3dscen", "version 1\nm.3dmap\n1 2 3 4 5 6.5 7 1\n", "f.3dscen:3: field goal_z: '6.5' is not an integer"},
  };
  for (const BadCase& c : cases) {
    const std::string error = error_of(load_movingai_scenarios(write(c.name, c.text), shape));
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": got '" << error << "'";
  }
}

// ---- adit plan-bench ---------------------------------------------------------------------

class PlanBenchCli : public MovingAiFiles {
 protected:
  test::CommandResult run(const std::string& args) {
    return test::run_command("'" + test::adit_binary() + "' plan-bench " + args + " 2>&1");
  }
  void SetUp() override {
    MovingAiFiles::SetUp();
    if (test::adit_binary().empty()) GTEST_SKIP() << "ADIT_BIN is not set";
    // An open 4x3 room: (0,0)->(3,2) costs 1 + 2 sqrt2 = 3.82843 (5 printed digits).
    map_ = write("room.map", "type octile\nheight 3\nwidth 4\nmap\n....\n....\n....\n");
    good_ = write("room.map.scen", "version 1\n0\troom.map\t4\t3\t0\t0\t3\t2\t3.82843\n"
                                   "0\troom.map\t4\t3\t0\t0\t3\t0\t3\n");
    wrong_ = write("wrong.map.scen", "version 1\n0\troom.map\t4\t3\t0\t0\t3\t2\t3.91421\n");
  }
  std::string map_, good_, wrong_;
};

TEST_F(PlanBenchCli, AllOptimalExitsZeroWithJson) {
  const test::CommandResult r = run("'" + map_ + "' '" + good_ + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"scenarios\":2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"optimal\":2"), std::string::npos) << r.output;
  for (const char* key : {"max_abs_error", "median_us", "p99_us", "failures"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
  }
}

TEST_F(PlanBenchCli, NotOptimalExitsOne) {
  const test::CommandResult r = run("'" + map_ + "' '" + wrong_ + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("\"optimal\":0"), std::string::npos) << r.output;
}

TEST_F(PlanBenchCli, LimitAndSample) {
  EXPECT_NE(run("'" + map_ + "' '" + good_ + "' --limit 1").output.find("\"scenarios\":1"),
            std::string::npos);
  EXPECT_NE(run("'" + map_ + "' '" + good_ + "' --sample 1").output.find("\"scenarios\":1"),
            std::string::npos);
}

TEST_F(PlanBenchCli, UsageAndBadInputExitTwoWithOneLine) {
  EXPECT_EQ(run("--help").exit_code, 0);
  const std::string bad_map = write("bad.map", "type octile\nheight 1\nwidth 2\nmap\n.\n");
  const std::string bad_scen = write("bad.map.scen", "version 1\n0\troom.map\t4\t3\tx\t0\t3\t2\t3\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "expected MAP and SCEN"},
      {"'" + map_ + "'", "expected MAP and SCEN"},
      {"'" + map_ + "' '" + good_ + "' --epsilon -1", "--epsilon"},
      {"'" + map_ + "' '" + good_ + "' --weight abc", "--weight"},
      {"'" + map_ + "' '" + good_ + "' --limit 0", "--limit"},
      {"'" + map_ + "' '" + good_ + "' --sample", "needs a value"},
      {"'" + map_ + "' '" + good_ + "' --frobnicate 1", "unknown option --frobnicate"},
      {"'" + dir_ + "/nope.map' '" + good_ + "'", "nope.map: cannot open"},
      {"'" + bad_map + "' '" + good_ + "'", "bad.map:5"},
      {"'" + map_ + "' '" + bad_scen + "'", "bad.map.scen:2: field start_x"},
      {"'" + map_ + "' '" + dir_ + "/x.3dscen'", "needs a .scen"},
      {"'" + dir_ + "/x.png' '" + good_ + "'", "unknown map extension"},
  };
  for (const auto& [args, expected] : cases) {
    const test::CommandResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << "\n" << r.output;
  }
}

TEST_F(PlanBenchCli, WeightNeedsTheEsdtAndSaysSoIfItFails) {
  // With --weight the real ESDF is used: either it runs (exit 0 or 1 with JSON) or the ESDT
  // failure is reported (exit 2, naming the ESDT), never a crash.
  const test::CommandResult r = run("'" + map_ + "' '" + good_ + "' --weight 1");
  if (r.exit_code == 2) {
    EXPECT_NE(r.output.find("ESDT"), std::string::npos) << r.output;
  } else {
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
    EXPECT_NE(r.output.find("\"scenarios\":2"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace adit
