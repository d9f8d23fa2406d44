// The plots' text stays inside the canvas (legend, title, axis labels, ticks), with the
// widths estimated as the layout does; bands, corridors, fixed ranges and panels. The
// report's browser test (tests/report_cli_test.cc) measures the real rendered widths.
#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "emg/svg_plot.h"

namespace cosim::emg {
namespace {

std::string Unescape(std::string s) {
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  }
  return s;
}

struct TextBox {
  double left, right, top, bottom;
  std::string text;
};

// Every <text> element's estimated box: x from the anchor and the estimated width, y from
// the baseline (ascent 0.8 em, descent 0.25 em); rotated y labels (translate + rotate(-90))
// extend along y instead.
std::vector<TextBox> TextBoxes(const std::string& svg) {
  std::vector<TextBox> out;
  static const std::regex kText(R"re(<text ([^>]*)>(?:<title>[^<]*</title>)?([^<]*)</text>)re");
  static const std::regex kX(R"re(\bx="([^"]*)")re"), kY(R"re(\by="([^"]*)")re"),
      kAnchor(R"re(text-anchor="([a-z]*)")re"), kSize(R"re(font-size="([0-9.]*)")re"),
      kRot(R"re(translate\(([^,]*),([^)]*)\) rotate\(-90\))re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), kText); it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1], text = Unescape((*it)[2]);
    std::smatch m;
    const double size = std::regex_search(attrs, m, kSize) ? std::stod(m[1]) : 13.0;
    const std::string anchor = std::regex_search(attrs, m, kAnchor) ? m[1].str() : "start";
    const double w = EstimateTextWidth(text, size) * (attrs.find("bold") != std::string::npos ? 1.1 : 1.0);
    auto span = [&](double at) {
      return anchor == "middle" ? std::pair{at - w / 2, at + w / 2}
                                : anchor == "end" ? std::pair{at - w, at} : std::pair{at, at + w};
    };
    TextBox b;
    b.text = text;
    if (std::regex_search(attrs, m, kRot)) {
      const double x = std::stod(m[1]), y = std::stod(m[2]);
      const auto [a, c] = span(-y);  // rotated: text runs upwards
      b.top = -c, b.bottom = -a, b.left = x - 0.8 * size, b.right = x + 0.25 * size;
    } else {
      std::smatch mx, my;
      EXPECT_TRUE(std::regex_search(attrs, mx, kX) && std::regex_search(attrs, my, kY)) << attrs;
      const double x = std::stod(mx[1]), y = std::stod(my[1]);
      std::tie(b.left, b.right) = span(x);
      b.top = y - 0.8 * size, b.bottom = y + 0.25 * size;
    }
    out.push_back(b);
  }
  return out;
}

// Each panel's text inside the panel's rectangle (the first element of its <g class="panel">).
void ExpectTextInsideEachPanel(const std::string& svg, const std::string& what) {
  static const std::regex kPanel(R"re(<g class="panel">\n<rect x="([0-9.]+)" y="([0-9.]+)" width="([0-9.]+)" height="([0-9.]+)")re");
  int panels = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), kPanel); it != std::sregex_iterator(); ++it, ++panels) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]), w = std::stod((*it)[3]), h = std::stod((*it)[4]);
    const size_t from = it->position(0);
    size_t to = svg.find("<g class=\"panel\">", from + 1);  // panels follow one another
    if (to == std::string::npos) to = svg.find("</svg>", from);
    for (const TextBox& b : TextBoxes(svg.substr(from, to - from))) {
      EXPECT_GE(b.left, x) << what << " panel " << panels << ": '" << b.text << "'";
      EXPECT_LE(b.right, x + w) << what << " panel " << panels << ": '" << b.text << "'";
      EXPECT_GE(b.top, y) << what << " panel " << panels << ": '" << b.text << "'";
      EXPECT_LE(b.bottom, y + h) << what << " panel " << panels << ": '" << b.text << "'";
    }
  }
  EXPECT_GT(panels, 0) << what;
}

void ExpectAllTextInside(const std::string& svg, const std::string& what) {
  ExpectTextInsideEachPanel(svg, what);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"re(viewBox="0 0 ([0-9.]+) ([0-9.]+)")re"))) << what;
  const double W = std::stod(m[1]), H = std::stod(m[2]);
  const std::vector<TextBox> boxes = TextBoxes(svg);
  EXPECT_GT(boxes.size(), 5u) << what;
  for (const TextBox& b : boxes) {
    EXPECT_GE(b.left, 0) << what << ": '" << b.text << "'";
    EXPECT_LE(b.right, W) << what << ": '" << b.text << "'";
    EXPECT_GE(b.top, 0) << what << ": '" << b.text << "'";
    EXPECT_LE(b.bottom, H) << what << ": '" << b.text << "'";
  }
}

