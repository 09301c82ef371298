// `adit esdt` end to end: the shared maps and random 3D grids against an independent
// Python reference (tests/scripts/esdt_reference.py: its own PGM/PNG/YAML/Moving AI
// parsing and scipy.ndimage.distance_transform_edt), and the command's bad-input errors.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "platform/image_io.h"
#include "platform/npy.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

// ADIT_BIN, else the adit program next to this test executable (bin/). The fallback is
// needed because ctest currently passes only the first entry of adit_test's ENVIRONMENT.
std::string find_adit() {
  std::string bin = test::adit_binary();
  if (!bin.empty()) return bin;
  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "";
  std::string dir(self, static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.rfind('/'));
  return access((dir + "/adit").c_str(), X_OK) == 0 ? dir + "/adit" : "";
}

// ADIT_SOURCE_DIR's tests/scripts, else the scripts folder next to this source file.
std::string reference_script() {
  const char* source = std::getenv("ADIT_SOURCE_DIR");
  if (source != nullptr) return std::string(source) + "/tests/scripts/esdt_reference.py";
  const std::string here = __FILE__;
  return here.substr(0, here.rfind('/') + 1) + "scripts/esdt_reference.py";
}

std::vector<std::string> list_dir(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      out.push_back(dir + "/" + name);
    }
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

std::string line_starting(const std::string& output, const std::string& prefix) {
  std::size_t pos = 0;
  while (pos < output.size()) {
    std::size_t end = output.find('\n', pos);
    if (end == std::string::npos) end = output.size();
    if (output.compare(pos, prefix.size(), prefix) == 0) return output.substr(pos, end - pos);
    pos = end + 1;
  }
  return "";
}

class EsdtScipyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    adit_ = find_adit();
    if (adit_.empty()) GTEST_SKIP() << "adit program not found (ADIT_BIN unset, not next to the test)";
    script_ = reference_script();
    if (access(script_.c_str(), R_OK) != 0) GTEST_SKIP() << "reference script not found: " << script_;
    if (test::run_command("/usr/bin/python3 -c 'import numpy, scipy.ndimage' 2>/dev/null").exit_code != 0) {
      GTEST_SKIP() << "/usr/bin/python3 with numpy and scipy is not available";
    }
    dir_ = test::make_temp_dir();
  }
  void TearDown() override {
    if (!dir_.empty()) (void)test::run_command("rm -rf " + quote(dir_));
  }

  // Runs adit esdt and the reference on `input` and expects both the thresholded grids and
  // the ESDFs to agree. A reference skip (e.g. a PNG map without PIL) is recorded and printed.
  void check(const std::string& input, const std::string& args = "") {
    SCOPED_TRACE(input + " " + args);
    const std::string out = dir_ + "/out.npy", occ = dir_ + "/occ.npy";
    std::remove(out.c_str());
    std::remove(occ.c_str());
    const test::CommandResult a = test::run_command(quote(adit_) + " esdt " + quote(input) + " " + quote(out) +
                                                    " --dump-occupied " + quote(occ) + " " + args + " 2>&1");
    ASSERT_EQ(a.exit_code, 0) << a.output;
    const test::CommandResult r = test::run_command("/usr/bin/python3 " + quote(script_) + " " + quote(input) + " " +
                                                    quote(out) + " --occupied " + quote(occ) + " " + args + " 2>&1");
    const std::string result = line_starting(r.output, "RESULT ");
    ASSERT_FALSE(result.empty()) << "no RESULT line from the reference:\n" << r.output;
    if (result.rfind("RESULT skip", 0) == 0) {
      skipped_.push_back(result);
      return;
    }
    const std::string occupancy = line_starting(r.output, "OCCUPANCY ");
    EXPECT_EQ(occupancy.rfind("OCCUPANCY match", 0), 0u) << "adit's thresholded grid differs: " << occupancy;
    EXPECT_EQ(result.rfind("RESULT pass", 0), 0u) << result;
    std::printf("  %s: %s\n", input.substr(input.rfind('/') + 1).c_str(), result.c_str());
  }

  void report_skips() {
    for (const std::string& s : skipped_) std::printf("  reference skipped: %s\n", s.c_str());
  }

  std::string adit_, script_, dir_;
  std::vector<std::string> skipped_;
};

TEST_F(EsdtScipyTest, MapServerMaps) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing; shared maps not checked";
  const std::vector<std::string> maps = list_dir(data + "/occmaps", ".yaml");
  ASSERT_FALSE(maps.empty()) << "no .yaml in " << data << "/occmaps";
  for (const std::string& map : maps) check(map);
  // The options: unknown as occupied, another resolution, a threshold that leaves nothing
  // occupied. One map is enough for each.
  check(data + "/occmaps/tb3_sandbox.yaml", "--unknown-occupied");
  check(data + "/occmaps/willow-full.yaml", "--resolution 0.25");
  check(data + "/occmaps/depot.yaml", "--threshold 100");  // nothing occupied: +inf everywhere
  report_skips();
}

