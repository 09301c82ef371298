#include "platform/dds/keystore.h"

#include <openssl/bio.h>
#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <system_error>

#include "platform/dds/openssl_handles.h"
#include "platform/dds/security.h"

namespace adit::dds {
namespace {

// The topics, as DDS names; each with and without a ROS namespace (rt/NS/...).
void both(std::vector<std::string>& out, const char* leaf) {
  out.push_back(std::string("rt/") + leaf);
  out.push_back(std::string("rt/*/") + leaf);
}
constexpr const char* kVehicleIn[] = {"scan", "odom", "fmu/out/vehicle_odometry"};
constexpr const char* kVehicleOut[] = {"adit/path", "adit/setpoint", "adit/status", "adit/map",
                                       "fmu/in/*"};
constexpr const char* kTelemetry[] = {"adit/deadline_stats", "adit/deadline_miss", "adit/plan",
                                      "adit/stage_stats"};

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string topic_list(const std::vector<std::string>& topics) {
  std::string out;
  for (const std::string& t : topics) out += "          <topic>" + xml_escape(t) + "</topic>\n";
  return out;
}

bool exists(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0;
}

Status make_dir(const std::string& path, mode_t mode) {
  if (::mkdir(path.c_str(), mode) != 0 && errno != EEXIST) {
    return make_error(path + ": cannot create directory: " + std::strerror(errno));
  }
  return {};
}

Status write_file(const std::string& path, const std::string& text, mode_t mode) {
  if (exists(path)) return make_error(path + ": exists, refusing to overwrite it");
  // Created with its final mode (a private key is never readable by others, not even briefly).
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) return make_error(path + ": cannot create: " + std::strerror(errno));
  ::fchmod(fd, mode);  // the umask may have taken bits that the mode wants (0644)
  std::FILE* f = ::fdopen(fd, "w");
  if (f == nullptr) {
    ::close(fd);
    return make_error(path + ": cannot create: " + std::strerror(errno));
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) return make_error(path + ": write failed: " + std::strerror(errno));
  return {};
}

Expected<std::string> read_text(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return make_error(path + ": cannot open: " + std::strerror(errno));
  std::string text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return text;
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

Expected<KeyPtr> new_key() {
  KeyPtr key(EVP_EC_gen("P-256"));
  if (!key) return make_error("EC P-256 key generation failed: " + openssl_error());
  return key;
}

// A certificate for `subject` (CN, O=adit) with `key`, signed by issuer/issuer_key (self
// when null). valid_days from now; a CA gets basicConstraints CA:TRUE and keyCertSign.
Expected<CertPtr> new_cert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                           int valid_days, bool ca) {
  CertPtr cert(X509_new());
  if (!cert) return make_error("X509_new failed: " + openssl_error());
  X509_set_version(cert.get(), 2);
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof serial) != 1) return make_error("RAND_bytes failed: " + openssl_error());
  serial[0] &= 0x7f;  // positive
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -60);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(valid_days) * 86400L);
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>("adit"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(cn.c_str()), -1,
                             -1, 0);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer != nullptr ? issuer : cert.get(), cert.get(), nullptr, nullptr, 0);
  const std::pair<int, const char*> exts[] = {
      {NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE"},
      {NID_key_usage, ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature,keyAgreement"},
      {NID_subject_key_identifier, "hash"},
  };
  for (const auto& [nid, value] : exts) {
    X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
    if (ext == nullptr) return make_error(std::string("certificate extension ") + value + ": " + openssl_error());
    X509_add_ext(cert.get(), ext, -1);
    X509_EXTENSION_free(ext);
  }
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) == 0) {
    return make_error("certificate signing failed: " + openssl_error());
  }
  return cert;
}

std::string pem_of(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(bio.get(), cert);
  return bio_text(bio.get());
}

std::string pem_of(EVP_PKEY* key) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return bio_text(bio.get());
}

// S/MIME (text, detached, PEM) signature of `document` by the permissions CA.
Expected<std::string> smime_sign(const std::string& document, X509* cert, EVP_PKEY* key) {
  BioPtr in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  Pkcs7Ptr p7(PKCS7_sign(cert, key, nullptr, in.get(), PKCS7_DETACHED | PKCS7_TEXT));
  if (!p7) return make_error("S/MIME signing failed: " + openssl_error());
  BioPtr again(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  BioPtr out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), PKCS7_DETACHED | PKCS7_TEXT) != 1) {
    return make_error("S/MIME output failed: " + openssl_error());
  }
  return bio_text(out.get());
}

