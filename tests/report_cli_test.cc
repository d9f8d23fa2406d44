// `cosim trial report` end to end, opened in headless Chromium.
//
// What is real and what is not: the excitation (excitation.sto) and the joint angles
// (ik.mot) come from a real `cosim trial run --dry-run` of the box-lift trial (real
// markers and EMG, under a second). No FE trial on the shoulder model fits into a test
// (30-60 s per step and its positioning does not finish yet), so the FE outputs
// (summary.txt, muscles.csv, fiber_stretch.csv, lines_of_action.csv and the PVD series)
// are synthetic, written by report/report_test_util.h in the runner's formats with
// closed-form values.
//
// Chromium (Debian's `chromium`, installed by scripts/setup.sh) renders the page: the
// screenshot must be a PNG of the window's size that is not blank, and a script run in the
// page after loading reports that every <img> loaded, that no SVG text reaches outside its
// plot panel or its SVG (measured as rendered, not estimated), and that the end marker is
// there. Without
// chromium the browser tests are skipped with a message.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "fem/io/vtk_codec.h"
#include "report/report_test_util.h"
#include "tests/cli_test_util.h"

namespace {

namespace fs = std::filesystem;
using cosim::test::ScratchDir;
using cosim::test::Shell;
using cosim::test::Slurp;

const std::string kExe = COSIM_EXE;
const std::string kSrc = COSIM_SOURCE_DIR;

std::string Chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(p)) return p;
  return "";
}

// A decoded 8-bit RGB or RGBA PNG (what Chromium writes); empty on any format error.
struct Png {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> pixels;  // channels per pixel, rows top down
};
uint32_t Be32(const std::string& s, size_t i) {
  return (uint32_t(uint8_t(s[i])) << 24) | (uint32_t(uint8_t(s[i + 1])) << 16) | (uint32_t(uint8_t(s[i + 2])) << 8) |
         uint32_t(uint8_t(s[i + 3]));
}
Png DecodePng(const std::string& f) {
  Png p;
  if (f.size() < 8 || f.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) return {};
  std::string idat;
  for (size_t i = 8; i + 8 <= f.size();) {
    const uint32_t len = Be32(f, i);
    const std::string type = f.substr(i + 4, 4);
    if (i + 12 + len > f.size()) return {};
    const std::string data = f.substr(i + 8, len);
    if (type == "IHDR") {
      p.width = static_cast<int>(Be32(data, 0));
      p.height = static_cast<int>(Be32(data, 4));
      if (data[8] != 8 || data[12] != 0) return {};  // 8 bits, not interlaced
      p.channels = data[9] == 2 ? 3 : data[9] == 6 ? 4 : 0;
      if (!p.channels) return {};
    } else if (type == "IDAT") {
      idat += data;
    }
    i += 12 + len;
  }
  const size_t stride = static_cast<size_t>(p.width) * p.channels;
  std::string raw;
  if (!cosim::fem::io::ZlibDecompress(idat, p.height * (stride + 1), &raw)) return {};
  p.pixels.assign(static_cast<size_t>(p.height) * stride, 0);
  const int bpp = p.channels;
  for (int y = 0; y < p.height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* in = reinterpret_cast<const unsigned char*>(raw.data()) + y * (stride + 1) + 1;
    unsigned char* out = p.pixels.data() + y * stride;
    const unsigned char* prev = y ? out - stride : nullptr;
    for (size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<size_t>(bpp) ? out[x - bpp] : 0, b = prev ? prev[x] : 0,
                c = (prev && x >= static_cast<size_t>(bpp)) ? prev[x - bpp] : 0;
      int v = in[x];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: {
          const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
          v += (pa <= pb && pa <= pc) ? a : pb <= pc ? b : c;
          break;
        }
        default: return {};
      }
      out[x] = static_cast<unsigned char>(v & 0xFF);
    }
  }
  return p;
}