// A colour map: the grey value is the double-precision channel average, so pixels near the
// thresholds check that both readers average the same way; negate and scale mode too.
TEST_F(EsdtScipyTest, SyntheticColourMaps) {
  std::mt19937 rng(42);
  const int32_t w = 61, h = 37;
  std::vector<uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (auto& c : rgb) c = static_cast<uint8_t>(rng() % 4 == 0 ? 85 + rng() % 10 : rng() % 256);
  ASSERT_TRUE(write_png_rgb(dir_ + "/colour.png", w, h, rgb.data()));
  const std::string base = "image: colour.png\nresolution: 0.07\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.3\n";
  for (const char* extra : {"negate: 0\n", "negate: 1\n", "negate: 0\nmode: scale\n"}) {
    const std::string yaml = dir_ + "/colour.yaml";
    std::FILE* f = std::fopen(yaml.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string text = base + extra;
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    check(yaml);
    check(yaml, "--threshold 40");
  }
  report_skips();
}

TEST_F(EsdtScipyTest, MovingAi2DMaps) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing; shared maps not checked";
  const std::vector<std::string> maps = list_dir(data + "/movingai2d/maps", ".map");
  ASSERT_FALSE(maps.empty());
  for (const std::string& map : maps) check(map);
}

TEST_F(EsdtScipyTest, MovingAi3DMaps) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing; shared maps not checked";
  for (const char* name : {"Simple.3dmap", "Complex.3dmap"}) check(data + "/movingai3d/" + name);
  // A1.3dmap (896 x 390 x 255, 89 M voxels) only on request: the reference needs about 3 min
  // and 5.5 GB for it (it passed, max error 1.5e-5 voxel, on 2026-12-14).
  if (std::getenv("ADIT_ESDT_SCIPY_LARGE") != nullptr) {
    check(data + "/movingai3d/A1.3dmap");
  } else {
    std::printf("  A1.3dmap skipped (set ADIT_ESDT_SCIPY_LARGE=1 to include it)\n");
  }
}

TEST_F(EsdtScipyTest, RandomThreeDGrids) {
  std::mt19937 rng(20261214);
  const GridShape shapes[] = {{13, 11, 6}, {4, 9, 2}, {17, 3, 5}, {1, 1, 2}, {30, 20, 10}};
  int case_index = 0;
  for (GridShape shape : shapes) {
    for (double density : {0.0, 0.05, 0.4, 1.0}) {
      std::vector<uint8_t> occ(shape.voxels());
      for (auto& v : occ) {
        const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        if (u < density) {
          v = static_cast<uint8_t>(71 + rng() % 30);  // occupied at the default threshold
        } else {
          const unsigned r = static_cast<unsigned>(rng() % 10);
          v = r == 0 ? 255 : static_cast<uint8_t>(rng() % 71);  // some unknown, rest free
        }
      }
      const std::string path = dir_ + "/grid" + std::to_string(case_index++) + ".npy";
      ASSERT_TRUE(write_npy_u8(path, shape, occ.data()));
      check(path);
      check(path, "--resolution 0.1 --threshold 40 --unknown-occupied");
    }
  }
}

// The oracle must be able to say no: one voxel off by 1e-3 voxel, or a flipped infinity sign.
TEST_F(EsdtScipyTest, ReferenceDetectsAWrongValue) {
  const GridShape shape{9, 7, 4};
  std::vector<uint8_t> occ(shape.voxels(), 0);
  occ[shape.index({4, 3, 2})] = 100;
  const std::string in = dir_ + "/one.npy", out = dir_ + "/out.npy";
  ASSERT_TRUE(write_npy_u8(in, shape, occ.data()));
  ASSERT_EQ(test::run_command(quote(adit_) + " esdt " + quote(in) + " " + quote(out)).exit_code, 0);
  GridShape got{};
  Expected<std::vector<float>> esdf = read_npy_f32(out, &got);
  ASSERT_TRUE(esdf.has_value()) << esdf.error().message;
  (*esdf)[5] += 1e-3f;
  ASSERT_TRUE(write_npy_f32(out, got, esdf->data()));
  const test::CommandResult r =
      test::run_command("/usr/bin/python3 " + quote(script_) + " " + quote(in) + " " + quote(out) + " 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(line_starting(r.output, "RESULT ").rfind("RESULT fail max_abs_error", 0), 0u) << r.output;
  // All free: the reference wants +inf everywhere; -inf must fail.
  std::fill(occ.begin(), occ.end(), uint8_t{0});
  ASSERT_TRUE(write_npy_u8(in, shape, occ.data()));
  std::vector<float> minus_inf(shape.voxels(), -std::numeric_limits<float>::infinity());
  ASSERT_TRUE(write_npy_f32(out, shape, minus_inf.data()));
  const test::CommandResult s =
      test::run_command("/usr/bin/python3 " + quote(script_) + " " + quote(in) + " " + quote(out) + " 2>&1");
  EXPECT_EQ(line_starting(s.output, "RESULT ").rfind("RESULT fail infinity", 0), 0u) << s.output;
}

// ---- bad input ----------------------------------------------------------------------------

class EsdtCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    adit_ = find_adit();
    if (adit_.empty()) GTEST_SKIP() << "adit program not found (ADIT_BIN unset, not next to the test)";
    dir_ = test::make_temp_dir();
    const uint8_t good[6] = {0, 100, 255, 0, 0, 50};
    ASSERT_TRUE(write_npy_u8(dir_ + "/good.npy", GridShape{3, 2, 1}, good));
  }
  void TearDown() override {
    if (!dir_.empty()) (void)test::run_command("rm -rf " + quote(dir_));
  }
  std::string write(const std::string& name, const std::string& content) {
    const std::string p = dir_ + "/" + name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    std::fwrite(content.data(), 1, content.size(), f);
    std::fclose(f);
    return p;
  }
  static std::string npy_bytes(std::string dict, std::size_t data_bytes) {
    const std::size_t total = (10 + dict.size() + 1 + 63) / 64 * 64;
    dict.append(total - 10 - dict.size() - 1, ' ');
    dict += '\n';
    return std::string("\x93NUMPY\x01\x00", 8) + static_cast<char>(dict.size()) + '\0' + dict +
           std::string(data_bytes, '\0');
  }
  // Expects exit code 2 and exactly one line "adit esdt: ..." containing `expect`.
  void expect_error(const std::string& args, const std::string& expect) {
    SCOPED_TRACE(args);
    const test::CommandResult r = test::run_command("cd " + quote(dir_) + " && " + quote(adit_) + " esdt " + args + " 2>&1");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output.rfind("adit esdt: ", 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.output;
  }
  std::string adit_, dir_;
};

