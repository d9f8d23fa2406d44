#include "report/trial_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "coupling/trial_run.h"
#include "emg/svg_plot.h"
#include "fem/io/vtu_reader.h"
#include "meshing/render.h"

namespace cosim::report {
namespace fs = std::filesystem;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string Esc(const std::string& s) { return emg::XmlEscape(s); }

// Numbers in the page: 6 significant digits (the tests read them back).
std::string Num(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v == 0 ? 0.0 : v);
  return b;
}

bool SameTime(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// Per muscle, in order of first appearance: the muscles.csv columns over time.
struct MuscleSeries {
  std::string name;
  std::vector<double> t, activation, stretch, f[3], m[3], fnorm, mnorm;
};
std::vector<MuscleSeries> ByMuscle(const std::vector<MuscleRow>& rows) {
  std::vector<MuscleSeries> out;
  std::map<std::string, size_t> index;
  for (const MuscleRow& r : rows) {
    auto it = index.find(r.muscle);
    if (it == index.end()) {
      it = index.emplace(r.muscle, out.size()).first;
      out.push_back({});
      out.back().name = r.muscle;
    }
    MuscleSeries& s = out[it->second];
    s.t.push_back(r.time);
    s.activation.push_back(r.activation);
    s.stretch.push_back(r.mtu_stretch);
    for (int k = 0; k < 3; ++k) s.f[k].push_back(r.force(k)), s.m[k].push_back(r.moment(k));
    s.fnorm.push_back(r.force.norm());
    s.mnorm.push_back(r.moment.norm());
  }
  return out;
}

struct RegionSeries {
  std::string name;
  std::vector<double> t, min, p5, p50, p95, max;
};
std::vector<RegionSeries> ByRegion(const std::vector<FibreRow>& rows) {
  std::vector<RegionSeries> out;
  std::map<std::string, size_t> index;
  for (const FibreRow& r : rows) {
    auto it = index.find(r.region);
    if (it == index.end()) {
      it = index.emplace(r.region, out.size()).first;
      out.push_back({});
      out.back().name = r.region;
    }
    RegionSeries& s = out[it->second];
    s.t.push_back(r.time), s.min.push_back(r.min), s.p5.push_back(r.p5), s.p50.push_back(r.p50);
    s.p95.push_back(r.p95), s.max.push_back(r.max);
  }
  return out;
}

double Min(const std::vector<double>& v) {
  double m = std::numeric_limits<double>::infinity();
  for (double x : v)
    if (std::isfinite(x)) m = std::min(m, x);
  return std::isfinite(m) ? m : kNan;
}
double Max(const std::vector<double>& v) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, x);
  return std::isfinite(m) ? m : kNan;
}

emg::PlotOptions Options(const std::string& title, const std::string& y_label, int w, int h) {
  emg::PlotOptions o;
  o.title = title;
  o.y_label = y_label;
  o.width_px = w;
  o.height_px = h;
  return o;
}

// Polyline resampled to n points equally spaced in arc length.
std::vector<Eigen::Vector3d> Resample(const std::vector<Eigen::Vector3d>& p, size_t n) {
  if (p.size() == n || p.size() < 2 || n < 2) return p;
  std::vector<double> s(p.size(), 0);
  for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  std::vector<Eigen::Vector3d> out;
  size_t j = 0;
  for (size_t k = 0; k < n; ++k) {
    const double target = s.back() * static_cast<double>(k) / (n - 1);
    while (j + 2 < p.size() && s[j + 1] < target) ++j;
    const double len = s[j + 1] - s[j];
    const double u = len > 0 ? std::clamp((target - s[j]) / len, 0.0, 1.0) : 0.0;
    out.push_back(p[j] + u * (p[j + 1] - p[j]));
  }
  return out;
}

}  // namespace

// ------------------------------------------------------------------ key moments

std::vector<int> KeyMoments(const TrialOutput& o, std::vector<std::string>* labels) {
  const int n = static_cast<int>(o.frames.size());
  std::vector<std::pair<int, std::string>> picked;
  if (n == 0) {
    if (labels) labels->clear();
    return {};
  }
  std::set<int> used;
  auto nearest_unused = [&](double t) {
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (used.count(i)) continue;
      if (best < 0 || std::abs(o.frames[i].time - t) < std::abs(o.frames[best].time - t)) best = i;
    }
    return best;
  };
  auto pick = [&](int i, const std::string& label) {
    if (i < 0) return;
    used.insert(i);
    picked.emplace_back(i, label);
  };
  pick(0, "start: the first output");
  // Peak of the mean activation over the muscles.
  std::map<double, std::pair<double, int>> mean;  // time -> (sum, count)
  for (const MuscleRow& r : o.muscles) {
    auto& m = mean[r.time];
    m.first += r.activation;
    ++m.second;
  }
  double t_peak = kNan, a_peak = -1;
  for (const auto& [t, m] : mean)
    if (m.first / m.second > a_peak) a_peak = m.first / m.second, t_peak = t;
  const bool failed = o.summary.failed();
  const std::string end_label = failed ? "end: the last converged state" : "end: the last output";
  if (n >= 2) pick(n - 1, end_label);
  if (std::isfinite(t_peak))
    pick(nearest_unused(t_peak), "the output nearest to the peak activation (mean over the muscles " + Num(a_peak) +
                                     " at t = " + Num(t_peak) + " s)");
  pick(nearest_unused(0.5 * (o.frames.front().time + o.frames.back().time)), "middle of the computed span");
  std::sort(picked.begin(), picked.end());
  std::vector<int> idx;
  if (labels) labels->clear();
  for (const auto& [i, l] : picked) {
    idx.push_back(i);
    if (labels) labels->push_back(l);
  }
  return idx;
}

