#include "reports/SymbolicReport.h"

#include <cstdio>
#include <sstream>

#include "reports/Escape.h"
#include "reports/VerifyReport.h"
#include "reports/Words.h"

namespace cairn::reports {

nlohmann::json symbolicVerificationJson(const verifier::Verification& v,
                                        const verifier::symbolic::SymbolicOutcome& o,
                                        const std::string& certificate) {
  nlohmann::json doc = verificationJson(v, false);
  for (const char* uncounted : {"states", "transitions", "protocol_states", "layers",
                                "layer_states"})
    doc[uncounted] = nullptr;
  doc["violations"] = nullptr;
  doc["engine"] = o.engine;
  doc["invariant_clauses"] =
      o.invariantClauses ? nlohmann::json(*o.invariantClauses) : nlohmann::json(nullptr);
  doc["frames"] = o.frames ? nlohmann::json(*o.frames) : nlohmann::json(nullptr);
  doc["reason"] = o.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.reason);
  doc["certificate"] = certificate.empty() ? nlohmann::json(nullptr) : nlohmann::json(certificate);
  if (v.stats.limit != verifier::Limit::None) {
    doc["limit"] = std::string(limitName(v.stats.limit));
    doc["limit_detail"] = {{"engine", o.engine}};
    // The option whose budget ran out; none for a signal or an engine that ran to its end.
    if (v.stats.limit != verifier::Limit::Interrupted && v.stats.limit != verifier::Limit::Engine)
      doc["limit_detail"]["option"] = "--" + std::string(toString(v.stats.limit));
  }
  return doc;
}

std::string symbolicVerificationText(const std::string& file, const geometry::ShapeMap& design,
                                     const verifier::Verification& v,
                                     const verifier::symbolic::SymbolicOutcome& o,
                                     const std::string& certificate, const VerifyAsked& asked) {
  // The explicit report's first line and counterexample, without its state counts.
  std::istringstream explicitText(verificationText(file, design, v, false, asked));
  std::string first, line, rest;
  std::getline(explicitText, first);
  bool summary = true;
  while (std::getline(explicitText, line)) {
    if (summary && line.rfind("  ", 0) == 0) continue;
    summary = false;
    rest += line + "\n";
  }
  std::ostringstream out;
  out << first << "\n  engine " << o.engine;
  if (o.invariantClauses) out << ", " << *o.invariantClauses << " invariant clauses";
  if (o.frames)
    out << ", " << (o.engine == "bmc" ? plural(*o.frames, "step", "steps")
                                      : plural(*o.frames, "frame", "frames"));
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.2f s", o.seconds);
  out << ", " << secs << " (states not counted)\n";
  if (v.stats.limit != verifier::Limit::None)
    out << "  stopped by " << limitPhrase(v.stats.limit) << "\n";
  if (!o.reason.empty()) out << "  " << o.reason << "\n";
  if (!certificate.empty())
    out << "  certificate written to " << certificate << " (check it: "
        << asTyped("cairn check-certificate " + shellWord(file) + " --rules " + v.rules +
                   (asked.variant.empty() ? "" : " --variant " + asked.variant) +
                   (asked.marker.empty() ? "" : " --marker " + shellWord(asked.marker)) + " " +
                   shellWord(certificate))
        << ")\n";
  out << rest;
  return out.str();
}

}  // namespace cairn::reports
