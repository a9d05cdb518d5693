// formsim — the user-facing umbrella executable. Each subcommand lives in its own file and is
// registered here; to add one, write `void add_<name>_command(CLI::App&)` beside env_command and
// list it below.
//
// Exit status: 0 success, 2 bad input (unknown or missing option, value out of range, malformed
// time, …: one line on stderr naming the argument), 1 any other failure.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli/cli.hpp"
#include "apps/formsim/env_command.hpp"
#include "apps/formsim/pki_command.hpp"
#include "apps/formsim/monte_carlo_run.hpp"
#include "apps/formsim/run_command.hpp"
#include "apps/formsim/summarize_command.hpp"
#include "formsim/version.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

// The deepest subcommand the user reached ("formsim env igrf"), for the hint after an error.
const CLI::App* deepest(const CLI::App& app) {
  const CLI::App* at = &app;
  while (!at->get_subcommands().empty()) {
    at = at->get_subcommands().front();
  }
  return at;
}

std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* at = &app; !at->get_subcommands().empty();) {
    at = at->get_subcommands().front();
    path += " " + at->get_name();
  }
  return path;
}

int bad_input(const CLI::App& app, const std::string& what) {
  std::cerr << "formsim: error: " << formsim::cli::one_line(what) << " (see '" << command_path(app) << " --help')\n";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"formsim: a spacecraft-formation attitude simulator (one process per spacecraft over DDS, or all in "
               "one process) and its space-environment toolbox.",
               "formsim"};
  app.set_version_flag("--version", formsim::kVersion);
  formsim::cli::add_config_option(app, "Read options from a TOML FILE, one section per subcommand: [env.igrf] lat = 45");
  app.require_subcommand(1);
  app.footer(
      "Examples (scenarios/README.md describes the scenario files; 'formsim run --help', 'formsim env --help'):\n"
      "  formsim run scenarios/formation-converse.toml      three vehicle processes + coordinator over DDS\n"
      "  formsim run scenarios/mekf-vectors.toml --inprocess --out out/mekf\n"
      "  formsim env time --utc 2022-03-24T12:02:00\n"
      "  formsim env sun --utc 2006-04-02T00:00:00 --model almanac --frame mod\n"
      "  formsim env igrf --year 2025.5 --lat 45 --lon -75 --height-km 400 --text\n"
      "Exit status: 0 ok, 2 bad input (one line on stderr names the argument), 1 other failure.");

  // Subcommands, one file each.
  formsim::app::add_env_command(app);
  formsim::app::add_run_command(app);
  formsim::app::add_summarize_command(app);
  formsim::app::add_pki_command(app);
  formsim::app::add_merge_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      return app.exit(e);  // --help, --version
    }
    // CLI11 reports a misspelt subcommand as "A subcommand is required"; name the word instead.
    const std::vector<std::string> left = deepest(app)->remaining();
    if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && !left.empty()) {
      return bad_input(app, "'" + left.front() + "' is not a subcommand of '" + command_path(app) + "'");
    }
    if (dynamic_cast<const CLI::ConfigError*>(&e) != nullptr) {  // "INI was not able to parse env.time.bogus"
      return bad_input(app, std::string("--config: ") + e.what() + " (an unknown section or key, or not TOML)");
    }
    return bad_input(app, e.what());
  } catch (const std::invalid_argument& e) {
    return bad_input(app, e.what());
  } catch (const std::out_of_range& e) {
    return bad_input(app, e.what());
  } catch (const std::exception& e) {
    std::cerr << "formsim: failure: " << formsim::cli::one_line(e.what()) << "\n";
    return kExitFailure;
  }
  return 0;
}
