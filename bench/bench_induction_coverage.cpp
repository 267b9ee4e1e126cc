// How much of what explicit search proves the induction engine proves too, on every design of
// a few cells with the marker at every cell: for each free polyomino of N cells (geometry/
// Polyominoes.h), each marker and each rule set given, the explicit verdict (verifier::
// exploreCompact) against verifier::symbolic::proveByInduction. Induction must never prove a
// rule set that has a counterexample (that would be a soundness bug: exit 1); where explicit
// search says correct and induction does not prove, the first few positions are printed.
//
// Usage: bench_induction_coverage MIN MAX RULES[,RULES...] [all|hole-free] [PRINT]
// (PRINT: how many unproved positions to print per size and rule set, default 3).

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/Polyominoes.h"
#include "geometry/ShapeMap.h"
#include "verifier/CompactSearch.h"
#include "verifier/RuleSet.h"
#include "verifier/symbolic/Circuit.h"
#include "verifier/symbolic/Induction.h"

using namespace cairn;

namespace {

std::string drawing(const geometry::ShapeMap& design) {
  const geometry::Box b = design.bounds();
  std::string s;
  for (int y = b.maxY; y >= b.minY; --y) {
    s += "    ";
    for (int x = b.minX; x <= b.maxX; ++x)
      s += x == 0 && y == 0 ? 'M' : design.contains({x, y}) ? '#' : '.';
    s += "\n";
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_induction_coverage MIN MAX RULES[,RULES...] [all|hole-free] [PRINT]\n");
    return 2;
  }
  const int lo = std::atoi(argv[1]), hi = std::atoi(argv[2]);
  std::vector<std::string> rules;
  std::stringstream list(argv[3]);
  for (std::string r; std::getline(list, r, ',');) rules.push_back(r);
  const auto holes = argc > 4 && std::string(argv[4]) == "hole-free" ? geometry::HoleClass::HoleFree
                                                                      : geometry::HoleClass::All;
  const int print = argc > 5 ? std::atoi(argv[5]) : 3;
  bool unsound = false;
  for (const std::string& r : rules) {
    const verifier::RuleSetInfo& info = verifier::ruleSetNamed(r);
    for (int n = lo; n <= hi; ++n) {
      std::size_t positions = 0, correct = 0, proved = 0, wrong = 0;
      int printed = 0;
      geometry::forEachFreePolyomino(n, holes, [&](const std::vector<geometry::Cell>& cells) {
        for (const geometry::Cell m : cells) {
          std::vector<geometry::Cell> rel;
          for (const geometry::Cell c : cells) rel.push_back({c.x - m.x, c.y - m.y});
          const geometry::ShapeMap design(rel);
          ++positions;
          const auto ruleSet = info.make(design, "");
          verifier::SearchOptions options;
          const verifier::Verification v = verifier::exploreCompact(design, *ruleSet, r, options);
          verifier::symbolic::Deadline deadline(60);
          const auto circuit = verifier::symbolic::buildCircuit(design, r);
          const auto ind = verifier::symbolic::proveByInduction(circuit, design, deadline);
          const bool isProved = ind.status == verifier::symbolic::InductionResult::Status::Proved;
          if (v.verdict == verifier::Verdict::Correct) {
            ++correct;
            if (isProved) {
              ++proved;
            } else if (printed < print) {
              ++printed;
              std::printf("  %s, %d cells, not proved: %s\n%s", r.c_str(), n, ind.reason.c_str(),
                          drawing(design).c_str());
            }
          } else if (isProved) {
            ++wrong;
            unsound = true;
            std::printf("  UNSOUND: %s proved with a counterexample\n%s", r.c_str(),
                        drawing(design).c_str());
          }
        }
      });
      std::printf("%s %d cells: %zu positions, %zu correct (explicit), %zu of them proved by "
                  "induction, %zu proofs of a rule set with a counterexample\n",
                  r.c_str(), n, positions, correct, proved, wrong);
      std::fflush(stdout);
    }
  }
  return unsound ? 1 : 0;
}
