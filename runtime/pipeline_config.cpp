#include "runtime/pipeline_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace adit {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

Status positive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) return make_error(std::string(field) + " = " + num(v) + ": must be > 0");
  return {};
}
Status non_negative(const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) return make_error(std::string(field) + " = " + num(v) + ": must be >= 0");
  return {};
}

}  // namespace

const char* explorer_kind_name(ExplorerKind kind) noexcept {
  switch (kind) {
    case ExplorerKind::kAdit: return "adit";
    case ExplorerKind::kNearestFrontier: return "frontier";
  }
  return "?";
}

bool explorer_kind_from_name(const std::string& name, ExplorerKind& kind) noexcept {
  if (name == "adit") {
    kind = ExplorerKind::kAdit;
  } else if (name == "frontier") {
    kind = ExplorerKind::kNearestFrontier;
  } else {
    return false;
  }
  return true;
}

int32_t PipelineConfig::voxels_per_edge() const noexcept {
  if (!(resolution_m > 0.0) || !std::isfinite(local_map_size_m / resolution_m)) return 0;
  const double n = std::round(local_map_size_m / resolution_m);
  return n >= 1.0 && n <= 4096.0 ? static_cast<int32_t>(n) : 0;
}

GridShape PipelineConfig::max_shape() const noexcept {
  const int32_t n = voxels_per_edge();
  return GridShape{n, n, n};
}

uint32_t PipelineConfig::path_capacity() const noexcept {
  if (max_path_voxels != 0) return max_path_voxels;
  return 64u * static_cast<uint32_t>(voxels_per_edge() > 0 ? voxels_per_edge() : 0);
}

uint32_t PipelineConfig::astar_expansion_cap() const noexcept {
  if (astar.max_expansions != 0) return astar.max_expansions;
  const double cap = std::floor(budgets_ms[StageId::kAstar] * 1e6 / astar_ns_per_expansion);
  constexpr double kMaxCap = 1073741824.0;  // 2^30, the config key's range
  if (!(cap >= 1.0)) return 1;
  return static_cast<uint32_t>(std::min(cap, kMaxCap));
}

Status PipelineConfig::validate() const {
  if (Status v = vehicle.validate(); !v) return v;
  if (Status s = positive("period_ms", period_ms); !s) return s;
  if (Status s = positive("deadline_ms", deadline_ms); !s) return s;
  if (slots < 1 || slots > 64) {
    return make_error("slots = " + std::to_string(slots) + ": must be in 1..64");
  }
  if (Status s = positive("resolution_m", resolution_m); !s) return s;
  if (Status s = positive("local_map_size_m", local_map_size_m); !s) return s;
  const double n = std::round(local_map_size_m / resolution_m);
  if (n < 2.0 || n > 1024.0) {
    return make_error("local_map_size_m / resolution_m = " + num(local_map_size_m) + " / " +
                      num(resolution_m) + ": must give 2..1024 voxels per edge");
  }
  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    const std::string key = std::string("budgets.") + kFrameStages[i].budget_key;
    if (Status s = non_negative(key.c_str(), budgets_ms.stage_ms[i]); !s) return s;
    if (Status s = rt::validate(threads.stages[i]); !s) return make_error("threads: " + s.error().message);
  }
  if (Status s = non_negative("budgets.explore_ms", budgets_ms.explore_ms); !s) return s;
  if (Status s = positive("astar.ns_per_expansion", astar_ns_per_expansion); !s) return s;
  for (const rt::ThreadConfig* t : {&threads.release, &threads.explore, &threads.telemetry}) {
    if (Status s = rt::validate(*t); !s) return make_error("threads: " + s.error().message);
  }
  if (threads.esdt_helper_cpu < -1) {
    return make_error("threads.esdt_helper_cpu = " + std::to_string(threads.esdt_helper_cpu) +
                      ": must be >= -1 (-1: unpinned)");
  }
  if (telemetry_queue_capacity < 1) {
    return make_error("telemetry_queue_capacity = 0: must be >= 1");
  }
  if (plan_queue_capacity < 1) return make_error("plan_queue_capacity = 0: must be >= 1");
  bool seen[kFrameStageCount] = {};
  for (const FaultInjection& f : inject_overruns) {
    const std::size_t i = stage_position(f.stage);
    if (i >= kFrameStageCount) {
      return make_error("inject_overruns: stage must be one of the frame stages");
    }
    if (seen[i]) {
      return make_error(std::string("inject_overruns: stage ") + stage_name(f.stage) +
                        " given twice; one injection per stage");
    }
    seen[i] = true;
    if (f.every < 1) return make_error("inject_overruns: every = 0: must be >= 1");
    if (Status s = non_negative("inject_overruns.extra_ms", f.extra_ms); !s) return s;
  }
  return {};
}

}  // namespace adit
