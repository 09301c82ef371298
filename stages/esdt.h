#pragma once
// Exact signed Euclidean distance transform (the ESDF), separable and linear-time
// (Felzenszwalb & Huttenlocher 2012, squared distances per axis, lower envelope of parabolas).
//
// For a free voxel: + distance from its centre to the nearest occupied voxel's centre;
// for an occupied voxel: - distance to the nearest free voxel's centre. Metres
// (voxel units x resolution). No occupied voxel: every value +inf; no free voxel: -inf.
#include <cstdint>
#include <memory>

#include "memory/expected.h"
#include "memory/grid.h"

namespace adit {

struct EsdtConfig {
  GridShape max_shape{50, 50, 50};  // the largest grid step() accepts; scratch is sized from it
};

enum class EsdtStatus : uint8_t {
  kOk,
  kShapeTooLarge,   // input shape does not fit max_shape (or has an axis < 1)
  kShapeMismatch,   // input and output shapes differ
  kBadResolution,   // resolution_m not finite or <= 0
};

class EsdtStage {
 public:
  // Validates max_shape (every axis >= 1) and preallocates all scratch.
  static Expected<EsdtStage> create(const EsdtConfig& config);

  // occupied: 1 = occupied, 0 = free (any non-zero counts as occupied).
  // esdf_m: output, same shape. Thread-safety: not reentrant (owns scratch); one caller at a
  // time. No allocation.
  EsdtStatus step(GridView<const uint8_t> occupied, double resolution_m,
                  GridView<float> esdf_m) noexcept;

  const EsdtConfig& config() const noexcept { return config_; }

  EsdtStage(EsdtStage&&) noexcept;
  EsdtStage& operator=(EsdtStage&&) noexcept;
  ~EsdtStage();

 private:
  struct Scratch;
  EsdtStage(const EsdtConfig& config, std::unique_ptr<Scratch> scratch);
  EsdtConfig config_;
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace adit