// ------------------------------------------------------------------ line differences

std::vector<LineDifference> CompareLines(const std::vector<LineOfAction>& a, const std::vector<LineOfAction>& b) {
  using Key = std::pair<std::string, int>;
  std::map<Key, std::vector<const LineOfAction*>> bb;
  for (const LineOfAction& l : b) bb[{l.muscle, l.bundle}].push_back(&l);
  std::vector<LineDifference> out;
  std::map<Key, size_t> index;
  std::map<Key, double> sum, count;
  for (const LineOfAction& la : a) {
    const Key k{la.muscle, la.bundle};
    const auto it = bb.find(k);
    if (it == bb.end()) continue;
    const LineOfAction* lb = nullptr;
    for (const LineOfAction* c : it->second)
      if (SameTime(c->time, la.time)) lb = c;
    if (lb == nullptr || la.points.empty() || lb->points.empty()) continue;
    auto ix = index.find(k);
    if (ix == index.end()) {
      ix = index.emplace(k, out.size()).first;
      out.push_back({});
      out.back().muscle = la.muscle;
      out.back().bundle = la.bundle;
    }
    LineDifference& d = out[ix->second];
    const size_t np = std::max(la.points.size(), lb->points.size());
    const std::vector<Eigen::Vector3d> pa = Resample(la.points, np), pb = Resample(lb->points, np);
    double mx = 0, s = 0;
    const size_t m = std::min(pa.size(), pb.size());
    for (size_t i = 0; i < m; ++i) {
      const double dist = (pa[i] - pb[i]).norm();
      mx = std::max(mx, dist);
      s += dist;
    }
    d.time.push_back(la.time);
    d.max_distance.push_back(mx);
    d.mean_distance.push_back(s / m);
    d.max = std::max(d.max, mx);
    sum[k] += s;
    count[k] += static_cast<double>(m);
  }
  for (LineDifference& d : out) {
    const Key k{d.muscle, d.bundle};
    d.mean = count[k] > 0 ? sum[k] / count[k] : kNan;
  }
  std::sort(out.begin(), out.end(), [&](const LineDifference& x, const LineDifference& y) {
    return std::tie(x.muscle, x.bundle) < std::tie(y.muscle, y.bundle);
  });
  return out;
}

// ------------------------------------------------------------------ the page

namespace {

class Page {
 public:
  void Section(const std::string& id, const std::string& title, const std::string& what) {
    if (open_) s_ << "</section>\n";
    s_ << "<section id=\"" << id << "\">\n<h2>" << Esc(title) << "</h2>\n";
    if (!what.empty()) s_ << "<p class=\"what\">" << Esc(what) << "</p>\n";
    open_ = true;
  }
  void Raw(const std::string& html) { s_ << html; }
  void Note(const std::string& text) { s_ << "<p class=\"note\">" << Esc(text) << "</p>\n"; }
  void Figure(const std::string& id, const std::string& svg) {
    s_ << "<figure class=\"plot\" id=\"" << id << "\">\n" << svg << "</figure>\n";
  }
  std::string Finish() {
    if (open_) s_ << "</section>\n";
    open_ = false;
    return s_.str();
  }

 private:
  std::ostringstream s_;
  bool open_ = false;
};

std::string Row(const std::string& key, const std::string& label, const std::string& value) {
  return "<tr data-key=\"" + Esc(key) + "\"><th>" + Esc(label) + "</th><td>" + Esc(value) + "</td></tr>\n";
}

// Time window of the FE outputs (for the excitation and IK plots), or none.
bool FeWindow(const TrialOutput& o, double* t0, double* t1) {
  if (o.muscles.empty()) return false;
  *t0 = std::numeric_limits<double>::infinity(), *t1 = -*t0;
  for (const MuscleRow& r : o.muscles) *t0 = std::min(*t0, r.time), *t1 = std::max(*t1, r.time);
  return true;
}

void Clip(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1, emg::PlotSeries* s) {
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) s->x.push_back(t[i]), s->y.push_back(y[i]);
}

