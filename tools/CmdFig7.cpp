// `cairn fig7 [--sizes 4,6,...,20] [--runs 10] [--robots 10] [--seed S] [--json] [--out DIR]
//             [--algorithms 1A,1B,1C,2] [--marker corner|centre] [--max-ticks N]`
//
// Reproduces the paper's Fig. 7: for each side length n an n x n square (reports/Fig7Report.h:
// the marker in the north-west corner, edge north, for 1A; in the centre for 1B, 1C and 2 unless
// --marker says otherwise), `runs` simulations per algorithm, run r with seed S + r. Prints the
// table of means and the paper's findings checked (or, with --json, SPEC §4's document); --out
// writes fig7.csv, fig7-steps.svg and fig7-sites.svg there, atomically, once every run is done.
// Exit 0 when every run ended with exactly the design, 1 when one did not (stderr names its
// seed), 2 for bad options. A FAIL among the findings is reported, not an exit code: it is a
// statement about the paper, not an error of the run.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "geometry/InputError.h"
#include "geometry/Validation.h"
#include "planner/RobotAlgorithms.h"
#include "planner/Simulator.h"
#include "reports/Fig7Report.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "tools/Terminal.h"
#include "verifier/Interrupt.h"

namespace cairn::tools {
namespace {

struct Fig7Options {
  std::string sizes = "4,6,8,10,12,14,16,18,20";
  std::string algorithms = "1A,1B,1C,2";
  std::string marker;  // empty: the defaults of reports::defaultMarker
  int runs = 10;
  int robots = 10;
  std::uint64_t seed = 1;
  std::uint64_t maxTicks = 0;  // 0: the simulator's bound for the design
  bool json = false;
  std::string out;
};

constexpr int kMinSide = 2, kMaxSide = 100;

std::vector<int> parseSizes(const std::string& s) {
  std::vector<int> sizes;
  for (const auto& p : splitList(s)) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(p, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (p.empty() || used != p.size() || n < kMinSide || n > kMaxSide)
      throw InputError("--sizes", 0, 0,
                       "expected comma-separated side lengths from " + std::to_string(kMinSide) +
                           " to " + std::to_string(kMaxSide) + ", not '" + p + "'");
    if (std::find(sizes.begin(), sizes.end(), n) != sizes.end())
      throw InputError("--sizes", 0, 0, "side length " + p + " is given twice");
    sizes.push_back(n);
  }
  if (sizes.empty()) throw InputError("--sizes", 0, 0, "expected at least one side length");
  return sizes;
}

std::vector<geometry::Algorithm> parseAlgorithms(const std::string& s) {
  std::vector<geometry::Algorithm> out;
  for (const auto& p : splitList(s)) {
    const planner::RobotAlgorithmInfo* info = planner::findRobotAlgorithm(p);
    const auto a = info && info->paper ? std::optional(info->markerRules) : std::nullopt;
    if (!a)
      throw InputError("--algorithms", 0, 0,
                       "expected " + planner::robotAlgorithmNames(true) + ", not '" + p + "'");
    if (std::find(out.begin(), out.end(), *a) != out.end())
      throw InputError("--algorithms", 0, 0, p + " is given twice");
    out.push_back(*a);
  }
  if (out.empty()) throw InputError("--algorithms", 0, 0, "expected at least one algorithm");
  return out;
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A log line of timings is read, not parsed: "under 1 ms", "245 ms", "12.30 s".
std::string secondsText(double seconds) {
  if (seconds < 0.001) return "under 1 ms";
  char buf[32];
  if (seconds < 1)
    std::snprintf(buf, sizeof buf, "%.0f ms", seconds * 1000);
  else
    std::snprintf(buf, sizeof buf, "%.2f s", seconds);
  return buf;
}

// simulateRun throws std::logic_error when a run without faults ends short of the design for a
// reason its semantics do not explain (a simulator bug): record that run as incomplete with the
// message, so the figure still shows every other run and the exit code and stderr name the seed.
planner::RunResult simulateOne(const geometry::ShapeMap& design,
                               const planner::SimulationOptions& so) {
  try {
    return planner::simulateRun(design, so);
  } catch (const std::logic_error& e) {
    planner::RunResult r;
    r.seed = so.seed;
    r.complete = false;
    r.end = planner::RunEnd::Error;
    r.endReason = std::string("simulator error: ") + e.what();
    return r;
  }
}

int runFig7(const Fig7Options& o) {
  reports::Fig7Data data;
  auto& settings = data.settings;
  settings.sizes = parseSizes(o.sizes);
  settings.algorithms = parseAlgorithms(o.algorithms);
  if (o.marker == "corner")
    settings.marker = reports::Fig7Marker::Corner;
  else if (o.marker == "centre" || o.marker == "center")
    settings.marker = reports::Fig7Marker::Centre;
  else if (!o.marker.empty())
    throw InputError("--marker", 0, 0, "expected corner or centre, not '" + o.marker + "'");
  settings.runs = o.runs;
  settings.robots = o.robots;
  settings.seed = o.seed;
  // Fail before hours of simulation, not after: the directory must exist or be creatable.
  if (!o.out.empty()) checkOutputDirectory(o.out, "--out");

  planner::SimulationOptions base;
  base.robots = o.robots;
  base.maxTicks = o.maxTicks;
  data.semantics = planner::toString(base.collisions) + ", Alg 2 protocol " +
                   planner::robotAlgorithm(geometry::Algorithm::A2).protocolFor(base.alg2Literal) +
                   (base.alg2Literal ? " (literal)" : "") + ", travel " +
                   std::to_string(base.travelTicks) + " tick(s)";
  const auto start = std::chrono::steady_clock::now();
  // A run's cost grows about as side^3 (side^2 blocks, each a tour of about the side), which
  // weights the fraction done for the estimate.
  double work = 0, worked = 0;
  for (int n : settings.sizes) work += std::pow(n, 3) * o.runs * settings.algorithms.size();
  ProgressLine line("fig7");
  for (int n : settings.sizes)
    for (geometry::Algorithm a : settings.algorithms) {
      const reports::Fig7Marker m = settings.markerFor(a);
      const geometry::ShapeMap design = reports::fig7Square(n, m);
      geometry::ValidationOptions vo;
      vo.algorithm = a;
      const auto v = geometry::validate(design, vo);
      if (!v.valid)
        throw InputError("--sizes", 0, 0,
                         "the " + std::to_string(n) + " x " + std::to_string(n) +
                             " square with a " + std::string(reports::toString(m)) +
                             " marker is not valid for " + std::string(geometry::toString(a)) +
                             ": " + v.problems.front().message);
      if (verifier::interruptRequested()) break;
      const auto t = std::chrono::steady_clock::now();
      reports::Fig7Series series{n, a, {}};
      for (int r = 0; r < o.runs && !verifier::interruptRequested(); ++r) {
        planner::SimulationOptions so = base;
        so.algorithm = a;
        so.seed = o.seed + static_cast<std::uint64_t>(r);
        so.progress = [&, n, r](std::uint64_t, std::size_t blocks) {
          if (!line.due()) return;
          const double done =
              (worked + std::pow(n, 3) * static_cast<double>(blocks) / design.size()) / work;
          const double seconds = secondsSince(start);
          line.show(progressBar(done, 12) + " side " + std::to_string(n) + ", " +
                    std::string(geometry::toString(a)) + ", run " + std::to_string(r + 1) +
                    " of " + std::to_string(o.runs) +
                    (done > 0 ? ", ~" + roughDuration(seconds * (1 - done) / done) + " left" : ""));
        };
        series.runs.push_back(simulateOne(design, so));
        worked += std::pow(n, 3);
      }
      std::ostringstream note;
      note << "side " << n << ", " << geometry::toString(a) << " (" << reports::toString(m)
           << " marker): " << o.runs << " runs in " << secondsText(secondsSince(t));
      line.note(note.str());
      data.series.push_back(std::move(series));
    }
  line.done();
  if (verifier::interruptRequested()) {
    // Means over cut series would be wrong figures: report how far it got, write no file.
    std::size_t done = 0;
    for (const auto& series : data.series)
      if (series.runs.size() == static_cast<std::size_t>(o.runs) &&
          (series.runs.empty() || !series.runs.back().interrupted))
        ++done;
    const std::size_t total = settings.sizes.size() * settings.algorithms.size();
    std::cerr << "cairn fig7: interrupted after " << done << " of " << total
              << " (size, algorithm) series; nothing written\n";
    if (o.json)
      printJson({{"verdict", "incomplete"},
                 {"limit", "interrupted"},
                 {"series_done", done},
                 {"series", total}});
    return kLimit;
  }
  std::ostringstream all;
  all << "all runs in " << secondsText(secondsSince(start));
  line.note(all.str());

  if (!o.out.empty()) {
    makeOutputDirectory(o.out);
    const std::filesystem::path dir(o.out);
    writeOutputFile((dir / "fig7.csv").string(), reports::fig7Csv(data));
    writeOutputFile((dir / "fig7-steps.svg").string(), reports::fig7StepsSvg(data));
    writeOutputFile((dir / "fig7-sites.svg").string(), reports::fig7SitesSvg(data));
    line.note("wrote fig7.csv, fig7-steps.svg, fig7-sites.svg in " + o.out);
  }
  if (o.json) {
    printJson(reports::fig7Json(data));
  } else {
    printText(reports::fig7Text(data));
  }
  const auto bad = reports::incompleteRuns(data);
  for (const auto& b : bad)
    std::cerr << "cairn: fig7: the final structure is not the design: " << b << "\n";
  // A finding that fails is a result the user asked about, like a counterexample: exit 1.
  std::size_t failedFindings = 0;
  for (const auto& f : reports::checkFindings(data))
    if (f.holds && !*f.holds) ++failedFindings;
  if (failedFindings)
    std::cerr << "cairn fig7: " << failedFindings << " of the paper's findings "
              << (failedFindings == 1 ? "fails" : "fail") << " on these runs (exit 1)\n";
  return bad.empty() && failedFindings == 0 ? kHolds : kFails;
}

const CommandRegistration registration(45, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<Fig7Options>();
  auto* sub = app.add_subcommand(
      "fig7",
      "Reproduce the paper's Fig. 7: perimeter steps and maximum simultaneous attachment sites "
      "of each algorithm on n x n squares, with the paper's findings checked. Exit 0 every run "
      "complete and every finding holds, 1 a run incomplete or a finding fails, 2 input error, 3 "
      "interrupted.");
  sub->add_option("--sizes", o->sizes, "side lengths, comma-separated (default 4,6,...,20)");
  sub->add_option("--runs", o->runs, "runs per size and algorithm (default 10)")
      ->check(wholeNumber(1, 1000));
  sub->add_option("--robots", o->robots, "robots per run (default 10)")
      ->check(wholeNumber(1, 1000));
  sub->add_option("--seed", o->seed, "run r uses seed S + r (default 1)")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_option("--algorithms", o->algorithms, "comma-separated (default 1A,1B,1C,2)");
  sub->add_option("--marker", o->marker,
                  "corner or centre for 1B, 1C and 2 (default centre; 1A always corner)");
  sub->add_option("--max-ticks", o->maxTicks,
                  "stop each run after this many ticks (default 0: the simulator's bound)")
      ->check(wholeNumber(0, kMaxTicks));
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4) instead of the table");
  sub->add_option("--out", o->out, "write fig7.csv, fig7-steps.svg and fig7-sites.svg here");
  return [o] { return runFig7(*o); };
});

}  // namespace
}  // namespace cairn::tools
