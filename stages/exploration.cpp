#include "stages/exploration.h"

#include "stages/route_progress.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) noexcept {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

double angle_of(const Eigen::Vector2d& d) noexcept { return std::atan2(d.y(), d.x()); }

bool plan_ok(AstarStatus s) noexcept {
  return s == AstarStatus::kFound || s == AstarStatus::kGoalMoved || s == AstarStatus::kPartial;
}

Error field_error(const char* field, double value, const char* rule) {
  return make_error(std::string("explorer.") + field + " = " + std::to_string(value) + ": " + rule);
}

}  // namespace

const char* explorer_mode_name(ExplorerMode mode) noexcept {
  switch (mode) {
    case ExplorerMode::kExplore: return "explore";
    case ExplorerMode::kReturn: return "return";
    case ExplorerMode::kHome: return "home";
    case ExplorerMode::kDone: return "done";
  }
  return "?";
}

Expected<Explorer> Explorer::create(const ExplorerConfig& c) {
  struct Positive {
    const char* name;
    double value;
  };
  const Positive positive[] = {
      {"horizon_m", c.horizon_m},           {"max_range_m", c.max_range_m},
      {"breadcrumb_spacing_m", c.breadcrumb_spacing_m},
      {"dead_end_time_s", c.dead_end_time_s}, {"junction_merge_m", c.junction_merge_m},
      {"branch_merge_rad", c.branch_merge_rad}, {"back_exclusion_rad", c.back_exclusion_rad},
      {"branch_goal_m", c.branch_goal_m},   {"branch_visit_m", c.branch_visit_m},
      {"arrive_m", c.arrive_m},             {"commit_time_s", c.commit_time_s},
      {"flip_distance_m", c.flip_distance_m}, {"flip_window_s", c.flip_window_s},
      {"no_progress_time_s", c.no_progress_time_s}, {"no_progress_m", c.no_progress_m},
      {"no_frontier_time_s", c.no_frontier_time_s}, {"frontier_ray_m", c.frontier_ray_m},
      {"frontier_radius_m", c.frontier_radius_m}, {"revisit_m", c.revisit_m},
  };
  for (const Positive& p : positive) {
    if (!(std::isfinite(p.value) && p.value > 0.0)) return field_error(p.name, p.value, "must be finite and > 0");
  }
  if (c.horizon_m < 1.0) return field_error("horizon_m", c.horizon_m, "must be >= 1 (l - 1 is the candidate range)");
  if (c.samples < 1 || c.samples > kMaxScanBeams) return field_error("samples", c.samples, "must be in 1..4096");
  if (c.max_breadcrumbs < 2) return field_error("max_breadcrumbs", c.max_breadcrumbs, "must be >= 2");
  if (c.max_junctions < 1) return field_error("max_junctions", c.max_junctions, "must be >= 1");
  if (c.max_flips < 1) return field_error("max_flips", c.max_flips, "must be >= 1");
  if (c.frontier_every < 1) return field_error("frontier_every", c.frontier_every, "must be >= 1");
  if (c.min_frontier_cells < 1) return field_error("min_frontier_cells", c.min_frontier_cells, "must be >= 1");
  if (c.max_path_points < 2) return field_error("max_path_points", c.max_path_points, "must be >= 2");
  if (!(std::isfinite(c.behind_frontier_m) && c.behind_frontier_m >= 0.0))
    return field_error("behind_frontier_m", c.behind_frontier_m, "must be finite and >= 0 (0: off)");
  if (!(std::isfinite(c.route_ahead_m) && c.route_ahead_m > 0.0))
    return field_error("route_ahead_m", c.route_ahead_m, "must be finite and > 0");
  if (c.route_refresh_every < 1) return field_error("route_refresh_every", c.route_refresh_every, "must be >= 1");
  if (!(std::isfinite(c.frontier_window_half_m) && c.frontier_window_half_m > 0.0))
    return field_error("frontier_window_half_m", c.frontier_window_half_m, "must be finite and > 0");
  if (!(std::isfinite(c.frontier_min_length_m) && c.frontier_min_length_m > 0.0))
    return field_error("frontier_min_length_m", c.frontier_min_length_m, "must be finite and > 0");
  Explorer e(c);
  if (!(std::isfinite(c.frontier_margin_m) && c.frontier_margin_m >= 0.0))
    return field_error("frontier_margin_m", c.frontier_margin_m, "must be finite and >= 0");
  if (c.frontier.map_size_x_m > 0.0 || c.frontier_max_cells > 0) {
    FrontierSearchConfig fc = c.frontier;
    if (std::isfinite(fc.cell_m) && fc.cell_m > 0.0) {
      // The frontier's size in metres, as cells of this search (FrontierSearch::create
      // checks the window and the count).
      fc.window_cells = static_cast<uint32_t>(std::max(1L, std::lround(c.frontier_window_half_m / fc.cell_m)));
      fc.min_frontier_cells = static_cast<uint32_t>(std::max(1L, std::lround(c.frontier_min_length_m / fc.cell_m)));
    }
    if (c.frontier_max_cells > 0) {
      // The area is set before each search; until then one cell's worth.
      fc.map_size_x_m = fc.cell_m;
      fc.map_size_y_m = fc.cell_m;
      fc.map_origin_m = fc.map_lattice_m;
      fc.max_cells = c.frontier_max_cells;
      e.frontier_on_known_map_ = true;
    }
    fc.max_path_points = std::min(fc.max_path_points, c.max_path_points);
    Expected<FrontierSearch> f = FrontierSearch::create(fc);
    if (!f) return make_error("explorer.frontier: " + f.error().message);
    e.frontier_.emplace(std::move(*f));
  }
  e.crumbs_.resize(c.max_breadcrumbs);
  e.junctions_.resize(c.max_junctions);
  e.path_.resize(c.max_path_points);
  e.flip_times_.assign(c.max_flips + 1, -1e300);
  return e;
}

