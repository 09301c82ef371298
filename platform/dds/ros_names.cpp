#include "platform/dds/ros_names.h"

#include <cctype>

namespace adit::dds {

Expected<std::string> normalize_namespace(const std::string& ns) {
  std::size_t b = 0, e = ns.size();
  while (b < e && ns[b] == '/') ++b;
  while (e > b && ns[e - 1] == '/') --e;
  std::string out = ns.substr(b, e - b);
  if (out.size() > 200) return make_error("namespace '" + ns + "': longer than 200 characters");
  bool segment_start = true;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(out[i]);
    if (c == '/') {
      if (segment_start) return make_error("namespace '" + ns + "': empty segment ('//')");
      segment_start = true;
      continue;
    }
    if (!(std::isalnum(c) || c == '_') || c >= 0x80) {
      return make_error("namespace '" + ns + "': character '" + std::string(1, out[i]) +
                        "' is not allowed (ROS names: letters, digits, '_' and '/')");
    }
    if (segment_start && std::isdigit(c)) {
      return make_error("namespace '" + ns + "': a segment may not start with a digit");
    }
    segment_start = false;
  }
  return out;
}

std::string namespaced_topic(const std::string& ns, const char* leaf) {
  return ns.empty() ? std::string("rt/") + leaf : "rt/" + ns + "/" + leaf;
}

}  // namespace adit::dds
