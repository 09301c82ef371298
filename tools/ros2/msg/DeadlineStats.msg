# adit deadline statistics, once a second on /adit/deadline_stats
# (DDS topic rt/adit/deadline_stats, type adit::msg::dds_::DeadlineStats_).
# Fields match platform/dds/adit_telemetry.idl one for one; keep them in sync.
uint64 stamp_ns          # CLOCK_REALTIME at the end of the window, ns
uint64 frames            # frames released since start
uint64 completed         # frames whose plan was produced before the deadline, since start
uint64 misses            # frames that missed their deadline, since start
uint64 drops             # frames dropped (never started), since start
float32 period_ms        # configured period
float32 window_s         # length of this statistics window
float32 latency_p50_ms   # release-to-plan latency over this window
float32 latency_p99_ms
float32 latency_max_ms
float32 jitter_p99_us    # |actual release - scheduled release| over this window
float32 jitter_max_us
float32[4] stage_max_ms  # worst time this window: threshold, esdt, endpoint, astar
