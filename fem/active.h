// Active fiber stress law of Guccione, Waldman & McCulloch (1993), as used by
// LS-DYNA *MAT_295 (ACTYPE = 1) without its twitch (time) term:
//
//   T(Ca, lambda) = tau_max * Ca^n / (Ca^n + Ca50(lambda)^n)
//   Ca50(lambda)  = Ca_max / sqrt(exp(b (lambda L - l0)) - 1)
//   T = 0 when lambda L <= l0 (no overlap of the filaments),
//
// lambda: fiber stretch [-]; L: sarcomere length in the reference state [um];
// l0: sarcomere length below which no active tension develops [um];
// Ca: intracellular calcium concentration [umol/L], driven by the normalised
// excitation a in [0, 1] as Ca = a * Ca_max.
//
// Evaluated in a cancellation-free form: with e = exp(b (lambda L - l0)) - 1,
//   (Ca / Ca50)^n = (Ca / Ca_max)^n e^(n/2) =: q,   T = tau_max q / (1 + q).
// T is C^1 in lambda at lambda L = l0 for n > 2 (q ~ e^(n/2)).
//
// Reference parameter set (study, Table 1): Ca_max = 15 umol/L, n = 8, b = 1.6,
// L = 3 um, l0 = 1.59 um. tau_max is calibrated per muscle (specific tension of
// human muscle is commonly 0.225-0.35 MPa).
#pragma once

namespace cosim::fem {

struct GwmActive {
  double tau_max = 0.0;   // maximal active stress [MPa]
  double ca_max = 15.0;   // peak intracellular calcium concentration [umol/L]
  double n = 8.0;         // Hill coefficient [-]
  double b = 1.6;         // shape of the length dependence of Ca50 [1/um]
  double L = 3.0;         // sarcomere length at lambda = 1 [um]
  double l0 = 1.59;       // sarcomere length with zero active tension [um]

  // Calcium at which half of tau_max develops [umol/L]; +infinity when
  // lambda L <= l0.
  double Ca50(double lambda) const;
  // Active stress T [MPa] for calcium ca [umol/L] (ca <= 0 gives 0) and fiber
  // stretch lambda [-].
  double ActiveStress(double ca, double lambda) const;
  // dT/dlambda [MPa] at fixed ca.
  double dActiveStressDLambda(double ca, double lambda) const;
  // Convenience: the same with Ca = activation * ca_max, activation in [0, 1].
  double StressFromActivation(double activation, double lambda) const {
    return ActiveStress(activation * ca_max, lambda);
  }
  double dStressFromActivationDLambda(double activation, double lambda) const {
    return dActiveStressDLambda(activation * ca_max, lambda);
  }
  // Throws std::invalid_argument naming the field and value when a parameter
  // is non-finite or out of range (tau_max < 0, ca_max <= 0, n <= 0, L <= 0).
  void Validate() const;
};

// Hill's force-velocity relation (Hill 1938), an optional factor on the
// active stress: T = T_gwm(Ca, lambda) f(r), with r = d lambda / dt the fibre
// stretch rate [1/s] (reference fibre lengths per second; r < 0 shortening).
// With x = r / v_max:
//   shortening, -1 < x <= 0:  f = (1 + x) / (1 - x / k)   (Hill's hyperbola,
//                             k = a / F0, f = 0 at the maximal shortening rate);
//   x <= -1:                  f = 0;
//   lengthening, x > 0:       f = e - (e - 1) / (1 + s x),  s = (1 + 1/k) / (e - 1)
//                             (rises to the eccentric plateau e with the slope
//                             of the shortening branch at x = 0: f is C^1).
// f(0) = 1: an isometric (or static, dt = 0) state has the GWM stress.
// Defaults after Zajac (1989): v_max = 10 lengths/s, k = 0.25; e = 1.5
// (eccentric forces of 1.4-1.8 F0 are reported; Katz 1939, Joyce et al. 1969).
// In a quasi-static step from t_n to t_n+1 the rate is the backward
// difference r = (lambda - lambda_n) / dt, which adds T_gwm f'(r) / dt to the
// fibre's stiffness dT/dlambda: the viscosity that keeps the incremental
// problem strongly elliptic where the plateau of the GWM stress (T' ~ 0, a
// Kirchhoff stress that does not grow with stretch) is not (fem/MATERIALS.md).
struct HillForceVelocity {
  bool enabled = false;
  double v_max = 10.0;          // maximal shortening rate [1/s]
  double curvature = 0.25;      // Hill's a / F0 [-]
  double eccentric_max = 1.5;   // f for fast lengthening [-]
  double Factor(double rate) const;   // f(r) [-]
  double dFactor(double rate) const;  // df/dr [s]
  // Throws std::invalid_argument naming the field unless v_max > 0,
  // curvature > 0 and eccentric_max > 1 (all finite).
  void Validate() const;
};

}  // namespace cosim::fem
