#pragma once
// Pose of the vehicle (or of a scan) in the world frame: position in metres, heading
// (yaw) in radians, counter-clockwise from +x. The paper's state xi = [x, y, z, psi].
#include <Eigen/Core>

namespace adit {

struct Pose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

}  // namespace adit
