#include "tests/tests_support/test_support.h"

#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace adit::test {
namespace {

bool is_dir(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Exports the build's defaults into the environment before main(), unless the caller set
// them: tests read them with getenv, and programs the tests start inherit them.
struct ExportDefaults {
  ExportDefaults() {
    setenv("ADIT_SHARED_DATA_DIR", ADIT_DEFAULT_SHARED_DATA_DIR, 0);
    setenv("ADIT_SOURCE_DIR", ADIT_DEFAULT_SOURCE_DIR, 0);
    setenv("ADIT_BIN", ADIT_DEFAULT_BIN, 0);
  }
};
const ExportDefaults export_defaults;

}  // namespace

std::string shared_data_dir() {
  const char* dir = std::getenv("ADIT_SHARED_DATA_DIR");
  if (dir == nullptr || !is_dir(dir)) return "";
  return dir;
}

std::string source_dir() {
  const char* dir = std::getenv("ADIT_SOURCE_DIR");
  return dir == nullptr ? "" : dir;
}

std::string adit_binary() {
  const char* bin = std::getenv("ADIT_BIN");
  return bin == nullptr ? "" : bin;
}

CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::string make_temp_dir() {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base != nullptr ? base : "/tmp") + "/adit-test-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

}  // namespace adit::test
