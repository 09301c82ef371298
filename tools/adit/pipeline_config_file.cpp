#include "tools/adit/pipeline_config_file.h"

#include <array>

namespace adit::cli {
namespace {

// Every thread with a [threads.NAME] table: the release, each frame stage (named as the
// stage table says), the explorer and telemetry. Index i is PolicyNames::names[i].
struct ThreadKey {
  const char* key;
  rt::ThreadConfig* thread;
};
std::array<ThreadKey, kThreadKeyCount> thread_keys(PipelineConfig& c) {
  std::array<ThreadKey, kThreadKeyCount> t{};
  std::size_t i = 0;
  t[i++] = {"release", &c.threads.release};
  for (std::size_t k = 0; k < kFrameStageCount; ++k) t[i++] = {kFrameStages[k].name, &c.threads.stages[k]};
  t[i++] = {kExploreStage.name, &c.threads.explore};
  t[i++] = {"telemetry", &c.threads.telemetry};
  return t;
}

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

  for (std::size_t i = 0; i < kFrameStageCount; ++i) {
    b.add(std::string("budgets.") + kFrameStages[i].budget_key, &c.budgets_ms.stage_ms[i], 0.0, 10000.0);
  }
  b.add(std::string("budgets.") + kExploreStage.budget_key, &c.budgets_ms.explore_ms, 0.0, 10000.0);

  const std::array<ThreadKey, kThreadKeyCount> threads = thread_keys(c);
  for (std::size_t i = 0; i < threads.size(); ++i) {
    rt::ThreadConfig* t = threads[i].thread;
    const std::string prefix = std::string("threads.") + threads[i].key + ".";
    b.add(prefix + "cpu", &t->cpu, -1, 1023);
    policies.names[i] = rt::to_string(t->policy);
    b.add_string(prefix + "policy", &policies.names[i], {"FIFO", "OTHER"});
    b.add(prefix + "priority", &t->priority, 0, 99);
  }
  // The ESDT helper thread takes the policy and priority of threads.esdt.

  b.add_bool("threads.esdt_helper.enabled", &c.threads.esdt_helper_enabled);
  b.add("threads.esdt_helper.cpu", &c.threads.esdt_helper_cpu, -1, 1023);

  b.add("map.resolution_m", &c.map.resolution_m, 0.005, 10.0);
  b.add("map.pool_blocks", &c.map.pool_blocks, uint32_t{1}, uint32_t{1} << 20);
  b.add("map.max_range_m", &c.map.max_range_m, 0.1, 1000.0);
  b.add("map.no_return_free_m", &c.map.no_return_free_m, 0.0, 1000.0);
  b.add("map.band_floor_m", &c.map.band_floor_m, -1000.0, 1000.0);
  b.add("map.band_ceiling_m", &c.map.band_ceiling_m, -1000.0, 1000.0);

