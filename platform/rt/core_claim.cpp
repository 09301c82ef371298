#include "platform/rt/core_claim.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace adit::rt {

std::vector<int> cores_claimed_by_others(const std::vector<int>& cpus, const std::string& dir) {
  std::vector<int> taken;
  for (int cpu : cpus) {
    const std::string path = dir + "/adit-rt-cpu" + std::to_string(cpu) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;  // no claim possible (read-only /tmp): no warning either
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      taken.push_back(cpu);
      ::close(fd);
      continue;
    }
    // Held open (and locked) until the process exits.
  }
  return taken;
}

}  // namespace adit::rt
