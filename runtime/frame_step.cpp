#include "runtime/frame_step.h"

#include "runtime/esdt_chunks.h"
#include "runtime/frame_source.h"
#include "runtime/fork_join.h"
#include "runtime/plan_frame.h"

namespace adit {
namespace {

void map_step(PipelineStages& stages, FrameSlot& slot, FrameStepState& state) noexcept {
  if (state.map_backlog != nullptr && state.map_sample != nullptr) {
    while (state.map_backlog->take_unmapped(slot.sample_stamp_ns, *state.map_sample)) {
      if (stages.map.integrate(state.map_sample->scan, state.map_sample->pose)) ++state.backlog_scans_mapped;
    }
  }
  if (!slot.set_shape(stages.map.frame_shape())) {
    slot.mapping.status = MappingStatus::kShapeMismatch;
  } else {
    const bool repeated = state.map_has_previous && slot.sample_stamp_ns == state.map_previous_stamp_ns;
    if (repeated) ++state.repeated_scans;
    slot.mapping = stages.map.step(slot.scan, slot.pose, slot.occupancy.view(), slot.frame, !repeated);
    state.map_has_previous = true;
    state.map_previous_stamp_ns = slot.sample_stamp_ns;
  }
  slot.stage_status[stage_position(StageId::kMap)] = static_cast<uint8_t>(slot.mapping.status);
  if (slot.mapping.status != MappingStatus::kOk) slot.mark_bad(BadReason::kMap);
}

void threshold_step(PipelineStages& stages, FrameSlot& slot) noexcept {
  const ThresholdResult r = stages.threshold.step(slot.occupancy.view(), slot.occupied.view());
  slot.stage_status[stage_position(StageId::kThreshold)] = static_cast<uint8_t>(r.status);
  if (r.status != ThresholdStatus::kOk) slot.mark_bad(BadReason::kThreshold);
}

void esdt_step(PipelineStages& stages, FrameSlot& slot, FrameStepState& state) noexcept {
  EsdtStatus r = EsdtStatus::kOk;
  bool ran = true;
  if (state.esdt_split != nullptr && state.esdt_chunks != nullptr) {
    // prepare + every chunk, shared with the helper thread when it runs (else all here).
    r = stages.esdt.prepare(slot.occupied.view(), slot.frame.resolution_m, slot.esdf_m.view());
    // run() refuses only a task of more than ForkJoin::kMaxChunks chunks, which a frame of
    // at most 1024 voxels per edge never has; the ESDF would be unwritten, so bad then.
    ran = r != EsdtStatus::kOk || state.esdt_split->run(*state.esdt_chunks);
  } else {
    r = stages.esdt.step(slot.occupied.view(), slot.frame.resolution_m, slot.esdf_m.view());
  }
  slot.stage_status[stage_position(StageId::kEsdt)] = static_cast<uint8_t>(r);
  if (r != EsdtStatus::kOk || !ran) slot.mark_bad(BadReason::kEsdt);
}

void endpoint_step(PipelineStages& stages, FrameSlot& slot, FrameStepState& state) noexcept {
  // The filter's dt: between the samples of the frames this stage saw (0 when a source
  // had nothing newer: the filter then holds).
  const double dt_s = state.endpoint_has_previous
                          ? static_cast<double>(slot.sample_stamp_ns - state.endpoint_previous_stamp_ns) * 1e-9
                          : 0.0;
  state.endpoint_has_previous = true;
  state.endpoint_previous_stamp_ns = slot.sample_stamp_ns;
  slot.endpoint = stages.endpoint.step(slot.scan, slot.pose, dt_s);
  slot.stage_status[stage_position(StageId::kEndpoint)] = static_cast<uint8_t>(slot.endpoint.status);
  if (slot.endpoint.status == EndpointStatus::kBadScan ||
      slot.endpoint.status == EndpointStatus::kBadPose) {
    slot.mark_bad(BadReason::kEndpoint);
  }
}

void astar_step(PipelineStages& stages, FrameSlot& slot, FrameStepState& state) noexcept {
  AstarBudget budget;
  if (state.now_ns != nullptr) {
    budget.deadline_ns = slot.scheduled_release_ns + state.deadline_ns;
    budget.now_ns = state.now_ns;
  }
  slot.astar = plan_frame(stages.astar, slot, budget);
  slot.stage_status[stage_position(StageId::kAstar)] = static_cast<uint8_t>(slot.astar.status);
}

}  // namespace

void run_frame_stage(std::size_t position, PipelineStages& stages, FrameSlot& slot,
                     FrameStepState& state) noexcept {
  if (slot.bad() || position >= kFrameStageCount) return;
  switch (kFrameStages[position].id) {
    case StageId::kMap: map_step(stages, slot, state); break;
    case StageId::kThreshold: threshold_step(stages, slot); break;
    case StageId::kEsdt: esdt_step(stages, slot, state); break;
    case StageId::kEndpoint: endpoint_step(stages, slot, state); break;
    case StageId::kAstar: astar_step(stages, slot, state); break;
    case StageId::kRelease:
    case StageId::kExplore: break;
  }
}

bool run_deferred_stage_work(std::size_t position, PipelineStages& stages) noexcept {
  if (position >= kFrameStageCount) return false;
  switch (kFrameStages[position].id) {
    case StageId::kMap: return stages.map.finish_scan();
    default: return false;
  }
}

void run_frame(PipelineStages& stages, FrameSlot& slot, FrameStepState& state) noexcept {
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    run_frame_stage(i, stages, slot, state);
    (void)run_deferred_stage_work(i, stages);
  }
}

}  // namespace adit