void EmgSection(Page& p, const TrialOutput& o) {
  p.Section("emg", "Excitation and activation",
            "Per muscle: the processed EMG excitation u(t) (excitation.sto) and the activation a(t) the FE "
            "muscles received (CVODE, muscles.csv column activation), over the FE outputs' time span.");
  double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
  const bool window = FeWindow(o, &t0, &t1);
  if (window) {
    const double pad = 0.05 * std::max(t1 - t0, 1e-3);
    t0 -= pad, t1 += pad;
  }
  const std::vector<MuscleSeries> ms = ByMuscle(o.muscles);
  std::vector<std::string> names = o.excitation.labels;
  for (const MuscleSeries& m : ms)
    if (std::find(names.begin(), names.end(), m.name) == names.end()) names.push_back(m.name);
  std::vector<emg::PlotPanel> panels;
  for (const std::string& name : names) {
    emg::PlotPanel panel;
    panel.options = Options(name, "excitation, activation [-]", 640, 300);
    const int c = o.excitation.ColumnIndex(name);
    if (c >= 0) {
      emg::PlotSeries u{"excitation u", {}, {}, "#1f77b4"};
      std::vector<double> col(o.excitation.data.col(c).data(), o.excitation.data.col(c).data() + o.excitation.NumRows());
      Clip(o.excitation.time, col, t0, t1, &u);
      panel.series.push_back(u);
    }
    for (const MuscleSeries& m : ms)
      if (m.name == name) panel.series.push_back({"activation a", m.t, m.activation, "#d62728"});
    panels.push_back(panel);
  }
  if (panels.empty()) {
    p.Note("excitation.sto has no columns and muscles.csv no rows: nothing to plot.");
    return;
  }
  p.Figure("plot-emg", emg::SvgPanels(panels, 2));
}

void JointSection(Page& p, const TrialOutput& o) {
  p.Section("joints", "Joint angles",
            "Inverse kinematics (ik.mot): the shoulder coordinates (sterno- and acromioclavicular, glenohumeral: "
            "names with shoulder, sternoclavicular, acromioclavicular, SC_, AC_, GH_), then the other rotational "
            "coordinates that move; translations and coordinates that stay constant (locked) are left out.");
  const mocap::Table& ik = o.ik;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
  FeWindow(o, &t0, &t1);
  if (std::isfinite(t0)) {
    const double pad = 0.05 * std::max(t1 - t0, 1e-3);
    t0 -= pad, t1 += pad;
  }
  static const std::regex kShoulder("shoulder|sternoclavicular|acromioclavicular|^sc_|^ac_|^gh_|elv|clav|scap",
                                    std::regex::icase);
  static const std::regex kTranslation("_t[xyz]$|translation", std::regex::icase);
  std::vector<emg::PlotSeries> shoulder, other;
  std::vector<std::string> constant;
  const std::string unit = ik.in_degrees ? "deg" : "rad";
  for (int c = 0; c < ik.NumColumns(); ++c) {
    const std::string& l = ik.labels[c];
    if (std::regex_search(l, kTranslation)) continue;
    std::vector<double> col(ik.data.col(c).data(), ik.data.col(c).data() + ik.NumRows());
    emg::PlotSeries s{l, {}, {}, ""};
    Clip(ik.time, col, t0, t1, &s);
    if (s.y.empty() || Max(s.y) - Min(s.y) < 1e-9) {
      constant.push_back(l);
      continue;
    }
    (std::regex_search(l, kShoulder) ? shoulder : other).push_back(s);
  }
  std::vector<emg::PlotPanel> panels;
  auto add = [&](const std::vector<emg::PlotSeries>& v, const std::string& title) {
    for (size_t i = 0; i < v.size(); i += 9) {
      emg::PlotPanel pn;
      pn.options = Options(title + (v.size() > 9 ? " (" + std::to_string(i / 9 + 1) + ")" : ""),
                           "angle [" + unit + "]", 1280, 380);
      pn.series.assign(v.begin() + i, v.begin() + std::min(v.size(), i + 9));
      panels.push_back(pn);
    }
  };
  add(shoulder, "shoulder coordinates");
  add(other, "other coordinates");
  if (panels.empty()) p.Note("ik.mot: no rotational coordinate moves in the window.");
  else p.Figure("plot-joints", emg::SvgPanels(panels, 1));
  if (!constant.empty()) {
    std::string s;
    for (const std::string& c : constant) s += (s.empty() ? "" : ", ") + c;
    p.Note("Constant over the window (locked or not driven): " + s + ".");
  }
}

void StretchSection(Page& p, const std::vector<MuscleSeries>& ms) {
  p.Section("mtu-stretch", "MTU stretch",
            "Per muscle: the length of the MTU's centroid line over its reference length (muscles.csv "
            "column mtu_stretch). Shaded: the study's range over the propulsion cycle, 0.9-1.2.");
  std::vector<emg::PlotSeries> s;
  for (size_t k = 0; k < ms.size(); ++k) s.push_back({ms[k].name, ms[k].t, ms[k].stretch, kPalette[k % 10]});
  emg::PlotOptions o = Options("MTU stretch per muscle", "MTU stretch L/L_ref [-]", 1280, 420);
  o.corridors.push_back({"study range 0.9-1.2", 0.9, 1.2});
  p.Figure("plot-mtu-stretch", emg::SvgLinePlot(s, o));
}

