#pragma once
// Does a run folder's telemetry belong to a scenario? Checked file by file, line by line (memory
// independent of the run's length) before `formsim summarize` summarises it: every file the
// scenario writes exists, its header is the columns the scenario's nodes write (the same function
// that wrote it), it has one row per tick (a vehicle lost in a distributed run may stop early,
// docs/LOCKSTEP.md; the coordinator, or the vehicle of a single-vehicle scenario, may not), and
// the tick column of row r is r.
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace formsim::sim {

// Each problem as "<file>: <what>"; empty when the telemetry matches.
std::vector<std::string> telemetry_problems(const std::string& out_dir, const Scenario& scenario);

}  // namespace formsim::sim
