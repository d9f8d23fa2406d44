// Piecewise load curves: value(t) from (time, value) points.
#pragma once

#include <string>
#include <vector>

namespace cosim::fem {

// Between points t_i < t < t_i+1 (h = t_i+1 - t_i, s = (t - t_i)/h):
//   kLinear:          v_i + s (v_i+1 - v_i)
//   kStep:            v_i     (cosim: holds the previous point's value)
//   kSmooth:          C1 monotone cubic Hermite (Fritsch-Carlson slopes; cosim's own)
//   kFebioStep:       v_i+1   (FEBio STEP: the next point's value; v_0 at t_0 only)
//   kFebioSmooth:     FEBio SMOOTH (FECore/PointCurve.cpp): 2 points linear; 3 points the
//                     quadratic through them; >= 4 points the quadratic through the first
//                     (last) three on the first (last) interval, elsewhere the linear blend
//                     (1 - s) q_i-1 + s q_i of the quadratics through points (i-1, i, i+1) and
//                     (i, i+1, i+2). C0 at the points, not C1.
//   kFebioSmoothStep: FEBio SMOOTH STEP: v_i + (v_i+1 - v_i) s^3 (10 - 15 s + 6 s^2)
// At a point t = t_i every form gives v_i, except kFebioStep (v_i+1 for interior points).
//
// Outside [t_0, t_N] (FEBio's <extend>, same definitions; D = t_N - t_0):
//   kConstant:     v_0 before, v_N after.
//   kExtrapolate:  step forms: constant. kLinear: the line through the first (last) two
//                  points. kSmooth: the end tangent (= the end interval's secant) line.
//                  kFebioSmooth: FEBio's secant over d = D/1000 from the end point,
//                  v_0 + (t - t_0) (value(t_0 + d) - v_0)/d (and alike at t_N).
//   kRepeat:       value(t - k D), k the integer moving t into (t_0, t_N] after the end
//                  and [t_0, t_N) before the start (FEBio subtracts / adds D until inside).
//   kRepeatOffset: as kRepeat plus k (v_N - v_0).
// A single point gives v_0 everywhere.
struct LoadCurve {
  enum class Interpolation { kLinear, kStep, kSmooth, kFebioStep, kFebioSmooth, kFebioSmoothStep };
  enum class Extend { kConstant, kExtrapolate, kRepeat, kRepeatOffset };
  std::string name;
  std::vector<double> time;   // strictly increasing [s]
  std::vector<double> value;  // same length
  Interpolation interpolation = Interpolation::kLinear;
  Extend extend = Extend::kConstant;
  double operator()(double t) const;
  // Throws std::invalid_argument naming the curve if empty, unsorted or not finite.
  void Validate() const;

 private:
  double Inside(double t) const;  // t_0 <= t <= t_N
};

}  // namespace cosim::fem
