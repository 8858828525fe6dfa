#include "sabci/analysis/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sabci::analysis {

namespace {

// The plot area is fixed; margins follow the texts around it (Layout).
constexpr double kPlotW = 366, kPlotH = 252, kLeft = 64, kBottom = 52, kTitlePx = 14, kFontPx = 12;
const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

// "Nice" tick step for a range (1, 2 or 5 x 10^k).
double niceStep(double range, int ticks) {
  const double raw = range / std::max(1, ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << (std::abs(v) < 1e-12 ? 0.0 : v);
  return s.str();
}

// Where everything goes: the legend column as wide as its longest name, the title in as many
// lines (at most two, then a smaller font) as the figure's width needs.
struct Layout {
  double right = 130, top = 36, w = 0, h = 0, title_px = kTitlePx;
  std::vector<std::string> title_lines;
  Layout(const PlotAxes& a, const std::vector<PlotSeries>& series) {
    double longest = 0;
    for (const auto& s : series) longest = std::max(longest, textWidthPx(s.name, kFontPx));
    right = std::max(130.0, 12 + 14 + 6 + longest + 10);
    w = kLeft + kPlotW + right;
    const double room = w - 16;
    for (title_px = kTitlePx; title_px >= 10; title_px -= 1) {
      title_lines = wrap(a.title, room, title_px);
      if (title_lines.size() <= 2) break;
    }
    top = 14 + (title_px + 4) * static_cast<double>(title_lines.size()) + 8;
    h = top + kPlotH + kBottom;
  }
  static std::vector<std::string> wrap(const std::string& text, double room, double font_px) {
    std::vector<std::string> lines;
    std::istringstream words(text);
    std::string word, line;
    while (words >> word) {
      const std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && textWidthPx(longer, font_px) > room) {
        lines.push_back(line);
        line = word;
      } else {
        line = longer;
      }
    }
    if (!line.empty() || lines.empty()) lines.push_back(line);
    return lines;
  }
};

struct Frame {
  const Layout& l;
  double x0, x1, y0, y1;
  double px(double x) const { return kLeft + (x - x0) / (x1 - x0) * kPlotW; }
  double py(double y) const { return l.top + kPlotH - (y - y0) / (y1 - y0) * kPlotH; }
};

void yRange(const PlotAxes& a, const std::vector<PlotSeries>& series, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double e = i < s.err.size() && std::isfinite(s.err[i]) ? s.err[i] : 0;
      if (!std::isfinite(s.y[i])) continue;
      lo = std::min(lo, s.y[i] - e);
      hi = std::max(hi, s.y[i] + e);
    }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (a.y_from_zero) lo = std::min(lo, 0.0);
  if (a.y_max > 0) hi = a.y_max;
  if (hi - lo < 1e-9) hi = lo + 1;
  const double pad = 0.05 * (hi - lo);
  if (!a.y_from_zero) lo -= pad;
  if (a.y_max <= 0) hi += pad;
}

// The figure's opening: the svg element at the layout's size, a white page, the title's lines.
void openSvg(std::ostringstream& o, const Layout& l) {
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << l.w << "\" height=\"" << l.h << "\" viewBox=\"0 0 " << l.w
    << " " << l.h
    << "\" font-family=\"sans-serif\" font-size=\"" << kFontPx << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t i = 0; i < l.title_lines.size(); ++i)
    o << "<text class=\"title\" x=\"" << l.w / 2 << "\" y=\"" << 14 + (l.title_px + 4) * static_cast<double>(i + 1) - 4
      << "\" text-anchor=\"middle\" font-size=\"" << l.title_px << "\">" << esc(l.title_lines[i]) << "</text>\n";
}

// The plot area's border and the axes' labels (the y label rotated, `y_label_x` from the left).
void plotBorder(std::ostringstream& o, const PlotAxes& a, const Layout& l, double y_label_x) {
  o << "<rect x=\"" << kLeft << "\" y=\"" << l.top << "\" width=\"" << kPlotW << "\" height=\"" << kPlotH
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << kLeft + kPlotW / 2 << "\" y=\"" << l.h - 12 << "\" text-anchor=\"middle\">" << esc(a.x_label)
    << "</text>\n";
  o << "<text transform=\"translate(" << y_label_x << "," << l.top + kPlotH / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << esc(a.y_label) << "</text>\n";
}

