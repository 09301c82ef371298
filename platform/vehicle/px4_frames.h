#pragma once
// PX4's frames against ROS's (REP 103/105): PX4 works in NED (north, east, down) world and
// FRD (forward, right, down) body frames, ROS and adit in ENU (east, north, up) and FLU.
// There is no implicit conversion on the wire (PX4 docs, "ROS 2 & PX4 Frame
// Conventions"): ENU -> NED is (x, y, z) -> (y, x, -z), and a heading psi_enu (CCW from
// east) is psi_ned = pi/2 - psi_enu (CW from north), both wrapped to (-pi, pi].
// Thread-safety: pure functions.
#include <cmath>

#include <Eigen/Core>

namespace adit::vehicle {

inline double wrap_angle(double a) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& ned) noexcept { return {ned.y(), ned.x(), -ned.z()}; }
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& enu) noexcept { return {enu.y(), enu.x(), -enu.z()}; }
inline double ned_yaw_to_enu(double yaw_ned) noexcept { return wrap_angle(1.5707963267948966 - yaw_ned); }
inline double enu_yaw_to_ned(double yaw_enu) noexcept { return wrap_angle(1.5707963267948966 - yaw_enu); }

// The heading (rad, NED: CW from north) of PX4's body-FRD-to-NED quaternion (w, x, y, z).
inline double ned_yaw_of(const Eigen::Vector4d& wxyz) noexcept {
  const double w = wxyz[0], x = wxyz[1], y = wxyz[2], z = wxyz[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace adit::vehicle
