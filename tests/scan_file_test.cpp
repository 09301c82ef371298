// Scan text files (platform/scan_file.h): the format, and every kind of bad line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "platform/scan_file.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

class ScanFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { (void)test::run_command("rm -rf '" + dir_ + "'"); }
  std::string write(const std::string& text) {
    const std::string path = dir_ + "/scans.txt";
    std::ofstream(path) << text;
    return path;
  }
  // Loads `text`, expects failure, returns the message.
  std::string error_of(const std::string& text) {
    auto r = load_scan_file(write(text));
    EXPECT_FALSE(r.has_value()) << text;
    return r ? std::string() : r.error().message;
  }
  std::string dir_;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST_F(ScanFileTest, ParsesScansCommentsAndBlankLines) {
  const std::string path = write(
      "# a comment\n"
      "\n"
      "1.5 -2 0.25 -2.0943951 0.0029088821 4 1.0 inf nan 2.5\n"
      "   \t\n"
      "0 0 0 -1 0.5 3 -inf 0 7e-1   # trailing comment\r\n");
  auto r = load_scan_file(path);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  const ScanRecord& a = (*r)[0];
  EXPECT_EQ(a.line, 3);
  EXPECT_DOUBLE_EQ(a.pose.position_m.x(), 1.5);
  EXPECT_DOUBLE_EQ(a.pose.position_m.y(), -2.0);
  EXPECT_DOUBLE_EQ(a.pose.position_m.z(), 0.0);
  EXPECT_DOUBLE_EQ(a.pose.yaw_rad, 0.25);
  EXPECT_DOUBLE_EQ(a.scan.angle_min_rad, -2.0943951);
  EXPECT_DOUBLE_EQ(a.scan.angle_increment_rad, 0.0029088821);
  ASSERT_EQ(a.scan.count, 4u);
  EXPECT_FLOAT_EQ(a.scan.ranges_m[0], 1.0F);
  EXPECT_TRUE(std::isinf(a.scan.ranges_m[1]) && a.scan.ranges_m[1] > 0);
  EXPECT_TRUE(std::isnan(a.scan.ranges_m[2]));
  EXPECT_FLOAT_EQ(a.scan.ranges_m[3], 2.5F);
  const ScanRecord& b = (*r)[1];
  EXPECT_EQ(b.line, 5);
  ASSERT_EQ(b.scan.count, 3u);
  EXPECT_TRUE(std::isinf(b.scan.ranges_m[0]) && b.scan.ranges_m[0] < 0);
  EXPECT_FLOAT_EQ(b.scan.ranges_m[2], 0.7F);
}

TEST_F(ScanFileTest, EmptyFileHasNoScans) {
  auto r = load_scan_file(write(""));
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->empty());
  r = load_scan_file(write("# only comments\n\n"));
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->empty());
}

TEST_F(ScanFileTest, ZeroBeamsIsAValidLine) {
  // The loader reads it; the stage later calls such a scan bad (fewer beams than samples).
  auto r = load_scan_file(write("0 0 0 0 0.1 0\n"));
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ((*r)[0].scan.count, 0u);
}

TEST_F(ScanFileTest, MaxBeamsIsAccepted) {
  std::string line = "0 0 0 0 0.001 " + std::to_string(kMaxScanBeams);
  for (uint32_t i = 0; i < kMaxScanBeams; ++i) line += " 3";
  auto r = load_scan_file(write(line + "\n"));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ((*r)[0].scan.count, kMaxScanBeams);
}

