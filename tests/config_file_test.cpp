// ConfigBinder (platform/config_file.h): the TOML subset, defaults kept, and every
// rejection naming the key, value, range and line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

#include "platform/config_file.h"
#include "stages/endpoint.h"
#include "stages/threshold.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

struct Cfg {
  ThresholdConfig threshold;
  EndpointConfig endpoint;
  double resolution_m = 0.1;
  float noise_m = 0.01F;
  int64_t seed = 7;
  uint8_t small = 3;
  std::string world = "subt";
  std::string label = "x";
  bool fast = false;
  int top = 1;
};

struct Fixture {
  Cfg cfg;
  ConfigBinder b;
  Fixture() {
    b.add("top", &cfg.top, -5, 5);
    b.add("threshold.occupied_above", &cfg.threshold.occupied_above, 0, 100);
    b.add_bool("threshold.unknown_is_occupied", &cfg.threshold.unknown_is_occupied);
    b.add("endpoint.samples", &cfg.endpoint.samples, uint32_t{1}, uint32_t{4096});
    b.add("endpoint.horizon_m", &cfg.endpoint.horizon_m, 1.0, 20.0);
    b.add("endpoint.lpf_time_constant_s", &cfg.endpoint.lpf_time_constant_s, 0.0, HUGE_VAL);
    b.add("esdt.resolution_m", &cfg.resolution_m, 0.01, 1.0);
    b.add("sim.noise_m", &cfg.noise_m, 0.0F, 1.0F);
    b.add("sim.seed", &cfg.seed, int64_t{-1000000000000}, int64_t{1000000000000});
    b.add("sim.small", &cfg.small, uint8_t{0}, uint8_t{200});
    b.add_string("sim.world", &cfg.world, {"subt", "office", "forest"});
    b.add_string("sim.deep.label", &cfg.label);
    b.add_bool("run.fast", &cfg.fast);
  }
  std::string error(const std::string& text) {
    const Status s = b.load_string(text, "cfg.toml");
    EXPECT_FALSE(s.has_value()) << text;
    return s ? std::string() : s.error().message;
  }
};

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(ConfigFile, LoadsEveryTypeAndKeepsDefaults) {
  Fixture f;
  const Status s = f.b.load_string(
      "# planner config\n"
      "top = -2\n"
      "\n"
      "[threshold]\n"
      "occupied_above = 65   # T\n"
      "unknown_is_occupied = true\n"
      "[esdt]\n"
      "  resolution_m = 5e-2\n"
      "[sim]\n"
      "noise_m = 0\n"              // an integer literal for a float field
      "seed = -123456789012\n"
      "small = 200\n"
      "world = \"forest\"  # the world\n"
      "deep.label = \"a \\\"b\\\" # c\\\\\"\n"
      "[endpoint]\n"
      "lpf_time_constant_s = inf\n",
      "cfg.toml");
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(f.cfg.top, -2);
  EXPECT_EQ(f.cfg.threshold.occupied_above, 65);
  EXPECT_TRUE(f.cfg.threshold.unknown_is_occupied);
  EXPECT_DOUBLE_EQ(f.cfg.resolution_m, 0.05);
  EXPECT_EQ(f.cfg.noise_m, 0.0F);
  EXPECT_EQ(f.cfg.seed, -123456789012);
  EXPECT_EQ(f.cfg.small, 200);
  EXPECT_EQ(f.cfg.world, "forest");
  EXPECT_EQ(f.cfg.label, "a \"b\" # c\\");
  EXPECT_TRUE(std::isinf(f.cfg.endpoint.lpf_time_constant_s));
  // Not in the file: the in-class defaults stay.
  EXPECT_EQ(f.cfg.endpoint.samples, 48u);
  EXPECT_DOUBLE_EQ(f.cfg.endpoint.horizon_m, 5.0);
  EXPECT_FALSE(f.cfg.fast);
}

TEST(ConfigFile, EmptyTextChangesNothing) {
  Fixture f;
  ASSERT_TRUE(f.b.load_string("", "cfg.toml").has_value());
  ASSERT_TRUE(f.b.load_string("# nothing\n\n   \n", "cfg.toml").has_value());
  EXPECT_EQ(f.cfg.threshold.occupied_above, 70);
}

TEST(ConfigFile, RangeEdgesAreInclusive) {
  Fixture f;
  ASSERT_TRUE(f.b.load_string("[threshold]\noccupied_above = 0\n[esdt]\nresolution_m = 1.0\n").has_value());
  EXPECT_EQ(f.cfg.threshold.occupied_above, 0);
  ASSERT_TRUE(f.b.load_string("[threshold]\noccupied_above = 100\n[esdt]\nresolution_m = 0.01\n").has_value());
  EXPECT_EQ(f.cfg.threshold.occupied_above, 100);
}

