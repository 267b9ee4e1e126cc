// `cairn rules [--json]`: the built-in rule sets (SPEC §3), each with a one-line description and
// where the paper states it. JSON: {"rules": [{"name", "description", "source"}, ...]}.

#include <algorithm>
#include <iostream>
#include <memory>

#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

int runRules(bool json) {
  const auto& all = verifier::ruleSets();
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& r : all)
      list.push_back({{"name", r.name}, {"description", r.description}, {"source", r.source}});
    printJson({{"rules", list}});
    return kHolds;
  }
  std::size_t width = 0;
  for (const auto& r : all) width = std::max(width, r.name.size());
  for (const auto& r : all)
    std::cout << r.name << std::string(width + 2 - r.name.size(), ' ') << r.description << "\n"
              << std::string(width + 2, ' ') << "source: " << r.source << "\n";
  std::cout << std::flush;
  return kHolds;
}

const CommandRegistration registration(24, [](CLI::App& app) -> std::function<int()> {
  auto json = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand(
      "rules",
      "List the attachment rule sets `verify` and `replay` know, with their sources. Exit 0, 2 "
      "usage error.");
  sub->add_flag("--json", *json, "print one JSON document");
  return [json] { return runRules(*json); };
});

}  // namespace
}  // namespace cairn::tools
