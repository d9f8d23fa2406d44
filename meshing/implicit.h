// Implicit (level-set) representation of closed surfaces on a regular grid:
// the route that rebuilds a surface whatever its defects (self-intersections,
// handles, slivers). An inside test per grid node (ray parity along x, y and z,
// majority vote, so that a few self-intersecting triangles only flip isolated
// votes), an exact Euclidean distance transform of that mask (Felzenszwalb &
// Huttenlocher 2012, Theory of Computing 8:415) giving a signed distance, and a
// separable Gaussian smoothing. Negative = inside.
//
// Units: lengths in the surface's units (mm in the model builder); the field
// has the units of length.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fem/tri_surface.h"

namespace cosim::meshing {

struct Grid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // position of node (0,0,0) [mm]
  double h = 1.0;                                    // node spacing [mm]
  std::array<int, 3> n{0, 0, 0};                     // nodes per axis
  std::vector<float> value;                          // per node, x fastest [mm]

  size_t Index(int i, int j, int k) const {
    return static_cast<size_t>(i) + static_cast<size_t>(n[0]) * (static_cast<size_t>(j) + static_cast<size_t>(n[1]) * k);
  }
  size_t Size() const { return static_cast<size_t>(n[0]) * n[1] * n[2]; }
  Eigen::Vector3d Node(int i, int j, int k) const { return origin + h * Eigen::Vector3d(i, j, k); }
  // Trilinear interpolation; outside the grid: the value at the nearest grid
  // point plus the distance to it (grids are padded so their rim is outside).
  double Sample(const Eigen::Vector3d& p) const;
  // Central-difference gradient of Sample (step h/2).
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p) const;
};

// A grid covering [lo, hi] plus `pad` [mm] on every side, spacing h [mm],
// values set to `fill`. The origin is offset by an irrational fraction of h
// so that grid rays do not run exactly through the vertices of surfaces
// given on round coordinates.
Grid MakeGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double h, double pad, float fill);

// 1 at grid nodes inside the closed surface s: a node is inside when at least
// two of the three axis-parallel rays through it cross s an odd number of
// times below the node.
std::vector<uint8_t> InsideMask(const fem::TriSurface& s, const Grid& g);

// Signed distance to the boundary between inside and outside nodes of `mask`
// (exact Euclidean distance transform, minus half a node spacing, so that the
// zero level runs between the nodes) [mm]; written into g->value.
void SignedDistanceFromMask(const std::vector<uint8_t>& mask, Grid* g);

// Separable Gaussian smoothing of g->value, standard deviation sigma [mm]
// (kernel truncated at 3 sigma; borders clamp).
void GaussianSmooth(Grid* g, double sigma);

// Volume of {value < level} estimated per node from the signed-distance-like
// field (occupancy clamp(0.5 - (v - level)/h, 0, 1)) [mm^3].
double LevelVolume(const Grid& g, double level);

}  // namespace cosim::meshing