TEST_F(ScanFileTest, BadFieldsNameFileLineFieldAndToken) {
  struct Case {
    const char* line;
    const char* field;
    const char* token;
  };
  const Case cases[] = {
      {"abc 0 0 0 0.1 1 5", "field x:", "'abc'"},
      {"0 1..2 0 0 0.1 1 5", "field y:", "'1..2'"},
      {"0 0 yaw 0 0.1 1 5", "field yaw:", "'yaw'"},
      {"0 0 0 -1x 0.1 1 5", "field angle_min:", "'-1x'"},
      {"0 0 0 0 0.1.1 1 5", "field angle_increment:", "'0.1.1'"},
      {"0 0 0 0 0.1 two 5 5", "field n:", "'two'"},
      {"0 0 0 0 0.1 -1 5", "field n:", "'-1'"},
      {"0 0 0 0 0.1 1.5 5", "field n:", "'1.5'"},
      {"0 0 0 0 0.1 3 5 five 5", "field r_1:", "'five'"},
      {"0 0 0 0 0.1 2 5 1e99", "field r_1:", "'1e99'"},   // beyond float
      {"0 0 0 0 0.1 2 5 1e999", "field r_1:", "'1e999'"},  // beyond double
      {"nan 0 0 0 0.1 1 5", "field x:", "'nan'"},          // non-finite pose
      {"0 inf 0 0 0.1 1 5", "field y:", "'inf'"},
      {"0 0 -inf 0 0.1 1 5", "field yaw:", "'-inf'"},
      {"0 0 0 nan 0.1 1 5", "field angle_min:", "'nan'"},
      {"0 0 0 0 inf 1 5", "field angle_increment:", "'inf'"},
      // Issue 17: hex numbers, negative ranges and a zero increment were accepted.
      {"0x10 0 0 0 0.1 1 5", "field x:", "'0x10'"},
      {"0 0 0 0 0.1 2 5 0x1p3", "field r_1:", "'0x1p3'"},
      {"0 0 0 0 0.1 2 5 -0.5", "field r_1:", "negative range '-0.5'"},
      {"0 0 0 0 0 1 5", "field angle_increment:", "must not be 0"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(std::string("# header\n") + c.line + "\n");
    EXPECT_TRUE(contains(msg, "scans.txt:2: ")) << msg;
    EXPECT_TRUE(contains(msg, c.field)) << msg;
    EXPECT_TRUE(contains(msg, c.token)) << msg;
  }
}

TEST_F(ScanFileTest, GarbageIsNotEchoedRaw) {
  const std::string msg = error_of(std::string("\x01\xfe\x1b[2J 0 0 0 0.1 1 5\n"));
  EXPECT_TRUE(contains(msg, "scans.txt:1: field x:")) << msg;
  for (char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte in: " << msg;
}

TEST_F(ScanFileTest, CountMismatchAndTooMany) {
  std::string msg = error_of("0 0 0 0 0.1 3 1 2\n");
  EXPECT_TRUE(contains(msg, "scans.txt:1: field n:")) << msg;
  EXPECT_TRUE(contains(msg, "too few")) << msg;
  msg = error_of("0 0 0 0 0.1 1 1 2\n");
  EXPECT_TRUE(contains(msg, "too many")) << msg;
  msg = error_of("0 0 0 0 0.1 4097\n");
  EXPECT_TRUE(contains(msg, "field n: 4097")) << msg;
  EXPECT_TRUE(contains(msg, "4096")) << msg;
  msg = error_of("0 0 0 0 0.1 99999999999999999999\n");
  EXPECT_TRUE(contains(msg, "field n:")) << msg;
  msg = error_of("0 0 0 0 0.1\n");
  EXPECT_TRUE(contains(msg, "field n: missing")) << msg;
  msg = error_of("1 2\n");
  EXPECT_TRUE(contains(msg, "field yaw: missing")) << msg;
}

TEST_F(ScanFileTest, ErrorOnALaterLineNamesThatLine) {
  const std::string msg = error_of("0 0 0 0 0.1 1 5\n\n0 0 0 0 0.1 1 5\n0 0 0 0 0.1 1 x\n");
  EXPECT_TRUE(contains(msg, "scans.txt:4: field r_0: not a number: 'x'")) << msg;
}

TEST_F(ScanFileTest, MissingFile) {
  auto r = load_scan_file(dir_ + "/nope.txt");
  ASSERT_FALSE(r.has_value());
  EXPECT_TRUE(contains(r.error().message, "nope.txt")) << r.error().message;
}

}  // namespace
}  // namespace adit
