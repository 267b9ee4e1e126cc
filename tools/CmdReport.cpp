// `cairn report FILE [--rules LIST] [-o OUT.html] [--json] [--max-states N] [--time-limit S]`
//
// One self-contained HTML page (or one JSON document) for a design: its validation and, for each
// rule set in LIST (default row,physical), the verification verdict, the states per layer and the
// counterexample drawn. Exit 0 when the design is valid and every rule set is correct, 1 when
// anything fails, 3 when a limit stopped a verification first, 2 for bad input.

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "geometry/InputError.h"
#include "geometry/Validation.h"
#include "reports/HtmlReport.h"
#include "reports/ValidationReport.h"
#include "reports/VerifyReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

struct ReportOptions {
  std::string file;
  std::vector<std::string> rules{"row", "physical"};
  std::string out;
  bool json = false;
  std::uint64_t maxStates = 50'000'000;
  double timeLimit = 60;
};

int runReport(const ReportOptions& o) {
  if (!o.out.empty()) checkOutputPath(o.out, "--out");
  const geometry::ShapeMap design = loadShape(o.file);
  checkCellLimit(o.file, design, verifier::kMaxVerifierCells, "report (it verifies)");
  std::vector<std::unique_ptr<verifier::RuleSet>> ruleSets;
  for (const auto& name : o.rules) {
    ruleSets.push_back(makeRuleSet(ruleSetByName(name, ""), design, o.file, ""));
  }

  reports::DesignReport report;
  report.file = o.file;
  report.design = &design;
  report.validation = geometry::validate(design);
  verifier::SearchOptions so;
  so.maxStates = o.maxStates;
  so.timeLimitSeconds = o.timeLimit;
  so.maxMemoryBytes = verifier::defaultMemoryLimit();
  for (std::size_t i = 0; i < ruleSets.size() && !verifier::interruptRequested(); ++i) {
    if (ruleSets.size() > 1)
      std::cerr << "cairn report: verifying " << o.rules[i] << " (" << (i + 1) << " of "
                << ruleSets.size() << ")\n";
    report.verifications.push_back(verifier::explore(design, *ruleSets[i], o.rules[i], so));
  }
  if (verifier::interruptRequested()) {
    // A report that silently lacks rule sets would mislead: no page, and how far it got.
    std::cerr << "cairn report: interrupted after " << report.verifications.size() << " of "
              << ruleSets.size() << " verifications; no report written\n";
    if (o.json)
      printJson({{"file", o.file},
                 {"verdict", "incomplete"},
                 {"limit", "interrupted"},
                 {"verifications_done", report.verifications.size()},
                 {"verifications", ruleSets.size()}});
    return kLimit;
  }

  int code = report.validation.valid ? kHolds : kFails;
  for (const auto& v : report.verifications) {
    if (v.verdict == verifier::Verdict::Counterexample) code = kFails;
    if (v.verdict == verifier::Verdict::Incomplete && code == kHolds) code = kLimit;
  }

  if (o.json) {
    nlohmann::json doc = {{"file", o.file},
                          {"validation", reports::validationJson(o.file, design, report.validation)},
                          {"verifications", nlohmann::json::array()}};
    for (const auto& v : report.verifications)
      doc["verifications"].push_back(reports::verificationJson(v, false));
    printJson(doc);
  } else if (o.out.empty()) {
    std::cout << reports::renderHtml(report);
  } else {
    writeOutputFile(o.out, reports::renderHtml(report));
    std::cerr << "cairn: wrote " << o.out << "\n";
  }
  return code;
}

const CommandRegistration registration(60, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand(
      "report",
      "Write a self-contained HTML report of a design: validation, and for each rule set the "
      "verdict, states per layer and the counterexample drawn.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules, "rule sets to verify (default: row physical)")->delimiter(',');
  sub->add_option("-o,--out", o->out, "write the HTML here (atomically) instead of stdout");
  sub->add_flag("--json", o->json, "print one JSON document instead of HTML");
  sub->add_option("--max-states", o->maxStates, "per verification (default 50000000)");
  sub->add_option("--time-limit", o->timeLimit, "seconds per verification (default 60)")
      ->check(seconds());
  return [o] { return runReport(*o); };
});

}  // namespace
}  // namespace cairn::tools
