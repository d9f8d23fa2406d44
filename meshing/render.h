// Pictures and ParaView files of a built model: a small software rasteriser
// (z-buffer, Lambert shading, lines for fibres) written as PNG with zlib, and a
// VTK PolyData (.vtp, ASCII) writer for surfaces.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fem/mesh.h"
#include "fem/tri_surface.h"

namespace cosim::meshing {

// An RGB image, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // 3 per pixel
};

// PNG (8-bit RGB, one IDAT, zlib). Throws std::runtime_error if unwritable.
void WritePng(const std::string& path, const Image& image);

// Renders the bones (grey), each MTU's boundary (one colour per MTU) and its
// fibres (dark segments at element centroids, about 1,500 of them) seen from
// the front (anterior), the side (lateral) and the back (posterior), side by
// side; curved Tet10 facets are drawn through their mid-edge nodes.
// R_GF rotates FE coordinates to OpenSim ground axes (X anterior, Y up, Z right).
void RenderModelPng(const std::string& path, const std::vector<fem::TriSurface>& bones, const fem::Mesh& mesh,
                    const std::vector<std::pair<int, int>>& mtu_elements, const Eigen::Matrix3d& R_GF,
                    int width = 1800, int height = 800);

// A deformed FE mesh coloured by an element field (e.g. fibre stretch), with the bones, seen
// from one or more sides, and a colour bar: the trial report's snapshots.
struct FieldImageOptions {
  int width = 1500, height = 520;
  // Colour range of the field; NaN: the values' min and max. Values outside are clamped.
  double lo = std::nan(""), hi = std::nan("");
  // Views side by side, each one of "anterior", "lateral" (from the right), "posterior",
  // "superior" (from above, anterior up); an unknown name is std::invalid_argument.
  std::vector<std::string> views = {"anterior", "lateral", "posterior"};
  bool colour_bar = true;  // viridis bar at the right with lo, hi and three ticks between
  // The box framed by every view [mm, FE frame]; NaN: the box of this mesh and the bones.
  // Give the same box to a series of pictures so that they share scale and centre.
  Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(std::nan("")), box_hi = Eigen::Vector3d::Constant(std::nan(""));
};

// Viridis-like colour of t in [0, 1] (clamped), RGB in [0, 1].
Eigen::Vector3d FieldColour(double t);

// Draws the boundary of `mesh` moved by `displacement` (NumNodes() x 3 [mm]; empty: the
// reference configuration), each facet in the colour of its element's value in
// `element_values` (NumElements() values; a non-finite value is drawn grey), and the
// `bones` (light grey, already at their current pose). R_GF as in RenderModelPng.
// Throws std::invalid_argument when the sizes do not match the mesh.
Image RenderFieldImage(const std::vector<fem::TriSurface>& bones, const fem::Mesh& mesh,
                       const Eigen::MatrixXd& displacement, const std::vector<double>& element_values,
                       const Eigen::Matrix3d& R_GF, const FieldImageOptions& options = {});

// ASCII VTK PolyData of a triangle surface.
void WriteVtp(const std::string& path, const fem::TriSurface& s);

}  // namespace cosim::meshing
