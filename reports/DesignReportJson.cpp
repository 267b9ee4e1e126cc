#include "reports/DesignReportJson.h"

#include "reports/PlanReport.h"
#include "reports/SimulateReport.h"
#include "reports/ValidationReport.h"

namespace cairn::reports {

nlohmann::json designReportJson(const DesignReport& r,
                                const std::vector<nlohmann::json>& verificationDocs) {
  nlohmann::json doc = {{"file", r.file},
                        {"validation", validationJson(r.file, *r.design, r.validation)},
                        {"verifications", nlohmann::json::array()},
                        {"simulations", nlohmann::json::array()},
                        {"plan", nullptr},
                        {"commands", r.commands}};
  for (const auto& v : verificationDocs) doc["verifications"].push_back(v);
  for (const auto& s : r.simulations) {
    if (!s.skipped.empty())
      doc["simulations"].push_back({{"algorithm", s.algorithm}, {"skipped", s.skipped}});
    else
      doc["simulations"].push_back(simulationJson(s.summary));
  }
  if (r.plan) doc["plan"] = planJson(*r.plan);
  if (!r.robotLevel.empty()) {
    doc["robot_level"] = nlohmann::json::array();
    for (const auto& rl : r.robotLevel) {
      nlohmann::json e = {{"algorithm", rl.algorithm}, {"robots", "any"}};
      if (!rl.skipped.empty()) {
        e["skipped"] = rl.skipped;
      } else {
        const auto& a = rl.result.anyRobots;
        e["verdict"] = std::string(verifier::toString(rl.result.verdict));
        e["limit"] = rl.result.limit == verifier::Limit::None
                         ? nlohmann::json(nullptr)
                         : nlohmann::json(std::string(verifier::limitName(rl.result.limit)));
        e["robots_in_counterexample"] = a && a->robotsInCounterexample != 0
                                            ? nlohmann::json(a->robotsInCounterexample)
                                            : nlohmann::json(nullptr);
        e["reason"] = a && !a->reason.empty() ? nlohmann::json(a->reason) : nlohmann::json(nullptr);
      }
      doc["robot_level"].push_back(e);
    }
  }
  return doc;
}

}  // namespace cairn::reports
