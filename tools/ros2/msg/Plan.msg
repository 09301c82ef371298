# The plan of one frame, on /adit/plan (best effort, keep-last 1)
# (DDS topic rt/adit/plan, type adit::msg::dds_::Plan_).
uint64 stamp_ns          # CLOCK_REALTIME of the frame's scheduled release, ns
uint64 frame             # frame sequence number
uint8 plan_status        # AstarStatus
uint8 endpoint_status    # EndpointStatus
float32[3] vehicle_m     # vehicle position, world frame, m
float32[3] end_point_m   # filtered end-point, world frame, m
uint32 count             # valid points in points_m (<= 256)
float32[768] points_m    # path: 256 points x (x, y, z), world frame, m; first count are valid
