#include "messaging/pki.hpp"

#include <openssl/ec.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "messaging/security.hpp"
#include "messaging/security_detail.hpp"
#include "messaging/topics.hpp"

namespace formsim::messaging {
namespace {

namespace fs = std::filesystem;
using namespace security_detail;

constexpr std::time_t kDay = 86400;

void write_text(const fs::path& path, const std::string& text, bool secret, PkiReport* report) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  // A key is created 0600 before anything is written into it.
  const mode_t old_mask = ::umask(secret ? 077 : 022);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  ::umask(old_mask);
  if (!out) throw SecurityError(path.string() + ": cannot be written");
  if (secret) fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, ec);
  if (report != nullptr) report->files.push_back(path.string());
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string pem_of(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(out.get(), cert);
  return bio_text(out.get());
}

std::string pem_of(EVP_PKEY* key) {
  BioPtr out(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return bio_text(out.get());
}

EvpKeyPtr new_p256_key() {
  EvpKeyPtr key(EVP_EC_gen("P-256"));
  if (!key) throw SecurityError("ECDSA P-256 key generation failed: " + openssl_error());
  return key;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
}

// A certificate for `subject_key` named `identity`, signed by issuer/issuer_key (self-signed if null).
X509Ptr make_certificate(std::string_view identity, EVP_PKEY* subject_key, X509* issuer, EVP_PKEY* issuer_key,
                         std::time_t not_before, std::time_t not_after, bool ca) {
  X509Ptr cert(X509_new());
  X509_set_version(cert.get(), 2);
  std::array<unsigned char, 16> serial{};
  RAND_bytes(serial.data(), static_cast<int>(serial.size()));
  serial[0] &= 0x7f;  // positive
  BIGNUM* bn = BN_bin2bn(serial.data(), static_cast<int>(serial.size()), nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  ASN1_TIME_set(X509_getm_notBefore(cert.get()), not_before);
  ASN1_TIME_set(X509_getm_notAfter(cert.get()), not_after);
  X509NamePtr name = make_subject(identity);
  X509_set_subject_name(cert.get(), name.get());
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name.get());
  X509_set_pubkey(cert.get(), subject_key);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  add_extension(cert.get(), signer, NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(cert.get(), signer, NID_key_usage,
                ca ? "critical,digitalSignature,keyCertSign,cRLSign" : "critical,digitalSignature");
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : subject_key, EVP_sha256()) == 0)
    throw SecurityError("signing the certificate of '" + std::string(identity) + "' failed: " + openssl_error());
  return cert;
}

// S/MIME clear-signed (multipart/signed, text/plain content): what both vendors' access control read.
std::string smime_sign(const std::string& xml, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  BioPtr in(BIO_new_mem_buf(xml.data(), static_cast<int>(xml.size())));
  Pkcs7Ptr p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) throw SecurityError("S/MIME signing failed: " + openssl_error());
  BioPtr data(BIO_new_mem_buf(xml.data(), static_cast<int>(xml.size())));
  BioPtr out(BIO_new(BIO_s_mem()));
  SMIME_write_PKCS7(out.get(), p7.get(), data.get(), flags);
  return bio_text(out.get());
}

std::string xml_time(std::time_t t) {
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string topic_list(const std::vector<std::string_view>& topics) {
  std::string s = "          <topics>\n";
  for (std::string_view t : topics) s += "            <topic>" + std::string(t) + "</topic>\n";
  return s + "          </topics>\n          <partitions><partition>*</partition></partitions>\n";
}

// Least privilege (issue 11): what each identity may publish. Everybody may subscribe to every topic.
std::vector<std::string_view> published_topics(std::string_view identity) {
  if (identity == kCoordinatorIdentity || identity == kStandbyCoordinatorIdentity)
    return {TopicTraits<GroupTargets>::kTopicName, TopicTraits<RunControl>::kTopicName,
            TopicTraits<ParticipantStatus>::kTopicName};
  if (identity.substr(0, 8) == "vehicle-")
    return {TopicTraits<VehicleState>::kTopicName, TopicTraits<TruthTelemetry>::kTopicName,
            TopicTraits<ParticipantStatus>::kTopicName};
  return {};  // observer: read only
}

struct Ca {
  X509Ptr cert;
  EvpKeyPtr key;
};

Ca load_ca(const fs::path& dir) {
  return {read_certificate((dir / kCaCertFile).string()), read_private_key((dir / kCaKeyFile).string())};
}

}  // namespace

