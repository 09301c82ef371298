#include "tools/sim/mine_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "tools/sim/split_mix64.h"

namespace adit::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kBendThresholdRad = 20.0 * kDeg;
constexpr double kMarginM = 2.0;     // rock kept around the layout's bounding box
constexpr double kHeightQuantumM = 0.05;


Eigen::Vector2d dir(double heading_rad) {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}

// An oriented rectangular room with square pillars (room-and-pillar workings).
struct Room {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  double half_length_m = 0.0;
  double half_width_m = 0.0;
  double height_m = 2.0;
  std::vector<Eigen::Vector2d> pillars_local_m;  // pillar centres in the room frame
  double pillar_half_m = 1.0;
};

struct Layout {
  std::vector<Tunnel> tunnels;
  std::vector<Room> rooms;
  MineFeatures features;
};

class TunnelBuilder {
 public:
  TunnelBuilder(SplitMix64& rng, const MineWorldConfig& c) : rng_(rng), c_(c) {}
  Tunnel start(Eigen::Vector2d p) const {
    Tunnel t;
    t.centreline_m.push_back(p);
    return t;
  }
  void to(Tunnel& t, Eigen::Vector2d p) const {
    t.centreline_m.push_back(p);
    t.width_m.push_back(rng_.uniform(c_.min_width_m, c_.max_width_m));
    t.height_m.push_back(quantize(rng_.uniform(c_.min_height_m, c_.max_height_m)));
  }
  double quantize(double h) const {
    return std::max(c_.min_height_m,
                    std::floor(h / kHeightQuantumM + 0.5) * kHeightQuantumM);
  }
  double jitter() const { return rng_.uniform(-c_.jitter_m, c_.jitter_m); }

 private:
  SplitMix64& rng_;
  const MineWorldConfig& c_;
};

void add_dead_end(Layout& l, const Tunnel& t) {
  const auto& p = t.centreline_m;
  l.features.dead_ends_m.push_back(p.back());
  l.features.dead_end_dirs.push_back((p.back() - p[p.size() - 2]).normalized());
}

Layout small_layout(SplitMix64& rng, const MineWorldConfig& c) {
  TunnelBuilder b(rng, c);
  Layout l;
  const Eigen::Vector2d j(45.0 + b.jitter(), 0.3 * b.jitter());
  Tunnel main = b.start({0.0, 0.0});
  b.to(main, j);
  b.to(main, {90.0 + b.jitter(), 0.5 * b.jitter()});
  b.to(main, {115.0 + b.jitter(), 22.0 + b.jitter()});
  b.to(main, {130.0 + b.jitter(), 60.0 + b.jitter()});
  Tunnel north = b.start(j);
  b.to(north, j + Eigen::Vector2d(b.jitter(), 24.0 + b.jitter()));
  Tunnel south = b.start(j);
  const Eigen::Vector2d s1 = j + Eigen::Vector2d(0.5 * b.jitter(), -20.0);
  b.to(south, s1);
  b.to(south, s1 + Eigen::Vector2d(7.0 + 0.5 * b.jitter(), -12.0 + 0.5 * b.jitter()));
  l.features.four_way_junctions_m.push_back(j);
  l.tunnels = {main, north, south};
  for (const Tunnel& t : l.tunnels) add_dead_end(l, t);
  return l;
}

