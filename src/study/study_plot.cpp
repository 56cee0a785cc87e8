// study.svg: each figure's relative error against the wall time of the run, log-log, one line
// per group of settings and figure. The error is taken against the Richardson-extrapolated
// value where the sequence is monotone, else against the finest run (whose own point, 0, is then
// left out of the log scale).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "pierflow/report/svg.hpp"
#include "pierflow/study/study.hpp"

namespace pierflow::study {

namespace {

constexpr double kWidth = 720, kHeight = 460;
constexpr double kLeft = 80, kRight = 250, kTop = 40, kBottom = 60;  // margins, px
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // wall time s, |error| (fraction)
};

// Decades [lo, hi] covering the values.
std::pair<double, double> decades(double min, double max) {
  double lo = std::floor(std::log10(min)), hi = std::ceil(std::log10(max));
  if (hi <= lo) hi = lo + 1;
  return {lo, hi};
}

}  // namespace

std::string study_plot_svg(const StudyTable& table) {
  std::vector<Series> series;
  for (const StudyConvergence& c : table.convergence()) {
    const std::optional<ErrorReference> ref = error_reference(c);
    if (!ref) continue;
    Series s;
    s.name = fmt::format("{} vs {} ({})", table.figures[c.figure].name,
                         ref->extrapolated ? "extrapolated" : "finest", c.group);
    for (const StudyRun& r : table.runs) {
      if (r.group != c.group || !r.complete || !r.figures[c.figure]) continue;
      const std::optional<double> e = relative_change(*r.figures[c.figure], ref->value);
      if (e && *e != 0.0 && r.wall_time_s > 0.0) s.points.emplace_back(r.wall_time_s, std::abs(*e));
    }
    std::sort(s.points.begin(), s.points.end());
    if (!s.points.empty()) series.push_back(s);
  }

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"22\" font-size=\"14\">{3}: error against wall time</text>\n",
      kWidth, kHeight, kLeft, report::escape_xml(table.site));
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
      "stroke=\"black\"/>\n",
      x0, y1, x1 - x0, y0 - y1);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">wall time (s)</text>\n",
                     0.5 * (x0 + x1), kHeight - 18);
  svg += fmt::format(
      "<text transform=\"translate(20 {}) rotate(-90)\" text-anchor=\"middle\">"
      "|relative error|</text>\n",
      0.5 * (y0 + y1));
  if (series.empty()) {
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">no error to plot: fewer "
        "than two complete runs with a value</text>\n</svg>\n",
        0.5 * (x0 + x1), 0.5 * (y0 + y1));
    return svg;
  }
  double tmin = INFINITY, tmax = 0, emin = INFINITY, emax = 0;
  for (const Series& s : series) {
    for (const auto& [t, e] : s.points) {
      tmin = std::min(tmin, t), tmax = std::max(tmax, t);
      emin = std::min(emin, e), emax = std::max(emax, e);
    }
  }
  const auto [tlo, thi] = decades(tmin, tmax);
  const auto [elo, ehi] = decades(emin, emax);
  auto px = [&](double t) { return x0 + (std::log10(t) - tlo) / (thi - tlo) * (x1 - x0); };
  auto py = [&](double e) { return y0 - (std::log10(e) - elo) / (ehi - elo) * (y0 - y1); };
  for (double d = tlo; d <= thi; d += 1) {
    const double x = px(std::pow(10.0, d));
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#ddd\"/>"
        "<text x=\"{0:.1f}\" y=\"{3}\" text-anchor=\"middle\">{4:g}</text>\n",
        x, y0, y1, y0 + 16, std::pow(10.0, d));
  }
  for (double d = elo; d <= ehi; d += 1) {
    const double y = py(std::pow(10.0, d));
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:g} %</text>\n",
        x0, y, x1, x0 - 6, y + 4, 100.0 * std::pow(10.0, d));
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* colour = kColours[k % std::size(kColours)];
    std::string path;
    for (const auto& [t, e] : s.points) path += fmt::format("{:.1f},{:.1f} ", px(t), py(e));
    svg +=
        fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n",
                    path, colour);
    for (const auto& [t, e] : s.points) {
      svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", px(t),
                         py(e), colour);
    }
    const double ly = y1 + 14 + 18 * static_cast<double>(k);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"{3}\" "
        "stroke-width=\"2\"/><text x=\"{4}\" y=\"{5:.1f}\" font-size=\"10\">{6}</text>\n",
        x1 + 10, ly, x1 + 28, colour, x1 + 32, ly + 4, report::escape_xml(s.name));
  }
  return svg + "</svg>\n";
}

}  // namespace pierflow::study
