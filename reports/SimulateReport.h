#pragma once
// Rendering `cairn simulate`'s runs (planner/Simulator.h) as a table and as one JSON document.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planner/Simulator.h"

namespace cairn::reports {

// What one `simulate` produced: the runs done (fewer than asked when interrupted).
struct SimulationSummary {
  std::string file;
  std::string algorithm;  // "1A", "1B", "1C" or "2"
  int robots = 0;
  std::string collisions;  // planner::toString(CollisionRules)
  std::string protocol;    // Alg 2 only: "alg2" or "alg2-fixed"; else empty
  std::vector<planner::RunResult> runs;
  bool interrupted = false;
};

// The summary of `runs`, done with `options` (algorithmInfo set) on `file` under the
// algorithm's name `algorithm`.
SimulationSummary summarizeRuns(const std::string& file, const std::string& algorithm,
                                const planner::SimulationOptions& options,
                                std::vector<planner::RunResult> runs, bool interrupted);

// Every run complete (and at least one run).
bool allComplete(const SimulationSummary& s);

// {"seed", "steps", "max_sites", "complete", "ticks", "blocks", ..., "end", "end_reason"}.
nlohmann::json runJson(const planner::RunResult& r);

// {"algorithm", "robots", "collisions", "runs": [...], "summary": {means}, "protocol"?, and
// "verdict": "incomplete", "limit": "interrupted" when interrupted}.
nlohmann::json simulationJson(const SimulationSummary& s);

// A header, one row per run, the means and whether every run built the design.
std::string simulationText(const SimulationSummary& s);

}  // namespace cairn::reports
