// Simple-muscle geometries for the study's verification experiments
// (REFERENCE.md section 1, "simple-muscle checks"): a fusiform (spindle)
// muscle-tendon unit and a homogeneous circular cylinder, both as QUARTER
// models (x >= 0, y >= 0) along the z axis, quadratic tetrahedra (Tet10,
// the locking-free P2/P0 element of fem/element.h).
//
// Units: mm. Built with fem::MakeMappedBox from a map of the unit cube: the
// square [0,1]^2 goes to the quarter disk by the square-to-disk map of
// fem::MakeCylinder restricted to one quadrant, so the cube faces s0 = 0 and
// s1 = 0 become the symmetry planes x = 0 and y = 0.
//
// Node sets (besides the box's "xmin".."zmax"):
//   "sym_x"     nodes on the plane x = 0   (symmetry: u_x = 0)
//   "sym_y"     nodes on the plane y = 0   (symmetry: u_y = 0)
//   "origin"    the end z = 0
//   "insertion" the end z = length
//   "lateral"   the outer (curved) surface
// Facet sets: "lateral" (outer surface), "origin", "insertion".
#pragma once

#include "fem/mesh.h"

namespace cosim::experiments {

// Spindle: tendon cylinders of radius tendon_radius at both ends, a belly whose
// radius rises smoothly (C1) to belly_radius at mid-length:
//   R(z) = R_t + (R_b - R_t) cos^2(pi (z - L/2) / L_b),  |z - L/2| <= L_b/2,
// with L_b = length - 2 tendon_length; R(z) = R_t in the tendons.
// Regions: 0 "muscle" (belly), 1 "tendon" (both ends). Fibers follow the
// meridians of the surfaces of revolution r/R(z) = const:
//   a0 ~ (x R'(z)/R(z), y R'(z)/R(z), 1), evaluated at each element centroid.
struct SpindleGeometry {
  double length = 100.0;        // rest length clamp to clamp L0 [mm]
  double tendon_length = 8.0;   // length of each tendon end [mm]
  double belly_radius = 20.0;   // maximal radius at mid-length [mm]
  double tendon_radius = 18.0;  // radius of the tendon ends [mm]
  int n_cross = 4;              // cells across each quarter-disk edge [-]
  int n_tendon = 1;             // cells along each tendon [-]
  int n_belly = 16;             // cells along the belly [-]
  // Throws std::invalid_argument naming the field and value if not usable.
  void Validate() const;
};

// Radius of the spindle at axial position z [mm] (0 <= z <= length).
double SpindleRadius(const SpindleGeometry& g, double z);
// dR/dz [-].
double SpindleRadiusSlope(const SpindleGeometry& g, double z);
// Reference cross-section area of the full (not quarter) muscle at mid-length [mm^2].
double SpindleBellyArea(const SpindleGeometry& g);

fem::Mesh MakeSpindleQuarter(const SpindleGeometry& g);
// Half spindle (x >= 0, all y) for the transverse-loading experiment: the
// plane x = 0 is the symmetry plane that contains the axis and the
// indentation direction (y). Node sets "sym_x", "origin", "insertion",
// "lateral"; facet sets "lateral", "origin", "insertion". 2 n_cross cells
// across y, n_cross across x.
fem::Mesh MakeSpindleHalf(const SpindleGeometry& g);

// Homogeneous cylinder, one region 0 "muscle", all fibers axial (0, 0, 1).
struct CylinderGeometry {
  double radius = 10.0;   // [mm]
  double length = 40.0;   // [mm]
  int n_cross = 2;        // cells across each quarter-disk edge [-]
  int n_axial = 4;        // cells along z [-]
  void Validate() const;
};

fem::Mesh MakeCylinderQuarter(const CylinderGeometry& g);

// Reference volume of a mesh [mm^3] (sum of corner-tetrahedron volumes; exact
// for straight-edged Tet10 as produced here).
double MeshVolume(const fem::Mesh& mesh);

}  // namespace cosim::experiments
