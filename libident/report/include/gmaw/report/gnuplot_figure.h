#pragma once
// Figures for the reports, drawn by gnuplot (Debian gnuplot-nox) as SVG:
// real axes, units and legends from a well-kept plotting tool rather than
// a plotting library of our own.
//
// A Figure is one or more panels stacked vertically (the paper's figure 35
// stacks E_W, I_W and U_arc over a shared time axis). The data go to
// gnuplot inline as datablocks, so rendering touches no file but the
// script, and the same figure gives the same SVG bytes.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gmaw {

struct FigureSeries {
  std::string title;  // legend entry ("" for none)
  std::vector<double> x;
  std::vector<double> y;
  // gnuplot style: "lines", "points", "linespoints", "impulses", "steps",
  // "boxes"; with options, e.g. "lines lw 2 dt 2" or "points pt 7 ps 0.6".
  std::string style = "lines lw 1.5";
};

struct FigurePanel {
  std::string title;
  std::string x_label;  // with unit: "time (ms)"
  std::string y_label;
  std::vector<FigureSeries> series;
  std::optional<std::pair<double, double>> x_range;
  std::optional<std::pair<double, double>> y_range;
  bool equal_axes = false;  // 1:1 aspect (root locus, z-plane)
  bool log_x = false;
  bool log_y = false;
  // Further gnuplot commands for this panel, e.g. a shaded region:
  //   "set object 1 rect from -1e9,-1e9 to -2.4e4,1e9 fc rgb '#2e7d32' fs transparent solid 0.12 noborder"
  std::vector<std::string> commands;
};

struct Figure {
  std::vector<FigurePanel> panels;
  int width_px = 900;
  int panel_height_px = 330;
};

// The gnuplot script for a figure (terminal svg, datablocks, plots).
std::string GnuplotScript(const Figure& figure);

// Runs gnuplot on the figure's script and returns the SVG. Throws
// std::runtime_error with gnuplot's message if gnuplot is missing or fails.
std::string RenderSvg(const Figure& figure);

// At most about `max_points` points of (x, y) that keep each bucket's
// minimum and maximum, so a 100 000-sample trace keeps its peaks when drawn.
void DecimateMinMax(const std::vector<double>& x, const std::vector<double>& y,
                    std::size_t max_points, std::vector<double>* x_out,
                    std::vector<double>* y_out);

}  // namespace gmaw
