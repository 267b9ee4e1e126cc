#include "verifier/rules/Alg2Fixed.h"

#include "verifier/rules/Alg2.h"

namespace cairn::verifier {

RuleSetInfo alg2FixedRuleSet() {
  return {"alg2-fixed",
          "Alg 2's block protocol, except that a face copying f from a face that borders a "
          "design-empty site starts open (a new run)",
          "Section IV-D, Alg. 2, corrected (docs/rules-alg1-alg2.md)",
          [](const geometry::ShapeMap& design, std::string_view) {
            return makeAlg2(design, Alg2Variant::Fixed);
          }};
}

}  // namespace cairn::verifier
