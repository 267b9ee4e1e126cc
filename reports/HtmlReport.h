#pragma once
// The self-contained HTML report of `cairn report`: one page a designer can open offline, with the
// design drawn in the paper's colours, its validation problems, and for each rule set the verdict,
// a plot of reachable states per layer and the counterexample drawn step by step.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/Validation.h"
#include "planner/BuildPlan.h"
#include "planner/RobotVerifier.h"
#include "planner/SwarmView.h"
#include "reports/SimulateReport.h"
#include "verifier/Explorer.h"

namespace cairn::reports {

// One algorithm's runs on the design, for the simulation section.
struct SimulationSection {
  std::string algorithm;  // "1A", "1B", "1C", "2"
  std::string skipped;    // why it was not simulated (the design is invalid for it), or empty
  SimulationSummary summary;
  // The first run, for the player that the page's script draws: the blocks in the order they
  // were attached (misplaced ones included), and some ticks with how many blocks stood then and
  // where the robots were. Data, not pictures, so that a 400-cell build stays a few kilobytes.
  std::vector<geometry::Cell> order;
  std::vector<std::uint64_t> frameTicks;
  std::vector<std::size_t> frameBlocks;                      // per frame: a prefix of `order`
  std::vector<std::vector<planner::RobotMark>> frameRobots;  // per frame
  // Alg 2 only (empty otherwise): per frame, the face states of its blocks in `order`'s order,
  // each east, north, west, south as planner::SwarmView::faces has them.
  std::vector<std::vector<std::array<std::uint8_t, 4>>> frameFaces;
};

// One algorithm's robot-level verification for any number of robots (planner/AnyRobotsSearch.h).
struct RobotLevelSection {
  std::string algorithm;  // "1A", "1C", "2"
  std::string skipped;    // why it was not run (the design is invalid for it), or empty
  planner::RobotVerification result;
};

// How a verification was decided and how the page should read it.
struct VerificationSource {
  std::string engine;     // "explicit", "induction", "pdr", "bmc": the engine that answered
  std::string reason;     // a symbolic engine's word on why it gave no answer, or ""
  // A symbolic engine's own figures as `verify` prints them ("378 invariant clauses", "4
  // steps"), or "".
  std::string detail;
  bool baseline = false;  // a known-unsafe reference rule set (verifier/RuleSet.h)
};

// The report model: everything the page shows, computed elsewhere (tools/CmdReport.cpp).
struct DesignReport {
  std::string file;
  const geometry::ShapeMap* design = nullptr;
  geometry::ValidationReport validation;
  std::vector<verifier::Verification> verifications;
  std::vector<std::string> variants;  // per verification: the Alg 1 variant in force, or ""
  std::vector<VerificationSource> sources;     // per verification (absent: explicit, no baseline)
  std::vector<SimulationSection> simulations;  // empty: the section says it was not asked
  // Empty: no robot-level section (it is asked for with `report --robots-any`).
  std::vector<RobotLevelSection> robotLevel;
  std::optional<planner::BuildPlan> plan;
  std::string planSkipped;  // why there is no plan, when there is none
  std::vector<std::string> commands;  // the exact commands that reproduce every figure
};

// A complete HTML document (inline CSS, SVG and one small script; no external references), with
// sections id="validation", "verification", "simulation", "plan" and "reproduce" (and
// "robot-level" when the report holds robot-level runs). Well-formed
// XML as well as HTML, so that any XML parser can check it.
std::string renderHtml(const DesignReport& report);

// One row of the index of several reports.
struct IndexEntry {
  std::string file;   // the design's file
  std::string page;   // the page, relative to the index
  std::string name;
  std::size_t cells = 0;
  bool valid = false;
  std::vector<std::pair<std::string, std::string>> verdicts;  // rule set -> verdict
  std::vector<std::string> baselines;  // those of the rule sets that are baselines
  std::string plan;   // "8 rounds", "failed", "-"
  std::string thumbnail;  // a small <svg> of the design
};

// index.html: a table sortable by clicking its headers, one row per page, with thumbnails.
std::string renderIndex(const std::vector<IndexEntry>& entries);
// The index's picture of a design: its cells dark on a light ground, scaled so that the larger
// side is about 96 px (a site at least 2 px), the marker red. Light, so that the space a design
// leaves empty (a U's inside) reads as background and the shape as the figure.
std::string designThumbnailSvg(const geometry::ShapeMap& d);

// The design: blocks white, the marker ringed, cells of validation problems red.
std::string designSvg(const geometry::ShapeMap& design, const geometry::ValidationReport& v);
// A counterexample's final partial structure: blocks numbered by attachment step, the cells of
// the violation red, the design sites still to fill grey.
std::string counterexampleSvg(const geometry::ShapeMap& design, const verifier::Counterexample& c);
// Bars of distinct partial structures per layer (number of blocks), on a log scale whose
// gridlines are the powers of ten the bars are measured against; both axes labelled.
std::string layerPlotSvg(const std::vector<std::uint64_t>& layerStates);
// The height in pixels of a bar of `n` states when the plot's tallest bar has `top` states and
// the plot is `height` pixels: log10(n) against the decades 1e0 .. 1e(ceil log10 top).
double layerBarHeight(std::uint64_t n, std::uint64_t top, int height);
// Grouped bars per algorithm: mean perimeter steps and mean maximum attachment sites (Fig. 7's
// two quantities for this one design), each on its own labelled axis.
std::string algorithmChartSvg(const std::vector<SimulationSection>& sims);

}  // namespace cairn::reports
