// One triangle-surface type for cosim: what the surface readers return
// (fem/io/surface_reader.h), what rigid contact surfaces are made of
// (fem::RigidSurface in fem/contact.h adds a motion) and what the model
// builder (meshing/) repairs and remeshes.
//
// Units: whatever the source gives. The readers keep the file's units (DAS3
// bones are in metres, BodyParts3D in millimetres); FE models are in mm, so
// convert explicitly with Scaled() before using a surface in a model.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cosim::fem {

struct TriSurface {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  // 0-based vertex indices; counter-clockwise seen from outside for a closed
  // surface (the readers keep the file's winding).
  std::vector<std::array<int, 3>> triangles;
};

// Sum of triangle areas [unit^2].
double SurfaceArea(const TriSurface& s);
// Volume enclosed by a closed, outward-oriented surface (divergence theorem)
// [unit^3]; negative when the triangles wind inward.
double EnclosedVolume(const TriSurface& s);
// A copy with every vertex multiplied by `factor` (e.g. 1000 for m -> mm).
TriSurface Scaled(TriSurface s, double factor);
// A copy with every vertex mapped by X (p -> X p).
TriSurface Transformed(TriSurface s, const Eigen::Isometry3d& X);

}  // namespace cosim::fem
