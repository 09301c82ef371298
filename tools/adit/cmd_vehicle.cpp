// adit vehicle: the built-in simulator as its own process, playing the vehicle on DDS for
// a planner in another process (`adit run --source dds`), in wall-clock real time: physics
// every 10 ms on an absolute schedule, LaserScan at --scan-hz, odometry at 50 Hz (ROS, or
// PX4's with --px4), the setpoints flown with the same vehicle model as the in-process
// closed loop. It alone knows the ground truth: it counts collisions and the clearance,
// builds its own map from the scans it sent (the product's mapping stage, configured as
// the closed loop configures the pipeline's) to score the explored fraction, and writes
// the same summary keys as `adit run`'s closed loop.
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/json_io.h"
#include "tools/adit/cli_args.h"
#include "tools/adit/closed_loop.h"
#include "tools/adit/commands.h"
#include "tools/adit/world_names.h"
#include "tools/sim/closed_loop_sim.h"
#include "tools/sim/map_picture.h"
#include "tools/sim/sim_world.h"

#ifdef ADIT_WITH_DDS
#include "platform/dds/ros_names.h"
#include "platform/rt/clock.h"
#include "stages/mapping.h"
#include "tools/adit/sim_dds_malformed.h"
#include "tools/adit/sim_dds_vehicle.h"
#endif
#include "tools/adit/security_option.h"

namespace adit::cli {
namespace {

constexpr const char* kUsage =
    "usage: adit vehicle [options]\n"
    "  The built-in simulator as a vehicle on DDS, in real time, for a planner in another\n"
    "  process (adit run --source dds). Publishes rt/NS/scan (sensor_msgs/LaserScan) and\n"
    "  rt/NS/odom (nav_msgs/Odometry, 50 Hz), flies rt/NS/adit/setpoint\n"
    "  (geometry_msgs/PoseStamped), reads rt/NS/adit/status (adit/msg/PlannerStatus).\n"
    "  --world small|subt|office|forest|FILE   the world (default small)\n"
    "  --seed S                 world seed (default 1)\n"
    "  --namespace NS           ROS namespace of every topic (default: none)\n"
    "  --px4                    play PX4: odometry on rt/NS/fmu/out/vehicle_odometry (NED),\n"
    "                           fly rt/NS/fmu/in/trajectory_setpoint once\n"
    "                           rt/NS/fmu/in/offboard_control_mode has streamed >= 1 s\n"
    "  --scan-hz H              scans a second, 1..100 (default 10)\n"
    "  --max-time S             give up after S seconds of wall time (default 900)\n"
    "  --malformed RATE         also send RATE malformed samples a second (0..1000) on the\n"
    "                           scan and odometry topics, from a second participant, cycling\n"
    "                           through the planner's rejection reasons (from the first\n"
    "                           planner status on); counted by reason in the summary\n"
    "  --picture PATH.png       draw the trajectory over the vehicle's own map\n"
    "  --summary PATH           write the summary as JSON\n"
    "  --quiet                  no progress line\n"
    "%s"
    "  SIGINT/SIGTERM stop the vehicle: the summary of what was flown is written, with\n"
    "  \"interrupted\": true.\n"
    "Exit codes: 0 the planner's status said done and the vehicle hovers (or interrupted);\n"
    "1 --max-time reached (\"finished\": false); 2 bad options, world or output path, a DDS\n"
    "failure at start-up, or an output that could not be written.\n";

struct VehicleOptions {
  std::string world = "small";
  uint64_t seed = 1;
  std::string ns;
  bool px4 = false;
  double scan_hz = 10.0;
  double max_time_s = 900.0;
  double malformed_rate = 0.0;
  std::string picture_path;
  std::string summary_path;
  bool quiet = false;
  SecurityOptions security;  // identity vehicle by default
};

Expected<VehicleOptions> parse_options(int argc, char** argv) {
  VehicleOptions o;
  ArgReader args("adit vehicle", argc, argv);
  while (args.next()) {
    if (args.is("--help") || args.is("-h")) {
      std::printf(kUsage, kSecurityUsage);
      std::exit(0);
    } else if (auto sec = parse_security_option(args, o.security); !sec) {
      return sec.error();
    } else if (*sec) {
    } else if (args.is("--world")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.world = *v;
    } else if (args.is("--seed")) {
      auto v = args.uint_value(0, ~uint64_t{0} >> 1);
      if (!v) return v.error();
      o.seed = *v;
    } else if (args.is("--namespace")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.ns = *v;
    } else if (args.is("--px4")) {
      o.px4 = true;
    } else if (args.is("--scan-hz")) {
      auto v = args.double_value(1.0, 100.0);
      if (!v) return v.error();
      o.scan_hz = *v;
    } else if (args.is("--max-time")) {
      auto v = args.double_value(1.0, 1e6);
      if (!v) return v.error();
      o.max_time_s = *v;
    } else if (args.is("--malformed")) {
      auto v = args.double_value(0.0, 1000.0);
      if (!v) return v.error();
      o.malformed_rate = *v;
    } else if (args.is("--picture")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.picture_path = *v;
    } else if (args.is("--summary")) {
      auto v = args.string_value();
      if (!v) return v.error();
      o.summary_path = *v;
    } else if (args.is("--quiet")) {
      o.quiet = true;
    } else {
      return args.unknown();
    }
  }
  if (Status world = check_world(o.world); !world) return make_error("adit vehicle: " + world.error().message);
  return o;
}

#ifdef ADIT_WITH_DDS

double rounded(double v) { return std::round(v * 1000.0) / 1000.0; }

std::atomic<int> g_stop_signal{0};

void on_stop_signal(int signo) { g_stop_signal.store(signo); }

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}


double mono_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sleep_until_mono(double t_s) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(t_s));
  ts.tv_nsec = static_cast<long>((t_s - std::floor(t_s)) * 1e9);
  if (ts.tv_nsec >= 1000000000) {
    ts.tv_sec += 1;
    ts.tv_nsec -= 1000000000;
  }
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (g_stop_signal.load() != 0) return;
  }
}

