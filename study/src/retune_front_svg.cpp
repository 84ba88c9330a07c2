// The retune report's drawing of the front (issue 14 §3): the first two
// objectives of a Pareto study, each front point, the paper's coefficients and
// the knee, as SVG text (no dependencies).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "floatarm/study/retune_report.hpp"
#include "report_format.hpp"

namespace floatarm::study {
namespace {

using detail::fmt;

// The drawing's size and the plot area inside it, px.
constexpr double kWidth = 680, kHeight = 480;
constexpr double kLeft = 90, kRight = 30, kTop = 50, kBottom = 90;

// A metric as drawn: metres in cm (the report's unit for errors), the rest as they are.
struct Shown {
  double factor = 1.0;
  std::string label;
};

Shown shown(Metric m) {
  const MetricInfo& i = info(m);
  if (i.unit == "m") return {100.0, std::string(i.name) + " (cm)"};
  if (i.unit.empty()) return {1.0, std::string(i.name)};
  return {1.0, std::string(i.name) + " (" + std::string(i.unit) + ")"};
}

struct Range {
  double low = 0.0;
  double high = 1.0;
};

// The values' range with 6 % of it to spare on each side (a flat one gets ±10 % of its value, or ±1).
Range padded(const std::vector<double>& values) {
  double low = *std::min_element(values.begin(), values.end());
  double high = *std::max_element(values.begin(), values.end());
  const double span = high - low;
  const double pad = span > 0.0 ? 0.06 * span : (low != 0.0 ? 0.1 * std::fabs(low) : 1.0);
  return {low - pad, high + pad};
}

// A round step giving about five ticks over the range: 1, 2 or 5 × 10^k.
double tick_step(const Range& r) {
  const double raw = (r.high - r.low) / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

std::string px(double v) { return fmt(v, "%.1f"); }

}  // namespace

std::string retune_front_svg(const StudyResult& result) {
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
      << "\" viewBox=\"0 0 " << kWidth << ' ' << kHeight << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  if (!result.pareto || result.pareto->objectives.size() < 2 || result.pareto->paper_point.size() < 2) {
    svg << "<text x=\"20\" y=\"40\">no front to draw</text>\n</svg>\n";
    return svg.str();
  }
  const ParetoResult& p = *result.pareto;
  const Shown sx = shown(p.objectives[0]), sy = shown(p.objectives[1]);
  std::vector<double> xs{sx.factor * p.paper_point[0]}, ys{sy.factor * p.paper_point[1]};
  for (const ParetoPoint& q : p.front) {
    xs.push_back(sx.factor * q.objectives[0]);
    ys.push_back(sy.factor * q.objectives[1]);
  }
  const Range rx = padded(xs), ry = padded(ys);
  const double w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  const auto X = [&](double v) { return kLeft + w * (v - rx.low) / (rx.high - rx.low); };
  const auto Y = [&](double v) { return kTop + h * (1.0 - (v - ry.low) / (ry.high - ry.low)); };

  svg << "<title>The front of the retune: " << info(p.objectives[0]).name << " against "
      << info(p.objectives[1]).name << " on the training grid</title>\n"
      << "<rect width=\"" << kWidth << "\" height=\"" << kHeight << "\" fill=\"white\"/>\n"
      << "<text x=\"" << kLeft << "\" y=\"24\" font-size=\"14\">The front (" << p.front.size()
      << (p.front.size() == 1 ? " point" : " points") << ") on the training grid, each objective minimised</text>\n";
  // Axes, ticks and grid lines.
  svg << "<g stroke=\"#333\" fill=\"none\"><rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << w
      << "\" height=\"" << h << "\"/></g>\n<g fill=\"#333\">\n";
  const double step_x = tick_step(rx), step_y = tick_step(ry);
  for (double t = std::ceil(rx.low / step_x) * step_x; t <= rx.high; t += step_x) {
    svg << "<line x1=\"" << px(X(t)) << "\" y1=\"" << kTop << "\" x2=\"" << px(X(t)) << "\" y2=\"" << kTop + h
        << "\" stroke=\"#ddd\"/><text x=\"" << px(X(t)) << "\" y=\"" << kTop + h + 16
        << "\" text-anchor=\"middle\">" << fmt(std::fabs(t) < 1e-12 * step_x ? 0.0 : t, "%g") << "</text>\n";
  }
  for (double t = std::ceil(ry.low / step_y) * step_y; t <= ry.high; t += step_y) {
    svg << "<line x1=\"" << kLeft << "\" y1=\"" << px(Y(t)) << "\" x2=\"" << kLeft + w << "\" y2=\"" << px(Y(t))
        << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 6 << "\" y=\"" << px(Y(t) + 4)
        << "\" text-anchor=\"end\">" << fmt(std::fabs(t) < 1e-12 * step_y ? 0.0 : t, "%g") << "</text>\n";
  }
  svg << "<text x=\"" << kLeft + w / 2 << "\" y=\"" << kTop + h + 38 << "\" text-anchor=\"middle\">" << sx.label
      << "</text>\n<text transform=\"translate(20 " << kTop + h / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
      << sy.label << "</text>\n</g>\n";
  // The front, joined in the order of the first objective, then its points.
  svg << "<polyline class=\"front-line\" fill=\"none\" stroke=\"#4a7ebb\" stroke-width=\"1\" points=\"";
  for (std::size_t i = 1; i < xs.size(); ++i) svg << (i > 1 ? " " : "") << px(X(xs[i])) << ',' << px(Y(ys[i]));
  svg << "\"/>\n";
  for (std::size_t i = 0; i < p.front.size(); ++i) {
    const bool knee = p.knee_index && *p.knee_index == p.front[i].index;
    const double cx = X(xs[i + 1]), cy = Y(ys[i + 1]);
    svg << "<circle class=\"front\" cx=\"" << px(cx) << "\" cy=\"" << px(cy)
        << "\" r=\"4\" fill=\"#4a7ebb\"><title>evaluation " << p.front[i].index + 1 << ": " << fmt(xs[i + 1], "%.4g")
        << ", " << fmt(ys[i + 1], "%.4g") << "</title></circle>\n";
    if (knee) {
      svg << "<circle class=\"knee\" cx=\"" << px(cx) << "\" cy=\"" << px(cy)
          << "\" r=\"9\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\"><title>the knee</title></circle>\n";
    }
  }
  svg << "<rect class=\"paper\" x=\"" << px(X(xs[0]) - 5) << "\" y=\"" << px(Y(ys[0]) - 5)
      << "\" width=\"10\" height=\"10\" fill=\"#222\"><title>the paper's coefficients: " << fmt(xs[0], "%.4g") << ", "
      << fmt(ys[0], "%.4g") << "</title></rect>\n";
  // The legend, in a row below the plot, where it hides no point.
  const double ly = kHeight - 18;
  svg << "<g font-size=\"11\">\n"
      << "<circle cx=\"" << kLeft << "\" cy=\"" << ly << "\" r=\"4\" fill=\"#4a7ebb\"/><text x=\"" << kLeft + 10
      << "\" y=\"" << ly + 4 << "\">front point (training, feasible)</text>\n"
      << "<circle cx=\"" << kLeft + 215 << "\" cy=\"" << ly << "\" r=\"7\" fill=\"none\" stroke=\"#d62728\" "
      << "stroke-width=\"2\"/><text x=\"" << kLeft + 227 << "\" y=\"" << ly + 4
      << "\">the knee (the study's fitted)</text>\n"
      << "<rect x=\"" << kLeft + 410 << "\" y=\"" << ly - 5 << "\" width=\"10\" height=\"10\" fill=\"#222\"/><text x=\""
      << kLeft + 425 << "\" y=\"" << ly + 4 << "\">the paper's coefficients</text>\n</g>\n";
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace floatarm::study
