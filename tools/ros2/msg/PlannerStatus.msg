# adit's status, 10 Hz on /NS/adit/status (DDS type adit::msg::dds_::PlannerStatus_).
std_msgs/Header header   # stamp: when published; frame_id: the odometry frame
string<=15 state         # "explore", "return", "home", "hold" (inputs stale) or "done"
uint64 frame             # frames released since start
uint64 stale_frames      # frames made bad by stale odometry or scans, since start
uint64 rejected_samples  # input samples rejected (any reason), since start
uint64 scans_mapped      # scans integrated into the map, since start