// The force-length plot's series, as experiments/force_length.cc labels them: the legend
// used to be cut off at the right edge.
std::vector<PlotSeries> ForceLengthLike() {
  return {{"cosim active / F_iso (FE, Ogden classic)", {0.6, 1.0, 1.4}, {0.2, 1.0, 0.4}},
          {"cosim passive / F_iso (up to 2.5 shown, all in CSV)", {0.6, 1.0, 1.4}, {0, 0.1, 2.4}},
          {"CEINMS Hill active", {0.6, 1.0, 1.4}, {0.3, 1.0, 0.5}},
          {"CEINMS Hill passive", {0.6, 1.0, 1.4}, {0, 0, 1.2}}};
}

TEST(SvgPlotLayout, LongLegendLabelsStayInsideTheCanvas) {
  PlotOptions o;
  o.title = "Force-length relation of the spindle, active and passive";
  o.x_label = "stretch L/L0 [-]";
  o.y_label = "force / F_iso (active force at L0) [-]";
  const std::string svg = SvgLinePlot(ForceLengthLike(), o);
  ExpectAllTextInside(svg, "force-length");
  // Every label is there in full (nothing had to be shortened at 900 px).
  for (const PlotSeries& s : ForceLengthLike())
    EXPECT_NE(svg.find(">" + s.label + "</text>"), std::string::npos) << s.label;
}

TEST(SvgPlotLayout, ShortLabelsGoToTheRightAndLongOnesBelowInRows) {
  PlotOptions o;
  const std::string right = SvgLinePlot({{"a", {0, 1}, {0, 1}}, {"b", {0, 1}, {1, 0}}}, o);
  const std::string below = SvgLinePlot(ForceLengthLike(), o);
  auto legend_x = [](const std::string& svg, const std::string& label) {
    std::smatch m;
    std::regex_search(svg, m, std::regex("<text x=\"([0-9.]+)\" y=\"([0-9.]+)\">" + label + "</text>"));
    return m.empty() ? std::pair{-1.0, -1.0} : std::pair{std::stod(m[1]), std::stod(m[2])};
  };
  EXPECT_GT(legend_x(right, "a").first, 800);  // right margin
  EXPECT_LT(legend_x(below, "CEINMS Hill active").first, 800);
  EXPECT_GT(legend_x(below, "CEINMS Hill active").second, 400);  // below the plot (height 480)
  ExpectAllTextInside(right, "short labels");
  ExpectAllTextInside(below, "long labels");
}

TEST(SvgPlotLayout, LabelsTooLongForTheCanvasAreShortenedWithTheFullTextAsTitle) {
  PlotOptions o;
  o.width_px = 320;
  o.height_px = 240;
  o.title = "A title far too long for a plot of three hundred and twenty pixels";
  o.y_label = "a y label that is much longer than the plot is high [units]";
  o.x_label = "an x label that is much longer than the plot is wide [units]";
  const std::string full = "a legend label longer than the whole canvas is wide, by a lot";
  const std::string svg = SvgLinePlot({{full, {0, 1}, {0, 1}}}, o);
  ExpectAllTextInside(svg, "narrow");
  EXPECT_NE(svg.find("<title>" + full + "</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>" + o.title + "</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>" + o.y_label + "</title>"), std::string::npos);
  EXPECT_NE(svg.find("\xE2\x80\xA6"), std::string::npos);  // the ellipsis
}

TEST(SvgPlotLayout, WideTickLabelsWidenTheLeftMargin) {
  PlotOptions o;
  o.y_label = "moment [N mm]";
  const std::string svg = SvgLinePlot({{"M", {0, 1, 2}, {-123456.5, 0, 987654.25}}}, o);
  ExpectAllTextInside(svg, "wide ticks");
}

