#include "stages/nearest_frontier.h"

#include "stages/route_progress.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace adit {
namespace {

Error field_error(const char* field, double value, const char* rule) {
  return make_error(std::string("nearest-frontier explorer: ") + field + " = " + std::to_string(value) +
                    ": " + rule);
}

}  // namespace

Expected<NearestFrontierExplorer> NearestFrontierExplorer::create(const ExplorerConfig& c) {
  struct Positive {
    const char* name;
    double value;
  };
  const Positive positive[] = {{"arrive_m", c.arrive_m},
                               {"no_progress_time_s", c.no_progress_time_s},
                               {"no_progress_m", c.no_progress_m},
                               {"route_ahead_m", c.route_ahead_m}};
  for (const Positive& p : positive) {
    if (!(std::isfinite(p.value) && p.value > 0.0)) return field_error(p.name, p.value, "must be finite and > 0");
  }
  if (!(std::isfinite(c.frontier_margin_m) && c.frontier_margin_m >= 0.0))
    return field_error("frontier_margin_m", c.frontier_margin_m, "must be finite and >= 0");
  if (c.route_refresh_every < 1) return field_error("route_refresh_every", c.route_refresh_every, "must be >= 1");
  if (c.max_path_points < 2) return field_error("max_path_points", c.max_path_points, "must be >= 2");
  if (c.frontier_max_cells == 0 && !(c.frontier.map_size_x_m > 0.0)) {
    return field_error("frontier_max_cells", 0,
                       "with no frontier.map_size_x_m there is no area to search (set either)");
  }
  FrontierSearchConfig fc = c.frontier;
  if (c.frontier_max_cells > 0) {
    // The area is set before each search (the known map); until then one cell's worth.
    fc.map_size_x_m = fc.cell_m;
    fc.map_size_y_m = fc.cell_m;
    fc.map_origin_m = fc.map_lattice_m;
    fc.max_cells = c.frontier_max_cells;
  }
  fc.max_path_points = std::min(fc.max_path_points, c.max_path_points);
  Expected<FrontierSearch> s = FrontierSearch::create(fc);
  if (!s) return make_error("nearest-frontier explorer: " + s.error().message);
  NearestFrontierExplorer e(c, std::move(*s));
  e.route_.assign(fc.max_path_points, Eigen::Vector2d::Zero());
  e.out_.assign(fc.max_path_points, Eigen::Vector3d::Zero());
  return e;
}

void NearestFrontierExplorer::set_area(const ExplorerInput& in) noexcept {
  if (config_.frontier_max_cells == 0) return;
  // The known part of the map plus a margin (the unknown just beyond it makes the
  // frontiers), home and the vehicle inside.
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  Eigen::Vector2d lo = p;
  Eigen::Vector2d hi = p;
  if (in.map.known_bounds != nullptr) in.map.known_bounds(in.map.context, lo, hi);
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(config_.frontier_margin_m);
  lo = lo.cwiseMin(home_m_.head<2>()) - margin;
  hi = hi.cwiseMax(home_m_.head<2>()) + margin;
  search_.set_area(lo, hi, p);
}

void NearestFrontierExplorer::take_route(const FrontierResult& r, double t, const Eigen::Vector2d& p) noexcept {
  const uint32_t n = std::min(r.path_count, static_cast<uint32_t>(route_.size()));
  std::copy_n(search_.path(), n, route_.begin());
  route_count_ = n;
  route_next_ = 0;
  progress_time_s_ = t;
  progress_remaining_m_ = 1e300;
  hold_m_ = p;
}

bool NearestFrontierExplorer::choose_frontier(const ExplorerInput& in) noexcept {
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  const FrontierResult r = search_.search_frontier(in.map.context, in.map.value_at, p);
  if (r.status != FrontierStatus::kFound || r.path_count == 0) return false;
  take_route(r, in.time_s, p);
  ++chosen_;
  return true;
}

bool NearestFrontierExplorer::route_home(const ExplorerInput& in) noexcept {
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  const FrontierResult r = search_.search_goal(in.map.context, in.map.value_at, p, home_m_.head<2>());
  if (r.status != FrontierStatus::kFound || r.path_count == 0) return false;
  take_route(r, in.time_s, p);
  route_count_ = route_on_to_home(route_.data(), route_count_, static_cast<uint32_t>(route_.size()),
                                  Eigen::Vector2d(home_m_.head<2>()));
  return true;
}