TEST(ConfigFile, UnknownKeysAndSections) {
  Fixture f;
  std::string m = f.error("[threshold]\n\noccupied_abov = 3\n");
  EXPECT_TRUE(has(m, "cfg.toml:3:")) << m;
  EXPECT_TRUE(has(m, "unknown key 'threshold.occupied_abov'")) << m;
  EXPECT_TRUE(has(m, "did you mean 'threshold.occupied_above'")) << m;
  m = f.error("occupied_above = 3\n");  // right name, wrong section
  EXPECT_TRUE(has(m, "unknown key 'occupied_above'")) << m;
  m = f.error("[nosuch]\n");
  EXPECT_TRUE(has(m, "cfg.toml:1: unknown section [nosuch]")) << m;
  m = f.error("[sim]\ncompletely_different = 1\n");
  EXPECT_TRUE(has(m, "cfg.toml:2: unknown key 'sim.completely_different'")) << m;
  EXPECT_FALSE(has(m, "did you mean")) << m;
}

TEST(ConfigFile, WrongTypes) {
  Fixture f;
  struct Case {
    const char* text;
    const char* want;
  };
  const Case cases[] = {
      {"[threshold]\noccupied_above = 70.5\n", "threshold.occupied_above: expected an integer, got '70.5'"},
      {"[threshold]\noccupied_above = \"70\"\n", "expected an integer, got '\"70\"'"},
      {"[threshold]\noccupied_above = true\n", "expected an integer, got 'true'"},
      {"[threshold]\noccupied_above = 99999999999999999999\n", "too large"},
      {"[esdt]\nresolution_m = fast\n", "esdt.resolution_m: expected a number, got 'fast'"},
      {"[esdt]\nresolution_m = 0x10\n", "expected a number, got '0x10'"},
      {"[esdt]\nresolution_m = \"0.1\"\n", "expected a number"},
      {"[esdt]\nresolution_m = 1e999\n", "expected a number, got '1e999'"},
      {"[threshold]\nunknown_is_occupied = 1\n", "expected true or false, got '1'"},
      {"[threshold]\nunknown_is_occupied = True\n", "expected true or false, got 'True'"},
      {"[sim]\nworld = subt\n", "sim.world: expected a quoted string, got 'subt'"},
  };
  for (const Case& c : cases) {
    const std::string m = f.error(c.text);
    EXPECT_TRUE(has(m, "cfg.toml:2: ")) << m;
    EXPECT_TRUE(has(m, c.want)) << m;
  }
}

TEST(ConfigFile, OutOfRangeNamesKeyValueAndRange) {
  Fixture f;
  std::string m = f.error("[threshold]\noccupied_above = 101\n");
  EXPECT_TRUE(has(m, "cfg.toml:2: threshold.occupied_above = 101: out of range 0..100")) << m;
  m = f.error("[threshold]\noccupied_above = -1\n");
  EXPECT_TRUE(has(m, "= -1: out of range 0..100")) << m;
  m = f.error("[esdt]\nresolution_m = 1.5\n");
  EXPECT_TRUE(has(m, "esdt.resolution_m = 1.5: out of range 0.01..1.0")) << m;
  m = f.error("[esdt]\nresolution_m = nan\n");
  EXPECT_TRUE(has(m, "resolution_m = nan: out of range")) << m;
  m = f.error("[esdt]\nresolution_m = -inf\n");
  EXPECT_TRUE(has(m, "out of range")) << m;
  m = f.error("[endpoint]\nsamples = 0\n");
  EXPECT_TRUE(has(m, "endpoint.samples = 0: out of range 1..4096")) << m;
  m = f.error("[endpoint]\nsamples = -1\n");  // no wrap-around into uint32_t
  EXPECT_TRUE(has(m, "out of range 1..4096")) << m;
  m = f.error("[sim]\nsmall = 256\n");
  EXPECT_TRUE(has(m, "sim.small = 256: out of range 0..200")) << m;
  m = f.error("[sim]\nworld = \"moon\"\n");
  EXPECT_TRUE(has(m, "sim.world = \"moon\": not one of \"subt\", \"office\", \"forest\"")) << m;
}

