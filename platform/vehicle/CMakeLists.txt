# The vehicle interface's middleware-free half: what a real vehicle's samples must satisfy
# (input_check.h), how any LaserScan geometry becomes the paper's scan model
# (scan_model.h), PX4's NED/FRD frames (px4_frames.h), the odometry history a scan's pose
# is interpolated from (pose_history.h) and the setpoint taken from a path (setpoint.h).
# Unit-tested without DDS; platform/dds puts it on the wire.
adit_glob_library(platform_vehicle DEPS adit::memory Eigen3::Eigen)
