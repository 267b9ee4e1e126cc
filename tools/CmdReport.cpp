// `cairn report FILE... [-o PATH] [--rules LIST] [--robots K] [--runs R] [--no-simulate]
//  [--robots-any] [--no-plan] [--json] [--engine E] [--max-states N] [--max-memory B]
//  [--time-limit S] [--drop-time-budget S]`
//
// One self-contained HTML page per design: validation, verification per rule set, simulation per
// algorithm, a plan and the commands that reproduce each figure. One FILE and -o NAME.html (or no
// -o: stdout) gives that page; several files, a folder, or -o DIR/ give DIR/<name>.html per
// design and DIR/index.html. Verdicts are decided as `cairn verify` decides them (its engine
// choice and limits). Exit 0 every design valid and every rule set correct, 1 anything fails (an
// invalid design, a counterexample of a rule set that is not a baseline, an incomplete simulation
// run, a failed plan), 2 bad input, 3 a limit stopped a verification first or the run was
// interrupted.

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "geometry/InputError.h"
#include "geometry/Validation.h"
#include "planner/AnyRobotsSearch.h"
#include "planner/BuildPlan.h"
#include "planner/RobotModel.h"
#include "planner/Simulator.h"
#include "reports/DesignReportJson.h"
#include "reports/Escape.h"
#include "reports/HtmlReport.h"
#include "reports/PlanReport.h"
#include "reports/SymbolicReport.h"
#include "reports/ValidationReport.h"
#include "reports/VerifyReport.h"
#include "service/SymbolicVerify.h"
#include "tools/Command.h"
#include "tools/CommandSupport.h"
#include "tools/OptionChecks.h"
#include "tools/SearchProgressLine.h"
#include "tools/Terminal.h"
#include "verifier/DesignMasks.h"
#include "verifier/Explorer.h"
#include "verifier/Interrupt.h"
#include "verifier/MemoryBudget.h"
#include "verifier/RuleSet.h"

namespace cairn::tools {
namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::vector<std::string> files;
  std::vector<std::string> rules{"row", "physical"};
  std::string out;
  bool json = false;
  bool noSimulate = false;
  bool robotsAny = false;  // the robot-level section: verify --robots any per algorithm
  bool noPlan = false;
  int robots = 10;
  int runs = 3;
  // As `cairn verify` has them (no state limit, its default memory share, engine auto), but for
  // a time limit per verification so that a report always ends.
  std::string engine = "auto";
  std::uint64_t maxStates = 0;
  std::string maxMemory;
  double timeLimit = 60;
  double dropTimeBudget = 0.2;
};

// The most frames a build player holds: a frame is a block count and the robots' sites, so many
// are cheap; enough to follow the build tick by tick on designs of a few hundred cells.
constexpr std::size_t kMaxFrames = 200;

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// A stage of the report on stderr, so that a long report is never silent.
void stage(std::size_t index, std::size_t total, const std::string& file, const std::string& what) {
  eraseProgress();
  std::cerr << "cairn report: ";
  if (total > 1) std::cerr << "[" << index + 1 << "/" << total << "] ";
  std::cerr << file << ": " << what << "\n";
}

// Why a section for algorithm `a` is skipped on this design: "" when the design is valid for it.
std::string invalidFor(const geometry::ShapeMap& design, geometry::Algorithm a) {
  geometry::ValidationOptions vo;
  vo.algorithm = a;
  const auto v = geometry::validate(design, vo);
  if (v.valid) return {};
  return "the design is not valid for Alg " + std::string(geometry::toString(a)) + " (" +
         v.problems.front().kind + ")";
}

