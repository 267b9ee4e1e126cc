#include "reports/LinePlot.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "reports/SvgGrid.h"

namespace cairn::reports {
namespace {

constexpr double kWidth = 700, kHeight = 440;
constexpr double kLeft = 78, kRight = 190, kTop = 36, kBottom = 62;  // margins; legend right
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};

std::string number(double v) {
  std::ostringstream s;
  if (v != 0 && (std::abs(v) >= 1e10 || std::abs(v) < 1e-3)) {
    s << std::setprecision(2) << v;
  } else {
    s << std::setprecision(10) << v;
  }
  return s.str();
}

// "Nice" linear ticks (1, 2 or 5 times a power of ten) covering [lo, hi], about `target` of them.
std::vector<double> linearTicks(double lo, double hi, int target) {
  if (hi <= lo) hi = lo + 1;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  // From the last tick at or below lo to the first at or above hi, so the data stay inside.
  const long first = static_cast<long>(std::floor(lo / step + 1e-9));
  const long last = static_cast<long>(std::ceil(hi / step - 1e-9));
  for (long i = first; i <= std::max(last, first + 1); ++i) ticks.push_back(i * step);
  return ticks;
}

struct Scale {
  double lo, hi, pixLo, pixHi;
  bool log;
  double operator()(double v) const {
    if (log) {
      v = std::max(v, lo);
      return pixLo +
             (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) * (pixHi - pixLo);
    }
    return pixLo + (v - lo) / (hi - lo) * (pixHi - pixLo);
  }
};

}  // namespace

