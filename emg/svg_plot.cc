#include "emg/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mocap/file_output.h"

namespace cosim::emg {
namespace {

std::string Escape(const std::string& s) {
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

}  // namespace

std::string SvgLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("SvgLinePlot: series '" + s.label + "' has " +
                                  std::to_string(s.x.size()) + " x and " + std::to_string(s.y.size()) + " y values");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]); y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) { y0 -= 0.5; y1 += 0.5; }
  const double xs = NiceStep(x1 - x0, 8), ys = NiceStep(y1 - y0, 6);
  x0 = std::floor(x0 / xs) * xs; x1 = std::ceil(x1 / xs) * xs;
  y0 = std::floor(y0 / ys) * ys; y1 = std::ceil(y1 / ys) * ys;

  const double W = o.width_px, H = o.height_px;
  const double left = 80, right = 190, top = 40, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return top + (1 - (y - y0) / (y1 - y0)) * ph; };
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

  std::ostringstream s;
  s.precision(6);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">"
    << Escape(o.title) << "</text>\n";
  // Grid and ticks.
  for (double x = x0; x <= x1 + xs * 1e-6; x += xs) {
    s << "<line x1=\"" << px(x) << "\" y1=\"" << top << "\" x2=\"" << px(x) << "\" y2=\"" << top + ph
      << "\" stroke=\"#e0e0e0\"/>\n";
    s << "<text x=\"" << px(x) << "\" y=\"" << top + ph + 18 << "\" text-anchor=\"middle\">" << Fmt(x, xs) << "</text>\n";
  }
  for (double y = y0; y <= y1 + ys * 1e-6; y += ys) {
    s << "<line x1=\"" << left << "\" y1=\"" << py(y) << "\" x2=\"" << left + pw << "\" y2=\"" << py(y)
      << "\" stroke=\"#e0e0e0\"/>\n";
    s << "<text x=\"" << left - 8 << "\" y=\"" << py(y) + 4 << "\" text-anchor=\"end\">" << Fmt(y, ys) << "</text>\n";
  }
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 15 << "\" text-anchor=\"middle\">"
    << Escape(o.x_label) << "</text>\n";
  s << "<text transform=\"translate(20," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << Escape(o.y_label) << "</text>\n";
  // Series.
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& sr = series[k];
    const char* colour = kColours[k % 10];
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
    s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\" points=\"";
    for (size_t i : keep)
      if (std::isfinite(sr.x[i]) && std::isfinite(sr.y[i])) s << px(sr.x[i]) << "," << py(sr.y[i]) << " ";
    s << "\"/>\n";
    const double ly = top + 10 + 20 * static_cast<double>(k);
    s << "<line x1=\"" << left + pw + 15 << "\" y1=\"" << ly << "\" x2=\"" << left + pw + 40 << "\" y2=\"" << ly
      << "\" stroke=\"" << colour << "\" stroke-width=\"3\"/>\n";
    s << "<text x=\"" << left + pw + 46 << "\" y=\"" << ly + 4 << "\">" << Escape(sr.label) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

void WriteSvgLinePlot(const std::string& path, const std::vector<PlotSeries>& series,
                      const PlotOptions& options) {
  const std::string text = SvgLinePlot(series, options);
  mocap::WriteFileAtomically(path, "SVG", [&](std::ostream& out) { out << text; });
}

}  // namespace cosim::emg
