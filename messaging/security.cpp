#include "messaging/security.hpp"

#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "messaging/security_detail.hpp"

namespace formsim::messaging {
namespace {

namespace fs = std::filesystem;
using namespace security_detail;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SecurityError(path + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string existing(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw SecurityError(p.string() + ": does not exist (make it with formsim pki init)");
  return fs::absolute(p, ec).lexically_normal().string();
}

// Text between <tag> and </tag>, or empty.
std::string element(const std::string& xml, const std::string& tag) {
  const std::size_t a = xml.find("<" + tag + ">");
  const std::size_t b = xml.find("</" + tag + ">");
  if (a == std::string::npos || b == std::string::npos || b < a) return {};
  return xml.substr(a + tag.size() + 2, b - a - tag.size() - 2);
}

// "2026-12-16T19:00:00" (UTC) -> time_t; -1 if malformed.
std::time_t parse_xml_time(const std::string& s) {
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  return in.fail() ? -1 : timegm(&tm);
}

void check_certificate(const std::string& path, X509* cert, X509* ca) {
  X509StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    std::string why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY || err == X509_V_ERR_CERT_SIGNATURE_FAILURE)
      why = "not issued by the CA of this folder (ca.cert.pem): " + why;
    throw SecurityError(path + ": " + why);
  }
}

// Verifies the S/MIME signature of `path` against the CA and returns the signed document.
std::string verified_document(const std::string& path, X509* ca) {
  const std::string text = read_file(path);
  BioPtr in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content));
  BioPtr content_owner(content);
  if (!p7) throw SecurityError(path + ": not an S/MIME signed document (" + openssl_error() + ")");
  X509StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    throw SecurityError(path + ": signature does not verify against ca.cert.pem (tampered, or signed by another CA: " +
                        openssl_error() + ")");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void check_permissions(const std::string& path, const std::string& xml, const std::string& identity) {
  const std::string subject = element(xml, "subject_name");
  if (subject != identity_subject(identity))
    throw SecurityError(path + ": grants '" + subject + "', not this identity (" + identity_subject(identity) + ")");
  const std::time_t now = std::time(nullptr);
  const std::time_t not_before = parse_xml_time(element(xml, "not_before"));
  const std::time_t not_after = parse_xml_time(element(xml, "not_after"));
  if (not_before < 0 || not_after < 0) throw SecurityError(path + ": validity dates missing or malformed");
  if (now < not_before) throw SecurityError(path + ": not valid before " + element(xml, "not_before"));
  if (now > not_after) throw SecurityError(path + ": expired on " + element(xml, "not_after"));
}

}  // namespace

SecurityFiles load_security_files(const std::string& dir, const std::string& identity) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw SecurityError(dir + ": is not a folder (make it with formsim pki init)");
  const fs::path d(dir);
  SecurityFiles f;
  f.identity = identity;
  f.identity_ca = f.permissions_ca = existing(d / kCaCertFile);
  f.governance = existing(d / kGovernanceFile);
  f.identity_certificate = existing(d / identity / kCertFile);
  f.private_key = existing(d / identity / kKeyFile);
  f.permissions = existing(d / identity / kPermissionsFile);

  X509Ptr ca = read_certificate(f.identity_ca);
  X509Ptr cert = read_certificate(f.identity_certificate);
  check_certificate(f.identity_certificate, cert.get(), ca.get());
  if (subject_string(cert.get()) != identity_subject(identity))
    throw SecurityError(f.identity_certificate + ": subject is '" + subject_string(cert.get()) + "', not '" +
                        identity_subject(identity) + "'");
  EvpKeyPtr key = read_private_key(f.private_key);
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    throw SecurityError(f.private_key + ": does not belong to " + f.identity_certificate);
  verified_document(f.governance, ca.get());
  check_permissions(f.permissions, verified_document(f.permissions, ca.get()), identity);
  return f;
}

std::string identity_subject(std::string_view identity) {
  return "CN=" + std::string(identity) + "," + std::string("O=") + std::string(kOrganization);
}

GuidHead identity_guid_head(std::string_view identity) {
  static std::mutex mutex;
  static std::map<std::string, GuidHead, std::less<>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(identity); it != cache.end()) return it->second;
  X509NamePtr name = make_subject(identity);
  unsigned char* der = nullptr;
  const int len = i2d_X509_NAME(name.get(), &der);
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int md_len = 0;
  EVP_Digest(der, static_cast<std::size_t>(len), md.data(), &md_len, EVP_sha256(), nullptr);
  OPENSSL_free(der);
  GuidHead head{};
  head[0] = static_cast<std::uint8_t>(0x80 | (md[0] >> 1));  // section 9.3.3: first bit 1, then 47 hash bits
  for (std::size_t i = 1; i < head.size(); ++i) head[i] = static_cast<std::uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return cache.emplace(std::string(identity), head).first->second;
}

bool writer_may_speak_as(const GuidHead& writer, std::string_view source) {
  if (writer == identity_guid_head(source)) return true;
  return source == kCoordinatorIdentity && writer == identity_guid_head(kStandbyCoordinatorIdentity);
}

}  // namespace formsim::messaging
