// `cairn export-promela FILE --rules adjacent|physical|row [-o OUT] [--json]`
//
// Writes the Promela model of verifier/PromelaExport.h to stdout, or to OUT through a temporary
// file renamed into place, so a reader (or a running SPIN) never sees half a model. With --json
// the one JSON document on stdout is {"rules", "cells", "states_offset", "output", "model"}:
// `output` is OUT or null, `model` the text when no OUT was given, else null.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "geometry/InputError.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "verifier/PromelaExport.h"

namespace cairn::tools {
namespace {

struct ExportPromelaOptions {
  std::string file;
  std::string rules;
  std::string output;
  bool json = false;
};

int runExportPromela(const ExportPromelaOptions& o) {
  if (!o.output.empty()) checkOutputPath(o.output, "--output");
  const geometry::ShapeMap design = loadShape(o.file);
  std::string model;
  try {
    model = verifier::exportPromela(design, o.rules);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.file, 0, 0, e.what());
  }
  if (!o.output.empty()) writeOutputFile(o.output, model);
  if (o.json) {
    printJson({{"rules", o.rules},
               {"cells", design.size()},
               {"states_offset", verifier::kPromelaStateOffset},
               {"output", o.output.empty() ? nlohmann::json() : nlohmann::json(o.output)},
               {"model", o.output.empty() ? nlohmann::json(model) : nlohmann::json()}});
  } else if (o.output.empty()) {
    std::cout << model << std::flush;
  }
  return kHolds;
}

const CommandRegistration registration(60, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<ExportPromelaOptions>();
  auto* sub = app.add_subcommand(
      "export-promela",
      "Write a Promela model of the design's attachment state space under a rule set, for SPIN "
      "(SPIN's stored states equal cairn verify's `states`). Exit 0 written, 2 input error.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  // Checked by exportPromela, not by CLI11, so that an unknown name gets the same message
  // (naming the known rule sets) however the model is requested.
  sub->add_option("--rules", o->rules, "rule set: adjacent, physical or row")->required();
  sub->add_option("-o,--output", o->output, "write the model to this file instead of stdout");
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4)");
  return [o] { return runExportPromela(*o); };
});

}  // namespace
}  // namespace cairn::tools
