// The PKI folder of formsim pki init and the checks a process runs on its files before joining
// (messaging/security.hpp, messaging/pki.hpp). No DDS here: the secure runs are tests/security/.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "messaging/pki.hpp"
#include "messaging/security.hpp"

namespace fs = std::filesystem;
using namespace formsim::messaging;

namespace {

class Pki : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("formsim-pki-test-" + std::to_string(std::random_device{}()));
    PkiOptions o;
    o.identities = formation_identities({1, 2, 3});
    report_ = init_pki(dir_.string(), o);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string error_of(const std::string& identity) const {
    try {
      load_security_files(dir_.string(), identity);
    } catch (const SecurityError& e) {
      return e.what();
    }
    return "";
  }
  static std::string text(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
  PkiReport report_;
};

TEST_F(Pki, EveryIdentityIsUsableAndKeysArePrivate) {
  EXPECT_TRUE(report_.ca_created);
  for (const std::string& id : formation_identities({1, 2, 3})) {
    EXPECT_EQ(error_of(id), "") << id;
    struct stat st {};
    ASSERT_EQ(::stat((dir_ / id / "key.pem").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u) << id;
  }
  EXPECT_EQ(error_of("vehicle-4"),
            (dir_ / "vehicle-4" / "cert.pem").string() + ": does not exist (make it with formsim pki init)");
}

TEST_F(Pki, RerunKeepsTheCaUnlessAskedAndIdentitiesStayValid) {
  const std::string ca = text(dir_ / "ca.cert.pem");
  PkiOptions o;
  o.identities = {"vehicle-1"};
  EXPECT_FALSE(init_pki(dir_.string(), o).ca_created);
  EXPECT_EQ(text(dir_ / "ca.cert.pem"), ca);
  EXPECT_EQ(error_of("vehicle-2"), "");  // issued before the re-run, same CA
  o.new_ca = true;
  EXPECT_TRUE(init_pki(dir_.string(), o).ca_created);
  EXPECT_NE(text(dir_ / "ca.cert.pem"), ca);
  EXPECT_EQ(error_of("vehicle-1"), "");
  EXPECT_NE(error_of("vehicle-2").find("not issued by the CA of this folder"), std::string::npos);
}

TEST_F(Pki, ExpiredCertificateNamesTheFile) {
  const std::time_t now = std::time(nullptr);
  issue_identity(dir_.string(), "vehicle-2", now - 10 * 86400, now - 86400, dir_.string());
  const std::string e = error_of("vehicle-2");
  EXPECT_EQ(e.rfind((dir_ / "vehicle-2" / "cert.pem").string() + ": certificate has expired", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST_F(Pki, CertificateOfAnotherCaNamesTheFile) {
  const fs::path other = dir_ / "other";
  PkiOptions o;
  o.identities = {"vehicle-2"};
  init_pki(other.string(), o);
  const std::time_t now = std::time(nullptr);
  issue_identity(dir_.string(), "vehicle-2", now - 60, now + 86400, other.string());
  const std::string e = error_of("vehicle-2");
  EXPECT_EQ(e.rfind((dir_ / "vehicle-2" / "cert.pem").string() + ": not issued by the CA of this folder", 0), 0u) << e;
}

TEST_F(Pki, TamperedPermissionsNameTheFile) {
  const fs::path p = dir_ / "vehicle-2" / "permissions.p7s";
  std::string s = text(p);
  const std::string from = "<topic>formsim/vehicle_state</topic>";
  ASSERT_NE(s.find(from), std::string::npos);
  s.replace(s.find(from), from.size(), "<topic>formsim/group_targets</topic>");  // grant itself the targets
  std::ofstream(p) << s;
  const std::string e = error_of("vehicle-2");
  EXPECT_EQ(e.rfind(p.string() + ": signature does not verify against ca.cert.pem", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST_F(Pki, PermissionsGrantLeastPrivilege) {
  const std::time_t t = 1800000000;
  const std::string v2 = permissions_xml("vehicle-2", t, t + 1);
  const std::string publish = v2.substr(v2.find("<publish>"), v2.find("</publish>") - v2.find("<publish>"));
  EXPECT_NE(publish.find("formsim/vehicle_state"), std::string::npos);
  EXPECT_EQ(publish.find("formsim/group_targets"), std::string::npos);
  EXPECT_EQ(publish.find("formsim/run_control"), std::string::npos);
  const std::string co = permissions_xml("coordinator", t, t + 1);
  const std::string co_pub = co.substr(co.find("<publish>"), co.find("</publish>") - co.find("<publish>"));
  EXPECT_NE(co_pub.find("formsim/group_targets"), std::string::npos);
  EXPECT_NE(co_pub.find("formsim/run_control"), std::string::npos);
  EXPECT_EQ(co_pub.find("formsim/vehicle_state"), std::string::npos);
  EXPECT_EQ(permissions_xml("observer", t, t + 1).find("<publish>"), std::string::npos);
  EXPECT_NE(v2.find("<subject_name>CN=vehicle-2,O=formsim</subject_name>"), std::string::npos);
}

// Known answers computed independently (Python: cryptography's Name.public_bytes() DER of
// O=formsim, CN=<id>, hashlib SHA-256, then bit 1 + 47 hash bits of DDS Security 1.1 section 9.3.3).
// Exact: the heads are bytes. The secure formation runs check the same against both vendors' GUIDs
// (every genuine sample would be rejected as forged_source otherwise).
TEST(IdentityGuid, HeadMatchesDdsSecurityDerivation) {
  auto hex = [](const GuidHead& h) {
    char buf[13];
    std::snprintf(buf, sizeof buf, "%02x%02x%02x%02x%02x%02x", h[0], h[1], h[2], h[3], h[4], h[5]);
    return std::string(buf);
  };
  EXPECT_EQ(hex(identity_guid_head("coordinator")), "a74baebdd6a6");
  EXPECT_EQ(hex(identity_guid_head("vehicle-1")), "98be7d4a0156");
  EXPECT_EQ(hex(identity_guid_head("vehicle-2")), "8c2c7b025ac2");
  EXPECT_EQ(hex(identity_guid_head("vehicle-3")), "8eb75b1d47db");
}

TEST(IdentityGuid, OnlyOwnIdOrStandbyAsCoordinator) {
  EXPECT_TRUE(writer_may_speak_as(identity_guid_head("vehicle-2"), "vehicle-2"));
  EXPECT_FALSE(writer_may_speak_as(identity_guid_head("vehicle-2"), "vehicle-1"));
  EXPECT_FALSE(writer_may_speak_as(identity_guid_head("vehicle-2"), "coordinator"));
  EXPECT_TRUE(writer_may_speak_as(identity_guid_head("coordinator-standby"), "coordinator"));
  EXPECT_FALSE(writer_may_speak_as(identity_guid_head("observer"), "vehicle-1"));
  EXPECT_FALSE(writer_may_speak_as(GuidHead{}, "vehicle-1"));  // unknown writer
}

}  // namespace
