#pragma once
// ROS 2 names on DDS (rmw_cyclonedds_cpp): a ROS topic /NS/leaf is the DDS topic
// "rt/NS/leaf". Every adit topic, the vehicle interface's and the telemetry's, lives under
// the planner's namespace, so that several vehicles share one domain without crosstalk.
#include <string>

#include "memory/expected.h"

namespace adit::dds {

// A ROS namespace as given on the command line ("drone1", "/fleet/drone1") normalised to
// "fleet/drone1" (no leading or trailing '/'); "" and "/" are the root. Errors name the
// character or rule broken (ROS 2 names: [A-Za-z0-9_], segments not starting with a digit,
// no empty segment, at most 200 characters).
Expected<std::string> normalize_namespace(const std::string& ns);

// "rt/" + ns + "/" + leaf, or "rt/" + leaf at the root (ns normalised).
std::string namespaced_topic(const std::string& ns, const char* leaf);

}  // namespace adit::dds
