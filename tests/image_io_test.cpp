// PGM and PNG reading, PNG writing. The PNGs under test are built here byte by byte
// (stored deflate blocks, own CRC and Adler), so the reader is checked against an encoder
// it shares no code with.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <cstdio>
#include <string>
#include <vector>

#include "platform/image_io.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

uint32_t crc32(const std::string& bytes) {
  uint32_t crc = 0xffffffffu;
  for (char ch : bytes) {
    const auto b = static_cast<unsigned char>(ch);
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

void put_be32(std::string* out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<char>((v >> s) & 0xffu));
}

void chunk(std::string* png, const char* type, const std::string& data) {
  put_be32(png, static_cast<uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  *png += body;
  put_be32(png, crc32(body));
}

// zlib stream of stored (uncompressed) deflate blocks.
std::string zlib_stored(const std::string& raw) {
  std::string z = "\x78\x01";
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n == raw.size();
    z.push_back(last ? '\x01' : '\x00');
    z.push_back(static_cast<char>(n & 0xff));
    z.push_back(static_cast<char>(n >> 8));
    z.push_back(static_cast<char>(~n & 0xff));
    z.push_back(static_cast<char>((~n >> 8) & 0xff));
    z += raw.substr(pos, n);
    pos += n;
  } while (pos < raw.size());
  uint32_t a = 1, b = 0;
  for (char ch : raw) {
    const auto c = static_cast<unsigned char>(ch);
    a = (a + c) % 65521u;
    b = (b + a) % 65521u;
  }
  put_be32(&z, (b << 16) | a);
  return z;
}

// `rows` are the packed scanlines without filter bytes.
std::string make_png(uint32_t w, uint32_t h, int bit_depth, int colour_type, const std::vector<std::string>& rows,
                     const std::string& plte = "", const std::string& trns = "") {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_be32(&ihdr, w);
  put_be32(&ihdr, h);
  ihdr.push_back(static_cast<char>(bit_depth));
  ihdr.push_back(static_cast<char>(colour_type));
  ihdr += std::string("\0\0\0", 3);
  chunk(&png, "IHDR", ihdr);
  if (!plte.empty()) chunk(&png, "PLTE", plte);
  if (!trns.empty()) chunk(&png, "tRNS", trns);
  std::string raw;
  for (const std::string& r : rows) raw += '\0' + r;
  chunk(&png, "IDAT", zlib_stored(raw));
  chunk(&png, "IEND", "");
  return png;
}

// Peak resident set of this process so far, in kB.
long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

std::string bytes(std::initializer_list<int> values) {
  std::string s;
  for (int v : values) s.push_back(static_cast<char>(v));
  return s;
}

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { (void)test::run_command("rm -rf '" + dir_ + "'"); }
  std::string write(const std::string& name, const std::string& content) {
    const std::string p = dir_ + "/" + name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    std::fwrite(content.data(), 1, content.size(), f);
    std::fclose(f);
    return p;
  }
  std::string dir_;
};

std::string pgm_error(const std::string& p) {
  Expected<GrayImage> r = read_pgm(p);
  EXPECT_FALSE(r.has_value());
  return r.has_value() ? "" : r.error().message;
}

TEST_F(ImageIoTest, PgmWithCommentsBetweenTokens) {
  const std::string p = write("a.pgm", "P5\n# CREATOR: GIMP\n3 # width\n2\n# maxval next\n255\n" + bytes({0, 1, 2, 253, 254, 255}));
  Expected<GrayImage> r = read_pgm(p);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->width, 3);
  EXPECT_EQ(r->height, 2);
  EXPECT_EQ(r->value, (std::vector<uint8_t>{0, 1, 2, 253, 254, 255}));
  EXPECT_TRUE(r->alpha.empty());
  EXPECT_TRUE(r->rgb_sum.empty());
  // The one whitespace byte after maxval may be a space, and raster bytes may look like
  // whitespace or '#': they are data.
  const std::string q = write("b.pgm", "P5 2 1 255 " + bytes({'\n', '#'}));
  Expected<GrayImage> s = read_gray_image(q);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->value, (std::vector<uint8_t>{'\n', '#'}));
}

