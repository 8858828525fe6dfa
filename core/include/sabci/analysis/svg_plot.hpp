#pragma once
// Small SVG charts for reports written without Qt (the headless build): lines over x, and bars
// with ±1 SD error bars, with axes, ticks, a legend and a title. Every text fits its figure: a
// long title wraps (two lines, then shrinks), the legend column widens to its longest name and
// the figure with it (the plot area stays 366 x 252 px).
#include <string>
#include <vector>

namespace sabci::analysis {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y, err;  // err: optional, one per point
};

struct PlotAxes {
  std::string title, x_label, y_label;
  bool y_from_zero = false;
  double y_max = 0;                       // 0: from the data
  std::vector<std::string> x_categories;  // bars: one label per x = 0, 1, ...
  bool x_integer = false;                 // x counts something (trials, runs): whole-number ticks only
};

// The width in px a text of `n` characters takes at `font_px` (sans-serif; an upper estimate).
double textWidthPx(const std::string& text, double font_px);

std::string lineChartSvg(const PlotAxes& axes, const std::vector<PlotSeries>& series);
// One bar per point of each series, grouped by x (categories), with error bars.
std::string barChartSvg(const PlotAxes& axes, const std::vector<PlotSeries>& series);
// A map of values (rows x columns, row-major), e.g. an r² map: one cell per row label and column
// value, the jet colour map from 0 to the largest value with its colour bar (BCI2000's offline
// analysis draws r² so, as the paper's Figure 9).
std::string heatmapSvg(const PlotAxes& axes, const std::vector<std::string>& rows, const std::vector<double>& columns,
                       const std::vector<double>& values, const std::string& value_label);

}  // namespace sabci::analysis