void FibreSection(Page& p, const std::vector<RegionSeries>& rs) {
  p.Section("fibre-stretch", "Fibre stretch per region",
            "Per region (fiber_stretch.csv): the fibre stretch over its elements, min-max (light band), "
            "5-95 % (dark band) and the median (line). Shaded grey: the study's range, 0.7-1.6.");
  std::vector<emg::PlotPanel> panels;
  for (size_t k = 0; k < rs.size(); ++k) {
    const RegionSeries& r = rs[k];
    const char* c = kPalette[k % 10];
    emg::PlotPanel pn;
    pn.options = Options(r.name, "fibre stretch [-]", 640, 320);
    pn.options.corridors.push_back({"study 0.7-1.6", 0.7, 1.6, "#7f7f7f", 0.10});
    pn.options.bands.push_back({"min-max", r.t, r.min, r.max, c, 0.15});
    pn.options.bands.push_back({"5-95 %", r.t, r.p5, r.p95, c, 0.40});
    pn.series.push_back({"median", r.t, r.p50, c});
    panels.push_back(pn);
  }
  p.Figure("plot-fibre-stretch", emg::SvgPanels(panels, 2));
}

void ForceSection(Page& p, const std::vector<MuscleSeries>& ms) {
  p.Section("forces", "Insertion forces and glenohumeral moments",
            "Per muscle (muscles.csv): the force the MTU exerts on the humerus at its insertion [N] and its "
            "moment about the glenohumeral centre [N mm], components in the FE frame, and the magnitude.");
  std::vector<emg::PlotPanel> fp, mp;
  static const char* kAxis[] = {"x", "y", "z"};
  for (const MuscleSeries& m : ms) {
    emg::PlotPanel f, q;
    f.options = Options(m.name + ": force", "force on the humerus [N]", 640, 300);
    q.options = Options(m.name + ": moment", "moment about GH [N mm]", 640, 300);
    for (int k = 0; k < 3; ++k) {
      f.series.push_back({std::string("F") + kAxis[k], m.t, m.f[k], kPalette[k], true});
      q.series.push_back({std::string("M") + kAxis[k], m.t, m.m[k], kPalette[k], true});
    }
    f.series.push_back({"|F|", m.t, m.fnorm, "#000000"});
    q.series.push_back({"|M|", m.t, m.mnorm, "#000000"});
    fp.push_back(f);
    mp.push_back(q);
  }
  p.Figure("plot-forces", emg::SvgPanels(fp, 2));
  p.Figure("plot-moments", emg::SvgPanels(mp, 2));
}

void KeyNumbers(Page& p, const std::vector<MuscleSeries>& ms, const std::vector<RegionSeries>& rs) {
  p.Section("key-numbers", "Key numbers", "Extremes over the computed steps, from muscles.csv and fiber_stretch.csv.");
  std::ostringstream s;
  s << "<table id=\"key-muscles\"><tr><th>muscle</th><th>peak activation</th><th>at t [s]</th>"
       "<th>MTU stretch min</th><th>MTU stretch max</th><th>max |F| [N]</th><th>max |M| [N mm]</th></tr>\n";
  for (const MuscleSeries& m : ms) {
    size_t ip = 0;
    for (size_t i = 0; i < m.activation.size(); ++i)
      if (m.activation[i] > m.activation[ip]) ip = i;
    s << "<tr data-muscle=\"" << Esc(m.name) << "\"><th>" << Esc(m.name) << "</th><td>"
      << Num(m.activation.empty() ? kNan : m.activation[ip]) << "</td><td>" << Num(m.t.empty() ? kNan : m.t[ip])
      << "</td><td>" << Num(Min(m.stretch)) << "</td><td>" << Num(Max(m.stretch)) << "</td><td>" << Num(Max(m.fnorm))
      << "</td><td>" << Num(Max(m.mnorm)) << "</td></tr>\n";
  }
  s << "</table>\n<table id=\"key-regions\"><tr><th>region</th><th>fibre stretch min</th><th>lowest 5 %</th>"
       "<th>median from</th><th>median to</th><th>highest 95 %</th><th>max</th></tr>\n";
  for (const RegionSeries& r : rs)
    s << "<tr data-region=\"" << Esc(r.name) << "\"><th>" << Esc(r.name) << "</th><td>" << Num(Min(r.min))
      << "</td><td>" << Num(Min(r.p5)) << "</td><td>" << Num(Min(r.p50)) << "</td><td>" << Num(Max(r.p50))
      << "</td><td>" << Num(Max(r.p95)) << "</td><td>" << Num(Max(r.max)) << "</td></tr>\n";
  s << "</table>\n";
  p.Raw(s.str());
}

// Field differences at the output times both runs wrote fields (their VTU files, the same
// mesh): per region, the largest distance between the deformed positions of corresponding
// nodes on the model's outer surface (the region's envelope: an upper bound of the
// surface-to-surface distance, the study's MTU envelope difference), and the largest
// differences of the element fields fibre stretch, passive fibre stress and von Mises stress
// of the isotropic matrix.
struct RegionDifference {
  std::string region;
  int times = 0;
  double envelope = 0, stretch = 0, passive = 0, von_mises = 0;  // [mm], [-], [MPa], [MPa]
};