TEST_F(ImageIoTest, PgmRejectsOtherFormatsAndBadHeaders) {
  EXPECT_NE(pgm_error(write("p2.pgm", "P2\n2 1\n255\n0 255\n")).find("'P2' is not supported"), std::string::npos);
  EXPECT_NE(pgm_error(write("p6.pgm", "P6\n1 1\n255\nabc")).find("'P6' is not supported"), std::string::npos);
  EXPECT_NE(pgm_error(write("m.pgm", "P5\n2 1\n65535\n" + std::string(4, '\0'))).find("maxval 65535"), std::string::npos);
  EXPECT_NE(pgm_error(write("m1.pgm", "P5\n2 1\n15\n" + std::string(2, '\0'))).find("maxval 15"), std::string::npos);
  EXPECT_NE(pgm_error(write("t.pgm", "P5\n3 2\n255\nabc")).find("truncated"), std::string::npos);
  EXPECT_NE(pgm_error(write("x.pgm", "P5\n1 1\n255\nab")).find("1 trailing bytes"), std::string::npos);
  EXPECT_NE(pgm_error(write("w.pgm", "P5\nx 1\n255\na")).find("width"), std::string::npos);
  EXPECT_NE(pgm_error(write("h.pgm", "P5\n1\n")).find("height"), std::string::npos);
  EXPECT_NE(pgm_error(write("z.pgm", "P5\n0 1\n255\n")).find("width"), std::string::npos);
  EXPECT_NE(pgm_error(write("n.pgm", "P5\n1 1\n255")).find("no whitespace byte"), std::string::npos);
  EXPECT_NE(pgm_error(write("e.pgm", "")).find("not a PGM"), std::string::npos);
  EXPECT_NE(pgm_error(dir_ + "/missing.pgm").find("cannot open"), std::string::npos);
}

TEST_F(ImageIoTest, PngGreyAndLowBitGreyAreExpanded) {
  const std::string p = write("g.png", make_png(3, 2, 8, 0, {bytes({0, 128, 255}), bytes({1, 2, 3})}));
  Expected<GrayImage> r = read_png(p);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->width, 3);
  EXPECT_EQ(r->height, 2);
  EXPECT_EQ(r->value, (std::vector<uint8_t>{0, 128, 255, 1, 2, 3}));
  EXPECT_TRUE(r->alpha.empty());
  // 1-bit grey: 0b10100000 -> 255, 0, 255 (0 and 1 expand to 0 and 255).
  Expected<GrayImage> b = read_gray_image(write("b.png", make_png(3, 1, 1, 0, {bytes({0xa0})})));
  ASSERT_TRUE(b.has_value()) << b.error().message;
  EXPECT_EQ(b->value, (std::vector<uint8_t>{255, 0, 255}));
  // 16-bit grey keeps the high byte.
  Expected<GrayImage> s = read_png(write("s.png", make_png(2, 1, 16, 0, {bytes({0x12, 0x34, 0xff, 0x01})})));
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(s->value, (std::vector<uint8_t>{0x12, 0xff}));
}