Layout subt_layout(SplitMix64& rng, const MineWorldConfig& c) {
  TunnelBuilder b(rng, c);
  Layout l;
  // Main spine: meandering segments, turning back towards +x when the heading drifts.
  Tunnel main = b.start({0.0, 0.0});
  double heading = 0.0;
  std::vector<std::pair<Eigen::Vector2d, double>> junctions;  // (centre, heading)
  constexpr int kSpineSegments = 8;
  for (int i = 0; i < kSpineSegments; ++i) {
    const double length = rng.uniform(50.0, 62.0);
    const Eigen::Vector2d from = main.centreline_m.back();
    if (i == 1 || i == 3 || i == 5) {
      // A straight segment split at its middle: a clean four-way crossing there.
      const Eigen::Vector2d mid = from + 0.5 * length * dir(heading);
      b.to(main, mid);
      junctions.emplace_back(mid, heading);
      b.to(main, from + length * dir(heading));
    } else {
      b.to(main, from + length * dir(heading));
    }
    const double turn = rng.uniform(22.0, 38.0) * kDeg;
    const double s = heading > 10.0 * kDeg ? -1.0 : heading < -10.0 * kDeg ? 1.0 : rng.sign();
    heading += s * turn;
  }
  // Junction arms: left straight, right bent, both dead ends.
  std::vector<Tunnel> arms;
  for (const auto& [centre, h] : junctions) {
    l.features.four_way_junctions_m.push_back(centre);
    Tunnel left = b.start(centre);
    b.to(left, centre + rng.uniform(20.0, 35.0) * dir(h + 90.0 * kDeg));
    Tunnel right = b.start(centre);
    const Eigen::Vector2d r1 = centre + rng.uniform(12.0, 20.0) * dir(h - 90.0 * kDeg);
    b.to(right, r1);
    b.to(right, r1 + rng.uniform(10.0, 18.0) * dir(h - 90.0 * kDeg + rng.sign() * 35.0 * kDeg));
    arms.push_back(left);
    arms.push_back(right);
  }
  // A side branch from the last spine segment, at 45 degrees, ending blind.
  const auto& sp = main.centreline_m;
  const Eigen::Vector2d side_from = 0.5 * (sp[sp.size() - 2] + sp.back());
  const double last_h = std::atan2(sp.back().y() - sp[sp.size() - 2].y(),
                                   sp.back().x() - sp[sp.size() - 2].x());
  Tunnel side = b.start(side_from);
  b.to(side, side_from + rng.uniform(30.0, 40.0) * dir(last_h + rng.sign() * 45.0 * kDeg));
  arms.push_back(side);
  // The fork at the spine's end: one branch open (main continues), one blocked by a plug.
  const Eigen::Vector2d fork = sp.back();
  const double open_sign = rng.sign();
  const double open_h = last_h + open_sign * 30.0 * kDeg;
  const double blocked_h = last_h - open_sign * 30.0 * kDeg;
  Tunnel blocked_a = b.start(fork);
  b.to(blocked_a, fork + 12.0 * dir(blocked_h));
  const double plug_m = blocked_a.width_m.back() + 1.5;  // rock between the two capsules
  const Eigen::Vector2d pocket_from = blocked_a.centreline_m.back() + plug_m * dir(blocked_h);
  l.features.blocked_plugs_m.push_back(blocked_a.centreline_m.back() +
                                       0.5 * plug_m * dir(blocked_h));
  Tunnel blocked_b = b.start(pocket_from);
  b.to(blocked_b, pocket_from + 20.0 * dir(blocked_h));
  // Open branch into a room of pillars, straight through it, then a blind exit tunnel.
  const Eigen::Vector2d room_entry = fork + 35.0 * dir(open_h);
  b.to(main, room_entry);
  Room room;
  room.heading_rad = open_h;
  room.half_length_m = 8.0;
  room.half_width_m = 6.0;
  room.height_m = b.quantize(rng.uniform(std::max(c.min_height_m, 0.5 * (c.min_height_m + c.max_height_m)),
                                         c.max_height_m));
  room.centre_m = room_entry + room.half_length_m * dir(open_h);
  room.pillar_half_m = 1.25;
  room.pillars_local_m = {{-4.0, -3.0}, {-4.0, 3.0}, {4.0, -3.0}, {4.0, 3.0}};
  const Eigen::Vector2d room_exit = room_entry + 2.0 * room.half_length_m * dir(open_h);
  b.to(main, room_exit);
  main.width_m.back() = std::min(main.width_m.back(), 2.0);  // stays between the pillars
  b.to(main, room_exit + rng.uniform(35.0, 45.0) * dir(open_h + 0.5 * b.jitter() * kDeg));
  for (const Eigen::Vector2d& p : room.pillars_local_m) {
    const Eigen::Vector2d x = dir(open_h);
    const Eigen::Vector2d y(-x.y(), x.x());
    l.features.pillars_m.push_back(room.centre_m + p.x() * x + p.y() * y);
  }
  l.rooms.push_back(room);
  l.tunnels.push_back(main);
  for (const Tunnel& t : arms) l.tunnels.push_back(t);
  l.tunnels.push_back(blocked_a);
  l.tunnels.push_back(blocked_b);
  add_dead_end(l, main);
  for (const Tunnel& t : arms) add_dead_end(l, t);
  return l;
}

double polyline_length(const std::vector<Eigen::Vector2d>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}

