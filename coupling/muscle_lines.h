// Lines of action and lengths of FE muscle-tendon units (the study's
// measures, after its Methods):
//  * a coordinate s in [0, 1] along each MTU, from origin to insertion: the
//    Laplacian potential of the fibre field (fem/fiber_field.h) with s = 0
//    on the origin nodes and 1 on the insertion nodes, at element centroids;
//  * cross-sections: `sections` equal bins of s;
//  * fibre bundles: the MTU's elements split into `bundles` angular sectors
//    around its axis (principal direction of the element centroids) in the
//    reference configuration, chosen once;
//  * a line of action: the polyline through the volume-weighted centroids,
//    in the current configuration, of a bundle's elements in each section,
//    from the origin's centroid to the insertion's; the MTU line uses all of
//    its elements, and its length is the MTU length.
// Units: mm.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fem/model.h"

namespace cosim::coupling {

struct MuscleLines {
  std::string name;
  std::vector<int> elements;            // the MTU's elements
  std::vector<int> origin, insertion;   // node indices
  std::vector<double> element_s;        // per element of `elements`: s at the centroid
  std::vector<int> element_bundle;      // per element of `elements`: bundle index
  std::vector<double> element_volume;   // reference volume [mm^3]
  int sections = 20, bundles = 6;
  double reference_length = 0.0;        // MTU length at u = 0 [mm]
};

// The elements of muscle `name`'s MTU: every element connected through shared
// nodes to the elements of region `name`_belly (or, without one, of the regions
// named `name`_*). Muscles meshed as separate volumes are separate components, so
// a region shared by two MTUs (a tendon fusion zone) is split between them.
// Throws std::invalid_argument if no region is named after the muscle.
std::vector<int> MtuElements(const fem::Mesh& mesh, const std::string& name);

// elements: the MTU's elements (MtuElements); origin/insertion: its attachment
// nodes. Throws std::invalid_argument naming the muscle if a set is empty or the
// fibre-field solve fails.
MuscleLines MakeMuscleLines(const fem::Mesh& mesh, const std::string& name, const std::vector<int>& elements,
                            const std::vector<int>& origin, const std::vector<int>& insertion, int sections,
                            int bundles);

// The current line of one bundle (bundle = -1: the whole MTU), displacement u
// (3 per node, mm): origin centroid, one point per non-empty section,
// insertion centroid.
std::vector<Eigen::Vector3d> LineOfAction(const fem::Mesh& mesh, const MuscleLines& m, int bundle,
                                          const Eigen::VectorXd& u);
double PolylineLength(const std::vector<Eigen::Vector3d>& line);

// Distance from each point of `a` to the polyline `b`, mean and max [mm].
struct LineDistance {
  double mean = 0, max = 0;
};
LineDistance PolylineDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

// Distances from the vertices of surface A to the triangles of surface B
// (same topology, two configurations: u_a and u_b), mean and max [mm]: the
// study's envelope difference.
LineDistance SurfaceDistance(const fem::Mesh& mesh, const std::vector<fem::Facet>& facets,
                             const Eigen::VectorXd& u_a, const Eigen::VectorXd& u_b);

// min, 5 / 50 / 95 percentiles, max of values (empty: NaN).
struct Percentiles {
  double min = 0, p5 = 0, p50 = 0, p95 = 0, max = 0;
};
Percentiles ComputePercentiles(std::vector<double> values);

}  // namespace cosim::coupling