// The vehicle's own map: the product's mapping stage with the map config the closed loop
// gives the pipeline (ClosedLoopDriver::configure_pipeline).
Expected<MappingStage> create_vehicle_map(const sim::ClosedLoopSim& sim) {
  const PipelineConfig pc = closed_loop_pipeline_config();
  OccupancyMapConfig mc = pc.map;
  mc.band_floor_m = sim.band_floor_m();
  mc.band_ceiling_m = sim.band_ceiling_m();
  mc.origin_m = sim.world().origin_m();
  mc.max_range_m = sim.scanner_max_range_m();
  mc.no_return_free_m = sim.scanner_max_range_m();
  mc.frame_resolution_m = pc.resolution_m;
  mc.frame_size_m = pc.local_map_size_m;
  return MappingStage::create(mc);
}

void print_progress(double t_s, const char* state, double distance_m, const SimDdsVehicleCounters& c,
                    uint64_t collisions, bool tty) {
  char line[240];
  std::snprintf(line, sizeof(line),
                "adit vehicle: %6.1f s  state %s  %.1f m flown  scans %llu  odometry %llu  setpoints %llu  "
                "statuses %llu  collisions %llu",
                t_s, state[0] != '\0' ? state : "-", distance_m,
                static_cast<unsigned long long>(c.scans_published),
                static_cast<unsigned long long>(c.odometry_published),
                static_cast<unsigned long long>(c.setpoints_received),
                static_cast<unsigned long long>(c.statuses_received),
                static_cast<unsigned long long>(collisions));
  if (tty) {
    std::fprintf(stderr, "\r%s\033[K", line);
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

int fail(const std::string& message) {
  std::fprintf(stderr, "adit vehicle: %s\n", message.c_str());
  return 2;
}

int run_vehicle(const VehicleOptions& o) {
  // First: a signal during the start-up (world, map, DDS) stops the vehicle before its
  // first step, with a summary, instead of being lost.
  install_signal_handlers();
  auto ns = dds::normalize_namespace(o.ns);
  if (!ns) return fail("--namespace: " + ns.error().message);
  auto security = resolve_security("adit vehicle", o.security, "vehicle", o.px4);
  if (!security) {
    std::fprintf(stderr, "%s\n", security.error().message.c_str());
    return 2;
  }
  for (const auto& [path, option] : {std::pair<const std::string&, const char*>{o.summary_path, "--summary"},
                                     {o.picture_path, "--picture"}}) {
    if (path.empty()) continue;
    if (Status ok = check_output_path(path, option); !ok) return fail(ok.error().message);
  }

  sim::ClosedLoopConfig loop;
  loop.world = sim::world_config_from_name(o.world, o.seed);
  // The planner is another process: explored_fraction counts the reach of adit's default
  // planner (as adit run does for its own), the airframe's beside it.
  loop.reach_radius_m = planner_reach_radius_m(closed_loop_pipeline_config());
  auto created = sim::ClosedLoopSim::create(loop);
  if (!created) return fail("world: " + created.error().message);
  sim::ClosedLoopSim& sim = *created;
  auto mapping = create_vehicle_map(sim);
  if (!mapping) return fail("map: " + mapping.error().message);
  Grid<uint8_t> occupancy(mapping->frame_shape());
  VoxelFrame frame{};

  SimDdsVehicleConfig dc;
  dc.ns = *ns;
  dc.px4 = o.px4;
  dc.range_max_m = sim.scanner_max_range_m();
  dc.scan_period_s = 1.0 / o.scan_hz;
  dc.domain.security = *security;
  auto link = SimDdsVehicle::open(dc);
  if (!link) return fail("DDS: " + link.error().message);
  SimDdsVehicle& dds_link = **link;
  std::unique_ptr<SimDdsMalformed> malformed;
  if (o.malformed_rate > 0.0) {
    SimDdsMalformedConfig mc;
    mc.ns = *ns;
    mc.px4 = o.px4;
    mc.rate_hz = o.malformed_rate;
    mc.range_min_m = dc.range_min_m;
    mc.range_max_m = dc.range_max_m;
    mc.security = *security;
    auto m = SimDdsMalformed::open(mc);
    if (!m) return fail("DDS (--malformed): " + m.error().message);
    malformed = std::move(*m);
  }

  // Everything the loop records, preallocated: the trajectory (one point a scan) and the
  // places where a contact began, for the picture.
  const auto scans_max = static_cast<std::size_t>(o.max_time_s * o.scan_hz) + 16;
  std::vector<Eigen::Vector2d> trajectory(o.picture_path.empty() ? 0 : scans_max);
  std::vector<Eigen::Vector2d> contacts(o.picture_path.empty() ? 0 : 1024);
  std::size_t trajectory_count = 0;
  std::size_t contacts_count = 0;
  LaserScan scan;
  Pose pose;
  VehicleInputs in;
  char last_state[16] = {};
  const Eigen::Vector3d start_m = sim.vehicle().state().position_m;
  {
    const Eigen::Vector3d here = start_m;
    sim.set_path(&here, 1);  // hover until the first setpoint
  }

  const bool tty = isatty(STDERR_FILENO) != 0;
  std::fprintf(stderr, "adit vehicle: world %s seed %llu, namespace '%s'%s, scans at %g Hz, %s\n",
               o.world.c_str(), static_cast<unsigned long long>(o.seed), ns->c_str(),
               o.px4 ? ", PX4" : "", o.scan_hz, dds_link.transport_description().c_str());

  // The vehicle waits on the ground for a planner: its clock starts once a planner's readers
  // are matched (and half a second more, for the planner to match back), so no scan is lost
  // to discovery and exploration_time_s is the planner's time. --max-time bounds the wait.
  {
    const double wait_start = mono_s();
    double next_note = wait_start + 5.0;
    while (!dds_link.planner_matched() && g_stop_signal.load() == 0) {
      const double now = mono_s();
      if (now - wait_start >= o.max_time_s) break;
      if (now >= next_note && !o.quiet) {
        std::fprintf(stderr, "adit vehicle: waiting for a planner (adit run --source dds%s%s) ...\n",
                     ns->empty() ? "" : " --namespace ", ns->c_str());
        next_note = now + 5.0;
      }
      sleep_until_mono(now + 0.01);
    }
    sleep_until_mono(mono_s() + 0.5);
  }

  constexpr double kPhysicsDtS = 0.01;
  constexpr double kOdometryPeriodS = 0.02;
  const double scan_period_s = 1.0 / o.scan_hz;
  const double t0 = mono_s();
  uint64_t ticks = 0;                   // physics steps done: simulated time = ticks * dt
  double next_odometry_s = 0.0;         // since t0
  double next_scan_s = 0.0;
  double next_progress_s = tty ? 1.0 : 10.0;
  double finish_s = -1.0;
  bool offboard_was_active = false;
  double prev_yaw = sim.vehicle().state().yaw_rad;
  double yaw_rate = 0.0;
  double t = 0.0;
  for (;;) {
    sleep_until_mono(t0 + static_cast<double>(ticks + 1) * kPhysicsDtS);
    if (g_stop_signal.load() != 0) break;
    t = mono_s() - t0;

    dds_link.poll(t0 + t, in);
    const SimDdsVehicleCounters& c = dds_link.counters();
    if (in.new_status) std::memcpy(last_state, in.state, sizeof(last_state));
    const Eigen::Vector3d here = sim.vehicle().state().position_m;
    if (in.new_setpoint) {
      // The same vehicle model flies from where it is to the setpoint; a setpoint equal to
      // the position (or a PX4 hold) is a hover.
      const Eigen::Vector3d path[2] = {here, in.hold ? here : in.setpoint_m};
      sim.set_path(path, 2);
    }
    if (o.px4 && offboard_was_active && !c.offboard_active) {
      sim.set_path(&here, 1);  // offboard stream lost: PX4 would leave offboard; hover
    }
    offboard_was_active = c.offboard_active;
    if (malformed != nullptr && c.statuses_received > 0) malformed->run_until(t, rt::real_now_ns());

    // Physics on the absolute 10 ms schedule (catching up steps missed on a loaded box).
    while (static_cast<double>(ticks + 1) * kPhysicsDtS <= t + 1e-9) {
      const uint64_t before = sim.scores().collisions;
      sim.step(kPhysicsDtS);
      ++ticks;
      const double yaw = sim.vehicle().state().yaw_rad;
      yaw_rate = std::remainder(yaw - prev_yaw, 2.0 * 3.14159265358979323846) / kPhysicsDtS;
      prev_yaw = yaw;
      if (sim.scores().collisions != before && contacts_count < contacts.size()) {
        contacts[contacts_count++] = sim.vehicle().state().position_m.head<2>();
      }
    }

    if (t >= next_odometry_s) {
      const sim::VehicleState& s = sim.vehicle().state();
      OdometryState od;
      od.position_m = s.position_m;
      od.velocity_mps = s.velocity_mps;
      od.yaw_rad = s.yaw_rad;
      od.yaw_rate_radps = yaw_rate;
      const int64_t stamp = rt::real_now_ns();
      dds_link.publish_odometry(od, stamp);
      if (malformed != nullptr) malformed->note_good_odometry(od, stamp);
      next_odometry_s += kOdometryPeriodS;
      if (next_odometry_s < t) next_odometry_s = t + kOdometryPeriodS;  // fell behind: no burst
    }
    if (t >= next_scan_s) {
      sim.sense(scan, pose);
      const int64_t stamp = rt::real_now_ns();
      dds_link.publish_scan(scan, stamp);
      if (malformed != nullptr) malformed->note_good_scan(scan, stamp);
      mapping->step(scan, pose, occupancy.view(), frame);
      if (trajectory_count < trajectory.size()) trajectory[trajectory_count++] = pose.position_m.head<2>();
      next_scan_s += scan_period_s;
      if (next_scan_s < t) next_scan_s = t + scan_period_s;
    }

    if (!o.quiet && t >= next_progress_s) {
      print_progress(t, last_state, sim.scores().distance_m, c, sim.scores().collisions, tty);
      next_progress_s += tty ? 1.0 : 10.0;
    }
    if (std::strcmp(last_state, "done") == 0 && sim.vehicle().state().velocity_mps.norm() < 0.1) {
      finish_s = t;
      break;
    }
    if (t >= o.max_time_s) break;
  }
  if (!o.quiet && tty) std::fputc('\n', stderr);

  const bool interrupted = g_stop_signal.load() != 0;
  const bool finished = finish_s >= 0.0;
  const sim::ClosedLoopScores& scores = sim.scores();
  const double time_s = finished ? finish_s : t;
  const double explored = sim.explored_fraction(mapping->map());
  const bool home = (sim.vehicle().state().position_m.head<2>() - start_m.head<2>()).norm() < 1.0;
  std::printf("\nexploration: %.1f s, %.1f m at %.2f m/s, explored %.1f%%, collisions %llu, "
              "min clearance %.2f m, returned home %s\n",
              time_s, scores.distance_m, time_s > 0.0 ? scores.distance_m / time_s : 0.0, 100.0 * explored,
              static_cast<unsigned long long>(scores.collisions), std::min(scores.min_clearance_m, 2.0),
              home ? "yes" : "no");
  std::fflush(stdout);

  const SimDdsVehicleCounters& c = dds_link.counters();
  Json summary{{"world", o.world},
               {"seed", o.seed},
               {"exploration_time_s", rounded(time_s)},
               {"distance_m", rounded(scores.distance_m)},
               {"avg_speed_mps", rounded(time_s > 0.0 ? scores.distance_m / time_s : 0.0)},
               {"collisions", scores.collisions},
               {"min_clearance_m", rounded(std::min(scores.min_clearance_m, 2.0))},
               {"explored_fraction", rounded(explored)},
               {"explored_fraction_vehicle_disc", rounded(sim.explored_fraction_vehicle_disc(mapping->map()))},
               {"reach_radius_m", rounded(sim.reach_radius_m())},
               {"returned_home", home},
               {"finished", finished},
               {"interrupted", interrupted},
               {"stop_signal", g_stop_signal.load()},
               {"namespace", *ns},
               {"px4_mode", o.px4},
               {"security", security->enabled() ? "on" : "off"},
               {"scan_hz", o.scan_hz},
               {"scans_published", c.scans_published},
               {"odometry_published", c.odometry_published},
               {"write_errors", c.write_errors},
               {"setpoints_received", c.setpoints_received},
               {"setpoints_rejected", c.setpoints_rejected},
               {"statuses_received", c.statuses_received},
               {"statuses_rejected", c.statuses_rejected},
               {"last_state", std::string(last_state)}};
  if (o.px4) {
    summary["px4"] = Json{{"offboard_samples", c.offboard_samples},
                          {"trajectory_setpoints", c.trajectory_setpoints},
                          {"offboard_before_first_setpoint", c.offboard_before_first_setpoint},
                          {"setpoint_z_negative", c.trajectory_setpoints > 0 && c.setpoint_z_negative}};
  }
  if (malformed != nullptr) {
    Json sent = Json::object();
    for (const auto& [reason, count] : malformed->sent_by_reason()) sent[reason] = count;
    summary["malformed_sent"] = sent;
    summary["malformed_sent_total"] = malformed->sent_total();
  }

  int code = interrupted ? 0 : finished ? 0 : 1;
  if (!o.picture_path.empty() && c.scans_published == 0) {
    std::fprintf(stderr, "adit vehicle: --picture: no scan was taken (stopped at start-up): no picture\n");
  } else if (!o.picture_path.empty()) {
    sim::PictureMarks marks;
    marks.trajectory_m.assign(trajectory.begin(), trajectory.begin() + static_cast<std::ptrdiff_t>(trajectory_count));
    marks.collisions_m.assign(contacts.begin(), contacts.begin() + static_cast<std::ptrdiff_t>(contacts_count));
    marks.start_m = start_m.head<2>();
    if (Status s = sim::write_map_picture(o.picture_path, mapping->map(), marks); !s) {
      std::fprintf(stderr, "adit vehicle: --picture: %s\n", s.error().message.c_str());
      code = 2;
    }
  }
  if (!o.summary_path.empty()) {
    if (Status written = write_file_atomic(o.summary_path, json_text(summary, 2) + "\n"); !written) {
      std::fprintf(stderr, "adit vehicle: --summary: %s\n", written.error().message.c_str());
      code = 2;
    }
  }
  return code;
}

#endif  // ADIT_WITH_DDS

}  // namespace

int vehicle_main(int argc, char** argv) {
  auto parsed = parse_options(argc, argv);
  if (!parsed) {
    std::fprintf(stderr, "%s\n", parsed.error().message.c_str());
    return 2;
  }
#ifdef ADIT_WITH_DDS
  return run_vehicle(*parsed);
#else
  std::fputs("adit vehicle: this build has no DDS (Cyclone DDS not found at configure time)\n", stderr);
  return 2;
#endif
}

}  // namespace adit::cli
