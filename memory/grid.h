#pragma once
// Grid<T>: owning voxel storage allocated once for a maximum shape, and GridView<T>:
// a non-owning pointer + shape that stages take as caller-owned buffers.
// Thread-safety: none; a grid is handed between threads by the frame ring, not shared.
#include <cstring>
#include <memory>

#include "memory/grid_shape.h"

namespace adit {

template <class T>
struct GridView {
  T* data = nullptr;
  GridShape shape{};

  T& operator[](std::size_t i) const noexcept { return data[i]; }
  T& at(Index3 p) const noexcept { return data[shape.index(p)]; }
  std::size_t size() const noexcept { return shape.voxels(); }
  operator GridView<const T>() const noexcept { return {data, shape}; }  // NOLINT
};

template <class T>
class Grid {
 public:
  Grid() = default;
  // Allocates storage for `capacity` (all of it, value-initialised, so pages are touched
  // at start-up and not on the hot path) and sets the shape to it.
  explicit Grid(GridShape capacity)
      : capacity_(capacity), shape_(capacity),
        data_(capacity.voxels() ? new T[capacity.voxels()]() : nullptr) {}

  // Changes the logical shape without allocating. Returns false and changes nothing
  // when `shape` does not fit the capacity's voxel count.
  bool reshape(GridShape shape) noexcept {
    if (shape.empty() || shape.voxels() > capacity_.voxels()) return false;
    shape_ = shape;
    return true;
  }
  void fill(const T& value) noexcept {
    for (std::size_t i = 0; i < shape_.voxels(); ++i) data_[i] = value;
  }

  GridShape shape() const noexcept { return shape_; }
  GridShape capacity() const noexcept { return capacity_; }
  std::size_t size() const noexcept { return shape_.voxels(); }
  T* data() noexcept { return data_.get(); }
  const T* data() const noexcept { return data_.get(); }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  T& at(Index3 p) noexcept { return data_[shape_.index(p)]; }
  const T& at(Index3 p) const noexcept { return data_[shape_.index(p)]; }
  GridView<T> view() noexcept { return {data_.get(), shape_}; }
  GridView<const T> view() const noexcept { return {data_.get(), shape_}; }

 private:
  GridShape capacity_{};
  GridShape shape_{};
  std::unique_ptr<T[]> data_;
};

}  // namespace adit
