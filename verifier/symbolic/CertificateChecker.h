#pragma once
// The checker behind `cairn check-certificate`: which questions it asks of which circuit, so that
// every front end checks a certificate the same way.
//
// The protocols' step (their face latches) is asked site by site (SiteSplit.h), on `threads`
// threads: their one monolithic step is slow. Any other rule set is asked by checkInvariant
// (Invariant.h), with consecution asked first of a coarse circuit where the rule set's encoder
// has one (alg1: a shorter look back at the robot's flag, a third less CPU for the whole check
// on the 20 x 20 square; bench/RESULTS.md). Either way the answer, and the clause named, are
// those of the circuit given.

#include <optional>
#include <string_view>

#include "geometry/ShapeMap.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Cnf.h"
#include "verifier/symbolic/Invariant.h"

namespace cairn::verifier::symbolic {

class CertificateChecker {
 public:
  // Builds what the check needs beside `circuit` (buildCircuit(design, rules) of the same design:
  // a coarse circuit, where there is one), before any deadline runs. The design and the circuit
  // must outlive the checker.
  CertificateChecker(const geometry::ShapeMap& design, std::string_view rules,
                     const Circuit& circuit);

  // Whether `inv` holds initially, is preserved by every step and excludes every bad state.
  // Throws std::runtime_error when the deadline (or an interruption request) stops it.
  CertificateCheck check(const Invariant& inv, Deadline& deadline, unsigned threads) const;

 private:
  const geometry::ShapeMap& design_;
  const Circuit& circuit_;
  std::optional<Circuit> coarse_;
};

}  // namespace cairn::verifier::symbolic
