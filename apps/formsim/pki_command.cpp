#include "apps/formsim/pki_command.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "messaging/pki.hpp"
#include "messaging/security.hpp"
#include "sim/scenario.hpp"
#include "sim/toml_reader.hpp"

namespace formsim::app {
namespace {

namespace m = formsim::messaging;

struct PkiInitOptions {
  std::string dir;
  std::string scenario;
  int vehicles = 0;
  bool new_ca = false;
  int days = 365;
};

std::vector<std::uint32_t> vehicle_ids(const PkiInitOptions& o) {
  std::vector<std::uint32_t> ids;
  if (!o.scenario.empty()) {
    try {
      for (sim::VehicleId v : sim::load_scenario(o.scenario).vehicle_ids())
        ids.push_back(static_cast<std::uint32_t>(v));
    } catch (const sim::ScenarioError& e) {
      throw std::invalid_argument(e.what());
    }
  } else {
    for (int v = 1; v <= o.vehicles; ++v) ids.push_back(static_cast<std::uint32_t>(v));
  }
  return ids;
}

void init(const PkiInitOptions& o) {
  if (o.scenario.empty() == (o.vehicles == 0))
    throw std::invalid_argument("formsim pki init: give exactly one of --scenario FILE and --vehicles N");
  m::PkiOptions po;
  po.identities = m::formation_identities(vehicle_ids(o));
  po.new_ca = o.new_ca;
  po.validity_days = o.days;
  const m::PkiReport r = m::init_pki(o.dir, po);
  std::printf("%s: %s CA; identities:", o.dir.c_str(), r.ca_created ? "new" : "kept the existing");
  for (const std::string& id : po.identities) std::printf(" %s", id.c_str());
  std::printf(
      "\n%zu files written; keys are 0600. Give each host only its own identity's folder plus ca.cert.pem and "
      "governance.p7s; keep %s/ca/ off the formation's hosts (docs/SECURITY.md).\n",
      r.files.size(), o.dir.c_str());
}

}  // namespace

void add_pki_command(CLI::App& app) {
  CLI::App* pki = app.add_subcommand("pki", "DDS Security keys of a formation (docs/SECURITY.md)");
  pki->require_subcommand(1);

  auto o = std::make_shared<PkiInitOptions>();
  CLI::App* cmd = pki->add_subcommand("init",
                                      "Make (or refresh) a PKI folder: CA, one identity per process, "
                                      "governance and permissions, all signed");
  cmd->add_option("DIR", o->dir, "Folder to write (created if needed)")->required();
  cmd->add_option("--scenario", o->scenario, "Scenario whose vehicles get identities")->check(CLI::ExistingFile);
  cmd->add_option("--vehicles", o->vehicles, "Or: identities for vehicles 1..N")->check(CLI::Range(1, 32));
  cmd->add_flag("--new-ca", o->new_ca, "Replace an existing CA (every host then needs its new identity)");
  cmd->add_option("--days", o->days, "Validity of the identities and permissions [days]")
      ->check(CLI::Range(1, 3650))
      ->capture_default_str();
  cmd->footer(
      "Example: formsim pki init out/pki --scenario scenarios/formation-converse.toml\n"
      "         formsim run scenarios/formation-converse.toml --dds mixed --security out/pki");
  cmd->callback([o] {
    try {
      init(*o);
    } catch (const m::SecurityError& e) {
      throw std::runtime_error(e.what());
    }
  });

  auto dir = std::make_shared<std::string>();
  auto identity = std::make_shared<std::string>();
  CLI::App* check = pki->add_subcommand("check", "Check one identity's files as a process does before it joins");
  check->add_option("DIR", *dir, "PKI folder")->required();
  check->add_option("--identity", *identity, "coordinator, coordinator-standby, vehicle-<N> or observer")->required();
  check->callback([dir, identity] {
    try {
      m::load_security_files(*dir, *identity);
    } catch (const m::SecurityError& e) {
      throw std::invalid_argument(e.what());
    }
    std::printf("%s: %s: usable\n", dir->c_str(), identity->c_str());
  });
}

}  // namespace formsim::app
