// Minimal line plots as standalone SVG (no dependency): axes with ticks ("nice" 1-2-5
// steps), axis labels with units, a title and a legend; one colour per series. Filled bands
// (e.g. a percentile range over time), shaded horizontal corridors (e.g. a reference range)
// and several panels in one SVG (SvgPanels).
//
// Legibility: every text element stays inside the canvas. The legend goes into a right
// margin sized from its labels' estimated widths (EstimateTextWidth) when that margin takes
// at most 30 % of the width, else into rows below the plot; labels, the title and the axis
// labels that still do not fit are shortened with an ellipsis (the full text is then the
// element's <title>, shown as a tooltip).
#pragma once

#include <string>
#include <vector>

namespace cosim::emg {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string colour = "";  // CSS colour; empty: the palette's next colour
  bool dashed = false;
};

// A filled area between lo(x) and hi(x) (same lengths as x; non-finite points are skipped).
struct PlotBand {
  std::string label;
  std::vector<double> x, lo, hi;
  std::string colour = "";  // empty: the palette's next colour
  double opacity = 0.25;
};

// A shaded horizontal strip y_lo <= y <= y_hi over the whole x range.
struct PlotCorridor {
  std::string label;
  double y_lo = 0, y_hi = 0;
  std::string colour = "#2ca02c";
  double opacity = 0.12;
};

struct PlotOptions {
  std::string title;
  std::string x_label = "time [s]";
  std::string y_label;
  int width_px = 900;
  int height_px = 480;
  int max_points_per_series = 4000;  // longer series are decimated (min/max per bucket kept)
  std::vector<PlotBand> bands;          // drawn below the series
  std::vector<PlotCorridor> corridors;  // drawn below the bands; included in the y range
  // Fixed axis ranges (both ends finite to take effect; else from the data).
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool fixed_x = false, fixed_y = false;
};

// SVG document text. Non-finite points are skipped. Throws std::invalid_argument if a series'
// x and y lengths differ (or a band's x, lo and hi).
std::string SvgLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& options);
void WriteSvgLinePlot(const std::string& path, const std::vector<PlotSeries>& series,
                      const PlotOptions& options);

// Several plots in one SVG, `columns` per row, each panel options.width_px x height_px,
// under an optional overall title.
struct PlotPanel {
  std::vector<PlotSeries> series;
  PlotOptions options;
};
std::string SvgPanels(const std::vector<PlotPanel>& panels, int columns, const std::string& title = "");

// Estimated rendered width [px] of `text` in a sans-serif font of `font_size` px: a
// conservative per-character estimate (DejaVu Sans, Debian's default sans-serif, is among
// the widest). Used for the layout; the report's browser test measures the real widths.
double EstimateTextWidth(const std::string& text, double font_size);

// Text escaped for XML/HTML content and attribute values (< > & ").
std::string XmlEscape(const std::string& s);

}  // namespace cosim::emg
