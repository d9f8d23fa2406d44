// Quality tetrahedral meshes of closed surfaces with TetGen 1.5 (Si 2015,
// ACM TOMS 41(2):11; Debian libtet1.5, AGPL-3.0: this is why it lives in
// cosim::meshing and never in cosim::fem), and the quality measures reported
// for them.
//
// Bounds requested from TetGen (-q): radius-edge ratio <= radius_edge and
// dihedral angles >= min_dihedral_deg, then its mesh optimisation (-O, edge/face
// flips and vertex smoothing, which removes most slivers). TetGen meets the
// radius-edge bound except next to the input surface; the achieved minimum
// dihedral angle is measured, not assumed (MeasureTets).
//
// Units: mm.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fem/mesh.h"
#include "fem/tri_surface.h"

namespace cosim::meshing {

struct TetMeshOptions {
  double radius_edge = 1.5;       // maximum circumradius / shortest edge
  double min_dihedral_deg = 15.0;  // requested minimum dihedral angle [deg]
  double max_volume = 0.0;        // maximum element volume [mm^3], 0 = none
  int optimisation_level = 7;     // TetGen -O level (0-10)
  bool keep_surface = false;      // -Y: no Steiner points on the input surface
};

struct TetQuality {
  int elements = 0, nodes = 0;
  double volume = 0;                 // [mm^3]
  double min_dihedral_deg = 180, max_dihedral_deg = 0;
  double max_radius_edge = 0, mean_radius_edge = 0;
  int dihedral_below_5 = 0, dihedral_below_10 = 0;  // elements
  double min_edge = 0, mean_edge = 0;               // [mm]
};

// Tet4 mesh of the volume inside `surface` (closed, outward). Throws
// std::runtime_error naming the surface when TetGen fails (self-intersecting
// or open input). Elements are positively oriented (fem::SignedVolume > 0).
fem::Mesh Tetrahedralise(const fem::TriSurface& surface, const TetMeshOptions& options);

// Triangles of `surface` that intersect another one with which they share no
// vertex (an edge of one crosses the other; grid broad phase). The Debian
// TetGen 1.5.0 crashes instead of failing when asked to mesh a
// self-intersecting surface, and its own -d check can take minutes, so
// Tetrahedralise checks with this first. Sorted indices.
std::vector<int> SelfIntersectingTriangles(const fem::TriSurface& surface);

// Sliver removal after TetGen (Tet4): (1) tetrahedra with a dihedral angle
// below threshold_deg that have two or more faces on the boundary are peeled
// off (a flat tetrahedron lying on the surface; the volume it takes away is
// reported); (2) each interior node of a remaining sliver is moved to the
// centroid of its neighbours when that raises the smallest dihedral angle of
// its ball of tetrahedra (and keeps every element positive), a few sweeps.
struct SliverReport {
  int peeled = 0, smoothed_nodes = 0, remaining = 0;
  double peeled_volume = 0;  // [mm^3]
};
SliverReport RemoveSlivers(fem::Mesh* tet4, double threshold_deg, int sweeps = 5);

// Quality of the corner tetrahedra of a mesh (Tet4 or Tet10).
TetQuality MeasureTets(const fem::Mesh& mesh);
// Of elements e in [first, last).
TetQuality MeasureTets(const fem::Mesh& mesh, int first, int last);

// Minimum dihedral angle of a tetrahedron [deg], and its circumradius over
// its shortest edge (1 / sqrt(... ) = 0.612 for the regular tetrahedron).
double MinDihedralDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& d, double* max_dihedral_deg = nullptr);
double RadiusEdgeRatio(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& d);

// Smallest over largest det J of a Tet10 (or Tet4) element sampled at its
// corners, mid-edge points, centroid and stiffness quadrature points; <= 0 when
// the element is inverted somewhere (a straight-sided element gives 1).
double JacobianRatio(const fem::Mesh& mesh, int e);

// Volume of element e with its own (curved, for Tet10) geometry: the integral
// of det J, exact for Tet10 (det J is a cubic; a degree-3 rule) [mm^3].
double CurvedVolume(const fem::Mesh& mesh, int e);

// Curved Tet10 boundary. Straight Tet10 edges are chords of the smooth surface
// they approximate: on a surface of radius R an edge of length L sags
// L^2 / (8 R) inwards, which for a muscle wrapped around the humeral head cuts
// into the bone unless the edges are short. This moves the mid-edge node of
// every boundary edge of `elements` onto the surface (target(chord midpoint)),
// so that the quadratic edge interpolates it (error O(L^3)). A move is taken
// back by halves (1, 1/2, 1/4, 0) until every element around the node keeps
// JacobianRatio >= min_ratio; where one is held back, the interior mid-edge
// nodes of its elements take half of the mean boundary displacement (if that
// keeps them valid) and the move is tried again. Deterministic (nodes in index
// order).
struct CurveReport {
  int edges = 0;            // boundary mid-edge nodes considered
  int full = 0, partial = 0, kept = 0;
  int blended = 0;          // interior mid nodes moved to make room
  double max_move = 0;      // [mm]
  double min_ratio = 1;     // smallest JacobianRatio of the elements touched
};
CurveReport CurveBoundaryEdges(fem::Mesh* tet10, const std::vector<int>& elements,
                               const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& target,
                               double min_ratio = 0.2);

}  // namespace cosim::meshing
