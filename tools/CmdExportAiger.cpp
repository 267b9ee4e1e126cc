// `cairn export-aiger FILE --rules adjacent|physical|row|alg2|alg2-fixed [-o OUT] [--ascii]`
//
// Writes the design and rule set as an AIGER safety circuit (verifier/symbolic/Circuit.h: one
// latch per non-marker cell, face latches for alg2, binary-coded site inputs, existential region
// inputs for `trapped`, one output `bad`). To OUT: binary AIGER ("aig", what ABC's read_aiger
// takes) unless OUT ends in .aag or --ascii is given; without OUT, ASCII AIGER on stdout. The
// comment section names the design hash, the rule set and the cairn encoding.

#include <iostream>
#include <memory>
#include <stdexcept>

#include "geometry/InputError.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::tools {
namespace {

struct ExportAigerOptions {
  std::string file;
  std::string rules;
  std::string variant;
  std::string output;
  bool ascii = false;
};

int runExportAiger(const ExportAigerOptions& o) {
  const geometry::ShapeMap design = loadShape(o.file);
  const std::string rules = verifier::symbolic::circuitKey(o.rules, o.variant);
  verifier::symbolic::Circuit circuit;
  try {
    circuit = verifier::symbolic::buildCircuit(design, rules);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.file, 0, 0, e.what());
  }
  const bool binary = !o.output.empty() && !o.ascii &&
                      !(o.output.size() >= 4 && o.output.substr(o.output.size() - 4) == ".aag");
  const std::string comment = "cairn safety circuit, encoding 1\nrules " + rules + "\ndesign " +
                              verifier::symbolic::designHash(design) + " (" +
                              std::to_string(design.size()) +
                              " cells)\noutput bad = dead end | blocked | trapped\n";
  const std::string text = circuit.aig.toAiger(binary, comment);
  if (o.output.empty())
    std::cout << text << std::flush;
  else
    writeOutputFile(o.output, text);
  return kHolds;
}

const CommandRegistration registration(62, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<ExportAigerOptions>();
  auto* sub = app.add_subcommand(
      "export-aiger",
      "Write the design and rule set as an AIGER safety circuit (output `bad`: dead end, blocked "
      "or trapped), for ABC and other hardware model checkers. Exit 0 written, 2 input error.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules,
                  "rule set: adjacent, physical, row, alg2, alg2-fixed or alg1 (an "
                  "over-approximation of Alg 1's sites: a proof holds for alg1, a "
                  "counterexample may not)")
      ->required();
  sub->add_option("--variant", o->variant, "Alg 1 variant for --rules alg1: 1A, 1B (default), 1C");
  sub->add_option("-o,--output", o->output,
                  "write to this file (binary AIGER unless it ends in .aag) instead of stdout "
                  "(ASCII)");
  sub->add_flag("--ascii", o->ascii, "write ASCII AIGER (aag) to OUT as well");
  return [o] { return runExportAiger(*o); };
});

}  // namespace
}  // namespace cairn::tools
