#pragma once
// A picture of a region of the lattice as a self-contained SVG element: filled cells, outlined
// cells, numbered cells (attachment order) and a caption. Colours follow the paper's figures
// (Figs. 3 and 6): blocks white, sites still to fill grey, cells that stay empty black.

#include <map>
#include <string>

#include "reports/Escape.h"
#include <vector>

#include "geometry/Cell.h"

namespace cairn::reports {

enum class CellPaint {
  Empty,      // a site the design leaves empty: black
  ToFill,     // a design site not yet filled: grey
  Block,      // an attached block: white
  Marker,     // the marker block: white with a dark ring
  Problem,    // a cell a problem or violation names: red
  Highlight,  // the site a step attaches at, or a trapped site: amber
};

class SvgGrid {
 public:
  // \param box the sites to draw; \param cellSize pixels per site.
  explicit SvgGrid(geometry::Box box, int cellSize = 24);

  void paint(geometry::Cell c, CellPaint p) { paints_[c] = p; }
  // Writes `label` (e.g. the attachment step) in the cell where it can be read (labelFits), and
  // always as the cell's tooltip (<title>), so that small cells are read by hovering.
  void label(geometry::Cell c, std::string label) { labels_[c] = std::move(label); }
  // Whether `label` is printed in its cell: at least kMinLabelPixels high and as wide as the cell.
  static constexpr double kMinLabelPixels = 7;
  bool labelFits(const std::string& label) const;
  void caption(std::string text) { caption_ = std::move(text); }

  // An <svg> element with width/height set; no external references.
  std::string render() const;

 private:
  geometry::Box box_;
  int cellSize_;
  std::map<geometry::Cell, CellPaint> paints_;
  std::map<geometry::Cell, std::string> labels_;
  std::string caption_;
};


}  // namespace cairn::reports
