#include "tools/adit/world_names.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "platform/printable.h"

namespace adit::cli {

const char* const kBuiltInWorlds = "small, subt, office, forest";

namespace {

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

Status check_world(const std::string& world, const char* option) {
  if (world == "small" || world == "subt" || world == "office" || world == "forest") return {};
  const std::string head = std::string(option) + " '" + printable(world) + "': ";
  const bool map_file = ends_with(world, ".yaml") || ends_with(world, ".yml") || ends_with(world, ".map");
  if (!map_file) {
    return make_error(head + "not a built-in world (" + kBuiltInWorlds +
                      ") nor a map file (map_server .yaml, Moving AI .map)");
  }
  struct stat st {};
  if (::stat(world.c_str(), &st) != 0 || ::access(world.c_str(), R_OK) != 0) {
    return make_error(head + "cannot read the map file: " + std::strerror(errno) + " (built-in worlds: " +
                      kBuiltInWorlds + ")");
  }
  if (!S_ISREG(st.st_mode)) return make_error(head + "not a regular file");
  return {};
}

}  // namespace adit::cli
