#pragma once
// Threshold stage (paper Eq. 3 / Algorithm 1 line 3): occupancy probability grid
// (uint8, 0-100, 255 = unknown) -> occupied flags (uint8, 1 occupied, 0 free).
#include <cstdint>

#include "memory/expected.h"
#include "memory/grid.h"

namespace adit {

inline constexpr uint8_t kOccupancyUnknown = 255;

struct ThresholdConfig {
  int occupied_above = 70;           // T_zeta: a value > this is occupied; range 0-100
  bool unknown_is_occupied = false;  // the paper treats unknown (255) as free
};

enum class ThresholdStatus : uint8_t {
  kOk,
  kShapeMismatch,  // input and output shapes differ
  kBadValue,       // a value in 101..254; output is still fully written (bad voxels occupied)
};

struct ThresholdResult {
  ThresholdStatus status = ThresholdStatus::kOk;
  std::size_t bad_values = 0;        // voxels with a value in 101..254
  std::size_t first_bad_index = 0;   // linear index of the first such voxel
  std::size_t occupied = 0;          // voxels marked occupied
};

class ThresholdStage {
 public:
  // Validates the config (occupied_above in 0..100), naming the field and value on error.
  static Expected<ThresholdStage> create(const ThresholdConfig& config);

  // Thread-safety: const, reentrant. No allocation.
  ThresholdResult step(GridView<const uint8_t> occupancy, GridView<uint8_t> occupied) const noexcept;

  const ThresholdConfig& config() const noexcept { return config_; }

 private:
  explicit ThresholdStage(const ThresholdConfig& config) : config_(config) {}
  ThresholdConfig config_;
};

}  // namespace adit
