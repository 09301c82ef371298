#pragma once
// DDS Security for a participant: which keystore identity it loads, the check of its
// files before the participant exists, and the participant QoS properties that hand them
// to Cyclone DDS's three plugins (authentication, access control, cryptography).
// A DomainConfig with a SecurityConfig whose keystore is set opens a secured participant
// or fails with an Error naming the file: there is never an open participant instead.
// Thread-safety: pure functions on their arguments (OpenSSL 3 is thread-safe).
#include <dds/dds.h>

#include <string>

#include "memory/expected.h"

namespace adit::dds {

// Per-identity files in DIR/enclaves/NAME (keystore.h).
constexpr const char kCertFile[] = "cert.pem";
constexpr const char kKeyFile[] = "key.pem";
constexpr const char kIdentityCaFile[] = "identity_ca.cert.pem";
constexpr const char kPermissionsCaFile[] = "permissions_ca.cert.pem";
constexpr const char kGovernanceFile[] = "governance.p7s";
constexpr const char kPermissionsFile[] = "permissions.p7s";

struct SecurityConfig {
  std::string keystore;  // empty: no security (an open participant)
  std::string identity;  // enclave name: planner, vehicle, monitor or one of `adit keys add`
  bool enabled() const noexcept { return !keystore.empty(); }
};

// Absolute paths of one identity's files.
struct SecurityFiles {
  std::string identity_ca, cert, key, permissions_ca, governance, permissions;
};

// Checks DIR/enclaves/NAME before Cyclone sees it, so that each fault names its file:
// every file is there and parses (PEM certificates, private key matching the certificate);
// the certificate is signed by the identity CA and it and both CAs are within their
// validity; governance.p7s and permissions.p7s are S/MIME signed by the permissions CA;
// the permissions grant the certificate's subject. now: seconds since the epoch (0: now).
Expected<SecurityFiles> check_security_files(const SecurityConfig& config, long long now = 0);

// Directory of libdds_security_{auth,ac,crypto}.so: ADIT_DDS_SECURITY_LIBDIR when set, the
// directory CMake found (Cyclone's imported targets), then Debian's multiarch paths
// (/usr/lib/<arch>-linux-gnu/libddsc0debian). An Error naming the paths tried.
Expected<std::string> security_plugin_dir();

// A participant QoS with the dds.sec.* properties (values file:/path). Caller frees it.
Expected<dds_qos_t*> security_qos(const SecurityFiles& files);

}  // namespace adit::dds
