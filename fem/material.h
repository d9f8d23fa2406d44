// Hyperelastic materials for cosim::fem: value types holding parameters only.
//
// Uncoupled (isochoric / volumetric) split, total-Lagrangian quantities:
//   W(C) = W_iso(C_bar) + U(J),  C_bar = J^(-2/3) C,  J = det F.
// A material point returns the isochoric second Piola-Kirchhoff stress
//   S_iso = 2 dW_iso(C_bar(C))/dC   (deviatoric projection included)
// and its material tangent CC_iso = dS_iso/dE = 2 dS_iso/dC, in Voigt form.
// The volumetric part is handled by the element (mixed / mean-dilatation
// formulations evaluate U at an element dilatation, not at det F).
// Exception: the ActiveFiber part has no energy; it contributes S and CC only
// (W = 0) and, except for Measure::kKirchhoffDeviatoric, is not
// deviatorically projected (see ActiveFiber).
// See fem/MATERIALS.md for all laws, units, conventions and presets.
//
// Voigt order: [11, 22, 33, 12, 23, 13]; S_v = [S11 S22 S33 S12 S23 S13];
// the tangent acts on engineering strain E_v = [E11 E22 E33 2E12 2E23 2E13]:
//   dS_v = CC * dE_v.
// Units: stress and moduli in MPa, energy density in MPa (= mJ/mm^3).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "fem/active.h"

