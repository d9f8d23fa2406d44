// Strong ellipticity (Legendre-Hadamard condition) of a material at a point.
//
// A hyperelastic material is strongly elliptic at F when, for every unit
// (referential) direction n and every unit polarisation m,
//     m . Q(n) m > 0,   Q_ik(n) = A_iJkL n_J n_L,   A_iJkL = dP_iJ / dF_kL
// (P = F S the first Piola-Kirchhoff stress). Where it fails, a static
// equilibrium can localise: shear bands, surface creases, folds. A Newton
// solver then stalls or an element inverts however small the load step, and
// a finer mesh makes it worse, not better. The condition is a property of
// the material parameters alone, so it can be checked before any run.
//
// Here A is built from the material's own stress and tangent (the same ones
// the elements use): A_iJkL = delta_ik S_JL + F_iM CC_MJNL F_kN with
// S = S_iso + J p C^-1 and CC = CC_iso + CC_vol, the volumetric part U(J)
// evaluated at det F. For an isotropic material at F = diag(l1, l2, l3),
// J = 1, the shear entries have the closed form
//     m = e_i, n = e_j (i != j):  m . Q(n) m = (sigma_i - sigma_j) / (l_i^2 - l_j^2),
// (sigma: principal Cauchy stresses), so the Baker-Ericksen inequality
// (sigma_i - sigma_j)(l_i - l_j) > 0 is necessary. The test suite checks
// this closed form.
//
// Why this matters for the study's Table 1 (fem/MATERIALS.md): read in the
// classic Ogden form, the muscle and tendon matrices have mu_2 alpha_2 < 0,
// and f(x) = sum mu_k x^alpha_k decreases for x < ~0.87. The matrix then
// loses strong ellipticity in plane-strain compression along the fibre below
// a stretch of ~0.727, and in uniaxial tension along the fibre above ~1.356
// (the lateral stretches fall below 0.86; the fibres do not help laterally).
// Read in the FEBio or Abaqus form it is strongly elliptic on those paths
// over 0.4-1.6. `cosim material check` prints these scans.
//
// Units: MPa (Q is a stiffness per unit reference area per unit strain).
#pragma once

#include <string>
#include <vector>

#include "fem/material.h"

namespace cosim::fem {

// Referential acoustic tensor Q(n) (n need not be normalised; Q scales with
// |n|^2). Its symmetric part decides ellipticity (m . Q m). Throws like
// EvaluateIsochoric for det F <= 0 or non-finite input.
Mat3 AcousticTensor(const Material& m, const MaterialPointInput& in, const Vec3& n);

struct EllipticityResult {
  double min_eigenvalue = 0.0;  // min over unit n, m of m . Q(n) m [MPa]
  Vec3 n = Vec3::UnitX();       // the minimising direction (referential, unit)
  Vec3 m = Vec3::UnitX();       // the minimising polarisation (unit)
  bool elliptic() const { return min_eigenvalue > 0.0; }
};

// Minimum over unit directions n (a Fibonacci set of `directions` points on
// the half sphere, then a local refinement of the best few) of the smallest
// eigenvalue of sym(Q(n)). directions >= 16.
EllipticityResult CheckEllipticity(const Material& m, const MaterialPointInput& in,
                                   int directions = 600);

// Homogeneous isochoric deformation paths for scans, with the fibre a0 = e3:
//   kUniaxialAlongFiber      F = diag(l^-1/2, l^-1/2, l)
//   kPlaneStrainAlongFiber   F = diag(1/l, 1, l)        (e2 held: e.g. next to a stiff tendon)
//   kUniaxialAcrossFiber     F = diag(l, l^-1/2, l^-1/2)
//   kEquibiaxialAcrossFiber  F = diag(l, l, l^-2)
enum class DeformationPath {
  kUniaxialAlongFiber,
  kPlaneStrainAlongFiber,
  kUniaxialAcrossFiber,
  kEquibiaxialAcrossFiber,
};
const char* ToString(DeformationPath path);
const std::vector<DeformationPath>& AllDeformationPaths();
Mat3 PathDeformation(DeformationPath path, double stretch);

struct EllipticityScanPoint {
  double stretch = 1.0;
  EllipticityResult result;
};
struct EllipticityScan {
  DeformationPath path = DeformationPath::kUniaxialAlongFiber;
  double activation = 0.0;
  std::vector<EllipticityScanPoint> points;  // `samples` stretches from..to
  // Stretches where the sign of min_eigenvalue changes between samples,
  // refined by bisection to 1e-4 (the boundaries of the non-elliptic ranges).
  std::vector<double> boundaries;
  bool elliptic_everywhere() const;
};
// Scans `path` for stretch in [from, to] (0 < from < to) at the given
// activation. Throws std::invalid_argument for a bad range or samples < 2.
EllipticityScan ScanEllipticity(const Material& m, DeformationPath path, double from, double to,
                                int samples = 41, double activation = 0.0);

// The same check over a solved model: every element's quadrature points at
// `state` (activations at state.time), fem::ElementMinAcousticEigenvalue.
// For diagnosing a run that stalls or inverts an element: call it on the
// last converged state.
class Solver;
struct State;
struct ModelEllipticity {
  int elements = 0;             // elements checked
  int inverted = 0;             // elements with det F <= 0 at a point (not checked)
  int non_elliptic = 0;         // elements with a negative eigenvalue at some point
  std::vector<int> non_elliptic_per_region;  // by region id
  int worst_element = -1;       // 0-based, smallest eigenvalue
  int worst_region = -1;        // its region id
  double worst = 0.0;           // that eigenvalue [MPa]
  double worst_relative = 0.0;  // worst / initial shear modulus of that element's material [-]
  // One line, e.g. "12 of 360 elements not strongly elliptic (muscle 12);
  // smallest acoustic eigenvalue -0.0213 MPa (-0.41 mu0) in element 43
  // (1-based, muscle)". A small positive worst_relative (a material close
  // to losing ellipticity) can already let the structure buckle or crease.
  std::string Describe(const std::vector<std::string>& region_names) const;
};
ModelEllipticity CheckModelEllipticity(const Solver& solver, const State& state, int directions = 200);

}  // namespace cosim::fem
