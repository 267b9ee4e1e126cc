#pragma once
// `cairn check-certificate` results: whether an invariant written by `verify --certificate`
// holds on a design (verifier/symbolic/Invariant.h, checkInvariant), as JSON and as text, and
// the report of a check that a limit stopped.

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::reports {

// {"holds", "rules", "version", "clauses", "definitions", "failed"} and, when it does not hold,
// the failing "clause" (as the certificate writes it) and its "line", the "state", the "site"
// attached (step) and the "bad_kind" (bad). `rules` is the circuit key checked ("alg1:1B").
nlohmann::json certificateCheckJson(const geometry::ShapeMap& design,
                                    const verifier::symbolic::ParsedCertificate& cert,
                                    const std::string& rules,
                                    const verifier::symbolic::CertificateCheck& check);
// The same as sentences; `file` names the design.
std::string certificateCheckText(const std::string& file, const geometry::ShapeMap& design,
                                 const verifier::symbolic::ParsedCertificate& cert,
                                 const std::string& rules,
                                 const verifier::symbolic::CertificateCheck& check);

// A check stopped by --time-limit or by an interruption before it answered.
nlohmann::json certificateStoppedJson(bool interrupted);
std::string certificateStoppedText(bool interrupted);

}  // namespace cairn::reports