reports::SimulationSection simulate(const geometry::ShapeMap& design, geometry::Algorithm a,
                                    const ReportOptions& o) {
  reports::SimulationSection section;
  section.algorithm = std::string(geometry::toString(a));
  section.skipped = invalidFor(design, a);
  if (!section.skipped.empty()) return section;
  planner::SimulationOptions so;
  so.algorithm = a;
  so.robots = o.robots;
  section.summary.algorithm = section.algorithm;
  section.summary.robots = o.robots;
  section.summary.collisions = planner::toString(so.collisions);
  section.summary.protocol = planner::robotAlgorithm(a).protocolFor(false);
  // Every tick of the first run is seen, so that the attachment order is complete; the robots
  // are kept for evenly spaced ticks only.
  struct Tick {
    std::uint64_t tick;
    std::size_t blocks;
    std::vector<planner::RobotMark> robots;
    std::vector<std::array<std::uint8_t, 4>> faces;  // Alg 2: by position in section.order
  };
  std::vector<Tick> ticks;
  std::map<std::pair<int, int>, std::size_t> placed;  // a block's position in section.order
  for (int r = 0; r < o.runs && !verifier::interruptRequested(); ++r) {
    so.seed = 1 + static_cast<std::uint64_t>(r);
    if (r == 0) {
      so.snapshotEvery = 1;
      so.snapshot = [&](const planner::SwarmView& view) {
        for (const geometry::Cell c : view.blocks)
          if (placed.insert({{c.x, c.y}, section.order.size()}).second) section.order.push_back(c);
        std::vector<std::array<std::uint8_t, 4>> faces;
        if (!view.faces.empty()) {
          faces.resize(section.order.size(), {0, 0, 0, 0});
          for (std::size_t i = 0; i < view.faces.size() && i < view.blocks.size(); ++i)
            faces[placed.at({view.blocks[i].x, view.blocks[i].y})] = view.faces[i];
        }
        ticks.push_back({view.tick, section.order.size(), view.robots, std::move(faces)});
      };
    } else {
      so.snapshotEvery = 0;
      so.snapshot = nullptr;
    }
    try {
      section.summary.runs.push_back(planner::simulateRun(design, so));
    } catch (const std::logic_error& e) {
      planner::RunResult failed;
      failed.seed = so.seed;
      failed.end = planner::RunEnd::Error;
      failed.endReason = std::string("simulator error: ") + e.what();
      section.summary.runs.push_back(failed);
    }
  }
  section.summary.interrupted = verifier::interruptRequested();
  // Evenly spaced frames, the last (the finished structure) always among them.
  const std::size_t n = ticks.size();
  for (std::size_t k = 0; k < std::min(n, kMaxFrames); ++k) {
    const std::size_t i = n <= kMaxFrames ? k : (k * (n - 1)) / (kMaxFrames - 1);
    section.frameTicks.push_back(ticks[i].tick);
    section.frameBlocks.push_back(ticks[i].blocks);
    section.frameRobots.push_back(std::move(ticks[i].robots));
    if (!ticks[i].faces.empty()) section.frameFaces.push_back(std::move(ticks[i].faces));
  }
  if (section.frameFaces.size() != section.frameTicks.size()) section.frameFaces.clear();
  return section;
}

struct PageResult {
  reports::DesignReport report;
  std::vector<nlohmann::json> verificationDocs;  // per verification, as `verify --json` has it
  int code = kHolds;
};

// The `cairn verify` command that gives the page's verdict for `rules`: the report's engine and
// limits, each written out where it differs from verify's default.
std::string verifyCommand(const std::string& fileWord, const std::string& rules,
                          const ReportOptions& o) {
  std::string cmd = "cairn verify " + fileWord + " --rules " + rules;
  if (o.engine != "auto") cmd += " --engine " + o.engine;
  if (o.maxStates != 0) cmd += " --max-states " + std::to_string(o.maxStates);
  if (!o.maxMemory.empty()) cmd += " --max-memory " + reports::shellWord(o.maxMemory);
  if (o.timeLimit != 0) cmd += " --time-limit " + readableNumber(o.timeLimit);
  return cmd;
}

