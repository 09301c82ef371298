// .npy reader/writer: roundtrips, numpy interoperability, and every rejection path.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "platform/npy.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

class NpyTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { (void)test::run_command("rm -rf '" + dir_ + "'"); }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  // Writes a .npy with version `major`, the given header text (padded as numpy would
  // unless `pad` is false) and raw data bytes.
  std::string write_raw(const std::string& name, const std::string& dict, const std::string& data,
                        int major = 1, bool pad = true) {
    std::string header = dict;
    const std::size_t prefix = major == 1 ? 10 : 12;
    if (pad) {
      std::size_t total = prefix + header.size() + 1;
      total = (total + 63) / 64 * 64;
      header.append(total - prefix - header.size() - 1, ' ');
      header += '\n';
    }
    std::string bytes("\x93NUMPY", 6);
    bytes += static_cast<char>(major);
    bytes += '\0';
    const std::size_t len = header.size();
    bytes += static_cast<char>(len & 0xff);
    bytes += static_cast<char>((len >> 8) & 0xff);
    if (major != 1) {
      bytes += static_cast<char>((len >> 16) & 0xff);
      bytes += static_cast<char>((len >> 24) & 0xff);
    }
    bytes += header;
    bytes += data;
    const std::string p = path(name);
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  std::string dir_;
};

bool have_numpy() { return test::run_command("/usr/bin/python3 -c 'import numpy' 2>/dev/null").exit_code == 0; }

std::string error_of_u8(const std::string& p) {
  Expected<NpyU8> r = read_npy_u8(p);
  EXPECT_FALSE(r.has_value());
  return r.has_value() ? "" : r.error().message;
}

TEST_F(NpyTest, RoundtripU8TwoAndThreeD) {
  std::mt19937 rng(7);
  for (GridShape shape : {GridShape{5, 3, 1}, GridShape{1, 1, 1}, GridShape{4, 3, 2}, GridShape{17, 1, 9}}) {
    std::vector<uint8_t> data(shape.voxels());
    for (auto& v : data) v = static_cast<uint8_t>(rng() % 256);
    const std::string p = path("u8.npy");
    ASSERT_TRUE(write_npy_u8(p, shape, data.data()));
    Expected<NpyU8> back = read_npy_u8(p);
    ASSERT_TRUE(back.has_value()) << back.error().message;
    EXPECT_EQ(back->shape, shape);
    EXPECT_EQ(back->data, data);
  }
}

TEST_F(NpyTest, RoundtripF32KeepsBitsIncludingInfinities) {
  const GridShape shape{3, 2, 2};
  std::vector<float> data = {0.0f, -0.0f, 1.5f, -2.25f, 1e30f, -1e-30f,
                             std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                             3.0f, 4.0f, 5.0f, 6.0f};
  const std::string p = path("f.npy");
  ASSERT_TRUE(write_npy_f32(p, shape, data.data()));
  GridShape got{};
  Expected<std::vector<float>> back = read_npy_f32(p, &got);
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(got, shape);
  ASSERT_EQ(back->size(), data.size());
  EXPECT_EQ(std::memcmp(back->data(), data.data(), data.size() * sizeof(float)), 0);
}

TEST_F(NpyTest, HeaderIsPaddedTo64BytesAndTwoDWhenNzIsOne) {
  const GridShape shape{7, 5, 1};
  std::vector<float> data(shape.voxels(), 1.0f);
  const std::string p = path("a.npy");
  ASSERT_TRUE(write_npy_f32(p, shape, data.data()));
  std::string bytes;
  std::FILE* f = std::fopen(p.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, n);
  std::fclose(f);
  const std::size_t header_len = static_cast<std::size_t>(static_cast<unsigned char>(bytes[8])) |
                                 (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_EQ(bytes[10 + header_len - 1], '\n');
  EXPECT_NE(bytes.find("'shape': (5, 7)"), std::string::npos);
  EXPECT_EQ(bytes.size(), 10 + header_len + data.size() * 4);
}

TEST_F(NpyTest, AcceptsKeysInAnyOrderVersionsTwoAndThreeAndOddWhitespace) {
  const std::string data = "\x01\x02\x03\x04\x05\x06";
  for (int major : {1, 2, 3}) {
    const std::string p = write_raw("v.npy", "{ \"shape\" :(2,3 ) ,'fortran_order':False,  'descr':'<u1'}", data, major);
    Expected<NpyU8> r = read_npy_u8(p);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    EXPECT_EQ(r->shape, (GridShape{3, 2, 1}));
    EXPECT_EQ(r->data[5], 6);
  }
  // Unpadded header (some writers) is fine too.
  const std::string p = write_raw("np.npy", "{'descr': '|u1', 'fortran_order': False, 'shape': (1, 2, 3), }", data, 1, false);
  Expected<NpyU8> r = read_npy_u8(p);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->shape, (GridShape{3, 2, 1}));
}

