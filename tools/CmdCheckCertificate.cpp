// `cairn check-certificate FILE --rules NAME CERT [--marker X,Y] [--json] [--time-limit SECONDS]`
//
// Re-checks an invariant written by `cairn verify --certificate` (format:
// verifier/symbolic/Invariant.h) with CaDiCaL alone, against the rule set's circuit: the marker
// alone satisfies it, one step from any state satisfying it satisfies it again, and no state
// satisfying it is bad. Exit 0 when all three hold, 1 with the failing clause and a state when
// one does not, 2 for a malformed certificate or one made for another design or rule set, 3 at
// the time limit or on SIGINT/SIGTERM. --marker relocates the marker as `verify --marker` does,
// so that a certificate of such a run names the same design. Without --variant the variant is
// the certificate's (its rules line); a --variant that contradicts it is refused (exit 2).

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "geometry/InputError.h"
#include "reports/CertificateReport.h"
#include "service/BlockingIo.h"
#include "service/ExplicitVerify.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "verifier/Interrupt.h"
#include "verifier/symbolic/CertificateChecker.h"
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
  unsigned threads = 0;
  bool json = false;
};

// A FIFO or a device is waited for interruptibly (service/BlockingIo.h).
std::string readCertificate(const std::string& path) {
  return readWholeFile(path, "the certificate", kMaxCertificateBytes);
}

// The circuit key the certificate is checked against: --rules with --variant, or without
// --variant the certificate's own variant (its rules line, "alg1:1C") when it is one of --rules'.
// A --variant that contradicts the certificate is an InputError of --variant.
std::string checkedRules(const CheckCertificateOptions& o, const sym::ParsedCertificate& cert) {
  const std::string prefix = o.rules + ":";
  const bool sameRuleSet = cert.rules.rfind(prefix, 0) == 0;
  if (o.variant.empty()) return sameRuleSet ? cert.rules : sym::circuitKey(o.rules, "");
  const std::string asked = sym::circuitKey(o.rules, o.variant);
  if (sameRuleSet && cert.rules != asked)
    throw InputError("--variant", 0, 0,
                     o.variant + " contradicts the certificate " + o.certificate +
                         ", which is for " + cert.rules + " (its line " +
                         std::to_string(cert.rulesLine) + "); give --variant " +
                         cert.rules.substr(prefix.size()) + " or leave it out");
  return asked;
}

int runCheckCertificate(const CheckCertificateOptions& o) {
  geometry::ShapeMap design = loadShape(o.file);
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  const sym::ParsedCertificate cert =
      sym::parseCertificate(readCertificate(o.certificate), design, o.certificate);
  // A rule set with variants is checked for one of them (alg1:1B).
  const std::string rules = checkedRules(o, cert);
  if (cert.rules != rules)
    throw InputError(
        o.certificate, static_cast<int>(cert.rulesLine), 0,
        "the certificate is for the rule set '" + cert.rules + "', not '" + rules + "'");
  sym::Circuit circuit;
  try {
    circuit = sym::buildCircuit(design, rules);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.file, 0, 0, e.what());
  }
  const sym::CertificateChecker checker(design, rules, circuit);
  sym::Deadline deadline(o.timeLimit);
  sym::CertificateCheck check;
  try {
    check = checker.check(cert.invariant, deadline, service::searchThreads(o.threads));
  } catch (const std::runtime_error&) {
    // The solver was stopped: by the deadline or by an interruption request (Deadline polls both).
    const bool interrupted = verifier::interruptRequested();
    if (o.json)
      printJson(reports::certificateStoppedJson(interrupted));
    else
      std::cout << reports::certificateStoppedText(interrupted) << std::flush;
    return kLimit;
  }
  if (o.json)
    printJson(reports::certificateCheckJson(design, cert, rules, check));
  else
    std::cout << reports::certificateCheckText(o.file, design, cert, rules, check) << std::flush;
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
                  "Alg 1 variant for --rules alg1: 1A, 1B, 1C, as given to verify (default: the "
                  "certificate's own; one that contradicts it is refused)");
  sub->add_option("--marker", o->marker,
                  "the marker at X,Y of the file's marker-relative coordinates, as given to "
                  "verify --marker");
  sub->add_option("--time-limit", o->timeLimit, "stop (exit 3) after SECONDS")->check(seconds());
  sub->add_option("--threads", o->threads,
                  "threads for the protocols' site-by-site step question (default: 2, or fewer "
                  "cores; with 2 or more, the bad states are asked beside the site codes; the "
                  "answer is the same for any number)")
      ->check(wholeNumber(0, kMaxThreads));
  sub->add_flag("--json", o->json, "print one JSON document");
  return [o] { return runCheckCertificate(*o); };
});

}  // namespace
}  // namespace cairn::tools