TEST_F(EsdtCliTest, BadInputsGetOneLineAndExitTwo) {
  expect_error("missing.npy out.npy", "missing.npy: cannot open");
  // Arrays adit does not read, with headers as numpy writes them.
  write("f8.npy", npy_bytes("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }", 32));
  expect_error("f8.npy out.npy", "dtype '<f8' is not uint8");
  write("oned.npy", npy_bytes("{'descr': '|u1', 'fortran_order': False, 'shape': (4,), }", 4));
  expect_error("oned.npy out.npy", "1 dimensions");
  uint8_t grid[24] = {};
  grid[1 * 12 + 2 * 4 + 3] = 150;
  ASSERT_TRUE(write_npy_u8(dir_ + "/v150.npy", GridShape{4, 3, 2}, grid));
  expect_error("v150.npy out.npy", "value 150 at index (1, 2, 3)");
  write("img.pgm", std::string("P5 1 1 255\n") + '\0');
  write("bad.yaml", "image: img.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                    "free_thresh: 0.2\ncolour: blue\n");
  expect_error("bad.yaml out.npy", "unknown key 'colour'");
  expect_error("good.npy out.npy --threshold 101", "--threshold '101'");
  expect_error("good.npy out.npy --threshold -1", "--threshold '-1'");
  expect_error("good.npy out.npy --resolution -1", "--resolution '-1'");
  expect_error("good.npy out.npy --resolution nan", "--resolution 'nan'");
  expect_error("good.npy out.npy --repeat 0", "--repeat '0'");
  expect_error("good.npy out.npy --repeat x", "--repeat 'x'");
  expect_error("good.npy", "expected IN and OUT");
  expect_error("good.npy out.npy --frobnicate", "unknown option '--frobnicate'");
  expect_error("good.png out.npy", "unknown input type");
  expect_error("good.npy out.txt", "OUT must be a .npy");
  expect_error("good.npy no/such/dir/out.npy", "no/such/dir/out.npy: cannot write: No such file");
}

TEST_F(EsdtCliTest, RepeatPrintsOneJsonLineAndWritesOutput) {
  const test::CommandResult r =
      test::run_command("cd " + quote(dir_) + " && " + quote(adit_) + " esdt good.npy out.npy --repeat 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(r.output.rfind("{\"median_ms\":", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("\"runs\":5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"shape\":[2,3]"), std::string::npos) << r.output;
  GridShape shape{};
  Expected<std::vector<float>> out = read_npy_f32(dir_ + "/out.npy", &shape);
  ASSERT_TRUE(out.has_value()) << out.error().message;
  EXPECT_EQ(shape, (GridShape{3, 2, 1}));
  // Value 100 at (0, 1) is the only occupied cell (threshold 70; 255 unknown is free).
  EXPECT_FLOAT_EQ((*out)[1], -1.0f);
  EXPECT_FLOAT_EQ((*out)[0], 1.0f);
  EXPECT_FLOAT_EQ((*out)[3], 1.41421356f);
}

TEST_F(EsdtCliTest, HelpExitsZero) {
  const test::CommandResult r = test::run_command(quote(adit_) + " esdt --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("usage: adit esdt IN OUT"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace adit
