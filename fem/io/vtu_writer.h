// VTU (VTK XML UnstructuredGrid) writer and a .pvd time-series writer for
// ParaView.
//
// File layout (default kAppendedRaw): little endian, header_type UInt64,
// uncompressed raw appended data; kBinary writes inline base64 instead,
// kBinaryZlib inline base64 of one zlib block per array
// (compressor="vtkZLibDataCompressor": the header [1, n, n, compressed size]
// and the block, each base64-encoded, for committed model files) and kAscii
// plain text (all valid XML). Points are the reference coordinates
// [mm] (Float64); cells VTK_TETRA (10) or VTK_QUADRATIC_TETRA (24).
// PointData: "displacement" (3 components, mm; use ParaView's Warp By Vector)
// when given, then the named point fields. CellData: "region" (Int32 region
// id), "fiber" (3, when the mesh has element fibers), then the named cell
// fields (1 scalar, 3 vector, 6 symmetric tensor xx yy zz xy yz xz, 9 full
// tensor). FieldData: one Int32 array "region_name:<name>" per region holding
// its id (read back by ReadVtu), and "TimeValue" in a series.
// A NaN or infinite value anywhere throws std::invalid_argument naming the
// field, the node / element and the component: NaN in output is a bug upstream.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fem/io/field.h"
#include "fem/mesh.h"
#include "fem/tri_surface.h"

namespace cosim::fem::io {

enum class VtuFormat { kAppendedRaw, kBinary, kBinaryZlib, kAscii };

// Writes one .vtu file (via a temporary file renamed into place).
// displacement: NumNodes() x 3 [mm], or an empty matrix for none.
// time: written as FieldData "TimeValue" when finite (pass NaN for none).
void WriteVtu(const std::string& path, const Mesh& mesh, const Eigen::MatrixXd& displacement,
              const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
              VtuFormat format = VtuFormat::kAppendedRaw, double time = std::nan(""));

// A triangle surface (e.g. a bone at its current pose) as a .vtu of
// VTK_TRIANGLE cells (points [mm]); time as in WriteVtu.
void WriteSurfaceVtu(const std::string& path, const TriSurface& surface,
                     VtuFormat format = VtuFormat::kAppendedRaw, double time = std::nan(""));

// One .vtu per output time, "<dir>/<basename>_<000000>.vtu", plus
// "<dir>/<basename>.pvd" listing them; the .pvd is rewritten (atomically)
// after every time, so an interrupted run still leaves a valid collection.
class VtuSeriesWriter {
 public:
  VtuSeriesWriter(std::string dir, std::string basename, VtuFormat format = VtuFormat::kAppendedRaw);

  // time [s]; returns the path of the .vtu written. `surfaces` (e.g. the
  // bones at their current pose) are written beside it as
  // "<basename>_<surface name>_<000000>.vtu" and listed in the same .pvd as
  // parts 1, 2, ... (ParaView shows them as blocks of one dataset); give the
  // same surfaces, in the same order, at every time.
  std::string Write(double time, const Mesh& mesh, const Eigen::MatrixXd& displacement,
                    const std::vector<Field>& point_fields, const std::vector<Field>& cell_fields,
                    const std::vector<TriSurface>& surfaces = {});

  std::string pvd_path() const;
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  const std::vector<std::vector<std::string>>& surface_files() const { return surface_files_; }
  // A resumed run: the series as it was at a checkpoint (entries() and
  // surface_files() then); the .pvd is rewritten to list exactly those, and
  // the next Write continues the numbering. Throws std::invalid_argument if
  // the sizes differ.
  void Restore(std::vector<std::pair<double, std::string>> entries,
               std::vector<std::vector<std::string>> surface_files);

 private:
  void WritePvd() const;

  std::string dir_;
  std::string basename_;
  VtuFormat format_;
  std::vector<std::pair<double, std::string>> entries_;  // time, file name relative to dir
  std::vector<std::vector<std::string>> surface_files_;   // per entry: surface file names
};

}  // namespace cosim::fem::io
