#pragma once
// Rendering a build plan (`cairn plan`): text, the JSON of SPEC §4, and an SVG of the structure,
// the schedule (blocks numbered and coloured by round) and the drop paths with the robot's
// footprint at each drop pose. Also the partial order of a rule set as Graphviz DOT and as an SVG
// drawing layered by longest chain.

#include <nlohmann/json.hpp>
#include <string>

#include "geometry/ShapeMap.h"
#include "planner/BuildPlan.h"
#include "reports/VerifyReport.h"
#include "planner/PartialOrder.h"

namespace cairn::reports {

// SPEC §4 plan: {"rules", "rounds", "drops": [{"site", "round", "ok", "path_length"}, ...]} and
// extras: robots, complete, optimal, method, lower_bound, note, schedule, planning_seconds,
// failure (null or {"kind", "message", "structure"}), robot (the model's JSON form); per drop
// also failure, reason, planning_seconds, path ([[x, y, yaw], ...]) and structure_blocks.
nlohmann::json planJson(const planner::BuildPlan& plan);
// The same with "partial_order": {"complete", "states", "protocol_states", "pairs",
// "reduction_edges"} when `order` is given.
nlohmann::json planJson(const planner::BuildPlan& plan, const planner::PartialOrder* order);

// A plan cut short by an interrupt (verifier/Interrupt.h): {"file", "rules", "verdict":
// "incomplete", "limit": "interrupted", "drops_planned"}; a cut plan would read as failed drops.
nlohmann::json interruptedPlanJson(const std::string& file, const std::string& rules,
                                   std::size_t dropsPlanned);

// The verdict first, the schedule as a grid of round glyphs (reports/GridText.h's stepGlyph,
// with its legend), a table of drops and the verdict again. `file` names the design.
// A dead end the schedule reached is printed as a counterexample with its `cairn replay` line,
// which takes the marker and Alg 1 variant the plan was asked with from `asked`.
std::string planText(const std::string& file, const geometry::ShapeMap& design,
                     const planner::BuildPlan& plan, const VerifyAsked& asked = {});
// The same followed by a line on the partial order when `order` is given.
std::string planText(const std::string& file, const geometry::ShapeMap& design,
                     const planner::BuildPlan& plan, const planner::PartialOrder* order,
                     const VerifyAsked& asked = {});

// One self-contained <svg> document.
std::string planSvg(const geometry::ShapeMap& design, const planner::BuildPlan& plan);

// The transitive reduction as a Graphviz digraph; nodes are labelled "(x, y)" and named n<i> by
// row-major index; an incomplete enumeration is said in a comment and the graph label.
std::string partialOrderDot(const planner::PartialOrder& order, const std::string& title);

// The transitive reduction drawn top-down, one row per longest-chain layer.
std::string partialOrderSvg(const planner::PartialOrder& order, const std::string& title);

// A plan's verdict as its headline word: "ok", "FAILED" (shown impossible) or "incomplete" (out
// of states or drop time; see planner::PlanOutcome).
std::string_view planVerdictWord(const planner::BuildPlan& plan);
// The sentence that ends an incomplete plan's text: what ran out and what to raise.
std::string planBudgetAdvice(const planner::BuildPlan& plan);

// The glyph of a round number in planText's grid.
char roundGlyph(std::size_t round);

}  // namespace cairn::reports
