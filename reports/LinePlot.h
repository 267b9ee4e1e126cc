#pragma once
// A line plot with error bars as a self-contained SVG: several named series over one x axis,
// axes with ticks and labels, a legend, and an optional logarithmic y axis (Fig. 7's left panel
// spans more than an order of magnitude).

#include <string>
#include <vector>

namespace cairn::reports {

struct PlotSeries {
  std::string name;
  std::vector<double> y;   // one per x of the plot
  std::vector<double> lo;  // error bar ends, one per x; empty: no error bars for this series
  std::vector<double> hi;
};

struct LinePlot {
  std::string title;
  std::string xLabel;
  std::string yLabel;
  std::string note;  // a line under the plot, e.g. what the error bars are
  std::vector<double> x;
  std::vector<PlotSeries> series;
  bool logY = false;
};

// An <svg> element of 700 x 440 pixels. Elements carry class names a test can count:
// "series" (one path per series), "point", "error-bar" (one per point with lo/hi),
// "legend-entry", "x-label", "y-label", "x-tick", "y-tick".
// \pre every series has x.size() values of y, and lo/hi are empty or x.size() long;
//      with logY every value drawn is > 0 (non-positive ones are clamped to the axis bottom);
//      a value that is not finite (NaN: no data) is left out, and the line breaks there
// Throws std::invalid_argument when the sizes disagree.
std::string renderLinePlot(const LinePlot& plot);

}  // namespace cairn::reports
