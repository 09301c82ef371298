#pragma once
// Plausibility checks for received telemetry samples. Anyone on the domain can publish on
// adit's topics, so a subscriber treats every field as untrusted: a sample with a NaN or
// infinite float, a negative time, a stage number > 4, a point count > 256 or counters
// that contradict each other is malformed and is skipped (and counted) by the caller.
#include "platform/dds/topics.h"

namespace adit::dds {

bool stats_sample_ok(const adit_msg_dds__DeadlineStats_& s) noexcept;
bool miss_sample_ok(const adit_msg_dds__DeadlineMiss_& s) noexcept;
bool plan_sample_ok(const adit_msg_dds__Plan_& s) noexcept;
// count <= 8; every entry in use: a NUL-terminated name, finite non-negative times.
bool stage_stats_sample_ok(const adit_msg_dds__StageStats_& s) noexcept;

}  // namespace adit::dds
