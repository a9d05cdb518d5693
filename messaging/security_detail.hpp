#pragma once
// OpenSSL helpers shared by security.cpp (checks) and pki.cpp (generation). Internal to messaging/.

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <memory>
#include <string>
#include <string_view>

#include "messaging/security.hpp"

namespace formsim::messaging::security_detail {

inline constexpr std::string_view kOrganization = "formsim";
inline constexpr const char* kCaCertFile = "ca.cert.pem";
inline constexpr const char* kCaKeyFile = "ca/ca.key.pem";
inline constexpr const char* kGovernanceFile = "governance.p7s";
inline constexpr const char* kCertFile = "cert.pem";
inline constexpr const char* kKeyFile = "key.pem";
inline constexpr const char* kPermissionsFile = "permissions.p7s";

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
inline void bio_free(BIO* b) { BIO_free_all(b); }
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, bio_free>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using X509NamePtr = std::unique_ptr<X509_NAME, Deleter<X509_NAME, X509_NAME_free>>;
using X509StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using EvpKeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// The last OpenSSL error as text (and the queue cleared), or "unknown error".
inline std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

inline X509Ptr read_certificate(const std::string& path) {
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  if (!in) throw SecurityError(path + ": cannot be read");
  X509Ptr cert(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (!cert) throw SecurityError(path + ": not a PEM certificate (" + openssl_error() + ")");
  return cert;
}

inline EvpKeyPtr read_private_key(const std::string& path) {
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  if (!in) throw SecurityError(path + ": cannot be read");
  EvpKeyPtr key(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr));
  if (!key) throw SecurityError(path + ": not a PEM private key (" + openssl_error() + ")");
  return key;
}

// Subject "O=formsim, CN=<identity>" (in this order: its RFC 4514 string is "CN=<identity>,O=formsim").
inline X509NamePtr make_subject(std::string_view identity) {
  X509NamePtr name(X509_NAME_new());
  const std::string org(kOrganization);
  const std::string cn(identity);
  X509_NAME_add_entry_by_txt(name.get(), "O", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(org.c_str()), -1,
                             -1, 0);
  X509_NAME_add_entry_by_txt(name.get(), "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(cn.c_str()), -1,
                             -1, 0);
  return name;
}

// RFC 2253/4514 string of a certificate's subject ("CN=vehicle-2,O=formsim").
inline std::string subject_string(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

}  // namespace formsim::messaging::security_detail
