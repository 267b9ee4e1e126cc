#include "tools/CommandSupport.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "geometry/InputError.h"
#include "geometry/ShapeParser.h"
#include "geometry/Validation.h"
#include "reports/Document.h"
#include "tools/BlockingIo.h"
#include "tools/OptionChecks.h"
#include "tools/Terminal.h"
#include "verifier/BlockPool.h"
#include "verifier/DesignSymmetry.h"
#include "verifier/MemoryBudget.h"
#include "verifier/Replay.h"

namespace cairn::tools {

geometry::ShapeMap loadShape(const std::string& path) {
  try {
    if (path == "-") {
      // Standard input, read once and bounded like a file; waited for interruptibly.
      return geometry::parseShape(readWholeFile("-", "the design", geometry::kMaxShapeFileBytes),
                                  "<stdin>");
    }
    return geometry::readShapeFile(path);
  } catch (const std::length_error& e) {
    throw InputError(path, 0, 0, e.what());
  }
}

void checkCellLimit(const std::string& file, const geometry::ShapeMap& design, std::size_t limit,
                    const std::string& what) {
  if (design.size() <= limit) return;
  throw InputError(file, 0, 0,
                   "the design has " + std::to_string(design.size()) + " cells; " + what +
                       " takes at most " + std::to_string(limit));
}

void warnIfInvalid(const std::string& file, const geometry::ShapeMap& design, const char* doing,
                   std::optional<geometry::Algorithm> algorithm, std::optional<double> robotWidth) {
  geometry::ValidationOptions options;
  options.algorithm = algorithm;
  options.robotWidth = robotWidth;
  const geometry::ValidationReport report = geometry::validate(design, options);
  // Validation's warnings (an interior marker for 1B: robots may get lost) matter to the run as
  // much as its problems do, so they are repeated here.
  for (const geometry::Problem& w : report.warnings)
    std::cerr << warningPrefix() << file << ": " << w.message << " (" << w.kind << ")\n";
  if (report.valid) return;
  std::cerr << warningPrefix() << file << " is not a valid design";
  if (robotWidth) std::cerr << " for a robot " << *robotWidth << " blocks wide";
  std::cerr << " (";
  bool first = true;
  for (const auto& [kind, count] : report.problemCounts) {
    std::cerr << (first ? "" : ", ") << kind;
    if (count > 1) std::cerr << " x" << count;
    first = false;
  }
  std::cerr << "; see `cairn validate" << (robotWidth ? " --robot`" : "`") << "); " << doing
            << " it anyway\n";
}

planner::RobotModel robotModel(const std::string& option) {
  if (option.empty() || option == "default") return planner::defaultRobotModel();
  // Read here rather than by planner::readRobotModel, so that a FIFO is waited for
  // interruptibly; a robot model is a few hundred bytes.
  return planner::parseRobotModel(readWholeFile(option, "the robot model", 1 << 20), option);
}

geometry::ShapeMap relocateMarker(const std::string& file, const geometry::ShapeMap& design,
                                  const std::string& text) {
  const auto cell = verifier::parseCell(text);
  if (!cell) throw InputError("--marker", 0, 0, "expected X,Y (two integers), not '" + text + "'");
  if (!design.contains(*cell))
    throw InputError(file, 0, 0,
                     "--marker " + geometry::toString(*cell) + " is not a cell of the design");
  return design.withMarkerAt(*cell);
}

const verifier::RuleSetInfo& ruleSetByName(const std::string& name, const std::string& variant) {
  const verifier::RuleSetInfo* info = nullptr;
  try {
    info = &verifier::ruleSetNamed(name);
  } catch (const std::invalid_argument& e) {
    throw InputError("--rules", 0, 0, e.what());
  }
  if (!variant.empty() && info->variants.empty())
    throw InputError("--variant", 0, 0,
                     "applies to --rules " + verifier::ruleSetsWithVariants() + " only, not to " +
                         info->name);
  if (!variant.empty() &&
      std::find(info->variants.begin(), info->variants.end(), variant) == info->variants.end())
    throw InputError("--variant", 0, 0,
                     "expected " + verifier::alternatives(info->variants) + ", not '" + variant +
                         "'");
  return *info;
}

const planner::RobotAlgorithmInfo& robotAlgorithmByName(const std::string& name) {
  if (const planner::RobotAlgorithmInfo* info = planner::findRobotAlgorithm(name)) return *info;
  throw InputError("--algorithm", 0, 0,
                   "expected " + planner::robotAlgorithmNames() + ", not '" + name + "'");
}

planner::CollisionSemantics collisionsFor(const planner::RobotAlgorithmInfo& algorithm,
                                          const std::string& collisions, bool dropOnRobot,
                                          const std::string& ties) {
  planner::CollisionSemantics c = algorithm.collisions;
  if (collisions == "wait")
    c.shareSites = false;
  else if (collisions == "share")
    c.shareSites = true;
  else if (!collisions.empty())
    throw InputError("--collisions", 0, 0,
                     "expected " + verifier::alternatives(kCollisionNames) + ", not '" +
                         collisions + "'");
  c.dropOnRobot = c.dropOnRobot || dropOnRobot;
  if (ties == "first")
    c.firstWins = true;
  else if (!ties.empty() && ties != "lowest-id")
    throw InputError("--ties", 0, 0,
                     "expected " + verifier::alternatives(kTieNames) + ", not '" + ties + "'");
  return c;
}

std::string variantInForce(const verifier::RuleSetInfo& info, const std::string& variant) {
  if (info.variants.empty()) return "";
  return variant.empty() ? info.defaultVariant : variant;
}

std::unique_ptr<verifier::RuleSet> makeRuleSet(const verifier::RuleSetInfo& info,
                                               const geometry::ShapeMap& design,
                                               const std::string& file,
                                               const std::string& variant) {
  try {
    return info.make(design, variant);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, 0, "rule set " + info.name + ": " + e.what());
  } catch (const std::length_error& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

std::uint64_t memoryLimit(const std::string& option) {
  if (!option.empty()) return parseByteSize("--max-memory", option);
  return verifier::defaultMemoryLimit();
}

unsigned searchThreads(unsigned requested) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return requested != 0 ? requested : std::min(2u, cores);
}

verifier::Verification exploreDesign(const geometry::ShapeMap& design,
                                     const verifier::RuleSet& rules,
                                     const verifier::RuleSetInfo& info, const std::string& variant,
                                     const verifier::SearchOptions& options,
                                     const std::string& file, bool symmetry,
                                     const std::string& where) {
  try {
    if (symmetry) {
      verifier::DesignSymmetry group;
      try {
        group = verifier::symmetryFor(design, info, variant, rules);
      } catch (const std::invalid_argument& e) {
        throw InputError("--symmetry", 0, 0, e.what());
      }
      if (group.order() == 1)
        std::fprintf(stderr,
                     "cairn verify: %s%s: the design has no symmetry about the marker that %s is "
                     "invariant under; --symmetry explores every state\n",
                     file.c_str(), where.c_str(), info.name.c_str());
      return verifier::exploreSymmetric(design, rules, info.name, options, group);
    }
    return verifier::explore(design, rules, info.name, options);
  } catch (const std::length_error& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

std::vector<reports::MarkerRun> exploreAllMarkers(
    const geometry::ShapeMap& design, const verifier::RuleSetInfo& info, const std::string& variant,
    verifier::SearchOptions search, const std::string& file, bool symmetry,
    const std::function<void(geometry::Cell, verifier::SearchOptions&)>& beforeEach) {
  verifier::BlockPool pool;
  search.pool = &pool;
  const double timeLimit = search.timeLimitSeconds;
  const auto start = std::chrono::steady_clock::now();
  std::vector<reports::MarkerRun> runs;
  for (const geometry::Cell m : design.cells()) {
    reports::MarkerRun run{m, design.withMarkerAt(m), std::nullopt, {}};
    std::unique_ptr<verifier::RuleSet> rules;
    try {
      rules = info.make(run.design, variant);
    } catch (const std::invalid_argument& e) {
      run.skipped = e.what();
      runs.push_back(std::move(run));
      continue;
    }
    verifier::SearchOptions each = search;
    if (timeLimit > 0) {
      const double used =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      each.timeLimitSeconds = std::max(timeLimit - used, 1e-9);
    }
    if (beforeEach) beforeEach(m, each);
    run.result = exploreDesign(run.design, *rules, info, variant, each, file, symmetry,
                               " (marker " + geometry::toString(m) + ")");
    runs.push_back(std::move(run));
  }
  return runs;
}

namespace {

// Arrays of numbers and of [x, y] pairs stay on one line; everything else is indented, so a
// design's cells read as a list of coordinates instead of a column of digits.
bool isFlat(const nlohmann::json& j) {
  if (!j.is_array()) return !j.is_object();
  for (const auto& e : j)
    if (e.is_object() || (e.is_array() && !std::all_of(e.begin(), e.end(), [](const auto& x) {
                            return x.is_primitive();
                          })))
      return false;
  return true;
}

void write(std::ostream& out, const nlohmann::json& j, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (isFlat(j)) {
    out << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return;
  }
  const bool object = j.is_object();
  out << (object ? "{" : "[");
  if (j.empty()) {
    out << (object ? "}" : "]");
    return;
  }
  out << "\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) out << ",\n";
    first = false;
    out << pad;
    if (object) out << nlohmann::json(it.key()).dump() << ": ";
    write(out, *it, indent + 2);
  }
  out << "\n" << std::string(static_cast<std::size_t>(indent), ' ') << (object ? "}" : "]");
}

}  // namespace

void printJson(const nlohmann::json& doc) {
  write(std::cout, doc, 0);
  std::cout << "\n" << std::flush;
}

std::uint64_t peakRssBytes() {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024;
}

void emit(const Answer& answer, const std::function<nlohmann::json()>& document,
          const std::function<std::string()>& text) {
  if (!answer.json) {
    printText(text());
    return;
  }
  eraseProgress();
  nlohmann::json doc = document();
  if (!answer.file.empty()) reports::addDesignFields(doc, answer.file, answer.cells);
  if (answer.resources) {
    if (!doc.contains("resources")) doc["resources"] = nlohmann::json::object();
    doc["resources"]["peak_rss_bytes"] = peakRssBytes();
  }
  printJson(doc);
}

}  // namespace cairn::tools
