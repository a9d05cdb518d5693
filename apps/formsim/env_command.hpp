#pragma once
// `formsim env …`: the space-environment toolbox on the command line (time, site, sun, sun-altaz,
// sunrise, moon, igrf, eclipse, orbit). Each subcommand prints one JSON object on stdout (or a
// readable form with --text). Bad input throws std::invalid_argument / std::out_of_range whose
// message starts with the offending option; main() turns that into exit status 2.

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace formsim::app {

void add_env_command(CLI::App& app);

// `formsim env ARGS…` in this process (the Python module's formsim.env): the same commands and
// code, the text they would print returned instead. Bad input throws std::invalid_argument with
// the CLI's message (a parse error's too). Not reentrant: one call at a time (the GIL).
std::string run_env_command(const std::vector<std::string>& args);

}  // namespace formsim::app
