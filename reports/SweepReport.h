#pragma once
// Rendering a sweep (verifier/Sweep.h): the table for people, SPEC §4's sweep document, the CSV,
// the .shape file of a failing design with its counterexample in comments, its SVG picture, and
// the rows read back from JSON (the checkpoint `cairn sweep --out` resumes from).

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "verifier/Sweep.h"

namespace cairn::reports {

// One size: SPEC §4's cells, designs, markers, counterexamples, plus designs_total, complete,
// buildable, orientations, markers_raw, states, max_states, transitions, correct, incomplete,
// violations {dead_end, blocked, trapped} (failing classes by the violation named),
// counterexamples_raw, failing_designs, buildable_failing_designs, buildable_counterexamples,
// cpu_seconds, wall_seconds, and first_failure (null, or the first failing design in enumeration
// order with its shortest counterexample: design, design_cells, orientation, marker, marker_edge,
// kind, trace, violation_cells).
nlohmann::json sweepRowJson(const verifier::SweepRow& row);
// The inverse of sweepRowJson. Throws nlohmann::json::exception on a malformed document.
verifier::SweepRow sweepRowFromJson(const nlohmann::json& j);

// {"rules": label, "holes": bool, "sizes": [row, ...]}.
nlohmann::json sweepJson(const std::string& label, bool holes,
                         const std::vector<verifier::SweepRow>& rows);

// How a sweep stopped early, in words: "interrupted at 9 cells after 12 designs of that size (of
// 1285); sizes 1 to 8 are complete" (or "stopped by --time-limit ..."); "" when it did not stop.
std::string sweepStopped(const verifier::SweepResult& result, int minCells);

// `sweep --mpi`'s `mpi` object: how the ranks shared the designs.
nlohmann::json sweepDistributionJson(const verifier::SweepDistribution& d);

// SPEC §4's sweep document of a whole run: sweepJson for one rule set, or {"sweeps": [...]} for
// several, with min_cells, max_cells, complete, limit, limit_detail (null, or {"cells",
// "designs_done", "message": sweepStopped}), "verdict": "incomplete" when stopped, run_seconds.
nlohmann::json sweepDocument(const std::vector<std::string>& labels, bool holes,
                             const verifier::SweepResult& result, int minCells, int maxCells);

// The table: one line per rule set and size; the last column is the CPU time of that rule set
// (summed over threads).
std::string sweepTable(const std::vector<std::string>& labels,
                       const std::vector<std::vector<verifier::SweepRow>>& rows);

// The same figures as CSV, one line per rule set and size, with a header line; the last two
// columns, files_written and files_not_written, count the failing designs `cairn sweep --out`
// wrote as .shape files under a cap of `maxFiles` per rule set and size (0: no cap).
std::string sweepCsv(const std::vector<std::string>& labels,
                     const std::vector<std::vector<verifier::SweepRow>>& rows,
                     std::uint64_t maxFiles);

// `cairn sweep --out` writes the first `maxFiles` failing designs of each rule set and size (in
// enumeration order) as .shape files, every one when maxFiles is 0: how many that is for `row`.
inline std::uint64_t failingFilesWritten(const verifier::SweepRow& row, std::uint64_t maxFiles) {
  return maxFiles == 0 ? row.failingDesigns : std::min(row.failingDesigns, maxFiles);
}

// A failing design as a .shape file: comment lines naming the rule set, the violation, how many
// of its classes fail (and which markers, in this file's frame, as `--marker X,Y`), and the
// `cairn replay` line of the shortest counterexample (with `file` as the path), then the design
// in the orientation of that counterexample with its marker (and marker-edge for 1A).
std::string failingShapeText(const verifier::SweepRules& rules, int cells, std::uint64_t index,
                             const std::vector<geometry::Cell>& design, bool buildable,
                             const verifier::DesignOutcome& outcome, const std::string& file);

// The shortest counterexample of a failing design drawn: blocks numbered by attachment step, the
// marker ringed, sites still to fill grey, the cells the violation names red; caption given.
std::string failureSvg(const std::vector<geometry::Cell>& design,
                       const verifier::SweepFailure& failure, const std::string& caption);
// failureSvg of a row's first failure, captioned with the rule set's label, the size, the
// violation and the trace's length. \pre row.firstFailure
std::string firstFailureSvg(const std::string& label, const verifier::SweepRow& row);

}  // namespace cairn::reports
