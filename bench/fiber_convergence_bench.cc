// Convergence of the Laplacian fibre field (fem/fiber_field.h) on a quarter
// torus section (r in [20, 30] mm, z in [-5, 5] mm, theta in [0, pi/2];
// inflow theta = 0, outflow theta = pi/2), whose exact fibre is e_theta:
// RMS and maximum angle error at the integration points for Tet4 and Tet10
// (curved mid-edge nodes) as the mesh is halved. Writes DIR/convergence.csv
// and DIR/convergence.svg (log-log).
//   build/bench/fiber_convergence_bench [DIR]   (default results/fiber_convergence)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fem/fiber_field.h"
#include "fem/mesh_gen.h"
#include "fem/shape.h"

namespace {

using cosim::fem::Mesh;
constexpr double kR0 = 20.0, kR1 = 30.0, kH = 5.0;

Eigen::Vector3d Map(const Eigen::Vector3d& s) {
  const double r = kR0 + (kR1 - kR0) * s.x(), th = 0.5 * M_PI * s.y();
  return {r * std::cos(th), r * std::sin(th), -kH + 2 * kH * s.z()};
}
Eigen::Vector3d Unmap(const Eigen::Vector3d& p) {
  return {(std::hypot(p.x(), p.y()) - kR0) / (kR1 - kR0), std::atan2(p.y(), p.x()) / (0.5 * M_PI), (p.z() + kH) / (2 * kH)};
}

struct Err {
  double h, rms, max;
  int dofs;
};

Err Run(int n, bool quadratic) {
  Mesh m = cosim::fem::MakeMappedBox(n, 4 * n, n, Map);
  if (quadratic) {
    m = cosim::fem::UpgradeToTet10(m);
    static const int kEdge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
    for (int e = 0; e < m.NumElements(); ++e) {
      const auto el = m.Element(e);
      for (int k = 0; k < 6; ++k)
        m.nodes[el[4 + k]] = Map(0.5 * (Unmap(m.nodes[el[kEdge[k][0]]]) + Unmap(m.nodes[el[kEdge[k][1]]])));
    }
  }
  std::vector<int> all(m.NumElements());
  for (int e = 0; e < m.NumElements(); ++e) all[e] = e;
  const auto f = cosim::fem::ComputeFiberField(m, all, m.node_sets.at("ymin"), m.node_sets.at("ymax"));
  const auto& rule = cosim::fem::StiffnessRule(m.element_type);
  const int npe = m.NodesPerElem();
  std::vector<double> N(npe);
  Eigen::Matrix<double, Eigen::Dynamic, 3> dN(npe, 3);
  double sum = 0, worst = 0;
  for (int e = 0; e < m.NumElements(); ++e)
    for (size_t q = 0; q < rule.size(); ++q) {
      cosim::fem::ShapeFunctions(m.element_type, rule[q].xi, N.data(), &dN);
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int a = 0; a < npe; ++a) x += N[a] * m.nodes[m.Element(e)[a]];
      const Eigen::Vector3d exact = Eigen::Vector3d(-x.y(), x.x(), 0).normalized();
      const double ang = std::acos(std::clamp(f.point_fiber[e * rule.size() + q].dot(exact), -1.0, 1.0)) * 180 / M_PI;
      sum += ang * ang;
      worst = std::max(worst, ang);
    }
  return {(kR1 - kR0) / n, std::sqrt(sum / (m.NumElements() * rule.size())), worst, m.NumNodes()};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "results/fiber_convergence";
  std::filesystem::create_directories(dir);
  std::vector<Err> lin, quad;
  for (int n : {2, 4, 8, 16}) {
    lin.push_back(Run(n, false));
    quad.push_back(Run(n, true));
  }
  std::ofstream csv(dir + "/convergence.csv");
  csv << "element,h_mm,nodes,rms_angle_deg,max_angle_deg\n";
  for (const auto& e : lin) csv << "tet4," << e.h << "," << e.dofs << "," << e.rms << "," << e.max << "\n";
  for (const auto& e : quad) csv << "tet10," << e.h << "," << e.dofs << "," << e.rms << "," << e.max << "\n";
  // Log-log SVG: x = h (0.5..8 mm), y = RMS angle (1e-5..10 deg).
  const double W = 560, H = 400, L = 70, R = 20, T = 30, B = 50;
  auto X = [&](double h) { return L + (std::log10(h) - std::log10(0.5)) / (std::log10(8.0) - std::log10(0.5)) * (W - L - R); };
  auto Y = [&](double v) { return T + (1.0 - (std::log10(v) + 5.0) / 6.0) * (H - T - B); };
  std::ofstream svg(dir + "/convergence.svg");
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\">Laplacian fibres on a quarter torus: RMS angle to e_theta</text>\n";
  for (double h : {0.625, 1.25, 2.5, 5.0})
    svg << "<line x1=\"" << X(h) << "\" y1=\"" << T << "\" x2=\"" << X(h) << "\" y2=\"" << H - B << "\" stroke=\"#ddd\"/>"
        << "<text x=\"" << X(h) << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << h << "</text>\n";
  for (int p = -5; p <= 1; ++p)
    svg << "<line x1=\"" << L << "\" y1=\"" << Y(std::pow(10, p)) << "\" x2=\"" << W - R << "\" y2=\"" << Y(std::pow(10, p))
        << "\" stroke=\"#ddd\"/><text x=\"" << L - 6 << "\" y=\"" << Y(std::pow(10, p)) + 4 << "\" text-anchor=\"end\">1e" << p
        << "</text>\n";
  svg << "<text x=\"" << W / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">element size h [mm]</text>\n"
      << "<text x=\"16\" y=\"" << H / 2 << "\" transform=\"rotate(-90 16 " << H / 2 << ")\" text-anchor=\"middle\">RMS angle error [deg]</text>\n";
  auto series = [&](const std::vector<Err>& s, const char* colour, const char* label, double ly) {
    svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (const auto& e : s) svg << X(e.h) << "," << Y(e.rms) << " ";
    svg << "\"/>\n";
    for (const auto& e : s) svg << "<circle cx=\"" << X(e.h) << "\" cy=\"" << Y(e.rms) << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    const double rate = std::log2(s[s.size() - 2].rms / s.back().rms);
    svg << "<text x=\"" << L + 10 << "\" y=\"" << ly << "\" fill=\"" << colour << "\">" << label << " (last rate " << rate
        << ")</text>\n";
  };
  series(lin, "#c0392b", "Tet4", T + 20);
  series(quad, "#2471a3", "Tet10, curved", T + 38);
  svg << "</svg>\n";
  for (const auto& e : lin) std::printf("tet4  h %.3f mm: rms %.5f deg, max %.5f deg\n", e.h, e.rms, e.max);
  for (const auto& e : quad) std::printf("tet10 h %.3f mm: rms %.6f deg, max %.6f deg\n", e.h, e.rms, e.max);
  std::printf("wrote %s/convergence.csv and convergence.svg\n", dir.c_str());
  return 0;
}
