#pragma once
// Moving AI benchmarks (Sturtevant 2012; Brewer & Sturtevant 2018): 2D .map / .scen and
// 3D .3dmap / .3dscen. Maps load as occupancy 0 (free) / 100 (blocked).
// 2D: '.', 'G', 'S' passable; '@', 'O', 'T', 'W' blocked. Cell (x, y) has y = line index
// after "map", so grid row y = map line y (no flip).
#include <string>
#include <vector>

#include "memory/expected.h"
#include "memory/grid_shape.h"

namespace adit {

struct MovingAiMap {
  GridShape shape{};             // nz == 1 for .map
  std::vector<uint8_t> occupancy; // 0 free, 100 blocked
};

struct MovingAiScenario {
  Index3 start{};
  Index3 goal{};
  double optimal_length = 0.0;   // as printed in the file
  int significant_decimals = 0;  // decimals printed, for the "last printed digit" tolerance
};

Expected<MovingAiMap> load_movingai_map(const std::string& path);    // .map
Expected<MovingAiMap> load_movingai_3dmap(const std::string& path);  // .3dmap
// .scen (version 1, tab-separated) or .3dscen; checks each start/goal against `shape`.
Expected<std::vector<MovingAiScenario>> load_movingai_scenarios(const std::string& path,
                                                                GridShape shape);

}  // namespace adit
