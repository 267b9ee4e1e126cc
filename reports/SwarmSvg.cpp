#include "reports/SwarmSvg.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "reports/SvgGrid.h"

namespace cairn::reports {
namespace {

using geometry::Box;
using geometry::Cell;
using geometry::Direction;

constexpr int kCell = 24;  // pixels per site
constexpr int kBar = 4;    // thickness of a face-state bar

// The cell palette of SvgGrid (Figs. 3 and 6).
constexpr const char* kEmpty = "#111111";
constexpr const char* kToFill = "#b8b8b8";
constexpr const char* kBlock = "#ffffff";
constexpr const char* kMisplaced = "#e0453a";  // outline of a block outside the design
// Robots carrying blocks are brown (Figs. 3, 6); one without a block is drawn hollow.
constexpr const char* kRobot = "#8b5a2b";
constexpr const char* kLost = "#e0453a";

// Face states (verifier::FaceState order: closed, open, corner, done). The paper's text does not
// name the colours of Figs. 4 and 5, so these are chosen to read at a glance: closed red (no
// attachment), open green (may start a row), corner amber (may attach), done blue (attached).
constexpr const char* kFaceColour[4] = {"#d62728", "#2ca02c", "#f2b33d", "#1f77b4"};
constexpr const char* kFaceName[4] = {"closed", "open", "corner", "done"};

struct Frame {
  Box box;
  double px(int x) const { return (x - box.minX) * kCell; }
  double py(int y) const { return (box.maxY - y) * kCell; }
};

// A face bar lies inside the block along face d.
void faceBar(std::ostringstream& svg, const Frame& f, Cell c, Direction d, std::uint8_t state) {
  const double x = f.px(c.x), y = f.py(c.y);
  double bx = x + 1, by = y + 1, bw = kCell - 2, bh = kBar;
  switch (d) {
    case Direction::North:
      break;
    case Direction::South:
      by = y + kCell - 1 - kBar;
      break;
    case Direction::West:
      bw = kBar;
      bh = kCell - 2;
      break;
    case Direction::East:
      bx = x + kCell - 1 - kBar;
      bw = kBar;
      bh = kCell - 2;
      break;
  }
  const int s = state < 4 ? state : 0;
  svg << "<rect class=\"face-bar " << kFaceName[s] << "\" x=\"" << bx << "\" y=\"" << by
      << "\" width=\"" << bw << "\" height=\"" << bh << "\" fill=\"" << kFaceColour[s] << "\"/>\n";
}

// Where the k-th of n robots on one site stands: one in the centre, otherwise a near-square
// grid of slots filling the cell, so every robot stays visible.
void slot(int k, int n, double& cx, double& cy, double& r) {
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  const double w = static_cast<double>(kCell) / cols, h = static_cast<double>(kCell) / rows;
  cx = w * (k % cols + 0.5);
  cy = h * (k / cols + 0.5);
  r = std::min(w, h) * 0.38;
}

void robot(std::ostringstream& svg, const Frame& f, const planner::RobotMark& m, int k, int n) {
  double cx = 0, cy = 0, r = 0;
  slot(k, n, cx, cy, r);
  cx += f.px(m.site.x);
  cy += f.py(m.site.y);
  const char* fill = m.carrying ? kRobot : "none";
  const char* stroke = m.lost ? kLost : kRobot;
  svg << "<g class=\"robot" << (m.lost ? " lost" : "") << (m.carrying ? " carrying" : "")
      << "\"><title>robot " << m.id << " at " << escapeXml(geometry::toString(m.site))
      << " heading " << geometry::toString(m.heading) << (m.carrying ? ", carrying" : "")
      << (m.lost ? ", lost" : "") << "</title>";
  svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << r << "\" fill=\"" << fill
      << "\" stroke=\"" << stroke << "\" stroke-width=\"" << (m.lost ? 2 : 1.5) << "\""
      << (m.lost ? " stroke-dasharray=\"2,1.5\"" : "") << "/>";
  // The heading as a tick from the centre to the rim (north is up on the page).
  const Cell s = geometry::step(m.heading);
  svg << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << cx + s.x * r * 1.35 << "\" y2=\""
      << cy - s.y * r * 1.35 << "\" stroke=\"" << (m.lost ? kLost : "#f5deb3")
      << "\" stroke-width=\"2\" stroke-linecap=\"round\"/></g>\n";
}

}  // namespace

std::string swarmSvg(const planner::SwarmView& view) {
  const geometry::ShapeMap& design = *view.design;
  std::set<Cell> blocks(view.blocks.begin(), view.blocks.end());
  Box box = design.bounds();
  for (Cell b : blocks) box.include(b);
  for (const auto& r : view.robots) box.include(r.site);
  if (box.empty()) box.include({0, 0});
  box = {box.minX - 1, box.minY - 1, box.maxX + 1, box.maxY + 1};
  const Frame f{box};

  const int w = box.width() * kCell, h = box.height() * kCell;
  const int legendHeight = 34, captionHeight = view.caption.empty() ? 0 : 18;
  // Room for the legend line: with every entry it is about 530 px.
  const int fullWidth = std::max(w, 540);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fullWidth + 2 << "\" height=\""
      << h + 2 + captionHeight + legendHeight << "\" viewBox=\"-1 -1 " << fullWidth + 2 << " "
      << h + 2 + captionHeight + legendHeight << "\" font-family=\"sans-serif\">\n";
  svg << "<rect x=\"-1\" y=\"-1\" width=\"" << fullWidth + 2 << "\" height=\""
      << h + 2 + captionHeight + legendHeight << "\" fill=\"#ffffff\"/>\n";

  // Sites: black unless the design wants them, grey while empty, white once a block is there.
  for (int y = box.maxY; y >= box.minY; --y)
    for (int x = box.minX; x <= box.maxX; ++x) {
      const Cell c{x, y};
      if (blocks.count(c)) continue;
      svg << "<rect x=\"" << f.px(x) << "\" y=\"" << f.py(y) << "\" width=\"" << kCell
          << "\" height=\"" << kCell << "\" fill=\"" << (design.contains(c) ? kToFill : kEmpty)
          << "\" stroke=\"#666\" stroke-width=\"0.5\"/>\n";
    }
  // Blocks, then their face bars on top; faces[i] belongs to view.blocks[i].
  for (Cell c : blocks) {
    const bool misplaced = !design.contains(c);
    svg << "<rect class=\"block" << (misplaced ? " misplaced" : "") << "\" x=\"" << f.px(c.x)
        << "\" y=\"" << f.py(c.y) << "\" width=\"" << kCell << "\" height=\"" << kCell
        << "\" fill=\"" << kBlock << "\" stroke=\"" << (misplaced ? kMisplaced : "#555")
        << "\" stroke-width=\"" << (misplaced ? 2 : 1) << "\"/>\n";
  }
  for (std::size_t i = 0; i < view.faces.size() && i < view.blocks.size(); ++i)
    for (Direction d : geometry::kDirections)
      faceBar(svg, f, view.blocks[i], d, view.faces[i][static_cast<int>(d)]);
  // The marker: a dark ring at (0, 0), over the block or the site that will hold it.
  svg << "<circle class=\"marker\" cx=\"" << f.px(0) + kCell / 2.0 << "\" cy=\""
      << f.py(0) + kCell / 2.0 << "\" r=\"" << kCell * 0.22
      << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"2\"><title>marker (0, 0)</title>"
      << "</circle>\n";

  // Robots, grouped by site so that several on one site are drawn side by side.
  std::map<Cell, std::vector<const planner::RobotMark*>> bySite;
  for (const auto& r : view.robots) bySite[r.site].push_back(&r);
  for (const auto& [site, marks] : bySite)
    for (std::size_t k = 0; k < marks.size(); ++k)
      robot(svg, f, *marks[k], static_cast<int>(k), static_cast<int>(marks.size()));

  int y = h + 14;
  if (!view.caption.empty()) {
    svg << "<text x=\"2\" y=\"" << y << "\" font-size=\"12\">" << escapeXml(view.caption)
        << "</text>\n";
    y += captionHeight;
  }
  // Legend: what each colour means, in one line of swatches (face states only for Alg 2).
  struct Entry {
    const char* colour;
    const char* label;
  };
  std::vector<Entry> legend = {
      {kBlock, "block"}, {kToFill, "to fill"}, {kEmpty, "stays empty"}, {kRobot, "robot"}};
  const bool anyLost = std::any_of(view.robots.begin(), view.robots.end(),
                                   [](const planner::RobotMark& r) { return r.lost; });
  if (anyLost) legend.push_back({kLost, "lost robot"});
  if (!view.faces.empty())
    for (int s = 0; s < 4; ++s) legend.push_back({kFaceColour[s], kFaceName[s]});
  double x = 2;
  for (const auto& e : legend) {
    svg << "<rect x=\"" << x << "\" y=\"" << y - 9 << "\" width=\"10\" height=\"10\" fill=\""
        << e.colour << "\" stroke=\"#555\" stroke-width=\"0.5\"/><text x=\"" << x + 13 << "\" y=\""
        << y << "\" font-size=\"10\">" << e.label << "</text>\n";
    x += 20 + 6.0 * std::string(e.label).size();
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace cairn::reports
