#pragma once
// Small pieces every subcommand uses: loading a shape file, printing the one JSON document.

#include <nlohmann/json.hpp>
#include <string>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "geometry/Algorithm.h"
#include "geometry/ShapeMap.h"
#include "planner/RobotAlgorithms.h"
#include "planner/RobotModel.h"
#include "planner/Simulator.h"
#include "reports/VerifyReport.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"
#include "tools/OutputFile.h"

namespace cairn::tools {

// readShapeFile, with the ShapeMap size limit reported as an InputError of that file; "-" reads
// standard input (named <stdin> in messages).
geometry::ShapeMap loadShape(const std::string& path);
// The name a design is shown under: the path, or "<stdin>" for "-".
inline std::string shownName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// `design` with its marker moved to the cell named by --marker "X,Y"; a malformed value or a
// cell outside the design is an InputError (of --marker, or of `file`).
geometry::ShapeMap relocateMarker(const std::string& file, const geometry::ShapeMap& design,
                                  const std::string& text);

// Commands with a cell limit check it right after parsing, before validating or searching, so that
// a design far too large is refused at once: an InputError of `file` naming `what` and the limit.
void checkCellLimit(const std::string& file, const geometry::ShapeMap& design, std::size_t limit,
                    const std::string& what);

// Commands that work on any design that parses (SPEC §3) warn on stderr when it fails validation
// (for `algorithm`, when given; with `robotWidth` instead of the file's): "cairn: warning: F is
// not a valid design (hole; see `cairn validate`); <doing> it anyway".
void warnIfInvalid(const std::string& file, const geometry::ShapeMap& design, const char* doing,
                   std::optional<geometry::Algorithm> algorithm = std::nullopt,
                   std::optional<double> robotWidth = std::nullopt);

// The rule set named by --rules, with --variant checked against it (alg1 only: 1A, 1B, 1C);
// unknown names and misplaced variants are InputErrors listing what is known.
const verifier::RuleSetInfo& ruleSetByName(const std::string& name, const std::string& variant);

// The robot model of --robot: a JSON file (planner/RobotModel.h), or the paper's ER1 for "" and
// "default".
planner::RobotModel robotModel(const std::string& option);

// The robot algorithm named by --algorithm (planner/RobotAlgorithms.h); an InputError of
// --algorithm listing the known names otherwise.
const planner::RobotAlgorithmInfo& robotAlgorithmByName(const std::string& name);

// The collision semantics of --collisions share|wait (empty: the algorithm's default),
// --drop-on-robot and --ties lowest-id|first (empty: lowest-id); any other --collisions or
// --ties is an InputError.
planner::CollisionSemantics collisionsFor(const planner::RobotAlgorithmInfo& algorithm,
                                          const std::string& collisions, bool dropOnRobot,
                                          const std::string& ties = "");
inline const std::vector<std::string> kCollisionNames = {"share", "wait"};
inline const std::vector<std::string> kTieNames = {"lowest-id", "first"};
// --ties' help, shared by simulate and verify.
inline constexpr const char* kTiesHelp =
    "who attaches when robots that share a site all want it, and which of two Alg 2 robots "
    "whose row-lock requests for one run are both out: lowest-id (the default; the others "
    "back off or are refused) or first (whoever acts first; robot ids then play no part, so "
    "verify --robots --symmetry applies to 1B and 2)";

// The variant in force for `info` (its default when none was given), or "" for a rule set
// without variants.
std::string variantInForce(const verifier::RuleSetInfo& info, const std::string& variant);

// Builds `info` for `design`; a design the rule set cannot take (e.g. 1A without marker-edge, or
// too large) is an InputError of `file`.
std::unique_ptr<verifier::RuleSet> makeRuleSet(const verifier::RuleSetInfo& info,
                                               const geometry::ShapeMap& design,
                                               const std::string& file, const std::string& variant);

// --max-memory, or by default a share of what the machine (or its cgroup, or ulimit) allows, so
// that a search ends with an answer instead of the OOM killer.
std::uint64_t memoryLimit(const std::string& option);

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

// Prints `doc` as the single JSON document on stdout (SPEC §4: nothing else goes there).
void printJson(const nlohmann::json& doc);

// The process's peak resident set so far, in bytes.
std::uint64_t peakRssBytes();

// How a command's one answer goes out (SPEC §4), the same for every command: under --json the
// document, with "file" and "cells" when `file` is set and, with --resources, "peak_rss_bytes"
// added to its "resources"; otherwise the text. Either way on stdout, and only one of the two is
// rendered.
struct Answer {
  bool json = false;
  std::string file;        // empty: no "file"/"cells" fields
  std::size_t cells = 0;
  bool resources = false;  // --resources
};
void emit(const Answer& answer, const std::function<nlohmann::json()>& document,
          const std::function<std::string()>& text);

}  // namespace cairn::tools