void NearestFrontierExplorer::choose(const ExplorerInput& in, ExplorerDecision& /*d*/) noexcept {
  route_count_ = 0;
  set_area(in);
  if (choose_frontier(in)) {
    mode_ = ExplorerMode::kExplore;
    return;
  }
  // Nothing left to explore: home, and done there.
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  if ((home_m_.head<2>() - p).norm() < config_.arrive_m) {
    mode_ = ExplorerMode::kDone;
    return;
  }
  mode_ = ExplorerMode::kHome;
  route_home(in);  // else hold here and search again after route_refresh_every steps
}

void NearestFrontierExplorer::follow(const ExplorerInput& in, ExplorerDecision& d) noexcept {
  const double t = in.time_s;
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  const RouteProgress progress = advance_route(route_.data(), route_count_, route_next_, p, config_.arrive_m);
  route_next_ = progress.next;
  const Eigen::Vector2d target = route_[route_count_ - 1];
  const bool arrived = progress.arrived;
  const double remaining_m = progress.remaining_m;
  if (remaining_m < progress_remaining_m_ - config_.no_progress_m || progress_remaining_m_ >= 1e300) {
    progress_remaining_m_ = remaining_m;
    progress_time_s_ = t;
  }
  if (arrived) {
    if (mode_ == ExplorerMode::kExplore) search_.give_up(target);  // reached: never again
    choose(in, d);
  } else if (t - progress_time_s_ > config_.no_progress_time_s) {
    if (mode_ == ExplorerMode::kExplore) {  // unreachable: given up
      search_.give_up(target);
      ++dead_ends_;
      d.dead_end = true;
    } else {
      home_route_direct_ = true;  // home is not given up: its route is flown as it is
    }
    choose(in, d);
  } else if (mode_ == ExplorerMode::kExplore && (++tick_ % config_.route_refresh_every) == 0 &&
             !search_.is_frontier_near(in.map.context, in.map.value_at, target)) {
    choose(in, d);  // seen on the way: no frontier any more, the nearest one now
  }
}

ExplorerDecision NearestFrontierExplorer::step(const ExplorerInput& in) noexcept {
  ExplorerDecision d;
  d.mode = mode_;
  if (!in.pose.position_m.allFinite() || !std::isfinite(in.pose.yaw_rad) || !std::isfinite(in.time_s) ||
      !in.map.valid()) {
    return d;
  }
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  if (!has_home_) {
    has_home_ = true;
    home_m_ = in.pose.position_m;
    hold_m_ = p;
    tick_ = 0;
  }
  if (mode_ != ExplorerMode::kDone) {
    if (route_count_ > 0) {
      follow(in, d);
    } else if ((tick_++ % config_.route_refresh_every) == 0) {
      choose(in, d);  // no route (none found last time): search again now and then
    }
  }

  d.mode = mode_;
  if (mode_ == ExplorerMode::kDone) {
    out_[0] = home_m_;
    d.path_m = out_.data();
    d.path_count = 1;
    d.path_is_trail = true;  // hover at home
    d.goal_override = true;  // the last metre there planned, as by the Explorer
    d.goal_m = home_m_.head<2>();
    return d;
  }
  d.goal_override = true;
  if (route_count_ == 0) {
    d.goal_m = hold_m_;  // hold: the end-point rule must not drive the baseline
    return d;
  }
  // Plan to the route route_ahead_m on (A* keeps its clearance); the route itself is the
  // decision's path, flown only through plans (not a trail).
  const double z = mode_ == ExplorerMode::kHome ? home_m_.z() : in.pose.position_m.z();
  const uint32_t n = route_count_ - route_next_;
  for (uint32_t i = 0; i < n; ++i) {
    out_[i] = Eigen::Vector3d(route_[route_next_ + i].x(), route_[route_next_ + i].y(), z);
  }
  d.path_m = out_.data();
  d.path_count = n;
  d.path_is_trail = mode_ == ExplorerMode::kHome && home_route_direct_;
  d.goal_m = route_point_ahead(route_.data(), route_count_, route_next_, p, config_.route_ahead_m);
  return d;
}

}  // namespace adit
