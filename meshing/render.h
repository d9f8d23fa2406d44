// Pictures and ParaView files of a built model: a small software rasteriser
// (z-buffer, Lambert shading, lines for fibres) written as PNG with zlib, and a
// VTK PolyData (.vtp, ASCII) writer for surfaces.
#pragma once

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

// ASCII VTK PolyData of a triangle surface.
void WriteVtp(const std::string& path, const fem::TriSurface& s);

}  // namespace cosim::meshing