TEST(SvgPlotBands, BandsCorridorsAndFixedRanges) {
  PlotOptions o;
  o.bands.push_back({"5-95 %", {0, 1, 2, 3}, {0.9, 0.95, std::nan(""), 0.9}, {1.1, 1.2, 1.3, 1.1}, "#123456", 0.3});
  o.corridors.push_back({"study 0.7-1.6", 0.7, 1.6});
  const std::string svg = SvgLinePlot({{"median", {0, 1, 2, 3}, {1, 1.1, 1.2, 1}}}, o);
  // The NaN splits the band into two polygons (points 0-1 and point 3).
  size_t polygons = 0;
  for (size_t p = svg.find("<polygon"); p != std::string::npos; p = svg.find("<polygon", p + 1)) ++polygons;
  EXPECT_EQ(polygons, 2u);
  EXPECT_NE(svg.find("fill=\"#123456\" fill-opacity=\"0.3\""), std::string::npos);
  EXPECT_NE(svg.find(">study 0.7-1.6</text>"), std::string::npos);
  EXPECT_NE(svg.find(">5-95 %</text>"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // The corridor is inside the y range: a tick at 0.7 or below and at 1.6 or above.
  EXPECT_NE(svg.find(">0.6</text>"), std::string::npos);
  EXPECT_NE(svg.find(">1.6</text>"), std::string::npos);
  ExpectAllTextInside(svg, "bands");
  // Mismatched band lengths are an error naming the band.
  PlotOptions bad;
  bad.bands.push_back({"b", {0, 1}, {0}, {1, 2}});
  try {
    SvgLinePlot({}, bad);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("band 'b'"), std::string::npos) << e.what();
  }
  // Fixed ranges: the ticks are those of the range, data outside is clipped to the plot area.
  PlotOptions f;
  f.fixed_y = true;
  f.y_min = 0;
  f.y_max = 1;
  const std::string fs = SvgLinePlot({{"y", {0, 1}, {-5, 5}}}, f);
  EXPECT_NE(fs.find(">1.0</text>"), std::string::npos);
  EXPECT_EQ(fs.find(">5</text>"), std::string::npos);
  EXPECT_NE(fs.find("clip-path=\"url(#cosim-clip-"), std::string::npos);
}

TEST(SvgPlotBands, ConstantAndNoiseOnlyRangesGetAReadableSpan) {
  const std::string svg = SvgLinePlot({{"d", {0, 1, 2}, {0.002, 0.002 + 1e-17, 0.002 - 1e-17}}}, {});
  EXPECT_LT(svg.size(), 20000u);  // a few ticks, not one per rounding step
  EXPECT_TRUE(std::regex_search(svg, std::regex(">0\\.0020*</text>"))) << svg;
}

TEST(SvgPanels, PanelsTileTheCanvasAndKeepTheirTextInside) {
  std::vector<PlotPanel> panels;
  for (int k = 0; k < 5; ++k) {
    PlotPanel p;
    p.options.title = "panel " + std::to_string(k);
    p.options.width_px = 400;
    p.options.height_px = 250;
    p.options.y_label = "value [-]";
    p.series = {{"series with a label " + std::to_string(k), {0, 1, 2}, {0, 1.0 * k, 2}}};
    panels.push_back(p);
  }
  const std::string svg = SvgPanels(panels, 2, "five panels");
  EXPECT_NE(svg.find("viewBox=\"0 0 800 784\""), std::string::npos) << svg.substr(0, 200);  // 3 rows + title
  for (int k = 0; k < 5; ++k) EXPECT_NE(svg.find(">panel " + std::to_string(k) + "</text>"), std::string::npos);
  ExpectAllTextInside(svg, "panels");
  // Each panel's clip path is its own.
  std::set<std::string> ids;
  const std::regex id("clipPath id=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id); it != std::sregex_iterator(); ++it) ids.insert((*it)[1]);
  EXPECT_EQ(ids.size(), 5u);
}

TEST(SvgPlotLayout, TheEstimateIsConservativeForDejaVuSans) {
  // Measured in Chromium with DejaVu Sans 13 px (Debian's sans-serif): "abcdefghij0123456789"
  // is 150.6 px wide; the estimate must not be narrower.
  EXPECT_GE(EstimateTextWidth("abcdefghij0123456789", 13), 150.6);
  EXPECT_LE(EstimateTextWidth("abcdefghij0123456789", 13), 1.25 * 150.6);
  EXPECT_DOUBLE_EQ(EstimateTextWidth("", 13), 0);
  EXPECT_GT(EstimateTextWidth("WWW", 13), EstimateTextWidth("iii", 13));
}

}  // namespace
}  // namespace cosim::emg