PageResult buildPage(const std::string& file, const geometry::ShapeMap& design,
                     const ReportOptions& o, std::size_t index, std::size_t total) {
  PageResult page;
  auto& report = page.report;
  report.file = file;
  report.design = &design;
  report.validation = geometry::validate(design);
  const std::string f = reports::shellWord(file);
  report.commands.push_back("cairn validate " + f);
  stage(index, total, file, report.validation.valid ? "valid" : "not valid");

  verifier::SearchOptions so;
  so.maxStates = o.maxStates;
  so.timeLimitSeconds = o.timeLimit;
  so.maxMemoryBytes = memoryLimit(o.maxMemory);
  so.progressDelay = 0;  // ProgressLine decides what is shown and when
  so.progressInterval = 0.2;
  for (std::size_t i = 0; i < o.rules.size() && !verifier::interruptRequested(); ++i) {
    const auto& info = ruleSetByName(o.rules[i], "");
    stage(index, total, file,
          "verifying " + o.rules[i] + (info.baseline ? " (a baseline, expected to fail; " : " (") +
              std::to_string(i + 1) + " of " + std::to_string(o.rules.size()) + ")");
    // The engine `cairn verify` would take with the same options, so that the page's verdict
    // is the one its reproduce line prints.
    const bool symbolic = wantsSymbolic(o.engine, "", design, info.name, "", false, o.maxStates != 0);
    if (!symbolic && o.engine == "auto" && o.maxStates != 0 &&
        wantsSymbolic(o.engine, "", design, info.name, "", false, false))
      stage(index, total, file,
            "--max-states is an option of explicit search, so " + info.name +
                " is searched explicitly; without it the symbolic engines would verify it");
    reports::VerificationSource source;
    source.baseline = info.baseline;
    if (symbolic) {
      const std::string prefix =
          (total > 1 ? "[" + std::to_string(index + 1) + "/" + std::to_string(total) + "] "
                     : std::string()) +
          file + ": " + info.name + ", ";
      SymbolicRun run = symbolicVerify({file, &design, &info, "", o.engine, "", o.timeLimit, false,
                                        o.maxMemory, [&](const std::string& line) {
                                          eraseProgress();
                                          std::cerr << "cairn report: " << prefix << line << "\n";
                                        }});
      if (run.explicitAnswered) {
        // auto's portfolio: explicit search (or the directed search) answered first.
        source.engine = run.answeredBy;
        page.verificationDocs.push_back(reports::verificationJson(run.verification, false));
        page.verificationDocs.back()["engine"] = run.answeredBy;
      } else {
        source.engine = run.outcome.engine;
        source.reason = run.outcome.reason;
        // The figures `verify` prints beside the engine (reports/SymbolicReport.cpp).
        if (run.outcome.invariantClauses)
          source.detail = std::to_string(*run.outcome.invariantClauses) + " invariant clauses";
        if (run.outcome.frames && run.outcome.engine != "induction")
          source.detail += (source.detail.empty() ? "" : ", ") +
                           std::to_string(*run.outcome.frames) +
                           (run.outcome.engine == "bmc" ? " steps" : " frames");
        page.verificationDocs.push_back(
            reports::symbolicVerificationJson(run.verification, run.outcome, ""));
      }
      report.verifications.push_back(std::move(run.verification));
    } else {
      const auto rules = makeRuleSet(info, design, file, "");
      SearchProgressSetup setup;
      setup.command = "report";
      setup.prefix =
          (total > 1 ? "[" + std::to_string(index + 1) + "/" + std::to_string(total) + "] "
                     : std::string()) +
          file + ": " + o.rules[i] + ", ";
      setup.lastLayer = design.size() - 1;
      setup.maxStates = so.maxStates;
      setup.maxMemoryBytes = so.maxMemoryBytes;
      setup.timeLimitSeconds = so.timeLimitSeconds;
      setup.instead = "the page will show it as incomplete";
      so.progress = searchProgressLine(std::move(setup));
      source.engine = "explicit";
      report.verifications.push_back(verifier::explore(design, *rules, info.name, so));
      page.verificationDocs.push_back(
          reports::verificationJson(report.verifications.back(), false));
      page.verificationDocs.back()["engine"] = "explicit";
    }
    page.verificationDocs.back()["baseline"] = info.baseline;
    report.sources.push_back(source);
    report.variants.push_back(variantInForce(info, ""));
    const auto& v = report.verifications.back();
    report.commands.push_back(verifyCommand(f, info.name, o));
    const std::string replay = reports::replayCommand(file, v);
    if (!replay.empty()) report.commands.push_back(replay);
  }
  if (!o.noSimulate) {
    for (geometry::Algorithm a : {geometry::Algorithm::A1A, geometry::Algorithm::A1B,
                                  geometry::Algorithm::A1C, geometry::Algorithm::A2}) {
      if (verifier::interruptRequested()) break;
      stage(index, total, file, "simulating Alg " + std::string(geometry::toString(a)));
      report.simulations.push_back(simulate(design, a, o));
      if (report.simulations.back().skipped.empty())
        report.commands.push_back("cairn simulate " + f + " --algorithm " +
                                  std::string(geometry::toString(a)) + " --robots " +
                                  std::to_string(o.robots) + " --runs " + std::to_string(o.runs) +
                                  " --seed 1");
    }
  }
  if (o.robotsAny) {
    for (geometry::Algorithm a : {geometry::Algorithm::A1A, geometry::Algorithm::A1B,
                                  geometry::Algorithm::A1C, geometry::Algorithm::A2}) {
      if (verifier::interruptRequested()) break;
      reports::RobotLevelSection section;
      section.algorithm = std::string(geometry::toString(a));
      section.skipped = invalidFor(design, a);
      if (section.skipped.empty()) {
        stage(index, total, file,
              "robot-level verification of Alg " + section.algorithm + " for any number of robots");
        planner::AnyRobotsOptions ao;
        ao.timeLimitSeconds = o.timeLimit;
        ao.maxMemoryBytes = memoryLimit(o.maxMemory);
        const planner::RobotAlgorithmInfo& info = planner::robotAlgorithm(a);
        planner::SwarmOptions so;
        so.collisions = info.collisions;
        try {
          section.result = planner::verifyAnyRobots(design, info, so, ao);
          report.commands.push_back("cairn verify " + f + " --robots any --algorithm " +
                                    section.algorithm);
        } catch (const std::exception& e) {
          section.skipped = e.what();
        }
      }
      report.robotLevel.push_back(std::move(section));
    }
  }
  if (!o.noPlan && !verifier::interruptRequested()) {
    // The plan follows the first rule set that is correct on this design: a plan under a rule
    // set with a counterexample would only restate it.
    // A baseline is never planned under: its rules are known to be unsafe on other designs.
    const verifier::Verification* chosen = nullptr;
    for (std::size_t k = 0; k < report.verifications.size() && !chosen; ++k)
      if (report.verifications[k].verdict == verifier::Verdict::Correct &&
          !report.sources[k].baseline)
        chosen = &report.verifications[k];
    if (chosen && design.size() > verifier::kMaxVerifierCells) {
      report.planSkipped = "Not planned: the planner takes at most " +
                           std::to_string(verifier::kMaxVerifierCells) + " cells.";
    } else if (!chosen) {
      report.planSkipped =
          "Not planned: no rule set verified here that is not a baseline is correct on this "
          "design.";
    } else {
      stage(index, total, file, "planning under " + chosen->rules);
      const auto& info = ruleSetByName(chosen->rules, "");
      const auto rules = makeRuleSet(info, design, file, "");
      planner::BuildPlanOptions po;
      po.schedule.robots = 2;
      po.drops.timeBudgetSeconds = o.dropTimeBudget;
      try {
        report.plan = planner::planBuild(design, *rules, info.name, planner::defaultRobotModel(), po);
        report.commands.push_back("cairn plan " + f + " --rules " + info.name +
                                  " --robots 2 --drop-time-budget " +
                                  readableNumber(o.dropTimeBudget) + " --svg plan.svg");
      } catch (const std::length_error& e) {
        report.planSkipped = std::string("Not planned: ") + e.what();
      }
    }
  }
  std::string again = "cairn report " + f + " --rules " + joined(o.rules) + " --robots " +
                      std::to_string(o.robots) + " --runs " + std::to_string(o.runs);
  if (o.engine != "auto") again += " --engine " + o.engine;
  if (o.maxStates != 0) again += " --max-states " + std::to_string(o.maxStates);
  if (!o.maxMemory.empty()) again += " --max-memory " + reports::shellWord(o.maxMemory);
  if (o.timeLimit != 60) again += " --time-limit " + readableNumber(o.timeLimit);
  if (o.robotsAny) again += " --robots-any";
  report.commands.push_back(again + " -o report.html");

  int& code = page.code;
  if (!report.validation.valid) code = kFails;
  for (std::size_t k = 0; k < report.verifications.size(); ++k) {
    const auto& v = report.verifications[k];
    // A baseline is expected to fail (SPEC §4.2): its counterexample is the page's figure, not
    // a failure of the design.
    if (v.verdict == verifier::Verdict::Counterexample && !report.sources[k].baseline)
      code = kFails;
    if (v.verdict == verifier::Verdict::Incomplete && code == kHolds) code = kLimit;
  }
  for (const auto& s : report.simulations)
    if (s.skipped.empty() && !reports::allComplete(s.summary)) code = kFails;
  for (const auto& rl : report.robotLevel)
    if (rl.skipped.empty() && rl.result.verdict == verifier::Verdict::Counterexample) code = kFails;
  if (report.plan && report.plan->outcome() == planner::PlanOutcome::Failed) code = kFails;
  if (report.plan && report.plan->outcome() == planner::PlanOutcome::OutOfBudget && code == kHolds)
    code = kLimit;
  return page;
}