void scale_layout(Layout& l, double k) {
  for (Tunnel& t : l.tunnels)
    for (auto& p : t.centreline_m) p *= k;
  for (Room& r : l.rooms) r.centre_m *= k;
  auto scale = [k](std::vector<Eigen::Vector2d>& v) {
    for (auto& p : v) p *= k;
  };
  scale(l.features.four_way_junctions_m);
  scale(l.features.dead_ends_m);
  scale(l.features.blocked_plugs_m);
  scale(l.features.pillars_m);
}

void find_bends(Layout& l) {
  for (const Tunnel& t : l.tunnels) {
    const auto& p = t.centreline_m;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      const Eigen::Vector2d a = (p[i] - p[i - 1]).normalized();
      const Eigen::Vector2d c = (p[i + 1] - p[i]).normalized();
      const double turn = std::atan2(a.x() * c.y() - a.y() * c.x(), a.dot(c));
      if (std::abs(turn) > kBendThresholdRad) l.features.bends_m.push_back(p[i]);
    }
  }
}

// Distance from q to segment [a, b].
double segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (q - (a + t * ab)).norm();
}

// Frees a cell with band [0, height), keeping the higher ceiling where tunnels overlap.
bool carve(World& w, int32_t ix, int32_t iy, double height_m) {
  const auto ceiling = static_cast<float>(height_m);
  if (w.cell_free(ix, iy) && w.band_of(ix, iy).ceiling_m >= ceiling) return true;
  return w.set_free(ix, iy, 0.0F, ceiling);
}

bool carve_layout(World& w, const Layout& l) {
  const double res = w.resolution_m();
  for (const Tunnel& t : l.tunnels) {
    for (std::size_t s = 0; s + 1 < t.centreline_m.size(); ++s) {
      const Eigen::Vector2d a = t.centreline_m[s];
      const Eigen::Vector2d b = t.centreline_m[s + 1];
      const double r = 0.5 * t.width_m[s];
      const int32_t x0 = w.cell_x(std::min(a.x(), b.x()) - r) - 1;
      const int32_t x1 = w.cell_x(std::max(a.x(), b.x()) + r) + 1;
      const int32_t y0 = w.cell_y(std::min(a.y(), b.y()) - r) - 1;
      const int32_t y1 = w.cell_y(std::max(a.y(), b.y()) + r) + 1;
      for (int32_t iy = y0; iy <= y1; ++iy) {
        for (int32_t ix = x0; ix <= x1; ++ix) {
          if (segment_distance(w.cell_center(ix, iy), a, b) <= r &&
              !carve(w, ix, iy, t.height_m[s])) {
            return false;
          }
        }
      }
    }
  }
  for (const Room& room : l.rooms) {
    const Eigen::Vector2d ux = dir(room.heading_rad);
    const Eigen::Vector2d uy(-ux.y(), ux.x());
    const double reach = std::hypot(room.half_length_m, room.half_width_m) + res;
    const int32_t x0 = w.cell_x(room.centre_m.x() - reach);
    const int32_t x1 = w.cell_x(room.centre_m.x() + reach);
    const int32_t y0 = w.cell_y(room.centre_m.y() - reach);
    const int32_t y1 = w.cell_y(room.centre_m.y() + reach);
    for (int32_t iy = y0; iy <= y1; ++iy) {
      for (int32_t ix = x0; ix <= x1; ++ix) {
        const Eigen::Vector2d d = w.cell_center(ix, iy) - room.centre_m;
        const double lx = d.dot(ux);
        const double ly = d.dot(uy);
        if (std::abs(lx) > room.half_length_m || std::abs(ly) > room.half_width_m) continue;
        bool pillar = false;
        for (const Eigen::Vector2d& p : room.pillars_local_m) {
          pillar = pillar || (std::abs(lx - p.x()) <= room.pillar_half_m &&
                              std::abs(ly - p.y()) <= room.pillar_half_m);
        }
        if (pillar) {
          w.set_rock(ix, iy);
        } else if (!carve(w, ix, iy, room.height_m)) {
          return false;
        }
      }
    }
  }
  return true;
}

