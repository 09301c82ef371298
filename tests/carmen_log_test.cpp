// CARMEN log reader (platform/carmen_log.h): the real logs in ../shared/data/lidar2d
// (counts from SOURCES.md, first and last scans read off the files with awk) and bad lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "platform/carmen_log.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string lidar_file(const std::string& name) {
  const std::string dir = test::shared_data_dir();
  if (dir.empty()) return "";
  const std::string path = dir + "/lidar2d/" + name;
  return std::ifstream(path).good() ? path : "";
}

#define REQUIRE_LOG(var, name)                                                 \
  const std::string var = lidar_file(name);                                    \
  if (var.empty()) GTEST_SKIP() << "shared data missing: lidar2d/" << name     \
                                << " (set ADIT_SHARED_DATA_DIR)"

TEST(CarmenLogReal, Intel) {
  REQUIRE_LOG(path, "intel-corrected.log");
  auto log = load_carmen_log(path, CarmenLogConfig{80.0});
  ASSERT_TRUE(log.has_value()) << log.error().message;
  ASSERT_EQ(log->scans.size(), 910u);
  EXPECT_EQ(log->skipped_lines, 15455u);  // 14541 ODOM + 910 NEFF + 2 PARAM + 2 comments
  EXPECT_EQ(log->no_return_readings, 4172u);
  for (const CarmenScan& s : log->scans) {
    ASSERT_EQ(s.scan.count, 180u);
    EXPECT_DOUBLE_EQ(s.scan.angle_min_rad, -kPi / 2);
    EXPECT_DOUBLE_EQ(s.scan.angle_increment_rad, kPi / 180.0);
  }
  const CarmenScan& first = log->scans.front();
  EXPECT_EQ(first.line, 175);
  EXPECT_FLOAT_EQ(first.scan.ranges_m[0], 1.09F);
  EXPECT_FLOAT_EQ(first.scan.ranges_m[179], 1.23F);
  EXPECT_DOUBLE_EQ(first.pose.position_m.x(), 0.600266);
  EXPECT_DOUBLE_EQ(first.pose.position_m.y(), -0.0320327);
  EXPECT_DOUBLE_EQ(first.pose.yaw_rad, -0.354665);
  EXPECT_DOUBLE_EQ(first.timestamp_s, 32.9068);
  const CarmenScan& last = log->scans.back();
  EXPECT_EQ(last.line, 16316);
  EXPECT_DOUBLE_EQ(last.pose.position_m.x(), -0.596494);
  EXPECT_DOUBLE_EQ(last.timestamp_s, 2683.77);
  // Pose span from SOURCES.md: x in [-9.2, 16.5], y in [-22.1, 3.9].
  double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
  std::size_t inf_count = 0;
  for (const CarmenScan& s : log->scans) {
    x_min = std::min(x_min, s.pose.position_m.x());
    x_max = std::max(x_max, s.pose.position_m.x());
    y_min = std::min(y_min, s.pose.position_m.y());
    y_max = std::max(y_max, s.pose.position_m.y());
    for (uint32_t i = 0; i < s.scan.count; ++i) {
      const float r = s.scan.ranges_m[i];
      if (std::isinf(r)) ++inf_count;
      else EXPECT_TRUE(r > 0.0F && r < 80.0F) << r;
    }
  }
  EXPECT_EQ(inf_count, 4172u);
  EXPECT_NEAR(x_min, -9.2, 0.06);
  EXPECT_NEAR(x_max, 16.5, 0.06);
  EXPECT_NEAR(y_min, -22.1, 0.06);
  EXPECT_NEAR(y_max, 3.9, 0.06);
}

TEST(CarmenLogReal, AcesWithFiftyMetreNoReturn) {
  REQUIRE_LOG(path, "aces-corrected.log");
  auto log = load_carmen_log(path, CarmenLogConfig{50.0});
  ASSERT_TRUE(log.has_value()) << log.error().message;
  ASSERT_EQ(log->scans.size(), 440u);
  EXPECT_EQ(log->no_return_readings, 620u);
  EXPECT_EQ(log->scans.front().line, 144);
  EXPECT_FLOAT_EQ(log->scans.front().scan.ranges_m[0], 6.66F);
  EXPECT_DOUBLE_EQ(log->scans.back().pose.yaw_rad, 3.11009);
  EXPECT_DOUBLE_EQ(log->scans.back().timestamp_s, 1339.08);
  // With the 80 m default the 50.0 readings stay finite.
  auto log80 = load_carmen_log(path);
  ASSERT_TRUE(log80.has_value());
  EXPECT_EQ(log80->no_return_readings, 0u);
}

TEST(CarmenLogReal, MitCsail361Beams) {
  REQUIRE_LOG(path, "mit-csail.clf");
  auto log = load_carmen_log(path, CarmenLogConfig{80.0});
  ASSERT_TRUE(log.has_value()) << log.error().message;
  ASSERT_EQ(log->scans.size(), 1988u);
  EXPECT_EQ(log->skipped_lines, 3u);  // comments only
  EXPECT_EQ(log->no_return_readings, 23711u);
  const CarmenScan& first = log->scans.front();
  ASSERT_EQ(first.scan.count, 361u);
  EXPECT_DOUBLE_EQ(first.scan.angle_increment_rad, kPi / 360.0);
  // 361 beams: the last one at exactly +90 degrees.
  EXPECT_NEAR(first.scan.angle_min_rad + 360 * first.scan.angle_increment_rad, kPi / 2, 1e-12);
  EXPECT_FLOAT_EQ(first.scan.ranges_m[0], 1.40F);
  EXPECT_FLOAT_EQ(first.scan.ranges_m[360], 2.70F);
  EXPECT_DOUBLE_EQ(first.pose.position_m.x(), 576.536523);
  EXPECT_DOUBLE_EQ(first.timestamp_s, 1134864629.895182);
  EXPECT_DOUBLE_EQ(log->scans.back().timestamp_s, 1134865053.892206);
}