// Renders `html` in headless Chromium; checks the screenshot and the in-page measurements.
// `images`: the number of <img> the page must have (all loaded).
void CheckInChromium(const ScratchDir& d, const std::string& html, int images) {
  const std::string chromium = Chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): no browser check";
  // Chromium keeps its profile, crash-report settings and caches in the scratch folder too.
  const std::string env = "HOME=" + (d / "chrome") + " XDG_CONFIG_HOME=" + (d / "chrome/config") +
                          " XDG_CACHE_HOME=" + (d / "chrome/cache") + " ";
  const std::string flags = " --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run "
                            "--disable-breakpad --disable-crash-reporter --user-data-dir=" + (d / "chrome/profile") +
                            " --window-size=1400,3000 ";
  const std::string shot = d / "shot.png";
  ASSERT_EQ(Shell(env + "timeout 180 " + chromium + flags + "--screenshot=" + shot + " file://" + html + " > " +
                  (d / "chromium.log") + " 2>&1"),
            0)
      << Slurp(d / "chromium.log");
  const Png png = DecodePng(Slurp(shot));
  ASSERT_EQ(png.width, 1400) << "not a PNG of the window's size: " << shot;
  ASSERT_EQ(png.height, 3000);
  size_t ink = 0;
  for (size_t i = 0; i < png.pixels.size(); i += png.channels)
    if (png.pixels[i] < 200 || png.pixels[i + 1] < 200 || png.pixels[i + 2] < 200) ++ink;
  const double fraction = static_cast<double>(ink) / (static_cast<size_t>(png.width) * png.height);
  EXPECT_GT(fraction, 0.02) << "the screenshot is (nearly) blank: " << fraction;

  // The same page with a measuring script, beside it (so that the PNGs resolve).
  std::string page = Slurp(html);
  const std::string script = R"(<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var broken = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); }).length;
  var over = [], texts = 0, svgs = document.querySelectorAll('svg');
  function inside(b, r) { return b.left >= r.left - 1 && b.right <= r.right + 1 && b.top >= r.top - 1 && b.bottom <= r.bottom + 1; }
  svgs.forEach(function (svg) {
    var r = svg.getBoundingClientRect();
    svg.querySelectorAll('text').forEach(function (t) {
      ++texts;
      var panel = t.closest('g.panel');
      var box = panel ? panel.querySelector('rect').getBoundingClientRect() : r;
      if (!inside(t.getBoundingClientRect(), box) || !inside(t.getBoundingClientRect(), r)) over.push(t.textContent);
    });
  });
  var pre = document.createElement('pre');
  pre.id = 'cosim-check';
  pre.textContent = 'images=' + imgs.length + ' broken=' + broken + ' svgs=' + svgs.length + ' texts=' + texts +
      ' overflow=' + over.length + ' end=' + (document.getElementById('report-end') ? 1 : 0) + ' [' + over.join('|') + ']';
  document.body.appendChild(pre);
});
</script>
)";
  const size_t body = page.rfind("</body>");
  ASSERT_NE(body, std::string::npos);
  page.insert(body, script);
  const std::string check = (fs::path(html).parent_path() / "check.html").string();
  std::ofstream(check) << page;
  ASSERT_EQ(Shell(env + "timeout 180 " + chromium + flags + "--virtual-time-budget=10000 --dump-dom file://" + check + " > " +
                  (d / "dom.html") + " 2> " + (d / "chromium_dom.log")),
            0)
      << Slurp(d / "chromium_dom.log");
  fs::remove(check);
  const std::string dom = Slurp(d / "dom.html");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex(R"(images=(\d+) broken=(\d+) svgs=(\d+) texts=(\d+) overflow=(\d+) end=(\d) \[([^\]]*)\])")))
      << "the measuring script did not run: " << dom.substr(0, 500);
  EXPECT_EQ(std::stoi(m[1]), images);
  EXPECT_EQ(m[2].str(), "0") << "broken images";
  EXPECT_GE(std::stoi(m[3]), 2);
  EXPECT_GT(std::stoi(m[4]), 20);
  EXPECT_EQ(m[5].str(), "0") << "texts outside their SVG: " << m[7];
  EXPECT_EQ(m[6].str(), "1") << "the page did not load to its end";
}

std::string DryRun(const ScratchDir& d, const std::string& out) {
  const std::string cmd = kExe + " trial run " + kSrc + "/examples/box_lift/box_lift.xml --out " + out +
                          " --dry-run --quiet > " + (d / "dry.log") + " 2>&1";
  EXPECT_EQ(Shell(cmd), 0) << Slurp(d / "dry.log");
  return out;
}

