#include "tools/adit/security_option.h"

#include <cstdlib>

namespace adit::cli {

const char kSecurityUsage[] =
    "  --security DIR           DDS Security with the keystore DIR (adit keys init DIR; also\n"
    "                           ADIT_SECURITY=DIR): authenticated, access-controlled,\n"
    "                           encrypted; turns shared memory off (README \"Securing the vehicle\")\n"
    "  --identity NAME          --security: the keystore identity to load (default: the role's)\n";

Expected<bool> parse_security_option(ArgReader& args, SecurityOptions& o) {
  if (!args.is("--security") && !args.is("--identity")) return false;
  const bool security = args.is("--security");
  auto v = args.string_value();
  if (!v) return v.error();
  if (v->empty()) return make_error(std::string(security ? "--security" : "--identity") + ": empty value");
  (security ? o.keystore : o.identity) = *v;
  return true;
}

#ifdef ADIT_WITH_DDS
Expected<dds::SecurityConfig> resolve_security(const std::string& command, const SecurityOptions& o,
                                               const char* role, bool px4) {
  dds::SecurityConfig sc;
  sc.keystore = o.keystore;
  if (sc.keystore.empty()) {
    if (const char* env = std::getenv("ADIT_SECURITY"); env != nullptr) sc.keystore = env;
  }
  if (sc.keystore.empty()) {
    if (!o.identity.empty()) return make_error(command + ": --identity needs --security DIR (or ADIT_SECURITY)");
    return sc;
  }
  if (px4) {
    return make_error(command + ": --security and --px4 exclude each other: PX4's uXRCE-DDS agent cannot "
                      "authenticate (it has no DDS Security), so a secured participant would never hear it. "
                      "Fly PX4 without --security and keep the agent and adit on the vehicle's loopback: "
                      "adit's built-in DDS configuration uses lo only; start the agent with "
                      "CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces></General>' "
                      "(and the PX4 link over serial or 127.0.0.1), so nothing off the vehicle reaches "
                      "the open topics");
  }
  sc.identity = o.identity.empty() ? role : o.identity;
  Expected<dds::SecurityFiles> files = dds::check_security_files(sc);
  if (!files) return make_error(command + ": " + files.error().message);
  return sc;
}
#endif

}  // namespace adit::cli