std::vector<std::string> formation_identities(const std::vector<std::uint32_t>& vehicle_ids) {
  std::vector<std::string> ids{std::string(kCoordinatorIdentity), std::string(kStandbyCoordinatorIdentity)};
  for (std::uint32_t v : vehicle_ids) ids.push_back("vehicle-" + std::to_string(v));  // as vehicle_participant_id
  ids.emplace_back(kObserverIdentity);
  return ids;
}

std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>)" +
         std::to_string(kMaxSecureDomainId) + R"(</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(std::string_view identity, std::time_t not_before, std::time_t not_after) {
  std::vector<std::string_view> every;
#define FORMSIM_X(Type, topic, profile) every.push_back(topic);
  FORMSIM_TOPIC_TYPES(FORMSIM_X)
#undef FORMSIM_X
  const std::vector<std::string_view> pub = published_topics(identity);
  std::string s = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" +
                  std::string(identity) + R"(">
      <subject_name>)" +
                  identity_subject(identity) + R"(</subject_name>
      <validity>
        <not_before>)" +
                  xml_time(not_before) + R"(</not_before>
        <not_after>)" +
                  xml_time(not_after) + R"(</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>)" +
                  std::to_string(kMaxSecureDomainId) + R"(</max></id_range></domains>
)";
  if (!pub.empty()) s += "        <publish>\n" + topic_list(pub) + "        </publish>\n";
  s += "        <subscribe>\n" + topic_list(every) + "        </subscribe>\n";
  s += R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return s;
}

void issue_identity(const std::string& dir, const std::string& identity, std::time_t not_before, std::time_t not_after,
                    const std::string& ca_dir) {
  const Ca ca = load_ca(ca_dir);
  EvpKeyPtr key = new_p256_key();
  X509Ptr cert = make_certificate(identity, key.get(), ca.cert.get(), ca.key.get(), not_before, not_after, false);
  const fs::path d = fs::path(dir) / identity;
  write_text(d / kKeyFile, pem_of(key.get()), true, nullptr);
  write_text(d / kCertFile, pem_of(cert.get()), false, nullptr);
  write_text(d / kPermissionsFile,
             smime_sign(permissions_xml(identity, not_before, not_after), ca.cert.get(), ca.key.get()), false, nullptr);
}

PkiReport init_pki(const std::string& dir, const PkiOptions& options) {
  PkiReport report;
  const fs::path d(dir);
  std::error_code ec;
  const std::time_t now = std::time(nullptr);
  // Valid from an hour ago: hosts whose clocks differ a little still accept each other.
  const std::time_t not_before = now - 3600;
  const std::time_t not_after = now + std::time_t{options.validity_days} * kDay;
  if (options.new_ca || !fs::exists(d / kCaCertFile, ec) || !fs::exists(d / kCaKeyFile, ec)) {
    EvpKeyPtr key = new_p256_key();
    X509Ptr cert = make_certificate("formsim CA", key.get(), nullptr, nullptr, not_before, now + std::time_t{3650} * kDay, true);
    write_text(d / kCaKeyFile, pem_of(key.get()), true, &report);
    fs::permissions(d / "ca", fs::perms::owner_all, ec);
    write_text(d / kCaCertFile, pem_of(cert.get()), false, &report);
    report.ca_created = true;
  }
  const Ca ca = load_ca(d);
  write_text(d / kGovernanceFile, smime_sign(governance_xml(), ca.cert.get(), ca.key.get()), false, &report);
  for (const std::string& id : options.identities) {
    issue_identity(dir, id, not_before, not_after, dir);
    for (const char* f : {kCertFile, kKeyFile, kPermissionsFile}) report.files.push_back((d / id / f).string());
  }
  return report;
}

}  // namespace formsim::messaging