TEST(ReportCli, DryRunOfTheBoxLiftGetsItsEmgAndJointAnglePage) {
  const ScratchDir d;
  const std::string run = DryRun(d, d / "dry");
  ASSERT_EQ(Shell(kExe + " trial report " + run + " > " + (d / "out.txt") + " 2>&1"), 0) << Slurp(d / "out.txt");
  const std::string html = Slurp(run + "/report/report.html");
  EXPECT_NE(html.find("class=\"status info\">Dry run"), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-emg\""), std::string::npos);
  EXPECT_NE(html.find("id=\"plot-joints\""), std::string::npos);
  // The box lift's four muscles, and the Wu model's glenohumeral coordinates.
  for (const char* s : {">deltoid</text>", ">supraspinatus</text>", ">infraspinatus</text>", ">subscapularis</text>",
                        ">shoulder_ele</text>"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  EXPECT_EQ(html.find("id=\"snapshots\""), std::string::npos);
  CheckInChromium(d, run + "/report/report.html", 0);
}

TEST(ReportCli, FeRunAgainstItsPassiveTwinRendersWithSnapshots) {
  const ScratchDir d;
  const std::string active = DryRun(d, d / "active");
  fs::copy(active, d / "passive", fs::copy_options::recursive);
  cosim::report::test::SyntheticTrial c;
  c.name = "box_lift";
  c.write_sto = false;  // keep the dry run's real excitation.sto and ik.mot
  cosim::report::test::WriteSyntheticTrial(active, c);
  c.line_offset = 0.3;
  c.stretch_offset = 0.001;
  c.displacement_offset = 0.25;
  c.stress_offset = 0.0005;
  cosim::report::test::WriteSyntheticTrial(d / "passive", c);
  const std::string out = d / "page/index.html";
  ASSERT_EQ(Shell(kExe + " trial report " + active + " --compare " + (d / "passive") + " --out " + out + " > " +
                  (d / "out.txt") + " 2>&1"),
            0)
      << Slurp(d / "out.txt");
  EXPECT_NE(Slurp(d / "out.txt").find("wrote " + out + " (4 snapshots)"), std::string::npos) << Slurp(d / "out.txt");
  const std::string html = Slurp(out);
  for (const char* id : {"plot-emg", "plot-joints", "plot-mtu-stretch", "plot-fibre-stretch", "plot-forces",
                         "plot-moments", "plot-compare-lines", "plot-compare-stretch", "summary-table", "snapshots"})
    EXPECT_NE(html.find("id=\"" + std::string(id) + "\""), std::string::npos) << id;
  for (int k = 1; k <= 4; ++k) EXPECT_TRUE(fs::exists(d / ("page/snapshot_" + std::to_string(k) + ".png"))) << k;
  // The summary table shows the summary's numbers as written.
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"steps", "8"}, {"cut-backs", "3"}, {"Newton iterations", "41"}, {"wall [s]", "12.53"},
           {"assembly [s]", "4.106"}, {"solves [s]", "1.208"}})
    EXPECT_NE(html.find("<tr data-key=\"" + key + "\"><th>" + key + "</th><td>" + value + "</td></tr>"),
              std::string::npos)
        << key;
  // The passive twin's lines are 0.3 mm away everywhere.
  EXPECT_NE(html.find("<td>9</td><td>0.3</td><td>0.3</td>"), std::string::npos);
  // Its surface 0.25 mm away, the same fibre stretch, passive stress 0.5 kPa and von Mises 1 kPa
  // off, in both regions, over the 5 field outputs (steps 0, 2, 4, 6, 8).
  EXPECT_NE(html.find("Over the 5 field outputs"), std::string::npos);
  for (const char* r : {"supraspinatus_belly", "supraspinatus_tendon"})
    EXPECT_NE(html.find("<tr data-region=\"" + std::string(r) + "\"><td>" + r + "</td><td>0.25</td><td>0</td><td>0.5</td><td>1</td></tr>"),
              std::string::npos)
        << r << "\n" << html.substr(html.find("compare-fields"), 800);
  CheckInChromium(d, out, 4);
}

TEST(ReportCli, AFailedRunGetsItsPageAndTheFailureComesFirst) {
  const ScratchDir d;
  const std::string run = DryRun(d, d / "run");
  cosim::report::test::SyntheticTrial c;
  c.name = "box_lift";
  c.status = "FAILED";
  c.steps = 3;
  c.write_sto = false;
  cosim::report::test::WriteSyntheticTrial(run, c);
  ASSERT_EQ(Shell(kExe + " trial report " + run + " > " + (d / "out.txt") + " 2>&1"), 0) << Slurp(d / "out.txt");
  const std::string html = Slurp(run + "/report/report.html");
  const size_t banner = html.find("class=\"status failed\">FAILED: " + c.reason);
  ASSERT_NE(banner, std::string::npos);
  EXPECT_LT(banner, html.find("<section"));
  CheckInChromium(d, run + "/report/report.html", 3);  // 3 outputs (steps 0, 2, 3): all shown
}

TEST(ReportCli, MissingFilesAndBadArgumentsFailNamingTheProblem) {
  const ScratchDir d;
  cosim::report::test::WriteSyntheticTrial(d / "run", {});
  fs::remove(d / "run/lines_of_action.csv");
  EXPECT_EQ(Shell(kExe + " trial report " + (d / "run") + " > " + (d / "out.txt") + " 2>&1"), 1);
  EXPECT_NE(Slurp(d / "out.txt").find(d / "run/lines_of_action.csv: missing"), std::string::npos) << Slurp(d / "out.txt");
  EXPECT_EQ(Shell(kExe + " trial report > " + (d / "out.txt") + " 2>&1"), 2);
  EXPECT_EQ(Shell(kExe + " trial report " + (d / "run") + " --bogus > " + (d / "out.txt") + " 2>&1"), 2);
  EXPECT_NE(Slurp(d / "out.txt").find("unexpected argument '--bogus'"), std::string::npos);
  EXPECT_EQ(Shell(kExe + " trial report --help > " + (d / "out.txt") + " 2>&1"), 0);
  EXPECT_NE(Slurp(d / "out.txt").find("cosim trial report DIR"), std::string::npos);
}

}  // namespace
