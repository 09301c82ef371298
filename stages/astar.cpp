// Placeholder; the A* implementation replaces this file.
#include "stages/astar.h"

namespace adit {
struct AstarStage::Nodes {};
AstarStage::AstarStage(const AstarConfig& config, std::unique_ptr<Nodes> nodes)
    : config_(config), nodes_(std::move(nodes)) {}
AstarStage::AstarStage(AstarStage&&) noexcept = default;
AstarStage& AstarStage::operator=(AstarStage&&) noexcept = default;
AstarStage::~AstarStage() = default;
Expected<AstarStage> AstarStage::create(const AstarConfig& config) {
  return AstarStage(config, std::make_unique<Nodes>());
}
AstarResult AstarStage::plan(GridView<const float>, double, Index3, Index3, const AstarBudget&,
                             PathView& path) noexcept {
  path.count = 0;
  return AstarResult{AstarStatus::kBadInput, {}, 0.0, 0.0, 0};
}
}  // namespace adit
