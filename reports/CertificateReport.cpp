#include "reports/CertificateReport.h"

#include <sstream>

#include "reports/JsonCells.h"

namespace cairn::reports {

namespace sym = verifier::symbolic;

namespace {

// The failing clause as the certificate writes it, and its line ("" and 0 when no clause fails).
std::pair<std::string, std::size_t> failingClause(const geometry::ShapeMap& design,
                                                  const sym::ParsedCertificate& cert,
                                                  const sym::CertificateCheck& check) {
  std::string text;
  if (!check.clause) return {text, 0};
  for (sym::Term t : cert.invariant.clauses[*check.clause])
    text += (text.empty() ? "" : " ") + sym::termText(design, cert.invariant, t);
  return {text, cert.clauseLines[*check.clause]};
}

}  // namespace

nlohmann::json certificateCheckJson(const geometry::ShapeMap& design,
                                    const sym::ParsedCertificate& cert, const std::string& rules,
                                    const sym::CertificateCheck& check) {
  const auto [clauseText, line] = failingClause(design, cert, check);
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
    doc["state"] = cellsJson(check.state);
    doc["site"] = check.site ? cellJson(*check.site) : nlohmann::json(nullptr);
    doc["bad_kind"] =
        check.badKind.empty() ? nlohmann::json(nullptr) : nlohmann::json(check.badKind);
  }
  return doc;
}

std::string certificateCheckText(const std::string& file, const geometry::ShapeMap& design,
                                 const sym::ParsedCertificate& cert, const std::string& rules,
                                 const sym::CertificateCheck& check) {
  const auto [clauseText, line] = failingClause(design, cert, check);
  std::ostringstream out;
  if (check.holds) {
    out << "the certificate holds: " << cert.invariant.clauses.size() << " clauses ("
        << cert.invariant.defs.size() << " definitions) are satisfied by the marker alone, "
        << "preserved by every " << rules << " step and exclude every dead end, blocked "
        << "site and trapped site, so " << rules << " is correct on " << file << "\n";
    return out.str();
  }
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
  return out.str();
}

nlohmann::json certificateStoppedJson(bool interrupted) {
  return {{"holds", nullptr},
          {"verdict", "incomplete"},
          {"limit", interrupted ? "interrupted" : "time"}};
}

std::string certificateStoppedText(bool interrupted) {
  return interrupted ? "incomplete: interrupted\n" : "incomplete: stopped by --time-limit\n";
}

}  // namespace cairn::reports
