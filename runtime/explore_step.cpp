#include "runtime/explore_step.h"

#include <algorithm>
#include <cmath>

#include "runtime/frame_slot.h"
#include "runtime/pipeline_config.h"
#include "stages/mapping.h"

namespace adit {

void record_for_explorer(const FrameSlot& slot, ExploreInputRecord& out) noexcept {
  out.frame = slot.frame_number;
  out.stamp_ns = slot.sample_stamp_ns;
  out.pose = slot.pose;
  out.scan.angle_min_rad = slot.scan.angle_min_rad;
  out.scan.angle_increment_rad = slot.scan.angle_increment_rad;
  out.scan.count = std::min(slot.scan.count, kMaxScanBeams);
  std::copy_n(slot.scan.ranges_m.begin(), out.scan.count, out.scan.ranges_m.begin());
  out.endpoint = slot.endpoint;
  out.plan_status = slot.bad() ? AstarStatus::kBadInput : slot.astar.status;
}

void copy_outcome(const ExploreOutcome& from, ExploreOutcome& to) noexcept {
  to.frame = from.frame;
  to.stamp_ns = from.stamp_ns;
  to.mode = from.mode;
  to.goal_override = from.goal_override;
  to.goal_m = from.goal_m;
  to.path_is_trail = from.path_is_trail;
  to.path_count = std::min(from.path_count, static_cast<uint32_t>(to.path_m.size()));
  std::copy_n(from.path_m.begin(), to.path_count, to.path_m.begin());
  to.dead_end = from.dead_end;
  to.oscillation = from.oscillation;
  to.dead_ends = from.dead_ends;
  to.oscillations = from.oscillations;
}

Expected<ExploreStep> ExploreStep::create(const PipelineConfig& config) {
  ExplorerConfig ec = config.explorer;
  ec.samples = config.endpoint.samples;
  ec.horizon_m = config.endpoint.horizon_m;
  ec.max_range_m = config.endpoint.max_range_m;
  ec.frontier.map_resolution_m = config.map.resolution_m;
  ec.frontier.map_lattice_m = config.map.origin_m;
  // "Reachable" as the planner means it: cells of the frame's voxel edge (a whole number of
  // map cells), kept clear by A*'s radius (the nearest wall cell's centre at least
  // robot_radius_m from the cell's, Chebyshev). The Explorer's coarser 0.2 m cells kept one
  // cell (0.3 m) off the walls: routes through gaps A* cannot pass, which the baseline,
  // with no end-point rule to carry on, chose again and again.
  const double planner_cell = std::max(
      config.map.resolution_m, config.map.resolution_m * std::round(config.resolution_m / config.map.resolution_m));
  const auto planner_clearance = static_cast<uint32_t>(
      std::max(1.0, std::ceil(config.astar.robot_radius_m / planner_cell - 1e-9) - 1.0));
  if (ec.frontier_as_planner) {
    ec.frontier.cell_m = planner_cell;
    ec.frontier.clearance_cells = planner_clearance;
  }
  if (config.explorer_kind == ExplorerKind::kNearestFrontier) {
    ExplorerConfig nc = ec;  // the search, arrival, progress and route parameters
    nc.frontier.cell_m = planner_cell;
    nc.frontier.clearance_cells = planner_clearance;
    if (nc.frontier_max_cells == 0 && !(nc.frontier.map_size_x_m > 0.0)) {
      return make_error("--explorer frontier needs the explorer's frontier search "
                        "(explore.frontier_max_cells > 0, as in the closed loop)");
    }
    Expected<NearestFrontierExplorer> b = NearestFrontierExplorer::create(nc);
    if (!b) return b.error();
    // The Explorer stays (explorer() is part of the interface) but idle and small.
    ec.frontier_max_cells = 0;
    ec.frontier.map_size_x_m = 0.0;
    Expected<Explorer> idle = Explorer::create(ec);
    if (!idle) return idle.error();
    ExploreStep step(std::move(*idle));
    step.baseline_.emplace(std::move(*b));
    return step;
  }
  Expected<Explorer> e = Explorer::create(ec);
  if (!e) return e.error();
  return ExploreStep(std::move(*e));
}

ExploreOutcome ExploreStep::outcome_prototype() const {
  ExploreOutcome o;
  const uint32_t points = baseline_ ? baseline_->config().max_path_points : explorer_.config().max_path_points;
  o.path_m.assign(points, Eigen::Vector3d::Zero());
  return o;
}

void ExploreStep::run(const ExploreInputRecord& in, const OccupancyMap& map, ExploreOutcome& out) noexcept {
  if (!has_epoch_) {
    has_epoch_ = true;
    epoch_ns_ = in.stamp_ns;
  }
  ExplorerInput ei;
  ei.time_s = static_cast<double>(in.stamp_ns - epoch_ns_) * 1e-9;
  ei.pose = in.pose;
  ei.scan = &in.scan;
  ei.endpoint = in.endpoint;
  ei.has_plan = true;
  ei.plan_status = in.plan_status;
  ei.map.context = &map;
  ei.map.value_at = &occupancy_map_value;
  ei.map.known_bounds = &occupancy_map_bounds;
  ei.map.resolution_m = map.config().resolution_m;
  const ExplorerDecision d = baseline_ ? baseline_->step(ei) : explorer_.step(ei);
  out.frame = in.frame;
  out.stamp_ns = in.stamp_ns;
  out.mode = d.mode;
  out.goal_override = d.goal_override;
  out.goal_m = d.goal_m;
  out.path_is_trail = d.path_is_trail;
  const auto room = static_cast<uint32_t>(out.path_m.size());
  out.path_count = d.path_m != nullptr ? std::min(d.path_count, room) : 0;
  std::copy_n(d.path_m, out.path_count, out.path_m.begin());
  out.dead_end = d.dead_end;
  out.oscillation = d.oscillation;
  out.dead_ends = dead_ends();
  out.oscillations = baseline_ ? 0 : explorer_.oscillations_broken();
}

}  // namespace adit
