#include "reports/PlanReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "planner/FootprintChecker.h"
#include "reports/GridText.h"
#include "reports/JsonCells.h"
#include "reports/SvgGrid.h"
#include "verifier/Property.h"

namespace cairn::reports {

using geometry::Cell;
using planner::BuildPlan;
using planner::PlannedDrop;

namespace {


double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Light, distinguishable fills for rounds (cycled); the marker stays white as in the paper.
const char* roundFill(std::size_t round) {
  static const char* palette[] = {"#8dd3c7", "#ffffb3", "#bebada", "#fb8072", "#80b1d3",
                                  "#fdb462", "#b3de69", "#fccde5", "#d9d9d9", "#bc80bd",
                                  "#ccebc5", "#ffed6f"};
  return palette[(round - 1) % (sizeof palette / sizeof palette[0])];
}
// Darker strokes of the same hues for the drop paths.
const char* roundStroke(std::size_t round) {
  static const char* palette[] = {"#1b9e77", "#b8a000", "#7570b3", "#d95f02", "#1f78b4",
                                  "#e08214", "#4d9221", "#c51b7d", "#666666", "#762a83",
                                  "#33a02c", "#b15928"};
  return palette[(round - 1) % (sizeof palette / sizeof palette[0])];
}

std::string failureKind(const planner::Schedule& s) {
  return s.provenImpossible ? "no-order" : "stuck";
}

}  // namespace

char roundGlyph(std::size_t round) { return stepGlyph(round); }

std::string_view planVerdictWord(const BuildPlan& plan) {
  switch (plan.outcome()) {
    case planner::PlanOutcome::Ok:
      return "ok";
    case planner::PlanOutcome::Failed:
      return "FAILED";
    case planner::PlanOutcome::OutOfBudget:
      return "incomplete";
  }
  return "";
}

std::string planBudgetAdvice(const BuildPlan& plan) {
  const planner::Schedule& s = plan.schedule;
  if (!s.complete)
    return s.budgetHit && s.budgetLimit == verifier::Limit::Memory
               ? "no complete order was found before the exact schedule search reached "
                 "--max-memory, and none was shown impossible: a larger --max-memory may find one"
           : s.budgetHit ? "no complete order was found before the exact schedule search reached "
                           "--max-states, and none was shown impossible: a larger --max-states "
                           "may find one"
                       : s.deadEndTrace
                             ? "the greedy schedule reached a dead end of the rule set (the "
                               "counterexample above) and the design is too large for the exact "
                               "search, so no complete order was found and none was shown "
                               "impossible: another order may still finish the design"
                             : "the greedy schedule got stuck and the design is too large for the "
                               "exact search, so no complete order was found and none was shown "
                               "impossible (`cairn verify` decides whether the rule set can "
                               "finish this design)";
  return "every failed drop found no collision-free path within --drop-time-budget; a path may "
         "still exist, and a larger budget may find it";
}

nlohmann::json planJson(const BuildPlan& plan, const planner::PartialOrder* order) {
  nlohmann::json doc = planJson(plan);
  if (order)
    doc["partial_order"] = {{"complete", order->complete},
                            {"states", order->states},
                            {"protocol_states", order->protocolStates},
                            {"pairs", order->precedes.size()},
                            {"reduction_edges", order->reduction.size()}};
  return doc;
}

std::string planText(const std::string& file, const geometry::ShapeMap& design,
                     const BuildPlan& plan, const planner::PartialOrder* order,
                     const VerifyAsked& asked) {
  std::string text = planText(file, design, plan, asked);
  if (order)
    text += "partial order: " + std::to_string(order->precedes.size()) + " pairs, " +
            std::to_string(order->reduction.size()) +
            " edges after transitive reduction, from " + std::to_string(order->states) +
            " reachable partial structures" +
            (order->complete ? "" : " (INCOMPLETE: the state cap was reached)") + "\n";
  return text;
}

nlohmann::json planJson(const BuildPlan& plan) {
  const planner::Schedule& s = plan.schedule;
  nlohmann::json drops = nlohmann::json::array();
  for (const PlannedDrop& d : plan.drops) {
    nlohmann::json path = nlohmann::json::array();
    for (const planner::Pose& p : d.result.waypoints)
      path.push_back({round3(p.x), round3(p.y), round3(p.yaw)});
    drops.push_back({{"site", cellJson(d.site)},
                     {"round", d.round},
                     {"ok", d.result.ok},
                     {"path_length", round3(d.result.pathLength)},
                     {"failure", d.result.ok ? nlohmann::json(nullptr)
                                             : nlohmann::json(toString(d.result.failure))},
                     {"reason", d.result.reason},
                     {"planning_seconds", d.result.planningSeconds},
                     {"structure_blocks", d.structure.size()},
                     {"path", path}});
  }
  nlohmann::json schedule = nlohmann::json::array();
  for (const auto& r : s.rounds) schedule.push_back(cellsJson(r));

  nlohmann::json failure = nullptr;
  if (!s.complete) {
    failure = {{"kind", failureKind(s)},
               {"message", s.stuckReason},
               {"structure", cellsJson(s.stuckStructure)}};
    // A dead end of the rule set, as verify's counterexample field writes one.
    if (s.deadEndTrace)
      failure["counterexample"] = {{"kind", std::string(toString(verifier::Property::DeadEnd))},
                                   {"trace", cellsJson(*s.deadEndTrace)}};
  } else if (!plan.ok()) {
    const PlannedDrop& d = *plan.failedDrops().front();
    failure = {{"kind", toString(d.result.failure)},
               {"message", d.result.reason},
               {"site", cellJson(d.site)},
               {"round", d.round},
               {"structure", cellsJson(d.structure)}};
  }
  return {{"rules", s.rules},
          {"rounds", s.rounds.size()},
          {"drops", drops},
          {"ok", plan.ok()},
          {"outcome", toString(plan.outcome())},
          {"robots", s.robots},
          {"complete", s.complete},
          {"optimal", s.optimal},
          {"method", toString(s.method)},
          {"lower_bound", s.lowerBound},
          {"exact_states", s.statesExplored},
          {"note", s.note},
          {"schedule", schedule},
          {"planning_seconds", plan.planningSeconds},
          {"failure", failure},
          {"robot", nlohmann::json::parse(planner::toJson(plan.robot))}};
}

std::string planText(const std::string& file, const geometry::ShapeMap& design,
                     const BuildPlan& plan, const VerifyAsked& asked) {
  const planner::Schedule& s = plan.schedule;
  std::ostringstream out;
  out << "plan of " << file << " (" << design.size() << " cells) under " << s.rules << " with "
      << s.robots << (s.robots == 1 ? " robot" : " robots") << ": ";
  const std::size_t failed = plan.failedDrops().size();
  // The headline carries the verdict of the whole plan, so that an order found optimal is not
  // read as a plan that works when drops fail below it.
  if (!s.complete)
    out << planVerdictWord(plan) << ": no complete order\n";
  else
    out << planVerdictWord(plan) << ": " << s.rounds.size()
        << (s.rounds.size() == 1 ? " round" : " rounds") << ", order "
        << (s.optimal ? "optimal" : "not proven optimal") << " (" << s.note << ")"
        << (failed ? ", but " + std::to_string(failed) + (failed == 1 ? " drop fails" : " drops fail")
                   : std::string())
        << "\n";

  std::map<Cell, std::size_t> roundOf;
  for (std::size_t r = 0; r < s.rounds.size(); ++r)
    for (Cell c : s.rounds[r]) roundOf[c] = r + 1;
  out << "\nschedule (the round that places each block):\n";
  out << drawGrid(design.bounds(), [&](Cell c) {
    if (c == Cell{0, 0}) return 'M';
    if (auto it = roundOf.find(c); it != roundOf.end()) return roundGlyph(it->second);
    return design.contains(c) ? '+' : '.';
  });
  out << "  M marker  " << kStepGlyphLegend
      << " the round that places the block  + not placed  . outside the design\n";

  const planner::RobotModel& m = plan.robot;
  out << "\nrobot: base " << fixed(m.baseLength, 2) << " x " << fixed(m.baseWidth, 2)
      << " blocks, held block " << fixed(m.gripperForward, 2) << " ahead, "
      << toString(m.turning) << " radius " << fixed(m.turningRadius, 2) << ", gripper "
      << toString(m.gripper) << "\n";
  out << "each drop is planned against the blocks of earlier rounds plus the other sites of its "
         "round\n\n";
  out << "round  site        verdict        path  seconds\n";
  for (const PlannedDrop& d : plan.drops) {
    char line[160];
    std::snprintf(line, sizeof line, "%5zu  %-10s  %-13s %5.2f  %7.3f\n", d.round,
                  geometry::toString(d.site).c_str(),
                  d.result.ok ? "ok" : toString(d.result.failure).c_str(), d.result.pathLength,
                  d.result.planningSeconds);
    out << line;
  }
  std::size_t good = 0;
  for (const PlannedDrop& d : plan.drops) good += d.result.ok ? 1 : 0;
  out << "\n" << good << " of " << plan.drops.size() << " drops planned in "
      << fixed(plan.planningSeconds, 2) << " s\n";
  if (!s.complete) {
    out << "no complete order: stuck at the partial structure";
    for (Cell c : s.stuckStructure) out << " " << geometry::toString(c);
    out << ": " << s.stuckReason << "\n";
    if (s.provenImpossible) out << "(" << s.note << ")\n";
    if (s.deadEndTrace)
      out << "the rule set is not correct for this design: attaching the schedule's sites in "
             "the order above ("
          << s.deadEndTrace->size() << (s.deadEndTrace->size() == 1 ? " attachment" : " attachments")
          << ") reaches this dead end, a counterexample (`cairn verify` looks for the shortest)\n"
          << "replay it: " << asTyped(replayCommand(file, s.rules, *s.deadEndTrace, asked))
          << "\n";
  }
  for (const PlannedDrop* d : plan.failedDrops()) {
    out << "drop at " << geometry::toString(d->site) << " (round " << d->round
        << ") failed: " << toString(d->result.failure) << ": " << d->result.reason
        << "\n  planned against the partial structure";
    for (Cell c : d->structure) out << " " << geometry::toString(c);
    out << "\n";
  }
  if (plan.outcome() == planner::PlanOutcome::OutOfBudget)
    out << planBudgetAdvice(plan) << "\n";
  out << "plan: " << planVerdictWord(plan) << "\n";
  return out.str();
}

std::string planSvg(const geometry::ShapeMap& design, const BuildPlan& plan) {
  // The drawing covers the design and every path, plus a little margin.
  double minX = design.bounds().minX - 0.5, maxX = design.bounds().maxX + 0.5;
  double minY = design.bounds().minY - 0.5, maxY = design.bounds().maxY + 0.5;
  for (const PlannedDrop& d : plan.drops)
    for (const planner::Pose& p : d.curve) {
      minX = std::min(minX, p.x - 1.2), maxX = std::max(maxX, p.x + 1.2);
      minY = std::min(minY, p.y - 1.2), maxY = std::max(maxY, p.y + 1.2);
    }
  const double span = std::max(maxX - minX, maxY - minY);
  const double scale = std::clamp(760.0 / span, 8.0, 48.0);  // pixels per block
  const double legend = 58;
  // At least wide enough for the legend's two lines.
  const double pad = std::max(0.0, 760.0 / scale - (maxX - minX)) / 2;
  minX -= pad, maxX += pad;
  const double width = (maxX - minX) * scale, height = (maxY - minY) * scale;
  auto px = [&](double x) { return (x - minX) * scale; };
  auto py = [&](double y) { return (maxY - y) * scale; };

  std::map<Cell, std::size_t> roundOf;
  for (std::size_t r = 0; r < plan.schedule.rounds.size(); ++r)
    for (Cell c : plan.schedule.rounds[r]) roundOf[c] = r + 1;

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fixed(width, 0) << "\" height=\""
      << fixed(height + legend, 0) << "\" viewBox=\"0 0 " << fixed(width, 1) << " "
      << fixed(height + legend, 1) << "\" font-family=\"sans-serif\">\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << fixed(width, 1) << "\" height=\""
      << fixed(height, 1) << "\" fill=\"#f6f6f2\"/>\n";
  // Grid lines every block, so positions can be read off.
  svg << "<g stroke=\"#e2e2dc\" stroke-width=\"1\">\n";
  for (double x = std::ceil(minX - 0.5) + 0.5; x < maxX; x += 1)
    svg << "<line x1=\"" << fixed(px(x), 1) << "\" y1=\"0\" x2=\"" << fixed(px(x), 1)
        << "\" y2=\"" << fixed(height, 1) << "\"/>\n";
  for (double y = std::ceil(minY - 0.5) + 0.5; y < maxY; y += 1)
    svg << "<line x1=\"0\" y1=\"" << fixed(py(y), 1) << "\" x2=\"" << fixed(width, 1)
        << "\" y2=\"" << fixed(py(y), 1) << "\"/>\n";
  svg << "</g>\n";

  // Cells of the bounding box: design-empty cells black (the paper's convention), blocks by round.
  const geometry::Box& box = design.bounds();
  for (int y = box.minY; y <= box.maxY; ++y)
    for (int x = box.minX; x <= box.maxX; ++x) {
      const Cell c{x, y};
      const double cx = px(x - 0.5), cy = py(y + 0.5);
      std::string fill = "#222222";
      if (c == Cell{0, 0})
        fill = "#ffffff";
      else if (auto it = roundOf.find(c); it != roundOf.end())
        fill = roundFill(it->second);
      else if (design.contains(c))
        fill = "#b8b8b8";  // never placed: the paper's grey for sites to fill
      svg << "<rect x=\"" << fixed(cx, 1) << "\" y=\"" << fixed(cy, 1) << "\" width=\""
          << fixed(scale, 1) << "\" height=\"" << fixed(scale, 1) << "\" fill=\"" << fill
          << "\" stroke=\"#555\" stroke-width=\"1\"/>\n";
      if (c == Cell{0, 0})
        svg << "<circle cx=\"" << fixed(px(x), 1) << "\" cy=\"" << fixed(py(y), 1) << "\" r=\""
            << fixed(scale * 0.3, 1) << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"2\"/>\n";
      else if (auto it = roundOf.find(c); it != roundOf.end())
        svg << "<text x=\"" << fixed(px(x), 1) << "\" y=\"" << fixed(py(y) + scale * 0.16, 1)
            << "\" font-size=\"" << fixed(scale * 0.42, 1) << "\" text-anchor=\"middle\">"
            << it->second << "</text>\n";
    }

  // Drop paths (waypoints of the simplified path joined by straight lines) and the footprint at
  // each drop pose; failed drops are marked with a red cross on their site.
  const planner::FootprintChecker geometryOf(plan.robot, {});
  auto boxPoints = [&](const planner::OrientedBox& b) {
    std::string pts;
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const double corners[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
    for (const auto& k : corners) {
      const double dx = k[0] * b.halfExtent.x(), dy = k[1] * b.halfExtent.y();
      pts += fixed(px(b.centre.x() + c * dx - s * dy), 1) + "," +
             fixed(py(b.centre.y() + s * dx + c * dy), 1) + " ";
    }
    return pts;
  };
  for (const PlannedDrop& d : plan.drops) {
    const std::vector<planner::Pose>& w = d.curve;
    if (d.result.ok && w.size() >= 2) {
      svg << "<polyline fill=\"none\" stroke=\"" << roundStroke(d.round)
          << "\" stroke-width=\"1.5\" stroke-opacity=\"0.7\" points=\"";
      for (const planner::Pose& p : w) svg << fixed(px(p.x), 1) << "," << fixed(py(p.y), 1) << " ";
      svg << "\"/>\n";
      svg << "<circle cx=\"" << fixed(px(w.front().x), 1) << "\" cy=\"" << fixed(py(w.front().y), 1)
          << "\" r=\"2.5\" fill=\"" << roundStroke(d.round) << "\"/>\n";
      svg << "<polygon fill=\"" << roundStroke(d.round)
          << "\" fill-opacity=\"0.10\" stroke=\"" << roundStroke(d.round)
          << "\" stroke-width=\"1\" points=\"" << boxPoints(geometryOf.baseBox(w.back()))
          << "\"/>\n";
    } else if (!d.result.ok) {
      const double x = px(d.site.x), y = py(d.site.y), r = scale * 0.35;
      svg << "<path d=\"M" << fixed(x - r, 1) << "," << fixed(y - r, 1) << " L" << fixed(x + r, 1)
          << "," << fixed(y + r, 1) << " M" << fixed(x - r, 1) << "," << fixed(y + r, 1) << " L"
          << fixed(x + r, 1) << "," << fixed(y - r, 1)
          << "\" stroke=\"#e0453a\" stroke-width=\"3\"/>\n";
    }
  }

  const planner::Schedule& s = plan.schedule;
  std::size_t good = 0;
  for (const PlannedDrop& d : plan.drops) good += d.result.ok ? 1 : 0;
  const std::string line1 = s.rules + ", " + std::to_string(s.robots) +
                            (s.robots == 1 ? " robot: " : " robots: ") +
                            std::to_string(s.rounds.size()) + " rounds (" +
                            (s.optimal ? "optimal" : "not proven optimal") + "), " +
                            std::to_string(good) + "/" + std::to_string(plan.drops.size()) +
                            " drops planned" +
                            (plan.ok() ? "" : " - plan " + std::string(planVerdictWord(plan)));
  const std::string line2 = "numbers: rounds; lines: drop paths from their start dots; boxes: the base "
                            "at each drop pose (" + toString(plan.robot.gripper) +
                            " gripper), planned before later blocks existed";
  svg << "<text x=\"6\" y=\"" << fixed(height + 20, 1) << "\" font-size=\"14\">"
      << escapeXml(line1) << "</text>\n";
  svg << "<text x=\"6\" y=\"" << fixed(height + 42, 1) << "\" font-size=\"10\" fill=\"#444\">"
      << escapeXml(line2) << "</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

std::string partialOrderDot(const planner::PartialOrder& order, const std::string& title) {
  std::ostringstream dot;
  dot << "// the partial order of attachment: an edge a -> b means a is attached before b in\n"
         "// every order the rule set allows (transitive reduction)\n";
  if (!order.complete)
    dot << "// INCOMPLETE: the state cap was reached after " << order.states
        << " partial structures; the edges are candidates only\n";
  dot << "digraph partial_order {\n  label=\"" << escapeDot(title) << (order.complete ? "" : " (incomplete)")
      << "\";\n  node [shape=box, fontname=\"sans-serif\"];\n";
  for (std::size_t i = 0; i < order.cells.size(); ++i)
    dot << "  n" << i << " [label=\"" << geometry::toString(order.cells[i]) << "\"];\n";
  for (const auto& [a, b] : order.reduction) dot << "  n" << a << " -> n" << b << ";\n";
  dot << "}\n";
  return dot.str();
}

std::string partialOrderSvg(const planner::PartialOrder& order, const std::string& title) {
  const std::size_t n = order.cells.size();
  const std::vector<std::size_t> layer = planner::longestChainLayers(n, order.reduction);
  std::size_t layers = 0;
  for (std::size_t l : layer) layers = std::max(layers, l + 1);
  std::vector<std::vector<std::size_t>> rows(layers);
  for (std::size_t i = 0; i < n; ++i) rows[layer[i]].push_back(i);  // row-major within a layer
  std::size_t widest = 1;
  for (const auto& r : rows) widest = std::max(widest, r.size());
  const double boxW = 64, boxH = 24, gapX = 14, gapY = 46, top = 36;
  const std::string heading = title + (order.complete ? "" : " (INCOMPLETE: candidates only)") +
                              ": a line from a down to b when a is always attached before b";
  const double width =
      std::max({360.0, widest * (boxW + gapX) + gapX, heading.size() * 7.0 + 16});
  const double height = top + layers * (boxH + gapY) + 10;
  std::vector<double> x(n), y(n);
  for (std::size_t l = 0; l < layers; ++l) {
    const double rowWidth = rows[l].size() * (boxW + gapX) - gapX;
    for (std::size_t k = 0; k < rows[l].size(); ++k) {
      x[rows[l][k]] = (width - rowWidth) / 2 + k * (boxW + gapX) + boxW / 2;
      y[rows[l][k]] = top + l * (boxH + gapY) + boxH / 2;
    }
  }
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fixed(width, 0) << "\" height=\""
      << fixed(height, 0) << "\" viewBox=\"0 0 " << fixed(width, 0) << " " << fixed(height, 0)
      << "\" font-family=\"sans-serif\">\n"
      << "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" "
         "markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M 0 0 L "
         "10 5 L 0 10 z\" fill=\"#444\"/></marker></defs>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
      << "<text x=\"8\" y=\"20\" font-size=\"13\">"
      << escapeXml(heading)
      << "</text>\n";
  for (const auto& [a, b] : order.reduction)
    svg << "<line x1=\"" << fixed(x[a], 1) << "\" y1=\"" << fixed(y[a] + boxH / 2, 1)
        << "\" x2=\"" << fixed(x[b], 1) << "\" y2=\"" << fixed(y[b] - boxH / 2, 1)
        << "\" stroke=\"#444\" stroke-width=\"1.2\" marker-end=\"url(#arrow)\"/>\n";
  for (std::size_t i = 0; i < n; ++i) {
    const bool marker = order.cells[i] == Cell{0, 0};
    svg << "<rect x=\"" << fixed(x[i] - boxW / 2, 1) << "\" y=\"" << fixed(y[i] - boxH / 2, 1)
        << "\" width=\"" << fixed(boxW, 0) << "\" height=\"" << fixed(boxH, 0)
        << "\" rx=\"4\" fill=\"" << (marker ? "#ffffff" : "#e8eef7") << "\" stroke=\"#333\" "
        << "stroke-width=\"" << (marker ? 2 : 1) << "\"/>\n"
        << "<text x=\"" << fixed(x[i], 1) << "\" y=\"" << fixed(y[i] + 4, 1)
        << "\" font-size=\"12\" text-anchor=\"middle\">" << geometry::toString(order.cells[i])
        << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

nlohmann::json interruptedPlanJson(const std::string& file, const std::string& rules,
                                   std::size_t dropsPlanned) {
  return {{"file", file},
          {"rules", rules},
          {"verdict", "incomplete"},
          {"limit", "interrupted"},
          {"drops_planned", dropsPlanned}};
}

}  // namespace cairn::reports