// FILE arguments: shape files, or folders whose *.shape files are taken in name order.
std::vector<std::string> expandInputs(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  for (const auto& a : args) {
    std::error_code ec;
    if (a != "-" && fs::is_directory(a, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(a, ec))
        if (e.path().extension() == ".shape") found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) throw InputError(a, 0, 0, "the folder holds no .shape files");
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(a);
    }
  }
  return files;
}

// A design file's name as the stem of its page: letters, digits, '-', '_' and '.' kept, every run
// of other bytes (control characters, '#', '?', '%', '&', quotes, spaces, ':', '/', '\\',
// non-ASCII) replaced by one '_', and a leading '.' or '-' (a hidden file, an option) prefixed
// with '_'. So the name is the same file name and the same relative URL: the link in index.html
// needs no encoding, can hold no scheme (no ':'), and names the file that was written.
std::string pageStem(const std::string& fileName) {
  std::string stem;
  for (const char ch : fileName) {
    const auto c = static_cast<unsigned char>(ch);
    const bool kept = std::isalnum(c) != 0 && c < 0x80;
    if (kept || c == '-' || c == '_' || c == '.')
      stem += ch;
    else if (stem.empty() || stem.back() != '_')
      stem += '_';
  }
  if (stem.empty() || stem == "_") return "design";
  if (stem.front() == '.' || stem.front() == '-') stem.insert(stem.begin(), '_');
  // A file name has at most 255 bytes; ".html" and a "-N" suffix must fit.
  if (stem.size() > 200) stem.resize(200);
  return stem;
}

