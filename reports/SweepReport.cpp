#include "reports/SweepReport.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "geometry/ShapeWriter.h"
#include "reports/JsonCells.h"
#include "reports/SvgGrid.h"

namespace cairn::reports {

using geometry::Cell;
using verifier::Property;
using verifier::SweepFailure;
using verifier::SweepRow;

namespace {

std::vector<Cell> cellsFrom(const nlohmann::json& a) {
  std::vector<Cell> out;
  for (const auto& c : a) out.push_back({c.at(0).get<int>(), c.at(1).get<int>()});
  return out;
}

Property propertyNamed(const std::string& s) {
  for (Property p : verifier::kProperties)
    if (verifier::toString(p) == s) return p;
  throw nlohmann::json::other_error::create(501, "unknown violation kind '" + s + "'", nullptr);
}

std::string traceArgument(const std::vector<Cell>& trace) {
  std::string t;
  for (Cell c : trace) t += (t.empty() ? "" : " ") + std::to_string(c.x) + "," + std::to_string(c.y);
  return t;
}

std::string replayLine(const verifier::SweepRules& rules, const std::string& file,
                       const std::vector<Cell>& trace) {
  std::string line = "cairn replay " + file + " --rules " + rules.info->name;
  if (!rules.variant.empty()) line += " --variant " + rules.variant;
  return line + " --trace \"" + traceArgument(trace) + "\"";
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

nlohmann::json sweepRowJson(const SweepRow& row) {
  nlohmann::json first = nullptr;
  if (row.firstFailure) {
    const SweepFailure& f = *row.firstFailure;
    const Cell marker = verifier::orientedMarker(row.firstFailingCells, f.where);
    first = {{"design", *row.firstFailingDesign},
             {"design_cells", cellsJson(row.firstFailingCells)},
             {"orientation", f.where.orientation.index()},
             {"orientation_name", std::string(geometry::toString(f.where.orientation))},
             {"marker_index", f.where.markerIndex},
             {"edge", f.where.edge ? nlohmann::json(std::string(geometry::toString(*f.where.edge)))
                                   : nlohmann::json(nullptr)},
             {"weight", f.where.weight},
             {"oriented_cells", cellsJson(verifier::orientedCells(row.firstFailingCells, f.where))},
             {"marker", cellJson(marker)},
             {"marker_edge",
              f.where.edge ? nlohmann::json(std::string(
                                 geometry::toString(f.where.orientation.apply(*f.where.edge))))
                           : nlohmann::json(nullptr)},
             {"kind", std::string(verifier::toString(f.kind))},
             {"trace", cellsJson(f.trace)},
             {"violation_cells", cellsJson(f.cells)}};
  }
  return {{"cells", row.cells},
          {"designs", row.designs},
          {"markers", row.markers},
          {"counterexamples", row.counterexampleTotal()},
          {"designs_total", row.designsTotal},
          {"complete", row.complete()},
          {"buildable", row.buildable},
          {"orientations", row.orientations},
          {"markers_raw", row.markersRaw},
          {"states", row.states},
          {"max_states", row.maxStates},
          {"transitions", row.transitions},
          {"correct", row.correct},
          {"incomplete", row.incomplete},
          {"violations",
           {{"dead_end", row.counterexamples[0]},
            {"blocked", row.counterexamples[1]},
            {"trapped", row.counterexamples[2]}}},
          {"counterexamples_raw", row.counterexamplesRaw},
          {"failing_designs", row.failingDesigns},
          {"buildable_failing_designs", row.buildableFailingDesigns},
          {"buildable_counterexamples", row.buildableCounterexamples},
          {"cpu_seconds", row.cpuSeconds},
          {"wall_seconds", row.wallSeconds},
          {"first_failure", first}};
}

SweepRow sweepRowFromJson(const nlohmann::json& j) {
  SweepRow r;
  r.cells = j.at("cells").get<int>();
  r.designs = j.at("designs").get<std::uint64_t>();
  r.markers = j.at("markers").get<std::uint64_t>();
  r.designsTotal = j.at("designs_total").get<std::uint64_t>();
  r.buildable = j.at("buildable").get<std::uint64_t>();
  r.orientations = j.at("orientations").get<std::uint64_t>();
  r.markersRaw = j.at("markers_raw").get<std::uint64_t>();
  r.states = j.at("states").get<std::uint64_t>();
  r.maxStates = j.at("max_states").get<std::uint64_t>();
  r.transitions = j.at("transitions").get<std::uint64_t>();
  r.correct = j.at("correct").get<std::uint64_t>();
  r.incomplete = j.at("incomplete").get<std::uint64_t>();
  const auto& v = j.at("violations");
  r.counterexamples = {v.at("dead_end").get<std::uint64_t>(), v.at("blocked").get<std::uint64_t>(),
                       v.at("trapped").get<std::uint64_t>()};
  r.counterexamplesRaw = j.at("counterexamples_raw").get<std::uint64_t>();
  r.failingDesigns = j.at("failing_designs").get<std::uint64_t>();
  r.buildableFailingDesigns = j.at("buildable_failing_designs").get<std::uint64_t>();
  r.buildableCounterexamples = j.at("buildable_counterexamples").get<std::uint64_t>();
  r.cpuSeconds = j.at("cpu_seconds").get<double>();
  r.wallSeconds = j.at("wall_seconds").get<double>();
  const auto& f = j.at("first_failure");
  if (!f.is_null()) {
    r.firstFailingDesign = f.at("design").get<std::uint64_t>();
    r.firstFailingCells = cellsFrom(f.at("design_cells"));
    SweepFailure x;
    x.where.orientation = geometry::Symmetry(f.at("orientation").get<std::uint8_t>());
    x.where.markerIndex = f.at("marker_index").get<std::uint32_t>();
    if (!f.at("edge").is_null()) x.where.edge = geometry::parseDirection(f.at("edge").get<std::string>());
    x.where.weight = f.at("weight").get<std::uint32_t>();
    x.kind = propertyNamed(f.at("kind").get<std::string>());
    x.trace = cellsFrom(f.at("trace"));
    x.cells = cellsFrom(f.at("violation_cells"));
    r.firstFailure = std::move(x);
  }
  return r;
}

nlohmann::json sweepJson(const std::string& label, bool holes, const std::vector<SweepRow>& rows) {
  nlohmann::json sizes = nlohmann::json::array();
  for (const SweepRow& r : rows) sizes.push_back(sweepRowJson(r));
  return {{"rules", label}, {"holes", holes}, {"sizes", sizes}};
}

std::string sweepTable(const std::vector<std::string>& labels,
                       const std::vector<std::vector<SweepRow>>& rows) {
  std::size_t nameWidth = 5;
  for (const auto& l : labels) nameWidth = std::max(nameWidth, l.size());
  std::ostringstream out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%-*s %5s %15s %9s %9s %9s %12s %7s %9s %8s %8s %8s %8s %10s %8s\n",
                static_cast<int>(nameWidth), "rules", "cells", "designs", "buildable", "markers",
                "raw", "states", "max", "correct", "dead_end", "blocked", "trapped", "failing",
                "(buildable)", "cpu s");
  out << buf;
  for (std::size_t r = 0; r < labels.size() && r < rows.size(); ++r)
    for (const SweepRow& row : rows[r]) {
      const std::string designs =
          row.complete() ? std::to_string(row.designs)
                         : std::to_string(row.designs) + "/" + std::to_string(row.designsTotal);
      std::snprintf(buf, sizeof buf,
                    "%-*s %5d %15s %9llu %9llu %9llu %12llu %7llu %9llu %8llu %8llu %8llu %8llu "
                    "%10llu %8s\n",
                    static_cast<int>(nameWidth), labels[r].c_str(), row.cells, designs.c_str(),
                    static_cast<unsigned long long>(row.buildable),
                    static_cast<unsigned long long>(row.markers),
                    static_cast<unsigned long long>(row.markersRaw),
                    static_cast<unsigned long long>(row.states),
                    static_cast<unsigned long long>(row.maxStates),
                    static_cast<unsigned long long>(row.correct),
                    static_cast<unsigned long long>(row.counterexamples[0]),
                    static_cast<unsigned long long>(row.counterexamples[1]),
                    static_cast<unsigned long long>(row.counterexamples[2]),
                    static_cast<unsigned long long>(row.failingDesigns),
                    static_cast<unsigned long long>(row.buildableFailingDesigns),
                    fixed(row.cpuSeconds, 2).c_str());
      out << buf;
    }
  return out.str();
}

std::string sweepCsv(const std::vector<std::string>& labels,
                     const std::vector<std::vector<SweepRow>>& rows, std::uint64_t maxFiles) {
  std::ostringstream out;
  out << "rules,cells,designs,designs_total,complete,buildable,orientations,markers,markers_raw,"
         "states,max_states,transitions,correct,incomplete,dead_end,blocked,trapped,"
         "counterexamples,counterexamples_raw,failing_designs,buildable_failing_designs,"
         "buildable_counterexamples,first_failing_design,cpu_seconds,wall_seconds,files_written,"
         "files_not_written\n";
  for (std::size_t r = 0; r < labels.size() && r < rows.size(); ++r)
    for (const SweepRow& row : rows[r]) {
      out << labels[r] << "," << row.cells << "," << row.designs << "," << row.designsTotal << ","
          << (row.complete() ? "true" : "false") << "," << row.buildable << ","
          << row.orientations << "," << row.markers << "," << row.markersRaw << "," << row.states
          << "," << row.maxStates << "," << row.transitions << "," << row.correct << ","
          << row.incomplete << "," << row.counterexamples[0] << "," << row.counterexamples[1]
          << "," << row.counterexamples[2] << "," << row.counterexampleTotal() << ","
          << row.counterexamplesRaw << "," << row.failingDesigns << ","
          << row.buildableFailingDesigns << "," << row.buildableCounterexamples << ","
          << (row.firstFailingDesign ? std::to_string(*row.firstFailingDesign) : std::string())
          << "," << fixed(row.cpuSeconds, 3) << "," << fixed(row.wallSeconds, 3) << ","
          << failingFilesWritten(row, maxFiles) << ","
          << row.failingDesigns - failingFilesWritten(row, maxFiles) << "\n";
    }
  return out.str();
}

std::string failingShapeText(const verifier::SweepRules& rules, int cells, std::uint64_t index,
                             const std::vector<Cell>& design, bool buildable,
                             const verifier::DesignOutcome& outcome, const std::string& file) {
  const SweepFailure& best = *outcome.shortest();
  const std::string label = rules.label();
  const geometry::ShapeMap shape = verifier::caseShape(
      design, best.where, label + "-" + std::to_string(cells) + "-" + std::to_string(index));
  const Cell marker = verifier::orientedMarker(design, best.where);
  std::ostringstream out;
  out << "; cairn sweep: " << label << " fails on this design of " << cells
      << " cells (index " << index << " in the enumeration of its size, from 0; robot-buildable: "
      << (buildable ? "yes" : "no") << ")\n";
  out << "; failing marker classes: " << outcome.failures.size() << " of " << outcome.classes
      << " (" << outcome.counterexamples[0] << " dead_end, " << outcome.counterexamples[1]
      << " blocked, " << outcome.counterexamples[2] << " trapped)\n";
  // The failing markers in this file's orientation, in this file's frame.
  std::set<std::string> here;
  std::uint64_t elsewhere = 0;
  for (const SweepFailure& f : outcome.failures) {
    if (!(f.where.orientation == best.where.orientation)) {
      ++elsewhere;
      continue;
    }
    const Cell m = verifier::orientedMarker(design, f.where) - marker;
    std::string s = "--marker " + std::to_string(m.x) + "," + std::to_string(m.y);
    if (f.where.edge)
      s += " (marker-edge " +
           std::string(geometry::toString(f.where.orientation.apply(*f.where.edge))) + ")";
    here.insert(s);
  }
  out << "; failing markers here:";
  for (const std::string& s : here) out << " " << s << ";";
  out << "\n";
  if (elsewhere != 0)
    out << "; and " << elsewhere << (elsewhere == 1 ? " failing class" : " failing classes")
        << " in the mirror image of this file\n";
  out << "; shortest counterexample: " << verifier::toString(best.kind) << " after "
      << best.trace.size() << (best.trace.size() == 1 ? " attachment" : " attachments")
      << ", marker M" << (best.where.edge ? " with marker-edge " +
                                                std::string(geometry::toString(
                                                    best.where.orientation.apply(*best.where.edge)))
                                          : std::string())
      << "\n";
  out << "; replay: " << replayLine(rules, file, best.trace) << "\n";
  out << "; verify: cairn verify " << file << " --rules " << rules.info->name
      << (rules.variant.empty() ? "" : " --variant " + rules.variant) << "\n";
  out << geometry::writeShape(shape);
  return out.str();
}

std::string failureSvg(const std::vector<Cell>& design, const SweepFailure& failure,
                       const std::string& caption) {
  const geometry::ShapeMap shape = verifier::caseShape(design, failure.where);
  geometry::Box box = shape.bounds();
  box = {box.minX - 1, box.minY - 1, box.maxX + 1, box.maxY + 1};
  SvgGrid svg(box, 28);
  for (Cell c : shape.cells()) svg.paint(c, CellPaint::ToFill);
  svg.paint({0, 0}, CellPaint::Marker);
  for (std::size_t i = 0; i < failure.trace.size(); ++i) {
    svg.paint(failure.trace[i], CellPaint::Block);
    svg.label(failure.trace[i], std::to_string(i + 1));
  }
  switch (failure.kind) {
    case Property::Blocked:
      if (!failure.cells.empty()) svg.paint(failure.cells.front(), CellPaint::Problem);
      break;
    case Property::Trapped:
      for (Cell c : failure.cells) svg.paint(c, CellPaint::Highlight);
      break;
    case Property::DeadEnd:
      for (Cell c : failure.cells) svg.paint(c, CellPaint::Problem);
      break;
  }
  svg.caption(caption);
  return svg.render();
}

std::string sweepStopped(const verifier::SweepResult& result, int minCells) {
  if (result.limit == verifier::Limit::None) return "";
  std::string how = std::string(result.limit == verifier::Limit::Time ? "stopped by --time-limit"
                                                                      : "interrupted") +
                    " at " + std::to_string(result.stoppedAtCells) + " cells after " +
                    std::to_string(result.stoppedAfterDesigns) + " designs of that size";
  for (const auto& row : result.state.rows.front())
    if (row.cells == result.stoppedAtCells) how += " (of " + std::to_string(row.designsTotal) + ")";
  if (result.stoppedAtCells > minCells)
    how += "; sizes " + std::to_string(minCells) + " to " +
           std::to_string(result.stoppedAtCells - 1) + " are complete";
  return how;
}

nlohmann::json sweepDocument(const std::vector<std::string>& labels, bool holes,
                             const verifier::SweepResult& result, int minCells, int maxCells) {
  nlohmann::json doc;
  if (labels.size() == 1) {
    doc = sweepJson(labels[0], holes, result.state.rows[0]);
  } else {
    nlohmann::json sweeps = nlohmann::json::array();
    for (std::size_t r = 0; r < labels.size(); ++r)
      sweeps.push_back(sweepJson(labels[r], holes, result.state.rows[r]));
    doc = {{"sweeps", sweeps}};
  }
  const bool stopped = result.limit != verifier::Limit::None;
  doc["min_cells"] = minCells;
  doc["max_cells"] = maxCells;
  doc["complete"] = !stopped;
  doc["limit"] = stopped ? nlohmann::json(std::string(verifier::limitName(result.limit)))
                         : nlohmann::json(nullptr);
  doc["limit_detail"] = stopped ? nlohmann::json{{"cells", result.stoppedAtCells},
                                                 {"designs_done", result.stoppedAfterDesigns},
                                                 {"message", sweepStopped(result, minCells)}}
                                : nlohmann::json(nullptr);
  if (stopped) doc["verdict"] = "incomplete";
  doc["run_seconds"] = result.seconds;
  return doc;
}

std::string firstFailureSvg(const std::string& label, const verifier::SweepRow& row) {
  const verifier::SweepFailure& f = *row.firstFailure;
  std::string caption = label + ", " + std::to_string(row.cells) + " cells: " +
                        std::string(verifier::toString(f.kind)) + " after " +
                        std::to_string(f.trace.size()) +
                        (f.trace.size() == 1 ? " attachment" : " attachments");
  if (f.where.edge)
    caption += " (marker-edge " +
               std::string(geometry::toString(f.where.orientation.apply(*f.where.edge))) + ")";
  return failureSvg(row.firstFailingCells, f, caption);
}

nlohmann::json sweepDistributionJson(const verifier::SweepDistribution& d) {
  return {{"ranks", d.ranks},
          {"designs_by_rank", d.designsByRank},
          {"bytes_sent", d.bytesSent},
          {"messages", d.messages}};
}

}  // namespace cairn::reports
