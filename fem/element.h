// Element kernels for total-Lagrangian, nearly-incompressible hyperelasticity.
//
// Formulation (one kernel for both element types): the isochoric part is
// integrated at the quadrature points; the volumetric part uses the element
// mean dilatation Theta = v_e / V_e (current over reference volume), i.e. the
// three-field Hu-Washizu (u, p, J) method with element-constant pressure and
// dilatation statically condensed (Simo, Taylor & Pister 1985; deal.II step-44):
//   Pi_e = int_Ve W_iso(C_bar) dV + V_e U(Theta),   p = U'(Theta).
// For Tet10 this is the P2/P0 element, free of volumetric locking. For Tet4
// (one point, Theta = J) it is the plain displacement element, which LOCKS for
// nearly incompressible materials; it is kept for compressible use and tests.
// Coupled laws (CoupledNeoHookean, StVenantKirchhoff in fem/material.h) return
// their full S at each quadrature point; a material of them has K = 0, so the
// mean-dilatation terms vanish and the element is the plain displacement
// element (Tet4 one point, Tet10 StiffnessRule), as FEBio's for coupled laws.
//
// Internal force  f_a = int F S_iso G_a dV + p dv/dx_a,
//   dv/dx_a = int J g_a dV,  G_a = dN_a/dX,  g_a = F^-T G_a = dN_a/dx.
// Tangent  K_ab = int B_a^T CC B_b + (G_a . S G_b) I dV
//               + p int J (g_a g_b^T - g_b g_a^T) dV + U''(Theta)/V_e dv/dx_a dv/dx_b^T.
// It is the exact Hessian of Pi_e for hyperelastic parts (symmetric).
#pragma once

#include <Eigen/Core>

#include "fem/material.h"
#include "fem/mesh.h"

namespace cosim::fem {

constexpr int kMaxElementNodes = 10;
constexpr int kMaxElementDofs = 30;
constexpr int kMaxQuadraturePoints = 4;

using ElementVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxElementDofs, 1>;
using ElementMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxElementDofs, kMaxElementDofs>;

struct ElementInput {
  ElementType type = ElementType::kTet4;
  const Eigen::Vector3d* X = nullptr;  // reference node positions [mm], NodesPerElement(type)
  const Eigen::Vector3d* u = nullptr;  // node displacements [mm]
  const Material* material = nullptr;
  const Eigen::Vector3d* fibers = nullptr;  // one unit reference fiber per quadrature point, or null
  double activation = 0.0;                  // [0, 1]
  bool vertex_check = true;                 // Tet10: also J > 0 at the vertices (Model::tet10_vertex_check)
  // Rate-dependent materials (IsRateDependent): node displacements at the
  // start of the step [mm] and its size [s]; null / 0: an isometric state.
  const Eigen::Vector3d* u_start = nullptr;
  double dt = 0.0;
};

enum class ElementStatus {
  kOk,
  kInvertedReference,  // det(dX/dxi) <= 0 at a quadrature point
  kInverted,           // J = det F <= 0 at a quadrature point, or Theta <= 0
  kNotFinite,          // NaN/Inf in the stress
};

// Tet10: the smallest det(dx/dxi) / |det(dX/dxi)| over the four vertices
// (<= 0: folded at a vertex); Tet4: 1.
double MinVertexJacobianRatio(const ElementInput& in);

struct ElementOutput {
  ElementStatus status = ElementStatus::kOk;
  double energy = 0.0;           // stored energy [mJ = N mm]
  double ref_volume = 0.0;       // V_e [mm^3]
  double dilatation = 1.0;       // Theta = v_e / V_e
  double min_J = 1.0;            // smallest det F at the quadrature points
  ElementVector f_int;           // 3n internal force [N]
  ElementMatrix K;               // 3n x 3n tangent [N/mm] (only if requested)
};

void ComputeElement(const ElementInput& in, bool want_tangent, ElementOutput* out);

// Element-averaged fields for output.
struct ElementFields {
  double J = 1.0;                        // mean dilatation Theta
  Mat3 cauchy = Mat3::Zero();            // volume-averaged Cauchy stress [MPa]
  double von_mises_matrix = 0.0;         // von Mises of the isotropic matrix parts' stress [MPa]
  double fiber_stretch = 1.0;            // |F a0| (1 if no fiber)
  double fiber_stress = 0.0;             // a . sigma_fiber a, fiber parts (incl. active) [MPa]
  // fiber_stress split: the active part (total minus the same state at zero
  // activation) and the passive rest [MPa].
  double fiber_stress_active = 0.0;
  double fiber_stress_passive = 0.0;
};
ElementFields ComputeElementFields(const ElementInput& in);

// Smallest acoustic-tensor eigenvalue (fem/ellipticity.h, CheckEllipticity
// with `directions` sampled directions) over the element's stiffness
// quadrature points [MPa], with the volumetric law at each point's det F.
// Negative: the material is not strongly elliptic there. NaN if the element
// is inverted (det F <= 0 at a point).
double ElementMinAcousticEigenvalue(const ElementInput& in, int directions = 200);

}  // namespace cosim::fem
