// Placeholder until platform/proc_stats lands: no process statistics.
#include "tools/adit/process_stats.h"

namespace adit::cli {
ProcSnapshotHandle take_process_snapshot() { return {}; }
std::string process_snapshots_json(const ProcSnapshotHandle&, const ProcSnapshotHandle&) { return ""; }
}  // namespace adit::cli
