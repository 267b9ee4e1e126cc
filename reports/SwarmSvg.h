#pragma once
// A snapshot of a multi-robot build (planner::SwarmView) as a self-contained SVG picture in the
// colours of the paper's Figs. 3-6: blocks white, design sites still to fill grey, cells that stay
// empty black, robots carrying blocks brown, Alg 2 face states as coloured bars along the faces.
// Used by `cairn simulate --snapshots DIR` and the Fig. 7 report.

#include <string>

#include "planner/SwarmView.h"

namespace cairn::reports {

// The picture spans the design's bounding box plus a margin of one site, grown to include every
// attached block (misplaced ones too) and every robot. Robots sharing a site are drawn offset so
// each one is visible; lost robots (1B) are drawn distinct (red ring, no fill).
// Elements carry class names a test can count: "block", "robot", "face-bar".
// \pre view.design is non-null; view.faces is empty or has one entry per block
std::string swarmSvg(const planner::SwarmView& view);

}  // namespace cairn::reports