std::string renderLinePlot(const LinePlot& plot) {
  const std::size_t n = plot.x.size();
  double yMin = std::numeric_limits<double>::infinity(), yMax = -yMin;
  for (const auto& s : plot.series) {
    if (s.y.size() != n || (!s.lo.empty() && s.lo.size() != n) ||
        (!s.hi.empty() && s.hi.size() != n) || s.lo.empty() != s.hi.empty())
      throw std::invalid_argument("line plot: series '" + s.name + "' has " +
                                  std::to_string(s.y.size()) + " values for " + std::to_string(n) +
                                  " x values");
    for (std::size_t i = 0; i < n; ++i) {
      for (double v : {s.y[i], s.lo.empty() ? s.y[i] : s.lo[i], s.hi.empty() ? s.y[i] : s.hi[i]}) {
        if (!std::isfinite(v) || (plot.logY && v <= 0)) continue;
        yMin = std::min(yMin, v);
        yMax = std::max(yMax, v);
      }
    }
  }
  if (!(yMin <= yMax)) yMin = plot.logY ? 1 : 0, yMax = plot.logY ? 10 : 1;
  double xMin = n ? *std::min_element(plot.x.begin(), plot.x.end()) : 0;
  double xMax = n ? *std::max_element(plot.x.begin(), plot.x.end()) : 1;
  if (xMax <= xMin) xMin -= 1, xMax += 1;

  // Axis ranges: the x range padded by half a step; y from its nice ticks (linear, from 0 when
  // all values are positive) or whole decades (log).
  const double xPad = (xMax - xMin) * 0.04;
  std::vector<double> yTicks, yMinor;
  double yLo, yHi;
  if (plot.logY) {
    const int d0 = static_cast<int>(std::floor(std::log10(yMin)));
    const int d1 = static_cast<int>(std::ceil(std::log10(yMax)));
    yLo = std::pow(10, d0);
    yHi = std::pow(10, std::max(d1, d0 + 1));
    for (int d = d0; d <= std::max(d1, d0 + 1); ++d) {
      yTicks.push_back(std::pow(10, d));
      if (d < std::max(d1, d0 + 1))
        for (int m = 2; m <= 9; ++m) yMinor.push_back(m * std::pow(10, d));
    }
  } else {
    yTicks = linearTicks(std::min(0.0, yMin), yMax, 6);
    yLo = yTicks.front();
    yHi = yTicks.back();
  }
  const Scale sx{xMin - xPad, xMax + xPad, kLeft, kWidth - kRight, false};
  const Scale sy{yLo, yHi, kHeight - kBottom, kTop, plot.logY};

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" viewBox=\"0 0 " << kWidth << " " << kHeight
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" fill=\"#ffffff\"/>\n";
  if (!plot.title.empty())
    svg << "<text class=\"title\" x=\"" << (kLeft + kWidth - kRight) / 2 << "\" y=\"20\" "
        << "text-anchor=\"middle\" font-size=\"14\">" << escapeXml(plot.title) << "</text>\n";

  // Grid lines and ticks.
  for (double t : yMinor)
    svg << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << sy(t)
        << "\" y2=\"" << sy(t) << "\" stroke=\"#f0f0f0\"/>\n";
  for (double t : yTicks) {
    svg << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << sy(t)
        << "\" y2=\"" << sy(t) << "\" stroke=\"#dddddd\"/>\n";
    svg << "<text class=\"y-tick\" x=\"" << kLeft - 6 << "\" y=\"" << sy(t) + 4
        << "\" text-anchor=\"end\">" << number(t) << "</text>\n";
  }
  for (double t : plot.x) {
    svg << "<line x1=\"" << sx(t) << "\" x2=\"" << sx(t) << "\" y1=\"" << kHeight - kBottom
        << "\" y2=\"" << kHeight - kBottom + 5 << "\" stroke=\"#333\"/>\n";
    svg << "<text class=\"x-tick\" x=\"" << sx(t) << "\" y=\"" << kHeight - kBottom + 18
        << "\" text-anchor=\"middle\">" << number(t) << "</text>\n";
  }
  svg << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kWidth - kRight - kLeft
      << "\" height=\"" << kHeight - kBottom - kTop << "\" fill=\"none\" stroke=\"#333\"/>\n";
  svg << "<text class=\"x-label\" x=\"" << (kLeft + kWidth - kRight) / 2 << "\" y=\""
      << kHeight - kBottom + 36 << "\" text-anchor=\"middle\">" << escapeXml(plot.xLabel)
      << "</text>\n";
  const double yMid = (kTop + kHeight - kBottom) / 2;
  svg << "<text class=\"y-label\" x=\"18\" y=\"" << yMid << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 18 " << yMid << ")\">" << escapeXml(plot.yLabel) << "</text>\n";
  if (!plot.note.empty())
    svg << "<text class=\"note\" x=\"" << kLeft << "\" y=\"" << kHeight - 8
        << "\" font-size=\"11\" fill=\"#555\">" << escapeXml(plot.note) << "</text>\n";

  // Series: error bars first, then the line and its points over them.
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    const char* colour = kColours[k % std::size(kColours)];
    const double dx = (static_cast<double>(k) - (plot.series.size() - 1) / 2.0) * 2.5;
    if (!s.lo.empty())
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.lo[i]) || !std::isfinite(s.hi[i])) continue;
        // Offset a little per series so that coinciding bars stay distinguishable.
        const double x = sx(plot.x[i]) + dx, y0 = sy(s.lo[i]), y1 = sy(s.hi[i]);
        svg << "<path class=\"error-bar\" d=\"M" << x << " " << y0 << "V" << y1 << "M" << x - 3
            << " " << y0 << "h6M" << x - 3 << " " << y1 << "h6\" stroke=\"" << colour
            << "\" fill=\"none\"><title>" << escapeXml(s.name) << " at " << number(plot.x[i])
            << ": " << number(s.lo[i]) << " to " << number(s.hi[i]) << "</title></path>\n";
      }
    // A value that is not finite (no data) leaves a gap: the path restarts after it.
    svg << "<path class=\"series\" data-name=\"" << escapeXml(s.name) << "\" d=\"";
    bool pen = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.y[i])) {
        pen = false;
        continue;
      }
      svg << (pen ? "L" : "M") << sx(plot.x[i]) + dx << " " << sy(s.y[i]);
      pen = true;
    }
    svg << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n";
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(s.y[i]))
        svg << "<circle class=\"point\" cx=\"" << sx(plot.x[i]) + dx << "\" cy=\"" << sy(s.y[i])
            << "\" r=\"3\" fill=\"" << colour << "\"><title>" << escapeXml(s.name) << " at "
            << number(plot.x[i]) << ": " << number(s.y[i]) << "</title></circle>\n";
    const double ly = kTop + 10 + 20.0 * k;
    svg << "<g class=\"legend-entry\"><line x1=\"" << kWidth - kRight + 12 << "\" x2=\""
        << kWidth - kRight + 36 << "\" y1=\"" << ly << "\" y2=\"" << ly << "\" stroke=\"" << colour
        << "\" stroke-width=\"2\"/><text x=\"" << kWidth - kRight + 42 << "\" y=\"" << ly + 4
        << "\">" << escapeXml(s.name) << "</text></g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace cairn::reports