Expected<CertPtr> load_cert(const std::string& path) {
  auto text = read_text(path);
  if (!text) return text.error();
  BioPtr bio(BIO_new_mem_buf(text->data(), static_cast<int>(text->size())));
  CertPtr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return make_error(path + ": not a PEM certificate: " + openssl_error());
  return cert;
}

Expected<KeyPtr> load_key(const std::string& path) {
  auto text = read_text(path);
  if (!text) return text.error();
  BioPtr bio(BIO_new_mem_buf(text->data(), static_cast<int>(text->size())));
  KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) return make_error(path + ": not a PEM private key: " + openssl_error());
  return key;
}

std::string iso_utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

Status check_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return make_error("identity name '" + name + "': 1 to 64 characters");
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
      return make_error("identity name '" + name + "': only letters, digits, '_' and '-'");
    }
  }
  return {};
}

Status add_identity(const std::string& dir, const IdentityGrant& grant, X509* id_ca, EVP_PKEY* id_ca_key,
                    X509* perm_ca, EVP_PKEY* perm_ca_key, int valid_days) {
  if (Status ok = check_name(grant.name); !ok) return ok;
  const std::string enclave = dir + "/enclaves/" + grant.name;
  if (exists(enclave)) return make_error(enclave + ": identity '" + grant.name + "' exists, refusing to overwrite it");
  auto key = new_key();
  if (!key) return key.error();
  auto cert = new_cert(grant.name, key->get(), id_ca, id_ca_key, valid_days, false);
  if (!cert) return cert.error();
  const std::time_t now = std::time(nullptr);
  const std::string permissions =
      permissions_xml(grant, "CN=" + grant.name + ",O=adit", iso_utc(now - 60),
                      iso_utc(now + static_cast<std::time_t>(valid_days) * 86400));
  auto signed_permissions = smime_sign(permissions, perm_ca, perm_ca_key);
  if (!signed_permissions) return signed_permissions.error();
  auto governance = read_text(dir + "/enclaves/governance.p7s");
  if (!governance) return governance.error();
  if (Status ok = make_dir(enclave, 0755); !ok) return ok;
  const std::pair<const char*, std::string> files[] = {
      {kCertFile, pem_of(cert->get())},
      {kIdentityCaFile, pem_of(id_ca)},
      {kPermissionsCaFile, pem_of(perm_ca)},
      {kGovernanceFile, *governance},
      {"permissions.xml", permissions},
      {kPermissionsFile, *signed_permissions},
  };
  if (Status ok = write_file(enclave + "/" + kKeyFile, pem_of(key->get()), 0600); !ok) return ok;
  for (const auto& [file, text] : files) {
    if (Status ok = write_file(enclave + "/" + file, text, 0644); !ok) return ok;
  }
  return {};
}

}  // namespace

std::vector<IdentityGrant> default_grants() {
  IdentityGrant planner{"planner", {}, {}}, vehicle{"vehicle", {}, {}}, monitor{"monitor", {}, {}};
  for (const char* t : kVehicleIn) {
    both(planner.subscribe, t);
    both(vehicle.publish, t);
  }
  for (const char* t : kVehicleOut) {
    both(planner.publish, t);
    both(vehicle.subscribe, t);
  }
  for (const char* t : kTelemetry) {
    both(planner.publish, t);
    both(monitor.subscribe, t);
  }
  return {planner, vehicle, monitor};
}

