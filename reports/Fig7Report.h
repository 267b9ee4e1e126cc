#pragma once
// The reproduction of the paper's Fig. 7 (Sec. V): total perimeter steps and the maximum number
// of simultaneous attachment sites while ten robots build n x n squares with each algorithm,
// averaged over runs. This header defines the experiment's designs and turns the runs' results
// into the CSV, the JSON of SPEC §4, the text table, the two plots and the check of the paper's
// findings. It does not run the simulator (tools/CmdFig7.cpp and bench/ do).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Algorithm.h"
#include "geometry/ShapeMap.h"
#include "planner/Simulator.h"

namespace cairn::reports {

// Where the marker of a square sits. Corner: the north-west (upper-left) corner as in Fig. 3,
// with its distinct edge facing north, out of the shape (what Alg 1A needs). Centre: the site
// (n/2, (n-1)/2) counted from the south-west corner, as in Fig. 6 (the paper: with any but
// identical inert blocks the marker can be in the middle, so construction proceeds on all sides).
enum class Fig7Marker { Corner, Centre };
std::string_view toString(Fig7Marker m);  // "corner", "centre"

// The experiment's default: corner for 1A (it needs a marker edge on the boundary), centre for
// 1B, 1C and 2.
Fig7Marker defaultMarker(geometry::Algorithm a);

// The n x n square with its marker at `m` (marker-relative cells; the corner square carries
// marker-edge = north). \pre n >= 1
geometry::ShapeMap fig7Square(int n, Fig7Marker m);

struct Fig7Settings {
  std::vector<int> sizes;                       // side lengths, in the order reported
  std::vector<geometry::Algorithm> algorithms;  // in the order reported
  int runs = 10;
  int robots = 10;
  std::uint64_t seed = 1;  // run r (0-based) of every size and algorithm uses seed + r
  // When set, the marker for 1B, 1C and 2 (1A always uses the corner).
  std::optional<Fig7Marker> marker;
  Fig7Marker markerFor(geometry::Algorithm a) const;
};

// The runs of one algorithm at one size.
struct Fig7Series {
  int size = 0;
  geometry::Algorithm algorithm = geometry::Algorithm::A1A;
  std::vector<planner::RunResult> runs;
};

struct Fig7Data {
  Fig7Settings settings;
  // The simulation semantics, for the reader: collisions (planner::toString), the Alg 2 protocol.
  std::string semantics;
  // One entry per (size, algorithm) in settings order, size-major.
  std::vector<Fig7Series> series;
  const Fig7Series* find(int size, geometry::Algorithm a) const;
};

struct Summary {
  double mean = 0, sd = 0, min = 0, max = 0;  // sd: sample standard deviation (0 for one run)
};
// All NaN for no values.
Summary summarize(const std::vector<double>& values);

// One of the paper's findings checked against the data. `holds` is empty when the data lack an
// algorithm the finding compares.
struct Finding {
  std::string id;     // "a" .. "e"
  std::string claim;  // the paper's words, shortened
  std::optional<bool> holds;
  std::string detail;  // the figures the verdict rests on
};
std::vector<Finding> checkFindings(const Fig7Data& data);

// The runs whose final structure is not the design: "size 8, 1B, seed 12" each.
std::vector<std::string> incompleteRuns(const Fig7Data& data);

// One row per run: size,algorithm,marker,run,seed,steps,max_sites,ticks,blocks_attached,
// messages,lost_robots,complete,end_reason
std::string fig7Csv(const Fig7Data& data);
// Every mean, sd, min and max below is over the complete runs of its size and algorithm (NaN, in
// JSON null, when none completed); incomplete runs are in the CSV and in incompleteRuns().
//
// SPEC §4's {"sizes", "algorithms": {"1A": {"steps", "max_sites"}, ...}} (means per size), plus
// per algorithm the sd/min/max of both, the mean ticks, the complete count per size and the marker,
// and the settings and findings at the top level.
nlohmann::json fig7Json(const Fig7Data& data);
// The table of means and the findings with PASS/FAIL, for a person.
std::string fig7Text(const Fig7Data& data);
// Fig. 7 left (log y) and right; error bars are min..max over the runs.
std::string fig7StepsSvg(const Fig7Data& data);
std::string fig7SitesSvg(const Fig7Data& data);

}  // namespace cairn::reports
