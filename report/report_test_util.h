// A small synthetic trial output folder for the report tests (tests only, not installed).
//
// No FE trial on the shoulder model runs inside a test's time (30-60 s per step, and the
// positioning does not finish yet: coupling/TRIAL_FORMAT.md "Status"), so the FE outputs
// here are made up, written in the trial runner's formats: summary.txt in its exact first-
// line format, muscles.csv, fiber_stretch.csv and lines_of_action.csv with its headers, and
// the PVD series through the same writer the runner uses (fem::io::VtuSeriesWriter: a Tet10
// cylinder with two regions, its displacement and fibre stretch, and two bone surfaces as
// triangle VTUs). The values are simple closed forms (below), so that a test can compare
// what the page shows with what went in.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fem/io/vtu_writer.h"
#include "fem/mesh.h"
#include "fem/mesh_gen.h"
#include "fem/tri_surface.h"
#include "mocap/sto.h"

namespace cosim::report::test {

struct SyntheticTrial {
  std::string name = "syn";
  std::string status = "completed";   // "completed", "FAILED", "stopped"
  std::string reason = "at t = 0.675 s: step 0.0125 s below dt_min 1e-06 (residual 0.3 N)";
  int steps = 8;                      // cycle steps after the start (rows: steps + 1 times)
  double t0 = 0.6, dt = 0.025;
  int vtu_every = 2;                  // a PVD entry every N steps (and the last)
  double line_offset = 0;             // [mm] added to z of every line-of-action point
  double stretch_offset = 0;          // added to every MTU stretch
  double displacement_offset = 0;     // [mm] added to x of every node's displacement (VTU)
  double stress_offset = 0;           // [MPa] added to the passive fibre stress, twice to von Mises (VTU)
  bool write_sto = true;              // excitation.sto and ik.mot (false: keep a real dry run's)
};

inline const std::vector<std::string>& SyntheticMuscles() {
  static const std::vector<std::string> m = {"supraspinatus", "infraspinatus"};
  return m;
}
inline const std::vector<std::string>& SyntheticRegions() {
  static const std::vector<std::string> r = {"supraspinatus_belly", "supraspinatus_tendon"};
  return r;
}
// The closed forms: s in [0, 1] over the cycle.
inline double SynPhase(const SyntheticTrial& c, double t) { return (t - c.t0) / (c.steps * c.dt); }
inline double SynActivation(int m, double s) { return 0.1 + 0.1 * m + 0.6 * std::pow(std::sin(M_PI * s), 2); }
inline double SynStretch(int m, double s) { return 1.0 + 0.04 * (m + 1) * std::sin(2 * M_PI * s); }
inline Eigen::Vector3d SynForce(int m, double s) { return {20.0 * (m + 1) * SynActivation(m, s), -5.0, 2.0 * s}; }
inline Eigen::Vector3d SynMoment(int m, double s) { return {300.0 * SynActivation(m, s), 40.0 * m, -80.0 * s}; }
inline double SynMedian(int r, double s) { return 1.0 + 0.1 * (r + 1) * std::sin(M_PI * s); }

// A closed box surface (12 triangles) [mm].
inline fem::TriSurface SynBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::string& name) {
  fem::TriSurface s;
  s.name = name;
  for (int i = 0; i < 8; ++i)
    s.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    s.triangles.push_back({f[0], f[1], f[2]});
    s.triangles.push_back({f[0], f[2], f[3]});
  }
  return s;
}

inline std::string SynFmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v == 0 ? 0.0 : v);
  return b;
}