  b.add_bool("explore.enabled", &c.explore_enabled);
  b.add("explore.frontier_max_cells", &c.explorer.frontier_max_cells, uint32_t{0}, uint32_t{1} << 26);
  // The explorer's dead-end timers and route following (ExplorerConfig; the baseline takes
  // arrive_m, no_progress_*, route_* from here too).
  b.add("explore.dead_end_time_s", &c.explorer.dead_end_time_s, 0.01, 600.0);
  b.add("explore.no_frontier_time_s", &c.explorer.no_frontier_time_s, 0.01, 600.0);
  b.add("explore.no_progress_time_s", &c.explorer.no_progress_time_s, 0.01, 600.0);
  b.add("explore.no_progress_m", &c.explorer.no_progress_m, 0.01, 100.0);
  b.add("explore.commit_time_s", &c.explorer.commit_time_s, 0.01, 600.0);
  b.add("explore.frontier_every", &c.explorer.frontier_every, uint32_t{1}, uint32_t{1000});
  b.add("explore.frontier_radius_m", &c.explorer.frontier_radius_m, 0.1, 1000.0);
  b.add("explore.behind_frontier_m", &c.explorer.behind_frontier_m, 0.0, 1000.0);
  b.add("explore.branch_goal_m", &c.explorer.branch_goal_m, 0.1, 100.0);
  b.add("explore.arrive_m", &c.explorer.arrive_m, 0.05, 100.0);
  b.add("explore.revisit_m", &c.explorer.revisit_m, 0.1, 10000.0);
  b.add("explore.route_refresh_every", &c.explorer.route_refresh_every, uint32_t{1}, uint32_t{1000});
  b.add("explore.route_ahead_m", &c.explorer.route_ahead_m, 0.1, 100.0);
  // The Explorer's frontier search: coarse cell edge (a whole number of map cells) and the
  // cells kept off the walls.
  b.add("explore.frontier_cell_m", &c.explorer.frontier.cell_m, 0.005, 10.0);
  b.add("explore.frontier_clearance_cells", &c.explorer.frontier.clearance_cells, uint32_t{0}, uint32_t{8});
  // The Explorer's frontier in metres (its edge cells' length within the half window), the
  // search on the planner's cells (overrides the two above), and the frontier cells (of
  // every second map cell) the half disc ahead needs to go on.
  b.add("explore.frontier_window_half_m", &c.explorer.frontier_window_half_m, 0.01, 10.0);
  b.add("explore.frontier_min_length_m", &c.explorer.frontier_min_length_m, 0.01, 100.0);
  b.add_bool("explore.frontier_as_planner", &c.explorer.frontier_as_planner);
  b.add("explore.frontier_ahead_cells", &c.explorer.min_frontier_cells, uint32_t{1}, uint32_t{100000});

  b.add_string("vehicle.odom_frame", &c.vehicle.odom_frame, {});
  b.add_string("vehicle.base_frame", &c.vehicle.base_frame, {});
  b.add_string("vehicle.laser_frame", &c.vehicle.laser_frame, {});
  b.add("vehicle.laser_offset_x_m", &c.vehicle.laser_offset_m[0], -10.0, 10.0);
  b.add("vehicle.laser_offset_y_m", &c.vehicle.laser_offset_m[1], -10.0, 10.0);
  b.add("vehicle.laser_offset_z_m", &c.vehicle.laser_offset_m[2], -10.0, 10.0);
  b.add("vehicle.laser_yaw_rad", &c.vehicle.laser_yaw_rad, -7.0, 7.0);
  b.add("vehicle.odom_timeout_s", &c.vehicle.odom_timeout_s, 0.001, 60.0);
  b.add("vehicle.scan_timeout_s", &c.vehicle.scan_timeout_s, 0.001, 60.0);
  b.add("vehicle.max_future_s", &c.vehicle.max_future_s, 0.0, 3600.0);
  b.add("vehicle.band_half_height_m", &c.vehicle.band_half_height_m, 0.01, 100.0);
  b.add("vehicle.map_rate_hz", &c.vehicle.map_rate_hz, 0.01, 10.0);
  b.add("vehicle.map_max_cells", &c.vehicle.map_max_cells, uint32_t{1024}, uint32_t{1} << 26);
  b.add("setpoint.lookahead_m", &c.vehicle.lookahead_m, 0.01, 10.0);
  b.add("setpoint.rate_hz", &c.vehicle.setpoint_rate_hz, 2.0, 1000.0);
  b.add("setpoint.max_speed_mps", &c.vehicle.max_speed_mps, 0.01, 50.0);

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
  b.add_bool("astar.plane_heuristic", &c.astar.plane_heuristic);
  b.add("astar.ns_per_expansion", &c.astar_ns_per_expansion, 1.0, 1e6);
}

void apply_policies(const PolicyNames& policies, PipelineConfig& config) {
  const std::array<ThreadKey, kThreadKeyCount> threads = thread_keys(config);
  for (std::size_t i = 0; i < threads.size(); ++i) {
    threads[i].thread->policy =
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
