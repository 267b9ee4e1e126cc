#pragma once
// The progress line of a layered search (verify, report): layer i of at most |S| - 1, states,
// rate, memory and, once the layers seen allow it, the estimated states in all and the time
// left (verifier/SearchEstimate.h). When the estimate misses a limit by a wide margin, one
// warning says early that the search will probably stop without an answer, and what to try
// instead.

#include <functional>
#include <string>

#include "verifier/SearchTypes.h"

namespace cairn::tools {

struct SearchProgressSetup {
  std::string command = "verify";  // "cairn <command>: ..."
  std::string prefix;              // before "layer", e.g. "marker (1, 0): "
  std::size_t lastLayer = 0;       // design cells - 1
  // The limits the search runs under (0: none), to compare the estimate with.
  std::uint64_t maxStates = 0, maxMemoryBytes = 0;
  double timeLimitSeconds = 0;
  bool defaultMemoryLimit = true;  // maxMemoryBytes is the default share, not --max-memory
  // What to try instead, ending the warning: e.g. "try --engine induction or --engine pdr".
  std::string instead;
};

// A callback for SearchOptions::progress. Copies share one line and one warning.
std::function<void(const verifier::SearchProgress&)> searchProgressLine(SearchProgressSetup setup);

// Human sizes for progress and warnings: "13 M", "2.1 G", "4e+15"; "512 MB", "3.2 TB".
std::string roughCount(double n);
std::string roughBytes(double bytes);

}  // namespace cairn::tools