TEST_F(ImageIoTest, PngColourIsChannelAverageAndAlphaIsKept) {
  Expected<GrayImage> rgb = read_png(write("rgb.png", make_png(2, 1, 8, 2, {bytes({10, 20, 31, 255, 255, 254})})));
  ASSERT_TRUE(rgb.has_value()) << rgb.error().message;
  EXPECT_EQ(rgb->value, (std::vector<uint8_t>{20, 254}));  // (10+20+31)/3 = 20, 764/3 = 254
  EXPECT_EQ(rgb->rgb_sum, (std::vector<uint16_t>{61, 764}));
  EXPECT_TRUE(rgb->alpha.empty());
  Expected<GrayImage> rgba = read_png(write("rgba.png", make_png(2, 1, 8, 6, {bytes({0, 0, 0, 255, 90, 90, 90, 7})})));
  ASSERT_TRUE(rgba.has_value()) << rgba.error().message;
  EXPECT_EQ(rgba->value, (std::vector<uint8_t>{0, 90}));
  EXPECT_EQ(rgba->alpha, (std::vector<uint8_t>{255, 7}));
  EXPECT_EQ(rgba->rgb_sum, (std::vector<uint16_t>{0, 270}));
  Expected<GrayImage> ga = read_png(write("ga.png", make_png(2, 1, 8, 4, {bytes({200, 0, 100, 255})})));
  ASSERT_TRUE(ga.has_value()) << ga.error().message;
  EXPECT_EQ(ga->value, (std::vector<uint8_t>{200, 100}));
  EXPECT_EQ(ga->alpha, (std::vector<uint8_t>{0, 255}));
  EXPECT_TRUE(ga->rgb_sum.empty());  // grey + alpha is not colour
}

TEST_F(ImageIoTest, PngPaletteWithTransparency) {
  // 2-bit palette: entries 0 = black, 1 = (30, 60, 90), 2 = white; entry 1 half transparent.
  const std::string plte = bytes({0, 0, 0, 30, 60, 90, 255, 255, 255});
  const std::string trns = bytes({255, 128});
  // Pixels 0, 1, 2, 1 -> 0b00011001 = 0x19.
  Expected<GrayImage> r = read_png(write("p.png", make_png(4, 1, 2, 3, {bytes({0x19})}, plte, trns)));
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->value, (std::vector<uint8_t>{0, 60, 255, 60}));
  EXPECT_EQ(r->rgb_sum, (std::vector<uint16_t>{0, 180, 765, 180}));
  EXPECT_EQ(r->alpha, (std::vector<uint8_t>{255, 128, 255, 128}));
}

TEST_F(ImageIoTest, CorruptPngIsAnErrorNotACrash) {
  std::string good = make_png(3, 2, 8, 0, {bytes({0, 128, 255}), bytes({1, 2, 3})});
  // Truncated in the middle of IDAT.
  std::string cut = good.substr(0, good.size() - 20);
  Expected<GrayImage> a = read_png(write("cut.png", cut));
  ASSERT_FALSE(a.has_value());
  EXPECT_NE(a.error().message.find("PNG error"), std::string::npos) << a.error().message;
  // Bad IHDR CRC.
  std::string bad = good;
  bad[29] = static_cast<char>(bad[29] ^ 0x55);
  Expected<GrayImage> b = read_png(write("crc.png", bad));
  ASSERT_FALSE(b.has_value());
  EXPECT_NE(b.error().message.find("crc.png"), std::string::npos);
  // Not a PNG at all.
  Expected<GrayImage> c = read_png(write("text.png", "hello, this is not a png file"));
  ASSERT_FALSE(c.has_value());
  Expected<GrayImage> d = read_gray_image(write("text.bin", "hello"));
  ASSERT_FALSE(d.has_value());
  EXPECT_NE(d.error().message.find("unknown signature"), std::string::npos);
  // Many corrupt variants: flip each byte once; none may crash.
  for (std::size_t i = 8; i < good.size(); ++i) {
    std::string v = good;
    v[i] = static_cast<char>(v[i] ^ 0xff);
    (void)read_png(write("flip.png", v));
  }
}