std::vector<RegionDifference> CompareFields(const TrialOutput& a, const TrialOutput& b, int* frames_compared) {
  std::vector<RegionDifference> out;
  *frames_compared = 0;
  if (a.pvd_path.empty() || b.pvd_path.empty()) return out;
  const fs::path da = fs::path(a.pvd_path).parent_path(), db = fs::path(b.pvd_path).parent_path();
  std::vector<char> on_surface;
  for (const PvdFrame& fa : a.frames) {
    const PvdFrame* fb = nullptr;
    for (const PvdFrame& c : b.frames)
      if (SameTime(c.time, fa.time)) fb = &c;
    if (!fb) continue;
    const std::string pa = (da / fa.mesh_file).string(), pb = (db / fb->mesh_file).string();
    std::error_code ec;
    if (!fs::exists(pa, ec) || !fs::exists(pb, ec)) continue;
    const fem::io::VtuData va = fem::io::ReadVtuData(pa), vb = fem::io::ReadVtuData(pb);
    const fem::Mesh& m = va.mesh;
    if (m.NumNodes() != vb.mesh.NumNodes() || m.NumElements() != vb.mesh.NumElements() ||
        m.region_names != vb.mesh.region_names)
      throw ReportError(pb + ": not the mesh of " + pa + " (the runs are of different models)");
    if (out.empty()) {
      for (const std::string& r : m.region_names) out.push_back({r});
      on_surface.assign(static_cast<size_t>(m.NumNodes()) * out.size(), 0);  // node x region
      for (const fem::Facet& f : fem::BoundaryFacets(m)) {
        if (f.element < 0) continue;
        const int r = m.element_region[f.element];
        for (int k = 0; k < f.num_nodes; ++k)
          if (f.nodes[k] >= 0) on_surface[static_cast<size_t>(f.nodes[k]) * out.size() + r] = 1;
      }
    }
    ++*frames_compared;
    const fem::io::Field *ua = va.PointField("displacement"), *ub = vb.PointField("displacement");
    if (ua && ub && ua->components == 3 && ub->components == 3)
      for (int n = 0; n < m.NumNodes(); ++n) {
        const double d = (Eigen::Vector3d(&ua->values[3 * n]) - Eigen::Vector3d(&ub->values[3 * n])).norm();
        for (size_t r = 0; r < out.size(); ++r)
          if (on_surface[static_cast<size_t>(n) * out.size() + r]) out[r].envelope = std::max(out[r].envelope, d);
      }
    auto cell = [&](const char* name, double RegionDifference::*member) {
      const fem::io::Field *fa_ = va.CellField(name), *fb_ = vb.CellField(name);
      if (!fa_ || !fb_ || fa_->components != 1 || fb_->components != 1) return;
      for (int e = 0; e < m.NumElements(); ++e) {
        RegionDifference& d = out[m.element_region[e]];
        d.*member = std::max(d.*member, std::abs(fa_->values[e] - fb_->values[e]));
      }
    };
    cell("fiber_stretch", &RegionDifference::stretch);
    cell("fiber_stress_passive", &RegionDifference::passive);
    cell("von_mises", &RegionDifference::von_mises);
    for (RegionDifference& d : out) ++d.times;
  }
  return out;
}