void Explorer::reset_timers(double t, const Eigen::Vector2d& p) noexcept {
  bad_since_s_ = -1.0;
  no_frontier_since_s_ = -1.0;
  anchor_time_s_ = t;
  anchor_m_ = p;
  revisit_m_ = 0.0;
  has_previous_endpoint_ = false;
  std::fill(flip_times_.begin(), flip_times_.end(), -1e300);
}

// Openings of this scan (runs of candidate samples); >= 2 of them besides the way back
// make (or extend) a junction here.
void Explorer::observe_openings(const ExplorerInput& in) noexcept {
  const LaserScan* scan = in.scan;
  if (scan == nullptr || scan->count < config_.samples || scan->count > kMaxScanBeams ||
      !std::isfinite(scan->angle_min_rad) || !std::isfinite(scan->angle_increment_rad)) {
    return;
  }
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  // The way back: towards the trail ~2 m behind, else straight behind the heading.
  double back = wrap(in.pose.yaw_rad + kPi);
  const uint32_t behind = static_cast<uint32_t>(std::ceil(2.0 / config_.breadcrumb_spacing_m));
  if (crumb_count_ > behind) {
    const Eigen::Vector2d d = crumbs_[crumb_count_ - 1 - behind].head<2>() - p;
    if (d.norm() > 0.5) back = angle_of(d);
  }
  const uint32_t stride = scan->count / config_.samples;
  const double l1 = config_.horizon_m - 1.0;
  Eigen::Vector2d dirs[kMaxBranches];
  uint32_t n = 0;
  uint32_t k = 0;
  while (k < config_.samples && n < kMaxBranches) {
    auto candidate = [&](uint32_t s) {
      const double r = static_cast<double>(scan->ranges_m[s * stride]);
      return r > 0.0 && r >= l1;  // NaN and invalid fail; +inf passes
    };
    if (!candidate(k)) {
      ++k;
      continue;
    }
    const uint32_t first = k;
    while (k < config_.samples && candidate(k)) ++k;
    const uint32_t mid_beam = ((first + k - 1) / 2) * stride;
    const double a = in.pose.yaw_rad + scan->angle_min_rad +
                     static_cast<double>(mid_beam) * scan->angle_increment_rad;
    if (std::fabs(wrap(a - back)) < config_.back_exclusion_rad) continue;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    // An opening onto the trail (seen diagonally behind, or the way home seen from a
    // junction reached again) is the way back too.
    const Eigen::Vector2d target = p + l1 * dir;
    bool onto_trail = false;
    for (uint32_t c = 0; c + behind < crumb_count_; ++c) {
      if ((crumbs_[c].head<2>() - target).squaredNorm() < 9.0) {
        onto_trail = true;
        break;
      }
    }
    if (!onto_trail) dirs[n++] = dir;
  }
  if (n < 2) return;
  ExplorerJunction* j = nullptr;
  for (uint32_t i = 0; i < junction_count_; ++i) {
    if (junctions_[i].crumb < crumb_count_ &&
        (junctions_[i].position_m - p).norm() < config_.junction_merge_m) {
      j = &junctions_[i];
      break;
    }
  }
  if (j == nullptr) {
    if (junction_count_ >= config_.max_junctions) return;
    j = &junctions_[junction_count_++];
    *j = ExplorerJunction{};
    j->position_m = p;
    j->crumb = crumb_count_ > 0 ? crumb_count_ - 1 : 0;
  }
  for (uint32_t i = 0; i < n; ++i) {
    // Directions are re-expressed from the junction's own position.
    Eigen::Vector2d d = p + l1 * dirs[i] - j->position_m;
    if (d.norm() < 1e-6) continue;
    d.normalize();
    bool known = false;
    for (uint32_t b = 0; b < j->branch_count; ++b) {
      if (std::fabs(wrap(angle_of(d) - angle_of(j->branches[b].dir))) < config_.branch_merge_rad) {
        known = true;
        break;
      }
    }
    if (!known && j->branch_count < kMaxBranches) {
      j->branches[j->branch_count++] = ExplorerBranch{d, false};
    }
  }
}