// The one place that decides a page's file name: the page is written under it and index.html
// links to it. Distinct when two folders hold the same name (or two names sanitise alike), and
// compared without case so that a case-insensitive file system keeps them apart too.
std::vector<std::string> pageNames(const std::vector<std::string>& files) {
  std::vector<std::string> names, folded;
  const auto fold = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const auto& f : files) {
    const std::string stem = f == "-" ? "stdin" : pageStem(fs::path(f).stem().string());
    std::string name = stem + ".html";
    for (int k = 2; std::find(folded.begin(), folded.end(), fold(name)) != folded.end() ||
                    fold(name) == "index.html";
         ++k)
      name = stem + "-" + std::to_string(k) + ".html";
    names.push_back(name);
    folded.push_back(fold(name));
  }
  return names;
}

int runReport(const ReportOptions& o) {
  const std::vector<std::string> files = expandInputs(o.files);
  // A folder of pages and an index for several designs, or when -o ends with '/'; else one page.
  std::error_code ec;
  const bool single = files.size() == 1 && !fs::is_directory(o.files.front(), ec) &&
                      (o.out.empty() || o.out.back() != '/');
  if (!single && o.out.empty() && !o.json)
    throw InputError("-o", 0, 0,
                     "several designs give one page each and an index: name a folder with -o "
                     "DIR/");
  if (!o.out.empty()) {
    if (single)
      checkOutputPath(o.out, "-o");
    else
      checkOutputDirectory(o.out, "-o");
  }
  // Everything is read and checked before the first (long) verification.
  memoryLimit(o.maxMemory);
  std::vector<geometry::ShapeMap> designs;
  for (const auto& f : files) {
    designs.push_back(loadShape(f));
    // The explicit verifier's cell limit holds where it is the engine; the symbolic ones take
    // larger designs.
    for (const auto& name : o.rules) {
      if (!wantsSymbolic(o.engine, "", designs.back(), name, "", false, o.maxStates != 0))
        checkCellLimit(f, designs.back(), verifier::kMaxVerifierCells,
                       "report (it verifies " + name + " by explicit search)");
      if (designs.back().size() <= verifier::kMaxVerifierCells)
        makeRuleSet(ruleSetByName(name, ""), designs.back(), f, "");
    }
  }

  std::vector<PageResult> pages;
  for (std::size_t i = 0; i < files.size() && !verifier::interruptRequested(); ++i)
    pages.push_back(buildPage(files[i], designs[i], o, i, files.size()));
  if (verifier::interruptRequested()) {
    // A report that silently lacks parts would mislead: no page, and how far it got.
    std::cerr << "cairn report: interrupted after " << pages.size() << " of " << files.size()
              << " designs; no report written\n";
    if (o.json)
      printJson({{"verdict", "incomplete"},
                 {"limit", "interrupted"},
                 {"designs_done", pages.size()},
                 {"designs", files.size()}});
    return kLimit;
  }
  int code = kHolds;
  for (const auto& p : pages) {
    if (p.code == kFails) code = kFails;
    if (p.code == kLimit && code == kHolds) code = kLimit;
  }

  if (o.json) {
    if (single) {
      printJson(reports::designReportJson(pages.front().report, pages.front().verificationDocs));
    } else {
      nlohmann::json doc = {{"reports", nlohmann::json::array()}};
      for (const auto& p : pages) doc["reports"].push_back(reports::designReportJson(p.report, p.verificationDocs));
      printJson(doc);
    }
  }
  if (single) {
    const std::string html = reports::renderHtml(pages.front().report);
    if (!o.out.empty()) {
      writeOutputFile(o.out, html);
      std::cerr << "cairn report: wrote " << o.out << "\n";
    } else if (!o.json) {
      std::cout << html;
    }
    return code;
  }
  if (o.out.empty()) return code;  // --json alone
  makeOutputDirectory(o.out);
  const auto names = pageNames(files);
  std::vector<reports::IndexEntry> entries;
  for (std::size_t i = 0; i < pages.size(); ++i) {
    const auto& r = pages[i].report;
    const std::string path = (fs::path(o.out) / names[i]).string();
    writeOutputFile(path, reports::renderHtml(r));
    std::cerr << "cairn report: wrote " << path << "\n";
    reports::IndexEntry e;
    e.file = r.file;
    e.page = names[i];
    e.name = r.design->name();
    e.cells = r.design->size();
    e.valid = r.validation.valid;
    for (std::size_t k = 0; k < r.verifications.size(); ++k) {
      const auto& v = r.verifications[k];
      e.verdicts.emplace_back(v.rules, std::string(verifier::toString(v.verdict)));
      if (r.sources[k].baseline) e.baselines.push_back(v.rules);
    }
    e.plan = !r.plan ? std::string("-")
             : r.plan->ok() ? std::to_string(r.plan->schedule.rounds.size()) + " rounds"
                            : std::string("failed");
    e.thumbnail = reports::designThumbnailSvg(*r.design);
    entries.push_back(std::move(e));
  }
  const std::string index = (fs::path(o.out) / "index.html").string();
  writeOutputFile(index, reports::renderIndex(entries));
  std::cerr << "cairn report: wrote " << index << "\n";
  return code;
}

