// Triangle-surface readers for rigid contact surfaces (bones, implants):
// STL (ASCII and binary), Wavefront OBJ (v / f, polygons fan-triangulated,
// negative indices), VTK XML PolyData .vtp (Points + Polys; DataArray
// formats ascii, binary (base64) and appended (raw or base64), header_type
// UInt32 / UInt64, vtkZLibDataCompressor or none, LittleEndian/BigEndian).
// STL vertices are merged when bitwise equal (STL stores each triangle's
// corners separately). Units are the file's (cosim models use mm).
// Errors: MeshError naming the file and the line / byte offset / XML element
// and the offending value.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "fem/tri_surface.h"

namespace cosim::fem::io {

// The one triangle-surface type (fem/tri_surface.h); the readers leave its
// name empty and keep the file's winding and units.
using TriSurface = fem::TriSurface;

// By extension (.stl, .obj, .vtp; case-insensitive).
TriSurface ReadSurface(const std::string& path);
TriSurface ParseStl(std::string_view bytes, const std::string& source);
TriSurface ParseObj(std::string_view text, const std::string& source);
TriSurface ParseVtp(std::string_view bytes, const std::string& source);

}  // namespace cosim::fem::io
