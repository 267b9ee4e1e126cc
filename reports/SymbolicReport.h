#pragma once
// `cairn verify --engine induction|pdr|auto` results: the explicit engine's report (SPEC §4)
// with the symbolic engine's own fields, and `states` and the other counts null, since no
// symbolic engine counts states.

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeMap.h"
#include "reports/VerifyReport.h"
#include "verifier/Explorer.h"
#include "verifier/symbolic/Engine.h"

namespace cairn::reports {

// verificationJson plus `engine`, `invariant_clauses`, `frames`, `reason`, `certificate`.
nlohmann::json symbolicVerificationJson(const verifier::Verification& v,
                                        const verifier::symbolic::SymbolicOutcome& o,
                                        const std::string& certificate);
std::string symbolicVerificationText(const std::string& file, const geometry::ShapeMap& design,
                                     const verifier::Verification& v,
                                     const verifier::symbolic::SymbolicOutcome& o,
                                     const std::string& certificate, const VerifyAsked& asked = {});

}  // namespace cairn::reports