TEST(CarmenLogReal, GzipIsRejectedWithAHint) {
  REQUIRE_LOG(path, "freiburg-079-corrected.log.gz");
  auto log = load_carmen_log(path);
  ASSERT_FALSE(log.has_value());
  EXPECT_NE(log.error().message.find("gzip not supported, gunzip first"), std::string::npos)
      << log.error().message;
}

class CarmenLogSnippet : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { (void)test::run_command("rm -rf '" + dir_ + "'"); }
  std::string write(const std::string& text) {
    const std::string path = dir_ + "/x.log";
    std::ofstream(path) << text;
    return path;
  }
  std::string error_of(const std::string& text) {
    auto r = load_carmen_log(write(text));
    EXPECT_FALSE(r.has_value()) << text;
    return r ? std::string() : r.error().message;
  }
  std::string dir_;
};

const char* kTail = " 1 2 0.5 1 2 0.5 10.25 host 10.5\n";

TEST_F(CarmenLogSnippet, ParsesAnglesAndSkipsOtherMessages) {
  const std::string text = std::string("# comment\nPARAM a 1 h 0\nODOM 0 0 0 0 0 0 1 h 1\n\n") +
                           "FLASER 4 1 2 90 3" + kTail + "NEFF 12\nRAWLASER1 whatever\n" +
                           "FLASER 3 1 1 1" + kTail;
  auto r = load_carmen_log(write(text));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->scans.size(), 2u);
  EXPECT_EQ(r->skipped_lines, 5u);
  EXPECT_EQ(r->no_return_readings, 1u);
  const CarmenScan& a = r->scans[0];
  EXPECT_EQ(a.line, 5);
  EXPECT_DOUBLE_EQ(a.scan.angle_increment_rad, kPi / 4);  // 180/n for even n
  EXPECT_TRUE(std::isinf(a.scan.ranges_m[2]));            // 90 >= 80: no return
  EXPECT_FLOAT_EQ(a.scan.ranges_m[3], 3.0F);
  EXPECT_DOUBLE_EQ(a.pose.position_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(a.pose.position_m.y(), 2.0);
  EXPECT_DOUBLE_EQ(a.pose.yaw_rad, 0.5);
  EXPECT_DOUBLE_EQ(a.timestamp_s, 10.25);
  EXPECT_DOUBLE_EQ(r->scans[1].scan.angle_increment_rad, kPi / 2);  // 180/(n-1) for odd n
}

TEST_F(CarmenLogSnippet, EmptyLogHasNoScans) {
  auto r = load_carmen_log(write("# nothing\n"));
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->scans.empty());
}

TEST_F(CarmenLogSnippet, BadFlaserLinesNameLineAndField) {
  struct Case {
    std::string line;
    const char* want;
  };
  const Case cases[] = {
      {"FLASER\n", "x.log:2: FLASER field n: missing"},
      {"FLASER four 1 2 3 4" + std::string(kTail), "field n: not a count: 'four'"},
      {"FLASER -4 1 2 3 4" + std::string(kTail), "field n: not a count: '-4'"},
      {"FLASER 1 1" + std::string(kTail), "field n: 1 beams, must be in 2..4096"},
      {"FLASER 5000 1" + std::string(kTail), "field n: 5000 beams"},
      {"FLASER 5 1 2 3 4" + std::string(kTail), "field n: says 5 beams, so the line needs 16 tokens, it has 15"},
      {"FLASER 3 1 2 3 4" + std::string(kTail), "it has 15"},
      {"FLASER 4 1 2 x 4" + std::string(kTail), "field r_2: not a finite range >= 0: 'x'"},
      {"FLASER 4 1 2 -3 4" + std::string(kTail), "field r_2: not a finite range >= 0: '-3'"},
      {"FLASER 4 1 2 nan 4" + std::string(kTail), "field r_2:"},
      {"FLASER 4 1 2 inf 4" + std::string(kTail), "field r_2:"},
      {"FLASER 4 1 2 3 4 a 2 0.5 1 2 0.5 10 host 10\n", "field x: not a finite number: 'a'"},
      {"FLASER 4 1 2 3 4 1 2 nan 1 2 0.5 10 host 10\n", "field theta: not a finite number: 'nan'"},
      {"FLASER 4 1 2 3 4 1 2 0.5 1 2 0.5z 10 host 10\n", "field odom_theta:"},
      {"FLASER 4 1 2 3 4 1 2 0.5 1 2 0.5 t host 10\n", "field ipc_timestamp: not a finite number: 't'"},
      {"FLASER 4 1 2 3 4 1 2 0.5 1 2 0.5 10 host inf\n", "field logger_timestamp:"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of("# header\n" + c.line);
    EXPECT_NE(m.find("x.log:2: FLASER field "), std::string::npos) << m;
    EXPECT_NE(m.find(c.want), std::string::npos) << m;
  }
}

TEST_F(CarmenLogSnippet, BadConfigAndMissingFile) {
  for (double v : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    auto r = load_carmen_log(write(""), CarmenLogConfig{v});
    ASSERT_FALSE(r.has_value()) << v;
    EXPECT_NE(r.error().message.find("no_return_m"), std::string::npos);
  }
  auto r = load_carmen_log(dir_ + "/missing.log");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("missing.log"), std::string::npos);
  const std::string gz = dir_ + "/fake.log";
  std::ofstream(gz, std::ios::binary) << "\x1f\x8b\x08rest";
  r = load_carmen_log(gz);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("gzip not supported, gunzip first"), std::string::npos);
}

}  // namespace
}  // namespace adit