void Explorer::update_taken(const Eigen::Vector2d& p) noexcept {
  for (uint32_t i = 0; i < junction_count_; ++i) {
    ExplorerJunction& j = junctions_[i];
    for (uint32_t b = 0; b < j.branch_count; ++b) {
      if (j.branches[b].taken) continue;
      const Eigen::Vector2d goal = j.position_m + config_.branch_goal_m * j.branches[b].dir;
      if ((goal - p).norm() < config_.branch_visit_m) j.branches[b].taken = true;
    }
  }
}

// A ray through the map reaches unknown space (not just the unknown behind a wall cell)
// before a wall, within frontier_ray_m.
bool Explorer::frontier_along(const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
                              const ExplorerMap& map) const noexcept {
  const double step = 0.5 * map.resolution_m;
  const double r = map.resolution_m;
  for (double s = step; s < config_.frontier_ray_m; s += step) {
    const Eigen::Vector2d q = from + s * dir;
    const uint8_t v = map.value_at(map.context, q.x(), q.y());
    if (v == 255) {
      // Unknown right behind a wall is the wall's inside, not a frontier.
      const uint8_t n[4] = {map.value_at(map.context, q.x() + r, q.y()),
                            map.value_at(map.context, q.x() - r, q.y()),
                            map.value_at(map.context, q.x(), q.y() + r),
                            map.value_at(map.context, q.x(), q.y() - r)};
      for (uint8_t w : n) {
        if (w != 255 && w >= 50) return false;
      }
      return true;
    }
    if (v >= 50) return false;
  }
  return false;
}

