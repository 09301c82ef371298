#include "tools/adit/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "runtime/pipeline_stages.h"
#include "runtime/plan_frame.h"
#include "stages/astar.h"
#include "stages/esdt.h"
#include "stages/threshold.h"
#include "tools/sim/map_picture.h"

namespace adit::cli {
namespace {

uint8_t map_value(const void* context, double x_m, double y_m) noexcept {
  const auto* m = static_cast<const sim::OccupancyMapper*>(context);
  return m->value(m->cell_x(x_m), m->cell_y(y_m));
}

// Three decimals, as the summaries have always shown them.
double rounded(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

Json ClosedLoopResult::to_json() const {
  return Json{{"world", world},
              {"seed", seed},
              {"exploration_time_s", rounded(exploration_time_s)},
              {"distance_m", rounded(distance_m)},
              {"avg_speed_mps", rounded(avg_speed_mps)},
              {"collisions", collisions},
              {"min_clearance_m", rounded(min_clearance_m)},
              {"explored_fraction", rounded(explored_fraction)},
              {"returned_home", returned_home},
              {"finished", finished},
              {"dead_ends", dead_ends},
              {"oscillations", oscillations},
              {"frames", frames}};
}

PipelineConfig closed_loop_pipeline_config() {
  PipelineConfig c;
  c.astar.robot_radius_m = 0.4;    // vehicle radius 0.175 m + margin for tracking; a 1 m door passes
  c.astar.obstacle_weight = 10.0;  // prefer the middle of a tunnel
  c.astar.clearance_ref_m = 1.0;
  return c;
}

Expected<std::unique_ptr<ClosedLoopDriver>> ClosedLoopDriver::create(
    const sim::ClosedLoopConfig& loop, const ExplorerConfig& explorer_config,
    const PipelineConfig& pipeline, double max_time_s) {
  if (!(std::isfinite(max_time_s) && max_time_s > 0.0 && max_time_s <= 1e6)) {
    return make_error("closed loop: max_time_s = " + std::to_string(max_time_s) +
                      " must be in (0, 1e6]");
  }
  if (Status s = pipeline.validate(); !s) return s.error();
  sim::ClosedLoopConfig lc = loop;
  lc.frame_resolution_m = pipeline.resolution_m;
  lc.frame_size_m = pipeline.local_map_size_m;
  Expected<sim::ClosedLoopSim> s = sim::ClosedLoopSim::create(lc);
  if (!s) return s.error();
  if (!s->frame_shape().fits_in(pipeline.max_shape())) {
    return make_error("closed loop: the sim's frame does not fit the pipeline's max shape");
  }
  ExplorerConfig ec = explorer_config;
  ec.samples = pipeline.endpoint.samples;
  ec.horizon_m = pipeline.endpoint.horizon_m;
  ec.max_range_m = pipeline.endpoint.max_range_m;
  // The frontier search covers the vehicle's whole map (the sim sizes it from the world).
  const sim::OccupancyMapConfig& mc = s->map().config();
  ec.frontier.map_origin_m = mc.origin_m;
  ec.frontier.map_size_x_m = mc.nx * mc.resolution_m;
  ec.frontier.map_size_y_m = mc.ny * mc.resolution_m;
  ec.frontier.map_resolution_m = mc.resolution_m;
  Expected<Explorer> e = Explorer::create(ec);
  if (!e) return e.error();
  std::unique_ptr<ClosedLoopDriver> d(new ClosedLoopDriver(std::move(*s), std::move(*e)));
  d->max_time_s_ = max_time_s;
  d->plan_capacity_ = std::min(pipeline.path_capacity(), d->sim_.vehicle().config().max_path_points);
  for (PlanRecord& r : d->plans_) r.points.reset(new Eigen::Vector3d[d->plan_capacity_]);
  const auto frames = static_cast<std::size_t>(max_time_s / (pipeline.period_ms * 1e-3)) + 16;
  d->trajectory_m_.resize(frames);
  d->endpoints_m_.resize(frames / 5 + 16);
  d->dead_ends_m_.resize(1024);
  d->collisions_m_.resize(1024);
  d->start_m_ = d->sim_.vehicle().state().position_m;
  return d;
}

bool ClosedLoopDriver::fill(FrameSlot& slot, double t_s) noexcept {
  // The newest plan, if the A* side published one since the last fill.
  if ((middle_.load(std::memory_order_acquire) & kFresh) != 0) {
    front_ = static_cast<uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & 3U);
    const PlanRecord& r = plans_[front_];
    has_plan_ = true;
    plan_status_ = r.status;
    endpoint_ = r.endpoint;
    // A failed plan stops the vehicle: the previous path may run into space that was
    // unknown (free to the planner) when it was planned and is rock now. (Flying back
    // along its own trail, the explorer's path takes over below.)
    if (explorer_.mode() != ExplorerMode::kDone) {
      if (r.count > 0) {
        sim_.set_path(r.points.get(), r.count);
      } else {
        const Eigen::Vector3d here = sim_.vehicle().state().position_m;
        sim_.set_path(&here, 1);
      }
    }
  }
  if (std::isfinite(t_s) && t_s > t_s_) {
    const auto steps = static_cast<int64_t>(std::llround((t_s - t_s_) / physics_dt_s_));
    for (int64_t i = 0; i < steps; ++i) {
      const uint64_t before = sim_.scores().collisions;
      sim_.step(physics_dt_s_);
      if (sim_.scores().collisions != before && collisions_count_ < collisions_m_.size()) {
        collisions_m_[collisions_count_++] = sim_.vehicle().state().position_m.head<2>();
      }
    }
    t_s_ = t_s;
  }
  slot.goal_override = false;
  if (!slot.set_shape(sim_.frame_shape())) return false;
  if (!sim_.sense(slot.occupancy.view(), slot.frame, slot.scan, slot.pose)) return false;
  ++frames_;

  ExplorerInput in;
  in.time_s = t_s_;
  in.pose = slot.pose;
  in.scan = &slot.scan;
  in.endpoint = endpoint_;
  in.has_plan = has_plan_;
  in.plan_status = plan_status_;
  in.map.context = &sim_.map();
  in.map.value_at = &map_value;
  in.map.resolution_m = sim_.map().config().resolution_m;
  const ExplorerDecision d = explorer_.step(in);
  // The explorer's direct path: hovering when done, and its own trail back while the
  // planner has no path towards it (a map-search route is only flown through plans).
  const bool plan_usable = has_plan_ && (plan_status_ == AstarStatus::kFound ||
                                         plan_status_ == AstarStatus::kGoalMoved ||
                                         plan_status_ == AstarStatus::kPartial);
  if (d.path_count > 0 && d.path_is_trail && (d.mode == ExplorerMode::kDone || !plan_usable)) {
    sim_.set_path(d.path_m, d.path_count);
  }
  if (d.goal_override) {
    slot.goal_override = true;
    slot.goal_override_m = Eigen::Vector3d(d.goal_m.x(), d.goal_m.y(), slot.pose.position_m.z());
  }

  const Eigen::Vector2d p = slot.pose.position_m.head<2>();
  if (trajectory_count_ < trajectory_m_.size()) trajectory_m_[trajectory_count_++] = p;
  if (d.mode == ExplorerMode::kExplore && endpoint_.status == EndpointStatus::kOk &&
      frames_ % 5 == 0 && endpoints_count_ < endpoints_m_.size()) {
    endpoints_m_[endpoints_count_++] = endpoint_.filtered_m;
  }
  if (d.dead_end && dead_ends_count_ < dead_ends_m_.size()) dead_ends_m_[dead_ends_count_++] = p;
  if (finish_time_s_ < 0.0 && d.mode == ExplorerMode::kDone &&
      sim_.vehicle().state().velocity_mps.norm() < 0.1) {
    finish_time_s_ = t_s_;
  }
  return true;
}

void ClosedLoopDriver::accept_plan(const FrameSlot& slot) noexcept {
  PlanRecord& r = plans_[back_];
  r.status = slot.bad() ? AstarStatus::kBadInput : slot.astar.status;
  r.endpoint = slot.endpoint;
  r.count = 0;
  const bool usable = !slot.bad() && (r.status == AstarStatus::kFound ||
                                      r.status == AstarStatus::kGoalMoved ||
                                      r.status == AstarStatus::kPartial);
  if (usable) {
    r.count = std::min(slot.path.count, plan_capacity_);
    for (uint32_t i = 0; i < r.count; ++i) r.points[i] = slot.frame.center_of(slot.path.voxels[i]);
  }
  back_ = static_cast<uint8_t>(middle_.exchange(static_cast<uint8_t>(back_ | kFresh),
                                                std::memory_order_acq_rel) & 3U);
}

bool ClosedLoopDriver::finished() const noexcept {
  return finish_time_s_ >= 0.0 || t_s_ >= max_time_s_;
}

ClosedLoopResult ClosedLoopDriver::result() const {
  ClosedLoopResult r;
  const sim::ClosedLoopScores& s = sim_.scores();
  r.finished = finish_time_s_ >= 0.0;
  r.exploration_time_s = r.finished ? finish_time_s_ : t_s_;
  r.distance_m = s.distance_m;
  r.avg_speed_mps = r.exploration_time_s > 0.0 ? s.distance_m / r.exploration_time_s : 0.0;
  r.collisions = s.collisions;
  r.min_clearance_m = s.min_clearance_m;
  r.explored_fraction = sim_.explored_fraction();
  r.returned_home = (sim_.vehicle().state().position_m.head<2>() - start_m_.head<2>()).norm() < 1.0;
  r.dead_ends = explorer_.dead_ends();
  r.oscillations = explorer_.oscillations_broken();
  r.frames = frames_;
  return r;
}

Status ClosedLoopDriver::write_picture(const std::string& path) const {
  sim::PictureMarks marks;
  marks.trajectory_m.assign(trajectory_m_.begin(),
                            trajectory_m_.begin() + static_cast<std::ptrdiff_t>(trajectory_count_));
  marks.endpoints_m.assign(endpoints_m_.begin(),
                           endpoints_m_.begin() + static_cast<std::ptrdiff_t>(endpoints_count_));
  marks.dead_ends_m.assign(dead_ends_m_.begin(),
                           dead_ends_m_.begin() + static_cast<std::ptrdiff_t>(dead_ends_count_));
  marks.collisions_m.assign(collisions_m_.begin(),
                            collisions_m_.begin() + static_cast<std::ptrdiff_t>(collisions_count_));
  marks.start_m = start_m_.head<2>();
  return sim::write_map_picture(path, sim_.map(), marks);
}

Expected<ClosedLoopResult> run_fast(const FastRunOptions& o) {
  PipelineConfig pc = o.pipeline;
  pc.resolution_m = o.resolution_m;
  if (Status s = pc.validate(); !s) return s.error();
  sim::ClosedLoopConfig lc;
  lc.world = sim::world_config_from_name(o.world, o.seed);
  auto created = ClosedLoopDriver::create(lc, o.explorer, pc, o.max_time_s);
  if (!created) return created.error();
  ClosedLoopDriver& driver = **created;

  // The stages exactly as the executor creates them.
  auto stages = PipelineStages::create(pc);
  if (!stages) return stages.error();
  ThresholdStage& threshold = stages->threshold;
  EsdtStage& esdt = stages->esdt;
  EndpointStage& endpoint = stages->endpoint;
  AstarStage& astar = stages->astar;
  FrameSlot slot(pc.max_shape(), pc.path_capacity());

  const double period_s = pc.period_ms * 1e-3;
  auto wall_last = std::chrono::steady_clock::now();
  const auto stopped = [&o] { return o.stop != nullptr && o.stop->load() != 0; };
  for (uint64_t n = 0; !driver.finished() && !stopped(); ++n) {
    // One frame, serially, on one slot: the executor's threads run these same steps
    // (release -> threshold -> ESDT -> end-point -> A*), each on its own thread.
    slot.flags = 0;
    slot.bad_reason = BadReason::kNone;
    slot.endpoint = EndpointResult{};
    slot.astar = AstarResult{};
    slot.path.count = 0;
    if (!driver.fill(slot, static_cast<double>(n) * period_s)) {
      slot.mark_bad(BadReason::kSource);
    } else if (threshold.step(slot.occupancy.view(), slot.occupied.view()).status !=
               ThresholdStatus::kOk) {
      slot.mark_bad(BadReason::kThreshold);
    } else if (esdt.step(slot.occupied.view(), slot.frame.resolution_m, slot.esdf_m.view()) !=
               EsdtStatus::kOk) {
      slot.mark_bad(BadReason::kEsdt);
    } else {
      slot.endpoint = endpoint.step(slot.scan, slot.pose, period_s);
      if (slot.endpoint.status == EndpointStatus::kBadScan ||
          slot.endpoint.status == EndpointStatus::kBadPose) {
        slot.mark_bad(BadReason::kEndpoint);
      } else {
        slot.astar = plan_frame(astar, slot, AstarBudget{});
      }
    }
    driver.accept_plan(slot);
    if (!o.quiet) {
      const auto now = std::chrono::steady_clock::now();
      if (now - wall_last >= std::chrono::seconds(10)) {
        wall_last = now;
        std::fprintf(stderr, "fast %s seed %llu: t %.0f s, %s, %.0f m flown, %u dead ends\n",
                     o.world.c_str(), static_cast<unsigned long long>(o.seed), driver.time_s(),
                     explorer_mode_name(driver.mode()), driver.sim().scores().distance_m,
                     driver.explorer().dead_ends());
      }
    }
  }
  ClosedLoopResult r = driver.result();
  r.world = o.world;
  r.seed = o.seed;
  r.interrupted = stopped();
  if (!o.picture.empty()) {
    if (Status s = driver.write_picture(o.picture); !s) return s.error();
  }
  return r;
}

}  // namespace adit::cli