TEST(ConfigFile, DuplicatesAndMalformedLines) {
  Fixture f;
  std::string m = f.error("[threshold]\noccupied_above = 1\noccupied_above = 2\n");
  EXPECT_TRUE(has(m, "cfg.toml:3: duplicate key 'threshold.occupied_above' (first set on line 2)")) << m;
  m = f.error("[threshold]\noccupied_above = 1\n[esdt]\n[threshold]\n");
  EXPECT_TRUE(has(m, "cfg.toml:4: section [threshold] defined twice (first on line 1)")) << m;
  const char* malformed[] = {
      "[threshold]\noccupied_above 70\n",      // no '='
      "[threshold]\noccupied_above =\n",       // no value
      "[threshold]\noccupied_above = # c\n",   // no value, just a comment
      "[threshold]\n= 70\n",                   // no key
      "[threshold]\noccupied above = 70\n",    // space in key
      "[threshold]\noccupied_above = 70 71\n", // two values
      "[threshold\noccupied_above = 70\n",     // unclosed header -> line 1
      "[threshold] x\n",                       // text after header
      "[[threshold]]\n",                       // array of tables
      "[thre shold]\n",                        // bad section name
      "[sim]\nworld = \"subt\n",               // unterminated string
      "[sim]\nworld = \"subt\" x\n",           // text after string
      "[sim]\nworld = \"a\\qb\"\n",            // bad escape
  };
  for (const char* text : malformed) {
    m = f.error(text);
    EXPECT_TRUE(has(m, "cfg.toml:")) << text << " -> " << m;
  }
  m = f.error("[threshold]\noccupied_above 70\n");
  EXPECT_TRUE(has(m, "cfg.toml:2: malformed line")) << m;
  m = f.error("[threshold]\noccupied_above = 70 71\n");
  EXPECT_TRUE(has(m, "cfg.toml:2: threshold.occupied_above: malformed value '70 71'")) << m;
}

TEST(ConfigFile, FailedLoadChangesNothing) {
  Fixture f;
  const std::string m = f.error("[threshold]\noccupied_above = 10\n[esdt]\nresolution_m = 7\n");
  EXPECT_TRUE(has(m, "cfg.toml:4:")) << m;
  EXPECT_EQ(f.cfg.threshold.occupied_above, 70);  // line 2 was valid but not applied
}

TEST(ConfigFile, DumpIsAValidFileThatRoundTrips) {
  Fixture f;
  f.cfg.top = 4;
  f.cfg.threshold.occupied_above = 33;
  f.cfg.resolution_m = 0.1;
  f.cfg.noise_m = 0.25F;
  f.cfg.endpoint.horizon_m = 7.0;  // a whole number stays a float literal
  f.cfg.seed = -42;
  f.cfg.world = "office";
  f.cfg.label = "q\"uote\\ #hash\nnew";
  f.cfg.fast = true;
  const std::string text = f.b.dump();
  EXPECT_TRUE(has(text, "top = 4  # -5..5\n")) << text;
  EXPECT_TRUE(has(text, "[threshold]\noccupied_above = 33  # 0..100\n")) << text;
  EXPECT_TRUE(has(text, "resolution_m = 0.1  #")) << text;
  EXPECT_TRUE(has(text, "horizon_m = 7.0  #")) << text;
  EXPECT_TRUE(has(text, "[sim.deep]\nlabel = ")) << text;
  EXPECT_LT(text.find("top = "), text.find('['));  // top-level keys precede every header

  Fixture g;
  const Status s = g.b.load_string(text, "dump");
  ASSERT_TRUE(s.has_value()) << s.error().message << "\n" << text;
  EXPECT_EQ(g.cfg.top, 4);
  EXPECT_EQ(g.cfg.threshold.occupied_above, 33);
  EXPECT_EQ(g.cfg.resolution_m, 0.1);
  EXPECT_EQ(g.cfg.noise_m, 0.25F);
  EXPECT_EQ(g.cfg.endpoint.horizon_m, 7.0);
  EXPECT_EQ(g.cfg.endpoint.lpf_time_constant_s, 0.2);
  EXPECT_EQ(g.cfg.seed, -42);
  EXPECT_EQ(g.cfg.world, "office");
  EXPECT_EQ(g.cfg.label, f.cfg.label);
  EXPECT_TRUE(g.cfg.fast);
  EXPECT_EQ(g.b.dump(), text);
}

TEST(ConfigFile, AwkwardDoublesRoundTripExactly) {
  for (double v : {0.1 + 0.2, 1.0 / 3.0, 1e-300, 123456789.123456789, 0.5}) {
    double x = v;
    ConfigBinder b;
    b.add("a.x", &x, -1e308, 1e308);
    const std::string text = b.dump();
    double y = 0.0;
    ConfigBinder c;
    c.add("a.x", &y, -1e308, 1e308);
    ASSERT_TRUE(c.load_string(text).has_value()) << text;
    EXPECT_EQ(y, v) << text;
  }
}

