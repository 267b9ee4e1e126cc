// What one design-marker pair of `cairn sweep` costs, and where the time goes.
//
//   bench_sweep pairs N RULES [LIMIT]
//     every marker class of the first LIMIT (default all) hole-free designs of N cells, verified
//     twice: with verifier::explore (the layered search, one thread) and with
//     verifier::exploreCompact (the sweep's light driver). Checks that both give the same states,
//     transitions, verdict and counterexample, and prints the cost per pair of each, and of the
//     set-up alone (the rule set and the ShapeMap, without a search).
//   bench_sweep sweep N RULES[,RULES...] [THREADS]
//     the sweep itself (verifier::runSweep) from 1 to N cells: per size and rule set, the pairs,
//     states, and microseconds per pair and per state (CPU time summed over threads).
//
// Results are in bench/RESULTS.md ("Sweep").

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/Polyominoes.h"
#include "verifier/CompactSearch.h"
#include "verifier/Explorer.h"
#include "verifier/Sweep.h"

using namespace cairn;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool same(const verifier::Verification& a, const verifier::Verification& b) {
  if (a.verdict != b.verdict || a.stats.states != b.stats.states ||
      a.stats.protocolStates != b.stats.protocolStates ||
      a.stats.transitions != b.stats.transitions || a.stats.violations != b.stats.violations ||
      a.stats.layerStates != b.stats.layerStates)
    return false;
  if (a.counterexample.has_value() != b.counterexample.has_value()) return false;
  return !a.counterexample ||
         (a.counterexample->kind == b.counterexample->kind &&
          a.counterexample->trace == b.counterexample->trace);
}

int pairs(int n, const std::string& token, std::size_t limit) {
  const verifier::SweepRules rules = verifier::parseSweepRules(token);
  const geometry::FreePolyominoes designs(n, geometry::HoleClass::HoleFree);
  if (limit == 0 || limit > designs.size()) limit = designs.size();
  std::vector<geometry::ShapeMap> shapes;
  for (std::size_t i = 0; i < limit; ++i) {
    const auto cells = designs[i];
    const auto cases = verifier::sweepCases(cells, verifier::invariantSymmetries(rules), rules.perEdge());
    for (const auto& c : cases.cases) shapes.push_back(verifier::caseShape(cells, c));
  }
  verifier::SearchOptions search;
  search.threads = 1;
  std::uint64_t states = 0, mismatches = 0;
  std::vector<verifier::Verification> compact;
  compact.reserve(shapes.size());

  auto t = Clock::now();
  for (const auto& s : shapes) {
    auto rs = rules.info->make(s, rules.variant);
    (void)rs;
  }
  const double setup = since(t);

  t = Clock::now();
  for (const auto& s : shapes) {
    auto rs = rules.info->make(s, rules.variant);
    compact.push_back(verifier::exploreCompact(s, *rs, rules.label(), search));
    states += compact.back().stats.states;
  }
  const double light = since(t);

  t = Clock::now();
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    auto rs = rules.info->make(shapes[i], rules.variant);
    const auto v = verifier::explore(shapes[i], *rs, rules.label(), search);
    mismatches += !same(v, compact[i]);
  }
  const double layered = since(t);

  const double p = static_cast<double>(shapes.size());
  std::printf("%s, %d cells, %zu designs, %zu pairs, %.0f states per pair\n", rules.label().c_str(),
              n, limit, shapes.size(), states / p);
  std::printf("  set-up only (rule set):     %8.1f us per pair\n", 1e6 * setup / p);
  std::printf("  exploreCompact:             %8.1f us per pair (%.3f us per state)\n",
              1e6 * light / p, 1e6 * light / static_cast<double>(states));
  std::printf("  explore (layered, 1 thread): %7.1f us per pair (%.3f us per state)\n",
              1e6 * layered / p, 1e6 * layered / static_cast<double>(states));
  std::printf("  results differing: %llu\n", static_cast<unsigned long long>(mismatches));
  return mismatches == 0 ? 0 : 1;
}

int sweep(int n, const std::string& list, unsigned threads) {
  verifier::SweepOptions options;
  options.minCells = 1;
  options.maxCells = n;
  options.threads = threads;
  std::stringstream parts(list);
  for (std::string token; std::getline(parts, token, ',');)
    options.rules.push_back(verifier::parseSweepRules(token));
  const auto t = Clock::now();
  const verifier::SweepResult r = verifier::runSweep(options);
  std::printf("%-12s %5s %9s %10s %12s %10s %12s %10s\n", "rules", "cells", "designs", "pairs",
              "states", "fails", "us/pair", "ns/state");
  for (std::size_t i = 0; i < options.rules.size(); ++i)
    for (const auto& row : r.state.rows[i])
      std::printf("%-12s %5d %9llu %10llu %12llu %10llu %12.1f %10.1f\n",
                  options.rules[i].label().c_str(), row.cells,
                  static_cast<unsigned long long>(row.designs),
                  static_cast<unsigned long long>(row.markers),
                  static_cast<unsigned long long>(row.states),
                  static_cast<unsigned long long>(row.counterexampleTotal()),
                  row.markers ? 1e6 * row.cpuSeconds / static_cast<double>(row.markers) : 0.0,
                  row.states ? 1e9 * row.cpuSeconds / static_cast<double>(row.states) : 0.0);
  std::printf("wall %.1f s with %u threads\n", since(t), threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "pairs")
    return pairs(std::atoi(argv[2]), argv[3], argc > 4 ? std::strtoull(argv[4], nullptr, 10) : 0);
  if (argc >= 4 && std::string(argv[1]) == "sweep")
    return sweep(std::atoi(argv[2]), argv[3], argc > 4 ? static_cast<unsigned>(std::atoi(argv[4])) : 2);
  std::fprintf(stderr,
               "usage: bench_sweep pairs N RULES [LIMIT] | bench_sweep sweep N RULES[,...] [THREADS]\n");
  return 2;
}
