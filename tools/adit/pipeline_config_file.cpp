#include "tools/adit/pipeline_config_file.h"

namespace adit::cli {
namespace {

rt::ThreadConfig* thread_at(PipelineConfig& config, int i) {
  rt::ThreadConfig* threads[6] = {&config.threads.release, &config.threads.threshold,
                                  &config.threads.esdt,    &config.threads.endpoint,
                                  &config.threads.astar,   &config.threads.telemetry};
  return threads[i];
}
const char* const kThreadKeys[6] = {"release", "threshold", "esdt", "endpoint", "astar", "telemetry"};

}  // namespace

void bind_pipeline_config(ConfigBinder& b, PipelineConfig& c, PolicyNames& policies) {
  b.add("pipeline.period_ms", &c.period_ms, 1.0, 10000.0);
  b.add("pipeline.deadline_ms", &c.deadline_ms, 1.0, 10000.0);
  b.add("pipeline.slots", &c.slots, uint32_t{1}, uint32_t{64});
  b.add("pipeline.resolution_m", &c.resolution_m, 0.01, 1.0);
  b.add("pipeline.local_map_size_m", &c.local_map_size_m, 0.5, 20.0);
  b.add("pipeline.max_path_voxels", &c.max_path_voxels, uint32_t{0}, uint32_t{1} << 24);
  b.add_bool("pipeline.lock_memory", &c.lock_memory);
  b.add("pipeline.telemetry_queue_capacity", &c.telemetry_queue_capacity, uint32_t{16}, uint32_t{1} << 20);
  b.add("pipeline.plan_queue_capacity", &c.plan_queue_capacity, uint32_t{1}, uint32_t{4096});

  b.add("budgets.threshold_ms", &c.budgets_ms.threshold_ms, 0.0, 10000.0);
  b.add("budgets.esdt_ms", &c.budgets_ms.esdt_ms, 0.0, 10000.0);
  b.add("budgets.endpoint_ms", &c.budgets_ms.endpoint_ms, 0.0, 10000.0);
  b.add("budgets.astar_ms", &c.budgets_ms.astar_ms, 0.0, 10000.0);

  for (int i = 0; i < 6; ++i) {
    rt::ThreadConfig* t = thread_at(c, i);
    const std::string prefix = std::string("threads.") + kThreadKeys[i] + ".";
    b.add(prefix + "cpu", &t->cpu, -1, 1023);
    policies.names[i] = rt::to_string(t->policy);
    b.add_string(prefix + "policy", &policies.names[i], {"FIFO", "OTHER"});
    b.add(prefix + "priority", &t->priority, 0, 99);
  }
  // The ESDT helper thread takes the policy and priority of threads.esdt.
  b.add_bool("threads.esdt_helper.enabled", &c.threads.esdt_helper_enabled);
  b.add("threads.esdt_helper.cpu", &c.threads.esdt_helper_cpu, -1, 1023);

  b.add("threshold.occupied_above", &c.threshold.occupied_above, 0, 100);
  b.add_bool("threshold.unknown_is_occupied", &c.threshold.unknown_is_occupied);

  b.add("endpoint.samples", &c.endpoint.samples, uint32_t{1}, kMaxScanBeams);
  b.add("endpoint.horizon_m", &c.endpoint.horizon_m, 1.0, 1000.0);
  b.add("endpoint.max_range_m", &c.endpoint.max_range_m, 1.0, 1000.0);
  b.add("endpoint.lpf_time_constant_s", &c.endpoint.lpf_time_constant_s, 0.0, 100.0);

  b.add("astar.robot_radius_m", &c.astar.robot_radius_m, 0.0, 10.0);
  b.add("astar.epsilon", &c.astar.epsilon, 0.0, 100.0);
  b.add("astar.obstacle_weight", &c.astar.obstacle_weight, 0.0, 1e6);
  b.add("astar.clearance_ref_m", &c.astar.clearance_ref_m, 0.0, 100.0);
  b.add("astar.goal_search_radius_m", &c.astar.goal_search_radius_m, 0.0, 100.0);
  b.add("astar.max_expansions", &c.astar.max_expansions, uint32_t{0}, uint32_t{1} << 30);
  b.add("astar.goal_pocket_voxels", &c.astar.goal_pocket_voxels, uint32_t{0}, uint32_t{1} << 30);
}

void apply_policies(const PolicyNames& policies, PipelineConfig& config) {
  for (int i = 0; i < 6; ++i) {
    thread_at(config, i)->policy =
        policies.names[i] == "FIFO" ? rt::SchedPolicy::kFifo : rt::SchedPolicy::kOther;
  }
}

Status load_pipeline_config(const std::string& path, PipelineConfig& config) {
  PipelineConfig loaded = config;
  PolicyNames policies;
  ConfigBinder binder;
  bind_pipeline_config(binder, loaded, policies);
  Status status = binder.load_file(path);
  if (!status) return status;
  apply_policies(policies, loaded);
  config = loaded;
  return {};
}

std::string dump_pipeline_config(const PipelineConfig& config) {
  PipelineConfig copy = config;
  PolicyNames policies;
  ConfigBinder binder;
  bind_pipeline_config(binder, copy, policies);
  return binder.dump();
}

}  // namespace adit::cli
