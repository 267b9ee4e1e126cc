#include "reports/SimulateReport.h"

#include <iomanip>
#include <sstream>

#include "planner/RobotAlgorithms.h"

namespace cairn::reports {
namespace {

struct Means {
  double steps = 0, sites = 0, ticks = 0, messages = 0;
};

Means means(const std::vector<planner::RunResult>& runs) {
  Means m;
  for (const auto& r : runs) {
    m.steps += static_cast<double>(r.steps);
    m.sites += static_cast<double>(r.maxSites);
    m.ticks += static_cast<double>(r.ticks);
    m.messages += static_cast<double>(r.messages);
  }
  const double n = runs.empty() ? 1 : static_cast<double>(runs.size());
  m.steps /= n;
  m.sites /= n;
  m.ticks /= n;
  m.messages /= n;
  return m;
}

}  // namespace

SimulationSummary summarizeRuns(const std::string& file, const std::string& algorithm,
                                const planner::SimulationOptions& options,
                                std::vector<planner::RunResult> runs, bool interrupted) {
  SimulationSummary s;
  s.file = file;
  s.algorithm = algorithm;
  s.robots = options.robots;
  s.collisions = planner::toString(options.collisions);
  if (options.algorithmInfo && !options.algorithmInfo->protocols.empty())
    s.protocol = options.algorithmInfo->protocolFor(options.alg2Literal);
  s.runs = std::move(runs);
  s.interrupted = interrupted;
  return s;
}

bool allComplete(const SimulationSummary& s) {
  for (const auto& r : s.runs)
    if (!r.complete) return false;
  return true;
}

nlohmann::json runJson(const planner::RunResult& r) {
  return {{"seed", r.seed},
          {"steps", r.steps},
          {"max_sites", r.maxSites},
          {"complete", r.complete},
          {"ticks", r.ticks},
          {"blocks", r.blocksAttached},
          {"messages", r.messages},
          {"lost_robots", r.lostRobots},
          {"misplaced", r.misplaced},
          {"missing", r.missing},
          {"failed_attachments", r.failedAttachments},
          {"corrections", r.corrections},
          {"lock_conflicts", r.lockConflicts},
          {"displaced_robots", r.displacedRobots},
          {"removed_robots", r.removedRobots},
          {"end", std::string(planner::toString(r.end))},
          {"end_reason", r.endReason}};
}

nlohmann::json simulationJson(const SimulationSummary& s) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : s.runs) runs.push_back(runJson(r));
  const Means m = means(s.runs);
  nlohmann::json doc{{"algorithm", s.algorithm},
                     {"robots", s.robots},
                     {"collisions", s.collisions},
                     {"runs", runs},
                     {"summary",
                      {{"runs", s.runs.size()},
                       {"complete", allComplete(s)},
                       {"steps", m.steps},
                       {"max_sites", m.sites},
                       {"ticks", m.ticks},
                       {"messages", m.messages}}}};
  if (!s.protocol.empty()) doc["protocol"] = s.protocol;
  if (s.interrupted) {
    doc["verdict"] = "incomplete";
    doc["limit"] = "interrupted";
  }
  return doc;
}

std::string simulationText(const SimulationSummary& s) {
  std::ostringstream out;
  out << s.file << ": Alg " << s.algorithm << ", " << s.robots << " robots, " << s.collisions;
  if (!s.protocol.empty()) out << ", protocol " << s.protocol;
  out << "\n\n";
  out << std::setw(8) << "seed" << std::setw(10) << "steps" << std::setw(7) << "sites"
      << std::setw(8) << "ticks" << std::setw(7) << "blocks" << std::setw(9) << "messages"
      << std::setw(5) << "lost" << std::setw(10) << "misplaced" << std::setw(8) << "failed"
      << std::setw(12) << "corrections"
      << "  end\n";
  for (const auto& r : s.runs)
    out << std::setw(8) << r.seed << std::setw(10) << r.steps << std::setw(7) << r.maxSites
        << std::setw(8) << r.ticks << std::setw(7) << r.blocksAttached << std::setw(9)
        << r.messages << std::setw(5) << r.lostRobots << std::setw(10) << r.misplaced
        << std::setw(8) << r.failedAttachments << std::setw(12) << r.corrections << "  "
        << r.endReason
        << (r.complete ? "" : ", " + std::to_string(r.missing) + " sites missing") << "\n";
  const Means m = means(s.runs);
  out << std::fixed << std::setprecision(1) << "\nmeans over " << s.runs.size()
      << " runs: steps " << m.steps << ", max sites " << m.sites << ", ticks " << m.ticks
      << ", messages " << m.messages << "\n";
  out << (allComplete(s) ? "every run built the design\n"
                         : "some runs did not build the design (see end)\n");
  return out.str();
}

}  // namespace cairn::reports
