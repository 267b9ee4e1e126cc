#pragma once
// Re-applying a trace of attachments under a rule set (`cairn replay`): each step must be a site
// the rule set permits at that point; the first that is not is named with the rule set's reason.
// The properties of SPEC §3 are checked after every step, so a counterexample replays to its
// violation.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/Property.h"
#include "verifier/RuleSet.h"
#include "verifier/Violation.h"

namespace cairn::verifier {

struct ReplayStep {
  geometry::Cell cell;
  bool allowed = false;
  std::string reason;                // why not, when !allowed ("" if the rule set gives none)
  std::vector<Property> violations;  // of the structure after the step (allowed steps only)
};

struct ReplayResult {
  std::size_t traceLength = 0;  // steps in the trace given
  // Every step up to and including the first refused one.
  std::vector<ReplayStep> steps;
  std::optional<std::size_t> refused;     // index into steps of the refused step
  std::vector<geometry::Cell> structure;  // the final partial structure, row-major
  std::vector<Violation> violations;      // of the final partial structure
  bool complete = false;                  // the final structure is the whole design
};

// Parses "x,y" (two integers, spaces allowed around each). nullopt when malformed.
std::optional<geometry::Cell> parseCell(std::string_view text);
// Parses a trace "x,y x,y ..." (cells separated by whitespace; also the JSON-like
// "[[x, y], [x, y]]" and "(x, y) (x, y)" forms that cairn prints). Throws std::invalid_argument
// naming the first malformed element.
std::vector<geometry::Cell> parseTrace(std::string_view text);

// \pre rules was built for `design`. Throws std::invalid_argument naming the step (1-based) when
// a cell of the trace is not a design cell, is the marker, or appears twice: such a trace is
// malformed rather than refused.
ReplayResult replay(const geometry::ShapeMap& design, const RuleSet& rules,
                    const std::vector<geometry::Cell>& trace);

}  // namespace cairn::verifier
