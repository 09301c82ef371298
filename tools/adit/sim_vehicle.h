#pragma once
// SimVehicle: a simulated vehicle as the simulator's frame sources drive it: physics
// advanced to a time, and the pose and scan there. The closed loop (closed_loop.h) and the
// scripted centreline flight (sim_frame_source.h) are the two. Driven by one thread: the
// vehicle thread of SimThreadSource in real time, or the serial loop in fast mode.
#include "memory/laser_scan.h"
#include "memory/pose.h"

namespace adit::cli {

class SimVehicle {
 public:
  virtual ~SimVehicle() = default;
  // Physics up to t_s (seconds since start). noexcept, allocation-free.
  virtual void advance_to(double t_s) noexcept = 0;
  // The pose and scan at t_s; false when there is none (the flight is over).
  virtual bool sense(double t_s, LaserScan& scan, Pose& pose) noexcept = 0;
  // Nothing more to fly.
  virtual bool finished() const noexcept = 0;
};

}  // namespace adit::cli
