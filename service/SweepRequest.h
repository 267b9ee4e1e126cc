#pragma once
// What `cairn sweep` does besides its files (--out), its progress lines and its signals: the rule
// sets named by --rules, checked, and the sweep's options. The Python module's sweep() calls it
// too.

#include <string>
#include <vector>

#include "verifier/Sweep.h"

namespace cairn::service {

struct SweepRequest {
  verifier::SweepOptions options;
  std::vector<std::string> labels;  // per rule set: "row", "alg1 (1B)", ...
};

// `rules`: the --rules values, each a comma-separated list; `threads` 0: the default. A bad
// size, an unknown or repeated rule set or a misplaced --variant is an InputError of its option.
SweepRequest sweepRequest(int minCells, int maxCells, const std::vector<std::string>& rules,
                          const std::string& variant, bool holes, unsigned threads,
                          double timeLimit);

}  // namespace cairn::service
