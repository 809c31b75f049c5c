#pragma once
/// @file
/// A small gnuplot driver: a figure of panels (stacked top to bottom, or
/// in a grid of `columns`) of line, point or box series is written as a data file (STEM.dat, one gnuplot index per series)
/// and a script (STEM.gp), and gnuplot (Debian package gnuplot-nox) renders
/// STEM.png. Every file is written atomically (the PNG is rendered into a
/// temporary name and renamed).

#include <string>
#include <vector>

namespace apverify::reports {

/// How a series is drawn.
enum class PlotStyle {
  kLines,   ///< a line through the points
  kPoints,  ///< a marker at each point
  kBoxes,   ///< a filled rectangle of half-widths box_dx, box_dy around each point
};

/// One series of a panel.
struct PlotSeries {
  std::string title;  ///< legend entry ("" for none)
  std::vector<double> x, y;
  std::string color{"#000000"};  ///< "#rrggbb"
  int dash{1};                   ///< gnuplot dashtype: 1 solid, 2 dashed, 3 dotted
  double width{1.5};             ///< line width
  PlotStyle style{PlotStyle::kLines};
  int point_type{7};             ///< gnuplot pointtype (7 filled circle, 5 filled square, 2 cross)
  double point_size{1.2};
  double box_dx{0}, box_dy{0};   ///< kBoxes: half-widths in the axis units
};

/// A filled axis-aligned rectangle behind a panel's lines (e.g. a zone).
struct PlotRect {
  double x0, y0, x1, y1;  ///< in the panel's axis units
  std::string color;      ///< "#rrggbb"
  double opacity{0.3};
  std::string label;      ///< text placed at the rectangle's centre ("" for none)
};

/// One panel (axes) of a figure.
struct PlotPanel {
  std::string title;  ///< above the panel ("" for none)
  std::string xlabel, ylabel;
  std::vector<PlotSeries> series;
  std::vector<PlotRect> rects;
  /// Axis ranges; min >= max means autoscale.
  double xmin{0}, xmax{0}, ymin{0}, ymax{0};
  std::string legend{"top right"};  ///< gnuplot key position
  bool equal_axes{false};           ///< one unit as long on both axes (a map)
  bool reverse_x{false};            ///< x grows to the left
};

/// A figure: panels stacked top to bottom, or row by row in a grid.
struct PlotFigure {
  std::string title;
  std::vector<PlotPanel> panels;
  int columns{1};                 ///< panels per row
  int width_px{900};
  int height_px_per_panel{330};   ///< per row
  /// Lines written into the data file as "# ..." comments (parameters,
  /// provenance), so a plot's numbers can be traced back.
  std::vector<std::string> header_comments;
};

/// True if a gnuplot executable is on the PATH.
bool GnuplotAvailable();

/// Writes DIR/STEM.dat and DIR/STEM.gp and runs gnuplot to make DIR/STEM.png.
/// @throws std::runtime_error if gnuplot is missing (naming the Debian
///         package to install), fails (with its exit status and the script's
///         path), or a file cannot be written.
void RenderPlot(const PlotFigure& figure, const std::string& dir, const std::string& stem);

}  // namespace apverify::reports
