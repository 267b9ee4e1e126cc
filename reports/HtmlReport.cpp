#include "reports/HtmlReport.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "reports/PlanReport.h"
#include "reports/SvgGrid.h"
#include "reports/ValidationReport.h"

namespace cairn::reports {
namespace {

// The width in pixels of a number of `chars` characters at the pages' 10-11 px sans-serif: at
// most 6.5 px a digit (a '-' is narrower), rounded up.
int axisLabelWidth(int chars) { return (chars * 13 + 1) / 2; }

// The smallest step (1, 2, 5, 10, 20, 50, ...) of labels `pitch` pixels apart that leaves
// `room` pixels per label.
int labelStep(int room, double pitch) {
  for (int decade = 1;; decade *= 10)
    for (int m : {1, 2, 5})
      if (m * decade * pitch >= room) return m * decade;
}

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

// The design's cells, the marker, and every problem (red) and warning (highlighted) with its
// letter, as both the validation figure and the report page draw them.
void paintDesign(SvgGrid& g, const geometry::ShapeMap& design, const geometry::ValidationReport& v) {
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
}

}  // namespace

std::string designSvg(const geometry::ShapeMap& design, const geometry::ValidationReport& v) {
  const geometry::Box box = grown(design.bounds());
  SvgGrid g(box, cellSizeFor(box));
  paintDesign(g, design, v);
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
  const bool printed = c.trace.empty() || g.labelFits(std::to_string(c.trace.size()));
  g.caption(
      std::string(printed ? "numbers: attachment order" : "hover a block: its attachment step") +
      "; grey: still to fill; red: the " + std::string(verifier::describe(c.kind)));
  return g.render();
}

double layerBarHeight(std::uint64_t n, std::uint64_t top, int height) {
  if (n == 0) return 0;
  const int decades = std::max(1, static_cast<int>(std::ceil(std::log10(std::max<double>(top, 1)))));
  // At least a pixel, so that a layer of one state is seen.
  return std::max(1.0, height * std::log10(static_cast<double>(n)) / decades);
}

std::string layerPlotSvg(const std::vector<std::uint64_t>& layerStates) {
  if (layerStates.empty()) return "";
  const int n = static_cast<int>(layerStates.size());
  const int barWidth = std::clamp(480 / n, 3, 24);
  const int height = 160, left = 64, bottom = 44, topPad = 10;
  const std::uint64_t top = *std::max_element(layerStates.begin(), layerStates.end());
  const int decades = std::max(1, static_cast<int>(std::ceil(std::log10(std::max<double>(top, 1)))));
  const int width = std::max(560, left + barWidth * n + 10);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"layer-plot\" width=\"" << width
    << "\" height=\"" << height + bottom + topPad << "\" viewBox=\"0 " << -topPad << " " << width
    << " " << height + bottom + topPad << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  for (int decade = 0; decade <= decades; ++decade) {
    const double y = height - static_cast<double>(height) * decade / decades;
    s << "<line x1=\"" << left << "\" x2=\"" << width << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 4 << "\" y=\"" << y + 4
      << "\" text-anchor=\"end\">" << (decade == 0 ? "1" : "1e" + std::to_string(decade))
      << "</text>\n";
  }
  const int labelEvery =
      labelStep(axisLabelWidth(static_cast<int>(std::to_string(n - 1).size())) + 6, barWidth);
  for (int i = 0; i < n; ++i) {
    const double h = layerBarHeight(layerStates[static_cast<std::size_t>(i)], top, height);
    const int x = left + i * barWidth;
    s << "<rect class=\"bar\" x=\"" << x << "\" y=\"" << height - h << "\" width=\""
      << barWidth - 1 << "\" height=\"" << h << "\" fill=\"#4a7ab5\"><title>layer " << i << ": "
      << layerStates[static_cast<std::size_t>(i)] << " states</title></rect>\n";
    // The last layer is always labelled; a regular label too close to it gives way.
    if (i == n - 1 || (i % labelEvery == 0 && n - 1 - i >= labelEvery))
      s << "<text x=\"" << x + (barWidth - 1) / 2.0 << "\" y=\"" << height + 14
        << "\" text-anchor=\"middle\">" << i << "</text>\n";
  }
  s << "<text x=\"" << left + barWidth * n / 2.0 << "\" y=\"" << height + 34
    << "\" text-anchor=\"middle\">layer: blocks attached besides the marker</text>\n";
  s << "<text transform=\"translate(12 " << height / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
       "states (log scale)</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string algorithmChartSvg(const std::vector<SimulationSection>& sims) {
  struct Bar {
    std::string label;
    double steps, sites;
  };
  std::vector<Bar> bars;
  for (const auto& sim : sims) {
    if (!sim.skipped.empty() || sim.summary.runs.empty()) continue;
    double steps = 0, sites = 0;
    for (const auto& r : sim.summary.runs) {
      steps += static_cast<double>(r.steps);
      sites += static_cast<double>(r.maxSites);
    }
    const double k = static_cast<double>(sim.summary.runs.size());
    bars.push_back({sim.algorithm, steps / k, sites / k});
  }
  if (bars.empty()) return "";
  // Two panels side by side, each with its own axis: steps and sites differ by orders of size.
  const int panel = 260, height = 150, left = 56, bottom = 40, top = 24, gap = 40;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"algorithm-chart\" width=\""
    << 2 * (left + panel) + gap << "\" height=\"" << height + bottom + top << "\" viewBox=\"0 "
    << -top << " " << 2 * (left + panel) + gap << " " << height + bottom + top
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  for (int q = 0; q < 2; ++q) {
    const int x0 = q * (left + panel + gap) + left;
    double maxValue = 0;
    for (const auto& b : bars) maxValue = std::max(maxValue, q == 0 ? b.steps : b.sites);
    // A round axis top: 1, 2 or 5 times a power of ten.
    double axisTop = 1;
    while (axisTop < maxValue) {
      if (axisTop * 2 >= maxValue) { axisTop *= 2; break; }
      if (axisTop * 5 >= maxValue) { axisTop *= 5; break; }
      axisTop *= 10;
    }
    s << "<text x=\"" << x0 + panel / 2 << "\" y=\"" << -8 << "\" text-anchor=\"middle\" "
         "font-weight=\"bold\">"
      << (q == 0 ? "perimeter steps (mean)" : "maximum attachment sites (mean)") << "</text>\n";
    for (int t = 0; t <= 4; ++t) {
      const double y = height - height * t / 4.0;
      s << "<line x1=\"" << x0 << "\" x2=\"" << x0 + panel << "\" y1=\"" << y << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/><text x=\"" << x0 - 4 << "\" y=\"" << y + 4
        << "\" text-anchor=\"end\">" << number(axisTop * t / 4) << "</text>\n";
    }
    const int w = panel / static_cast<int>(bars.size());
    for (std::size_t i = 0; i < bars.size(); ++i) {
      const double v = q == 0 ? bars[i].steps : bars[i].sites;
      const double h = height * v / axisTop;
      const int x = x0 + static_cast<int>(i) * w;
      s << "<rect x=\"" << x + w / 6 << "\" y=\"" << height - h << "\" width=\"" << w * 2 / 3
        << "\" height=\"" << h << "\" fill=\"" << (q == 0 ? "#4a7ab5" : "#c0703a")
        << "\"><title>Alg " << escapeXml(bars[i].label) << ": " << number(v, "%.1f")
        << "</title></rect>\n<text x=\"" << x + w / 2 << "\" y=\"" << height + 14
        << "\" text-anchor=\"middle\">" << escapeXml(bars[i].label) << "</text>\n";
    }
    s << "<text x=\"" << x0 + panel / 2 << "\" y=\"" << height + 32
      << "\" text-anchor=\"middle\">algorithm</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

namespace {

// The design drawn with its coordinates along the edges, the marker ringed and the marker's
// edge (the header's marker-edge, the side of the structure the marker lies on) as a blue bar.
std::string designFigure(const geometry::ShapeMap& d, const geometry::ValidationReport& v,
                         int cellSize) {
  const geometry::Box box = grown(d.bounds());
  const int pad = 28;
  std::string grid = [&] {
    SvgGrid g(box, cellSize);
    paintDesign(g, d, v);
    return g.render();
  }();
  const int w = box.width() * cellSize, h = box.height() * cellSize;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"design\" width=\"" << w + pad + 4
    << "\" height=\"" << h + pad + 4 << "\" font-family=\"sans-serif\" font-size=\"10\">\n";
  // Labels on the multiples of a step, so that 0 is always among them, and far enough apart
  // never to touch: the widest label across, a line of text down.
  const int widest =
      static_cast<int>(std::max(std::to_string(box.minX).size(), std::to_string(box.maxX).size()));
  const int everyX = labelStep(axisLabelWidth(widest) + 4, cellSize);
  const int everyY = labelStep(12, cellSize);
  const auto on = [](int v, int every) { return ((v % every) + every) % every == 0; };
  for (int x = box.minX; x <= box.maxX; ++x)
    if (on(x, everyX))
      s << "<text x=\"" << pad + (x - box.minX) * cellSize + cellSize / 2.0 << "\" y=\"" << pad - 6
        << "\" text-anchor=\"middle\">" << x << "</text>\n";
  for (int y = box.maxY; y >= box.minY; --y)
    if (on(y, everyY))
      s << "<text x=\"" << pad - 4 << "\" y=\"" << pad + (box.maxY - y) * cellSize + cellSize * 0.65
        << "\" text-anchor=\"end\">" << y << "</text>\n";
  s << "<g transform=\"translate(" << pad << " " << pad << ")\">\n" << grid << "</g>\n";
  if (auto edge = d.markerEdge()) {
    // The marker cell's side facing `edge`.
    const double mx = pad + (0 - box.minX) * cellSize, my = pad + (box.maxY - 0) * cellSize;
    double x1 = mx, y1 = my, x2 = mx, y2 = my;
    switch (*edge) {
      case geometry::Direction::South: y1 = y2 = my + cellSize; x2 = mx + cellSize; break;
      case geometry::Direction::North: x2 = mx + cellSize; break;
      case geometry::Direction::West: y2 = my + cellSize; break;
      case geometry::Direction::East: x1 = x2 = mx + cellSize; y2 = my + cellSize; break;
    }
    s << "<line class=\"marker-edge\" x1=\"" << x1 << "\" y1=\"" << y1 << "\" x2=\"" << x2
      << "\" y2=\"" << y2 << "\" stroke=\"#1f6fd1\" stroke-width=\"4\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

// Cells as "x,y;x,y;...", the form the page's script reads.
std::string cellList(const std::vector<geometry::Cell>& cells) {
  std::string out;
  for (const geometry::Cell c : cells)
    out += (out.empty() ? "" : ";") + std::to_string(c.x) + "," + std::to_string(c.y);
  return out;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) continue;
    out += ch;
  }
  return out + "\"";
}

// What a data player shows: the structure growing along `order`, frame k holding its first
// counts[k] blocks (the last of them amber when `highlightLast`), the robots of the frame, and
// `red` cells in the last frame.
struct PlayerData {
  std::vector<geometry::Cell> order;
  std::vector<std::size_t> counts;
  std::vector<std::string> captions;
  std::vector<std::vector<planner::RobotMark>> robots;  // per frame, or empty
  // Alg 2: per frame, the face states of its blocks (by position in `order`), or empty.
  std::vector<std::vector<std::array<std::uint8_t, 4>>> faces;
  std::vector<geometry::Cell> red;
  bool highlightLast = false;
};

// A player that the page's script draws from data (a few bytes per block and frame, not a
// picture per frame). `fallback`, a picture of the last frame, is what a page read without
// script shows. Step numbers are printed where a cell is large enough to read them and are
// the blocks' tooltips everywhere.
void dataPlayer(std::ostringstream& h, const std::string& id, const geometry::ShapeMap& d,
                const PlayerData& p, int cellSize, const std::string& fallback) {
  const geometry::Box box = grown(d.bounds());
  std::string caps = "[", robots;
  for (std::size_t i = 0; i < p.captions.size(); ++i)
    caps += (i ? "," : "") + jsonString(p.captions[i]);
  caps += "]";
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    if (i) robots += "|";
    for (std::size_t k = 0; k < p.robots[i].size(); ++k) {
      const auto& r = p.robots[i][k];
      robots += (k ? ";" : "") + std::to_string(r.site.x) + "," + std::to_string(r.site.y) + "," +
                (r.lost       ? "2"
                 : r.carrying ? "1"
                              : "0") +
                "," + std::to_string(static_cast<int>(r.heading));
    }
  }
  // Face states as the changes since the previous frame ("k:ENWS", one digit per face), so a
  // 400-cell build costs a few bytes per attachment, not four digits per block and frame.
  std::string faces;
  for (std::size_t i = 0; i < p.faces.size(); ++i) {
    if (i) faces += "|";
    bool first = true;
    for (std::size_t k = 0; k < p.faces[i].size(); ++k) {
      if (i > 0 && k < p.faces[i - 1].size() && p.faces[i - 1][k] == p.faces[i][k]) continue;
      faces += (first ? "" : ";") + std::to_string(k) + ":";
      for (const std::uint8_t f : p.faces[i][k]) faces += static_cast<char>('0' + (f < 4 ? f : 0));
      first = false;
    }
  }
  std::string counts;
  for (std::size_t i = 0; i < p.counts.size(); ++i)
    counts += (i ? "," : "") + std::to_string(p.counts[i]);
  const std::size_t longest = std::to_string(p.order.size()).size();
  const bool numbers = cellSize * 0.45 >= SvgGrid::kMinLabelPixels &&
                       static_cast<double>(longest) * cellSize * 0.45 * 0.6 <= cellSize - 2;
  h << "<div class=\"player drawn\" id=\"" << id << "\" data-box=\"" << box.minX << "," << box.minY
    << "," << box.maxX << "," << box.maxY << "\" data-cell=\"" << cellSize << "\" data-numbers=\""
    << (numbers ? 1 : 0) << "\" data-last=\"" << (p.highlightLast ? 1 : 0) << "\" data-cells=\""
    << cellList(d.cells()) << "\" data-order=\"" << cellList(p.order) << "\" data-counts=\""
    << counts << "\" data-robots=\"" << robots << "\" data-faces=\"" << faces
    << "\" data-red=\"" << cellList(p.red)
    << "\" data-captions=\"" << escapeXml(caps)
    << "\">\n<div class=\"controls\">"
       "<button type=\"button\" data-step=\"-1\">&#9664; previous</button> "
       "<button type=\"button\" data-step=\"1\">next &#9654;</button> "
       "<input type=\"range\" min=\"0\" max=\""
    << (p.counts.empty() ? 0 : p.counts.size() - 1)
    << "\" value=\"0\"/> <span class=\"caption\"></span></div>\n<div class=\"view\">" << fallback
    << "</div>\n";
  if (!numbers)
    h << "<p><small>The cells are too small for step numbers: hover a block to read its "
         "attachment step.</small></p>\n";
  if (!p.faces.empty())
    h << "<p><small>Face states (bars along each block's faces): <b style=\"color:#d62728\">"
         "closed</b>, <b style=\"color:#2ca02c\">open</b>, <b style=\"color:#f2b33d\">corner</b>, "
         "<b style=\"color:#1f77b4\">done</b>.</small></p>\n";
  if (!p.robots.empty())
    h << "<p><small>Robots: brown when carrying a block, hollow without one, red when lost; the "
         "tick from a robot's centre points where it is heading.</small></p>\n";
  h << "</div>\n";
}

const char* kStyle =
    "body{font-family:sans-serif;max-width:64em;margin:2em auto;color:#222}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2em .6em;text-align:left}"
    ".ok{color:#1a7f37}.bad{color:#c62828}.warn{color:#a66a00}code,pre{background:#f4f4f4}"
    "svg{display:block;margin:.5em 0}.strip{display:flex;flex-wrap:wrap;gap:6px}"
    ".strip figure{margin:0;font-size:80%}.player .frame{display:inline-block;margin:0 4px}"
    ".player.js .frame{display:none}.player.js .frame.on{display:block}"
    "th{cursor:pointer}section{margin-top:1.5em}"
    ".baseline{font-size:70%;font-weight:normal;background:#eee;padding:.1em .4em}";

// Every .player.drawn draws its frames from its data attributes (dataPlayer); every other
// .player steps through its frames; tables with class "sortable" sort by a clicked column.
const char* kScript =
    "function cairnCells(s){return s?s.split(';').map(function(t){return "
    "t.split(',').map(Number)}):[]}"
    "document.querySelectorAll('.player.drawn').forEach(function(p){"
    "var a=function(n){return p.getAttribute('data-'+n)},b=a('box').split(',').map(Number),"
    "cs=Number(a('cell')),cells=cairnCells(a('cells')),order=cairnCells(a('order')),"
    "counts=a('counts')?a('counts').split(',').map(Number):[0],caps=JSON.parse(a('captions')),"
    "robots=a('robots').split('|').map(cairnCells),fs=[],st={},red=cairnCells(a('red')),"
    "nums=a('numbers')=='1',"
    "last=a('last')=='1',view=p.querySelector('.view'),c=p.querySelector('.caption'),"
    "range=p.querySelector('input'),i=0,inside={};cells.forEach(function(q){inside[q]=1});"
    "var W=(b[2]-b[0]+1)*cs,H=(b[3]-b[1]+1)*cs,bt=Math.max(1,Math.round(cs/6)),"
    "FC=['#d62728','#2ca02c','#f2b33d','#1f77b4'],FN=['closed','open','corner','done'];"
    // Face states come as each frame's changes: fs[i] is frame i's whole state, by position in
    // the order of attachment.
    "if(a('faces'))a('faces').split('|').forEach(function(f){st=Object.assign({},st);"
    "if(f)f.split(';').forEach(function(t){var q=t.split(':');st[q[0]]=q[1]});fs.push(st)});"
    "function X(x){return (x-b[0])*cs}function Y(y){return (b[3]-y)*cs}"
    "function cell(q,fill,stroke,tip){return '<rect x=\"'+X(q[0])+'\" y=\"'+Y(q[1])+'\" "
    "width=\"'+cs+"
    "'\" height=\"'+cs+'\" fill=\"'+fill+'\" stroke=\"'+stroke+'\" stroke-width=\"1\">'+"
    "(tip?'<title>'+tip+'</title>':'')+'</rect>'}"
    "function show(){var n=counts[i],at={},s='<svg width=\"'+W+'\" height=\"'+H+"
    "'\"><rect width=\"'+W+'\" height=\"'+H+'\" fill=\"#111111\"/>';"
    "for(var k=0;k<n&&k<order.length;k++)at[order[k]]=k+1;"
    "cells.forEach(function(q){var k=at[q],m=q[0]==0&&q[1]==0;"
    "s+=cell(q,m||k?(k&&k==n&&last?'#f2b33d':'#ffffff'):'#b8b8b8','#666',k?'step '+k:m?'the "
    "marker':'')});"
    "for(var k=0;k<n&&k<order.length;k++)if(!inside[order[k]])"
    "s+=cell(order[k],'#ffffff','#e0453a','step '+(k+1)+' (outside the design)');"
    "if(i==counts.length-1)red.forEach(function(q){if(!at[q])s+=cell(q,'#e0453a','#666','the "
    "violation')});"
    "if(fs[i])for(var k=0;k<n&&k<order.length;k++){var v=fs[i][k];if(v)for(var d=0;d<4;d++){"
    "var x=X(order[k][0]),y=Y(order[k][1]),g=Number(v[d])||0,r=[[x+cs-1-bt,y+1,bt,cs-2],"
    "[x+1,y+1,cs-2,bt],[x+1,y+1,bt,cs-2],[x+1,y+cs-1-bt,cs-2,bt]][d];s+='<rect "
    "class=\"face-bar '+FN[g]+'\" x=\"'+r[0]+'\" y=\"'+r[1]+'\" width=\"'+r[2]+'\" "
    "height=\"'+r[3]+'\" fill=\"'+FC[g]+'\" pointer-events=\"none\"/>'}}"
    "if(nums)for(var k=0;k<n&&k<order.length;k++)s+='<text x=\"'+(X(order[k][0])+cs/2)+'\" y=\"'+"
    "(Y(order[k][1])+cs*0.68)+'\" font-size=\"'+cs*0.45+'\" text-anchor=\"middle\" "
    "font-family=\"sans-serif\" pointer-events=\"none\">'+(k+1)+'</text>';"
    "s+='<circle cx=\"'+(X(0)+cs/2)+'\" cy=\"'+(Y(0)+cs/2)+'\" r=\"'+cs*0.3+"
    "'\" fill=\"none\" stroke=\"#333\" stroke-width=\"2\" pointer-events=\"none\"/>';"
    // Several robots on one site share it in a near-square grid of slots, so each stays visible.
    "var on={},slot={};(robots[i]||[]).forEach(function(r){var q=r[0]+','+r[1];"
    "on[q]=(on[q]||0)+1});"
    "(robots[i]||[]).forEach(function(r){var q=r[0]+','+r[1],m=on[q],j=slot[q]=(slot[q]||0)+1,"
    "co=Math.ceil(Math.sqrt(m)),ro=Math.ceil(m/co),w=cs/co,e=cs/ro,"
    "cx=X(r[0])+w*((j-1)%co+0.5),cy=Y(r[1])+e*(Math.floor((j-1)/co)+0.5),"
    "rr=m==1?cs*0.35:Math.min(w,e)*0.38,h=r.length>3?r[3]:-1;"
    "s+='<g class=\"robot\"><title>robot'+(h>=0?' heading '+"
    "['east','north','west','south'][h]:'')+(r[2]==2?' (lost)':r[2]==1?', carrying a block':'')+"
    "'</title><circle cx=\"'+cx+'\" cy=\"'+cy+'\" r=\"'+rr+'\" "
    "fill=\"'+(r[2]==1?'#8b5a2b':'none')+'\" stroke=\"'+(r[2]==2?'#e0453a':'#8b5a2b')+"
    "'\" stroke-width=\"2\"/>';"
    // The heading as a tick from the centre past the rim (north is up on the page): light on a
    // brown (carrying) robot, brown on a hollow one, red on a lost one.
    "if(h>=0)s+='<line class=\"heading\" x1=\"'+cx+'\" y1=\"'+cy+'\" "
    "x2=\"'+(cx+[1,0,-1,0][h]*rr*1.35)+'\" y2=\"'+(cy+[0,-1,0,1][h]*rr*1.35)+'\" "
    "stroke=\"'+(r[2]==2?'#e0453a':r[2]==1?'#f5deb3':'#8b5a2b')+'\" stroke-width=\"2\" "
    "stroke-linecap=\"round\"/>';s+='</g>'});"
    "view.innerHTML=s+'</svg>';range.value=i;c.textContent=(i+1)+' of '+counts.length+': "
    "'+(caps[i]||'')}"
    "p.querySelectorAll('button').forEach(function(e){e.addEventListener('click',function(){"
    "i=(i+counts.length+Number(e.getAttribute('data-step')))%counts.length;show()})});"
    "range.addEventListener('input',function(){i=Number(range.value);show()});show()});"
    "document.querySelectorAll('.player:not(.drawn)').forEach(function(p){"
    "var f=p.querySelectorAll('.frame'),c=p.querySelector('.caption'),i=0;if(!f.length)return;"
    "p.classList.add('js');function show(){f.forEach(function(e,k){e.classList.toggle('on',k==i)});"
    "c.textContent=(i+1)+' of '+f.length+': '+f[i].getAttribute('data-caption')}"
    "p.querySelectorAll('button').forEach(function(b){b.addEventListener('click',function(){"
    "i=(i+f.length+Number(b.getAttribute('data-step')))%f.length;show()})});show()});"
    "document.querySelectorAll('table.sortable').forEach(function(t){"
    "t.querySelectorAll('th').forEach(function(th,col){th.addEventListener('click',function(){"
    "var rows=Array.prototype.slice.call(t.querySelectorAll('tr')).slice(1),"
    "up=th.getAttribute('data-up')!='1';th.setAttribute('data-up',up?'1':'0');"
    "rows.sort(function(a,b){var "
    "x=a.children[col].getAttribute('data-key')||a.children[col].textContent,"
    "y=b.children[col].getAttribute('data-key')||b.children[col].textContent,"
    "nx=parseFloat(x),ny=parseFloat(y),r=(isNaN(nx)||isNaN(ny))?x.localeCompare(y):nx-ny;"
    "return up?r:-r});rows.forEach(function(r){t.appendChild(r)})})})});";

void pageHead(std::ostringstream& h, const std::string& title) {
  h << "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\"><head>"
       "<meta charset=\"utf-8\"/><title>"
    << escapeHtml(title) << "</title>\n<style>" << kStyle << "</style></head><body>\n";
}

void pageFoot(std::ostringstream& h) {
  h << "<script>//<![CDATA[\n" << kScript << "\n//]]></script>\n</body></html>\n";
}

std::string verdictClass(verifier::Verdict v) {
  return v == verifier::Verdict::Correct ? "ok" : v == verifier::Verdict::Counterexample ? "bad" : "warn";
}

}  // namespace

std::string renderHtml(const DesignReport& r) {
  const auto& d = *r.design;
  std::ostringstream h;
  const std::string title = "cairn report: " + (d.name().empty() ? r.file : d.name());
  pageHead(h, title);
  h << "<h1>" << escapeHtml(title) << "</h1>\n<p>File <code>" << escapeHtml(r.file) << "</code>: "
    << d.size() << " cells, " << d.bounds().width() << " x " << d.bounds().height()
    << " sites; coordinates are relative to the marker (0, 0).</p>\n";

  const auto& v = r.validation;
  h << "<section id=\"validation\"><h2>Validation</h2>\n<p class=\"" << (v.valid ? "ok" : "bad")
    << "\"><b>" << (v.valid ? "Valid" : "Invalid") << "</b> for robots of width "
    << number(v.robotWidth) << " (clearance " << number(v.clearance) << ").</p>\n";
  const geometry::Box box = grown(d.bounds());
  h << designFigure(d, v, cellSizeFor(box));
  h << "<p><small>white: design cells; ringed: the marker (0, 0); "
    << (d.markerEdge() ? "blue bar: the marker's edge (marker-edge); " : "")
    << "black: stays empty; red: problems; amber: warnings.</small></p>\n";
  if (!v.problems.empty() || !v.warnings.empty()) {
    h << "<table><tr><th></th><th>kind</th><th>cells</th><th>what to do</th></tr>\n";
    std::size_t letter = 0;
    for (const auto* list : {&v.problems, &v.warnings})
      for (const auto& p : *list)
        h << "<tr class=\"" << (list == &v.problems ? "bad" : "warn") << "\"><td>"
          << problemLetter(letter++) << "</td><td>" << escapeHtml(p.kind) << "</td><td>"
          << p.cells.size() << "</td><td>" << escapeHtml(p.message) << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "</section>\n";

  h << "<section id=\"verification\"><h2>Verification</h2>\n";
  if (r.verifications.empty()) h << "<p>No rule set was verified.</p>\n";
  for (std::size_t k = 0; k < r.verifications.size(); ++k) {
    const auto& ver = r.verifications[k];
    const std::string variant = k < r.variants.size() ? r.variants[k] : "";
    const VerificationSource source =
        k < r.sources.size() ? r.sources[k] : VerificationSource{"explicit", "", "", false};
    const bool counted = source.engine == "explicit";
    h << "<h3>Rule set <code>" << escapeHtml(ver.rules) << "</code>"
      << (variant.empty() ? "" : " (" + variant + ")")
      << (source.baseline ? " <span class=\"baseline\">baseline: expected to fail</span>" : "")
      << "</h3>\n";
    if (source.baseline)
      h << "<p><small>A known-unsafe reference rule set, shown for comparison with the paper's "
           "rules; its counterexamples do not count against the design, and it is never planned "
           "under.</small></p>\n";
    // A baseline's counterexample is the expected answer: drawn as a finding, not an alarm.
    const std::string cls = source.baseline && ver.verdict == verifier::Verdict::Counterexample
                                ? std::string("warn")
                                : verdictClass(ver.verdict);
    h << "<p class=\"" << cls << "\">";
    if (ver.verdict == verifier::Verdict::Correct)
      h << "<b>Correct</b>: no order of attachment reaches a dead end, a blocked site or a trapped site.";
    else if (ver.verdict == verifier::Verdict::Counterexample)
      h << "<b>Counterexample</b>: " << ver.counterexample->trace.size() << " attachments reach a "
        << verifier::describe(ver.counterexample->kind)
        << (source.baseline ? ", as expected of a baseline." : ".");
    else if (counted)
      h << "<b>Incomplete</b>: the search was stopped by " << verifier::limitPhrase(ver.stats.limit)
        << " after " << ver.stats.states << " states.";
    else
      h << "<b>Incomplete</b>: "
        << escapeHtml(ver.stats.limit == verifier::Limit::Engine
                          ? "the engine ended without an answer" +
                                (source.reason.empty() ? std::string() : " (" + source.reason + ")")
                          : "stopped by " + std::string(verifier::limitPhrase(ver.stats.limit)))
        << ".";
    h << "</p>\n<p class=\"engine\">Engine: <b>" << escapeHtml(source.engine) << "</b>"
      << (counted ? " (explicit search of every reachable partial structure)"
          : source.engine == "induction"
              ? " (an inductive invariant over the design's circuit; no states counted)"
              : " (a symbolic engine over the design's circuit; no states counted)")
      << (source.detail.empty() ? "" : ": " + escapeHtml(source.detail)) << ".</p>\n";
    if (counted)
      h << "<table><tr><th>states</th><th>transitions</th><th>layers</th><th>seconds</th></"
           "tr><tr><td>"
        << ver.stats.states << "</td><td>" << ver.stats.transitions << "</td><td>"
        << ver.stats.layers << "</td><td>" << number(ver.stats.seconds, "%.3f")
        << "</td></tr></table>\n";
    else
      h << "<table><tr><th>seconds</th></tr><tr><td>" << number(ver.stats.seconds, "%.3f")
        << "</td></tr></table>\n";
    h << layerPlotSvg(ver.stats.layerStates);
    if (ver.counterexample) {
      const auto& c = *ver.counterexample;
      h << "<p>Trace (marker-relative):";
      for (auto cell : c.trace) h << " <code>" << cell.x << "," << cell.y << "</code>";
      h << "</p>\n";
      PlayerData data;
      data.order = c.trace;
      data.highlightLast = true;
      for (auto cell : c.cells())
        if (std::find(c.structure.begin(), c.structure.end(), cell) == c.structure.end())
          data.red.push_back(cell);
      for (std::size_t i = 0; i <= c.trace.size(); ++i) {
        const std::string caption =
            i == 0 ? std::string("the marker alone")
                   : "step " + std::to_string(i) + ": " + geometry::toString(c.trace[i - 1]);
        data.counts.push_back(i);
        data.captions.push_back(i == c.trace.size()
                                    ? caption + " (red: the " +
                                          std::string(verifier::describe(c.kind)) + ")"
                                    : caption);
      }
      dataPlayer(h, "trace-" + std::to_string(k), d, data, cellSizeFor(box),
                 counterexampleSvg(d, c));
    }
  }
  h << "</section>\n";

  h << "<section id=\"simulation\"><h2>Simulation</h2>\n";
  if (r.simulations.empty()) h << "<p>Not simulated.</p>\n";
  bool any = false;
  for (const auto& sim : r.simulations) any = any || sim.skipped.empty();
  if (any) {
    h << "<table><tr><th>algorithm</th><th>runs</th><th>robots</th><th>steps (mean)</th>"
         "<th>max sites (mean)</th><th>ticks (mean)</th><th>every run complete</th></tr>\n";
    for (const auto& sim : r.simulations) {
      if (!sim.skipped.empty()) {
        h << "<tr><td>" << escapeHtml(sim.algorithm) << "</td><td colspan=\"6\">not simulated: "
          << escapeHtml(sim.skipped) << "</td></tr>\n";
        continue;
      }
      const auto doc = simulationJson(sim.summary);
      const auto& m = doc["summary"];
      h << "<tr><td>" << escapeHtml(sim.algorithm) << "</td><td>" << sim.summary.runs.size()
        << "</td><td>" << sim.summary.robots << "</td><td>" << number(m["steps"].get<double>(), "%.1f")
        << "</td><td>" << number(m["max_sites"].get<double>(), "%.1f") << "</td><td>"
        << number(m["ticks"].get<double>(), "%.1f") << "</td><td class=\""
        << (allComplete(sim.summary) ? "ok\">yes" : "bad\">no") << "</td></tr>\n";
    }
    h << "</table>\n" << algorithmChartSvg(r.simulations);
    for (const auto& sim : r.simulations) {
      if (sim.frameBlocks.empty()) continue;
      h << "<h3>Alg " << escapeHtml(sim.algorithm) << ", " << sim.summary.robots
        << " robots, seed " << (sim.summary.runs.empty() ? 0 : sim.summary.runs.front().seed)
        << ": the build tick by tick</h3>\n";
      PlayerData data;
      data.order = sim.order;
      data.counts = sim.frameBlocks;
      data.robots = sim.frameRobots;
      data.faces = sim.frameFaces;
      for (std::size_t i = 0; i < sim.frameTicks.size(); ++i)
        data.captions.push_back("Alg " + sim.algorithm + ", tick " +
                                std::to_string(sim.frameTicks[i]) + ", " +
                                std::to_string(sim.frameBlocks[i]) + " blocks");
      // Without script: the finished structure.
      SvgGrid g(box, cellSizeFor(box));
      for (auto cell : d.cells()) g.paint(cell, CellPaint::ToFill);
      for (std::size_t i = 0; i < sim.order.size() && i < sim.frameBlocks.back(); ++i)
        g.paint(sim.order[i], CellPaint::Block);
      g.paint({0, 0}, CellPaint::Marker);
      dataPlayer(h, "build-" + sim.algorithm, d, data, cellSizeFor(box), g.render());
    }
  } else if (!r.simulations.empty()) {
    for (const auto& sim : r.simulations)
      h << "<p>Alg " << escapeHtml(sim.algorithm) << ": not simulated: " << escapeHtml(sim.skipped)
        << "</p>\n";
  }
  h << "</section>\n";

  if (!r.robotLevel.empty()) {
    h << "<section id=\"robot-level\"><h2>Robot-level verification</h2>\n<p>Every interleaving "
         "of the robots' single steps, for any number of robots (docs/robots-any.md); default "
         "collision semantics.</p>\n<table><tr><th>algorithm</th><th>verdict</th><th>for</th>"
         "<th>abstract states</th><th>note</th></tr>\n";
    for (const auto& rl : r.robotLevel) {
      if (!rl.skipped.empty()) {
        h << "<tr><td>Alg " << escapeHtml(rl.algorithm) << "</td><td>-</td><td>-</td><td>-</td><td>"
          << escapeHtml(rl.skipped) << "</td></tr>\n";
        continue;
      }
      const auto& v = rl.result;
      const auto* a = v.anyRobots ? &*v.anyRobots : nullptr;
      const bool ok = v.verdict == verifier::Verdict::Correct;
      const bool bad = v.verdict == verifier::Verdict::Counterexample;
      std::string who = ok         ? "any number of robots"
                        : bad && a ? std::to_string(a->robotsInCounterexample) +
                                         (a->robotsInCounterexample == 1 ? " robot" : " robots")
                                   : "-";
      std::string note = a ? a->reason : std::string();
      if (bad && v.counterexample)
        note = std::string(planner::toString(v.counterexample->kind)) + " after " +
               std::to_string(v.counterexample->steps.size()) + " steps" +
               (note.empty() ? "" : "; " + note);
      if (v.limit != verifier::Limit::None && v.limit != verifier::Limit::Engine)
        note = "stopped by " + verifier::limitPhrase(v.limit);
      const char* rowClass = ok ? "ok" : bad ? "bad" : "warn";
      h << "<tr class=\"" << rowClass << "\"><td>Alg " << escapeHtml(rl.algorithm) << "</td><td><b>"
        << verifier::toString(v.verdict) << "</b></td><td>" << escapeHtml(who) << "</td><td>"
        << (a ? a->localStates : 0) << "</td><td>" << escapeHtml(note) << "</td></tr>\n";
    }
    h << "</table>\n</section>\n";
  }

  h << "<section id=\"plan\"><h2>Plan</h2>\n";
  if (!r.plan) {
    h << "<p>" << escapeHtml(r.planSkipped.empty() ? "Not planned." : r.planSkipped) << "</p>\n";
  } else {
    const auto& p = *r.plan;
    const auto& s = p.schedule;
    h << "<p class=\"" << (p.ok() ? "ok" : "bad") << "\"><b>" << planVerdictWord(p) << "</b>: " << s.rules << " with " << s.robots << (s.robots == 1 ? " robot" : " robots")
      << ", " << s.rounds.size() << " rounds, order "
      << (s.optimal ? "optimal" : "not proven optimal") << " (" << escapeHtml(s.note) << "); "
      << p.drops.size() - p.failedDrops().size() << " of " << p.drops.size()
      << " drops planned.</p>\n";
    if (p.outcome() == planner::PlanOutcome::OutOfBudget)
      h << "<p>" << escapeHtml(planBudgetAdvice(p)) << ".</p>\n";
    h << planSvg(d, p);
    h << "<table><tr><th>round</th><th>sites</th></tr>\n";
    for (std::size_t i = 0; i < s.rounds.size(); ++i) {
      h << "<tr><td>" << i + 1 << "</td><td>";
      for (auto c : s.rounds[i]) h << "<code>" << c.x << "," << c.y << "</code> ";
      h << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "</section>\n";

  h << "<section id=\"reproduce\"><h2>Reproduce</h2>\n<p>Each figure above comes from one of "
       "these commands (run from the same folder):</p>\n<pre>";
  for (const auto& c : r.commands) h << escapeHtml(c) << "\n";
  h << "</pre>\n<p><small>Generated by cairn. Semantics: SPEC §2 (validation), §3 (rule sets and "
       "properties), §5 (robots).</small></p></section>\n";
  pageFoot(h);
  return h.str();
}

std::string renderIndex(const std::vector<IndexEntry>& entries) {
  std::ostringstream h;
  pageHead(h, "cairn reports");
  h << "<h1>cairn reports</h1>\n<p>" << entries.size()
    << " designs; click a column header to sort.</p>\n<table class=\"sortable\"><tr><th>design</th>"
       "<th>picture</th><th>cells</th><th>valid</th><th>verification</th><th>plan</th></tr>\n";
  for (const auto& e : entries) {
    h << "<tr><td><a href=\"" << escapeXml(e.page) << "\">"
      << escapeHtml(e.name.empty() ? e.file : e.name) << "</a><br/><small>" << escapeHtml(e.file)
      << "</small></td><td data-key=\"" << e.cells << "\">" << e.thumbnail << "</td><td>" << e.cells
      << "</td><td class=\"" << (e.valid ? "ok\">yes" : "bad\">no") << "</td><td>";
    for (const auto& [rules, verdict] : e.verdicts)
      h << "<code>" << escapeHtml(rules) << "</code> "
        << (std::find(e.baselines.begin(), e.baselines.end(), rules) != e.baselines.end()
                ? "<small>(baseline)</small> "
                : "")
        << "<span class=\""
        << (verdict == "correct" ? "ok"
            : verdict == "counterexample" &&
                    std::find(e.baselines.begin(), e.baselines.end(), rules) == e.baselines.end()
                ? "bad"
                : "warn")
        << "\">" << escapeHtml(verdict) << "</span><br/>";
    h << "</td><td>" << escapeHtml(e.plan) << "</td></tr>\n";
  }
  h << "</table>\n";
  pageFoot(h);
  return h.str();
}

std::string designThumbnailSvg(const geometry::ShapeMap& d) {
  const geometry::Box b = d.bounds();
  const int side = std::max(b.width(), b.height()) + 2;
  const int cell = std::clamp(96 / std::max(side, 1), 2, 8);
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"thumb\" width=\""
    << (b.width() + 2) * cell << "\" height=\"" << (b.height() + 2) * cell
    << "\"><rect width=\"100%\" height=\"100%\" "
       "fill=\"#f4f4f0\" stroke=\"#cccccc\"/>";
  // One rectangle per run of cells in a row: a few hundred bytes for a 400-cell square.
  const auto cells = d.cells();
  std::set<std::pair<int, int>> filled;
  for (auto c : cells) filled.insert({c.y, c.x});
  for (auto it = filled.begin(); it != filled.end();) {
    const int y = it->first, x0 = it->second;
    int x1 = x0;
    for (++it; it != filled.end() && it->first == y && it->second == x1 + 1; ++it) ++x1;
    s << "<rect x=\"" << (x0 - b.minX + 1) * cell << "\" y=\"" << (b.maxY - y + 1) * cell
      << "\" width=\"" << (x1 - x0 + 1) * cell << "\" height=\"" << cell << "\" fill=\"#3d5a80\"/>";
  }
  s << "<rect x=\"" << (0 - b.minX + 1) * cell << "\" y=\"" << (b.maxY + 1) * cell << "\" width=\""
    << cell << "\" height=\"" << cell << "\" fill=\"#e0453a\"/></svg>";
  return s.str();
}

}  // namespace cairn::reports
