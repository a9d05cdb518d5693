#pragma once
// `formsim pki init DIR --scenario FILE | --vehicles N`: the PKI folder of a secure formation
// (messaging/pki.hpp, docs/SECURITY.md). `formsim pki check DIR --identity ID`: checks one identity's
// files as a process would before joining (exit 2 with "<file>: <reason>" if they are unusable).

namespace CLI {
class App;
}

namespace formsim::app {

void add_pki_command(CLI::App& app);

}  // namespace formsim::app