void frameSvg(std::ostringstream& o, const PlotAxes& a, const Frame& f, bool categorical) {
  const Layout& l = f.l;
  const double bottom = l.top + kPlotH, right = kLeft + kPlotW;
  openSvg(o, l);
  const double ystep = niceStep(f.y1 - f.y0, 5);
  for (double y = std::ceil(f.y0 / ystep) * ystep; y <= f.y1 + 1e-9; y += ystep) {
    o << "<line x1=\"" << kLeft << "\" x2=\"" << right << "\" y1=\"" << f.py(y) << "\" y2=\"" << f.py(y)
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << kLeft - 6 << "\" y=\"" << f.py(y) + 4 << "\" text-anchor=\"end\">"
      << fmt(y) << "</text>\n";
  }
  if (categorical) {
    for (std::size_t i = 0; i < a.x_categories.size(); ++i)
      o << "<text x=\"" << f.px(static_cast<double>(i)) << "\" y=\"" << bottom + 18
        << "\" text-anchor=\"middle\">" << esc(a.x_categories[i]) << "</text>\n";
  } else {
    // whole numbers where x counts something: a step of at least 1, ticks on integers only
    const double xstep = a.x_integer ? std::max(1.0, std::round(niceStep(f.x1 - f.x0, 6))) : niceStep(f.x1 - f.x0, 6);
    for (double x = std::ceil(f.x0 / xstep) * xstep; x <= f.x1 + 1e-9; x += xstep)
      o << "<line x1=\"" << f.px(x) << "\" x2=\"" << f.px(x) << "\" y1=\"" << bottom << "\" y2=\""
        << bottom + 5 << "\" stroke=\"black\"/>\n<text x=\"" << f.px(x) << "\" y=\"" << bottom + 18
        << "\" text-anchor=\"middle\">" << fmt(x) << "</text>\n";
    if (f.y0 < 0 && f.y1 > 0)
      o << "<line x1=\"" << kLeft << "\" x2=\"" << right << "\" y1=\"" << f.py(0) << "\" y2=\"" << f.py(0)
        << "\" stroke=\"#999\"/>\n";
  }
  plotBorder(o, a, l, 16);
}

void legend(std::ostringstream& o, const Layout& l, const std::vector<PlotSeries>& series) {
  const double x = kLeft + kPlotW;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const double y = l.top + 14 + 18.0 * static_cast<double>(k);
    o << "<rect x=\"" << x + 12 << "\" y=\"" << y - 9 << "\" width=\"14\" height=\"10\" fill=\""
      << kColours[k % 7] << "\"/>\n<text x=\"" << x + 32 << "\" y=\"" << y << "\">" << esc(series[k].name)
      << "</text>\n";
  }
}

}  // namespace

double textWidthPx(const std::string& text, double font_px) {
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;  // UTF-8: count code points
  return 0.62 * font_px * static_cast<double>(chars);
}

std::string lineChartSvg(const PlotAxes& a, const std::vector<PlotSeries>& series) {
  const Layout l(a, series);
  Frame f{l, INFINITY, -INFINITY, 0, 1};
  for (const auto& s : series)
    for (double x : s.x) f.x0 = std::min(f.x0, x), f.x1 = std::max(f.x1, x);
  if (!std::isfinite(f.x0) || f.x1 <= f.x0) f.x0 = std::isfinite(f.x0) ? f.x0 - 1 : 0, f.x1 = f.x0 + 2;
  yRange(a, series, f.y0, f.y1);
  std::ostringstream o;
  frameSvg(o, a, f, false);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    o << "<polyline fill=\"none\" stroke-width=\"1.8\" stroke=\"" << kColours[k % 7] << "\" points=\"";
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.y[i])) o << f.px(s.x[i]) << "," << f.py(s.y[i]) << " ";
    o << "\"/>\n";
    if (s.x.size() <= 12)  // few points: mark them
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.y[i]))
          o << "<circle cx=\"" << f.px(s.x[i]) << "\" cy=\"" << f.py(s.y[i]) << "\" r=\"3\" fill=\"" << kColours[k % 7]
            << "\"/>\n";
  }
  legend(o, l, series);
  o << "</svg>\n";
  return o.str();
}

std::string barChartSvg(const PlotAxes& a, const std::vector<PlotSeries>& series) {
  const std::size_t n = a.x_categories.size();
  const Layout l(a, series);
  Frame f{l, -0.5, static_cast<double>(n) - 0.5, 0, 1};
  yRange(a, series, f.y0, f.y1);
  std::ostringstream o;
  frameSvg(o, a, f, true);
  const double group = (f.px(1) - f.px(0)) * 0.8,
               bar = group / static_cast<double>(std::max<std::size_t>(1, series.size()));
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      const double left = f.px(s.x[i]) - group / 2 + bar * static_cast<double>(k);
      const double top = f.py(std::max(s.y[i], 0.0)), base = f.py(std::min(s.y[i], 0.0));
      o << "<rect x=\"" << left + 1 << "\" y=\"" << top << "\" width=\"" << bar - 2 << "\" height=\"" << base - top
        << "\" fill=\"" << kColours[k % 7] << "\"/>\n";
      if (i < s.err.size() && std::isfinite(s.err[i]) && s.err[i] > 0) {
        const double cx = left + bar / 2, y1 = f.py(s.y[i] - s.err[i]), y2 = f.py(s.y[i] + s.err[i]);
        o << "<path d=\"M" << cx << "," << y1 << " V" << y2 << " M" << cx - 5 << "," << y1 << " H" << cx + 5 << " M"
          << cx - 5 << "," << y2 << " H" << cx + 5 << "\" stroke=\"black\"/>\n";
      }
    }
  }
  legend(o, l, series);
  o << "</svg>\n";
  return o.str();
}

