// Cleaning and checking triangle surfaces (fem::TriSurface) before they are
// rebuilt: merge split vertices, drop degenerate triangles and zero-volume
// pieces, and measure what is wrong (open edges, non-manifold edges,
// inconsistent winding, genus per piece).
//
// Units: those of the surface (the model builder works in mm).
#pragma once

#include <string>
#include <vector>

#include "fem/tri_surface.h"

namespace cosim::meshing {

using fem::TriSurface;

// One connected piece (triangles sharing edges) of a surface.
struct SurfacePiece {
  int triangles = 0;
  int vertices = 0;
  int edges = 0;
  int open_edges = 0;          // edges used by one triangle
  int nonmanifold_edges = 0;   // edges used by more than two triangles
  int misoriented_edges = 0;   // edges whose two triangles traverse them the same way
  double volume = 0.0;         // enclosed (signed; outward winding > 0) [unit^3]
  double area = 0.0;           // [unit^2]
  int genus = 0;               // (2 - V + E - F) / 2 for a closed manifold piece, else -1
  bool Closed() const { return open_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0; }
};

struct SurfaceCheck {
  std::vector<SurfacePiece> pieces;  // largest |volume| first
  int merged_vertices = 0;           // vertices merged into others
  int degenerate_triangles = 0;      // dropped (repeated vertex or zero area)
  int duplicate_triangles = 0;       // dropped (same three vertices as another)
  double volume = 0.0;               // signed volume of all pieces [unit^3]
  std::string Summary() const;       // one line per piece
};

// Merges vertices closer than `tolerance` [unit] (grid hashing), removes
// triangles with a repeated vertex, zero area or duplicating another, and
// unused vertices. Counts go into *check when given.
TriSurface CleanSurface(const TriSurface& in, double tolerance, SurfaceCheck* check = nullptr);

// Splits a cleaned surface into edge-connected pieces and measures each.
SurfaceCheck CheckSurface(const TriSurface& s);

// The pieces of `s` whose |volume| is at least `min_fraction` of the largest
// piece's (drops zero-volume slivers and specks). Pieces are returned as one
// surface.
TriSurface KeepLargePieces(const TriSurface& s, double min_fraction);

// Piece index per triangle (edge connectivity), and the number of pieces.
std::vector<int> TrianglePieces(const TriSurface& s, int* num_pieces);

// Per-triangle quality: minimum angle [deg] and edge lengths.
struct TriangleQuality {
  double min_angle_deg = 180.0, max_angle_deg = 0.0;
  double mean_edge = 0.0, min_edge = 0.0, max_edge = 0.0;
  int below_10_deg = 0;  // triangles with a minimum angle below 10 degrees
};
TriangleQuality MeasureTriangles(const TriSurface& s);

}  // namespace cosim::meshing