namespace cosim::fem {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// What a material point sees.
struct MaterialPointInput {
  Mat3 F = Mat3::Identity();  // deformation gradient [-]
  Vec3 a0 = Vec3::Zero();     // unit fiber direction in the reference configuration (zero: none)
  double activation = 0.0;    // muscle activation in [0, 1] (active laws only; not clamped,
                              // <= 0 gives no active stress, non-finite throws)
  // Rate-dependent parts (the active fibre's force-velocity factor): the
  // fibre stretch |F_n a0| at the start of the step and the step size [s].
  // dt <= 0 (no step: a static evaluation) means an isometric state, r = 0.
  double fiber_stretch_start = 0.0;
  double dt = 0.0;
};

struct IsochoricResponse {
  double W = 0.0;              // isochoric strain-energy density [MPa]
  Mat3 S = Mat3::Zero();       // isochoric 2nd Piola-Kirchhoff stress [MPa]
  Mat6 CC = Mat6::Zero();      // material tangent dS/dE, Voigt [MPa]
};

// ---------------------------------------------------------------------------
// Isochoric parts. Invariants are those of C_bar = J^(-2/3) C:
//   I1_bar = tr C_bar,  I2_bar = (I1_bar^2 - tr C_bar^2)/2,
//   I4_bar = a0 . C_bar a0 (a0: reference unit fiber),
//   lbar_a = J^(-1/3) lambda_a (deviatoric principal stretches).

// W = mu/2 (I1_bar - 3).  mu: shear modulus [MPa].
struct NeoHookean {
  double mu = 0.0;
};

// W = c1 (I1_bar - 3) + c2 (I2_bar - 3).  c1, c2 [MPa]; mu0 = 2 (c1 + c2).
struct MooneyRivlin {
  double c1 = 0.0;
  double c2 = 0.0;
};

// W = C10 (I1_bar - 3) + C20 (I1_bar - 3)^2 + C30 (I1_bar - 3)^3.  [MPa]; mu0 = 2 C10.
struct Yeoh {
  double c10 = 0.0;
  double c20 = 0.0;
  double c30 = 0.0;
};

// Ogden, N terms, CLASSIC form (Ogden 1972; LS-DYNA *MAT_OGDEN_RUBBER):
//   W = sum_i mu_i/alpha_i (lbar1^alpha_i + lbar2^alpha_i + lbar3^alpha_i - 3),
//   mu0 = 1/2 sum_i mu_i alpha_i.   mu_i [MPa], alpha_i [-] (nonzero).
// The evaluation is a primary matrix function of C_bar with divided
// differences computed without cancellation, so it is exact and smooth for
// equal and nearly equal principal stretches (including the undeformed state).
// Other codes use other conventions: build from them with FromOgdenConvention.
struct Ogden {
  std::vector<double> mu;     // [MPa], classic form
  std::vector<double> alpha;  // [-]
};

// Named Ogden conventions (the coefficient each code reads for term i):
//   kClassic: W = sum mu_i/alpha_i     (sum lbar^alpha_i - 3)   (LS-DYNA, Ogden 1972)
//   kAbaqus:  W = sum 2 mu_i/alpha_i^2 (sum lbar^alpha_i - 3)   (mu0 = sum mu_i)
//   kFebio:   W = sum c_i/m_i^2        (sum lbar^m_i - 3)       (FEBio "Ogden", c_i = mu_i alpha_i)
enum class OgdenConvention { kClassic, kAbaqus, kFebio };
// Converts coefficients given in `convention` to a classic-form Ogden.
// Throws std::invalid_argument on size mismatch, empty input, zero or
// non-finite exponent / coefficient (message names the term index and value).
Ogden FromOgdenConvention(OgdenConvention convention, const std::vector<double>& coefficients,
                          const std::vector<double>& exponents);
inline Ogden FromAbaqus(const std::vector<double>& mu, const std::vector<double>& alpha) {
  return FromOgdenConvention(OgdenConvention::kAbaqus, mu, alpha);
}
inline Ogden FromFebio(const std::vector<double>& c, const std::vector<double>& m) {
  return FromOgdenConvention(OgdenConvention::kFebio, c, m);
}
// The coefficients of `o` written in `convention` (inverse of the above).
std::vector<double> OgdenCoefficients(const Ogden& o, OgdenConvention convention);
const char* ToString(OgdenConvention convention);  // "classic", "abaqus", "febio"
// The inverse of ToString (exact lower-case names): false (and *out
// untouched) for any other name.
bool ParseOgdenConvention(const std::string& name, OgdenConvention* out);

// Holzapfel-Gasser-Ogden fiber family (uncoupled, isochoric I4_bar as in the
// FEBio / LS-DYNA uncoupled laws):
//   W_f = k1/(2 k2) (exp(k2 (I4_bar - 1)^2) - 1)   for I4_bar > 1, else 0
// (fibers carry no compression). k1 [MPa], k2 [-]; k2 < 0 is allowed
// (softening; stress peaks at I4_bar - 1 = 1/sqrt(2|k2|)) and k2 = 0 is the
// limit W_f = k1/2 (I4_bar - 1)^2, evaluated without cancellation. Uses
// MaterialPointInput::a0 (normalised here; a0 = 0: no contribution). The
// tangent jumps at I4_bar = 1 (inherent to tension-only fibers). mu0 = 0.
struct HgoFiber {
  double k1 = 0.0;
  double k2 = 0.0;
};

// Veronda-Westmann (FEBio "Veronda-Westmann", uncoupled):
//   W = c1 (exp(c2 (I1_bar - 3)) - 1) - c1 c2/2 (I2_bar - 3).
// c1 [MPa], c2 [-] (FEBio requires both > 0); mu0 = c1 c2.
struct VerondaWestmann {
  double c1 = 0.0;
  double c2 = 0.0;
};

// Exponential-linear fiber family: the fiber law of FEBio's "trans iso
// Mooney-Rivlin" (FEFiberExpLinearUC), a function of the deviatoric fiber
// stretch lbar = sqrt(I4_bar), with the fiber stress sn = lbar dW/dlbar:
//   sn = c3 (exp(c4 (lbar - 1)) - 1)        1 <= lbar < lam_max (toe, crimped fibers)
//   sn = c5 lbar + c6                       lbar >= lam_max     (straightened fibers)
//   c6 = c3 (exp(c4 (lam_max - 1)) - 1) - c5 lam_max   (sn continuous at lam_max),
//   W = c3 [exp(-c4) (Ei(c4 lbar) - Ei(c4)) - ln lbar]          (toe; Ei: exponential integral)
//   W = W(lam_max) + c5 (lbar - lam_max) + c6 ln(lbar / lam_max) (linear part),
// and no contribution for lbar < 1 (tension only). c3 = 0 means, as in FEBio,
// c3 = c5/c4 exp(-c4 (lam_max - 1)), which makes sn C1 at lam_max. The
// tangent is included from lbar = 1 on (FEBio's lbar >= 1), so it jumps there
// and, unless C1, at lam_max. c3, c5 [MPa]; c4, lam_max [-]; c3, c4, c5 >= 0,
// lam_max >= 1. Uses MaterialPointInput::a0 (normalised here). mu0 = 0.
struct ExpLinearFiber {
  double c3 = 0.0;
  double c4 = 0.0;
  double c5 = 0.0;
  double lam_max = 1.0;
};

// ---------------------------------------------------------------------------
// Coupled laws: energies of the full C = F^T F, without the isochoric /
// volumetric split. They return their full S = 2 dW/dC and CC = dS/dE (not
// projected: S : C != 0). A material of coupled parts needs no volumetric law
// (K = 0): the element's mean-dilatation term then vanishes and it is the
// plain displacement element, every quadrature point evaluating the law at
// its own F (fem/element.h). Mixed with uncoupled parts, the energies add.

// FEBio "neo-Hookean" (FENeoHookean), compressible:
//   W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2,   I1 = tr C,
//   S = mu (I - C^-1) + lambda ln J C^-1,
//   CC = lambda C^-1 (x) C^-1 + 2 (mu - lambda ln J) C^-1 odot C^-1.
// mu, lambda [MPa] (Lame; from E, v: LameFromYoungPoisson). mu0 = mu.
struct CoupledNeoHookean {
  double mu = 0.0;
  double lambda = 0.0;
};

// St Venant-Kirchhoff, FEBio "isotropic elastic" (FEIsotropicElastic):
//   W = lambda/2 (tr E)^2 + mu E : E,  E = (C - I)/2,
//   S = lambda tr E I + 2 mu E,  CC = lambda I (x) I + 2 mu II (constant).
// mu, lambda [MPa]. mu0 = mu. Linear in the Green strain: it softens in
// compression and has no uniaxial state beyond l^2 = 1 + 1/v.
struct StVenantKirchhoff {
  double mu = 0.0;
  double lambda = 0.0;
};

struct Lame {
  double mu = 0.0;      // E / (2 (1 + v))
  double lambda = 0.0;  // v E / ((1 + v) (1 - 2 v))
};
// FEBio's conversion (FENeoHookean, FEIsotropicElastic). Throws
// std::invalid_argument unless E > 0 and -1 < v < 0.5 (FEBio's ranges).
Lame LameFromYoungPoisson(double E, double v);

// Active fiber stress (no energy: contributes S and CC, W = 0), along the
// current fiber a = F a0 / lambda with the FULL fiber stretch
// lambda = |F a0| = sqrt(a0 . C a0) (the physical sarcomere stretch; J ~ 1 in
// practice), T = law.StressFromActivation(activation, lambda):
//   kKirchhoff (default, the study / LS-DYNA MAT_295): tau = T a (x) a,
//       S = T/lambda^2 a0 (x) a0,  CC = (T'/lambda^3 - 2 T/lambda^4) A0 (x) A0;
//   kCauchy (FEBio "active_contraction"): sigma = T a (x) a,
//       S = J T/lambda^2 a0 (x) a0, CC = J (T'/lambda^3 - 2T/lambda^4) A0 (x) A0
//                                      + J T/lambda^2 A0 (x) C^-1   (NOT symmetric);
//   kKirchhoffDeviatoric (FEBio "uncoupled active_contraction"):
//       sigma = dev(T/J a (x) a),  S = T/lambda^2 A0 - T/3 C^-1,
//       CC = (T'/lambda^3 - 2T/lambda^4) A0 (x) A0 - T'/(3 lambda) C^-1 (x) A0
//            + 2/3 T C^-1 odot C^-1                                (NOT symmetric),
// with A0 = a0 (x) a0, T' = dT/dlambda. kKirchhoff and kCauchy apply no
// deviatoric projection (tau is the stress the study prescribes), so unlike
// the other parts S : C is not zero: in a nearly incompressible body its
// hydrostatic part T/3 is carried by the pressure. Zero for a0 = 0 or
// activation <= 0.
//
// Optional force-velocity factor (HillForceVelocity, fem/active.h; off by
// default, as in the study): T is replaced by T f(r) with the backward-
// difference rate r = (lambda - in.fiber_stretch_start) / in.dt, and T' by
// T' f + T f'(r) / dt (the tangent of the step's equations).
struct ActiveFiber {
  enum class Measure { kKirchhoff, kCauchy, kKirchhoffDeviatoric };
  GwmActive law;
  Measure measure = Measure::kKirchhoff;
  HillForceVelocity force_velocity;
};

// Volumetric energy U(J), bulk modulus K [MPa].
struct Volumetric {
  enum class Form {
    kLogSquared,   // U = K/2 (ln J)^2
    kQuadratic,    // U = K/2 (J - 1)^2
    kSimo1985,     // U = K/4 (J^2 - 1 - 2 ln J)   (FEBio "NIKE3D" pressure model; FEBio 4 default is kLogSquared)
  };
  double K = 0.0;
  Form form = Form::kLogSquared;
  double U(double J) const;
  double dU(double J) const;    // dU/dJ = pressure p [MPa]
  double d2U(double J) const;   // d2U/dJ2 [MPa]
};

// A part of a material. (The name predates the coupled laws, which are parts
// too but return their full, unprojected response.)
using IsochoricPart = std::variant<NeoHookean, MooneyRivlin, Yeoh, Ogden, HgoFiber, ActiveFiber,
                                   VerondaWestmann, ExpLinearFiber, CoupledNeoHookean, StVenantKirchhoff>;
// True for the coupled laws (CoupledNeoHookean, StVenantKirchhoff).
bool IsCoupled(const IsochoricPart& part);

// Classification of parts, for stress outputs split by constituent.
enum class PartKind {
  kIsotropic,     // NeoHookean, MooneyRivlin, Yeoh, Ogden, VerondaWestmann, the coupled laws (the isotropic matrix)
  kPassiveFiber,  // HgoFiber, ExpLinearFiber
  kActiveFiber,   // ActiveFiber
};
PartKind KindOf(const IsochoricPart& part);
enum class PartSelection {
  kAll,
  kIsotropicMatrix,  // isotropic parts only (e.g. "von Mises stress of the matrix")
  kPassiveFibers,
  kActiveFibers,
  kFibers,           // passive + active fiber parts (fiber stress output)
};
bool Selects(PartSelection selection, PartKind kind);

// A material: a sum of isochoric parts plus a volumetric law.
struct Material {
  std::string name;
  std::vector<IsochoricPart> parts;
  Volumetric volumetric;
  double density = 0.0;  // [tonne/mm^3] (water: 1e-9)
};
bool HasCoupledParts(const Material& m);
// True if a part of m depends on the fibre stretch rate (an active fibre with
// force_velocity.enabled): elements then need the step's start state.
bool IsRateDependent(const Material& m);

// Isochoric response of one part / of the whole material at a point.
IsochoricResponse Evaluate(const IsochoricPart& part, const MaterialPointInput& in);
// Bad input (det F <= 0 or non-finite F, invalid Ogden sizes / exponents)
// throws std::domain_error / std::invalid_argument naming the part and value.
IsochoricResponse EvaluateIsochoric(const Material& m, const MaterialPointInput& in);
// Only the parts selected (sum of those parts' responses).
IsochoricResponse EvaluateIsochoric(const Material& m, const MaterialPointInput& in,
                                    PartSelection selection);

// Checks every parameter of `m` (finite values; Ogden sizes and nonzero
// exponents; HGO k1 >= 0; Veronda-Westmann c1, c2 > 0; exp-linear fiber
// c3, c4, c5 >= 0, lam_max >= 1, c4 > 0 when c3 = 0; coupled laws mu > 0
// and lambda + 2 mu / 3 > 0; GwmActive::Validate; K >= 0; density >= 0; a
// positive initial shear modulus when there are isotropic parts). Throws
// std::invalid_argument naming the material, the part index, the field and
// the value. Evaluate does not call it (cost); model builders should.
void ValidateMaterial(const Material& m);

// Initial shear modulus mu0 of the isochoric parts [MPa] (for penalty scaling,
// bulk-modulus choices, time step estimates).
// Per part: NH mu; MR 2 (c1 + c2); Yeoh 2 C10; Ogden 1/2 sum mu_i alpha_i;
// Veronda-Westmann c1 c2; coupled laws mu; fibers (passive and active) 0.
double InitialShearModulus(const Material& m);
double InitialShearModulus(const IsochoricPart& part);

// ---------------------------------------------------------------------------
// Presets from the study's Table 1 (N/cm^2 converted: 1 N/cm^2 = 0.01 MPa).
// Bulk modulus: the study does not give it. We take K = kPresetBulkToShear *
// mu0 = 1000 mu0 (Poisson ratio 0.4995 in small strain, the low end of the
// 1e3-1e4 range): the volume change J - 1 ~ -sigma_mean/K stays ~0.2 % under
// a 0.3 MPa uniaxial muscle stress (52 MPa bulk modulus) and under a tendon
// stress 10x higher (K = 524 MPa), while the mixed (mean-dilatation / u-p)
// elements stay better conditioned than with 1e4 mu0.
// Volumetric form: kSimo1985, U = K/4 (J^2 - 1 - 2 ln J) (FEBio's "NIKE3D"
// pressure model; FEBio 4's own default is K/2 (ln J)^2). Density 1.06e-9 tonne/mm^3 (muscle), 1.12e-9 (tendon, aponeurosis).
inline constexpr double kPresetBulkToShear = 1000.0;
// Table 1 prints its Ogden constants without naming the convention; the
// reference (REFERENCE.md section 2) takes the classic form (mu0 = 0.052 MPa
// for the muscle), the default here. `table1_reading` reads the same numbers
// as another code's coefficients (FromOgdenConvention): kFebio (c_i, mu0 =
// 0.0456 MPa) or kAbaqus (mu_i, mu0 = 0.0913 MPa). The classic reading has
// mu_2 alpha_2 < 0 and is not strongly elliptic in plane-strain compression
// below a stretch of ~0.727 nor in uniaxial fibre tension above ~1.356; the
// FEBio and Abaqus readings are there (fem/ellipticity.h, fem/MATERIALS.md). K = 1000 mu0 of the reading used.
// Muscle: Ogden matrix (mu = 0.01522, 0.03846, 0.0376, -2e-5 MPa; alpha = 2,
// -2, 4, -4; mu0 = 0.052 MPa) + HGO fibers (k1 = 0.17763 MPa, k2 = -0.16091)
// + GWM active fiber stress with the given tau_max [MPa] (Kirchhoff measure).
Material MusclePreset(double tau_max = 0.3,
                      OgdenConvention table1_reading = OgdenConvention::kClassic);
// Tendon: Ogden (mu = 0.1522, 0.3846, 0.376, -2e-3 MPa; alpha = 2, -2, 4, -4;
// mu0 = 0.5236 MPa) + HGO fibers (k1 = 0.17763 MPa, k2 = -0.16091).
Material TendonPreset(OgdenConvention table1_reading = OgdenConvention::kClassic);
// Aponeurosis: Yeoh C10 = 30, C20 = 80, C30 = 800 N/cm^2 = 0.3, 0.8, 8 MPa (mu0 = 0.6 MPa).
Material AponeurosisPreset();

// Voigt helpers.
Vec6 ToVoigt(const Mat3& S);       // stress-like (no factor 2)
Mat3 FromVoigt(const Vec6& s);

}  // namespace cosim::fem
