// `cairn verify FILE --rules NAME [--variant 1A|1B|1C] [--all-markers | --marker X,Y] [--json]
//  [--explore-all] [--max-states N] [--max-memory BYTES] [--time-limit SECONDS] [--threads N]`
//
// Exhaustive verification of a rule set on a design (SPEC §3): exit 0 correct, 1 counterexample,
// 2 input or usage error, 3 a limit was reached first. A design that fails validation is verified
// anyway, with a warning on stderr. A progress line goes to stderr at most twice a second once a
// run has taken a second.

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "geometry/InputError.h"
#include "geometry/Validation.h"
#include "reports/VerifyReport.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "verifier/BlockPool.h"
#include "verifier/Explorer.h"
#include "verifier/Replay.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

struct VerifyOptions {
  std::string file;
  std::string rules;
  std::string variant;
  std::string marker;
  std::string maxMemory;
  bool allMarkers = false;
  bool json = false;
  bool exploreAll = false;
  std::uint64_t maxStates = 0;
  double timeLimit = 0;
  unsigned threads = 0;
};

geometry::ShapeMap relocateMarker(const std::string& file, const geometry::ShapeMap& design,
                                  const std::string& text) {
  const auto cell = verifier::parseCell(text);
  if (!cell) throw InputError("--marker", 0, 0, "expected X,Y (two integers), not '" + text + "'");
  if (!design.contains(*cell))
    throw InputError(file, 0, 0,
                     "--marker " + geometry::toString(*cell) + " is not a cell of the design");
  return design.withMarkerAt(*cell);
}

// "" -> 0 (no limit); "123", "64K", "1.5G", "512MB", "2GiB": powers of 1024.
std::uint64_t parseByteSize(const std::string& option, const std::string& text) {
  if (text.empty()) return 0;
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  for (auto [name, s] : {std::pair{"K", 1024.0},
                         {"M", 1024.0 * 1024},
                         {"G", 1024.0 * 1024 * 1024},
                         {"T", 1024.0 * 1024 * 1024 * 1024}}) {
    const std::string n = name;
    if (unit == n || unit == n + "B" || unit == n + "IB") scale = s;
  }
  if (used == 0 || scale == 0 || !(value > 0) || value * scale > 1.8e19)
    throw InputError(option, 0, 0,
                     "expected a positive size in bytes with an optional K, M, G or T suffix, "
                     "not '" +
                         text + "'");
  return static_cast<std::uint64_t>(value * scale);
}

std::function<void(const verifier::SearchProgress&)> progressPrinter(std::string prefix) {
  return [prefix = std::move(prefix)](const verifier::SearchProgress& p) {
    std::fprintf(stderr, "cairn verify: %slayer %zu, %.2f M states, %.2f M states/s, %.0f MB\n",
                 prefix.c_str(), p.layer, p.states / 1e6,
                 p.seconds > 0 ? p.states / p.seconds / 1e6 : 0.0, p.memoryBytes / 1048576.0);
  };
}

