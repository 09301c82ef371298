#pragma once
// Process statistics for `adit run`'s summary: RSS, page faults and per-thread CPU time
// and context switches between two snapshots (platform/proc_stats.h when it is built).
#include <string>

namespace adit::cli {

struct ProcSnapshotHandle {
  std::string json;  // the snapshot in the form proc_stats renders, or "" when unavailable
  void* opaque = nullptr;
};

ProcSnapshotHandle take_process_snapshot();
// {"rss_kb_start", "rss_kb_end", "minor_faults_after_start", ...} or "" when unavailable.
std::string process_snapshots_json(const ProcSnapshotHandle& start, const ProcSnapshotHandle& end);

}  // namespace adit::cli
