#include "reports/SvgGrid.h"

#include <algorithm>
#include <sstream>

namespace cairn::reports {
namespace {

const char* fillOf(CellPaint p) {
  switch (p) {
    case CellPaint::Empty: return "#111111";
    case CellPaint::ToFill: return "#b8b8b8";
    case CellPaint::Block: return "#ffffff";
    case CellPaint::Marker: return "#ffffff";
    case CellPaint::Problem: return "#e0453a";
    case CellPaint::Highlight: return "#f2b33d";
  }
  return "#ff00ff";
}

}  // namespace

SvgGrid::SvgGrid(geometry::Box box, int cellSize) : box_(box), cellSize_(cellSize) {}

bool SvgGrid::labelFits(const std::string& label) const {
  // Printed at 0.45 of the cell; sans-serif digits are about 0.6 of the font size wide.
  const double font = cellSize_ * 0.45;
  return font >= kMinLabelPixels && static_cast<double>(label.size()) * font * 0.6 <= cellSize_ - 2;
}

std::string SvgGrid::render() const {
  const int w = box_.width() * cellSize_, h = box_.height() * cellSize_;
  const int captionHeight = caption_.empty() ? 0 : 20;
  // Wide enough for the caption at about 6.5 px per character of 12 px sans-serif.
  const int fullWidth = std::max(w, static_cast<int>(caption_.size() * 13 / 2));
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << fullWidth + 2 << "\" height=\""
      << h + 2 + captionHeight << "\" viewBox=\"-1 -1 " << fullWidth + 2 << " " << h + 2 + captionHeight
      << "\" font-family=\"sans-serif\">\n";
  for (int y = box_.maxY; y >= box_.minY; --y)
    for (int x = box_.minX; x <= box_.maxX; ++x) {
      const geometry::Cell c{x, y};
      const auto it = paints_.find(c);
      const CellPaint p = it == paints_.end() ? CellPaint::Empty : it->second;
      const int px = (x - box_.minX) * cellSize_, py = (box_.maxY - y) * cellSize_;
      const auto l = labels_.find(c);
      svg << "<rect x=\"" << px << "\" y=\"" << py << "\" width=\"" << cellSize_ << "\" height=\""
          << cellSize_ << "\" fill=\"" << fillOf(p) << "\" stroke=\"#666\" stroke-width=\"1\"";
      // Every label is the cell's tooltip too: where it is too small to print, that is how it
      // is read.
      if (l != labels_.end())
        svg << "><title>" << escapeXml(l->second) << "</title></rect>\n";
      else
        svg << "/>\n";
      if (p == CellPaint::Marker)
        svg << "<circle cx=\"" << px + cellSize_ / 2.0 << "\" cy=\"" << py + cellSize_ / 2.0
            << "\" r=\"" << cellSize_ * 0.3 << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"2\"/>\n";
      if (l != labels_.end() && labelFits(l->second))
        svg << "<text x=\"" << px + cellSize_ / 2.0 << "\" y=\"" << py + cellSize_ * 0.68
            << "\" font-size=\"" << cellSize_ * 0.45 << "\" text-anchor=\"middle\" fill=\""
            << (p == CellPaint::Empty ? "#fff" : "#000") << "\">" << escapeXml(l->second)
            << "</text>\n";
    }
  if (!caption_.empty())
    svg << "<text x=\"0\" y=\"" << h + 15 << "\" font-size=\"12\">" << escapeXml(caption_)
        << "</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace cairn::reports
