// Muscle fibre directions from a Laplacian flow (after Choi & Blemker 2013,
// PLoS ONE 8:e77576; the shoulder study computes its fibres the same way):
// in the volume of one muscle-tendon unit solve
//     div grad phi = 0,
//     phi = 0 on the origin (inflow) nodes, phi = 1 on the insertion (outflow) nodes,
//     grad phi . n = 0 (slip, zero flux) on the rest of the boundary (natural),
// with the mesh's own shape functions (Tet4 linear, Tet10 quadratic) and a
// sparse Cholesky solve (CHOLMOD, fem::LinearSolver), and take the fibre as
// the normalised gradient grad phi / |grad phi|, which runs from origin to
// insertion.
//
// Units: phi is dimensionless; coordinates in mm, |grad phi| in 1/mm.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/mesh.h"

namespace cosim::fem {

struct FiberField {
  // Per mesh node: phi in [0, 1] on the nodes of `elements`, NaN elsewhere.
  std::vector<double> potential;
  // Per element of `elements` (same order): the unit gradient at the
  // element's centroid, and at each point of StiffnessRule(mesh.element_type).
  std::vector<Eigen::Vector3d> element_fiber;
  std::vector<Eigen::Vector3d> point_fiber;  // elements.size() * points
  double min_gradient = 0.0;  // smallest non-zero |grad phi| at a point [1/mm]
  // Elements whose nodes all carry the same Dirichlet value (an element lying
  // entirely in an attachment area) have grad phi = 0: they take the mean
  // fibre of the elements sharing a node with them. Their count:
  int filled_elements = 0;
};

// elements: the elements of one volume (0-based, e.g. the elements of one
// MTU). inflow / outflow: node indices (nodes of those elements). Throws
// std::invalid_argument naming `what` when a set is empty, the sets overlap,
// an index is out of range, or the gradient vanishes at a point (a volume not
// connected to both sets; an element inside one attachment area is filled from its
// neighbours, see filled_elements). The solve is deterministic.
FiberField ComputeFiberField(const Mesh& mesh, const std::vector<int>& elements,
                             const std::vector<int>& inflow, const std::vector<int>& outflow,
                             const std::string& what = "fiber field");

// Writes the field into mesh->element_fiber and mesh->point_fiber for those
// elements (allocating both for the whole mesh, +x where nothing was set).
void AssignFibers(const FiberField& field, const std::vector<int>& elements, Mesh* mesh);

}  // namespace cosim::fem
