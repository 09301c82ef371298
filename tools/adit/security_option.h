#pragma once
// The DDS Security options shared by `adit run`, `adit vehicle`, `adit monitor` and
// `adit soak`: --security DIR (or ADIT_SECURITY=DIR) and --identity NAME.
#include <string>

#include "memory/expected.h"
#include "tools/adit/cli_args.h"

#ifdef ADIT_WITH_DDS
#include "platform/dds/security.h"
#endif

namespace adit::cli {

struct SecurityOptions {
  std::string keystore;  // --security DIR
  std::string identity;  // --identity NAME
};

// Usage lines for the two options.
extern const char kSecurityUsage[];

// When the current argument is --security or --identity: takes its value and returns
// true; false for any other argument; an Error for a missing value.
Expected<bool> parse_security_option(ArgReader& args, SecurityOptions& o);

#ifdef ADIT_WITH_DDS
// The participant's security: --security, else ADIT_SECURITY, else off; the identity is
// --identity or `role`. With security on, the identity's files are checked now (exit 2
// naming the file). `px4`: PX4's uXRCE-DDS agent cannot authenticate, so an Error.
Expected<dds::SecurityConfig> resolve_security(const std::string& command, const SecurityOptions& o,
                                               const char* role, bool px4 = false);
#endif

}  // namespace adit::cli
