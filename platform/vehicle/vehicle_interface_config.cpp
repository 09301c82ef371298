#include "platform/vehicle/vehicle_interface_config.h"

#include <cmath>

namespace adit::vehicle {
namespace {

Status bad(const char* field, double value, const char* range) {
  return make_error(std::string("vehicle config: ") + field + " = " + std::to_string(value) +
                    ": expected " + range);
}

bool frame_name_ok(const std::string& s) {
  if (s.empty() || s.size() > 255) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x21 || u > 0x7e) return false;
  }
  return true;
}

}  // namespace

Status VehicleInterfaceConfig::validate() const {
  for (const auto& [name, value] : {std::pair<const char*, const std::string&>{"vehicle.odom_frame", odom_frame},
                                    {"vehicle.base_frame", base_frame},
                                    {"vehicle.laser_frame", laser_frame}}) {
    if (!frame_name_ok(value)) {
      return make_error(std::string("vehicle config: ") + name + " = '" + value +
                        "': expected 1..255 printable ASCII characters without spaces");
    }
  }
  for (double v : laser_offset_m) {
    if (!(std::isfinite(v) && std::abs(v) <= 10.0)) return bad("vehicle.laser_offset_m", v, "[-10, 10] each");
  }
  if (!(std::isfinite(laser_yaw_rad) && std::abs(laser_yaw_rad) <= 7.0)) return bad("vehicle.laser_yaw_rad", laser_yaw_rad, "[-7, 7]");
  if (!(odom_timeout_s > 0.0 && odom_timeout_s <= 60.0)) return bad("vehicle.odom_timeout_s", odom_timeout_s, "(0, 60]");
  if (!(scan_timeout_s > 0.0 && scan_timeout_s <= 60.0)) return bad("vehicle.scan_timeout_s", scan_timeout_s, "(0, 60]");
  if (!(max_future_s >= 0.0 && max_future_s <= 3600.0)) return bad("vehicle.max_future_s", max_future_s, "[0, 3600]");
  if (!(band_half_height_m > 0.0 && band_half_height_m <= 100.0)) return bad("vehicle.band_half_height_m", band_half_height_m, "(0, 100]");
  if (!(lookahead_m > 0.0 && lookahead_m <= 10.0)) return bad("setpoint.lookahead_m", lookahead_m, "(0, 10]");
  if (!(setpoint_rate_hz >= 2.0 && setpoint_rate_hz <= 1000.0)) return bad("setpoint.rate_hz", setpoint_rate_hz, "[2, 1000] (PX4 needs >= 2 Hz)");
  if (!(map_rate_hz > 0.0 && map_rate_hz <= 10.0)) return bad("vehicle.map_rate_hz", map_rate_hz, "(0, 10]");
  if (map_max_cells < 1024 || map_max_cells > (1u << 26)) return bad("vehicle.map_max_cells", map_max_cells, "1024..67108864");
  if (!(max_speed_mps > 0.0 && max_speed_mps <= 50.0)) return bad("setpoint.max_speed_mps", max_speed_mps, "(0, 50]");
  return {};
}

}  // namespace adit::vehicle