struct BadCase {
  const char* dict;
  std::size_t data_bytes;
  const char* expect;  // substring of the error
};

TEST_F(NpyTest, RejectsBadHeadersNamingTheFileAndTheProblem) {
  const BadCase cases[] = {
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 48, "dtype '<f8' is not uint8"},
      {"{'descr': '|i1', 'fortran_order': False, 'shape': (2, 3), }", 6, "dtype '|i1' is not uint8"},
      {"{'descr': '|u1', 'fortran_order': True, 'shape': (2, 3), }", 6, "fortran_order True"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (6,), }", 6, "1 dimensions"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (1, 1, 2, 3), }", 6, "4 dimensions"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (), }", 1, "0 dimensions"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (0, 3), }", 0, "zero dimension"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (-2, 3), }", 6, "negative"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), }", 5, "truncated data"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), }", 7, "1 trailing bytes"},
      {"{'descr': '|u1', 'fortran_order': False}", 6, "missing 'shape'"},
      {"{'descr': '|u1', 'shape': (2, 3)}", 6, "missing 'fortran_order'"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), 'extra': 1}", 6, "unknown key 'extra'"},
      {"{'descr': '|u1', 'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)}", 6, "duplicate key 'descr'"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2 3)}", 6, "'shape' is not a tuple"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)} junk", 6, "after the closing"},
      {"'descr': '|u1'", 6, "expected '{'"},
      {"{'descr': '|u1', 'fortran_order': Maybe, 'shape': (2, 3)}", 6, "not True or False"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (99999999999, 3)}", 6, "above 2^31"},
  };
  for (const BadCase& c : cases) {
    const std::string p = write_raw("bad.npy", c.dict, std::string(c.data_bytes, '\0'));
    const std::string message = error_of_u8(p);
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.dict << " -> " << message;
    EXPECT_EQ(message.rfind(p, 0), 0u) << "error must start with the file name: " << message;
  }
}

TEST_F(NpyTest, RejectsBadFilesAndDtypesForFloat) {
  EXPECT_NE(error_of_u8(path("missing.npy")).find("cannot open"), std::string::npos);
  {
    const std::string p = path("magic.npy");
    std::ofstream(p, std::ios::binary) << "PK\x03\x04 not a npy at all";
    EXPECT_NE(error_of_u8(p).find("bad magic"), std::string::npos);
  }
  {
    std::string p = write_raw("v9.npy", "{'descr': '|u1', 'fortran_order': False, 'shape': (1, 1)}", "x", 9);
    EXPECT_NE(error_of_u8(p).find("version 9.0"), std::string::npos);
  }
  {
    // Declared header length runs past the end of the file.
    const std::string p = path("short.npy");
    std::string bytes("\x93NUMPY\x01\x00\xff\x00{'descr'", 18);
    std::ofstream(p, std::ios::binary) << bytes;
    EXPECT_NE(error_of_u8(p).find("truncated .npy header"), std::string::npos);
  }
  {
    const std::string p = path("long.npy");
    std::string bytes("\x93NUMPY\x02\x00\x00\x00\x10\x00", 12);  // 1 MiB header
    std::ofstream(p, std::ios::binary) << bytes;
    EXPECT_NE(error_of_u8(p).find("too long"), std::string::npos);
  }
  GridShape shape{};
  {
    const std::string p = write_raw("be.npy", "{'descr': '>f4', 'fortran_order': False, 'shape': (1, 1)}", "abcd");
    Expected<std::vector<float>> r = read_npy_f32(p, &shape);
    ASSERT_FALSE(r.has_value());
    EXPECT_NE(r.error().message.find("big-endian"), std::string::npos) << r.error().message;
  }
  {
    const std::string p = write_raw("u8.npy", "{'descr': '|u1', 'fortran_order': False, 'shape': (1, 1)}", "a");
    Expected<std::vector<float>> r = read_npy_f32(p, &shape);
    ASSERT_FALSE(r.has_value());
    EXPECT_NE(r.error().message.find("dtype '|u1' is not float32"), std::string::npos) << r.error().message;
  }
  {
    const std::string p = write_raw("f8.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2)}", "abcdefgh");
    Expected<std::vector<float>> r = read_npy_f32(p, &shape);
    ASSERT_FALSE(r.has_value());
    EXPECT_NE(r.error().message.find("truncated data"), std::string::npos) << r.error().message;
  }
}

