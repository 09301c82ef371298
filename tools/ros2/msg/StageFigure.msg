# One stage's figures over one window of /adit/stage_stats (DDS type adit::msg::dds_::StageFigure_).
string<=15 name     # the stage table's name: map, threshold, esdt, endpoint, astar, explore
uint8 stage         # its StageId (the DeadlineMiss stage number; explore is 6)
uint32 runs         # steps in this window
float32 p50_ms      # step time over this window
float32 p99_ms
float32 max_ms
uint32 overruns     # steps over the budget in this window
float32 budget_ms   # the stage's budget (config budgets.NAME_ms)
