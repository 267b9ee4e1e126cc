// Experiment scaffold (replaced below).
#include <catch2/catch.hpp>
#include <cstdio>
#include "geometry/ShapeParser.h"
#include "tests/ShapeLibrary.h"
#include "verifier/DirectedSearch.h"
#include "verifier/RuleSet.h"
using namespace cairn;
using namespace cairn::verifier;
TEST_CASE("experiment", "[exp]") {
  for (const char* f : {"shapes/real-size/u-20x20.shape", "shapes/real-size/spiral-corridor-3-wide-459.shape",
                        "shapes/real-size/spiral-corridor-3-wide-171.shape", "shapes/paper/square-10.shape"}) {
    const auto design = geometry::readShapeFile(test::sourcePath(f));
    const auto rules = ruleSetNamed("alg2").make(design, "");
    DirectedSearchOptions o;
    o.timeLimitSeconds = 20;
    const auto r = searchDirected(design, *rules, o);
    std::printf("%s: verdict %d walks %llu att %llu %.2fs len %zu\n", f, (int)r.verdict,
                (unsigned long long)r.walks, (unsigned long long)r.attachments, r.seconds,
                r.counterexample ? r.counterexample->trace.size() : 0);
  }
}
