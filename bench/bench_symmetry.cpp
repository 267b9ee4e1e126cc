// What symmetry reduction (`cairn verify --symmetry`, verifier/DesignSymmetry.h) buys on one design.
//
//   bench_symmetry RULES THREADS FILE... [--reduced-only]
//     each FILE verified under RULES twice, with verifier::explore (every state) and with
//     verifier::exploreSymmetric (one canonical state per orbit), in that order; prints per
//     design the group order, the states of each run, the ratio, wall and CPU seconds of each,
//     the engine's peak memory of each, and whether the verdict and every unreduced count agree.
//     --reduced-only skips the full runs (for designs whose full run does not fit).
//
// Results are in bench/RESULTS.md ("Symmetry reduction").

#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "geometry/ShapeParser.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/Explorer.h"
#include "verifier/RuleSet.h"

using namespace cairn;
using Clock = std::chrono::steady_clock;

namespace {

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timed {
  verifier::Verification v;
  double wall = 0, cpu = 0;
};

template <class F>
Timed timed(F&& f) {
  Timed t;
  const auto w = Clock::now();
  const double c = cpuSeconds();
  t.v = f();
  t.wall = std::chrono::duration<double>(Clock::now() - w).count();
  t.cpu = cpuSeconds() - c;
  return t;
}

bool sameCounts(const verifier::Verification& a, const verifier::Verification& b) {
  return a.verdict == b.verdict && a.stats.states == b.stats.states &&
         a.stats.protocolStates == b.stats.protocolStates &&
         a.stats.transitions == b.stats.transitions && a.stats.violations == b.stats.violations &&
         a.stats.layerStates == b.stats.layerStates &&
         (a.counterexample.has_value() == b.counterexample.has_value()) &&
         (!a.counterexample || a.counterexample->trace.size() == b.counterexample->trace.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_symmetry RULES THREADS FILE... [--reduced-only]\n");
    return 2;
  }
  const std::string rulesName = argv[1];
  const unsigned threads = static_cast<unsigned>(std::atoi(argv[2]));
  std::vector<std::string> files;
  bool reducedOnly = false;
  for (int i = 3; i < argc; ++i) {
    if (std::string(argv[i]) == "--reduced-only")
      reducedOnly = true;
    else
      files.push_back(argv[i]);
  }
  const verifier::RuleSetInfo& info = verifier::ruleSetNamed(rulesName);
  std::printf("%-44s %5s %5s %13s %13s %6s %8s %8s %8s %8s %9s %9s %s\n", "design", "cells",
              "order", "states", "explored", "ratio", "full s", "full cpu", "sym s", "sym cpu",
              "full MB", "sym MB", "agree");
  for (const std::string& file : files) {
    const geometry::ShapeMap design = geometry::readShapeFile(file);
    const auto rules = info.make(design, "");
    const verifier::DesignSymmetry sym = verifier::symmetryFor(design, info, "", *rules);
    verifier::SearchOptions options;
    options.threads = threads;
    const Timed r = timed([&] {
      return verifier::exploreSymmetric(design, *rules, info.name, options, sym);
    });
    Timed f;
    if (!reducedOnly)
      f = timed([&] { return verifier::explore(design, *rules, info.name, options); });
    std::printf("%-44s %5zu %5zu %13llu %13llu %6.2f %8.2f %8.2f %8.2f %8.2f %9.0f %9.0f %s\n",
                file.c_str(), design.size(), sym.order(),
                static_cast<unsigned long long>(r.v.stats.states),
                static_cast<unsigned long long>(r.v.symmetry->states),
                static_cast<double>(r.v.stats.states) / static_cast<double>(r.v.symmetry->states),
                reducedOnly ? 0.0 : f.wall, reducedOnly ? 0.0 : f.cpu, r.wall, r.cpu,
                reducedOnly ? 0.0 : f.v.stats.peakMemoryBytes / 1048576.0,
                r.v.stats.peakMemoryBytes / 1048576.0,
                reducedOnly ? "-" : sameCounts(r.v, f.v) ? "yes" : "NO");
    std::fflush(stdout);
  }
  return 0;
}
