// Isotropic surface remeshing after Botsch & Kobbelt (2004), "A remeshing
// approach to multiresolution modeling", Symp. Geometry Processing: per
// iteration split edges longer than 4/3 L, collapse edges shorter than 4/5 L
// (link condition, no long edges, no normal flips), flip edges towards
// valence 6, tangential (area-weighted) relaxation, and projection of every
// vertex back onto the reference surface (a callback: in the model builder
// the zero level of the smoothed implicit field). Closed 2-manifold input
// only. Then a volume correction moves all vertices along their normals by a
// uniform offset so the enclosed volume matches a target.
//
// Units: lengths in the surface's units (mm).
#pragma once

#include <functional>

#include "fem/tri_surface.h"

namespace cosim::meshing {

struct RemeshOptions {
  double target_edge = 2.0;  // L [mm]
  int iterations = 10;
  double relaxation = 0.5;   // tangential smoothing step (0..1)
  // Optional sizing field: target edge at a point [mm] (e.g. a fraction of the
  // local thickness, so that thin sheets are not crossed by long edges);
  // evaluated per vertex once per iteration, an edge uses the mean of its ends.
  // Empty: target_edge everywhere.
  std::function<double(const Eigen::Vector3d&)> sizing;
};

// Maps a point near the reference surface onto it.
using Projector = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

// Throws std::invalid_argument when the input is not a closed 2-manifold.
fem::TriSurface IsotropicRemesh(const fem::TriSurface& in, const RemeshOptions& options,
                                const Projector& project);

// Splits every edge of the listed triangles at its (projected) midpoint, then
// relaxes and projects the vertices around them: the local repair of
// self-intersections found after remeshing.
void RefineTriangles(fem::TriSurface* s, const std::vector<int>& triangles, const Projector& project);

// Untangles the neighbourhood (rings rings) of the listed triangles: a few
// uniform Laplacian steps of those vertices, each followed by projection.
void SmoothAround(fem::TriSurface* s, const std::vector<int>& triangles, int rings, int steps, const Projector& project);

// Offsets every vertex along its (area-weighted) normal by a uniform distance
// until EnclosedVolume equals target_volume [mm^3] (a few Newton steps with
// dV/d(offset) = area). Returns the total offset [mm].
// weight (optional, in [0, 1] per vertex position): vertices with weight 0 stay
// (e.g. where a muscle lies against a bone at the prescribed gap); the offset
// is scaled so that the weighted area gives the volume change.
double CorrectVolume(fem::TriSurface* s, double target_volume, int steps = 4,
                     const std::function<double(const Eigen::Vector3d&)>& weight = {});

}  // namespace cosim::meshing
