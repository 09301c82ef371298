#include "platform/dds/security.h"

#include <dds/security/dds_security_api_defs.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <vector>

#include "platform/dds/openssl_handles.h"

namespace adit::dds {
namespace {

Expected<std::string> read_file(const std::string& path, const char* what) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    return make_error("--security: " + path + " (" + what + "): " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) return make_error("--security: " + path + " (" + what + "): not a regular file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return make_error("--security: " + path + " (" + what + "): " + std::strerror(errno));
  std::string text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  if (text.empty()) return make_error("--security: " + path + " (" + what + "): empty");
  return text;
}

Expected<CertPtr> load_cert(const std::string& path, const char* what) {
  auto text = read_file(path, what);
  if (!text) return text.error();
  BioPtr bio(BIO_new_mem_buf(text->data(), static_cast<int>(text->size())));
  CertPtr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return make_error("--security: " + path + " (" + what + "): not a PEM certificate: " + openssl_error());
  return cert;
}

// Within notBefore..notAfter at `now`.
Status check_dates(X509* cert, const std::string& path, const char* what, std::time_t now) {
  if (X509_cmp_time(X509_get0_notAfter(cert), &now) <= 0) {
    return make_error("--security: " + path + " (" + what + "): expired");
  }
  if (X509_cmp_time(X509_get0_notBefore(cert), &now) >= 0) {
    return make_error("--security: " + path + " (" + what + "): not valid yet");
  }
  return {};
}

std::string subject_of(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// The document signed in an S/MIME file, when the signer is `ca` (as Cyclone checks it).
Expected<std::string> verify_smime(const std::string& path, const char* what, X509* ca,
                                   const std::string& ca_path) {
  auto text = read_file(path, what);
  if (!text) return text.error();
  BioPtr in(BIO_new_mem_buf(text->data(), static_cast<int>(text->size())));
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content));
  BioPtr content_owner(content);
  if (!p7) return make_error("--security: " + path + " (" + what + "): not an S/MIME signed document: " + openssl_error());
  if (content == nullptr) return make_error("--security: " + path + " (" + what + "): no signed content");
  STACK_OF(X509)* signers = sk_X509_new_null();
  sk_X509_push(signers, ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7.get(), signers, nullptr, content, out.get(),
                              PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN);
  sk_X509_free(signers);
  if (ok != 1) {
    return make_error("--security: " + path + " (" + what + "): not signed by the permissions CA " + ca_path +
                      ": " + openssl_error());
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

bool is_dir(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

Expected<SecurityFiles> check_security_files(const SecurityConfig& config, long long now_s) {
  const std::time_t now = now_s > 0 ? static_cast<std::time_t>(now_s) : std::time(nullptr);
  if (!is_dir(config.keystore)) {
    return make_error("--security " + config.keystore + ": no such directory (make one with `adit keys init " +
                      config.keystore + "`)");
  }
  const std::string enclave = config.keystore + "/enclaves/" + config.identity;
  if (config.identity.empty() || config.identity.find('/') != std::string::npos || !is_dir(enclave)) {
    return make_error("--security: " + enclave + ": no identity '" + config.identity +
                      "' in the keystore (adit keys add " + config.keystore + " " + config.identity + ")");
  }
  char* real = ::realpath(enclave.c_str(), nullptr);
  const std::string base = real != nullptr ? std::string(real) : enclave;
  std::free(real);
  SecurityFiles f{base + "/" + kIdentityCaFile, base + "/" + kCertFile,       base + "/" + kKeyFile,
                  base + "/" + kPermissionsCaFile, base + "/" + kGovernanceFile, base + "/" + kPermissionsFile};

  auto id_ca = load_cert(f.identity_ca, "identity CA");
  if (!id_ca) return id_ca.error();
  if (Status ok = check_dates(id_ca->get(), f.identity_ca, "identity CA", now); !ok) return ok.error();
  auto perm_ca = load_cert(f.permissions_ca, "permissions CA");
  if (!perm_ca) return perm_ca.error();
  if (Status ok = check_dates(perm_ca->get(), f.permissions_ca, "permissions CA", now); !ok) return ok.error();
  auto cert = load_cert(f.cert, "identity certificate");
  if (!cert) return cert.error();
  if (Status ok = check_dates(cert->get(), f.cert, "identity certificate", now); !ok) return ok.error();

  // Signed by the identity CA (at `now`).
  {
    StorePtr store(X509_STORE_new());
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    X509_STORE_add_cert(store.get(), id_ca->get());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert->get(), nullptr);
    X509_STORE_CTX_set_time(ctx.get(), 0, now);
    if (X509_verify_cert(ctx.get()) != 1) {
      return make_error("--security: " + f.cert + " (identity certificate): not signed by the identity CA " +
                        f.identity_ca + ": " +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
    }
  }
  {
    auto text = read_file(f.key, "private key");
    if (!text) return text.error();
    BioPtr bio(BIO_new_mem_buf(text->data(), static_cast<int>(text->size())));
    KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) return make_error("--security: " + f.key + " (private key): not a PEM private key: " + openssl_error());
    if (X509_check_private_key(cert->get(), key.get()) != 1) {
      ERR_clear_error();
      return make_error("--security: " + f.key + " (private key): does not match " + f.cert);
    }
  }
  auto governance = verify_smime(f.governance, "governance", perm_ca->get(), f.permissions_ca);
  if (!governance) return governance.error();
  auto permissions = verify_smime(f.permissions, "permissions", perm_ca->get(), f.permissions_ca);
  if (!permissions) return permissions.error();
  // Each attribute of the certificate's subject must be in a grant's subject_name, as
  // Cyclone's access control compares them (ac_check_subjects_are_equal).
  const std::string subject = subject_of(cert->get());
  std::size_t at = 0;
  while (at <= subject.size()) {
    const std::size_t comma = std::min(subject.find(',', at), subject.size());
    const std::string attr = subject.substr(at, comma - at);
    if (!attr.empty() && permissions->find(attr) == std::string::npos) {
      return make_error("--security: " + f.permissions + " (permissions): grants nothing to '" + subject +
                        "', the subject of " + f.cert);
    }
    at = comma + 1;
  }
  return f;
}

Expected<std::string> security_plugin_dir() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("ADIT_DDS_SECURITY_LIBDIR"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
#ifdef ADIT_DDS_SECURITY_BUILD_LIBDIR
  candidates.emplace_back(ADIT_DDS_SECURITY_BUILD_LIBDIR);
#endif
  candidates.emplace_back("/usr/lib/x86_64-linux-gnu/libddsc0debian");
  candidates.emplace_back("/usr/lib/aarch64-linux-gnu/libddsc0debian");
  std::string tried;
  for (const std::string& dir : candidates) {
    bool all = true;
    for (const char* lib : {"auth", "ac", "crypto"}) {
      struct stat st{};
      all = all && ::stat((dir + "/libdds_security_" + lib + ".so").c_str(), &st) == 0;
    }
    if (all) return dir;
    tried += (tried.empty() ? "" : ", ") + dir;
  }
  return make_error("--security: Cyclone DDS's security plugins (libdds_security_{auth,ac,crypto}.so) are not in " +
                    tried + " (Debian: apt-get install libddsc0debian; elsewhere set ADIT_DDS_SECURITY_LIBDIR)");
}

Expected<dds_qos_t*> security_qos(const SecurityFiles& files) {
  auto dir = security_plugin_dir();
  if (!dir) return dir.error();
  dds_qos_t* qos = dds_create_qos();
  const auto file = [](const std::string& path) { return "file:" + path; };
  const std::pair<const char*, std::string> props[] = {
      {DDS_SEC_PROP_AUTH_LIBRARY_PATH, *dir + "/libdds_security_auth.so"},
      {DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication"},
      {DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, *dir + "/libdds_security_crypto.so"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_PATH, *dir + "/libdds_security_ac.so"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control"},
      {DDS_SEC_PROP_AUTH_IDENTITY_CA, file(files.identity_ca)},
      {DDS_SEC_PROP_AUTH_IDENTITY_CERT, file(files.cert)},
      {DDS_SEC_PROP_AUTH_PRIV_KEY, file(files.key)},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, file(files.permissions_ca)},
      {DDS_SEC_PROP_ACCESS_GOVERNANCE, file(files.governance)},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS, file(files.permissions)},
  };
  for (const auto& [name, value] : props) dds_qset_prop(qos, name, value.c_str());
  return qos;
}

}  // namespace adit::dds
