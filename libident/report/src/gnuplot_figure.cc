#include "gmaw/report/gnuplot_figure.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"

namespace gmaw {
namespace {

std::string Number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(),
                                    value, std::chars_format::general, 9);
  return std::string(buffer.data(), result.ptr);
}

// gnuplot string literal in single quotes (a quote doubles).
std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') quoted += "''";
    else if (c == '\n') quoted += ' ';
    else quoted += c;
  }
  return quoted + "'";
}

std::string RangeText(const std::pair<double, double>& range) {
  return "[" + Number(range.first) + ":" + Number(range.second) + "]";
}

}  // namespace

std::string GnuplotScript(const Figure& figure) {
  const std::size_t panels = std::max<std::size_t>(figure.panels.size(), 1);
  std::string script;
  script += "set terminal svg size " + std::to_string(figure.width_px) + "," +
            std::to_string(figure.panel_height_px * static_cast<int>(panels)) +
            " enhanced font 'sans,12' background rgb 'white'\n";
  script += "set encoding utf8\nset grid lc rgb '#dddddd'\nset key top right opaque box lc rgb '#cccccc'\n";
  script += "set linetype 1 lc rgb '#1565c0'\nset linetype 2 lc rgb '#c62828'\n"
            "set linetype 3 lc rgb '#2e7d32'\nset linetype 4 lc rgb '#ef6c00'\n"
            "set linetype 5 lc rgb '#6a1b9a'\nset linetype 6 lc rgb '#00838f'\n";
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const FigurePanel& panel = figure.panels[p];
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const FigureSeries& series = panel.series[s];
      if (series.x.size() != series.y.size()) {
        throw std::invalid_argument("figure series '" + series.title + "': " +
                                    std::to_string(series.x.size()) + " x values but " +
                                    std::to_string(series.y.size()) + " y values");
      }
      script += "$d" + std::to_string(p) + "_" + std::to_string(s) + " << EOD\n";
      for (std::size_t k = 0; k < series.x.size(); ++k) {
        script += Number(series.x[k]) + " " + Number(series.y[k]) + "\n";
      }
      script += "EOD\n";
    }
  }
  if (figure.panels.size() > 1) {
    script += "set multiplot layout " + std::to_string(panels) + ",1\n";
  }
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const FigurePanel& panel = figure.panels[p];
    script += "reset\n" "set grid lc rgb '#dddddd'\nset key top right opaque box lc rgb '#cccccc'\n";
    script += "set title " + Quote(panel.title) + "\n";
    script += "set xlabel " + Quote(panel.x_label) + "\n";
    script += "set ylabel " + Quote(panel.y_label) + "\n";
    script += panel.x_range ? "set xrange " + RangeText(*panel.x_range) + "\n"
                            : "set autoscale x\n";
    script += panel.y_range ? "set yrange " + RangeText(*panel.y_range) + "\n"
                            : "set autoscale y\n";
    if (panel.equal_axes) script += "set size ratio -1\n";
    if (panel.log_x) script += "set logscale x\n";
    if (panel.log_y) script += "set logscale y\n";
    for (const std::string& command : panel.commands) script += command + "\n";
    if (panel.series.empty()) {
      script += "set key off\nplot NaN notitle\n";
      continue;
    }
    script += "plot ";
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const FigureSeries& series = panel.series[s];
      if (s > 0) script += ", \\\n     ";
      script += "$d" + std::to_string(p) + "_" + std::to_string(s) +
                " using 1:2 with " + series.style + " " +
                (series.title.empty() ? std::string("notitle")
                                      : "title " + Quote(series.title));
    }
    script += "\n";
  }
  if (figure.panels.size() > 1) script += "unset multiplot\n";
  return script;
}

std::string RenderSvg(const Figure& figure) {
  namespace fs = std::filesystem;
  const std::string script = GnuplotScript(figure);
  std::string base = (fs::temp_directory_path() / "gmaw-figure-XXXXXX").string();
  const int fd = ::mkstemp(base.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for gnuplot");
  ::close(fd);
  const std::string script_path = base;
  const std::string svg_path = base + ".svg";
  const std::string error_path = base + ".err";
  WriteFileAtomically(script_path, script);
  const std::string command = "gnuplot '" + script_path + "' > '" + svg_path +
                              "' 2> '" + error_path + "'";
  const int status = std::system(command.c_str());
  std::string svg, errors;
  try {
    svg = ReadFile(svg_path);
    errors = ReadFile(error_path);
  } catch (...) {
  }
  std::remove(script_path.c_str());
  std::remove(svg_path.c_str());
  std::remove(error_path.c_str());
  if (status != 0 || svg.find("<svg") == std::string::npos) {
    throw std::runtime_error(
        "gnuplot failed (is gnuplot-nox installed?): " +
        (errors.empty() ? std::string("exit status ") + std::to_string(status)
                        : errors.substr(0, 2000)));
  }
  return svg;
}

void DecimateMinMax(const std::vector<double>& x, const std::vector<double>& y,
                    std::size_t max_points, std::vector<double>* x_out,
                    std::vector<double>* y_out) {
  x_out->clear();
  y_out->clear();
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= max_points || max_points < 4) {
    x_out->assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    y_out->assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    return;
  }
  const std::size_t buckets = max_points / 2;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * n / buckets;
    const std::size_t end = (b + 1) * n / buckets;
    std::size_t lo = begin, hi = begin;
    for (std::size_t k = begin; k < end; ++k) {
      if (y[k] < y[lo]) lo = k;
      if (y[k] > y[hi]) hi = k;
    }
    const std::size_t first = std::min(lo, hi), second = std::max(lo, hi);
    x_out->push_back(x[first]);
    y_out->push_back(y[first]);
    if (second != first) {
      x_out->push_back(x[second]);
      y_out->push_back(y[second]);
    }
  }
}

}  // namespace gmaw
