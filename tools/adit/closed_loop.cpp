#include "tools/adit/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "platform/rt/clock.h"
#include "runtime/frame_step.h"
#include "tools/adit/run_records.h"
#include "tools/adit/stop_envelope.h"
#include "platform/vehicle/flight_choice.h"
#include "runtime/hold_point.h"
#include "runtime/pipeline_stages.h"
#include "tools/sim/map_picture.h"
#include "tools/sim/world_metrics.h"

namespace adit::cli {
namespace {

// Three decimals, as the summaries have always shown them.
double rounded(double v) { return std::round(v * 1000.0) / 1000.0; }

// [{"t_s": .., "x_m": .., "y_m": ..}, ...]: where each contact began.
Json contacts_json(const std::vector<ClosedLoopResult::Contact>& contacts) {
  Json a = Json::array();
  for (const ClosedLoopResult::Contact& c : contacts) {
    a.push_back(Json{{"t_s", rounded(c.t_s)}, {"x_m", rounded(c.position_m.x())}, {"y_m", rounded(c.position_m.y())}});
  }
  return a;
}

}  // namespace

Json ClosedLoopResult::to_json() const {
  Json j{{"world", world},
              {"seed", seed},
              {"explorer", explorer},
              {"exploration_time_s", rounded(exploration_time_s)},
              {"distance_m", rounded(distance_m)},
              {"avg_speed_mps", rounded(avg_speed_mps)},
              {"collisions", collisions},
              {"collisions_at", contacts_json(contacts)},
              {"min_clearance_m", rounded(min_clearance_m)},
              {"explored_fraction", rounded(explored_fraction)},
              {"explored_fraction_vehicle_disc", rounded(explored_fraction_vehicle_disc)},
              {"reach_radius_m", rounded(reach_radius_m)},
              {"returned_home", returned_home},
              {"finished", finished},
              {"dead_ends", dead_ends},
              {"oscillations", oscillations},
              {"frames", frames},
              {"map_blocks_used", map_blocks_used},
              {"astar_expansions", Json{{"p50", astar_expansions_p50},
                                        {"p99", astar_expansions_p99},
                                        {"p999", astar_expansions_p999},
                                        {"max", astar_expansions_max}}},
              {"plan_status", plan_status_json()}};
  if (!stage_ms.empty()) {
    Json stages = Json::object();
    for (std::size_t i = 0; i < stage_ms.size() && i < kFrameStageCount; ++i) {
      const StageMs& m = stage_ms[i];
      stages[kFrameStages[i].name] = Json{{"p50", rounded(m.p50)}, {"p99", rounded(m.p99)},
                                          {"p999", rounded(m.p999)}, {"max", rounded(m.max)}};
    }
    j["stage_ms"] = stages;
  }
  return j;
}

Json ClosedLoopResult::plan_status_json() const {
  Json out = Json::object();
  for (std::size_t i = 0; i < plan_status.size(); ++i) {
    out[astar_status_name(static_cast<AstarStatus>(i))] = plan_status[i];
  }
  return out;
}

PipelineConfig closed_loop_pipeline_config() {
  PipelineConfig c;
  c.astar.robot_radius_m = 0.4;    // vehicle radius 0.175 m + margin for tracking; a 1 m door passes
  c.astar.obstacle_weight = 10.0;  // prefer the middle of a tunnel
  c.astar.clearance_ref_m = 1.0;
  // No map extent known in advance: the frontier search covers the known map, in up to
  // 4 M coarse cells of 0.2 m (52 MB; 400 m x 400 m of known map, the subt mine ~490 m x
  // 110 m).
  c.explorer.frontier_max_cells = 1U << 22;
  return c;
}

namespace {

std::string world_label(const sim::SimWorldConfig& w) {
  return w.kind == sim::WorldKind::kFile ? w.path : sim::world_kind_name(w.kind);
}

}  // namespace

double planner_reach_radius_m(const PipelineConfig& pipeline) noexcept {
  return pipeline.astar.robot_radius_m - pipeline.resolution_m * std::sqrt(0.5);
}

Status check_world_flyable(const std::string& world, double cell_m, const PipelineConfig& pipeline) {
  sim::SimWorldConfig wc = sim::world_config_from_name(world, 1);
  wc.loaded.movingai_resolution_m = cell_m;
  Expected<sim::World> w = sim::build_world(wc);
  if (!w) return make_error("world '" + world + "': " + w.error().message);
  if (Status ok = sim::check_flyable(*w, w->start().position_m.head<2>(), pipeline.astar.robot_radius_m); !ok) {
    return make_error("world '" + world + "': " + ok.error().message);
  }
  return {};
}

Expected<std::unique_ptr<ClosedLoopDriver>> ClosedLoopDriver::create(
    const sim::ClosedLoopConfig& loop, const PipelineConfig& pipeline, double max_time_s) {
  if (!(std::isfinite(max_time_s) && max_time_s > 0.0 && max_time_s <= 1e6)) {
    return make_error("closed loop: max_time_s = " + std::to_string(max_time_s) +
                      " must be in (0, 1e6]");
  }
  if (Status s = pipeline.validate(); !s) return s.error();
  sim::ClosedLoopConfig counted = loop;
  if (!(counted.reach_radius_m > 0.0)) counted.reach_radius_m = planner_reach_radius_m(pipeline);
  Expected<sim::ClosedLoopSim> s = sim::ClosedLoopSim::create(counted);
  if (!s) return s.error();
  if (Status ok = sim::check_flyable(s->world(), s->vehicle().state().position_m.head<2>(),
                                     pipeline.astar.robot_radius_m);
      !ok) {
    return make_error("world '" + world_label(loop.world) + "': " + ok.error().message);
  }
  std::unique_ptr<ClosedLoopDriver> d(new ClosedLoopDriver(std::move(*s)));
  d->max_time_s_ = max_time_s;
  d->explorer_kind_ = pipeline.explorer_kind;
  d->plan_capacity_ = std::min(pipeline.path_capacity(), d->sim_.vehicle().config().max_path_points);
  PlanRecord plan;
  plan.points.assign(d->plan_capacity_, Eigen::Vector3d::Zero());
  d->plans_ = std::make_unique<LatestValue<PlanRecord>>(plan);
  ExploreOutcome outcome;
  outcome.path_m.assign(std::max<uint32_t>(pipeline.explorer.max_path_points, 1), Eigen::Vector3d::Zero());
  d->decisions_ = std::make_unique<LatestValue<ExploreOutcome>>(outcome);
  const auto frames = static_cast<std::size_t>(max_time_s / (pipeline.period_ms * 1e-3)) + 16;
  d->trajectory_m_.resize(frames);
  d->expansions_.resize(frames);
  d->endpoints_m_.resize(frames / 5 + 16);
  d->dead_ends_m_.resize(1024);
  d->contacts_.resize(1024);
  d->choices_m_.resize(1024);
  d->start_m_ = d->sim_.vehicle().state().position_m;
  return d;
}

void ClosedLoopDriver::configure_pipeline(PipelineConfig& pipeline) const noexcept {
  pipeline.map.band_floor_m = sim_.band_floor_m();
  pipeline.map.band_ceiling_m = sim_.band_ceiling_m();
  pipeline.map.origin_m = sim_.world().origin_m();
  pipeline.map.max_range_m = sim_.scanner_max_range_m();
  pipeline.map.no_return_free_m = sim_.scanner_max_range_m();
}

bool ClosedLoopDriver::over_home() const noexcept {
  return (sim_.vehicle().state().position_m.head<2>() - start_m_.head<2>()).norm() < vehicle::kOverHomeM;
}

void ClosedLoopDriver::apply_inputs() noexcept {
  // The newest plan, if the A* side published one since the last look.
  if (plans_->take()) {
    const PlanRecord& r = plans_->front();
    has_plan_ = true;
    plan_status_ = r.status;
    if (r.envelope.valid) sim_.set_stop_envelope(r.envelope);
    endpoint_ = r.endpoint;
    // A failed plan stops the vehicle: the previous path may run into space that was
    // unknown (free to the planner) when it was planned and is rock now; it hovers not where
    // it happens to be (maybe within a wall's margin after a turn) but at the clearest point
    // next to it. DONE: plans (to home) are flown until the vehicle is over home, then it
    // hovers there; a straight hop home could clip the wall it came round.
    // (platform/vehicle/flight_choice.h, shared with the DDS vehicle link.)
    switch (vehicle::on_new_plan(mode_ == ExplorerMode::kDone, over_home(), r.count > 0, r.has_hold)) {
      case vehicle::PlanMove::kFollow: sim_.set_path(r.points.data(), r.count); break;
      case vehicle::PlanMove::kHold: sim_.set_path(&r.hold_m, 1); break;
      case vehicle::PlanMove::kHoverHere: {
        const Eigen::Vector3d here = sim_.vehicle().state().position_m;
        sim_.set_path(&here, 1);
        break;
      }
      case vehicle::PlanMove::kKeep: break;
    }
    if (mode_ == ExplorerMode::kExplore && endpoint_.status == EndpointStatus::kOk &&
        frames_ % 5 == 0 && endpoints_count_ < endpoints_m_.size()) {
      endpoints_m_[endpoints_count_++] = endpoint_.filtered_m;
    }
  }
  if (decisions_->take()) {
    const ExploreOutcome& d = decisions_->front();
    mode_ = d.mode;
    dead_ends_ = d.dead_ends;
    oscillations_ = d.oscillations;
    // The explorer's direct path: hovering when done, and its own trail back while the
    // planner has no path towards it (a map-search route is only flown through plans).
    const bool plan_usable = has_plan_ && (plan_status_ == AstarStatus::kFound ||
                                           plan_status_ == AstarStatus::kGoalMoved ||
                                           plan_status_ == AstarStatus::kPartial);
    if (vehicle::fly_trail(d.mode == ExplorerMode::kDone, over_home(), plan_usable, d.path_is_trail, d.path_count)) {
      sim_.set_path(d.path_m.data(), d.path_count);
    }
    if (d.dead_end && dead_ends_count_ < dead_ends_m_.size()) {
      dead_ends_m_[dead_ends_count_++] = sim_.vehicle().state().position_m.head<2>();
    }
    // Where the dead end sent it: the end of the explorer's route (a frontier, or home).
    if (d.dead_end && d.path_count > 0 && !d.path_is_trail && choices_count_ < choices_m_.size()) {
      choices_m_[choices_count_++] = {sim_.vehicle().state().position_m.head<2>(),
                                      d.path_m[d.path_count - 1].head<2>()};
    }
  }
}

void ClosedLoopDriver::advance_to(double t_s) noexcept {
  apply_inputs();
  if (std::isfinite(t_s) && t_s > t_s_) {
    const auto steps = static_cast<int64_t>(std::llround((t_s - t_s_) / physics_dt_s_));
    for (int64_t i = 0; i < steps; ++i) {
      const uint64_t before = sim_.scores().collisions;
      sim_.step(physics_dt_s_);
      if (sim_.scores().collisions != before && contacts_count_ < contacts_.size()) {
        contacts_[contacts_count_++] = {t_s_ + static_cast<double>(i + 1) * physics_dt_s_,
                                        sim_.vehicle().state().position_m.head<2>()};
      }
    }
    t_s_ = t_s;
  }
  if (finish_time_s_ < 0.0 && mode_ == ExplorerMode::kDone &&
      sim_.vehicle().state().velocity_mps.norm() < 0.1) {
    finish_time_s_ = t_s_;
  }
}

bool ClosedLoopDriver::sense(double /*t_s*/, LaserScan& scan, Pose& pose) noexcept {
  sim_.sense(scan, pose);
  ++frames_;
  if (trajectory_count_ < trajectory_m_.size()) trajectory_m_[trajectory_count_++] = pose.position_m.head<2>();
  return true;
}

void ClosedLoopDriver::on_plan(const FrameSlot& slot) noexcept {
  PlanRecord& r = plans_->back();
  r.status = slot.bad() ? AstarStatus::kBadInput : slot.astar.status;
  r.endpoint = slot.endpoint;
  r.count = 0;
  r.envelope =
      slot.bad() ? sim::StopEnvelope{} : stop_envelope(slot, sim_.vehicle().config().radius_m);
  r.has_hold = !slot.bad() && clearest_hold(slot, r.hold_m);
  const bool usable = !slot.bad() && (r.status == AstarStatus::kFound ||
                                      r.status == AstarStatus::kGoalMoved ||
                                      r.status == AstarStatus::kPartial);
  if (usable) {
    r.count = std::min(slot.path.count, plan_capacity_);
    for (uint32_t i = 0; i < r.count; ++i) r.points[i] = slot.frame.center_of(slot.path.voxels[i]);
  }
  plans_->publish();
  if (!slot.bad()) {
    if (expansions_count_ < expansions_.size()) expansions_[expansions_count_++] = slot.astar.expansions;
    const auto status = static_cast<std::size_t>(slot.astar.status);
    if (status < plan_status_counts_.size()) ++plan_status_counts_[status];
  }
}

void ClosedLoopDriver::on_explore(const ExploreOutcome& outcome) noexcept {
  copy_outcome(outcome, decisions_->back());
  decisions_->publish();
}

bool ClosedLoopDriver::finished() const noexcept {
  return finish_time_s_ >= 0.0 || t_s_ >= max_time_s_;
}

ClosedLoopResult ClosedLoopDriver::result(const OccupancyMap& map) const {
  ClosedLoopResult r;
  const sim::ClosedLoopScores& s = sim_.scores();
  r.explorer = explorer_kind_name(explorer_kind_);
  r.finished = finish_time_s_ >= 0.0;
  r.exploration_time_s = r.finished ? finish_time_s_ : t_s_;
  r.distance_m = s.distance_m;
  r.avg_speed_mps = r.exploration_time_s > 0.0 ? s.distance_m / r.exploration_time_s : 0.0;
  r.collisions = s.collisions;
  r.contacts.assign(contacts_.begin(), contacts_.begin() + static_cast<std::ptrdiff_t>(contacts_count_));
  r.min_clearance_m = s.min_clearance_m;
  r.explored_fraction = sim_.explored_fraction(map);
  r.explored_fraction_vehicle_disc = sim_.explored_fraction_vehicle_disc(map);
  r.reach_radius_m = sim_.reach_radius_m();
  r.returned_home = (sim_.vehicle().state().position_m.head<2>() - start_m_.head<2>()).norm() < 1.0;
  r.dead_ends = dead_ends_;
  r.oscillations = oscillations_;
  r.frames = frames_;
  r.map_blocks_used = map.blocks_used();
  const SamplePercentiles e = percentiles_of(std::vector<double>(
      expansions_.begin(), expansions_.begin() + static_cast<std::ptrdiff_t>(expansions_count_)));
  r.astar_expansions_p50 = e.p50;
  r.astar_expansions_p99 = e.p99;
  r.astar_expansions_p999 = e.p999;
  r.astar_expansions_max = e.max;
  r.plan_status = plan_status_counts_;
  return r;
}

Status ClosedLoopDriver::write_picture(const std::string& path, const OccupancyMap& map) const {
  sim::PictureMarks marks;
  marks.trajectory_m.assign(trajectory_m_.begin(),
                            trajectory_m_.begin() + static_cast<std::ptrdiff_t>(trajectory_count_));
  marks.endpoints_m.assign(endpoints_m_.begin(),
                           endpoints_m_.begin() + static_cast<std::ptrdiff_t>(endpoints_count_));
  marks.dead_ends_m.assign(dead_ends_m_.begin(),
                           dead_ends_m_.begin() + static_cast<std::ptrdiff_t>(dead_ends_count_));
  for (std::size_t i = 0; i < contacts_count_; ++i) marks.collisions_m.push_back(contacts_[i].position_m);
  marks.choices_m.assign(choices_m_.begin(), choices_m_.begin() + static_cast<std::ptrdiff_t>(choices_count_));
  marks.start_m = start_m_.head<2>();
  return sim::write_map_picture(path, map, marks);
}

Expected<ClosedLoopResult> run_fast(const FastRunOptions& o) {
  PipelineConfig pc = o.pipeline;
  pc.resolution_m = o.resolution_m;
  if (Status s = pc.validate(); !s) return s.error();
  sim::ClosedLoopConfig lc;
  lc.world = sim::world_config_from_name(o.world, o.seed);
  lc.world.loaded.movingai_resolution_m = o.movingai_cell_m;
  auto created = ClosedLoopDriver::create(lc, pc, o.max_time_s);
  if (!created) return created.error();
  ClosedLoopDriver& driver = **created;
  driver.configure_pipeline(pc);

  // The stages and the explorer exactly as the executor creates them, run by the same
  // frame step and explorer step, in order on this thread.
  auto stages = PipelineStages::create(pc);
  if (!stages) return stages.error();
  auto explore = ExploreStep::create(pc);
  if (!explore) return explore.error();
  FrameSlot slot(pc.max_shape(), pc.path_capacity());
  FrameStepState state;  // no clock: A* runs to its own limits in simulated time
  ExploreInputRecord record;
  ExploreOutcome outcome = explore->outcome_prototype();

  std::array<std::vector<double>, kFrameStageCount> stage_ms;  // CPU ms per good frame, by stage
  const double period_s = pc.period_ms * 1e-3;
  const auto period_ns = static_cast<int64_t>(std::llround(pc.period_ms * 1e6));
  auto wall_last = std::chrono::steady_clock::now();
  const auto stopped = [&o] { return o.stop != nullptr && o.stop->load() != 0; };
  for (uint64_t n = 0; !driver.finished() && !stopped(); ++n) {
    const double t = static_cast<double>(n) * period_s;
    const auto stamp = static_cast<int64_t>(n) * period_ns;
    driver.advance_to(t);
    slot.reset(n, n, stamp, stamp);
    slot.sample_stamp_ns = stamp;
    if (!driver.sense(t, slot.scan, slot.pose)) slot.mark_bad(BadReason::kSource);
    if (outcome.goal_override) {
      slot.goal_override = true;
      slot.goal_override_m = Eigen::Vector3d(outcome.goal_m.x(), outcome.goal_m.y(), slot.pose.position_m.z());
    }
    // The frame step, stage by stage, each timed in this thread's CPU time
    // (ClosedLoopResult::stage_ms): on a busy machine the wall time would measure the load.
    // A stage's deferred work (the map's far cells) counts with it, as its cost, and runs
    // before the explorer reads the map, which so holds the whole scan (run_frame's order).
    for (std::size_t i = 0; i < kFrameStageCount; ++i) {
      const int64_t t0 = rt::thread_cpu_ns();
      run_frame_stage(i, *stages, slot, state);
      (void)run_deferred_stage_work(i, *stages);
      const int64_t t1 = rt::thread_cpu_ns();
      if (!slot.bad()) stage_ms[i].push_back(static_cast<double>(t1 - t0) * 1e-6);
    }
    driver.on_plan(slot);
    if (slot.bad_reason != BadReason::kSource) {
      record_for_explorer(slot, record);
      explore->run(record, stages->map.map(), outcome);
      driver.on_explore(outcome);
    }
    if (!o.quiet) {
      const auto now = std::chrono::steady_clock::now();
      if (now - wall_last >= std::chrono::seconds(10)) {
        wall_last = now;
        std::fprintf(stderr, "fast %s seed %llu: t %.0f s, %s, %.0f m flown, %u dead ends\n",
                     o.world.c_str(), static_cast<unsigned long long>(o.seed), driver.time_s(),
                     explorer_mode_name(driver.mode()), driver.sim().scores().distance_m,
                     explore->dead_ends());
      }
    }
  }
  ClosedLoopResult r = driver.result(stages->map.map());
  r.world = o.world;
  r.seed = o.seed;
  r.interrupted = stopped();
  for (std::vector<double>& v : stage_ms) {
    const SamplePercentiles p = percentiles_of(std::move(v));
    r.stage_ms.push_back({p.p50, p.p99, p.p999, p.max});
  }
  if (!o.picture.empty()) {
    if (Status s = driver.write_picture(o.picture, stages->map.map()); !s) return s.error();
  }
  return r;
}

}  // namespace adit::cli
