#pragma once
// Shared helpers of the libFuzzer targets. Most loaders take a path, so each input is
// written to a file in a private scratch directory (mkdtemp under $TMPDIR, else /tmp),
// made once per process and removed at normal exit. A harness failure (cannot write the
// scratch file) aborts: it must never look like a loader rejecting the input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace adit::fuzz {

namespace detail {
inline std::set<std::string>& written_files() {
  static std::set<std::string> files;
  return files;
}
inline std::string& dir_storage() {
  static std::string dir;
  return dir;
}
inline void remove_scratch() {
  for (const std::string& f : written_files()) ::unlink(f.c_str());
  if (!dir_storage().empty()) ::rmdir(dir_storage().c_str());
}
}  // namespace detail

inline const std::string& scratch_dir() {
  std::string& dir = detail::dir_storage();
  if (dir.empty()) {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base != nullptr && base[0] != '\0' ? base : "/tmp") + "/adit_fuzz_XXXXXX";
    if (::mkdtemp(templ.data()) == nullptr) {
      std::perror("adit fuzz: mkdtemp");
      std::abort();
    }
    dir = templ;
    // Construct the file list before registering the handler, so that it is destroyed
    // after the handler has run (exit runs both in reverse order of registration).
    (void)detail::written_files();
    std::atexit(detail::remove_scratch);
  }
  return dir;
}

// Writes `size` bytes to scratch_dir()/name (replacing it) and returns the path.
inline std::string write_file(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    std::perror(("adit fuzz: cannot create " + path).c_str());
    std::abort();
  }
  detail::written_files().insert(path);
  if ((size > 0 && std::fwrite(data, 1, size, file) != size) || std::fclose(file) != 0) {
    std::perror(("adit fuzz: cannot write " + path).c_str());
    std::abort();
  }
  return path;
}

inline std::string write_file(const std::string& name, const std::string& text) {
  return write_file(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

}  // namespace adit::fuzz
