// Closed triangle surface of the level set {value = level} of a grid field by
// marching tetrahedra: every grid cube is split into the six tetrahedra of
// its Kuhn (Freudenthal) triangulation around the diagonal (0,0,0)-(1,1,1),
// which neighbouring cubes share face by face, so the surface is watertight
// and 2-manifold without the ambiguity tables of marching cubes
// (Treece, Prager & Gee 1999, Computers & Graphics 23:583). Triangles wind
// counter-clockwise seen from outside (value > level).
#pragma once

#include "fem/tri_surface.h"
#include "meshing/implicit.h"

namespace cosim::meshing {

// Nodes with value exactly equal to `level` count as outside, so every
// crossing lies strictly inside a grid edge.
fem::TriSurface ExtractIsosurface(const Grid& g, double level);

}  // namespace cosim::meshing
