#include "verifier/symbolic/CertificateChecker.h"

#include "verifier/symbolic/SiteSplit.h"

namespace cairn::verifier::symbolic {

CertificateChecker::CertificateChecker(const geometry::ShapeMap& design, std::string_view rules,
                                       const Circuit& circuit)
    : design_(design), circuit_(circuit) {
  // Only an over-approximating encoder can over-approximate more; the protocols are asked site
  // by site, which takes no coarse circuit.
  if (!circuit.protocol && circuit.overApproximate) {
    coarse_ = buildCircuit(design, rules, nullptr, true);
    if (!coarse_->coarser) coarse_.reset();
  }
}

CertificateCheck CertificateChecker::check(const Invariant& inv, Deadline& deadline,
                                           unsigned threads) const {
  if (circuit_.protocol) return checkInvariantSiteBySite(circuit_, design_, inv, deadline, threads);
  return checkInvariant(circuit_, design_, inv, deadline, coarse_ ? &*coarse_ : nullptr);
}

}  // namespace cairn::verifier::symbolic
