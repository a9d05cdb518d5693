#pragma once
// DDS Security for formsim (docs/SECURITY.md): the files of one identity in a PKI folder made by
// `formsim pki init`, their checks before a participant starts, and the authenticated identity of a
// writer (its GUID prefix) for the least-privilege check of the readers.
//
// PKI folder layout (pki.hpp writes it; a host needs only the files of the identities it runs):
//   DIR/ca.cert.pem             identity and permissions CA (public)
//   DIR/governance.p7s          domain governance, S/MIME signed by the CA
//   DIR/<identity>/cert.pem     identity certificate, subject "CN=<identity>,O=formsim"
//   DIR/<identity>/key.pem      its private key (0600)
//   DIR/<identity>/permissions.p7s  its permissions, S/MIME signed by the CA
//   DIR/ca/ca.key.pem           the CA's private key: keep it off the formation's hosts

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace formsim::messaging {

// A security file that cannot be used: what() is "<file>: <reason>" (one line).
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The identity a process of the formation runs under: "coordinator", "coordinator-standby",
// "vehicle-<N>" or "observer" (read-only evaluation tools).
inline constexpr std::string_view kCoordinatorIdentity = "coordinator";  // = kCoordinatorId (lockstep.hpp)
inline constexpr std::string_view kObserverIdentity = "observer";
inline constexpr std::string_view kStandbyCoordinatorIdentity = "coordinator-standby";

// Highest domain id of a secure participant: the governance and permissions documents say 0..230,
// the most Cyclone 0.10's access-control parser accepts (a larger id there fails as "failed in data
// callback").
inline constexpr int kMaxSecureDomainId = 230;

struct SecurityFiles {
  std::string identity;
  std::string identity_ca;  // absolute paths
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

// The files of `identity` in `dir`, each checked: readable; certificate issued by the folder's CA and
// valid now; key matching the certificate; governance and permissions signed by the CA and
// unchanged; permissions granted to this certificate's subject and valid now. Throws SecurityError.
SecurityFiles load_security_files(const std::string& dir, const std::string& identity);

// "CN=<identity>,O=formsim" (RFC 4514 order, as the permissions documents name subjects).
std::string identity_subject(std::string_view identity);

// The first 6 bytes of the GUID prefix of a participant authenticated with the certificate of
// `identity`: DDS Security 1.1 section 9.3.3 makes them 1 bit set, then the first 47 bits of
// SHA-256(DER of the certificate's subject name). Both vendors derive them so and check a remote
// participant's GUID against its certificate during the handshake, so they authenticate the writer.
using GuidHead = std::array<std::uint8_t, 6>;
GuidHead identity_guid_head(std::string_view identity);

// May the writer whose GUID starts with `writer` publish samples with header.source_id `source`? Only
// with its own identity's id; the standby coordinator may also speak as the coordinator (it takes over).
bool writer_may_speak_as(const GuidHead& writer, std::string_view source);

}  // namespace formsim::messaging
