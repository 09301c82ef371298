#pragma once
// EsdtChunks: the signed EDT's split form (stages/esdt.h: prepare, then independent chunks
// in kPhases phases) as a ForkJoin task, participant = the EDT's worker scratch set. Used
// by the executor's ESDT thread and by the split benchmark.
#include <cstdint>

#include "runtime/fork_join.h"
#include "stages/esdt.h"

namespace adit {

class EsdtChunks final : public ChunkedTask {
 public:
  explicit EsdtChunks(EsdtStage& stage) noexcept : stage_(&stage) {}
  int phases() const noexcept override { return EsdtStage::kPhases; }
  int chunks(int phase) const noexcept override { return stage_->chunks(phase); }
  void run_chunk(int phase, int chunk, uint32_t participant) noexcept override {
    stage_->run_chunk(phase, chunk, participant);
  }

 private:
  EsdtStage* stage_;
};

}  // namespace adit