std::string governance_xml() {
  const auto rule = [](const std::string& expr, const char* protection) {
    return "        <topic_rule>\n"
           "          <topic_expression>" + expr + "</topic_expression>\n"
           "          <enable_discovery_protection>true</enable_discovery_protection>\n"
           "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
           "          <enable_read_access_control>true</enable_read_access_control>\n"
           "          <enable_write_access_control>true</enable_write_access_control>\n"
           "          <metadata_protection_kind>" + protection + "</metadata_protection_kind>\n"
           "          <data_protection_kind>" + protection + "</data_protection_kind>\n"
           "        </topic_rule>\n";
  };
  std::string rules;
  // Telemetry first: the first matching rule wins, and rt/*/adit/* must not catch it.
  for (const char* t : kTelemetry) {
    rules += rule(std::string("rt/") + t, "SIGN");
    rules += rule(std::string("rt/*/") + t, "SIGN");
  }
  // Everything else (the vehicle topics and any other): encrypted.
  rules += rule("*", "ENCRYPT");
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      <domains><id_range><min>0</min><max>230</max></id_range></domains>\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n" +
         rules +
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const IdentityGrant& grant, const std::string& subject,
                            const std::string& not_before, const std::string& not_after) {
  std::string rule = "      <allow_rule>\n"
                     "        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n";
  if (!grant.publish.empty()) rule += "        <publish><topics>\n" + topic_list(grant.publish) + "        </topics></publish>\n";
  if (!grant.subscribe.empty()) rule += "        <subscribe><topics>\n" + topic_list(grant.subscribe) + "        </topics></subscribe>\n";
  rule += "      </allow_rule>\n";
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" + xml_escape(grant.name) + "\">\n"
         "      <subject_name>" + xml_escape(subject) + "</subject_name>\n"
         "      <validity><not_before>" + not_before + "</not_before><not_after>" + not_after +
         "</not_after></validity>\n" +
         rule +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

namespace {

// Every file of a new keystore, written into `dir` (which must not exist yet).
Status build_keystore(const std::string& dir, int valid_days) {
  auto id_ca_key = new_key();
  if (!id_ca_key) return id_ca_key.error();
  auto perm_ca_key = new_key();
  if (!perm_ca_key) return perm_ca_key.error();
  auto id_ca = new_cert("adit identity CA", id_ca_key->get(), nullptr, nullptr, valid_days, true);
  if (!id_ca) return id_ca.error();
  auto perm_ca = new_cert("adit permissions CA", perm_ca_key->get(), nullptr, nullptr, valid_days, true);
  if (!perm_ca) return perm_ca.error();
  const std::string governance = governance_xml();
  auto signed_governance = smime_sign(governance, perm_ca->get(), perm_ca_key->get());
  if (!signed_governance) return signed_governance.error();
  for (const char* sub : {"", "/public", "/private", "/enclaves"}) {
    if (Status ok = make_dir(dir + sub, std::strcmp(sub, "/private") == 0 ? 0700 : 0755); !ok) return ok;
  }
  const std::pair<std::string, std::pair<std::string, mode_t>> files[] = {
      {"/private/identity_ca.key.pem", {pem_of(id_ca_key->get()), 0600}},
      {"/private/permissions_ca.key.pem", {pem_of(perm_ca_key->get()), 0600}},
      {"/public/identity_ca.cert.pem", {pem_of(id_ca->get()), 0644}},
      {"/public/permissions_ca.cert.pem", {pem_of(perm_ca->get()), 0644}},
      {"/enclaves/governance.xml", {governance, 0644}},
      {"/enclaves/governance.p7s", {*signed_governance, 0644}},
  };
  for (const auto& [file, content] : files) {
    if (Status ok = write_file(dir + file, content.first, content.second); !ok) return ok;
  }
  for (const IdentityGrant& grant : default_grants()) {
    if (Status ok = add_identity(dir, grant, id_ca->get(), id_ca_key->get(), perm_ca->get(), perm_ca_key->get(),
                                 valid_days);
        !ok) {
      return ok;
    }
  }
  return {};
}

}  // namespace

Status keystore_init(const std::string& dir, int valid_days) {
  if (exists(dir + "/enclaves") || exists(dir + "/private") || exists(dir + "/public")) {
    return make_error(dir + ": a keystore exists there, refusing to overwrite it");
  }
  if (exists(dir)) {
    struct stat st{};
    ::stat(dir.c_str(), &st);
    if (!S_ISDIR(st.st_mode)) return make_error(dir + ": exists and is not a directory");
  }
  // Built beside its place and renamed into it when complete: a failure (a full disk, a
  // signal) leaves no half keystore that the next init would refuse to overwrite.
  const std::string partial = dir + ".partial." + std::to_string(static_cast<long>(::getpid()));
  std::error_code ignored;
  std::filesystem::remove_all(partial, ignored);
  Status built = build_keystore(partial, valid_days);
  if (built && ::rename(partial.c_str(), dir.c_str()) != 0) {
    built = make_error(dir + ": cannot move the new keystore into place (" + std::strerror(errno) +
                       (errno == ENOTEMPTY || errno == EEXIST ? "; the directory must be empty or absent" : "") + ")");
  }
  if (!built) std::filesystem::remove_all(partial, ignored);
  return built;
}

Status keystore_add(const std::string& dir, const IdentityGrant& grant, int valid_days) {
  auto id_ca = load_cert(dir + "/public/identity_ca.cert.pem");
  if (!id_ca) return id_ca.error();
  auto perm_ca = load_cert(dir + "/public/permissions_ca.cert.pem");
  if (!perm_ca) return perm_ca.error();
  auto id_ca_key = load_key(dir + "/private/identity_ca.key.pem");
  if (!id_ca_key) return id_ca_key.error();
  auto perm_ca_key = load_key(dir + "/private/permissions_ca.key.pem");
  if (!perm_ca_key) return perm_ca_key.error();
  return add_identity(dir, grant, id_ca->get(), id_ca_key->get(), perm_ca->get(), perm_ca_key->get(), valid_days);
}

}  // namespace adit::dds
