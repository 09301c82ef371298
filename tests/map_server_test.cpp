// map_server maps: the pixel statistics published in ../shared/data/SOURCES.md section 4,
// the row flip, negate / scale / raw modes, and bad YAML and images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <cstdio>
#include <string>
#include <vector>

#include "platform/image_io.h"
#include "platform/map_server.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

struct Counts {
  std::size_t occupied = 0, free = 0, unknown = 0, other = 0;
};

Counts count(const OccupancyMap2D& map) {
  Counts c;
  for (uint8_t v : map.occupancy) {
    if (v == 100) ++c.occupied;
    else if (v == 0) ++c.free;
    else if (v == 255) ++c.unknown;
    else ++c.other;
  }
  return c;
}

struct Published {
  const char* name;
  std::size_t occupied, free, unknown;
};

// SOURCES.md section 4. stage_cave gives only its black-pixel count (5270 of 500 x 500,
// strictly binary, so the rest is free and nothing is unknown).
constexpr Published kPublished[] = {
    {"willow-full", 6961, 134715, 165508},
    {"willow-full-0.05", 13459, 549308, 538158},
    {"warehouse", 30951, 1422292, 230801},
    {"tb3_sandbox", 870, 7903, 138683},
    {"stage_cave", 5270, 250000 - 5270, 0},
};

TEST(MapServerSharedData, PixelCountsMatchSources) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing; shared maps not checked";
  for (const Published& p : kPublished) {
    Expected<OccupancyMap2D> map = load_map_server(data + "/occmaps/" + p.name + ".yaml");
    ASSERT_TRUE(map.has_value()) << map.error().message;
    const Counts c = count(*map);
    EXPECT_EQ(c.occupied, p.occupied) << p.name;
    EXPECT_EQ(c.free, p.free) << p.name;
    EXPECT_EQ(c.unknown, p.unknown) << p.name;
    EXPECT_EQ(c.other, 0u) << p.name;
  }
}

TEST(MapServerSharedData, DepotHasNoUnknownBecauseFreeThreshIsAQuarter) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing";
  Expected<OccupancyMap2D> map = load_map_server(data + "/occmaps/depot.yaml");
  ASSERT_TRUE(map.has_value()) << map.error().message;
  const Counts c = count(*map);
  EXPECT_EQ(c.unknown, 0u);
  EXPECT_EQ(c.occupied + c.free, 604u * 307u);
  EXPECT_GT(c.occupied, 0u);
  EXPECT_EQ(map->shape, (GridShape{604, 307, 1}));
}

