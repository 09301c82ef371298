# Every stage by name, once a second, on /adit/stage_stats
# (DDS topic rt/adit/stage_stats, type adit::msg::dds_::StageStats_): the frame stages in
# pipeline order, then the explorer.
uint64 stamp_ns           # CLOCK_REALTIME at the end of the window, ns
float32 window_s
uint32 count              # valid entries in stages (<= 8)
StageFigure[8] stages
