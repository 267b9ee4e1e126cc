#pragma once
// Rendering verification results (verifier/Explorer.h) and replays (verifier/Replay.h) for people
// and for tools. Text draws the design and the violating partial structure with drawGrid, blocks
// numbered by the step that attached them; JSON carries SPEC §4's verify fields and more.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geometry/Cell.h"
#include "geometry/ShapeMap.h"
#include "verifier/DirectedSearch.h"
#include "verifier/DistributedSearch.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"

namespace cairn::reports {

// Designs larger than this are summarised without pictures.
inline constexpr int kMaxVerifyDrawnWidth = 100;
inline constexpr int kMaxVerifyDrawnHeight = 60;

// SPEC §4's verify document: rules, states, transitions, verdict, violations, counterexample
// (kind, trace; plus cells, structure and every violation of the final state); plus
// protocol_states, layers, layer_states, elapsed_seconds, explore_all, limit (SPEC §4.1: null,
// or "states", "memory", "time", "interrupted") and limit_detail (null, or {"option", "layer",
// "states"}: the option that stopped the search, at which layer, after how many states) and
// symmetry (null, or for a symmetry-reduced run {"order", "generators", "elements",
// "states_explored", "protocol_states_explored", "transitions_explored", "violations_explored",
// "layer_states_explored"}: the canonical states searched, while the fields above keep the
// unreduced counts they stand for). The
// same command gives the same bytes whatever the thread count, but for elapsed_seconds: memory
// figures, which depend on threads and the allocator, are in resourcesJson.
nlohmann::json verificationJson(const verifier::Verification& v, bool exploreAll);

// The document of an explicit-engine run of one design and marker: verificationJson with
// "engine": "explicit" and "variant" (the Alg 1 variant in force, or null).
nlohmann::json explicitVerificationJson(const verifier::Verification& v, bool exploreAll,
                                        const std::string& variant);

// The document of an answer the portfolio's searches gave (verifier/symbolic/Portfolio.h):
// explicitVerificationJson, and when the directed search answered, "engine": "directed" and
// "directed": {"walks", "attachments", "seconds"} (its counterexample is marked not shortest).
nlohmann::json portfolioSearchJson(const verifier::Verification& v, const std::string& variant,
                                   const verifier::DirectedSearchResult* directed);

// {"engine_peak_bytes": the search's own peak, "stored_layer_bytes": its compressed earlier
// layers}, for `verify --resources`.
nlohmann::json resourcesJson(const verifier::Verification& v);

// `verify --mpi`'s `mpi` object: how the ranks shared the search (verifier/DistributedSearch.h).
nlohmann::json distributedJson(const verifier::Verification& v,
                               const verifier::DistributedStats& cost);
// `verify --checkpoint/--resume`'s `checkpoint` object: the file written ("" none), how many
// times, the file resumed from ("" none) and the layer the run continued at.
nlohmann::json checkpointJson(const std::string& file, const std::string& resumedFrom,
                              const verifier::DistributedStats& cost);

// How verify was asked, beyond the rule set: what the header names and the replay command repeats.
struct VerifyAsked {
  std::string marker;   // the --marker value as typed ("3,3"), empty for the file's own marker
  std::string variant;  // the Alg 1 variant in force ("1B" when --variant was not given), or empty
};

// The summary, and for a counterexample the design, the numbered trace, the violating partial
// structure, the violation in words and the exact `cairn replay` command that shows it again.
std::string verificationText(const std::string& file, const geometry::ShapeMap& design,
                             const verifier::Verification& v, bool exploreAll,
                             const VerifyAsked& asked = {});

// The rule set's name with its variant, "alg1 (1B)", or the name alone.
std::string rulesLabel(const std::string& rules, const std::string& variant);

// The exact command that replays `v`'s counterexample (empty without one).
std::string replayCommand(const std::string& file, const verifier::Verification& v,
                          const VerifyAsked& asked = {});
// The program the printed hints run ("replay it: ...", "check it: ..."): "cairn" unless the front
// end names how the binary was run (tools/main.cpp: the path typed, when it was run by a path),
// so that a hint pasted back into the shell runs this very binary. Pages keep "cairn".
void setProgramName(std::string name);
// `command` ("cairn replay ...") with its leading "cairn" as the program was run.
std::string asTyped(const std::string& command);

// The same for any attachment sequence under the rule set `rules` (a plan's dead end).
std::string replayCommand(const std::string& file, const std::string& rules,
                          const std::vector<geometry::Cell>& trace, const VerifyAsked& asked = {});

// One marker position of --all-markers.
struct MarkerRun {
  geometry::Cell marker;      // in the file's marker frame
  geometry::ShapeMap design;  // the design re-expressed with this marker at (0, 0)
  std::optional<verifier::Verification> result;  // empty when the rule set cannot be built
  std::string skipped;                           // why, when result is empty
};

// The overall verdict of several markers: counterexample if any has one, else incomplete if any
// is, else correct.
verifier::Verdict combinedVerdict(const std::vector<MarkerRun>& runs);

// verify's document with totals over the markers (the counterexample is the first failing
// marker's, with its "marker"), plus "markers": [{"marker", "verdict", "states", "transitions",
// "protocol_states", "counterexample", "limit"} or {"marker", "verdict": "skipped", "reason"}].
// And "variant": the Alg 1 variant in force, or null.
nlohmann::json allMarkersJson(const std::string& rules, const std::vector<MarkerRun>& runs,
                              bool exploreAll, const std::string& variant);
std::string allMarkersText(const std::string& file, const std::string& rules,
                           const std::vector<MarkerRun>& runs, bool exploreAll,
                           const std::string& variant = "");

// {"rules", "trace_length", "steps": [{"step", "cell", "allowed", "reason", "violations"}],
//  "refused": null |
//  {"step", "cell", "reason"}, "structure", "complete", "violations": [{"kind", "cells"}]}
nlohmann::json replayJson(const std::string& rules, const verifier::ReplayResult& r);
// Every step with the partial structure after it, the refused step and why, and the final
// structure's violations.
std::string replayText(const std::string& file, const std::string& rules,
                       const geometry::ShapeMap& design, const verifier::ReplayResult& r);

}  // namespace cairn::reports
