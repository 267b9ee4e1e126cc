// `cairn check-certificate FILE --rules NAME CERT [--marker X,Y] [--json] [--time-limit SECONDS]`
//
// Re-checks an invariant written by `cairn verify --certificate` (format:
// verifier/symbolic/Invariant.h) with CaDiCaL alone, against the rule set's circuit: the marker
// alone satisfies it, one step from any state satisfying it satisfies it again, and no state
// satisfying it is bad. Exit 0 when all three hold, 1 with the failing clause and a state when
// one does not, 2 for a malformed certificate or one made for another design or rule set, 3 at
// the time limit or on SIGINT/SIGTERM. --marker relocates the marker as `verify --marker` does,
// so that a certificate of such a run names the same design.

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "geometry/InputError.h"
#include "reports/JsonCells.h"
#include "service/BlockingIo.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "verifier/Interrupt.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::tools {
namespace {

namespace sym = verifier::symbolic;

// Far more than any design within the verifier's limits needs, and bounded so that a device
// that never ends is refused rather than read until memory runs out.
constexpr std::uint64_t kMaxCertificateBytes = std::uint64_t{1} << 30;

struct CheckCertificateOptions {
  std::string file;
  std::string rules;
  std::string variant;
  std::string certificate;
  std::string marker;
  double timeLimit = 0;
  bool json = false;
};

// A FIFO or a device is waited for interruptibly (tools/BlockingIo.h).
std::string readCertificate(const std::string& path) {
  return readWholeFile(path, "the certificate", kMaxCertificateBytes);
}

int runCheckCertificate(const CheckCertificateOptions& o) {
  geometry::ShapeMap design = loadShape(o.file);
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  const sym::ParsedCertificate cert =
      sym::parseCertificate(readCertificate(o.certificate), design, o.certificate);
  // A rule set with variants is checked for one of them (alg1:1B).
  const std::string rules = sym::circuitKey(o.rules, o.variant);
  if (cert.rules != rules)
    throw InputError(o.certificate, static_cast<int>(cert.rulesLine), 0,
                     "the certificate is for the rule set '" + cert.rules + "', not '" + rules +
                         "'" +
                         (cert.rules.find(':') != std::string::npos ? " (give --variant)" : ""));
  sym::Circuit circuit;
  try {
    circuit = sym::buildCircuit(design, rules);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.file, 0, 0, e.what());
  }
  sym::Deadline deadline(o.timeLimit);
  sym::CertificateCheck check;
  try {
    check = sym::checkInvariant(circuit, design, cert.invariant, deadline);
  } catch (const std::runtime_error&) {
    // The solver was stopped: by the deadline or by an interruption request (Deadline polls both).
    const bool interrupted = verifier::interruptRequested();
    if (o.json)
      printJson({{"holds", nullptr},
                 {"verdict", "incomplete"},
                 {"limit", interrupted ? "interrupted" : "time"}});
    else
      std::cout << (interrupted ? "incomplete: interrupted\n"
                                : "incomplete: stopped by --time-limit\n");
    return kLimit;
  }
  std::string clauseText;
  std::size_t line = 0;
  if (check.clause) {
    line = cert.clauseLines[*check.clause];
    for (sym::Term t : cert.invariant.clauses[*check.clause])
      clauseText += (clauseText.empty() ? "" : " ") + sym::termText(design, cert.invariant, t);
  }
  if (o.json) {
    nlohmann::json doc = {
        {"holds", check.holds},
        {"rules", rules},
        {"version", cert.version},
        {"clauses", cert.invariant.clauses.size()},
        {"definitions", cert.invariant.defs.size()},
        {"failed", check.holds ? nlohmann::json(nullptr) : nlohmann::json(check.failed)}};
    if (!check.holds) {
      doc["clause"] = check.clause ? nlohmann::json(clauseText) : nlohmann::json(nullptr);
      doc["line"] = check.clause ? nlohmann::json(line) : nlohmann::json(nullptr);
      doc["state"] = reports::cellsJson(check.state);
      doc["site"] = check.site ? reports::cellJson(*check.site) : nlohmann::json(nullptr);
      doc["bad_kind"] =
          check.badKind.empty() ? nlohmann::json(nullptr) : nlohmann::json(check.badKind);
    }
    printJson(doc);
  } else {
    std::ostringstream out;
    if (check.holds) {
      out << "the certificate holds: " << cert.invariant.clauses.size() << " clauses ("
          << cert.invariant.defs.size() << " definitions) are satisfied by the marker alone, "
          << "preserved by every " << rules << " step and exclude every dead end, blocked "
          << "site and trapped site, so " << rules << " is correct on " << o.file << "\n";
    } else {
      out << "the certificate does not hold: ";
      if (check.failed == "initial")
        out << "the clause on line " << line << " (" << clauseText
            << ") is false for the marker alone\n";
      else if (check.failed == "step")
        out << "the clause on line " << line << " (" << clauseText
            << ") is not preserved: attaching at "
            << (check.site ? geometry::toString(*check.site) : std::string("?"))
            << " to the structure below, which satisfies every clause, falsifies it\n";
      else
        out << "a state satisfying every clause has a " << check.badKind << " violation:\n";
      out << "  structure:";
      for (const geometry::Cell c : check.state) out << " " << geometry::toString(c);
      out << "\n";
    }
    std::cout << out.str() << std::flush;
  }
  return check.holds ? kHolds : kFails;
}

const CommandRegistration registration(64, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<CheckCertificateOptions>();
  auto* sub = app.add_subcommand(
      "check-certificate",
      "Re-check an invariant written by `cairn verify --certificate` with a SAT solver alone: "
      "it holds initially, every step preserves it, and it excludes every bad state. Exit 0 it "
      "holds, 1 it does not (with the clause and a state), 2 input error, 3 time limit.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules, "rule set the certificate was made for")->required();
  sub->add_option("CERT", o->certificate, "certificate file")->required();
  sub->add_option("--variant", o->variant,
                  "Alg 1 variant for --rules alg1: 1A, 1B (default), 1C, as given to verify");
  sub->add_option("--marker", o->marker,
                  "the marker at X,Y of the file's marker-relative coordinates, as given to "
                  "verify --marker");
  sub->add_option("--time-limit", o->timeLimit, "stop (exit 3) after SECONDS")->check(seconds());
  sub->add_flag("--json", o->json, "print one JSON document");
  return [o] { return runCheckCertificate(*o); };
});

}  // namespace
}  // namespace cairn::tools
