#pragma once
// The self-contained HTML report of `cairn report`: one page a designer can open offline, with the
// design drawn in the paper's colours, its validation problems, and for each rule set the verdict,
// a plot of reachable states per layer and the counterexample drawn step by step.

#include <string>
#include <vector>

#include "geometry/ShapeMap.h"
#include "geometry/Validation.h"
#include "verifier/Explorer.h"

namespace cairn::reports {

// The report model: everything the page shows, computed elsewhere.
struct DesignReport {
  std::string file;
  const geometry::ShapeMap* design = nullptr;
  geometry::ValidationReport validation;
  std::vector<verifier::Verification> verifications;
};

// A complete HTML document (inline CSS and SVG, no external references).
std::string renderHtml(const DesignReport& report);

// The design: blocks white, the marker ringed, cells of validation problems red.
std::string designSvg(const geometry::ShapeMap& design, const geometry::ValidationReport& v);
// A counterexample's final partial structure: blocks numbered by attachment step, the cells of
// the violation red, the design sites still to fill grey.
std::string counterexampleSvg(const geometry::ShapeMap& design, const verifier::Counterexample& c);
// Bars of distinct partial structures per layer (number of blocks).
std::string layerPlotSvg(const std::vector<std::uint64_t>& layerStates);

}  // namespace cairn::reports
