#pragma once
// What a vehicle flies, given the planner's newest plan and the explorer's decision: one
// rule for every consumer of plans (the simulator's closed loop, tools/adit/closed_loop.cpp,
// and the DDS vehicle link, platform/dds/vehicle_link.cpp), so a vehicle on DDS flies as
// the simulated one does.
//  - A new plan: its path when it has one; a failed plan hovers at the frame's clearest
//    point next to the vehicle (else where it is). Once DONE, plans are flown home only
//    until the vehicle is over home (within kOverHomeM), then it hovers there.
//  - A new decision: the explorer's own trail back replaces it while the planner has no
//    usable plan, and when DONE it is the hover over home.
// Thread-safety: pure functions.
#include <cstdint>

namespace adit::vehicle {

inline constexpr double kOverHomeM = 0.3;  // DONE: within this of home the vehicle hovers there

enum class PlanMove : uint8_t {
  kKeep,       // the plan changes nothing (DONE and over home, or nothing to fly)
  kFollow,     // fly the plan's path
  kHold,       // hover at the plan's hold point (the frame's clearest point)
  kHoverHere,  // hover where the vehicle is
};

inline PlanMove on_new_plan(bool done, bool over_home, bool has_path, bool has_hold) noexcept {
  if (done && (over_home || !has_path)) return PlanMove::kKeep;
  if (has_path) return PlanMove::kFollow;
  return has_hold ? PlanMove::kHold : PlanMove::kHoverHere;
}

inline bool fly_trail(bool done, bool over_home, bool plan_usable, bool is_trail, uint32_t count) noexcept {
  if (!is_trail || count == 0) return false;
  const bool hover_home = done && (over_home || !plan_usable);
  return hover_home || (!done && !plan_usable);
}

}  // namespace adit::vehicle