const CommandRegistration registration(60, [](CLI::App& app) -> std::function<int()> {
  auto o = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand(
      "report",
      "Write one self-contained HTML page per design (validation, verification per rule set, "
      "simulation per algorithm, a plan, and the commands that reproduce each figure); several "
      "files or a folder also give index.html. Verdicts as `cairn verify` gives them; baselines "
      "(physical, adjacent, alg2) are expected to fail. Exit 0 all valid and correct, 1 "
      "something fails (invalid design, counterexample of a rule set that is not a baseline, "
      "incomplete run, failed plan), 2 input error, 3 a limit "
      "stopped a verification or the run was interrupted.");
  sub->add_option("FILE", o->files, "shape files (.shape) or folders of them; - for stdin")
      ->required();
  sub->add_option("--rules", o->rules, "rule sets to verify (default: row physical)")->delimiter(',');
  sub->add_option("-o,--out", o->out,
                  "the page for one design (default: stdout), or DIR/ (ending in '/'; implied "
                  "by several designs) for the pages and index.html (created)");
  sub->add_flag("--json", o->json, "print one JSON document instead of HTML on stdout");
  sub->add_flag("--no-simulate", o->noSimulate, "leave out the simulation section");
  sub->add_flag("--robots-any", o->robotsAny,
                "add a robot-level section: verify --robots any for Alg 1A, 1B, 1C and 2 (a proof "
                "for every number of robots), each within --time-limit");
  sub->add_flag("--no-plan", o->noPlan, "leave out the plan section");
  sub->add_option("--robots", o->robots, "robots per simulation run (default 10)")
      ->check(wholeNumber(1, 1000));
  sub->add_option("--runs", o->runs, "simulation runs per algorithm, seeds 1.. (default 3)")
      ->check(wholeNumber(1, 100));
  sub->add_option("--engine", o->engine,
                  "explicit, induction, pdr or auto (default), as `cairn verify --engine`")
      ->check(CLI::IsMember({"auto", "explicit", "induction", "pdr"}));
  sub->add_option("--max-states", o->maxStates,
                  "per explicit verification (default: none; with auto, as for verify, it "
                  "chooses explicit search)")
      ->check(wholeNumber(0, maxOf<std::uint64_t>()));
  sub->add_option("--max-memory", o->maxMemory,
                  "per verification, every engine, as for verify (default: verify's share of "
                  "the machine)");
  sub->add_option("--time-limit", o->timeLimit, "seconds per verification (default 60)")
      ->check(seconds());
  sub->add_option("--drop-time-budget", o->dropTimeBudget,
                  "seconds of OMPL planning per drop in the plan section (default 0.2)")
      ->check(finiteNumber(0, 3600, true));
  return [o] { return runReport(*o); };
});

}  // namespace
}  // namespace cairn::tools
