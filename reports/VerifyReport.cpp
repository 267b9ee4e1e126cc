#include "reports/VerifyReport.h"

#include "reports/Escape.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "reports/GridText.h"
#include "reports/JsonCells.h"
#include "reports/Words.h"

namespace cairn::reports {

using geometry::Cell;
using verifier::Property;
using verifier::Verdict;
using verifier::Verification;

namespace {


nlohmann::json violationsJson(const std::vector<verifier::Violation>& vs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& v : vs)
    a.push_back({{"kind", std::string(toString(v.kind))}, {"cells", cellsJson(v.cells)}});
  return a;
}

nlohmann::json counterexampleJson(const Verification& v) {
  if (!v.counterexample) return nullptr;
  const auto& cx = *v.counterexample;
  nlohmann::json doc = {{"kind", std::string(toString(cx.kind))},
                        {"trace", cellsJson(cx.trace)},
                        {"cells", cellsJson(cx.cells())},
                        {"structure", cellsJson(cx.structure)},
                        {"violations", violationsJson(cx.violations)}};
  // SPEC §3's counterexample is a shortest one; a trace whose minimality is not established
  // (the directed search's) says so, and only such a trace carries the field.
  if (!cx.shortest) doc["shortest"] = false;
  return doc;
}

// SPEC §4.1 names the limit as a string; where the search stood goes beside it.
nlohmann::json limitJson(const Verification& v) {
  if (v.stats.limit == verifier::Limit::None) return nullptr;
  return std::string(limitName(v.stats.limit));
}

nlohmann::json limitDetailJson(const Verification& v) {
  if (v.stats.limit == verifier::Limit::None) return nullptr;
  nlohmann::json d = {{"layer", v.stats.limitLayer}, {"states", v.stats.states}};
  if (v.stats.limit != verifier::Limit::Interrupted) d["option"] = "--" + std::string(toString(v.stats.limit));
  return d;
}

nlohmann::json countsJson(const std::array<std::uint64_t, 3>& c) {
  return {{"dead_end", c[static_cast<int>(Property::DeadEnd)]},
          {"blocked", c[static_cast<int>(Property::Blocked)]},
          {"trapped", c[static_cast<int>(Property::Trapped)]}};
}

// SPEC §4's counts stay the unreduced ones; the reduction's own figures go beside them.
nlohmann::json symmetryJson(const Verification& v) {
  if (!v.symmetry) return nullptr;
  const auto& r = *v.symmetry;
  nlohmann::json group = nlohmann::json::array(), generators = nlohmann::json::array(),
                 layers = nlohmann::json::array();
  for (auto g : r.group) group.push_back(std::string(toString(g)));
  for (auto g : r.generators) generators.push_back(std::string(toString(g)));
  for (auto n : r.layerStates) layers.push_back(n);
  return {{"order", r.group.size()},
          {"generators", generators},
          {"elements", group},
          {"states_explored", r.states},
          {"protocol_states_explored", r.protocolStates},
          {"transitions_explored", r.transitions},
          {"violations_explored", countsJson(r.violations)},
          {"layer_states_explored", layers}};
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

bool drawable(const geometry::ShapeMap& design) {
  const auto& b = design.bounds();
  return !b.empty() && b.width() <= kMaxVerifyDrawnWidth && b.height() <= kMaxVerifyDrawnHeight;
}

std::string drawDesign(const geometry::ShapeMap& design) {
  return drawGrid(design.bounds(), [&](Cell c) {
    if (c == Cell{0, 0}) return 'M';
    return design.contains(c) ? '#' : '.';
  });
}

// The partial structure made by `trace` (all steps applied), with `marked` cells drawn as `mark`.
std::string drawStructure(const geometry::ShapeMap& design, const std::vector<Cell>& trace,
                          const std::vector<Cell>& marked, char mark) {
  std::map<Cell, char> glyphs;
  for (std::size_t i = 0; i < trace.size(); ++i) glyphs[trace[i]] = stepGlyph(i + 1);
  for (Cell c : marked)
    if (!glyphs.count(c) && c != Cell{0, 0}) glyphs[c] = mark;
  return drawGrid(design.bounds(), [&](Cell c) {
    if (c == Cell{0, 0}) return 'M';
    if (auto it = glyphs.find(c); it != glyphs.end()) return it->second;
    return design.contains(c) ? '+' : '.';
  });
}

std::string structureLegend() {
  return std::string("  M marker  ") + kStepGlyphLegend +
         " the block attached at that step  + empty design site  . outside the design";
}

std::string violationSentence(const verifier::Violation& v) {
  std::ostringstream out;
  switch (v.kind) {
    case Property::Blocked:
      out << toString(v.cells[0]) << " is blocked: " << toString(v.cells[1]) << " and "
          << toString(v.cells[2])
          << " hold blocks on opposite sides, so no block can be manoeuvred in and it can never "
             "be filled";
      break;
    case Property::Trapped:
      out << (v.cells.size() == 1 ? "the site " : "the sites ");
      for (std::size_t i = 0; i < v.cells.size(); ++i)
        out << (i ? ", " : "") << toString(v.cells[i]);
      out << (v.cells.size() == 1 ? " is" : " are") << " enclosed by blocks: no robot can reach "
          << (v.cells.size() == 1 ? "it" : "them") << " from outside";
      break;
    case Property::DeadEnd:
      out << "dead end: no site may take a block, but " << plural(v.cells.size(), "site", "sites")
          << " of the design " << (v.cells.size() == 1 ? "is" : "are") << " still empty (";
      for (std::size_t i = 0; i < v.cells.size() && i < 12; ++i)
        out << (i ? ", " : "") << toString(v.cells[i]);
      if (v.cells.size() > 12) out << ", ...";
      out << ")";
      break;
  }
  return out.str();
}

std::string summaryLine(const Verification& v, bool exploreAll) {
  std::ostringstream out;
  const auto& s = v.stats;
  out << "  " << plural(s.states, "state", "states");
  if (v.protocol) out << " (" << s.protocolStates << " protocol states)";
  out << ", " << plural(s.transitions, "transition", "transitions") << ", "
      << plural(s.layers, "layer", "layers") << ", " << seconds(s.seconds) << "\n";
  if (v.verdict == Verdict::Counterexample && v.counterexample && !v.counterexample->shortest)
    out << "  (found by the directed search, single walks through the rule set, replayed under "
           "it; the states above are those of the trace; no shorter one is ruled out)\n";
  else if (v.verdict == Verdict::Counterexample && !exploreAll)
    out << "  (stopped after layer " << s.counterexampleLayer
        << ", the first with a violation; --explore-all counts the whole state space)\n";
  if (s.violations[0] + s.violations[1] + s.violations[2] != 0)
    out << "  violating states: dead end " << s.violations[0] << ", blocked " << s.violations[1]
        << ", trapped " << s.violations[2] << "\n";
  if (v.symmetry) {
    const auto& r = *v.symmetry;
    std::string gens;
    for (auto g : r.generators) gens += (gens.empty() ? "" : ", ") + std::string(toString(g));
    out << "  symmetry: group of order " << r.group.size() << " ("
        << (gens.empty() ? std::string("identity only") : "generated by " + gens)
        << "); explored " << plural(r.states, "canonical state", "canonical states");
    if (v.protocol) out << " (" << r.protocolStates << " protocol states)";
    out << " and " << plural(r.transitions, "transition", "transitions") << " standing for the "
        << s.states << " and " << s.transitions << " above\n";
  }
  if (s.limit != verifier::Limit::None)
    out << "  stopped by " << limitPhrase(s.limit) << " at layer " << s.limitLayer << " after "
        << plural(s.states, "state", "states") << " in " << plural(s.layers, "layer", "layers")
        << " checked completely\n";
  return out.str();
}

std::string verdictWords(const Verification& v) {
  switch (v.verdict) {
    case Verdict::Correct:
      return "correct: no reachable partial structure has a dead end, a blocked site or a trapped "
             "site";
    case Verdict::Incomplete:
      return "incomplete";
    case Verdict::Counterexample: {
      const auto& cx = *v.counterexample;
      return "counterexample, a " + std::string(describe(cx.kind)) + " after " +
             plural(cx.trace.size(), "attachment", "attachments");
    }
  }
  return "?";
}


std::string replayHint(const std::string& file, const Verification& v, const VerifyAsked& asked) {
  return "replay it: " + asTyped(replayCommand(file, v, asked)) + "\n";
}

std::string& programNameStore() {
  static std::string name = "cairn";
  return name;
}

std::string counterexampleText(const geometry::ShapeMap& design, const Verification& v) {
  const auto& cx = *v.counterexample;
  std::ostringstream out;
  if (drawable(design)) out << "design:\n" << drawDesign(design);
  out << (cx.shortest ? "trace (marker-relative, shortest):\n"
                      : "trace (marker-relative; a counterexample, not shown to be shortest):\n");
  if (cx.trace.empty()) out << "  (none: the marker alone)\n";
  for (std::size_t i = 0; i < cx.trace.size(); ++i)
    out << "  " << (i + 1) << ". " << toString(cx.trace[i]) << "\n";
  const char mark = 'X';
  if (drawable(design)) {
    out << "partial structure after the trace:\n"
        << drawStructure(design, cx.trace,
                         cx.kind == Property::DeadEnd ? std::vector<Cell>{} : cx.cells(), mark)
        << structureLegend();
    if (cx.kind != Property::DeadEnd) out << "  X the " << describe(cx.kind);
    out << "\n";
  }
  for (const auto& viol : cx.violations) out << violationSentence(viol) << ".\n";
  return out.str();
}

}  // namespace

void setProgramName(std::string name) { programNameStore() = std::move(name); }

std::string asTyped(const std::string& command) {
  static const std::string cairn = "cairn ";
  if (command.rfind(cairn, 0) != 0) return command;
  return programNameStore() + " " + command.substr(cairn.size());
}

std::string rulesLabel(const std::string& rules, const std::string& variant) {
  return variant.empty() ? rules : rules + " (" + variant + ")";
}

std::string replayCommand(const std::string& file, const Verification& v, const VerifyAsked& asked) {
  if (!v.counterexample) return "";
  return replayCommand(file, v.rules, v.counterexample->trace, asked);
}

std::string replayCommand(const std::string& file, const std::string& rules,
                          const std::vector<Cell>& steps, const VerifyAsked& asked) {
  std::string trace;
  for (Cell c : steps)
    trace += (trace.empty() ? "" : " ") + std::to_string(c.x) + "," + std::to_string(c.y);
  std::string cmd = "cairn replay " + shellWord(file) + " --rules " + rules;
  if (!asked.variant.empty()) cmd += " --variant " + asked.variant;
  if (!asked.marker.empty()) cmd += " --marker " + shellWord(asked.marker);
  // An empty trace (the marker alone is the counterexample) still needs the argument.
  return cmd + " --trace \"" + trace + "\"";
}

nlohmann::json verificationJson(const Verification& v, bool exploreAll) {
  nlohmann::json layers = nlohmann::json::array();
  for (auto n : v.stats.layerStates) layers.push_back(n);
  return {{"rules", v.rules},
          {"states", v.stats.states},
          {"transitions", v.stats.transitions},
          {"verdict", std::string(toString(v.verdict))},
          {"violations", countsJson(v.stats.violations)},
          {"counterexample", counterexampleJson(v)},
          {"protocol_states", v.stats.protocolStates},
          {"layers", v.stats.layers},
          {"layer_states", layers},
          {"elapsed_seconds", v.stats.seconds},
          {"explore_all", exploreAll},
          {"limit", limitJson(v)},
          {"limit_detail", limitDetailJson(v)},
          {"symmetry", symmetryJson(v)}};
}

namespace {

nlohmann::json variantJson(const std::string& variant) {
  return variant.empty() ? nlohmann::json(nullptr) : nlohmann::json(variant);
}

}  // namespace

nlohmann::json explicitVerificationJson(const Verification& v, bool exploreAll,
                                        const std::string& variant) {
  nlohmann::json doc = verificationJson(v, exploreAll);
  doc["engine"] = "explicit";
  doc["variant"] = variantJson(variant);
  return doc;
}

nlohmann::json portfolioSearchJson(const Verification& v, const std::string& variant,
                                   const verifier::DirectedSearchResult* directed) {
  nlohmann::json doc = explicitVerificationJson(v, false, variant);
  if (directed) {
    doc["engine"] = "directed";
    doc["directed"] = {{"walks", directed->walks},
                       {"attachments", directed->attachments},
                       {"seconds", directed->seconds}};
  }
  return doc;
}

nlohmann::json resourcesJson(const Verification& v) {
  return {{"engine_peak_bytes", v.stats.peakMemoryBytes},
          {"stored_layer_bytes", v.stats.storedLayerBytes}};
}

std::string verificationText(const std::string& file, const geometry::ShapeMap& design,
                             const Verification& v, bool exploreAll, const VerifyAsked& asked) {
  std::ostringstream out;
  out << rulesLabel(v.rules, asked.variant) << " on " << file << " ("
      << plural(design.size(), "cell", "cells") << ", marker "
      << (asked.marker.empty() ? std::string("(0, 0)")
                               : "at the file's (" + asked.marker + "), shown as (0, 0)")
      << "): " << verdictWords(v) << "\n"
      << summaryLine(v, exploreAll);
  if (v.counterexample) out << counterexampleText(design, v) << replayHint(file, v, asked);
  return out.str();
}

Verdict combinedVerdict(const std::vector<MarkerRun>& runs) {
  bool incomplete = false;
  for (const auto& r : runs) {
    if (!r.result) continue;
    if (r.result->verdict == Verdict::Counterexample) return Verdict::Counterexample;
    if (r.result->verdict == Verdict::Incomplete) incomplete = true;
  }
  return incomplete ? Verdict::Incomplete : Verdict::Correct;
}

nlohmann::json allMarkersJson(const std::string& rules, const std::vector<MarkerRun>& runs,
                              bool exploreAll, const std::string& variant) {
  std::uint64_t states = 0, transitions = 0, protocolStates = 0;
  std::array<std::uint64_t, 3> violations{};
  double secs = 0;
  nlohmann::json markers = nlohmann::json::array();
  nlohmann::json firstCounterexample = nullptr;
  nlohmann::json firstLimit = nullptr, firstLimitDetail = nullptr;
  for (const auto& r : runs) {
    if (!r.result) {
      markers.push_back(
          {{"marker", cellJson(r.marker)}, {"verdict", "skipped"}, {"reason", r.skipped}});
      continue;
    }
    const Verification& v = *r.result;
    states += v.stats.states;
    transitions += v.stats.transitions;
    protocolStates += v.stats.protocolStates;
    for (int i = 0; i < 3; ++i) violations[i] += v.stats.violations[i];
    secs += v.stats.seconds;
    nlohmann::json cx = counterexampleJson(v);
    if (!cx.is_null() && firstCounterexample.is_null()) {
      firstCounterexample = cx;
      firstCounterexample["marker"] = cellJson(r.marker);
    }
    if (firstLimit.is_null() && v.stats.limit != verifier::Limit::None) {
      firstLimit = limitJson(v);
      firstLimitDetail = limitDetailJson(v);
      firstLimitDetail["marker"] = cellJson(r.marker);
    }
    markers.push_back({{"marker", cellJson(r.marker)},
                       {"verdict", std::string(toString(v.verdict))},
                       {"states", v.stats.states},
                       {"transitions", v.stats.transitions},
                       {"protocol_states", v.stats.protocolStates},
                       {"violations", countsJson(v.stats.violations)},
                       {"counterexample", cx},
                       {"limit", limitJson(v)},
                       {"symmetry", symmetryJson(v)}});
  }
  return {{"rules", rules},
          {"states", states},
          {"transitions", transitions},
          {"verdict", std::string(toString(combinedVerdict(runs)))},
          {"violations", countsJson(violations)},
          {"counterexample", firstCounterexample},
          {"protocol_states", protocolStates},
          {"elapsed_seconds", secs},
          {"explore_all", exploreAll},
          {"limit", firstLimit},
          {"limit_detail", firstLimitDetail},
          {"markers", markers},
          {"variant", variantJson(variant)}};
}

std::string allMarkersText(const std::string& file, const std::string& rules,
                           const std::vector<MarkerRun>& runs, bool exploreAll,
                           const std::string& variant) {
  std::ostringstream out;
  std::size_t failing = 0, incomplete = 0, skipped = 0;
  for (const auto& r : runs) {
    if (!r.result)
      ++skipped;
    else if (r.result->verdict == Verdict::Counterexample)
      ++failing;
    else if (r.result->verdict == Verdict::Incomplete)
      ++incomplete;
  }
  const std::size_t checked = runs.size() - skipped;
  out << rulesLabel(rules, variant) << " on " << file << " with every marker position ("
      << plural(runs.size(), "marker", "markers") << ", in the file's marker frame): ";
  if (failing)
    out << "counterexample for " << failing << " of " << checked;
  else if (incomplete)
    out << "incomplete for " << incomplete << " of " << checked;
  else
    out << "correct for all " << checked;
  if (skipped) out << " (" << skipped << " skipped)";
  out << "\n";
  for (const auto& r : runs) {
    out << "  marker " << toString(r.marker) << ": ";
    if (!r.result) {
      out << "skipped: " << r.skipped << "\n";
      continue;
    }
    const Verification& v = *r.result;
    out << toString(v.verdict);
    if (v.counterexample)
      out << " (" << describe(v.counterexample->kind) << " after "
          << plural(v.counterexample->trace.size(), "attachment", "attachments") << ")";
    if (v.stats.limit != verifier::Limit::None) out << " (" << limitPhrase(v.stats.limit) << ")";
    out << ", " << plural(v.stats.states, "state", "states") << "\n";
  }
  for (const auto& r : runs) {
    if (!r.result || !r.result->counterexample) continue;
    out << "first failing marker " << toString(r.marker)
        << " (coordinates below are relative to it):\n"
        << summaryLine(*r.result, exploreAll) << counterexampleText(r.design, *r.result)
        << replayHint(file, *r.result,
                      {std::to_string(r.marker.x) + "," + std::to_string(r.marker.y), variant});
    break;
  }
  return out.str();
}

nlohmann::json replayJson(const std::string& rules, const verifier::ReplayResult& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const auto& s = r.steps[i];
    nlohmann::json kinds = nlohmann::json::array();
    for (Property p : s.violations) kinds.push_back(std::string(toString(p)));
    steps.push_back({{"step", i + 1},
                     {"cell", cellJson(s.cell)},
                     {"allowed", s.allowed},
                     {"reason", s.allowed ? nlohmann::json(nullptr) : nlohmann::json(s.reason)},
                     {"violations", kinds}});
  }
  nlohmann::json refused = nullptr;
  if (r.refused) {
    const auto& s = r.steps[*r.refused];
    refused = {{"step", *r.refused + 1}, {"cell", cellJson(s.cell)}, {"reason", s.reason}};
  }
  return {{"rules", rules},
          {"trace_length", r.traceLength},
          {"steps", steps},
          {"refused", refused},
          {"structure", cellsJson(r.structure)},
          {"complete", r.complete},
          {"violations", violationsJson(r.violations)}};
}