void CompareSection(Page& p, const TrialOutput& a, const TrialOutput& b) {
  const std::string na = fs::path(a.dir).filename().string(), nb = fs::path(b.dir).filename().string();
  p.Section("compare", "Differences to " + nb,
            "This run (" + na + ") against " + b.dir + " (e.g. active against passive) at the times both have: per "
            "muscle and bundle the distance between corresponding points of the two lines of action "
            "(lines_of_action.csv; bundle -1 is the whole MTU), and the difference in MTU stretch.");
  const std::vector<LineDifference> d = CompareLines(a.lines, b.lines);
  if (d.empty()) {
    p.Note("No line of action at a common time: nothing to compare.");
  } else {
    std::vector<emg::PlotPanel> panels;
    std::map<std::string, size_t> idx;
    for (const LineDifference& x : d) {
      auto it = idx.find(x.muscle);
      if (it == idx.end()) {
        it = idx.emplace(x.muscle, panels.size()).first;
        panels.push_back({});
        panels.back().options = Options(x.muscle + ": max distance per bundle", "distance [mm]", 640, 320);
      }
      emg::PlotPanel& pn = panels[it->second];
      const size_t k = pn.series.size();
      pn.series.push_back({x.bundle < 0 ? "whole MTU" : "bundle " + std::to_string(x.bundle), x.time, x.max_distance,
                           x.bundle < 0 ? "#000000" : kPalette[k % 10], false});
    }
    p.Figure("plot-compare-lines", emg::SvgPanels(panels, 2));
    std::ostringstream s;
    s << "<table id=\"compare-lines\"><tr><th>muscle</th><th>bundle</th><th>times compared</th>"
         "<th>max distance [mm]</th><th>mean distance [mm]</th></tr>\n";
    for (const LineDifference& x : d)
      s << "<tr data-muscle=\"" << Esc(x.muscle) << "\" data-bundle=\"" << x.bundle << "\"><td>" << Esc(x.muscle)
        << "</td><td>" << (x.bundle < 0 ? std::string("whole MTU") : std::to_string(x.bundle)) << "</td><td>"
        << x.time.size() << "</td><td>" << Num(x.max) << "</td><td>" << Num(x.mean) << "</td></tr>\n";
    s << "</table>\n";
    p.Raw(s.str());
  }
  const std::vector<MuscleSeries> ma = ByMuscle(a.muscles), mb = ByMuscle(b.muscles);
  std::vector<emg::PlotSeries> diff;
  std::ostringstream s;
  s << "<table id=\"compare-stretch\"><tr><th>muscle</th><th>times compared</th><th>max |stretch difference|</th></tr>\n";
  for (size_t k = 0; k < ma.size(); ++k) {
    for (const MuscleSeries& y : mb) {
      if (y.name != ma[k].name) continue;
      emg::PlotSeries sr{ma[k].name, {}, {}, kPalette[k % 10]};
      for (size_t i = 0; i < ma[k].t.size(); ++i)
        for (size_t j = 0; j < y.t.size(); ++j)
          if (SameTime(ma[k].t[i], y.t[j])) {
            sr.x.push_back(ma[k].t[i]);
            sr.y.push_back(ma[k].stretch[i] - y.stretch[j]);
            break;
          }
      double mx = 0;
      for (double v : sr.y) mx = std::max(mx, std::abs(v));
      s << "<tr data-muscle=\"" << Esc(sr.label) << "\"><td>" << Esc(sr.label) << "</td><td>" << sr.x.size()
        << "</td><td>" << Num(sr.x.empty() ? kNan : mx) << "</td></tr>\n";
      diff.push_back(sr);
    }
  }
  s << "</table>\n";
  emg::PlotOptions o = Options("MTU stretch: this run minus " + nb, "stretch difference [-]", 1280, 380);
  p.Figure("plot-compare-stretch", emg::SvgLinePlot(diff, o));
  p.Raw(s.str());
  int frames = 0;
  const std::vector<RegionDifference> rd = CompareFields(a, b, &frames);
  if (frames == 0) {
    p.Note("No field output (VTU) at a common time: no envelope or stress differences.");
    return;
  }
  std::ostringstream t;
  t << "<p>Over the " << frames << " field outputs (VTU) at common times, per region: the largest distance between "
       "corresponding nodes of the model's outer surface (the region's envelope; an upper bound of the "
       "surface-to-surface distance), and the largest element differences in fibre stretch, passive fibre "
       "stress and von Mises stress of the isotropic matrix (the study, propulsion: &lt; 0.3 mm, &lt; 3e-3, "
       "&lt; 1 kPa, &lt; 15 kPa).</p>\n"
    << "<table id=\"compare-fields\"><tr><th>region</th><th>max envelope distance [mm]</th>"
       "<th>max |fibre stretch difference|</th><th>max |passive fibre stress difference| [kPa]</th>"
       "<th>max |von Mises difference| [kPa]</th></tr>\n";
  for (const RegionDifference& d : rd)
    t << "<tr data-region=\"" << Esc(d.region) << "\"><td>" << Esc(d.region) << "</td><td>" << Num(d.envelope)
      << "</td><td>" << Num(d.stretch) << "</td><td>" << Num(1e3 * d.passive) << "</td><td>"
      << Num(1e3 * d.von_mises) << "</td></tr>\n";
  t << "</table>\n";
  p.Raw(t.str());
}

// The element field to colour the snapshots by, and its name.
std::vector<double> ElementField(const fem::io::VtuData& d, std::string* name) {
  for (const char* n : {"fiber_stretch", "activation"})
    if (const fem::io::Field* f = d.CellField(n); f && f->components == 1) {
      *name = n;
      return f->values;
    }
  *name = "";
  return std::vector<double>(d.mesh.NumElements(), kNan);
}

