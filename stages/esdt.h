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

// How the x rows and the y and z columns are solved. Both give the same output bit for bit.
enum class EsdtKernel : uint8_t {
  kVector,     // cluttered x rows 8 at a time, y and z columns 8 or 16 a SIMD vector by bounded
               // sweeps, the exact envelope only for the columns a sweep cannot prove (issue 15)
  kReference,  // scalar run lengths on every row and the exact envelope on every column: the
               // transform before issue 15, kept as the oracle the tests and benches compare to
};

struct EsdtConfig {
  GridShape max_shape{50, 50, 50};  // the largest grid step() accepts; scratch is sized from it
  uint32_t workers = 1;             // threads that may share one frame (run_chunk); 1..8
  EsdtKernel kernel = EsdtKernel::kVector;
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

  // The same transform split into independent chunks, so that several threads can share
  // one frame (runtime/fork_join.h): prepare() checks the input as step() does and keeps
  // the views; then every chunk of phase 0 runs, then every chunk of phase 1, each chunk
  // once, by any thread passing its own worker index (< config().workers; two threads
  // never use the same index at once). Chunks of one phase may run concurrently; phase 1
  // must not start before all of phase 0 has finished. The result is step()'s, bit for
  // bit. Phase 0 chunks are groups of z slices (x and y passes), phase 1 chunks groups of
  // y rows (z pass, metres out). After a failed prepare() there are no chunks.
  static constexpr int kPhases = 2;
  EsdtStatus prepare(GridView<const uint8_t> occupied, double resolution_m,
                     GridView<float> esdf_m) noexcept;
  int chunks(int phase) const noexcept;
  void run_chunk(int phase, int chunk, uint32_t worker) noexcept;

  const EsdtConfig& config() const noexcept { return config_; }

  EsdtStage(EsdtStage&&) noexcept;
  EsdtStage& operator=(EsdtStage&&) noexcept;
  ~EsdtStage();

 private:
  struct Scratch;
  struct Frame {  // the frame prepare() accepted
    GridView<const uint8_t> occupied{};
    GridView<float> esdf_m{};
    float resolution_m = 1.0f;
    bool narrow = false;  // 16-bit sweep lanes (stages/esdt_sweep.h): the frame is small enough
    int chunks[kPhases] = {0, 0};
  };
  EsdtStage(const EsdtConfig& config, std::unique_ptr<Scratch> scratch);
  EsdtConfig config_;
  std::unique_ptr<Scratch> scratch_;
  Frame frame_{};
};

}  // namespace adit