std::string replayText(const std::string& file, const std::string& rules,
                       const geometry::ShapeMap& design, const verifier::ReplayResult& r) {
  std::ostringstream out;
  const std::size_t applied = r.refused ? *r.refused : r.steps.size();
  out << "replay of " << plural(r.traceLength, "step", "steps") << " on " << file << " under "
      << rules << ": ";
  if (r.refused)
    out << "step " << (*r.refused + 1) << " is not allowed (later steps not replayed)";
  else
    out << "every step is allowed";
  out << "; the final partial structure "
      << (r.violations.empty() ? "violates no property" : "violates a property") << "\n";
  std::vector<Cell> trace;
  const bool draw = drawable(design);
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const auto& s = r.steps[i];
    out << "step " << (i + 1) << ": " << toString(s.cell);
    if (!s.allowed) {
      out << " NOT ALLOWED under " << rules << ": "
          << (s.reason.empty() ? "the rule set does not permit it here" : s.reason) << "\n";
      if (draw)
        out << drawStructure(design, trace, {s.cell}, '?') << structureLegend()
            << "  ? the refused site\n";
      break;
    }
    trace.push_back(s.cell);
    out << " allowed";
    if (!s.violations.empty()) {
      out << "; now violated:";
      for (Property p : s.violations) out << " " << describe(p);
    }
    out << "\n";
    if (draw) out << drawStructure(design, trace, {}, '+');
  }
  // A refused step already printed the legend (with '?') under its picture.
  const bool refused =
      std::any_of(r.steps.begin(), r.steps.end(), [](const auto& s) { return !s.allowed; });
  if (draw && applied > 0 && !refused) out << structureLegend() << "\n";
  out << "final partial structure: " << plural(r.structure.size(), "block", "blocks") << " of "
      << design.size() << (r.complete ? " (complete)" : "") << "\n";
  for (const auto& v : r.violations) out << violationSentence(v) << ".\n";
  return out.str();
}

nlohmann::json distributedJson(const verifier::Verification& v,
                               const verifier::DistributedStats& cost) {
  return {{"ranks", cost.ranks},
          {"bytes_sent", cost.bytesSent},
          {"bytes_sent_per_state",
           v.stats.protocolStates
               ? static_cast<double>(cost.bytesSent) / static_cast<double>(v.stats.protocolStates)
               : 0.0},
          {"exchange_rounds", cost.rounds},
          {"layer_seconds", cost.layerSeconds}};
}

nlohmann::json checkpointJson(const std::string& file, const std::string& resumedFrom,
                              const verifier::DistributedStats& cost) {
  return {
      {"file", file.empty() ? nlohmann::json(nullptr) : nlohmann::json(file)},
      {"written", cost.checkpoints},
      {"resumed_from", resumedFrom.empty() ? nlohmann::json(nullptr) : nlohmann::json(resumedFrom)},
      {"resumed_layer", cost.resumedLayer}};
}

}  // namespace cairn::reports
