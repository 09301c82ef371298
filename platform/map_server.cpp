// Placeholder; the map_server loader replaces this file.
#include "platform/map_server.h"

namespace adit {
Expected<OccupancyMap2D> load_map_server(const std::string& yaml_path) {
  return make_error(yaml_path + ": map_server loader not built yet");
}
}  // namespace adit
