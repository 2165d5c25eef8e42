// A line plot written as a self-contained SVG file: curves, dashed reference levels and a
// legend, with axes ticked at round numbers. Used where emdem itself must leave a figure
// (emdem sweep) without depending on a plotting package.
#pragma once
#include <string>
#include <vector>

namespace emdem {

struct PlotCurve {
  std::string label;
  std::vector<double> x, y;  // points with a non-finite coordinate are skipped
};

// A horizontal dashed line at y, drawn in the colour of curve `curve` (or grey when -1).
struct PlotLevel {
  std::string label;
  double y = 0;
  int curve = -1;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotCurve> curves;
  std::vector<PlotLevel> levels;
};

std::string svg_line_plot(const LinePlot& plot);

// Tick positions at round numbers (1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace emdem
