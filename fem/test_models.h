// Small model builders shared by the fem tests: a neo-Hookean material and a
// one-material model with a unit ramp curve (curve 0: 0 -> 1 over t in [0, 1]).
#pragma once

#include <utility>

#include "fem/model.h"

namespace cosim::fem::test_models {

// Uncoupled neo-Hookean, shear modulus mu and bulk modulus K [MPa], density [tonne/mm^3].
inline Material NeoHookeanMaterial(double mu, double K, double density = 1e-9) {
  Material m;
  m.name = "nh";
  m.parts = {NeoHookean{mu}};
  m.volumetric.K = K;
  m.density = density;
  return m;
}

inline Model MakeModel(Mesh mesh, const Material& mat) {
  Model m;
  m.mesh = std::move(mesh);
  m.materials = {mat};
  m.region_material = {0};
  m.curves.push_back(LoadCurve{"ramp", {0.0, 1.0}, {0.0, 1.0}});
  return m;
}

}  // namespace cosim::fem::test_models
