#include "reports/plots.h"

#include "model/number_format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>

#include "reports/atomic_file.h"

namespace apverify::reports {
namespace {

// Single-quoted gnuplot string.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

// gnuplot reads NaN as a missing point.
std::string Num(double x) { return std::isfinite(x) ? model::FormatNumber(x) : "NaN"; }

// Single-quoted for /bin/sh.
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

}  // namespace

bool GnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

void RenderPlot(const PlotFigure& fig, const std::string& dir, const std::string& stem) {
  if (!GnuplotAvailable())
    throw std::runtime_error(
        "gnuplot not found on the PATH: the plots need it (Debian: apt-get install "
        "gnuplot-nox); nothing was plotted for " + dir + "/" + stem + ".png");
  const std::string dat = dir + "/" + stem + ".dat";
  const std::string gp = dir + "/" + stem + ".gp";
  const std::string png = dir + "/" + stem + ".png";

  // Data: one index (two blank lines apart) per series, in panel order.
  std::ostringstream d;
  d << "# " << fig.title << "\n";
  for (const std::string& c : fig.header_comments) d << "# " << c << "\n";
  int index = 0;
  std::vector<std::vector<int>> indices(fig.panels.size());
  for (size_t p = 0; p < fig.panels.size(); ++p) {
    for (const PlotSeries& s : fig.panels[p].series) {
      d << "\n\n# index " << index << ": " << s.title << "\n";
      const size_t n = std::min(s.x.size(), s.y.size());
      const bool boxes = s.style == PlotStyle::kBoxes;
      for (size_t k = 0; k < n; ++k) {
        d << Num(s.x[k]) << " " << Num(s.y[k]);
        if (boxes) d << " " << Num(s.box_dx) << " " << Num(s.box_dy);
        d << "\n";
      }
      if (n == 0) d << (boxes ? "NaN NaN NaN NaN\n" : "NaN NaN\n");
      indices[p].push_back(index++);
    }
  }
  WriteFileAtomically(dat, d.str());

  std::ostringstream g;
  g << "# Renders " << stem << ".png from " << stem << ".dat: gnuplot " << stem << ".gp\n";
  const int columns = std::max(1, fig.columns);
  const int rows = (static_cast<int>(fig.panels.size()) + columns - 1) / columns;
  g << "set terminal pngcairo size " << fig.width_px << "," << fig.height_px_per_panel * rows
    << " enhanced font 'DejaVu Sans,10'\n";
  g << "set output " << Quote("." + stem + ".png.tmp") << "\n";
  g << "set datafile missing 'NaN'\n";
  g << "set grid\n";
  g << "set multiplot layout " << rows << "," << columns << " title " << Quote(fig.title)
    << " noenhanced\n";
  for (size_t p = 0; p < fig.panels.size(); ++p) {
    const PlotPanel& panel = fig.panels[p];
    g << "unset object\nunset label\n";
    if (p > 0 && (fig.panels[p - 1].equal_axes || fig.panels[p - 1].reverse_x))
      g << "set size noratio\nset xrange [] noreverse\n";
    if (!panel.title.empty())
      g << "set title " << Quote(panel.title) << " noenhanced\n";
    else if (p > 0 && !fig.panels[p - 1].title.empty())
      g << "unset title\n";
    g << "set xlabel " << Quote(panel.xlabel) << " noenhanced\n";
    g << "set ylabel " << Quote(panel.ylabel) << " noenhanced\n";
    if (panel.xmin < panel.xmax)
      g << "set xrange [" << Num(panel.xmin) << ":" << Num(panel.xmax) << "]\n";
    else
      g << "set autoscale x\n";
    if (panel.ymin < panel.ymax)
      g << "set yrange [" << Num(panel.ymin) << ":" << Num(panel.ymax) << "]\n";
    else
      g << "set autoscale y\n";
    g << "set key " << panel.legend << " opaque noenhanced\n";
    if (panel.equal_axes) g << "set size ratio -1\n";
    if (panel.reverse_x) g << "set xrange [] reverse\n";
    int obj = 1;
    for (const PlotRect& r : panel.rects) {
      g << "set object " << obj++ << " rect from " << Num(r.x0) << "," << Num(r.y0) << " to "
        << Num(r.x1) << "," << Num(r.y1) << " behind fillcolor rgb " << Quote(r.color)
        << " fillstyle solid " << Num(r.opacity) << " noborder\n";
      if (!r.label.empty())
        g << "set label " << Quote(r.label) << " at " << Num(0.5 * (r.x0 + r.x1)) << ","
          << Num(0.5 * (r.y0 + r.y1)) << " center front noenhanced\n";
    }
    g << "plot ";
    for (size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& ser = panel.series[s];
      if (s > 0) g << ", \\\n     ";
      g << Quote(stem + ".dat") << " index " << indices[p][s];
      switch (ser.style) {
        case PlotStyle::kLines:
          g << " using 1:2 with lines lc rgb " << Quote(ser.color) << " dt " << ser.dash
            << " lw " << Num(ser.width);
          break;
        case PlotStyle::kPoints:
          g << " using 1:2 with points lc rgb " << Quote(ser.color) << " pt " << ser.point_type
            << " ps " << Num(ser.point_size) << " lw " << Num(ser.width);
          break;
        case PlotStyle::kBoxes:
          g << " using 1:2:3:4 with boxxyerror fs solid 1.0 noborder lc rgb "
            << Quote(ser.color);
          break;
      }
      g << " title " << Quote(ser.title);
    }
    if (panel.series.empty()) g << "NaN notitle";
    g << "\n";
  }
  g << "unset multiplot\nset output\n";
  WriteFileAtomically(gp, g.str());

  // Run from the folder so the script's relative data path resolves.
  const std::string cmd = "cd " + ShellQuote(dir) + " && gnuplot " + ShellQuote(stem + ".gp") +
                          " 2>" + ShellQuote("." + stem + ".gnuplot.log");
  const int rc = std::system(cmd.c_str());
  const std::string tmp_in_dir = dir + "/." + stem + ".png.tmp";
  if (rc != 0) {
    std::remove(tmp_in_dir.c_str());
    throw std::runtime_error("gnuplot failed (exit status " +
                             std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc) + ") on " +
                             gp + "; see " + dir + "/." + stem + ".gnuplot.log");
  }
  std::remove((dir + "/." + stem + ".gnuplot.log").c_str());
  if (std::rename(tmp_in_dir.c_str(), png.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp_in_dir + " to " + png);
}

}  // namespace apverify::reports
