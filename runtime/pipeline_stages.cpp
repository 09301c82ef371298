#include "runtime/pipeline_stages.h"

#include <utility>

namespace adit {

Expected<PipelineStages> PipelineStages::create(const PipelineConfig& config, uint32_t esdt_workers) {
  EsdtConfig esdt_config = config.esdt;
  esdt_config.max_shape = config.max_shape();
  esdt_config.workers = esdt_workers;
  AstarConfig astar_config = config.astar;
  astar_config.max_shape = config.max_shape();
  astar_config.max_expansions = config.astar_expansion_cap();
  OccupancyMapConfig map_config = config.map;
  map_config.frame_resolution_m = config.resolution_m;
  map_config.frame_size_m = config.local_map_size_m;
  auto map = MappingStage::create(map_config);
  if (!map) return map.error();
  auto threshold = ThresholdStage::create(config.threshold);
  if (!threshold) return threshold.error();
  auto esdt = EsdtStage::create(esdt_config);
  if (!esdt) return esdt.error();
  auto endpoint = EndpointStage::create(config.endpoint);
  if (!endpoint) return endpoint.error();
  auto astar = AstarStage::create(astar_config);
  if (!astar) return astar.error();
  return PipelineStages{std::move(*map), std::move(*threshold), std::move(*esdt), std::move(*endpoint),
                        std::move(*astar)};
}

}  // namespace adit
