// Placeholder; the Moving AI loaders replace this file.
#include "platform/movingai.h"

namespace adit {
Expected<MovingAiMap> load_movingai_map(const std::string& path) { return make_error(path + ": not built yet"); }
Expected<MovingAiMap> load_movingai_3dmap(const std::string& path) { return make_error(path + ": not built yet"); }
Expected<std::vector<MovingAiScenario>> load_movingai_scenarios(const std::string& path, GridShape) {
  return make_error(path + ": not built yet");
}
}  // namespace adit