TEST(MapServerSharedData, WarehouseGeometryAndRowFlip) {
  const std::string data = test::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "ADIT_SHARED_DATA_DIR is not set or missing";
  Expected<OccupancyMap2D> map = load_map_server(data + "/occmaps/warehouse.yaml");
  ASSERT_TRUE(map.has_value()) << map.error().message;
  EXPECT_EQ(map->shape, (GridShape{1006, 1674, 1}));
  EXPECT_DOUBLE_EQ(map->resolution_m, 0.03);
  EXPECT_DOUBLE_EQ(map->origin_m.x(), -15.1);
  EXPECT_DOUBLE_EQ(map->origin_m.y(), -25.0);
  // Independent per-pixel check against the raw image: cell (i, j) = image row H - 1 - j.
  Expected<GrayImage> image = read_pgm(data + "/occmaps/warehouse.pgm");
  ASSERT_TRUE(image.has_value()) << image.error().message;
  const auto w = static_cast<std::size_t>(image->width), h = static_cast<std::size_t>(image->height);
  std::size_t mismatches = 0;
  for (std::size_t row = 0; row < h; ++row) {
    for (std::size_t i = 0; i < w; ++i) {
      const int v = image->value[row * w + i];
      const double p = (255 - v) / 255.0;
      const uint8_t want = p > 0.65 ? 100 : (p < 0.1 ? 0 : 255);
      if (map->occupancy[(h - 1 - row) * w + i] != want) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

// An N x 1 RGBA PNG, built by hand (stored deflate block, own CRC-32 and Adler-32).
std::string rgba_png_row(std::initializer_list<int> px) {
  auto be32 = [](std::string* out, uint32_t v) {
    for (int sh = 24; sh >= 0; sh -= 8) out->push_back(static_cast<char>((v >> sh) & 0xffu));
  };
  auto crc = [](const std::string& b) {
    uint32_t c = 0xffffffffu;
    for (char ch : b) {
      c ^= static_cast<unsigned char>(ch);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
  };
  std::string png("\x89PNG\r\n\x1a\n", 8);
  auto chunk = [&](const char* type, const std::string& data) {
    be32(&png, static_cast<uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    png += body;
    be32(&png, crc(body));
  };
  std::string ihdr;
  be32(&ihdr, static_cast<uint32_t>(px.size() / 4));
  be32(&ihdr, 1);
  ihdr += std::string("\x08\x06\x00\x00\x00", 5);
  chunk("IHDR", ihdr);
  std::string raw(1, '\0');
  for (int v : px) raw.push_back(static_cast<char>(v));
  uint32_t a = 1, b = 0;
  for (char ch : raw) {
    a = (a + static_cast<unsigned char>(ch)) % 65521u;
    b = (b + a) % 65521u;
  }
  std::string z = "\x78\x01\x01";
  z.push_back(static_cast<char>(raw.size()));
  z.push_back('\0');
  z.push_back(static_cast<char>(~raw.size() & 0xff));
  z.push_back('\xff');
  z += raw;
  be32(&z, (b << 16) | a);
  chunk("IDAT", z);
  chunk("IEND", "");
  return png;
}

class MapServerFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::make_temp_dir();
    // 4 x 2 image, top row first: 0 (black), 100, 205, 254 / 255, 128, 60, 250.
    write("img.pgm", std::string("P5\n4 2\n255\n") + bytes({0, 100, 205, 254, 255, 128, 60, 250}));
  }
  void TearDown() override { (void)test::run_command("rm -rf '" + dir_ + "'"); }
  static std::string bytes(std::initializer_list<int> values) {
    std::string s;
    for (int v : values) s.push_back(static_cast<char>(v));
    return s;
  }
  std::string write(const std::string& name, const std::string& content) {
    const std::string p = dir_ + "/" + name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    std::fwrite(content.data(), 1, content.size(), f);
    std::fclose(f);
    return p;
  }
  std::string yaml(const std::string& body) { return write("m.yaml", body); }
  std::string error_of(const std::string& body) {
    Expected<OccupancyMap2D> r = load_map_server(yaml(body));
    EXPECT_FALSE(r.has_value()) << body;
    return r.has_value() ? "" : r.error().message;
  }
  static constexpr const char* kBase =
      "image: img.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::string dir_;
};

TEST_F(MapServerFiles, TrinaryWithCommentsQuotesAndRelativeImage) {
  const std::string body =
      "# a comment line\n"
      "image: \"img.pgm\"   # trailing comment\n"
      "resolution: 0.5\n"
      "origin: [ 1.0 , -2.0,0 ]\n"
      "\n"
      "negate: 0\n"
      "occupied_thresh: 0.65\n"
      "free_thresh: '0.196'\n"
      "mode: trinary\n";
  // Loaded by an absolute path from a different working directory: the image is found
  // next to the YAML, not in the current directory.
  Expected<OccupancyMap2D> r = load_map_server(yaml(body));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->shape, (GridShape{4, 2, 1}));
  EXPECT_DOUBLE_EQ(r->resolution_m, 0.5);
  EXPECT_DOUBLE_EQ(r->origin_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(r->origin_m.y(), -2.0);
  // p = (255 - v)/255: 0 -> 1.0 occ; 100 -> 0.608 unknown; 205 -> 0.196 unknown (not < 0.196);
  // 254 -> 0.004 free; 255 -> 0 free; 128 -> 0.498 unknown; 60 -> 0.765 occ; 250 -> free.
  // Grid row 0 is the bottom image row.
  EXPECT_EQ(r->occupancy, (std::vector<uint8_t>{0, 255, 100, 0, 100, 255, 255, 0}));
}

TEST_F(MapServerFiles, NegateInvertsTheGreyValue) {
  std::string body = kBase;
  body.replace(body.find("negate: 0"), 9, "negate: 1");
  Expected<OccupancyMap2D> r = load_map_server(yaml(body));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  // p = v/255: bottom row 255 -> occ, 128 -> unknown, 60 -> 0.235 unknown, 250 -> occ;
  // top row 0 -> free, 100 -> 0.392 unknown, 205 -> 0.804 occ, 254 -> occ.
  EXPECT_EQ(r->occupancy, (std::vector<uint8_t>{100, 255, 255, 100, 0, 255, 100, 100}));
}

TEST_F(MapServerFiles, ScaleModeAndAlphaUnknown) {
  std::string body = std::string(kBase) + "mode: scale\n";
  Expected<OccupancyMap2D> r = load_map_server(yaml(body));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  // In between: round(99 (p - 0.196) / (0.65 - 0.196)).
  auto scaled = [](int v) {
    const double p = (255 - v) / 255.0;
    return static_cast<uint8_t>(std::lround(99.0 * (p - 0.196) / (0.65 - 0.196)));
  };
  EXPECT_EQ(r->occupancy, (std::vector<uint8_t>{0, scaled(128), 100, 0, 100, scaled(100), scaled(205), 0}));
  // An RGBA image: alpha < 255 is unknown in scale mode. Trinary mode averages alpha in
  // with the colour (nav2): black opaque (0+0+0+255)/4 -> p = 0.75 occupied; white fully
  // transparent (765 + 0)/4 = 191.25 -> p = 0.25 unknown; white opaque -> free.
  write("rgba.png", rgba_png_row({0, 0, 0, 255, 0, 0, 0, 254, 255, 255, 255, 0, 255, 255, 255, 255}));
  std::string png_body = body;
  png_body.replace(0, std::string("image: img.pgm").size(), "image: rgba.png");
  Expected<OccupancyMap2D> p = load_map_server(yaml(png_body));
  ASSERT_TRUE(p.has_value()) << p.error().message;
  EXPECT_EQ(p->occupancy, (std::vector<uint8_t>{100, 255, 255, 0}));
  png_body.replace(png_body.find("mode: scale"), 11, "mode: trinary");
  Expected<OccupancyMap2D> t = load_map_server(yaml(png_body));
  ASSERT_TRUE(t.has_value()) << t.error().message;
  EXPECT_EQ(t->occupancy, (std::vector<uint8_t>{100, 100, 255, 0}));
}

TEST_F(MapServerFiles, ColourIsAveragedInDoublePrecision) {
  // (89 + 89 + 90) / 3 = 89.33 -> p = 0.6497, not above 0.65: unknown (a floor average of 89
  // would give p = 0.651, occupied). (88 + 89 + 89) / 3 = 88.67 -> p = 0.652: occupied.
  const std::vector<uint8_t> rgb = {89, 89, 90, 88, 89, 89};
  ASSERT_TRUE(write_png_rgb(dir_ + "/rgb.png", 2, 1, rgb.data()));
  std::string body = kBase;
  body.replace(0, std::string("image: img.pgm").size(), "image: rgb.png");
  Expected<OccupancyMap2D> r = load_map_server(yaml(body));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->occupancy, (std::vector<uint8_t>{255, 100}));
}

TEST_F(MapServerFiles, RawModePassesValuesAndRejectsNonOccupancy) {
  write("raw.pgm", std::string("P5\n3 1\n255\n") + bytes({0, 100, 255}));
  std::string body = std::string(kBase) + "mode: raw\n";
  body.replace(0, std::string("image: img.pgm").size(), "image: raw.pgm");
  Expected<OccupancyMap2D> r = load_map_server(yaml(body));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->occupancy, (std::vector<uint8_t>{0, 100, 255}));
  write("raw.pgm", std::string("P5\n3 1\n255\n") + bytes({0, 150, 255}));
  const std::string message = error_of(body);
  EXPECT_NE(message.find("column 1"), std::string::npos) << message;
  EXPECT_NE(message.find("value 150"), std::string::npos) << message;
}

TEST_F(MapServerFiles, BadYamlNamesTheKeyOrValue) {
  const std::string base = kBase;
  auto without = [&](const std::string& key) {
    std::string b = base;
    const std::size_t at = b.find(key + ":");
    b.erase(at, b.find('\n', at) - at + 1);
    return b;
  };
  EXPECT_NE(error_of(base + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(error_of(base + "colour: red\n").find("m.yaml:7"), std::string::npos);
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    const std::string m = error_of(without(key));
    EXPECT_NE(m.find(std::string("missing required key '") + key + "'"), std::string::npos) << m;
  }
  EXPECT_NE(error_of(base + "resolution: 2\n").find("duplicate key 'resolution'"), std::string::npos);
  std::string b = base;
  b.replace(b.find("0.5"), 3, "-1");
  EXPECT_NE(error_of(b).find("resolution '-1'"), std::string::npos);
  b = base;
  b.replace(b.find("0.5"), 3, "abc");
  EXPECT_NE(error_of(b).find("resolution 'abc'"), std::string::npos);
  b = base;
  b.replace(b.find("[1.0, -2.0, 0.0]"), 16, "[1.0, -2.0]");
  EXPECT_NE(error_of(b).find("3 numbers"), std::string::npos);
  b = base;
  b.replace(b.find("[1.0, -2.0, 0.0]"), 16, "[1.0, x, 0]");
  EXPECT_NE(error_of(b).find("origin item 'x'"), std::string::npos);
  b = base;
  b.replace(b.find("[1.0, -2.0, 0.0]"), 16, "[1.0, 2.0, 0.5]");
  EXPECT_NE(error_of(b).find("yaw"), std::string::npos);
  b = base;
  b.replace(b.find("negate: 0"), 9, "negate: 2");
  EXPECT_NE(error_of(b).find("negate '2'"), std::string::npos);
  b = base;
  b.replace(b.find("0.65"), 4, "1.5");
  EXPECT_NE(error_of(b).find("occupied_thresh '1.5'"), std::string::npos);
  b = base;
  b.replace(b.find("0.196"), 5, "0.7");
  EXPECT_NE(error_of(b).find("must be below occupied_thresh"), std::string::npos);
  EXPECT_NE(error_of(base + "mode: fancy\n").find("mode 'fancy'"), std::string::npos);
  // Not YAML, or not map_server's flat mapping: yaml-cpp's error, with the file and line.
  EXPECT_NE(error_of(base + "just text\n").find("m.yaml:7: "), std::string::npos) << error_of(base + "just text\n");
  EXPECT_NE(error_of(base + "  nested: 1\n").find(": YAML: "), std::string::npos) << error_of(base + "  nested: 1\n");
  EXPECT_NE(error_of(base + "extra:\n  nested: 1\n").find("unknown key 'extra'"), std::string::npos);
  EXPECT_NE(error_of("- a\n- b\n").find("expected a YAML mapping"), std::string::npos);
  const std::string garbage = error_of(std::string("image: \x01\xff\x7f.pgm\nresolution: \x02\n") + "origin: [0, 0, 0]\n");
  EXPECT_EQ(garbage.find('\x02'), std::string::npos) << "raw bytes echoed: " << garbage;
}

// The forms real map files use, which the hand-written reader refused: block lists,
// comments everywhere, quoted paths and numbers, a document marker.
TEST_F(MapServerFiles, AcceptsTheYamlThatRealMapFilesUse) {
  write("img.pgm", std::string("P5\n2 1\n255\n") + std::string("\x00\xff", 2));
  write("forms.yaml",
        "%YAML 1.2\n---\n# a map\nimage: \"img.pgm\"   # quoted\nresolution: '0.05'\norigin:\n  - -1.5\n"
        "  - 2.0\n  - 0.0\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n...\n");
  Expected<OccupancyMap2D> m = load_map_server(dir_ + "/forms.yaml");
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_EQ(m->shape.nx, 2);
  EXPECT_DOUBLE_EQ(m->resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(m->origin_m.x(), -1.5);
}

TEST_F(MapServerFiles, BadImageNamesTheImage) {
  std::string body = kBase;
  body.replace(0, std::string("image: img.pgm").size(), "image: nothere.pgm");
  std::string m = error_of(body);
  EXPECT_NE(m.find("nothere.pgm"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
  write("p2.pgm", "P2\n1 1\n255\n0\n");
  body = kBase;
  body.replace(0, std::string("image: img.pgm").size(), "image: p2.pgm");
  m = error_of(body);
  EXPECT_NE(m.find("'P2' is not supported"), std::string::npos) << m;
  EXPECT_NE(load_map_server(dir_ + "/none.yaml").error().message.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace adit
