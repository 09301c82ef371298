#pragma once
// The DDS Security keystore adit makes (`adit keys init|add`), laid out like SROS2's:
//   DIR/public/identity_ca.cert.pem, permissions_ca.cert.pem     the two CAs' certificates
//   DIR/private/identity_ca.key.pem, permissions_ca.key.pem      their keys (mode 0600)
//   DIR/enclaves/governance.xml, governance.p7s                  one governance for all
//   DIR/enclaves/NAME/cert.pem, key.pem                          the identity (CN=NAME,O=adit)
//   DIR/enclaves/NAME/identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s,
//                     permissions.xml, permissions.p7s           what a participant loads
// Domains 0..230 (Cyclone's access control refuses ids above 230). Keys are ECDSA P-256, certificates SHA-256 signed; governance and permissions are S/MIME
// (text, detached) signed by the permissions CA, as Cyclone DDS's access control plugin
// reads them (SMIME_read_PKCS7 + PKCS7_verify with PKCS7_TEXT).
// Not thread-safe (files); errors name the file.
#include <string>
#include <vector>

#include "memory/expected.h"

namespace adit::dds {

struct IdentityGrant {
  std::string name;                    // enclave directory and certificate CN
  std::vector<std::string> publish;    // DDS topic names or fnmatch patterns (rt/*/adit/path)
  std::vector<std::string> subscribe;
};

// The grants of `adit keys init`: planner, vehicle, monitor (README "Securing the vehicle").
std::vector<IdentityGrant> default_grants();

// The governance document: authentication required, unauthenticated participants ignored,
// discovery/liveliness encrypted; vehicle topics (scan, odom, path, setpoint, status, map,
// PX4's fmu/*) data- and metadata-encrypted; telemetry (rt/**/adit/deadline_*, plan,
// stage_stats) signed; every topic under read and write access control.
std::string governance_xml();
std::string permissions_xml(const IdentityGrant& grant, const std::string& subject,
                            const std::string& not_before, const std::string& not_after);

// Creates DIR with both CAs, the governance and the default identities. DIR must not
// exist or be an empty directory; otherwise an error (the caller exits 2).
Status keystore_init(const std::string& dir, int valid_days);
// Adds an identity to an existing keystore; refuses an existing NAME.
Status keystore_add(const std::string& dir, const IdentityGrant& grant, int valid_days);

}  // namespace adit::dds
