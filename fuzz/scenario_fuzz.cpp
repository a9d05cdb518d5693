// Fuzz target: the scenario reader (sim::parse_scenario, the path of every scenario file: TOML bounds,
// toml++, the checked reader, the semantic checks) and the telemetry budget. Any input must either
// give a Scenario or a ScenarioError whose message is one line; anything else (another exception, a
// crash, a sanitizer report, a hang) is a finding.
#include <string>

#include "fuzz/fuzz.hpp"
#include "sim/output_budget.hpp"
#include "sim/scenario.hpp"
#include "sim/toml_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const formsim::sim::Scenario sc = formsim::sim::parse_scenario(text, "fuzz.toml");
    formsim::sim::check_telemetry_budget(sc, 1, formsim::sim::kDefaultMaxTelemetryGb);
  } catch (const formsim::sim::ScenarioError& e) {
    formsim::fuzz::require_one_line(e.what(), 1000);
  }
  return 0;
}
