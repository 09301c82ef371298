#pragma once
// The `adit run` config file: every field of PipelineConfig and of the four stage configs,
// by dotted name, with its range (platform/config_file.h does the parsing and checking).
//   adit run --print-config   prints the defaults as a file that --config accepts.
#include <string>

#include "memory/expected.h"
#include "platform/config_file.h"
#include "runtime/pipeline_config.h"

namespace adit::cli {

// Registers every field of `config` in `binder`; `config` must outlive the binder.
// Thread policies are strings "FIFO" / "OTHER", bound through `policies` (6 entries, in
// the order release, threshold, esdt, endpoint, astar, telemetry), applied by
// apply_policies() after a load.
// Threads with a [threads.NAME] table: release, the frame stages, explore, telemetry.
inline constexpr std::size_t kThreadKeyCount = kFrameStageCount + 3;
struct PolicyNames {
  std::string names[kThreadKeyCount];
};
void bind_pipeline_config(ConfigBinder& binder, PipelineConfig& config, PolicyNames& policies);
void apply_policies(const PolicyNames& policies, PipelineConfig& config);

// Loads `path` over the defaults in `config`. Errors name the file, line, key and value.
Status load_pipeline_config(const std::string& path, PipelineConfig& config);
// The config as a file (all keys, current values, ranges as comments).
std::string dump_pipeline_config(const PipelineConfig& config);

}  // namespace adit::cli
