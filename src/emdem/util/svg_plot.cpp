#include "emdem/util/svg_plot.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace emdem {

namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                                "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
constexpr int kColourCount = sizeof(kColours) / sizeof(kColours[0]);

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string tick_text(double v) {
  if (v == 0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e-3 && a < 1e5) return fmt::format("{:g}", v);
  return fmt::format("{:.3g}", v);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::fabs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string svg_line_plot(const LinePlot& plot) {
  const double W = 720, H = 460, left = 80, right = 200, top = 40, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const PlotCurve& c : plot.curves)
    for (std::size_t k = 0; k < c.x.size() && k < c.y.size(); ++k) {
      if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k])) continue;
      x0 = std::min(x0, c.x[k]);
      x1 = std::max(x1, c.x[k]);
      y0 = std::min(y0, c.y[k]);
      y1 = std::max(y1, c.y[k]);
    }
  for (const PlotLevel& l : plot.levels) {
    y0 = std::min(y0, l.y);
    y1 = std::max(y1, l.y);
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  y0 = std::min(y0, 0.0);
  const std::vector<double> xt = nice_ticks(x0, x1), yt = nice_ticks(y0, y1 + 0.05 * (y1 - y0));
  x0 = std::min(x0, xt.front());
  x1 = std::max(x1, xt.back());
  y0 = std::min(y0, yt.front());
  y1 = std::max(y1, yt.back());
  auto X = [&](double v) { return left + (v - x0) / (x1 - x0) * pw; };
  auto Y = [&](double v) { return top + ph - (v - y0) / (y1 - y0) * ph; };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      W, H);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n", left + pw / 2,
                   escape(plot.title));
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", left, top,
                   pw, ph);
  for (double v : xt)
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"black\"/>"
                     "<text x=\"{0:.1f}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
                     X(v), top + ph, top + ph + 5, top + ph + 20, tick_text(v));
  for (double v : yt)
    s += fmt::format("<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>"
                     "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>\n",
                     left, Y(v), left + pw, left - 6, Y(v) + 4, tick_text(v));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + pw / 2, H - 15,
                   escape(plot.x_label));
  s += fmt::format("<text x=\"20\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 20 {0})\">{1}</text>\n",
                   top + ph / 2, escape(plot.y_label));
  int row = 0;
  auto legend = [&](const std::string& label, const char* colour, bool dashed) {
    const double ly = top + 10 + 18 * row++;
    s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"{}/>"
                     "<text x=\"{}\" y=\"{}\">{}</text>\n",
                     left + pw + 12, ly, left + pw + 40, ly, colour, dashed ? " stroke-dasharray=\"6 4\"" : "",
                     left + pw + 46, ly + 4, escape(label));
  };
  for (std::size_t i = 0; i < plot.curves.size(); ++i) {
    const PlotCurve& c = plot.curves[i];
    const char* colour = kColours[i % kColourCount];
    std::string pts;
    for (std::size_t k = 0; k < c.x.size() && k < c.y.size(); ++k)
      if (std::isfinite(c.x[k]) && std::isfinite(c.y[k])) pts += fmt::format("{:.1f},{:.1f} ", X(c.x[k]), Y(c.y[k]));
    s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"/>\n", colour, pts);
    legend(c.label, colour, false);
  }
  for (const PlotLevel& l : plot.levels) {
    const char* colour = l.curve >= 0 ? kColours[l.curve % kColourCount] : "#555";
    s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.5\" "
                     "stroke-dasharray=\"6 4\"/>\n",
                     left, Y(l.y), left + pw, Y(l.y), colour);
    legend(l.label, colour, true);
  }
  s += "</svg>\n";
  return s;
}

}  // namespace emdem
