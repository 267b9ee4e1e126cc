#include "verifier/rules/Alg2Fixed.h"

#include "verifier/rules/Alg2.h"
#include "verifier/rules/Alg2Circuit.h"

namespace cairn::verifier {

RuleSetInfo alg2FixedRuleSet() {
  return {.name = "alg2-fixed",
          .description = "Alg 2's block protocol, except that a face copying f from a face that "
                         "borders a design-empty site starts open (a new run)",
          .source = "Section IV-D, Alg. 2, corrected (docs/rules-alg1-alg2.md)",
          .make = [](const geometry::ShapeMap& design,
                     std::string_view) { return makeAlg2(design, Alg2Variant::Fixed); },
          .encodeAttachable = &encodeAlg2Attachable,
          .encodeFaces = &encodeAlg2FixedFaces,
          .circuitGatesPerCell = 42,
          // As alg2's (verifier/rules/Alg2.cpp).
          .symmetries = allSymmetries()};
}

}  // namespace cairn::verifier
