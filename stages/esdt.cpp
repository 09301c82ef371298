// Placeholder; the exact signed EDT replaces this file.
#include "stages/esdt.h"

namespace adit {
struct EsdtStage::Scratch {};
EsdtStage::EsdtStage(const EsdtConfig& config, std::unique_ptr<Scratch> scratch)
    : config_(config), scratch_(std::move(scratch)) {}
EsdtStage::EsdtStage(EsdtStage&&) noexcept = default;
EsdtStage& EsdtStage::operator=(EsdtStage&&) noexcept = default;
EsdtStage::~EsdtStage() = default;
Expected<EsdtStage> EsdtStage::create(const EsdtConfig& config) {
  return EsdtStage(config, std::make_unique<Scratch>());
}
EsdtStatus EsdtStage::step(GridView<const uint8_t>, double, GridView<float>) noexcept {
  return EsdtStatus::kBadResolution;
}
}  // namespace adit
