// Smoke test of tools/scripts/ratios.sh: only its argument handling (--help, a bad option,
// a missing build), never the measurements themselves (those take minutes and are timing).
#include <gtest/gtest.h>

#include <string>

#include "tests/tests_support/test_support.h"

namespace {

std::string script() { return adit::test::source_dir() + "/tools/scripts/ratios.sh"; }

TEST(RatiosScript, HelpDescribesTheTableAndExitsZero) {
  if (adit::test::source_dir().empty()) GTEST_SKIP() << "ADIT_SOURCE_DIR unknown";
  const adit::test::CommandResult r = adit::test::run_command(script() + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--markdown"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("release"), std::string::npos) << r.output;
}

TEST(RatiosScript, UnknownOptionIsAUsageError) {
  if (adit::test::source_dir().empty()) GTEST_SKIP() << "ADIT_SOURCE_DIR unknown";
  const adit::test::CommandResult r = adit::test::run_command(script() + " --bogus 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--bogus"), std::string::npos) << r.output;
}

TEST(RatiosScript, MissingBuildNamesTheProgramAndBuildsNothing) {
  if (adit::test::source_dir().empty()) GTEST_SKIP() << "ADIT_SOURCE_DIR unknown";
  const std::string dir = adit::test::make_temp_dir();
  const adit::test::CommandResult r =
      adit::test::run_command(script() + " --build " + dir + "/none 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/none/bin/adit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not built"), std::string::npos) << r.output;
  adit::test::run_command("rm -rf '" + dir + "'");
}

TEST(RatiosScript, BadDurationIsAUsageError) {
  if (adit::test::source_dir().empty()) GTEST_SKIP() << "ADIT_SOURCE_DIR unknown";
  const adit::test::CommandResult r = adit::test::run_command(script() + " --duration abc 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--duration 'abc'"), std::string::npos) << r.output;
}

}  // namespace