bool Explorer::branch_unexplored(const ExplorerJunction& j, const ExplorerBranch& b,
                                 const ExplorerMap& map) const noexcept {
  if (b.taken) return false;
  if (!map.valid()) return true;
  // A fan of rays from the branch's mouth (its goal point, which the scan saw free): the
  // branch directions are estimated from where the junction was first seen, so the fan is
  // wide (+-60 deg) and one ray into unknown space is enough.
  const Eigen::Vector2d mouth = j.position_m + (config_.horizon_m - 1.0) * b.dir;
  const double a = angle_of(b.dir);
  for (int i = -4; i <= 4; ++i) {
    const double da = 0.26 * i;
    if (frontier_along(mouth, Eigen::Vector2d(std::cos(a + da), std::sin(a + da)), map)) return true;
  }
  return false;
}

bool Explorer::frontier_ahead(const ExplorerInput& in) const noexcept {
  // Frontier cells (unknown, next to known free space, not next to a wall) in the half
  // disc ahead, on a lattice of every second cell: the edge of what the scans have seen,
  // including the shadow round a bend that no straight ray reaches.
  const ExplorerMap& m = in.map;
  const double r = m.resolution_m;
  const double step = 2.0 * r;
  const double radius = config_.frontier_radius_m;
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  const Eigen::Vector2d f(std::cos(in.pose.yaw_rad), std::sin(in.pose.yaw_rad));
  uint32_t count = 0;
  for (double dy = -radius; dy <= radius; dy += step) {
    for (double dx = -radius; dx <= radius; dx += step) {
      if (dx * dx + dy * dy > radius * radius || dx * f.x() + dy * f.y() < 0.0) continue;
      const double x = p.x() + dx;
      const double y = p.y() + dy;
      if (m.value_at(m.context, x, y) != 255) continue;
      const uint8_t n[4] = {m.value_at(m.context, x + r, y), m.value_at(m.context, x - r, y),
                            m.value_at(m.context, x, y + r), m.value_at(m.context, x, y - r)};
      bool free_next = false;
      bool wall_next = false;
      for (uint8_t v : n) {
        free_next = free_next || v < 50;
        wall_next = wall_next || (v != 255 && v >= 50);
      }
      if (free_next && !wall_next && ++count >= config_.min_frontier_cells) return true;
    }
  }
  return false;
}

bool Explorer::revisiting(const Eigen::Vector2d& p) const noexcept {
  const uint32_t skip = static_cast<uint32_t>(std::ceil(20.0 / config_.breadcrumb_spacing_m));
  for (uint32_t c = 0; c + skip < crumb_count_; ++c) {
    if ((crumbs_[c].head<2>() - p).squaredNorm() < 1.0) return true;
  }
  return false;
}

void Explorer::set_search_area(const ExplorerInput& in) noexcept {
  if (!frontier_on_known_map_) return;
  // The known part of the map (plus a margin: the unknown just beyond it is what makes a
  // frontier), home and the vehicle inside.
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  Eigen::Vector2d lo = p;
  Eigen::Vector2d hi = p;
  if (in.map.known_bounds != nullptr) in.map.known_bounds(in.map.context, lo, hi);
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(config_.frontier_margin_m);
  lo = lo.cwiseMin(crumbs_[0].head<2>()) - margin;
  hi = hi.cwiseMax(crumbs_[0].head<2>()) + margin;
  if (!frontier_->set_area(lo, hi, p)) ++frontier_areas_cut_;
}

bool Explorer::frontier_close_behind(const ExplorerInput& in) noexcept {
  set_search_area(in);
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  const FrontierResult r = frontier_->search_frontier(in.map.context, in.map.value_at, p);
  if (r.status != FrontierStatus::kFound || r.path_count == 0 || !(r.length_m < config_.behind_frontier_m)) {
    return false;
  }
  // The way the route leaves: towards its first point a metre or more off (else its end).
  Eigen::Vector2d way = frontier_->path()[r.path_count - 1] - p;
  for (uint32_t i = 1; i < r.path_count; ++i) {
    if ((frontier_->path()[i] - p).norm() >= 1.0) {
      way = frontier_->path()[i] - p;
      break;
    }
  }
  const Eigen::Vector2d heading(std::cos(in.pose.yaw_rad), std::sin(in.pose.yaw_rad));
  return way.dot(heading) < 0.0;
}

