#pragma once
// Helpers shared by the tests: where the external reference data is, where the adit
// program is, and running a program to capture its output and exit code.
#include <string>

namespace adit::test {

// ADIT_SHARED_DATA_DIR from ctest's environment, or "" when it is unset or missing.
// Tests that need it call GTEST_SKIP() with a message when it is "".
std::string shared_data_dir();
// The source tree (ADIT_SOURCE_DIR), for scripts under tests/scripts.
std::string source_dir();
// Path of the built adit program (ADIT_BIN), or "" when unknown.
std::string adit_binary();
// Runs `command` through /bin/sh, returns its exit code and stdout (+ stderr if merged).
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult run_command(const std::string& command);
// A fresh temporary directory (mkdtemp under $TMPDIR or /tmp), removed by the caller.
std::string make_temp_dir();

}  // namespace adit::test
