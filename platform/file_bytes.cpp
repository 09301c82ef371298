#include "platform/file_bytes.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace adit {

Expected<std::string> read_file_bytes(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return make_error(path + ": cannot open: " + std::strerror(errno));
  std::string bytes;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) return make_error(path + ": read error");
  return bytes;
}

}  // namespace adit