void SnapshotSection(Page& p, const TrialOutput& o, const ReportOptions& opt, const std::string& out_dir,
                     ReportResult* res) {
  p.Section("snapshots", "The model at four moments",
            "Like the study's Figure 2B: the deformed FE muscles (the VTU's displacement applied) coloured by "
            "fibre stretch, and the bones at their pose, seen from the front (anterior), the right (lateral) and "
            "behind (posterior). The moments: the first output (start of the cycle), the output nearest to the "
            "peak of the mean activation (the muscles loaded most), the output nearest to the middle of the "
            "computed span, and the last output (for a failed run the last converged state). All four share "
            "the scale, the framing and the colour range (the 1st to 99th percentile of their values).");
  std::vector<std::string> labels;
  const std::vector<int> idx = KeyMoments(o, &labels);
  if (idx.empty()) {
    p.Note(o.pvd_path.empty() ? "No PVD series in the folder: no snapshot." : "The PVD lists no output: no snapshot.");
    return;
  }
  Eigen::Matrix3d R_GF;
  R_GF << 0, -1, 0, 0, 0, 1, -1, 0, 0;  // the shipped shoulder model's frames.txt
  if (!opt.frames_path.empty()) R_GF = coupling::ReadRegistration(opt.frames_path).X_GF.linear();
  const fs::path pvd_dir = fs::path(o.pvd_path).parent_path();
  struct Shot {
    fem::io::VtuData data;
    Eigen::MatrixXd u;
    std::vector<double> values;
    std::string field;
    std::vector<fem::TriSurface> bones;
  };
  std::vector<Shot> shots;
  std::vector<double> all;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int i : idx) {
    const PvdFrame& f = o.frames[i];
    Shot s;
    const std::string mesh_path = (pvd_dir / f.mesh_file).string();
    std::error_code ec;  // a name that cannot be looked up (too long, ...) counts as missing
    if (!fs::exists(mesh_path, ec)) throw ReportError(mesh_path + ": missing (listed in " + o.pvd_path + ")");
    s.data = fem::io::ReadVtuData(mesh_path);
    const int nn = s.data.mesh.NumNodes();
    if (const fem::io::Field* d = s.data.PointField("displacement"); d && d->components == 3) {
      s.u.resize(nn, 3);
      for (int a = 0; a < nn; ++a)
        for (int k = 0; k < 3; ++k) s.u(a, k) = d->values[3 * a + k];
    } else {
      res->warnings.push_back(mesh_path + ": no displacement field: the snapshot shows the reference configuration");
    }
    s.values = ElementField(s.data, &s.field);
    for (double v : s.values)
      if (std::isfinite(v)) all.push_back(v);
    for (const auto& [name, file] : f.bones) {
      const std::string bp = (pvd_dir / file).string();
      if (!fs::exists(bp, ec)) throw ReportError(bp + ": missing (listed in " + o.pvd_path + ")");
      s.bones.push_back(ReadSurfaceVtu(bp));
      s.bones.back().name = name;
    }
    for (int a = 0; a < nn; ++a) {
      Eigen::Vector3d x = s.data.mesh.nodes[a];
      if (s.u.size()) x += s.u.row(a).transpose();
      lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    }
    for (const auto& b : s.bones)
      for (const auto& x : b.vertices) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    shots.push_back(std::move(s));
  }
  meshing::FieldImageOptions fo;
  fo.width = opt.snapshot_width;
  fo.height = opt.snapshot_height;
  fo.box_lo = lo, fo.box_hi = hi;
  if (!all.empty()) {
    std::sort(all.begin(), all.end());
    const size_t n = all.size();
    fo.lo = all[static_cast<size_t>(0.01 * (n - 1))];
    fo.hi = all[static_cast<size_t>(0.99 * (n - 1))];
    if (!(fo.hi > fo.lo)) fo.lo = all.front(), fo.hi = all.back();
  }
  const std::string field = shots.front().field.empty() ? "no element field (grey)" : shots.front().field;
  std::ostringstream s;
  s << "<p class=\"note\">Colour: " << Esc(field) << " from " << Num(fo.lo) << " (dark blue) to " << Num(fo.hi)
    << " (yellow); views: anterior, lateral, posterior; FE frame to ground: "
    << (opt.frames_path.empty() ? "the shoulder model's (BodyParts3D axes)" : Esc(opt.frames_path)) << ".</p>\n";
  s << "<div class=\"snapshots\">\n";
  for (size_t k = 0; k < shots.size(); ++k) {
    const meshing::Image im =
        meshing::RenderFieldImage(shots[k].bones, shots[k].data.mesh, shots[k].u, shots[k].values, R_GF, fo);
    const std::string name = "snapshot_" + std::to_string(k + 1) + ".png";
    const std::string path = (fs::path(out_dir) / name).string();
    meshing::WritePng(path, im);
    res->png_paths.push_back(path);
    const PvdFrame& f = o.frames[idx[k]];
    s << "<figure class=\"snapshot\" data-time=\"" << Num(f.time) << "\"><img src=\"" << name << "\" alt=\""
      << Esc(labels[k]) << "\" width=\"" << im.width << "\" height=\"" << im.height << "\">"
      << "<figcaption>" << k + 1 << ". t = " << Num(f.time) << " s: " << Esc(labels[k]) << " (" << Esc(f.mesh_file)
      << ")</figcaption></figure>\n";
  }
  s << "</div>\n";
  p.Raw(s.str());
}

