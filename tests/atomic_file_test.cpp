// AtomicFile (every output of adit), the input limit and the JSON reader/writer: a target
// is whole or untouched, never partial; failures name the file; duplicate keys are refused.
#include <sys/resource.h>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "platform/atomic_file.h"
#include "platform/file_bytes.h"
#include "platform/json_io.h"
#include "platform/printable.h"
#include "platform/read_limits.h"
#include "tests/tests_support/test_support.h"

namespace adit {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Names in `dir` other than the ones given (temporaries left behind).
std::string listing(const std::string& dir) {
  return test::run_command("ls -A '" + dir + "'").output;
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::make_temp_dir(); }
  void TearDown() override { (void)test::run_command("rm -rf '" + dir_ + "'"); }
  std::string dir_;
};

TEST_F(AtomicFileTest, WholeFileAppearsOnlyAtCommit) {
  const std::string path = dir_ + "/out.txt";
  Expected<AtomicFile> f = AtomicFile::create(path);
  ASSERT_TRUE(f.has_value()) << f.error().message;
  ASSERT_TRUE(f->write("hello ").has_value());
  std::fprintf(f->stream(), "%s", "world");
  struct stat st {};
  EXPECT_NE(::stat(path.c_str(), &st), 0) << "the target exists before commit";
  ASSERT_TRUE(f->commit().has_value());
  EXPECT_EQ(slurp(path), "hello world");
  EXPECT_EQ(listing(dir_), "out.txt\n");
}

TEST_F(AtomicFileTest, DestroyedWithoutCommitLeavesTheOldFile) {
  const std::string path = dir_ + "/keep.txt";
  ASSERT_TRUE(write_file_atomic(path, "old").has_value());
  {
    Expected<AtomicFile> f = AtomicFile::create(path);
    ASSERT_TRUE(f.has_value());
    ASSERT_TRUE(f->write("new but never committed").has_value());
  }
  EXPECT_EQ(slurp(path), "old");
  EXPECT_EQ(listing(dir_), "keep.txt\n");
}

TEST_F(AtomicFileTest, DevFullIsAnErrorNamingTheFile) {
  const Status s = write_file_atomic("/dev/full", std::string(100000, 'x'));
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("/dev/full"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("No space left"), std::string::npos) << s.error().message;
}

TEST_F(AtomicFileTest, FileSizeLimitLeavesNothing) {
  const std::string path = dir_ + "/big.bin";
  ::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const Status s = write_file_atomic(path, std::string(1 << 20, 'x'));
  ::setrlimit(RLIMIT_FSIZE, &old);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find(path), std::string::npos) << s.error().message;
  EXPECT_EQ(listing(dir_), "") << "a partial file or temporary was left";
}

TEST_F(AtomicFileTest, CheckOutputPathBeforeARun) {
  EXPECT_TRUE(check_output_path(dir_ + "/new.json", "--summary").has_value());
  EXPECT_EQ(listing(dir_), "") << "the probe left a file";
  const Status missing = check_output_path(dir_ + "/no/such/new.json", "--summary");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("--summary"), std::string::npos) << missing.error().message;
  EXPECT_FALSE(check_output_path(dir_, "--summary").has_value());  // a directory
  EXPECT_TRUE(check_output_path("/dev/null").has_value());
}

TEST_F(AtomicFileTest, SameFileSeesThroughLinks) {
  const std::string a = dir_ + "/a.npy";
  ASSERT_TRUE(write_file_atomic(a, "x").has_value());
  ASSERT_EQ(test::run_command("ln -s a.npy '" + dir_ + "/b.npy'").exit_code, 0);
  EXPECT_TRUE(same_file(a, dir_ + "/b.npy"));
  EXPECT_FALSE(same_file(a, dir_ + "/none.npy"));
}

TEST_F(AtomicFileTest, OversizedInputIsRefusedUnread) {
  const std::string path = dir_ + "/sparse";
  ASSERT_EQ(test::run_command("truncate -s 3G '" + path + "'").exit_code, 0);
  Expected<std::string> bytes = read_file_bytes(path);
  ASSERT_FALSE(bytes.has_value());
  EXPECT_NE(bytes.error().message.find(path), std::string::npos) << bytes.error().message;
  EXPECT_NE(bytes.error().message.find(kMaxInputEnv), std::string::npos) << bytes.error().message;
  EXPECT_NE(bytes.error().message.find(std::to_string(max_input_bytes() >> 20) + " MB"), std::string::npos);
}

TEST(JsonIo, DuplicateKeysAreRefusedAtAnyDepth) {
  EXPECT_TRUE(parse_json_strict("{\"a\": 1, \"b\": {\"a\": 2}}", "x").has_value());
  Expected<Json> top = parse_json_strict("{\"world\": \"forest\", \"seed\": 1, \"world\": \"forest\"}", "s.json");
  ASSERT_FALSE(top.has_value());
  EXPECT_NE(top.error().message.find("s.json"), std::string::npos);
  EXPECT_NE(top.error().message.find("\"world\""), std::string::npos) << top.error().message;
  EXPECT_FALSE(parse_json_strict("[{\"x\": 1}, {\"y\": 1, \"y\": 2}]", "x").has_value());
  EXPECT_FALSE(parse_json_strict("{\"a\": 1} trailing", "x").has_value());
}

TEST(JsonIo, WritingEscapesControlCharactersAndNeverThrows) {
  const std::string text = json_text(Json{{"s", std::string("a\x01\"\n\xff")}, {"nan", std::nan("")}});
  EXPECT_EQ(text.find('\x01'), std::string::npos) << text;
  EXPECT_NE(text.find("\\u0001"), std::string::npos) << text;
  EXPECT_NE(text.find("\"nan\":null"), std::string::npos) << text;
  EXPECT_TRUE(parse_json_strict(text, "x").has_value()) << text;
}

TEST(JsonIo, MergeRefusesAKeyWithTwoValues) {
  Json a{{"frames", 3}, {"world", "small"}};
  EXPECT_TRUE(merge_json_fields(a, Json{{"world", "small"}, {"seed", 1}}).has_value());
  EXPECT_EQ(a.size(), 3u);
  EXPECT_FALSE(merge_json_fields(a, Json{{"frames", 4}}).has_value());
}

TEST(Printable, NoRawBytes) {
  EXPECT_EQ(printable("ok text"), "ok text");
  EXPECT_EQ(printable(std::string("a\x01\xff", 3)), "a\\x01\\xff");
  EXPECT_EQ(printable(std::string(100, 'x'), 10), std::string(10, 'x') + "...");
}

}  // namespace
}  // namespace adit
