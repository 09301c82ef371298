// A map on which the vehicle cannot fly from its start (issue 16): no free disc of A*'s
// clearance radius around the start, or a map smaller than the vehicle. sim::check_flyable
// on built worlds, and `adit run` (real time and --fast) and `adit table` refusing such a
// map file with exit 2 and a message saying what is wrong, before any flight.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "tests/tests_support/test_support.h"
#include "tools/sim/loaded_world.h"
#include "tools/sim/world_metrics.h"

namespace adit {
namespace {

// A Moving AI map of `rows` (each a string of '.' free and '@' rock).
std::string movingai(const std::vector<std::string>& rows) {
  std::string s = "type octile\nheight " + std::to_string(rows.size()) + "\nwidth " +
                  std::to_string(rows.front().size()) + "\nmap\n";
  for (const std::string& r : rows) s += r + "\n";
  return s;
}

// A corridor 3 cells (0.3 m at 0.1 m) wide and 60 long inside a block of rock 12 cells high.
std::vector<std::string> narrow_corridor() {
  std::vector<std::string> rows(12, std::string(62, '@'));
  for (int y = 5; y <= 7; ++y) rows[static_cast<std::size_t>(y)].replace(1, 60, std::string(60, '.'));
  return rows;
}

Expected<sim::World> world_of(const std::vector<std::string>& rows, double cell_m) {
  std::vector<uint8_t> occ;
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    for (char c : *it) occ.push_back(c == '.' ? 0 : 100);
  }
  sim::LoadedWorldConfig c;
  return sim::world_from_occupancy(occ.data(), static_cast<int32_t>(rows.front().size()),
                                   static_cast<int32_t>(rows.size()), cell_m, {0.0, 0.0}, c);
}

TEST(CheckFlyable, NoFreeDiscAroundTheStartIsNamedWithTheFigures) {
  auto w = world_of(narrow_corridor(), 0.1);
  ASSERT_TRUE(w) << w.error().message;
  const Status s = sim::check_flyable(*w, w->start().position_m.head<2>(), 0.4);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("no free disc of astar.robot_radius_m = 0.40 m"), std::string::npos)
      << s.error().message;
  EXPECT_NE(s.error().message.find("rock is 0.15 m from it"), std::string::npos) << s.error().message;
  // The same corridor at 0.4 m cells is 1.2 m wide: flyable.
  auto wide = world_of(narrow_corridor(), 0.4);
  ASSERT_TRUE(wide);
  EXPECT_TRUE(sim::check_flyable(*wide, wide->start().position_m.head<2>(), 0.4));
}

TEST(CheckFlyable, AMapSmallerThanTheVehicleIsNamed) {
  auto w = world_of(std::vector<std::string>(5, "....."), 0.1);  // 0.5 m x 0.5 m, all free
  ASSERT_TRUE(w);
  const Status s = sim::check_flyable(*w, w->start().position_m.head<2>(), 0.4);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("the map is 0.50 m x 0.50 m, smaller than the vehicle"), std::string::npos)
      << s.error().message;
}

class UnflyableMapCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    adit_ = test::adit_binary();
    if (adit_.empty()) GTEST_SKIP() << "ADIT_BIN is not set";
    dir_ = test::make_temp_dir();
    std::ofstream(dir_ + "/narrow.map") << movingai(narrow_corridor());
    std::ofstream(dir_ + "/tiny.map") << movingai(std::vector<std::string>(5, "....."));
  }
  void TearDown() override {
    if (!dir_.empty()) std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  std::string adit_;
  std::string dir_;
};

TEST_F(UnflyableMapCommand, RunFastAndRealTimeRefuseWithExit2) {
  for (const char* mode : {"--fast", "--frames 5 --no-dds"}) {
    const test::CommandResult r = test::run_command(adit_ + " run " + mode + " --quiet --world " + dir_ +
                                                    "/narrow.map --summary " + dir_ + "/s.json 2>&1");
    EXPECT_EQ(r.exit_code, 2) << mode << ": " << r.output;
    EXPECT_NE(r.output.find("narrow.map"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("no free disc of astar.robot_radius_m"), std::string::npos) << r.output;
    EXPECT_FALSE(std::ifstream(dir_ + "/s.json").good()) << "no summary of a flight that never was";
  }
  const test::CommandResult tiny =
      test::run_command(adit_ + " run --fast --quiet --world " + dir_ + "/tiny.map 2>&1");
  EXPECT_EQ(tiny.exit_code, 2) << tiny.output;
  EXPECT_NE(tiny.output.find("smaller than the vehicle"), std::string::npos) << tiny.output;
}

TEST_F(UnflyableMapCommand, TableRefusesBeforeAnyRunAlsoFromAMapsFolder) {
  const test::CommandResult r =
      test::run_command(adit_ + " table --seeds 1 --max-time 5 --worlds forest," + dir_ + "/narrow.map 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no free disc of astar.robot_radius_m"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("table: forest seed 1"), std::string::npos) << "no run before the check: " << r.output;
  const test::CommandResult maps = test::run_command(adit_ + " table --seeds 1 --max-time 5 --maps " + dir_ + " 2>&1");
  EXPECT_EQ(maps.exit_code, 2) << maps.output;
  EXPECT_NE(maps.output.find("narrow.map"), std::string::npos) << maps.output;
  // At 0.4 m cells the corridor is 1.2 m wide: the table flies it.
  std::system(("rm '" + dir_ + "/tiny.map'").c_str());
  const test::CommandResult wide = test::run_command(adit_ + " table --seeds 1 --max-time 5 --cell-size 0.4 --maps " +
                                                     dir_ + " --explorers adit,frontier 2>&1");
  EXPECT_EQ(wide.exit_code, 0) << wide.output;
  EXPECT_NE(wide.output.find("table: narrow.map seed 1: adit"), std::string::npos) << wide.output;
  EXPECT_NE(wide.output.find("table: narrow.map seed 1: frontier"), std::string::npos) << wide.output;
  EXPECT_NE(wide.output.find("time adit / frontier"), std::string::npos) << wide.output;
}

TEST_F(UnflyableMapCommand, MapsFolderErrorsNameTheFolder) {
  const test::CommandResult missing = test::run_command(adit_ + " table --maps " + dir_ + "/nope 2>&1");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("cannot read the folder"), std::string::npos) << missing.output;
  const std::string empty = dir_ + "/empty";
  std::system(("mkdir '" + empty + "'").c_str());
  const test::CommandResult none = test::run_command(adit_ + " table --maps " + empty + " 2>&1");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("no map file in it"), std::string::npos) << none.output;
  const test::CommandResult bad = test::run_command(adit_ + " table --explorers adit,bogus 2>&1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("'bogus' is not an explorer"), std::string::npos) << bad.output;
  const test::CommandResult run = test::run_command(adit_ + " run --explorer bogus 2>&1");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--explorer 'bogus'"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace adit
