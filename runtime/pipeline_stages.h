#pragma once
// PipelineStages: the frame stages of one pipeline (map -> threshold -> ESDT -> end-point
// -> A*, memory/stage_table.h), created together from one PipelineConfig and sized for its
// largest frame. The executor runs them on their threads; the serial runs (adit run
// --fast, the closed-loop tests, the frame bench) run the very same stages on one through
// the same frame step (runtime/frame_step.h), so both plan alike.
#include <cstdint>

#include "memory/expected.h"
#include "runtime/pipeline_config.h"
#include "stages/astar.h"
#include "stages/endpoint.h"
#include "stages/esdt.h"
#include "stages/mapping.h"
#include "stages/threshold.h"

namespace adit {

struct PipelineStages {
  MappingStage map;
  ThresholdStage threshold;
  EsdtStage esdt;
  EndpointStage endpoint;
  AstarStage astar;

  // The map cuts frames of config.max_shape() (its frame resolution and size are the
  // pipeline's); the ESDT and A* are sized for config.max_shape(); esdt_workers is the number of threads
  // that may share one ESDT frame (1 for a serial run). The error is the failing stage's own,
  // naming its field. Allocates: start-up only.
  static Expected<PipelineStages> create(const PipelineConfig& config, uint32_t esdt_workers = 1);
};

}  // namespace adit