// Up to 2^20 pixels a side are read, from PGM and PNG alike; a longer side is refused at the
// header, before any row is decoded, with the limit in the message.
TEST_F(ImageIoTest, ImageSideIsLimitedTo2To20) {
  Expected<GrayImage> taller = read_png(write("taller.png", make_png(1, (1u << 20) + 1, 8, 0, {bytes({7})})));
  ASSERT_FALSE(taller.has_value());
  EXPECT_NE(taller.error().message.find("height exceeds"), std::string::npos) << taller.error().message;
  EXPECT_NE(taller.error().message.find("1048576 pixels a side"), std::string::npos) << taller.error().message;
  Expected<GrayImage> wider = read_gray_image(write("wider.png", make_png((1u << 20) + 1, 1, 8, 0, {bytes({7})})));
  ASSERT_FALSE(wider.has_value());
  EXPECT_NE(wider.error().message.find("width exceeds"), std::string::npos) << wider.error().message;
  Expected<GrayImage> wide = read_png(write("wide.png", make_png(1u << 20, 1, 8, 0, {std::string(1u << 20, 'a')})));
  ASSERT_TRUE(wide.has_value()) << wide.error().message;
  EXPECT_EQ(wide->width, 1 << 20);

  EXPECT_TRUE(read_pgm(write("w.pgm", "P5\n1048576 1\n255\n" + std::string(1u << 20, 'a'))).has_value());
  EXPECT_NE(pgm_error(write("w1.pgm", "P5\n1048577 1\n255\na")).find("up to 1048576"), std::string::npos);
  EXPECT_NE(pgm_error(write("h1.pgm", "P5\n1 1048577\n255\na")).find("height"), std::string::npos);
}

// Only IHDR, PLTE, tRNS, IDAT and IEND are read: other chunks are skipped and change no value,
// and a text chunk whose length field claims 1 GB is not allocated (libpng would clear that
// much after only a warning: the fuzz_png regression input, 66 bytes, took 1.8 s).
TEST_F(ImageIoTest, PngAncillaryChunksAreSkipped) {
  const std::string good = make_png(3, 1, 8, 0, {bytes({0, 128, 255})});
  const std::size_t after_ihdr = 8 + 12 + 13;
  std::string text;
  chunk(&text, "tEXt", std::string("Comment\0made by a test", 23));
  chunk(&text, "gAMA", bytes({0, 0, 0x3a, 0x98}));
  Expected<GrayImage> with_text = read_png(write("text.png", good.substr(0, after_ihdr) + text + good.substr(after_ihdr)));
  ASSERT_TRUE(with_text.has_value()) << with_text.error().message;
  EXPECT_EQ(with_text->value, (std::vector<uint8_t>{0, 128, 255}));

  std::string huge = good.substr(0, after_ihdr);
  put_be32(&huge, 1u << 30);
  huge += "zTXtComment";
  const long peak_before_kb = peak_rss_kb();
  Expected<GrayImage> bomb = read_png(write("bomb.png", huge));
  EXPECT_LT(peak_rss_kb() - peak_before_kb, 64 * 1024) << "the declared 1 GB was allocated";
  ASSERT_FALSE(bomb.has_value());
  EXPECT_NE(bomb.error().message.find("bomb.png: PNG error"), std::string::npos) << bomb.error().message;
}

TEST_F(ImageIoTest, WritePngRgbRoundtrip) {
  const int32_t w = 5, h = 3;
  std::vector<uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>((i * 37) % 256);
  const std::string p = dir_ + "/out.png";
  ASSERT_TRUE(write_png_rgb(p, w, h, rgb.data()));
  Expected<GrayImage> r = read_gray_image(p);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->width, w);
  ASSERT_EQ(r->height, h);
  for (std::size_t i = 0; i < static_cast<std::size_t>(w * h); ++i) {
    const unsigned avg = (unsigned{rgb[3 * i]} + rgb[3 * i + 1] + rgb[3 * i + 2]) / 3;
    EXPECT_EQ(r->value[i], avg) << i;
  }
  EXPECT_FALSE(write_png_rgb(dir_ + "/zero.png", 0, 3, rgb.data()));
  EXPECT_FALSE(write_png_rgb(dir_ + "/no/dir.png", w, h, rgb.data()));
}

}  // namespace
}  // namespace adit