bool Explorer::start_route(const ExplorerInput& in, bool home) noexcept {
  route_count_ = 0;
  route_next_ = 0;
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  set_search_area(in);
  const FrontierResult r =
      home ? frontier_->search_goal(in.map.context, in.map.value_at, p, crumbs_[0].head<2>())
           : frontier_->search_frontier(in.map.context, in.map.value_at, p);
  if (r.status != FrontierStatus::kFound || r.path_count == 0) return false;
  const double z = home ? crumbs_[0].z() : in.pose.position_m.z();
  uint32_t n = std::min(r.path_count, static_cast<uint32_t>(path_.size()));
  for (uint32_t i = 0; i < n; ++i) {
    path_[i] = Eigen::Vector3d(frontier_->path()[i].x(), frontier_->path()[i].y(), z);
  }
  // As the baseline's: ended at the search's last cell, DONE came up to 1.7 m from home, and
  // a vehicle slow at that moment ended its run there (tb3_sandbox seed 4, "home no" at
  // 13.2 s, 25 Dec).
  if (home) n = route_on_to_home(path_.data(), n, static_cast<uint32_t>(path_.size()), crumbs_[0]);
  route_count_ = n;
  route_unknown_dir_ = r.unknown_dir;
  // Progress is measured afresh on the new route; another target also restarts the clock.
  const Eigen::Vector2d target = path_[n - 1].head<2>();
  progress_rebase_steps_ = 2;
  progress_new_target_ = (target - progress_target_m_).norm() > config_.arrive_m;
  progress_target_m_ = target;
  return true;
}

void Explorer::start_return(const ExplorerInput& in) noexcept {
  committed_ = false;
  target_junction_ = -1;
  route_count_ = 0;  // a new route, or the trail back
  if (frontier_ && in.map.valid()) {
    if (start_route(in, false)) {
      mode_ = ExplorerMode::kReturn;
    } else {
      mode_ = ExplorerMode::kHome;
      target_crumb_ = 0;
      // No frontier is the truth only if the search could reach home: one from a pocket
      // its clearance cuts off (a doorway flown at an angle) saw almost nothing. Then the
      // breadcrumbs lead on, and the frontier search is tried again on the way.
      home_verified_ = start_route(in, true);
    }
    route_tick_ = 0;
    return;
  }
  uint32_t best_crumb = 0;
  for (uint32_t i = 0; i < junction_count_; ++i) {
    ExplorerJunction& j = junctions_[i];
    if (j.crumb >= crumb_count_) continue;  // on a part of the trail already given up
    bool open = false;
    for (uint32_t b = 0; b < j.branch_count; ++b) {
      if (branch_unexplored(j, j.branches[b], in.map)) {
        open = true;
      } else {
        j.branches[b].taken = true;  // seen through already: never come back for it
      }
    }
    if (open && (target_junction_ < 0 || j.crumb >= best_crumb)) {
      target_junction_ = static_cast<int32_t>(i);
      best_crumb = j.crumb;
    }
  }
  if (target_junction_ >= 0) {
    mode_ = ExplorerMode::kReturn;
    target_crumb_ = best_crumb;
  } else {
    mode_ = ExplorerMode::kHome;
    target_crumb_ = 0;
  }
}

// Trail points from the newest back to the target, capped at the scratch size.
uint32_t Explorer::fill_path() noexcept {
  uint32_t n = 0;
  for (uint32_t i = crumb_count_; i-- > target_crumb_ && n < config_.max_path_points;) {
    path_[n++] = crumbs_[i];
  }
  return n;
}

