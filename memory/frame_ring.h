#pragma once
// FrameRing<Slot>: K preallocated slots moved through a chain of stages by sequence
// numbers, never copied, never behind a mutex (the LMAX/iceoryx pattern).
//
// Cursor 0 belongs to the producer (the release thread), cursor i (1..stages) to stage i.
// Cursor c's value is how many sequences its owner has finished. Sequence s lives in slot
// s % K. Rules (each enforced by the caller using the queries below):
//   - the producer may write sequence s once the last stage's cursor > s - K (can_claim),
//   - stage i may work on sequence s once cursor i-1 > s (wait_upstream).
// So a slot has exactly one owner at a time and the publish/wait pair orders its contents.
//
// Stopping drains: when a producer or stage leaves it close()s its own cursor; a stage
// waiting downstream then finishes every sequence already published and leaves in turn,
// so the frame in flight completes. abort() wakes everybody and makes waits fail at once.
//
// Thread-safety: each cursor has one publishing thread; slot(s) is owned as above.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "memory/sequence_cursor.h"

namespace adit {

template <class Slot>
class FrameRing {
 public:
  // Builds `slot_count` slots by calling make_slot(i) (start-up only: this allocates),
  // and stages + 1 cursors. slot_count >= 1, stages >= 1.
  template <class MakeSlot>
  FrameRing(std::size_t slot_count, std::size_t stages, MakeSlot&& make_slot)
      : cursors_(new SequenceCursor[stages + 1]), stages_(stages) {
    slots_.reserve(slot_count);
    for (std::size_t i = 0; i < slot_count; ++i) slots_.push_back(make_slot(i));
  }
  FrameRing(const FrameRing&) = delete;
  FrameRing& operator=(const FrameRing&) = delete;

  std::size_t slot_count() const noexcept { return slots_.size(); }
  std::size_t stages() const noexcept { return stages_; }
  Slot& slot(uint64_t seq) noexcept { return slots_[seq % slots_.size()]; }
  Slot& slot_at(std::size_t index) noexcept { return slots_[index]; }

  // Producer: true when slot(seq) is free, i.e. the last stage finished seq - K. Never blocks.
  bool can_claim(uint64_t seq) const noexcept {
    return seq < slots_.size() || cursors_[stages_].value() > seq - slots_.size();
  }
  // Producer (cursor 0) or stage i (cursor i): seq and everything before it is done.
  void publish(std::size_t cursor, uint64_t seq) noexcept { cursors_[cursor].publish(seq + 1); }
  // Stage i (1..stages): waits until cursor i-1 > seq. False when upstream closed without
  // publishing seq, or after abort(): the stage should then close its cursor and leave.
  bool wait_upstream(std::size_t stage, uint64_t seq) noexcept {
    return cursors_[stage - 1].wait_greater(seq, &aborted_);
  }
  // The owner of `cursor` leaves; downstream drains what was published, then leaves.
  void close(std::size_t cursor) noexcept { cursors_[cursor].close(); }
  // Makes every current and future wait return false (frames in flight are abandoned).
  void abort() noexcept {
    aborted_.store(true, std::memory_order_seq_cst);
    for (std::size_t i = 0; i <= stages_; ++i) cursors_[i].notify();
  }
  bool aborted() const noexcept { return aborted_.load(std::memory_order_acquire); }
  const SequenceCursor& cursor(std::size_t i) const noexcept { return cursors_[i]; }

 private:
  std::vector<Slot> slots_;
  std::unique_ptr<SequenceCursor[]> cursors_;
  std::size_t stages_;
  std::atomic<bool> aborted_{false};
};

}  // namespace adit