inline void WriteSyntheticTrial(const std::string& dir, const SyntheticTrial& c) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const int rows = c.steps + 1;
  auto time = [&](int k) { return c.t0 + k * c.dt; };
  {
    std::ofstream f(dir + "/summary.txt");
    const std::string head = c.status == "FAILED" ? "FAILED " + c.reason : c.status;
    f << c.name << ": " << head << ", " << c.steps << " steps over " << SynFmt(c.steps * c.dt)
      << " s simulated, 3 cut-backs, 41 Newton iterations, 12 factorisations; 12.53 s wall (skeleton 0.512, EMG "
         "0.121, activation 0.00312, poses 0.0204, FE 11.27 [assembly 4.106, factorisation 3.302, solves 1.208], "
         "outputs 0.604)\n"
      << "cycle: times 0.6-0.8 s (given)\nmesh: 3 elements, 8 nodes, 24 dofs; solver bfgs + extrapolate predictor, "
         "cholmod\n";
  }
  {
    std::ofstream f(dir + "/muscles.csv");
    f << "# per muscle and step: activation [-], MTU length [mm] and stretch [-] (centroid line), force ...\n"
      << "time,muscle,activation,mtu_length,mtu_stretch,Fx,Fy,Fz,Mx,My,Mz\n";
    for (int k = 0; k < rows; ++k)
      for (int m = 0; m < 2; ++m) {
        const double s = SynPhase(c, time(k));
        const Eigen::Vector3d F = SynForce(m, s), M = SynMoment(m, s);
        const double st = SynStretch(m, s) + c.stretch_offset;
        f << SynFmt(time(k)) << "," << SyntheticMuscles()[m] << "," << SynFmt(SynActivation(m, s)) << ","
          << SynFmt(60 * st) << "," << SynFmt(st) << "," << SynFmt(F.x()) << "," << SynFmt(F.y()) << ","
          << SynFmt(F.z()) << "," << SynFmt(M.x()) << "," << SynFmt(M.y()) << "," << SynFmt(M.z()) << "\n";
      }
  }
  {
    std::ofstream f(dir + "/fiber_stretch.csv");
    f << "# per region and step: fibre stretch over the region's elements\ntime,region,min,p5,p50,p95,max\n";
    for (int k = 0; k < rows; ++k)
      for (int r = 0; r < 2; ++r) {
        const double p50 = SynMedian(r, SynPhase(c, time(k)));
        f << SynFmt(time(k)) << "," << SyntheticRegions()[r] << "," << SynFmt(p50 - 0.2) << "," << SynFmt(p50 - 0.05)
          << "," << SynFmt(p50) << "," << SynFmt(p50 + 0.05) << "," << SynFmt(p50 + 0.3) << "\n";
      }
  }
  {
    std::ofstream f(dir + "/lines_of_action.csv");
    f << "# per muscle, bundle (-1: the whole MTU) and step: the line of action, origin centroid first [mm]\n"
      << "time,muscle,bundle,point,x,y,z\n";
    for (int k = 0; k < rows; ++k)
      for (int m = 0; m < 2; ++m)
        for (int b = -1; b < 2; ++b)
          for (int p = 0; p < 5; ++p)
            f << SynFmt(time(k)) << "," << SyntheticMuscles()[m] << "," << b << "," << p << "," << SynFmt(10.0 * p)
              << "," << SynFmt(5.0 * b + m) << "," << SynFmt(0.1 * k + c.line_offset) << "\n";
  }
  if (c.write_sto) {
    mocap::Table e;
    e.name = "excitation";
    e.labels = SyntheticMuscles();
    const int n = 60;
    e.data.resize(n, 2);
    for (int i = 0; i < n; ++i) {
      e.time.push_back(c.t0 - 0.05 + i * 0.005);
      for (int m = 0; m < 2; ++m) e.data(i, m) = SynActivation(m, SynPhase(c, e.time.back()) + 0.02);
    }
    mocap::WriteSto(dir + "/excitation.sto", e);
    mocap::Table q;
    q.name = "Coordinates";
    q.in_degrees = true;
    q.labels = {"thorax_tilt", "thorax_tx", "shoulder_plane", "shoulder_ele", "elbow_flexion"};
    q.data.resize(n, 5);
    for (int i = 0; i < n; ++i) {
      q.time.push_back(c.t0 - 0.05 + i * 0.005);
      const double s = SynPhase(c, q.time.back());
      q.data.row(i) << 0.0, 0.01 * s, 30 + 10 * s, 20 + 40 * std::sin(M_PI * s), 90 - 20 * s;
    }
    mocap::WriteSto(dir + "/ik.mot", q);
  }
  // The PVD series: a Tet10 cylinder (two regions: belly z < 30, tendon above) stretched along
  // z, and two boxes as bones, the "humerus" moving up with the stretch.
  fem::Mesh tet4 = fem::MakeCylinder(3, 6, 8.0, 60.0);
  tet4.region_names = {SyntheticRegions()[0], SyntheticRegions()[1]};
  for (int e = 0; e < tet4.NumElements(); ++e) {
    double z = 0;
    for (int a : tet4.Element(e)) z += tet4.nodes[a].z() / 4;
    tet4.element_region[e] = z < 30 ? 0 : 1;
  }
  const fem::Mesh mesh = fem::UpgradeToTet10(tet4);
  fem::io::VtuSeriesWriter w(dir, c.name);
  auto write_frame = [&](int k) {
    const double s = SynPhase(c, time(k));
    const double strain = 0.1 * std::sin(M_PI * s);
    Eigen::MatrixXd u(mesh.NumNodes(), 3);
    for (int a = 0; a < mesh.NumNodes(); ++a) {
      const Eigen::Vector3d& X = mesh.nodes[a];
      u.row(a) << -0.5 * strain * X.x() + c.displacement_offset, -0.5 * strain * X.y(), strain * X.z();
    }
    fem::io::Field fs{"fiber_stretch", 1, {}}, fp{"fiber_stress_passive", 1, {}}, vm{"von_mises", 1, {}};
    for (int e = 0; e < mesh.NumElements(); ++e) {
      fs.values.push_back(1 + strain * (1 + 0.5 * mesh.element_region[e]));
      fp.values.push_back(0.02 * strain + c.stress_offset);
      vm.values.push_back(0.005 * strain * (1 + mesh.element_region[e]) + 2 * c.stress_offset);
    }
    Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
    up.translation() = Eigen::Vector3d(0, 0, 60 * strain);
    const std::vector<fem::TriSurface> bones = {
        SynBox({-15, -15, -12}, {15, 15, -2}, "scapula"),
        fem::Transformed(SynBox({-12, -12, 62}, {12, 12, 80}, "humerus"), up)};
    w.Write(time(k), mesh, u, {}, {fs, fp, vm}, bones);
  };
  for (int k = 0; k < rows; ++k)
    if (k % c.vtu_every == 0 || k + 1 == rows) write_frame(k);
}

}  // namespace cosim::report::test