Status validate(const MineWorldConfig& c) {
  auto bad = [](const char* field, double v, const char* want) {
    return make_error(std::string("mine world: ") + field + " = " + std::to_string(v) +
                      " is out of range (" + want + ")");
  };
  if (!(c.total_length_m == 0.0 || (c.total_length_m >= 50.0 && c.total_length_m <= 5000.0)))
    return bad("total_length_m", c.total_length_m, "0 or 50..5000");
  if (!(c.resolution_m >= 0.01 && c.resolution_m <= 0.5))
    return bad("resolution_m", c.resolution_m, "0.01..0.5");
  if (!(c.min_width_m >= 0.3 && c.min_width_m <= 10.0))
    return bad("min_width_m", c.min_width_m, "0.3..10");
  if (!(c.max_width_m >= c.min_width_m && c.max_width_m <= 10.0))
    return bad("max_width_m", c.max_width_m, "min_width_m..10");
  if (!(c.min_height_m >= 0.5 && c.min_height_m <= 10.0))
    return bad("min_height_m", c.min_height_m, "0.5..10");
  if (!(c.max_height_m >= c.min_height_m && c.max_height_m <= 10.0))
    return bad("max_height_m", c.max_height_m, "min_height_m..10");
  if (!(c.flight_height_m > 0.0 && c.flight_height_m <= 10.0))
    return bad("flight_height_m", c.flight_height_m, "(0, 10]");
  if (!(c.jitter_m >= 0.0 && c.jitter_m <= 5.0)) return bad("jitter_m", c.jitter_m, "0..5");
  return {};
}

}  // namespace

Expected<MineWorld> build_mine_world(const MineWorldConfig& config) {
  if (Status s = validate(config); !s) return s.error();
  SplitMix64 rng((config.seed * 2654435761ULL + static_cast<uint64_t>(config.kind)) ^ 0x9E3779B97F4A7C15ULL);
  Layout layout = config.kind == MineKind::kSmall ? small_layout(rng, config)
                                                  : subt_layout(rng, config);
  double total = 0.0;
  for (const Tunnel& t : layout.tunnels) total += polyline_length(t.centreline_m);
  const double target = config.total_length_m > 0.0 ? config.total_length_m
                        : config.kind == MineKind::kSubt ? 800.0 : 110.0;
  if (target > 0.0) {
    scale_layout(layout, target / total);
    total = 0.0;
    for (const Tunnel& t : layout.tunnels) total += polyline_length(t.centreline_m);
  }
  find_bends(layout);

  // Bounding box of every carved shape, plus a rock margin; origin on a whole metre so
  // that frames at 0.1 m and 0.05 m align with the ground-truth cells.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18);
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-1e18);
  for (const Tunnel& t : layout.tunnels)
    for (const auto& p : t.centreline_m) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  for (const Room& r : layout.rooms) {
    const double reach = std::hypot(r.half_length_m, r.half_width_m);
    lo = lo.cwiseMin(r.centre_m - Eigen::Vector2d::Constant(reach));
    hi = hi.cwiseMax(r.centre_m + Eigen::Vector2d::Constant(reach));
  }
  const double pad = 0.5 * config.max_width_m + kMarginM;
  const Eigen::Vector2d origin((lo.array() - pad).floor().matrix());
  const Eigen::Vector2d extent = hi + Eigen::Vector2d::Constant(pad) - origin;
  const auto nx = static_cast<int32_t>(std::ceil(extent.x() / config.resolution_m));
  const auto ny = static_cast<int32_t>(std::ceil(extent.y() / config.resolution_m));
  Expected<World> world = World::create(origin, nx, ny, config.resolution_m);
  if (!world) return world.error();
  if (!carve_layout(*world, layout)) {
    return make_error("mine world: more than 255 distinct tunnel heights; use fewer tunnels");
  }

  MineWorld out{std::move(*world), {}, {}, {}, total, 0.0};
  out.tunnels = layout.tunnels;
  out.features = layout.features;
  // Route: the main tunnel's centreline. Each vertex flies at flight_height_m, lowered to
  // half the lowest adjacent segment so that the linear interpolation stays in the band.
  const Tunnel& main = out.tunnels.front();
  for (std::size_t i = 0; i < main.centreline_m.size(); ++i) {
    double h = 1e9;
    if (i > 0) h = std::min(h, main.height_m[i - 1]);
    if (i + 1 < main.centreline_m.size()) h = std::min(h, main.height_m[i]);
    const double z = std::min(config.flight_height_m, 0.5 * h);
    out.route_m.emplace_back(main.centreline_m[i].x(), main.centreline_m[i].y(), z);
  }
  out.route_length_m = polyline_length(main.centreline_m);
  Pose start;
  start.position_m = out.route_m.front();
  const Eigen::Vector3d d0 = out.route_m[1] - out.route_m[0];
  start.yaw_rad = std::atan2(d0.y(), d0.x());
  out.world.set_start(start);
  return out;
}

}  // namespace adit::sim
