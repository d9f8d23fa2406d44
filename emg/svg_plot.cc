#include "emg/svg_plot.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mocap/file_output.h"

namespace cosim::emg {
namespace {

std::string Escape(const std::string& s) { return XmlEscape(s); }

double NiceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

std::string Fmt(double v, double step) {
  std::ostringstream s;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  s.setf(std::ios::fixed);
  s.precision(decimals);
  s << (std::abs(v) < step * 1e-9 ? 0.0 : v);
  return s.str();
}

// UTF-8 code points of s (a continuation byte 10xxxxxx does not start one).
std::vector<std::string> CodePoints(const std::string& s) {
  std::vector<std::string> cps;
  for (char c : s) {
    if ((static_cast<unsigned char>(c) & 0xC0) == 0x80 && !cps.empty()) cps.back() += c;
    else cps.emplace_back(1, c);
  }
  return cps;
}

// `text` shortened with an ellipsis to fit `max_width` px.
std::string Fit(const std::string& text, double font_size, double max_width) {
  if (EstimateTextWidth(text, font_size) <= max_width) return text;
  const std::vector<std::string> cps = CodePoints(text);
  std::string out;
  for (size_t n = cps.size(); n-- > 0;) {
    out.clear();
    for (size_t i = 0; i < n; ++i) out += cps[i];
    out += "\xE2\x80\xA6";  // U+2026 ellipsis
    if (EstimateTextWidth(out, font_size) <= max_width) return out;
  }
  return "";
}

// A <text> element; when `shown` was shortened from `full`, the full text is its <title>.
std::string Text(double x, double y, const std::string& anchor, const std::string& shown, const std::string& full,
                 const std::string& extra = "") {
  std::ostringstream s;
  s.precision(6);
  s << "<text x=\"" << x << "\" y=\"" << y << "\"";
  if (!anchor.empty()) s << " text-anchor=\"" << anchor << "\"";
  s << extra << ">";
  if (shown != full) s << "<title>" << Escape(full) << "</title>";
  s << Escape(shown) << "</text>\n";
  return s.str();
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

// Unique clip-path ids: several plots may share one HTML page (one id namespace).
std::atomic<long> g_clip_id{0};

struct LegendEntry {
  enum Kind { kLine, kFill } kind;
  std::string label, colour;
  double opacity;
  bool dashed;
};

void Panel(std::ostream& s, const std::vector<PlotSeries>& series, const PlotOptions& o, double ox, double oy) {
  for (const auto& sr : series)
    if (sr.x.size() != sr.y.size())
      throw std::invalid_argument("SvgLinePlot: series '" + sr.label + "' has " + std::to_string(sr.x.size()) +
                                  " x and " + std::to_string(sr.y.size()) + " y values");
  for (const auto& b : o.bands)
    if (b.x.size() != b.lo.size() || b.x.size() != b.hi.size())
      throw std::invalid_argument("SvgLinePlot: band '" + b.label + "' has " + std::to_string(b.x.size()) + " x, " +
                                  std::to_string(b.lo.size()) + " lo and " + std::to_string(b.hi.size()) +
                                  " hi values");
  // Data ranges.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto take = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x); x1 = std::max(x1, x);
    y0 = std::min(y0, y); y1 = std::max(y1, y);
  };
  for (const auto& sr : series)
    for (size_t i = 0; i < sr.x.size(); ++i) take(sr.x[i], sr.y[i]);
  for (const auto& b : o.bands)
    for (size_t i = 0; i < b.x.size(); ++i)
      if (std::isfinite(b.lo[i]) && std::isfinite(b.hi[i])) take(b.x[i], b.lo[i]), take(b.x[i], b.hi[i]);
  if (!std::isfinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  for (const auto& c : o.corridors)
    if (std::isfinite(c.y_lo) && std::isfinite(c.y_hi)) {  // with a margin, so that its edges show
      const double m = 0.1 * std::abs(c.y_hi - c.y_lo);
      y0 = std::min(y0, std::min(c.y_lo, c.y_hi) - m);
      y1 = std::max(y1, std::max(c.y_lo, c.y_hi) + m);
    }
  const bool fx = o.fixed_x && std::isfinite(o.x_min) && std::isfinite(o.x_max) && o.x_max > o.x_min;
  const bool fy = o.fixed_y && std::isfinite(o.y_min) && std::isfinite(o.y_max) && o.y_max > o.y_min;
  if (fx) x0 = o.x_min, x1 = o.x_max;
  if (fy) y0 = o.y_min, y1 = o.y_max;
  // A range that is zero or only rounding noise (a constant difference) gets a unit span.
  auto flat = [](double a, double b) { return b - a <= 1e-9 * std::max({std::abs(a), std::abs(b), 1e-300}); };
  if (flat(x0, x1)) { x0 -= 0.5; x1 += 0.5; }
  if (flat(y0, y1)) {
    const double h = std::abs(y0) > 0 ? 0.5 * std::abs(y0) : 0.5;
    y0 -= h; y1 += h;
  }
  const double xs = NiceStep(x1 - x0, 8), ys = NiceStep(y1 - y0, 6);
  if (!fx) { x0 = std::floor(x0 / xs) * xs; x1 = std::ceil(x1 / xs) * xs; }
  if (!fy) { y0 = std::floor(y0 / ys) * ys; y1 = std::ceil(y1 / ys) * ys; }
  std::vector<double> xt, yt;
  for (double x = std::ceil(x0 / xs - 1e-9) * xs; x <= x1 + xs * 1e-6; x += xs) xt.push_back(x);
  for (double y = std::ceil(y0 / ys - 1e-9) * ys; y <= y1 + ys * 1e-6; y += ys) yt.push_back(y);

  // Legend entries: corridors, bands, series.
  std::vector<LegendEntry> legend;
  for (const auto& c : o.corridors)
    if (!c.label.empty()) legend.push_back({LegendEntry::kFill, c.label, c.colour, std::min(1.0, 2 * c.opacity), false});
  for (size_t k = 0; k < o.bands.size(); ++k)
    if (!o.bands[k].label.empty())
      legend.push_back({LegendEntry::kFill, o.bands[k].label,
                        o.bands[k].colour.empty() ? kColours[k % 10] : o.bands[k].colour,
                        std::min(1.0, 2 * o.bands[k].opacity), false});
  for (size_t k = 0; k < series.size(); ++k)
    if (!series[k].label.empty())
      legend.push_back({LegendEntry::kLine, series[k].label,
                        series[k].colour.empty() ? kColours[k % 10] : series[k].colour, 1.0, series[k].dashed});

  // Margins from the text sizes.
  constexpr double kFont = 13, kTitleFont = 16, kSwatch = 30, kGap = 6, kRow = 18;
  const double W = o.width_px, H = o.height_px;
  double tick_w = 0;
  for (double y : yt) tick_w = std::max(tick_w, EstimateTextWidth(Fmt(y, ys), kFont));
  const double left = 34 + tick_w + 8;
  const double last_tick_half = xt.empty() ? 0 : EstimateTextWidth(Fmt(xt.back(), xs), kFont) / 2;
  double legend_w = 0;
  for (const auto& e : legend) legend_w = std::max(legend_w, kSwatch + kGap + EstimateTextWidth(e.label, kFont) + 10);
  const bool legend_right = !legend.empty() && legend_w <= 0.3 * W;
  double right = std::max(20.0, last_tick_half + 8);
  double bottom = 60;
  int legend_cols = 1, legend_rows = 0;
  double col_w = legend_w;
  if (legend_right) {
    right = std::max(right, legend_w + 14);
  } else if (!legend.empty()) {
    const double avail = W - 20;
    col_w = std::min(legend_w, avail);
    legend_cols = std::max(1, static_cast<int>(std::floor(avail / col_w)));
    legend_rows = static_cast<int>((legend.size() + legend_cols - 1) / legend_cols);
    bottom += kRow * legend_rows + 6;
  }
  const double top = o.title.empty() ? 16 : 40;
  const double pw = std::max(10.0, W - left - right), ph = std::max(10.0, H - top - bottom);
  const double L = ox + left, T = oy + top;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return T + (1 - (y - y0) / (y1 - y0)) * ph; };

  // One group per panel, its first element the panel's rectangle (its text stays inside it).
  s << "<g class=\"panel\">\n<rect x=\"" << ox << "\" y=\"" << oy << "\" width=\"" << W << "\" height=\"" << H
    << "\" fill=\"white\"/>\n";
  if (!o.title.empty())
    s << Text(ox + W / 2, oy + 24, "middle", Fit(o.title, kTitleFont, W - 16), o.title, " font-size=\"16\"");
  // Grid and ticks.
  for (double x : xt) {
    s << "<line x1=\"" << px(x) << "\" y1=\"" << T << "\" x2=\"" << px(x) << "\" y2=\"" << T + ph
      << "\" stroke=\"#e0e0e0\"/>\n";
    s << Text(px(x), T + ph + 18, "middle", Fmt(x, xs), Fmt(x, xs));
  }
  for (double y : yt) {
    s << "<line x1=\"" << L << "\" y1=\"" << py(y) << "\" x2=\"" << L + pw << "\" y2=\"" << py(y)
      << "\" stroke=\"#e0e0e0\"/>\n";
    s << Text(L - 8, py(y) + 4, "end", Fmt(y, ys), Fmt(y, ys));
  }
  const double xc = L + pw / 2;  // the x label is centred under the plot area
  s << Text(xc, T + ph + 40, "middle", Fit(o.x_label, kFont, 2 * std::min(xc - ox, ox + W - xc) - 8), o.x_label);
  {
    const std::string yl = Fit(o.y_label, kFont, ph + top / 2);
    s << "<text transform=\"translate(" << ox + 18 << "," << T + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">";
    if (yl != o.y_label) s << "<title>" << Escape(o.y_label) << "</title>";
    s << Escape(yl) << "</text>\n";
  }
  // Data, clipped to the plot area.
  const long clip = g_clip_id++;
  s << "<clipPath id=\"cosim-clip-" << clip << "\"><rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << pw
    << "\" height=\"" << ph << "\"/></clipPath>\n<g clip-path=\"url(#cosim-clip-" << clip << ")\">\n";
  for (const auto& c : o.corridors) {
    if (!std::isfinite(c.y_lo) || !std::isfinite(c.y_hi)) continue;
    const double a = py(std::max(c.y_lo, c.y_hi)), b = py(std::min(c.y_lo, c.y_hi));
    s << "<rect x=\"" << L << "\" y=\"" << a << "\" width=\"" << pw << "\" height=\"" << b - a << "\" fill=\""
      << c.colour << "\" fill-opacity=\"" << c.opacity << "\"/>\n";
  }
  for (size_t k = 0; k < o.bands.size(); ++k) {
    const PlotBand& b = o.bands[k];
    const std::string colour = b.colour.empty() ? kColours[k % 10] : b.colour;
    // One polygon per run of finite points: hi forwards, lo backwards.
    size_t i = 0;
    while (i < b.x.size()) {
      auto ok = [&](size_t j) { return std::isfinite(b.x[j]) && std::isfinite(b.lo[j]) && std::isfinite(b.hi[j]); };
      while (i < b.x.size() && !ok(i)) ++i;
      size_t e = i;
      while (e < b.x.size() && ok(e)) ++e;
      if (e > i) {
        s << "<polygon fill=\"" << colour << "\" fill-opacity=\"" << b.opacity << "\" stroke=\"none\" points=\"";
        for (size_t j = i; j < e; ++j) s << px(b.x[j]) << "," << py(b.hi[j]) << " ";
        for (size_t j = e; j-- > i;) s << px(b.x[j]) << "," << py(b.lo[j]) << " ";
        s << "\"/>\n";
      }
      i = e;
    }
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& sr = series[k];
    const std::string colour = sr.colour.empty() ? kColours[k % 10] : sr.colour;
    const size_t n = sr.x.size();
    const size_t max_pts = static_cast<size_t>(std::max(2, o.max_points_per_series));
    std::vector<size_t> keep;
    if (n <= max_pts) {
      for (size_t i = 0; i < n; ++i) keep.push_back(i);
    } else {  // min and max of each bucket, in time order
      const size_t buckets = max_pts / 2;
      for (size_t b = 0; b < buckets; ++b) {
        const size_t a = b * n / buckets, e = (b + 1) * n / buckets;
        size_t lo = a, hi = a;
        for (size_t i = a; i < e; ++i) {
          if (sr.y[i] < sr.y[lo]) lo = i;
          if (sr.y[i] > sr.y[hi]) hi = i;
        }
        keep.push_back(std::min(lo, hi));
        if (hi != lo) keep.push_back(std::max(lo, hi));
      }
    }
    s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\""
      << (sr.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
    for (size_t i : keep)
      if (std::isfinite(sr.x[i]) && std::isfinite(sr.y[i])) s << px(sr.x[i]) << "," << py(sr.y[i]) << " ";
    s << "\"/>\n";
  }
  s << "</g>\n";
  s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Legend.
  for (size_t k = 0; k < legend.size(); ++k) {
    const LegendEntry& e = legend[k];
    double lx, ly, text_max;
    if (legend_right) {
      lx = L + pw + 12;
      ly = T + 10 + kRow * static_cast<double>(k);
      text_max = ox + W - 4 - (lx + kSwatch + kGap);
    } else {
      const int r = static_cast<int>(k) / legend_cols, c = static_cast<int>(k) % legend_cols;
      lx = ox + 10 + c * col_w;
      ly = T + ph + 58 + kRow * r;
      text_max = col_w - kSwatch - kGap - 8;
    }
    if (e.kind == LegendEntry::kLine)
      s << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + kSwatch - 4 << "\" y2=\"" << ly
        << "\" stroke=\"" << e.colour << "\" stroke-width=\"3\"" << (e.dashed ? " stroke-dasharray=\"6,3\"" : "")
        << "/>\n";
    else
      s << "<rect x=\"" << lx << "\" y=\"" << ly - 6 << "\" width=\"" << kSwatch - 4 << "\" height=\"12\" fill=\""
        << e.colour << "\" fill-opacity=\"" << e.opacity << "\"/>\n";
    s << Text(lx + kSwatch + kGap, ly + 4, "", Fit(e.label, kFont, text_max), e.label);
  }
  s << "</g>\n";
}

std::string Header(double W, double H) {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  return s.str();
}

}  // namespace

double EstimateTextWidth(const std::string& text, double font_size) {
  double em = 0;
  for (const std::string& cp : CodePoints(text)) {
    if (cp.size() > 1) {
      em += 0.85;  // non-ASCII: wide letters, symbols
      continue;
    }
    const char c = cp[0];
    if (std::string_view(" il.,:;'|!j").find(c) != std::string_view::npos) em += 0.34;
    else if (std::string_view("tfr()[]{}-/\\\"`").find(c) != std::string_view::npos) em += 0.44;
    else if (std::string_view("mwMW%@").find(c) != std::string_view::npos) em += 1.0;
    else if (c >= 'A' && c <= 'Z') em += 0.78;
    else em += 0.66;  // lower case, digits, + = _ ...
  }
  return em * font_size;
}

std::string SvgLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  std::ostringstream s;
  s.precision(6);
  const double W = o.width_px, H = o.height_px;
  s << Header(W, H);
  Panel(s, series, o, 0, 0);
  s << "</svg>\n";
  return s.str();
}

std::string SvgPanels(const std::vector<PlotPanel>& panels, int columns, const std::string& title) {
  columns = std::max(1, columns);
  double pw = 0, ph = 0;
  for (const auto& p : panels) {
    pw = std::max(pw, static_cast<double>(p.options.width_px));
    ph = std::max(ph, static_cast<double>(p.options.height_px));
  }
  const int cols = std::min<int>(columns, std::max<size_t>(1, panels.size()));
  const int rows = static_cast<int>((panels.size() + cols - 1) / cols);
  const double head = title.empty() ? 0 : 34;
  const double W = std::max(1.0, cols * pw), H = std::max(1.0, head + rows * ph);
  std::ostringstream s;
  s.precision(6);
  s << Header(W, H);
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!title.empty()) s << Text(W / 2, 24, "middle", Fit(title, 17, W - 16), title, " font-size=\"17\" font-weight=\"bold\"");
  for (size_t k = 0; k < panels.size(); ++k)
    Panel(s, panels[k].series, panels[k].options, (k % cols) * pw, head + static_cast<double>(k / cols) * ph);
  s << "</svg>\n";
  return s.str();
}

void WriteSvgLinePlot(const std::string& path, const std::vector<PlotSeries>& series,
                      const PlotOptions& options) {
  const std::string text = SvgLinePlot(series, options);
  mocap::WriteFileAtomically(path, "SVG", [&](std::ostream& out) { out << text; });
}

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace cosim::emg
