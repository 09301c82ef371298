// adit keys: the DDS Security keystore (platform/dds/keystore.h).
//   adit keys init DIR       both CAs, the governance, identities planner, vehicle, monitor
//   adit keys add DIR NAME [--allow-publish TOPICS] [--allow-subscribe TOPICS]
#include <cstdio>
#include <cstring>
#include <string>

#include "tools/adit/commands.h"

#ifdef ADIT_WITH_DDS
#include "platform/dds/keystore.h"
#endif

namespace adit::cli {
namespace {

constexpr const char* kUsage =
    "usage: adit keys init DIR\n"
    "       adit keys add DIR NAME [--allow-publish TOPICS] [--allow-subscribe TOPICS]\n"
    "  A DDS Security keystore laid out like SROS2's: DIR/public (identity and permissions\n"
    "  CA certificates), DIR/private (their keys), DIR/enclaves/governance.p7s and one\n"
    "  DIR/enclaves/NAME per identity (cert.pem, key.pem, both CA certificates,\n"
    "  governance.p7s, permissions.xml, permissions.p7s).\n"
    "  init makes the identities planner (reads scan and odometry, writes path, setpoint,\n"
    "  status, map, PX4 in-topics and telemetry), vehicle (the reverse) and monitor (reads\n"
    "  telemetry only); it refuses a DIR that holds a keystore already.\n"
    "  add makes another identity NAME (refused if it exists), allowed the DDS topics given\n"
    "  (comma-separated, fnmatch patterns such as rt/*/adit/deadline_stats).\n"
    "  --valid-days N           certificate and permissions validity (default 3650)\n"
    "Exit codes: 0 done; 2 bad options, an existing keystore or identity, a file that\n"
    "could not be read or written (named).\n";

#ifdef ADIT_WITH_DDS
void split_topics(const std::string& list, std::vector<std::string>& out) {
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    if (comma > at) out.push_back(list.substr(at, comma - at));
    at = comma + 1;
  }
}
#endif

}  // namespace

int keys_main(int argc, char** argv) {
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::fputs(kUsage, stdout);
    return 0;
  }
#ifndef ADIT_WITH_DDS
  (void)argc;
  (void)argv;
  std::fputs("adit keys: this build has no DDS\n", stderr);
  return 2;
#else
  if (argc < 3) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string verb = argv[1];
  const std::string dir = argv[2];
  dds::IdentityGrant grant;
  int first_option = 3;
  if (verb == "add") {
    if (argc < 4 || argv[3][0] == '-') {
      std::fputs("adit keys add: needs DIR and NAME\n", stderr);
      return 2;
    }
    grant.name = argv[3];
    first_option = 4;
  } else if (verb != "init") {
    std::fprintf(stderr, "adit keys: unknown verb '%s' (init or add)\n", verb.c_str());
    return 2;
  }
  long valid_days = 3650;
  for (int i = first_option; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "adit keys %s: %s needs a value\n", verb.c_str(), a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--allow-publish" && verb == "add") {
      split_topics(v, grant.publish);
    } else if (a == "--allow-subscribe" && verb == "add") {
      split_topics(v, grant.subscribe);
    } else if (a == "--valid-days") {
      char* end = nullptr;
      valid_days = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || valid_days < 1 || valid_days > 36500) {
        std::fprintf(stderr, "adit keys %s: --valid-days '%s': expected 1..36500\n", verb.c_str(), v.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "adit keys %s: unknown option '%s' (try --help)\n", verb.c_str(), a.c_str());
      return 2;
    }
  }
  if (verb == "add" && grant.publish.empty() && grant.subscribe.empty()) {
    std::fputs("adit keys add: give --allow-publish and/or --allow-subscribe (an identity that may do nothing "
               "is of no use)\n", stderr);
    return 2;
  }
  const Status done = verb == "init" ? dds::keystore_init(dir, static_cast<int>(valid_days))
                                     : dds::keystore_add(dir, grant, static_cast<int>(valid_days));
  if (!done) {
    std::fprintf(stderr, "adit keys %s: %s\n", verb.c_str(), done.error().message.c_str());
    return 2;
  }
  if (verb == "init") {
    std::fprintf(stderr, "adit keys: keystore %s with identities planner, vehicle, monitor "
                         "(the CA keys are in %s/private: keep them off the vehicle)\n", dir.c_str(), dir.c_str());
  } else {
    std::fprintf(stderr, "adit keys: identity %s added to %s\n", grant.name.c_str(), dir.c_str());
  }
  return 0;
#endif
}

}  // namespace adit::cli
