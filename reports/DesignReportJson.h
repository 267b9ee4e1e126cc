#pragma once
// `cairn report --json`: the document of one design's page (reports/HtmlReport.h's DesignReport),
// with each verification as `cairn verify --json` gives it.

#include <nlohmann/json.hpp>
#include <vector>

#include "reports/HtmlReport.h"

namespace cairn::reports {

// {"file", "validation", "verifications", "simulations", "plan", "commands"} and, when the page
// has a robot-level section, "robot_level". `verificationDocs`: one per verification of the page,
// in its order.
nlohmann::json designReportJson(const DesignReport& r,
                                const std::vector<nlohmann::json>& verificationDocs);

}  // namespace cairn::reports
