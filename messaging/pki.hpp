#pragma once
// Making the PKI folder of a secure formation (security.hpp gives its layout): an ECDSA P-256 CA,
// one identity (certificate + key) per process, the governance document and one permissions
// document per identity, both S/MIME signed by the CA. `formsim pki init` calls init_pki.

#include <cstdint>
#include <ctime>
#include <string>
#include <string_view>
#include <vector>

namespace formsim::messaging {

struct PkiOptions {
  std::vector<std::string> identities;  // formation_identities(...)
  bool new_ca = false;                  // replace an existing CA (every identity must be re-issued)
  int validity_days = 365;
};

struct PkiReport {
  bool ca_created = false;
  std::vector<std::string> files;  // every file written
};

// coordinator, coordinator-standby, vehicle-<id> for each id, observer.
std::vector<std::string> formation_identities(const std::vector<std::uint32_t>& vehicle_ids);

// Writes (or refreshes) the folder. Keeps an existing CA unless options.new_ca. Keys are 0600.
// Throws SecurityError (security.hpp) naming the file that could not be made.
PkiReport init_pki(const std::string& dir, const PkiOptions& options);

// Issues `identity` in `dir` (certificate, key, permissions) with the given validity, signed by the CA
// of ca_dir (normally dir itself; another folder's CA makes a foreign identity, for tests).
void issue_identity(const std::string& dir, const std::string& identity, std::time_t not_before, std::time_t not_after,
                    const std::string& ca_dir);

// The documents (unsigned XML), for inspection and tests.
std::string governance_xml();
std::string permissions_xml(std::string_view identity, std::time_t not_before, std::time_t not_after);

}  // namespace formsim::messaging