verifier::Verification exploreOrThrow(const geometry::ShapeMap& design,
                                      const verifier::RuleSet& rules, const std::string& name,
                                      const verifier::SearchOptions& options,
                                      const std::string& file) {
  try {
    return verifier::explore(design, rules, name, options);
  } catch (const std::length_error& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

std::uint64_t peakRssBytes() {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024;
}

int exitCodeFor(verifier::Verdict v) {
  switch (v) {
    case verifier::Verdict::Correct:
      return kHolds;
    case verifier::Verdict::Counterexample:
      return kFails;
    case verifier::Verdict::Incomplete:
      return kLimit;
  }
  return kUsage;
}

void warnIfInvalid(const std::string& file, const geometry::ShapeMap& design) {
  const geometry::ValidationReport report = geometry::validate(design);
  if (report.valid) return;
  std::cerr << "cairn: warning: " << file << " is not a valid design (";
  for (std::size_t i = 0; i < report.problems.size(); ++i)
    std::cerr << (i ? ", " : "") << report.problems[i].kind;
  std::cerr << "; see `cairn validate`); verifying it anyway\n";
}

int runVerify(const VerifyOptions& o) {
  geometry::ShapeMap design = loadShape(o.file);
  if (o.allMarkers && !o.marker.empty())
    throw InputError("--marker", 0, 0, "cannot be combined with --all-markers");
  if (!o.marker.empty()) design = relocateMarker(o.file, design, o.marker);
  const verifier::RuleSetInfo& info = ruleSetByName(o.rules, o.variant);
  verifier::SearchOptions search;
  search.exploreAll = o.exploreAll;
  search.maxStates = o.maxStates;
  search.maxMemoryBytes = parseByteSize("--max-memory", o.maxMemory);
  search.timeLimitSeconds = o.timeLimit;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  search.threads = o.threads != 0 ? o.threads : std::min(2u, cores);
  warnIfInvalid(o.file, design);

  if (!o.allMarkers) {
    search.progress = progressPrinter("");
    const auto rules = makeRuleSet(info, design, o.file, o.variant);
    const verifier::Verification v = exploreOrThrow(design, *rules, info.name, search, o.file);
    if (o.json) {
      nlohmann::json doc = reports::verificationJson(v, o.exploreAll);
      doc["file"] = o.file;
      doc["cells"] = design.size();
      doc["peak_rss_bytes"] = peakRssBytes();
      printJson(doc);
    } else {
      std::cout << reports::verificationText(o.file, design, v, o.exploreAll) << std::flush;
    }
    return exitCodeFor(v.verdict);
  }

  // Every design cell as the marker, sharing one memory pool so that pages touched by one run
  // are reused by the next.
  verifier::BlockPool pool;
  search.pool = &pool;
  const auto start = std::chrono::steady_clock::now();
  std::vector<reports::MarkerRun> runs;
  for (const geometry::Cell m : design.cells()) {
    reports::MarkerRun run{m, design.withMarkerAt(m), std::nullopt, {}};
    std::unique_ptr<verifier::RuleSet> rules;
    try {
      rules = info.make(run.design, o.variant);
    } catch (const std::invalid_argument& e) {
      run.skipped = e.what();
      runs.push_back(std::move(run));
      continue;
    }
    verifier::SearchOptions each = search;
    if (o.timeLimit > 0) {
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      each.timeLimitSeconds = std::max(o.timeLimit - used, 1e-9);
    }
    each.progress = progressPrinter("marker " + geometry::toString(m) + ": ");
    run.result = exploreOrThrow(run.design, *rules, info.name, each, o.file);
    runs.push_back(std::move(run));
  }
  if (o.json) {
    nlohmann::json doc = reports::allMarkersJson(info.name, runs, o.exploreAll);
    doc["file"] = o.file;
    doc["cells"] = design.size();
    doc["peak_rss_bytes"] = peakRssBytes();
    printJson(doc);
  } else {
    std::cout << reports::allMarkersText(o.file, info.name, runs, o.exploreAll) << std::flush;
  }
  return exitCodeFor(reports::combinedVerdict(runs));
}

const CommandRegistration registration(20, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<VerifyOptions>();
  auto* sub = app.add_subcommand(
      "verify",
      "Explore every order of attachment under a rule set and prove that no reachable partial "
      "structure has a dead end, a blocked site or a trapped site, or print the shortest "
      "counterexample (SPEC §3). Exit 0 correct, 1 counterexample, 2 input error, 3 limit "
      "reached.");
  sub->add_option("FILE", o->file, "shape file (.shape)")->required();
  sub->add_option("--rules", o->rules, "rule set (see `cairn rules`)")->required();
  sub->add_option("--variant", o->variant, "Alg 1 variant for --rules alg1: 1A, 1B (default), 1C");
  sub->add_flag("--all-markers", o->allMarkers,
                "verify with every design cell as the marker and report which fail");
  sub->add_option("--marker", o->marker,
                  "use the design cell X,Y (in the file's marker frame) as the marker");
  sub->add_flag("--json", o->json, "print one JSON document (SPEC §4)");
  sub->add_flag("--explore-all", o->exploreAll,
                "do not stop at the first violating layer: expand every reachable state, so that "
                "states, transitions and violations are totals");
  sub->add_option("--max-states", o->maxStates,
                  "stop (incomplete, exit 3) before checking more than N states");
  sub->add_option("--max-memory", o->maxMemory,
                  "stop (incomplete, exit 3) before the search uses more than BYTES (suffixes K, "
                  "M, G, T: powers of 1024)");
  sub->add_option("--time-limit", o->timeLimit,
                  "stop (incomplete, exit 3) after SECONDS (over all markers with --all-markers)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--threads", o->threads, "search threads (default: 2, or fewer cores)");
  return [o] { return runVerify(*o); };
});

}  // namespace
}  // namespace cairn::tools