TEST_F(NpyTest, WriterRejectsEmptyShapeAndUnwritablePath) {
  const uint8_t one = 1;
  EXPECT_FALSE(write_npy_u8(path("e.npy"), GridShape{0, 1, 1}, &one));
  EXPECT_FALSE(write_npy_u8(dir_ + "/no/such/dir/x.npy", GridShape{1, 1, 1}, &one));
}

TEST_F(NpyTest, NumpyReadsWhatWeWriteAndWeReadWhatNumpyWrites) {
  if (!have_numpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is not available";
  const GridShape s3{4, 3, 2};
  std::vector<float> f(s3.voxels());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = static_cast<float>(i) * 0.5f - 3.0f;
  std::vector<uint8_t> u(GridShape{5, 2, 1}.voxels());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = static_cast<uint8_t>(i * 25);
  ASSERT_TRUE(write_npy_f32(path("ours_f.npy"), s3, f.data()));
  ASSERT_TRUE(write_npy_u8(path("ours_u.npy"), GridShape{5, 2, 1}, u.data()));
  const std::string script =
      "import numpy as np, sys\n"
      "d = sys.argv[1]\n"
      "a = np.load(d + '/ours_f.npy')\n"
      "assert a.dtype == np.float32 and a.shape == (2, 3, 4), (a.dtype, a.shape)\n"
      "assert np.array_equal(a.ravel(), np.arange(24, dtype=np.float32) * 0.5 - 3.0)\n"
      "b = np.load(d + '/ours_u.npy')\n"
      "assert b.dtype == np.uint8 and b.shape == (2, 5) and b[1, 4] == 225, (b.dtype, b.shape)\n"
      "np.save(d + '/np_u.npy', (np.arange(60) % 256).astype(np.uint8).reshape(3, 4, 5))\n"
      "np.save(d + '/np_f.npy', np.linspace(-1, 1, 12, dtype=np.float32).reshape(3, 4))\n"
      "np.save(d + '/np_f8.npy', np.zeros((2, 2)))\n"
      "np.save(d + '/np_fortran.npy', np.asfortranarray(np.zeros((2, 3), dtype=np.uint8)))\n"
      "print('ok')\n";
  std::ofstream(path("check.py")) << script;
  test::CommandResult r = test::run_command("/usr/bin/python3 '" + path("check.py") + "' '" + dir_ + "' 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Expected<NpyU8> nu = read_npy_u8(path("np_u.npy"));
  ASSERT_TRUE(nu.has_value()) << nu.error().message;
  EXPECT_EQ(nu->shape, (GridShape{5, 4, 3}));
  for (std::size_t i = 0; i < 60; ++i) EXPECT_EQ(nu->data[i], i);
  GridShape fs{};
  Expected<std::vector<float>> nf = read_npy_f32(path("np_f.npy"), &fs);
  ASSERT_TRUE(nf.has_value()) << nf.error().message;
  EXPECT_EQ(fs, (GridShape{4, 3, 1}));
  EXPECT_FLOAT_EQ((*nf)[0], -1.0f);
  EXPECT_FLOAT_EQ((*nf)[11], 1.0f);
  Expected<std::vector<float>> f8 = read_npy_f32(path("np_f8.npy"), &fs);
  ASSERT_FALSE(f8.has_value());
  EXPECT_NE(f8.error().message.find("'<f8'"), std::string::npos);
  EXPECT_NE(error_of_u8(path("np_fortran.npy")).find("fortran_order True"), std::string::npos);
}

}  // namespace
}  // namespace adit
