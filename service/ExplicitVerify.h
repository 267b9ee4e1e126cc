#pragma once
// Explicit verification of a rule set on a design (verifier/Explorer.h) as a request runs it:
// the memory and thread defaults, the symmetry reduction, and every marker in turn.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "reports/VerifyReport.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"

namespace cairn::service {

// --max-memory, or by default a share of what the machine (or its cgroup, or ulimit) allows, so
// that a search ends with an answer instead of the OOM killer.
std::uint64_t memoryLimit(const std::string& option);

// memoryLimit for one of `ranksOnThisMachine` MPI ranks that share a machine: the default share
// is divided among them, while an explicit --max-memory is each rank's own.
std::uint64_t rankMemoryLimit(const std::string& option, unsigned ranksOnThisMachine);

// The search threads for --threads N: N, or by default 2 (fewer on a machine with one core).
unsigned searchThreads(unsigned requested);

// verifier::explore of `design` under `rules` (built from `info` and `variant`); with `symmetry`
// the reduced search (verifier/DesignSymmetry.h), with a note on stderr when the design has no
// symmetry the rule set respects, so that the run is in fact unreduced. A design too large for
// the verifier is an InputError of `file`; `where` follows the file's name in messages
// (" (marker (1, 2))").
verifier::Verification exploreDesign(const geometry::ShapeMap& design,
                                     const verifier::RuleSet& rules,
                                     const verifier::RuleSetInfo& info, const std::string& variant,
                                     const verifier::SearchOptions& options,
                                     const std::string& file, bool symmetry,
                                     const std::string& where = {});

// verify --all-markers: exploreDesign with every design cell as the marker in turn, sharing one
// memory pool so that pages touched by one run are reused by the next; a cell where the rule set
// cannot be built is skipped with the reason. `search`'s time limit covers all markers.
// `beforeEach`, when set, adjusts a marker's options first (its progress line).
std::vector<reports::MarkerRun> exploreAllMarkers(
    const geometry::ShapeMap& design, const verifier::RuleSetInfo& info, const std::string& variant,
    verifier::SearchOptions search, const std::string& file, bool symmetry,
    const std::function<void(geometry::Cell, verifier::SearchOptions&)>& beforeEach = {});

}  // namespace cairn::service
