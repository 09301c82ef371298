// adit table and adit replay as a user runs them: outputs on tiny inputs, exit 2 on bad ones.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "platform/image_io.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(TableCommand, ShortRunsPrintTheTableAndWriteMarkdown) {
  const std::string adit = test::adit_binary();
  if (adit.empty()) GTEST_SKIP() << "ADIT_BIN is not set";
  const std::string dir = test::make_temp_dir();
  const test::CommandResult r = test::run_command(
      adit + " table --seeds 1 --worlds office --max-time 20 --markdown " + dir + "/t.md 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("table: office seed 1:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("40.89 s avg"), std::string::npos) << r.output;
  const std::string md = slurp(dir + "/t.md");
  EXPECT_NE(md.find("| office | adit | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| world | explorer | runs | time avg (s)"), std::string::npos) << md;
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(TableCommand, BadOptionsExit2) {
  const std::string adit = test::adit_binary();
  if (adit.empty()) GTEST_SKIP() << "ADIT_BIN is not set";
  EXPECT_EQ(test::run_command(adit + " table --seeds 0 2>&1").exit_code, 2);
  EXPECT_EQ(test::run_command(adit + " table --bogus 2>&1").exit_code, 2);
  EXPECT_EQ(test::run_command(adit + " table --seeds 1 --max-time 5 --worlds /nonexistent.yaml 2>&1").exit_code, 2);
  EXPECT_EQ(test::run_command(adit + " table --markdown /nonexistent/dir/t.md 2>&1").exit_code, 2);
  // A config file is read (and refused: missing, or an unknown key) before any run.
  const test::CommandResult missing = test::run_command(adit + " table --config /nonexistent/c.toml 2>&1");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("/nonexistent/c.toml"), std::string::npos) << missing.output;
  const std::string dir = test::make_temp_dir();
  std::ofstream(dir + "/bad.toml") << "[explore]\nno_such_key = 1\n";
  const test::CommandResult unknown =
      test::run_command(adit + " table --seeds 1 --worlds office --config " + dir + "/bad.toml 2>&1");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("no_such_key"), std::string::npos) << unknown.output;
  EXPECT_EQ(unknown.output.find("table: office seed 1:"), std::string::npos) << unknown.output;
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(ReplayCommand, AcesFirstScansGiveAPictureAndASummary) {
  const std::string adit = test::adit_binary();
  if (adit.empty()) GTEST_SKIP() << "ADIT_BIN is not set";
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set";
  const std::string log = data + "/lidar2d/aces-corrected.log";
  if (!std::ifstream(log)) GTEST_SKIP() << log << " is missing";
  const std::string dir = test::make_temp_dir();
  const test::CommandResult r = test::run_command(adit + " replay " + log +
                                                  " --no-return 50 --max-scans 150 --picture " +
                                                  dir + "/r.png 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("K = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scan 100"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("summary: scans 150"), std::string::npos) << r.output;
  auto png = read_png(dir + "/r.png");
  ASSERT_TRUE(png) << png.error().message;
  EXPECT_GT(png->width, 100);
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(ReplayCommand, BadLogExits2WithTheLoadersError) {
  const std::string adit = test::adit_binary();
  if (adit.empty()) GTEST_SKIP() << "ADIT_BIN is not set";
  const std::string dir = test::make_temp_dir();
  {
    std::ofstream bad(dir + "/bad.log");
    bad << "FLASER 3 1.0 x 2.0 0 0 0 0 0 0 1 host 1\n";
  }
  test::CommandResult r = test::run_command(adit + " replay " + dir + "/bad.log --picture " + dir + "/r.png 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.log"), std::string::npos) << r.output;
  EXPECT_EQ(test::run_command(adit + " replay /nonexistent.log 2>&1").exit_code, 2);
  EXPECT_EQ(test::run_command(adit + " replay 2>&1").exit_code, 2);
  std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace adit
