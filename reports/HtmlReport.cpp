#include "reports/HtmlReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "reports/SvgGrid.h"
#include "reports/ValidationReport.h"

namespace cairn::reports {
namespace {

geometry::Box grown(geometry::Box b) {
  return {b.minX - 1, b.minY - 1, b.maxX + 1, b.maxY + 1};
}

int cellSizeFor(const geometry::Box& b) {
  const int side = std::max(b.width(), b.height());
  return std::clamp(480 / std::max(side, 1), 4, 28);
}

std::string number(double v, const char* fmt = "%g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

std::string designSvg(const geometry::ShapeMap& design, const geometry::ValidationReport& v) {
  const geometry::Box box = grown(design.bounds());
  SvgGrid g(box, cellSizeFor(box));
  for (auto c : design.cells()) g.paint(c, c == geometry::Cell{0, 0} ? CellPaint::Marker : CellPaint::Block);
  std::size_t letter = 0;
  for (const auto* list : {&v.problems, &v.warnings})
    for (const auto& p : *list) {
      const std::string l(1, problemLetter(letter));
      for (auto c : p.cells) {
        g.paint(c, list == &v.problems ? CellPaint::Problem : CellPaint::Highlight);
        g.label(c, l);
      }
      ++letter;
    }
  g.caption("white: design cells; ringed: the marker (0, 0); black: stays empty; red: problems");
  return g.render();
}

std::string counterexampleSvg(const geometry::ShapeMap& design, const verifier::Counterexample& c) {
  const geometry::Box box = grown(design.bounds());
  SvgGrid g(box, cellSizeFor(box));
  for (auto cell : design.cells()) g.paint(cell, CellPaint::ToFill);
  for (auto cell : c.structure) g.paint(cell, CellPaint::Block);
  g.paint({0, 0}, CellPaint::Marker);
  for (std::size_t i = 0; i < c.trace.size(); ++i) g.label(c.trace[i], std::to_string(i + 1));
  for (auto cell : c.cells())
    if (std::find(c.structure.begin(), c.structure.end(), cell) == c.structure.end())
      g.paint(cell, CellPaint::Problem);
  g.caption("numbers: attachment order; grey: still to fill; red: the " +
            std::string(verifier::describe(c.kind)));
  return g.render();
}

std::string layerPlotSvg(const std::vector<std::uint64_t>& layerStates) {
  if (layerStates.empty()) return "";
  const int barWidth = std::clamp(480 / static_cast<int>(layerStates.size()), 3, 24);
  const int height = 160, left = 56, bottom = 30, topPad = 10;
  const double top = static_cast<double>(*std::max_element(layerStates.begin(), layerStates.end()));
  // A log scale: state counts grow exponentially with the layer.
  const double scale = std::log10(std::max(top, 1.0)) + 1;
  const int width = std::max(560, left + barWidth * static_cast<int>(layerStates.size()) + 10);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
    << height + bottom + topPad << "\" viewBox=\"0 " << -topPad << " " << width << " "
    << height + bottom + topPad << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  for (int decade = 0; decade <= static_cast<int>(scale); ++decade) {
    const double y = height - height * decade / scale;
    s << "<line x1=\"" << left << "\" x2=\"" << width << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 4 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">1e" << decade << "</text>\n";
  }
  for (std::size_t i = 0; i < layerStates.size(); ++i) {
    const double h = height * (std::log10(static_cast<double>(std::max<std::uint64_t>(layerStates[i], 1))) + 1) / scale;
    s << "<rect x=\"" << left + static_cast<int>(i) * barWidth << "\" y=\"" << height - h
      << "\" width=\"" << barWidth - 1 << "\" height=\"" << h << "\" fill=\"#4a7ab5\"><title>layer "
      << i << ": " << layerStates[i] << " states</title></rect>\n";
  }
  s << "<text x=\"" << left << "\" y=\"" << height + 20
    << "\">blocks attached (layer 0 = the marker alone) → distinct partial structures, log scale</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string renderHtml(const DesignReport& r) {
  const auto& d = *r.design;
  std::ostringstream h;
  const std::string title = "cairn report: " + (d.name().empty() ? r.file : d.name());
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escapeHtml(title)
    << "</title>\n<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;color:#222}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2em .6em;text-align:left}"
       ".ok{color:#1a7f37}.bad{color:#c62828}.warn{color:#a66a00}code{background:#f4f4f4}"
       "svg{display:block;margin:.5em 0}</style></head><body>\n";
  h << "<h1>" << escapeHtml(title) << "</h1>\n<p>File <code>" << escapeHtml(r.file) << "</code>: "
    << d.size() << " cells, " << d.bounds().width() << " x " << d.bounds().height()
    << " sites; coordinates are relative to the marker (0, 0).</p>\n";

  const auto& v = r.validation;
  h << "<h2>Design validation</h2>\n<p class=\"" << (v.valid ? "ok" : "bad") << "\"><b>"
    << (v.valid ? "Valid" : "Invalid") << "</b> for robots of width " << number(v.robotWidth)
    << " (clearance " << number(v.clearance) << ").</p>\n";
  h << designSvg(d, v);
  if (!v.problems.empty() || !v.warnings.empty()) {
    h << "<table><tr><th></th><th>kind</th><th>cells</th><th>what to do</th></tr>\n";
    std::size_t letter = 0;
    for (const auto* list : {&v.problems, &v.warnings})
      for (const auto& p : *list)
        h << "<tr class=\"" << (list == &v.problems ? "bad" : "warn") << "\"><td>"
          << problemLetter(letter++) << "</td><td>" << p.kind
          << "</td><td>" << p.cells.size() << "</td><td>" << escapeHtml(p.message) << "</td></tr>\n";
    h << "</table>\n";
  }

  for (const auto& ver : r.verifications) {
    const bool correct = ver.verdict == verifier::Verdict::Correct;
    h << "<h2>Rule set <code>" << escapeHtml(ver.rules) << "</code></h2>\n<p class=\""
      << (correct ? "ok" : ver.verdict == verifier::Verdict::Counterexample ? "bad" : "warn") << "\">";
    if (correct)
      h << "Correct: no order of attachment reaches a dead end, a blocked site or a trapped site.";
    else if (ver.verdict == verifier::Verdict::Counterexample)
      h << "Counterexample: " << ver.counterexample->trace.size()
        << " attachments reach a " << verifier::describe(ver.counterexample->kind) << ".";
    else
      h << "Incomplete: the search was stopped by " << verifier::limitPhrase(ver.stats.limit)
        << " after " << ver.stats.states << " states.";
    h << "</p>\n<table><tr><th>states</th><th>transitions</th><th>layers</th><th>seconds</th></tr><tr><td>"
      << ver.stats.states << "</td><td>" << ver.stats.transitions << "</td><td>" << ver.stats.layers
      << "</td><td>" << number(ver.stats.seconds, "%.3f") << "</td></tr></table>\n";
    h << layerPlotSvg(ver.stats.layerStates);
    if (ver.counterexample) {
      const auto& c = *ver.counterexample;
      h << "<p>Trace (marker-relative):";
      for (auto cell : c.trace) h << " <code>" << cell.x << "," << cell.y << "</code>";
      h << "</p>\n" << counterexampleSvg(d, c);
    }
  }
  h << "<p><small>Generated by cairn. Semantics: SPEC §2 (validation) and §3 (rule sets and "
       "properties).</small></p>\n</body></html>\n";
  return h.str();
}

}  // namespace cairn::reports
