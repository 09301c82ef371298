#include "runtime/pipeline_stages.h"

#include <utility>

namespace adit {

Expected<PipelineStages> PipelineStages::create(const PipelineConfig& config, uint32_t esdt_workers) {
  EsdtConfig esdt_config = config.esdt;
  esdt_config.max_shape = config.max_shape();
  esdt_config.workers = esdt_workers;
  AstarConfig astar_config = config.astar;
  astar_config.max_shape = config.max_shape();
  auto threshold = ThresholdStage::create(config.threshold);
  if (!threshold) return threshold.error();
  auto esdt = EsdtStage::create(esdt_config);
  if (!esdt) return esdt.error();
  auto endpoint = EndpointStage::create(config.endpoint);
  if (!endpoint) return endpoint.error();
  auto astar = AstarStage::create(astar_config);
  if (!astar) return astar.error();
  return PipelineStages{std::move(*threshold), std::move(*esdt), std::move(*endpoint),
                        std::move(*astar)};
}

}  // namespace adit
