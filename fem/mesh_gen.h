// Small structured tetrahedral mesh generators for tests, benchmarks and
// examples: a box split into hexahedral cells, each cut into 6 tetrahedra
// along its main diagonal (Kuhn/Freudenthal triangulation, conforming), then
// optionally mapped by a function of the unit-cube coordinates.
#pragma once

#include <functional>

#include "fem/mesh.h"

namespace cosim::fem {

// Maps unit-cube coordinates s in [0,1]^3 to physical coordinates [mm].
using CubeMap = std::function<Eigen::Vector3d(const Eigen::Vector3d& s)>;

// nx*ny*nz cells, Tet4 (upgrade with UpgradeToTet10). One region "solid".
// Node and facet sets of the six faces of the unit cube, named
// "xmin" "xmax" "ymin" "ymax" "zmin" "zmax" (before mapping).
Mesh MakeMappedBox(int nx, int ny, int nz, const CubeMap& map);

// Box [0,lx] x [0,ly] x [0,lz] [mm].
Mesh MakeBox(int nx, int ny, int nz, double lx, double ly, double lz);

// Cook's membrane, 3D: the trapezoid (0,0), (48,44), (48,60), (0,44) [mm] in
// x-y, extruded over [0, thickness] in z. n cells along each in-plane edge,
// nz through the thickness. "xmin" is the clamped edge, "xmax" the loaded one.
Mesh MakeCooksMembrane(int n, int nz, double thickness);

// Circular cylinder of radius r and length l along z (square-to-disk map of
// the box, so "xmin".."ymax" together form the lateral surface, "zmin" and
// "zmax" the ends).
Mesh MakeCylinder(int n_cross, int n_axial, double radius, double length);

// Graded 1-D coordinate for mapped meshes, s in [0, 1] -> [0, L] [mm] over n
// cells: `core` uniform cells of size core_len / core up to core_len (e.g. a
// contact zone), then cells growing geometrically to L (ratio by bisection).
// core <= 0: the quadratic grading L s^2.
double GradedCoordinate(double s, int n, int core, double core_len, double L);

}  // namespace cosim::fem
