// Placeholder; the end-point selection replaces this file.
#include "stages/endpoint.h"

namespace adit {
Expected<EndpointStage> EndpointStage::create(const EndpointConfig& config) {
  return EndpointStage(config);
}
EndpointResult EndpointStage::step(const LaserScan&, const Pose&, double) noexcept {
  return EndpointResult{};
}
}  // namespace adit
