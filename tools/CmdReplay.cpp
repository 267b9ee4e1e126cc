// `cairn replay FILE --rules NAME --trace "x,y x,y ..." [--variant V] [--marker X,Y] [--json]`
//
// Re-applies a trace of attachments (marker-relative cells) under a rule set, checking that each
// step is allowed, and draws every partial structure. Exit 0 when every step is allowed and the
// final structure violates no property, 1 when a step is refused or the final structure violates
// a property (a counterexample replays to exit 1), 2 when the trace is malformed or names a cell
// outside the design, the marker, or one cell twice.

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/InputError.h"
#include "reports/VerifyReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

struct ReplayOptions {
  std::string file;
  std::string rules;
  std::string variant;
  std::string marker;
  // The trace may come as one argument ("0,1 1,2") or as several (0,1 1,2): joined by spaces.
  std::vector<std::string> trace;
  bool json = false;
};

int runReplay(const ReplayOptions& o) {
  geometry::ShapeMap design = loadShape(o.file);
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  const verifier::RuleSetInfo& info = ruleSetByName(o.rules, o.variant);
  std::vector<geometry::Cell> trace;
  try {
    std::string joined;
    for (const auto& part : o.trace) joined += (joined.empty() ? "" : " ") + part;
    trace = verifier::parseTrace(joined);
  } catch (const std::invalid_argument& e) {
    throw InputError("--trace", 0, 0, e.what());
  }
  const std::unique_ptr<verifier::RuleSet> rules = makeRuleSet(info, design, o.file, o.variant);
  verifier::ReplayResult r;
  try {
    r = verifier::replay(design, *rules, trace);
  } catch (const std::invalid_argument& e) {
    throw InputError("--trace", 0, 0, e.what());
  } catch (const std::length_error& e) {
    throw InputError(o.file, 0, 0, e.what());
  }
  emit({o.json, o.file, design.size(), false},
       [&] { return reports::replayJson(info.name, r); },
       [&] { return reports::replayText(o.file, info.name, design, r); });
  return r.refused || !r.violations.empty() ? kFails : kHolds;
}

const CommandRegistration registration(22, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<ReplayOptions>();
  auto* sub = app.add_subcommand(
      "replay",
      "Re-apply a trace of attachments under a rule set, checking each step and drawing each "
      "partial structure. Exit 0 all allowed and no violation, 1 a step refused or the final "
      "structure violates a property, 2 malformed trace or input error.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules, "rule set (see `cairn rules`)")->required();
  sub->add_option("--trace", o->trace,
                  "the attachments in order, marker-relative: \"x,y x,y ...\" as one argument "
                  "or several (the forms \"(x, y) ...\" and \"[[x, y], ...]\" that verify "
                  "prints are accepted too)")
      ->required()
      ->expected(1, 1 << 20);
  sub->add_option("--variant", o->variant, "Alg 1 variant for --rules alg1: 1A, 1B (default), 1C");
  sub->add_option("--marker", o->marker,
                  "use the design cell X,Y (in the file's marker frame) as the marker, as "
                  "verify --all-markers reports it");
  sub->add_flag("--json", o->json, "print one JSON document");
  return [o] { return runReplay(*o); };
});

}  // namespace
}  // namespace cairn::tools