void Explorer::follow_route(const ExplorerInput& in, ExplorerDecision& d) noexcept {
  const double t = in.time_s;
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  // Progress is along the route: the distance to go along it no_progress_m shorter than at
  // the last progress. Moving about does not count: a vehicle swinging back and forth
  // between two ways round a wall has made none. A new route (a refresh, or another target)
  // measures afresh from its first step; only another target, reached by moving, restarts
  // the clock, so a refresh is never progress by itself.
  const RouteProgress progress = advance_route(path_.data(), route_count_, route_next_, p, config_.arrive_m);
  route_next_ = progress.next;
  const Eigen::Vector2d target = path_[route_count_ - 1].head<2>();
  const bool arrived = progress.arrived;
  const double remaining_m = progress.remaining_m;
  if (progress_rebase_steps_ > 0) {
    // A new route: route_next_ settles over its first two steps, so the reference is
    // taken from them, without credit.
    --progress_rebase_steps_;
    progress_remaining_m_ = progress_rebase_steps_ == 1 ? remaining_m : std::min(progress_remaining_m_, remaining_m);
    // Another target restarts the clock only for a vehicle that moved since the last
    // progress: one hovering while the search picks a different frontier each second
    // has made none.
    if (progress_rebase_steps_ == 0 && progress_new_target_ && (p - anchor_m_).norm() > config_.no_progress_m) {
      anchor_m_ = p;
      anchor_time_s_ = t;
    }
    if (progress_rebase_steps_ == 0) progress_new_target_ = false;
  } else if (remaining_m < progress_remaining_m_ - config_.no_progress_m) {
    progress_remaining_m_ = remaining_m;
    anchor_m_ = p;
    anchor_time_s_ = t;
  }
  if (arrived && mode_ == ExplorerMode::kHome) {
    mode_ = ExplorerMode::kDone;
    route_count_ = 0;
  } else if (arrived && !frontier_along(target, route_unknown_dir_, in.map)) {
    // At the frontier, but the scans on the way have seen beyond it (no unknown along the
    // way on): never back to this one, and on to the next at once, as the baseline does.
    // Committing on into it cost 0.7-1.8 s at every such arrival (A* failing to reach a
    // goal inside the rock beyond), six times on office seed 1 (25 Dec).
    frontier_->give_up(target);
    start_return(in);
    reset_timers(t, p);
  } else if (arrived) {
    // At the frontier: on into the unknown, and never back to this one.
    frontier_->give_up(target);
    route_count_ = 0;
    mode_ = ExplorerMode::kExplore;
    committed_ = true;
    commit_until_s_ = t + config_.commit_time_s;
    commit_goal_m_ = target + config_.branch_goal_m * route_unknown_dir_;
    reset_timers(t, p);
  } else if (t - anchor_time_s_ > config_.no_progress_time_s) {
    // Not getting there: another frontier (this one is given up), or home; stuck on the
    // way home, the breadcrumbs.
    ++dead_ends_;
    d.dead_end = true;
    if (mode_ == ExplorerMode::kReturn) {
      frontier_->give_up(target);
      start_return(in);
    } else {
      route_count_ = 0;
      target_crumb_ = 0;
    }
    reset_timers(t, p);
  } else if ((mode_ == ExplorerMode::kReturn || !home_verified_) &&
             (++route_tick_ % config_.route_refresh_every) == 0) {
    // The scans may have explored the target meanwhile, or shown a nearer frontier; on the
    // way home, when "nothing left" was never confirmed, there may be one after all.
    start_return(in);  // a route to the nearest frontier again, else home
  }
}