TEST(ConfigFile, RegistrationMistakesAreReported) {
  int a = 0, b2 = 0;
  ConfigBinder twice;
  twice.add("x.a", &a, 0, 1);
  twice.add("x.a", &b2, 0, 1);
  Status s = twice.load_string("");
  ASSERT_FALSE(s.has_value());
  EXPECT_TRUE(has(s.error().message, "registered twice")) << s.error().message;
  ConfigBinder conflict;
  conflict.add("x", &a, 0, 1);
  conflict.add("x.a", &b2, 0, 1);
  s = conflict.load_string("");
  ASSERT_FALSE(s.has_value());
  EXPECT_TRUE(has(s.error().message, "conflicts")) << s.error().message;
  ConfigBinder bad_name;
  bad_name.add("x..a", &a, 0, 1);
  EXPECT_FALSE(bad_name.load_string("").has_value());
}

// With toml++ the file is TOML 1.0: its other forms are accepted (literal strings, inline
// tables, dotted keys at the top), its numbers are still decimal only, and every check of
// the binder still names the line.
TEST(ConfigFile, TomlFormsAndTheBindersChecks) {
  Fixture f;
  const Status s = f.b.load_string(
      "sim.world = 'office'\n"  // a literal string, a dotted key before any header
      "threshold = { occupied_above = 12 }\n"
      "[sim.deep]\nlabel = \"\"\"multi\nline\"\"\"\n",
      "cfg.toml");
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(f.cfg.world, "office");
  EXPECT_EQ(f.cfg.threshold.occupied_above, 12);
  EXPECT_EQ(f.cfg.label, "multi\nline");
  std::string m = f.error("[threshold]\noccupied_above = 0x10\n");
  EXPECT_TRUE(has(m, "cfg.toml:2: threshold.occupied_above: expected an integer, got '0x10'")) << m;
  m = f.error("[threshold]\noccupied_above = 1_0\n");
  EXPECT_TRUE(has(m, "cfg.toml:2:")) << m;
  m = f.error("[[endpoint]]\nsamples = 3\n");
  EXPECT_TRUE(has(m, "cfg.toml:1:")) << m;
  m = f.error("[sim]\nworld = [\"a\"]\n");
  EXPECT_TRUE(has(m, "cfg.toml:2: sim.world: expected a quoted string")) << m;
  m = f.error(std::string("[sim]\nworld = \x01\xfe\n"));
  for (char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte in: " << m;
}

// fuzz_config found toml++ 3.3.0 reaching __builtin_unreachable() on U+FBFB (and upstream
// reports other code points): non-ASCII text is refused before toml++ sees it.
TEST(ConfigFile, NonAsciiIsRefusedBeforeTomlxxSeesIt) {
  Fixture f;
  std::string m = f.error("\xef\xaf\xbb" "dNSt6locale5po= 3.2a0\n");
  EXPECT_TRUE(has(m, "cfg.toml:1: non-ASCII byte 0xef")) << m;
  m = f.error("[sim]\nworld = \"\"\"\\\n\xc2\xa7\"\"\"\n");  // marzer/tomlplusplus#190
  EXPECT_TRUE(has(m, "cfg.toml:3: non-ASCII byte 0xc2")) << m;
}

TEST(ConfigFile, DumpEscapesControlCharactersSoItReadsBack) {
  Fixture f;
  f.cfg.label = std::string("tab\tbell\x07" "del\x7f");
  const std::string text = f.b.dump();
  Fixture g;
  const Status s = g.b.load_string(text, "dump");
  ASSERT_TRUE(s.has_value()) << s.error().message << "\n" << text;
  EXPECT_EQ(g.cfg.label, f.cfg.label);
}

TEST(ConfigFile, LoadFile) {
  const std::string dir = test::make_temp_dir();
  const std::string path = dir + "/adit.toml";
  std::ofstream(path) << "[threshold]\r\noccupied_above = 12\r\n";  // CRLF is fine
  Fixture f;
  const Status s = f.b.load_file(path);
  ASSERT_TRUE(s.has_value()) << s.error().message;
  EXPECT_EQ(f.cfg.threshold.occupied_above, 12);
  std::ofstream(path) << "[threshold]\noccupied_above = 120\n";
  const Status bad = f.b.load_file(path);
  ASSERT_FALSE(bad.has_value());
  EXPECT_TRUE(has(bad.error().message, path + ":2: threshold.occupied_above = 120")) << bad.error().message;
  const Status missing = f.b.load_file(dir + "/none.toml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_TRUE(has(missing.error().message, "none.toml: cannot open: No such file")) << missing.error().message;
  (void)test::run_command("rm -rf '" + dir + "'");
}

}  // namespace
}  // namespace adit