std::string heatmapSvg(const PlotAxes& a, const std::vector<std::string>& rows, const std::vector<double>& columns,
                       const std::vector<double>& values, const std::string& value_label) {
  const std::size_t nr = rows.size(), nc = columns.size();
  double top = 0;
  for (double v : values)
    if (std::isfinite(v)) top = std::max(top, v);
  if (top <= 0) top = 1;
  // the legend column holds the colour bar and its label
  const Layout l(a, {PlotSeries{value_label, {}, {}, {}}});
  std::ostringstream o;
  openSvg(o, l);
  auto jet = [](double x) {  // 0..1 -> blue, cyan, yellow, red
    x = std::clamp(x, 0.0, 1.0);
    const double r = std::clamp(1.5 - std::abs(4 * x - 3), 0.0, 1.0), g = std::clamp(1.5 - std::abs(4 * x - 2), 0.0, 1.0),
                 b = std::clamp(1.5 - std::abs(4 * x - 1), 0.0, 1.0);
    char c[8];
    std::snprintf(c, sizeof c, "#%02x%02x%02x", static_cast<int>(r * 255), static_cast<int>(g * 255), static_cast<int>(b * 255));
    return std::string(c);
  };
  const double cw = nc ? kPlotW / static_cast<double>(nc) : kPlotW, ch = nr ? kPlotH / static_cast<double>(nr) : kPlotH;
  for (std::size_t r = 0; r < nr; ++r)
    for (std::size_t c = 0; c < nc; ++c) {
      const double v = r * nc + c < values.size() ? values[r * nc + c] : NAN;
      o << "<rect x=\"" << kLeft + cw * static_cast<double>(c) << "\" y=\"" << l.top + ch * static_cast<double>(r)
        << "\" width=\"" << cw + 0.3 << "\" height=\"" << ch + 0.3 << "\" fill=\"" << (std::isfinite(v) ? jet(v / top) : "#ffffff")
        << "\"/>\n";
    }
  // row labels (every row when they fit, else every other), column ticks at nice values
  const int every = ch >= 11 ? 1 : 2;
  for (std::size_t r = 0; r < nr; r += static_cast<std::size_t>(every))
    o << "<text x=\"" << kLeft - 4 << "\" y=\"" << l.top + ch * (static_cast<double>(r) + 0.5) + 4
      << "\" text-anchor=\"end\" font-size=\"" << std::min(kFontPx, std::max(8.0, ch * every - 1)) << "\">" << esc(rows[r])
      << "</text>\n";
  if (nc > 0) {
    const double c0 = columns.front(), c1 = columns.back();
    const double step = std::max(1.0, std::round(niceStep(c1 - c0, 7)));
    for (double x = std::ceil(c0 / step) * step; x <= c1 + 1e-9; x += step) {
      // the cell of the column nearest x
      std::size_t k = 0;
      for (std::size_t c = 1; c < nc; ++c)
        if (std::abs(columns[c] - x) < std::abs(columns[k] - x)) k = c;
      const double px = kLeft + cw * (static_cast<double>(k) + 0.5);
      o << "<line x1=\"" << px << "\" x2=\"" << px << "\" y1=\"" << l.top + kPlotH << "\" y2=\"" << l.top + kPlotH + 5
        << "\" stroke=\"black\"/>\n<text x=\"" << px << "\" y=\"" << l.top + kPlotH + 18 << "\" text-anchor=\"middle\">"
        << fmt(x) << "</text>\n";
    }
  }
  plotBorder(o, a, l, 14);
  // the colour bar: 0 at the bottom, the largest value at the top
  const double bx = kLeft + kPlotW + 14, bw = 14;
  for (int k = 0; k < 50; ++k) {
    const double y = l.top + kPlotH * (1 - (k + 1) / 50.0);
    o << "<rect x=\"" << bx << "\" y=\"" << y << "\" width=\"" << bw << "\" height=\"" << kPlotH / 50 + 0.3 << "\" fill=\""
      << jet((k + 0.5) / 50.0) << "\"/>\n";
  }
  o << "<text x=\"" << bx + bw + 4 << "\" y=\"" << l.top + 10 << "\">" << fmt(top) << "</text>\n<text x=\"" << bx + bw + 4
    << "\" y=\"" << l.top + kPlotH << "\">0</text>\n<text x=\"" << bx << "\" y=\"" << l.top + kPlotH + 18 << "\">"
    << esc(value_label) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace sabci::analysis