ExplorerDecision Explorer::step(const ExplorerInput& in) noexcept {
  ExplorerDecision d;
  d.mode = mode_;
  if (!in.pose.position_m.allFinite() || !std::isfinite(in.pose.yaw_rad) || !std::isfinite(in.time_s)) {
    return d;
  }
  const double t = in.time_s;
  const Eigen::Vector2d p = in.pose.position_m.head<2>();
  if (crumb_count_ == 0) {
    crumbs_[crumb_count_++] = in.pose.position_m;
    reset_timers(t, p);
  }

  // Junctions only matter without the map search (it decides where a dead end leads).
  const bool map_search = frontier_ && in.map.valid();
  if (!map_search) update_taken(p);
  // The trail grows wherever the vehicle flies except while it is being flown back, so
  // that it stays a continuous way home (the fallback when the map search finds none).
  const bool on_trail_back = (mode_ == ExplorerMode::kReturn || mode_ == ExplorerMode::kHome) &&
                             route_count_ == 0;
  if (!on_trail_back && mode_ != ExplorerMode::kDone &&
      (crumbs_[crumb_count_ - 1].head<2>() - p).norm() >= config_.breadcrumb_spacing_m &&
      crumb_count_ < config_.max_breadcrumbs) {
    crumbs_[crumb_count_++] = in.pose.position_m;
  }

  if (mode_ == ExplorerMode::kExplore) {
    if (!map_search) observe_openings(in);
    if (committed_ && (t >= commit_until_s_ || (commit_goal_m_ - p).norm() < config_.branch_visit_m)) {
      committed_ = false;
      reset_timers(t, p);
    }
    // Dead-end evidence.
    const bool bad = in.endpoint.status != EndpointStatus::kOk ||
                     (in.has_plan && !plan_ok(in.plan_status));
    if (!bad) {
      bad_since_s_ = -1.0;
    } else if (bad_since_s_ < 0.0) {
      bad_since_s_ = t;
    }
    // The frontier search reads ~10^5 map cells: every frontier_every-th step is enough.
    bool close_behind = false;
    if (in.map.valid() && !committed_ && (++frontier_tick_ % config_.frontier_every) == 0) {
      if (frontier_ahead(in)) {
        no_frontier_since_s_ = -1.0;
      } else if (no_frontier_since_s_ < 0.0) {
        no_frontier_since_s_ = t;
      }
      close_behind = map_search && config_.behind_frontier_m > 0.0 && frontier_close_behind(in);
    }
    // On ground flown before (a loop closed): far enough of it means nothing new ahead.
    if (revisiting(p)) {
      revisit_m_ += (p - previous_position_m_).norm();
    } else {
      revisit_m_ = 0.0;
    }
    if ((p - anchor_m_).norm() > config_.no_progress_m) {
      anchor_m_ = p;
      anchor_time_s_ = t;
    }
    const bool dead_end =
        (bad_since_s_ >= 0.0 && t - bad_since_s_ > config_.dead_end_time_s) ||
        (no_frontier_since_s_ >= 0.0 && t - no_frontier_since_s_ > config_.no_frontier_time_s) ||
        (t - anchor_time_s_ > config_.no_progress_time_s) ||
        (!committed_ && revisit_m_ > config_.revisit_m) || close_behind;
    if (dead_end) {
      ++dead_ends_;
      d.dead_end = true;
      start_return(in);
      reset_timers(t, p);
    } else if (!committed_ && in.endpoint.status == EndpointStatus::kOk) {
      // Oscillation: count large jumps of the end-point; too many in the window -> commit.
      const Eigen::Vector2d e = in.endpoint.filtered_m;
      if (has_previous_endpoint_ && (e - previous_endpoint_m_).norm() > config_.flip_distance_m) {
        flip_times_[flip_next_] = t;
        flip_next_ = (flip_next_ + 1) % static_cast<uint32_t>(flip_times_.size());
        ++flip_total_;
        // The oldest of the last max_flips + 1 flips is the slot about to be overwritten.
        if (t - flip_times_[flip_next_] <= config_.flip_window_s) {
          committed_ = true;
          commit_until_s_ = t + config_.commit_time_s;
          commit_goal_m_ = e;
          ++oscillations_;
          d.oscillation = true;
          std::fill(flip_times_.begin(), flip_times_.end(), -1e300);
        }
      }
      has_previous_endpoint_ = true;
      previous_endpoint_m_ = e;
    }
  }

  const bool on_route = (mode_ == ExplorerMode::kReturn || mode_ == ExplorerMode::kHome) &&
                        route_count_ > 0;
  if (on_route) {
    follow_route(in, d);
  } else if (mode_ == ExplorerMode::kHome && frontier_ && in.map.valid() &&
             (++route_tick_ % config_.route_refresh_every) == 0 &&
             (home_verified_ ? start_route(in, true) : (start_return(in), route_count_ > 0))) {
    // Home along the trail only until the map search finds the way again (or, unconfirmed,
    // a frontier).
  } else if (mode_ == ExplorerMode::kReturn || mode_ == ExplorerMode::kHome) {
    // The trail is a stack: what is flown back is given up. The oldest crumb within
    // arrive_m cuts everything after it, so a loop in the trail is skipped.
    bool popped = false;
    for (uint32_t i = target_crumb_; i + 1 < crumb_count_; ++i) {
      if ((crumbs_[i].head<2>() - p).squaredNorm() < config_.arrive_m * config_.arrive_m) {
        crumb_count_ = i + 1;
        popped = true;
        break;
      }
    }
    if (popped) {
      // Junctions on the given-up part of the trail go with it (their indices get reused).
      for (uint32_t i = 0; i < junction_count_; ++i) {
        if (junctions_[i].crumb >= crumb_count_) junctions_[i].crumb = UINT32_MAX;
      }
    }
    const bool arrived = crumb_count_ - 1 == target_crumb_ &&
                         (crumbs_[target_crumb_].head<2>() - p).norm() < config_.arrive_m;
    if (arrived && mode_ == ExplorerMode::kHome) {
      mode_ = ExplorerMode::kDone;
    } else if (arrived) {
      ExplorerJunction& j = junctions_[static_cast<std::size_t>(target_junction_)];
      int32_t chosen = -1;
      for (uint32_t b = 0; b < j.branch_count; ++b) {
        if (branch_unexplored(j, j.branches[b], in.map)) {
          chosen = static_cast<int32_t>(b);
          break;
        }
      }
      if (chosen < 0) {
        start_return(in);  // explored meanwhile: the next junction, or home
      } else {
        ExplorerBranch& b = j.branches[static_cast<std::size_t>(chosen)];
        b.taken = true;
        mode_ = ExplorerMode::kExplore;
        committed_ = true;
        commit_until_s_ = t + config_.commit_time_s;
        // Aim past the mouth when the map does not show rock there, so that the end-point
        // rule does not turn straight back out of the branch.
        commit_goal_m_ = j.position_m + config_.branch_goal_m * b.dir;
        const Eigen::Vector2d deeper = commit_goal_m_ + 3.0 * b.dir;
        if (in.map.valid()) {
          const uint8_t v = in.map.value_at(in.map.context, deeper.x(), deeper.y());
          if (v == 255 || v < 50) commit_goal_m_ = deeper;
        }
        reset_timers(t, p);
      }
    }
  }

  previous_position_m_ = p;
  d.mode = mode_;
  if (mode_ == ExplorerMode::kExplore) {
    if (committed_) {
      d.goal_override = true;
      d.goal_m = commit_goal_m_;
    }
  } else if (mode_ == ExplorerMode::kDone) {
    path_[0] = crumbs_[0];
    d.path_m = path_.data();
    d.path_count = 1;
    d.path_is_trail = true;
    // The last metre home is planned too (A* keeps its clearance), not flown straight.
    d.goal_override = true;
    d.goal_m = crumbs_[0].head<2>();
  } else if (route_count_ > 0) {
    // RETURN/HOME on the search's route: plan to the route route_ahead_m on (A* keeps the
    // clearance), the route itself is the fallback path when planning fails.
    d.path_m = path_.data() + route_next_;
    d.path_count = route_count_ - route_next_;
    d.goal_m = route_point_ahead(path_.data(), route_count_, route_next_, p, config_.route_ahead_m);
    d.goal_override = true;
  } else {
    // RETURN/HOME: plan to the trail a few metres ahead (A* keeps the clearance the
    // pursuit needs); the trail itself is the fallback path when planning fails.
    d.path_m = path_.data();
    d.path_count = fill_path();
    d.path_is_trail = true;
    const uint32_t ahead = static_cast<uint32_t>(std::ceil(3.0 / config_.breadcrumb_spacing_m));
    d.goal_override = true;
    d.goal_m = path_[std::min(ahead, d.path_count - 1)].head<2>();
  }
  return d;
}

}  // namespace adit