const char* kStyle = R"(
body { font-family: sans-serif; margin: 24px; color: #222; max-width: 1320px; }
h1 { font-size: 24px; } h2 { font-size: 19px; border-bottom: 1px solid #ccc; padding-bottom: 4px; margin-top: 32px; }
.status { padding: 10px 14px; border-radius: 4px; font-size: 16px; }
.status.ok { background: #e6f4ea; border: 1px solid #8bc79b; }
.status.failed { background: #fde8e8; border: 2px solid #d62728; font-weight: bold; }
.status.info { background: #eef3fb; border: 1px solid #8aa9d6; }
table { border-collapse: collapse; margin: 8px 0 16px 0; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; font-size: 14px; }
td { font-variant-numeric: tabular-nums; }
figure { margin: 8px 0; } figure.plot svg { max-width: 100%; height: auto; }
figure.snapshot img { max-width: 100%; height: auto; border: 1px solid #ddd; }
p.what { color: #444; } p.note { color: #555; font-size: 14px; } .warn { color: #a04000; }
)";

}  // namespace

ReportResult WriteTrialReport(const std::string& dir, const ReportOptions& opt) {
  ReportResult res;
  const TrialOutput o = ReadTrialOutput(dir);
  TrialOutput b;
  if (!opt.compare_dir.empty()) {
    b = ReadTrialOutput(opt.compare_dir);
    if (b.dry_run()) throw ReportError(opt.compare_dir + ": a dry run has no FE outputs to compare with");
  }
  res.html_path = opt.out_html.empty() ? (fs::path(dir) / "report" / "report.html").string() : opt.out_html;
  const fs::path out_dir = fs::absolute(res.html_path).parent_path();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw ReportError(out_dir.string() + ": cannot create the report folder: " + ec.message());
  res.warnings = o.warnings;
  for (const std::string& w : b.warnings) res.warnings.push_back(w);

  const TrialSummary& sm = o.summary;
  const std::string title = "cosim trial report: " + (sm.name.empty() ? fs::path(dir).filename().string() : sm.name);
  Page p;
  // Status banner: a failure is stated first.
  {
    std::ostringstream s;
    std::string steps;
    for (const auto& [k, v] : sm.numbers)
      if (k == "steps") steps = v;
    if (sm.failed()) {
      s << "<div id=\"status\" class=\"status failed\">" << (sm.status == "FAILED" ? "FAILED" : "INTERRUPTED")
        << ": " << Esc(sm.reason) << ". This page shows what was computed before"
        << (steps.empty() ? "" : " (" + Esc(steps) + " steps of the cycle)") << ".</div>\n";
    } else if (sm.status == "completed") {
      s << "<div id=\"status\" class=\"status ok\">Completed" << (steps.empty() ? "" : ": " + Esc(steps) + " steps")
        << ".</div>\n";
    } else if (sm.status == "stopped") {
      s << "<div id=\"status\" class=\"status info\">Stopped on request (--max-steps) after " << Esc(steps)
        << " steps.</div>\n";
    } else if (sm.status == "dry run") {
      s << "<div id=\"status\" class=\"status info\">Dry run: the skeleton, the cycle and the EMG only, no FE "
           "steps; the page shows the excitation and the joint angles.</div>\n";
    } else {
      s << "<div id=\"status\" class=\"status info\">Status unknown: the first line of " << Esc(sm.path)
        << " is not in the trial runner's format (shown below as written).</div>\n";
    }
    p.Raw(s.str());
  }
  // Summary table.
  p.Section("summary", "Summary", "From " + sm.path + (sm.present ? "" : " (missing)") + ".");
  {
    std::ostringstream s;
    s << "<table id=\"summary-table\">\n" << Row("trial", "trial", sm.name.empty() ? "-" : sm.name) << Row("folder", "folder", dir)
      << Row("status", "status", sm.status);
    if (!sm.reason.empty()) s << Row("reason", "where and why", sm.reason);
    for (const auto& [k, v] : sm.numbers) s << Row(k, k, v);
    s << "</table>\n";
    if (!sm.parsed && !sm.first_line.empty()) s << "<pre>" << Esc(sm.first_line) << "</pre>\n";
    if (!sm.lines.empty()) {
      s << "<ul id=\"summary-lines\">\n";
      for (const std::string& l : sm.lines) s << "<li>" << Esc(l) << "</li>\n";
      s << "</ul>\n";
    }
    p.Raw(s.str());
  }
  EmgSection(p, o);
  JointSection(p, o);
  if (!o.dry_run()) {
    const std::vector<MuscleSeries> ms = ByMuscle(o.muscles);
    const std::vector<RegionSeries> rs = ByRegion(o.fibres);
    if (ms.empty() && rs.empty()) {
      p.Section("fe", "FE outputs", "");
      p.Note("muscles.csv and fiber_stretch.csv have no rows: no step of the cycle converged.");
    } else {
      KeyNumbers(p, ms, rs);
      StretchSection(p, ms);
      FibreSection(p, rs);
      ForceSection(p, ms);
    }
    if (!opt.compare_dir.empty()) CompareSection(p, o, b);
    if (opt.snapshots) SnapshotSection(p, o, opt, out_dir.string(), &res);
  }
  if (!res.warnings.empty()) {
    p.Section("warnings", "Warnings", "");
    std::ostringstream s;
    s << "<ul>\n";
    for (const std::string& w : res.warnings) s << "<li class=\"warn\">" << Esc(w) << "</li>\n";
    s << "</ul>\n";
    p.Raw(s.str());
  }
  const std::string body = p.Finish();
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << Esc(title)
       << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << Esc(title) << "</h1>\n"
       << body << "<footer id=\"report-end\"><p class=\"note\">Written by cosim trial report from " << Esc(dir)
       << " (coupling/TRIAL_FORMAT.md, \"Report\").</p></footer>\n</body>\n</html>\n";
  const std::string tmp = res.html_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << html.str();
    out.close();
    if (!out) throw ReportError(res.html_path + ": cannot write the report");
  }
  fs::rename(tmp, res.html_path, ec);
  if (ec) throw ReportError(res.html_path + ": cannot write the report: " + ec.message());
  return res;
}

}  // namespace cosim::report
