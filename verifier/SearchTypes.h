#pragma once
// Options and outcome of the layered search (verifier/LayeredSearch.h), free of any model type so
// that the facade, the reports and the CLI can use them without instantiating the engine.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace cairn::verifier {

class BlockPool;

// Interrupted: verifier/Interrupt.h was requested (a signal), not a budget. Engine: a symbolic
// engine ran to its own end without an answer (induction's surviving template clauses allow a
// bad state, ABC's PDR gave up), with every budget left: the limit is the method, and another
// --engine or a longer --time-limit may answer.
enum class Limit { None, States, Memory, Time, Interrupted, Engine };

// Each limit's option (without "--"; the one to change for another answer) and its SPEC §4.1
// JSON name, indexed by the enum.
inline constexpr std::array<std::array<std::string_view, 2>, 6> kLimitNames{{
    {"", ""},
    {"max-states", "states"},
    {"max-memory", "memory"},
    {"time-limit", "time"},
    {"interrupted", "interrupted"},
    {"engine", "engine"},
}};

// "max-states", "max-memory", "time-limit", "engine" (the option that was hit or that chose
// the engine), "interrupted"; "" for None.
constexpr std::string_view toString(Limit l) { return kLimitNames[static_cast<std::size_t>(l)][0]; }

// SPEC §4.1's JSON `limit`: "states", "memory", "time", "interrupted", "engine"; "" for None.
constexpr std::string_view limitName(Limit l) { return kLimitNames[static_cast<std::size_t>(l)][1]; }

// What stopped a search, for a sentence "stopped by ...": "--max-states", "an interruption
// (SIGINT/SIGTERM)" or "the engine's method (it ended without an answer)".
inline std::string limitPhrase(Limit l) {
  if (l == Limit::Interrupted) return "an interruption (SIGINT/SIGTERM)";
  if (l == Limit::Engine) return "the engine's method (it ended without an answer)";
  return "--" + std::string(toString(l));
}

struct SearchProgress {
  std::size_t layer = 0;     // the layer being expanded
  std::uint64_t states = 0;  // distinct projections in the layers completed so far
  double seconds = 0;        // since the search started
  std::uint64_t memoryBytes = 0;
  // The distinct projections of each layer completed so far, where the search keeps them (the
  // layered search does; verifier/SearchEstimate.h extrapolates them).
  std::vector<std::uint64_t> layerStates;
};

struct SearchOptions {
  // Keep expanding after the first layer with a violation, to the end of the state space
  // (every reachable state is expanded, violating or not), so that the counts are totals.
  bool exploreAll = false;
  std::uint64_t maxStates = 0;       // 0: no limit; counts distinct projections
  std::uint64_t maxMemoryBytes = 0;  // 0: no limit; the engine's arenas and scratch
  double timeLimitSeconds = 0;       // 0: no limit
  unsigned threads = 2;
  // Called from a search thread at most every progressInterval seconds once the search has run
  // for progressDelay seconds.
  std::function<void(const SearchProgress&)> progress;
  double progressDelay = 1.0;
  double progressInterval = 0.5;
  // Successor bytes written before they are merged into the next layer mid-expansion; 0 means
  // twice the layer being expanded, at least 32 MB. (Tests set it tiny to exercise merging.)
  std::uint64_t successorBudgetBytes = 0;
  // Memory to draw from; the search makes its own when null. Passing one pool to successive
  // searches (--all-markers) reuses pages already touched.
  BlockPool* pool = nullptr;
};

// Counts and verdict material of one search; keys of the counterexample path come separately,
// typed by the model.
struct SearchStats {
  std::uint64_t states = 0;                   // distinct projections (P) in the layers checked
  std::uint64_t protocolStates = 0;           // distinct keys in the layers checked
  std::uint64_t transitions = 0;              // outgoing transitions of the states checked
  std::array<std::uint64_t, 3> violations{};  // states violating each Property, by index
  std::vector<std::uint64_t> layerStates;     // distinct projections per layer checked
  std::size_t layers = 0;                     // layers checked completely
  Limit limit = Limit::None;
  std::size_t limitLayer = 0;  // the layer the limit stopped (not counted in the figures)
  std::uint8_t counterexampleViolations = 0;  // violation mask of the counterexample state
  std::size_t counterexampleLayer = 0;
  // What the states checked stand for: each counted with the size of its orbit under the
  // model's symmetry reduction (verifier/SymmetricModel.h), so that these are the counts the
  // unreduced search gives; equal to the counts above for a model without reduction. Filled by
  // the layered search (verifier/LayeredSearch.h).
  struct Orbits {
    std::uint64_t states = 0, protocolStates = 0, transitions = 0;
    std::array<std::uint64_t, 3> violations{};
    std::vector<std::uint64_t> layerStates;
  };
  Orbits orbits;
  std::uint64_t peakMemoryBytes = 0;
  // Bytes of the compressed earlier layers kept for counterexamples (their share of the memory).
  std::uint64_t storedLayerBytes = 0;
  double seconds = 0;
};

}  // namespace cairn::verifier
