# One deadline miss or dropped frame, on /adit/deadline_miss
# (DDS topic rt/adit/deadline_miss, type adit::msg::dds_::DeadlineMiss_).
uint64 stamp_ns     # CLOCK_REALTIME when the miss was detected, ns
uint64 frame        # frame sequence number
uint8 stage         # 0 threshold, 1 esdt, 2 endpoint, 3 astar, 4 release (frame dropped), 5 map
float32 latency_ms  # release to end of the stage that overran (or to detection)
float32 budget_ms   # the budget that was exceeded
