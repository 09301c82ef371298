#pragma once
// The frame step: what each frame stage does to a slot, written once. The executor's stage
// threads call run_frame_stage() for their own position; the serial runs (adit run --fast,
// the closed-loop tests, the frame bench) call run_frame() for all of them in order. So the
// same inputs plan the same way in both, and time steps come from the frame's own time
// stamps (slot.sample_stamp_ns), never from the nominal period.
//
// A stage skips a frame already marked bad (its times are still recorded by the caller).
// Each step is noexcept and allocation-free.
#include <cstddef>
#include <cstdint>

#include "runtime/frame_slot.h"
#include "runtime/pipeline_stages.h"

namespace adit {

class ForkJoin;
class EsdtChunks;
class FrameSource;
struct MapSample;

// What the frame step keeps between frames, per pipeline. Each field belongs to the
// thread of the stage that uses it.
struct FrameStepState {
  // Map: when both are set, the scans the source queued for the map alone
  // (FrameSource::take_unmapped) are integrated before the frame's own, through `map_sample`.
  FrameSource* map_backlog = nullptr;
  MapSample* map_sample = nullptr;
  uint64_t backlog_scans_mapped = 0;  // statistic (the map thread's)
  // A frame whose sample is the previous frame's (a source with no newer scan yet) cuts
  // its frame without integrating the scan a second time (log-odds would count it twice).
  bool map_has_previous = false;
  int64_t map_previous_stamp_ns = 0;
  uint64_t repeated_scans = 0;  // statistic: frames that reused the previous frame's scan
  // ESDT: when both are set, the EDT is shared with the helper thread (runtime/fork_join.h);
  // else the ESDT stage runs it alone.
  ForkJoin* esdt_split = nullptr;
  EsdtChunks* esdt_chunks = nullptr;
  // End-point: the sample stamp of the previous frame it saw (the low-pass filter's dt).
  bool endpoint_has_previous = false;
  int64_t endpoint_previous_stamp_ns = 0;
  // A*: with a clock, the search stops at scheduled release + deadline_ns; without
  // (nullptr, the serial runs in simulated time), it runs to its own limits.
  int64_t (*now_ns)() noexcept = nullptr;
  int64_t deadline_ns = 0;
};

// Runs the stage at pipeline `position` (memory/stage_table.h) on `slot`.
void run_frame_stage(std::size_t position, PipelineStages& stages, FrameSlot& slot,
                     FrameStepState& state) noexcept;

// The work of the stage at `position` that its frame does not wait for, run once the slot
// has been handed on (the executor: after publishing it; it must not touch the slot):
// the mapping stage's far cells of the scan (MappingStage::finish_scan). True when there
// was any (the executor times it: RunSummary::deferred_ms).
bool run_deferred_stage_work(std::size_t position, PipelineStages& stages) noexcept;

// Every frame stage in pipeline order, each followed by its deferred work, on one thread.
void run_frame(PipelineStages& stages, FrameSlot& slot, FrameStepState& state) noexcept;

}  // namespace adit
