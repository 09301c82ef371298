#include "platform/file_bytes.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "platform/read_limits.h"

namespace adit {

Expected<std::string> read_file_bytes(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return make_error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return make_error(path + ": cannot stat: " + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    return make_error(path + ": cannot read: is a directory");
  }
  if (S_ISREG(st.st_mode)) {
    if (Status fits = check_input_size(path, static_cast<uint64_t>(st.st_size), "file"); !fits) {
      ::close(fd);
      return fits.error();
    }
  }
  const uint64_t limit = max_input_bytes();
  std::string bytes;
  if (S_ISREG(st.st_mode)) bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return make_error(path + ": read error: " + std::strerror(err));
    }
    if (n == 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
    if (bytes.size() > limit) {  // a pipe, or a file that grew while read
      ::close(fd);
      return check_input_size(path, bytes.size(), "input").error();
    }
  }
  ::close(fd);
  return bytes;
}

}  // namespace adit
