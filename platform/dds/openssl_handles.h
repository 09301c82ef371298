#pragma once
// OpenSSL objects owned by std::unique_ptr, and the text of OpenSSL's last error: what the
// keystore writer (keystore.cpp) and the keystore checker (security.cpp) both hold.
// Thread-safety: OpenSSL's error queue is per thread; openssl_error() reads the caller's.
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <memory>
#include <string>

namespace adit::dds {

struct OpensslFree {
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
};
using KeyPtr = std::unique_ptr<EVP_PKEY, OpensslFree>;
using CertPtr = std::unique_ptr<X509, OpensslFree>;
using BioPtr = std::unique_ptr<BIO, OpensslFree>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, OpensslFree>;
using StorePtr = std::unique_ptr<X509_STORE, OpensslFree>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, OpensslFree>;

// The oldest error on this thread's OpenSSL error queue as text (the queue is cleared).
inline std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown OpenSSL error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

}  // namespace adit::dds
