#include "meshing/render.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <zlib.h>

#include "fem/io/vtk_codec.h"

namespace cosim::meshing {
namespace {

void Put32(std::string* s, uint32_t v) {
  for (int k = 3; k >= 0; --k) s->push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}

void Chunk(std::string* out, const char* type, const std::string& data) {
  Put32(out, static_cast<uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  out->append(body);
  Put32(out, static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

struct Canvas {
  Image img;
  std::vector<float> z;
  Canvas(int w, int h) {
    img.width = w;
    img.height = h;
    img.rgb.assign(3 * static_cast<size_t>(w) * h, 255);
    z.assign(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  }
  void Pixel(int x, int y, float depth, const Eigen::Vector3d& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    const size_t i = static_cast<size_t>(y) * img.width + x;
    if (depth >= z[i]) return;
    z[i] = depth;
    for (int k = 0; k < 3; ++k) img.rgb[3 * i + k] = static_cast<unsigned char>(std::clamp(c[k], 0.0, 1.0) * 255);
  }
};

// View: screen x right, y down, depth away from the viewer. p: 3D point in
// view coordinates (x right, y up, z towards the viewer) [mm].
struct View {
  Eigen::Matrix3d R;  // view <- FE
  Eigen::Vector3d centre;
  double scale;
  int ox, oy;
  Eigen::Vector3d Screen(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = R * (p - centre);
    return {ox + scale * v.x(), oy - scale * v.y(), -v.z()};
  }
};

void Triangle(Canvas& c, const View& v, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& d,
              const Eigen::Vector3d& colour) {
  const Eigen::Vector3d n = (v.R * (b - a)).cross(v.R * (d - a));
  if (n.norm() == 0) return;
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.5, 1.0).normalized();
  const double shade = 0.35 + 0.65 * std::abs(n.normalized().dot(light));
  const Eigen::Vector3d col = colour * shade;
  const Eigen::Vector3d p0 = v.Screen(a), p1 = v.Screen(b), p2 = v.Screen(d);
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p0.x(), p1.x(), p2.x()}))));
  const int x1 = std::min(c.img.width - 1, static_cast<int>(std::ceil(std::max({p0.x(), p1.x(), p2.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p0.y(), p1.y(), p2.y()}))));
  const int y1 = std::min(c.img.height - 1, static_cast<int>(std::ceil(std::max({p0.y(), p1.y(), p2.y()}))));
  const double det = (p1.x() - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (p1.y() - p0.y());
  if (std::abs(det) < 1e-12) return;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double l1 = ((px - p0.x()) * (p2.y() - p0.y()) - (p2.x() - p0.x()) * (py - p0.y())) / det;
      const double l2 = ((p1.x() - p0.x()) * (py - p0.y()) - (px - p0.x()) * (p1.y() - p0.y())) / det;
      const double l0 = 1 - l1 - l2;
      if (l0 < 0 || l1 < 0 || l2 < 0) continue;
      c.Pixel(x, y, static_cast<float>(l0 * p0.z() + l1 * p1.z() + l2 * p2.z()), col);
    }
}

void Line(Canvas& c, const View& v, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& colour) {
  const Eigen::Vector3d p = v.Screen(a), q = v.Screen(b);
  const int n = static_cast<int>(std::ceil(std::max(std::abs(q.x() - p.x()), std::abs(q.y() - p.y())))) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const Eigen::Vector3d s = p + t * (q - p);
    // Slightly in front so that fibres inside a thin muscle still show at its surface.
    for (int dx = 0; dx < 2; ++dx)
      c.Pixel(static_cast<int>(s.x()) + dx, static_cast<int>(s.y()), static_cast<float>(s.z() - 4.0), colour);
  }
}

}  // namespace

void WritePng(const std::string& path, const Image& im) {
  std::string raw;
  raw.reserve(static_cast<size_t>(im.height) * (1 + 3 * im.width));
  for (int y = 0; y < im.height; ++y) {
    raw.push_back(0);  // filter: none
    raw.append(reinterpret_cast<const char*>(im.rgb.data()) + static_cast<size_t>(y) * 3 * im.width, 3 * im.width);
  }
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  Put32(&ihdr, static_cast<uint32_t>(im.width));
  Put32(&ihdr, static_cast<uint32_t>(im.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, no filter, no interlace
  Chunk(&png, "IHDR", ihdr);
  Chunk(&png, "IDAT", fem::io::ZlibCompress(raw));
  Chunk(&png, "IEND", "");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write PNG");
  out.write(png.data(), static_cast<std::streamsize>(png.size()));
}

void RenderModelPng(const std::string& path, const std::vector<fem::TriSurface>& bones, const fem::Mesh& mesh,
                    const std::vector<std::pair<int, int>>& mtu, const Eigen::Matrix3d& R_GF, int width, int height) {
  Canvas c(width, height);
  // Bounding box of everything.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : mesh.nodes) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const auto& s : bones)
    for (const auto& p : s.vertices) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = (hi - lo).maxCoeff();
  // Ground axes: X anterior, Y up, Z right. Front view: looking from anterior (view z = ground X),
  // x right on the picture = subject's right (ground Z -> -x on the screen, as a person facing us).
  Eigen::Matrix3d front;
  front.row(0) = -Eigen::Vector3d::UnitZ().transpose();
  front.row(1) = Eigen::Vector3d::UnitY().transpose();
  front.row(2) = Eigen::Vector3d::UnitX().transpose();
  Eigen::Matrix3d side;  // from the right (lateral): view z = ground Z, screen x = anterior
  side.row(0) = Eigen::Vector3d::UnitX().transpose();
  side.row(1) = Eigen::Vector3d::UnitY().transpose();
  side.row(2) = Eigen::Vector3d::UnitZ().transpose();
  Eigen::Matrix3d back;  // from behind (posterior): view z = -ground X, screen x = subject's right
  back.row(0) = Eigen::Vector3d::UnitZ().transpose();
  back.row(1) = Eigen::Vector3d::UnitY().transpose();
  back.row(2) = -Eigen::Vector3d::UnitX().transpose();
  const double scale = 0.9 * std::min(width / 3.0, static_cast<double>(height)) / extent;
  const View views[3] = {{front * R_GF, centre, scale, width / 6, height / 2},
                         {side * R_GF, centre, scale, width / 2, height / 2},
                         {back * R_GF, centre, scale, 5 * width / 6, height / 2}};
  static const Eigen::Vector3d kColours[] = {{0.85, 0.30, 0.25}, {0.25, 0.55, 0.90}, {0.30, 0.75, 0.35},
                                             {0.95, 0.70, 0.20}, {0.65, 0.40, 0.80}, {0.40, 0.80, 0.80}};
  const std::vector<fem::Facet> boundary = fem::BoundaryFacets(mesh);
  for (const View& v : views) {
    for (const auto& s : bones)
      for (const auto& t : s.triangles)
        Triangle(c, v, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]], Eigen::Vector3d(0.88, 0.86, 0.80));
    for (const auto& f : boundary) {
      int m = 0;
      for (size_t k = 0; k < mtu.size(); ++k)
        if (f.element >= mtu[k].first && f.element < mtu[k].second) m = static_cast<int>(k);
      const auto& n = f.nodes;
      const Eigen::Vector3d& col = kColours[m % 6];
      if (f.num_nodes == 6) {  // curved facet: its four sub-triangles through the mid-edge nodes
        Triangle(c, v, mesh.nodes[n[0]], mesh.nodes[n[3]], mesh.nodes[n[5]], col);
        Triangle(c, v, mesh.nodes[n[3]], mesh.nodes[n[1]], mesh.nodes[n[4]], col);
        Triangle(c, v, mesh.nodes[n[5]], mesh.nodes[n[4]], mesh.nodes[n[2]], col);
        Triangle(c, v, mesh.nodes[n[3]], mesh.nodes[n[4]], mesh.nodes[n[5]], col);
      } else {
        Triangle(c, v, mesh.nodes[n[0]], mesh.nodes[n[1]], mesh.nodes[n[2]], col);
      }
    }
    if (!mesh.element_fiber.empty()) {
      const int every = std::max(1, mesh.NumElements() / 1500);
      for (int e = 0; e < mesh.NumElements(); e += every) {
        const auto el = mesh.Element(e);
        const Eigen::Vector3d x = 0.25 * (mesh.nodes[el[0]] + mesh.nodes[el[1]] + mesh.nodes[el[2]] + mesh.nodes[el[3]]);
        const Eigen::Vector3d d = 3.0 * mesh.element_fiber[e];
        Line(c, v, x - d, x + d, Eigen::Vector3d(0.15, 0.1, 0.1));
      }
    }
  }
  WritePng(path, c.img);
}

void WriteVtp(const std::string& path, const fem::TriSurface& s) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error(path + ": cannot write");
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
    << "  <PolyData>\n    <Piece NumberOfPoints=\"" << s.vertices.size() << "\" NumberOfPolys=\"" << s.triangles.size()
    << "\">\n      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  o.precision(8);
  for (const auto& v : s.vertices) o << "          " << v.x() << " " << v.y() << " " << v.z() << "\n";
  o << "        </DataArray>\n      </Points>\n      <Polys>\n"
    << "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : s.triangles) o << "          " << t[0] << " " << t[1] << " " << t[2] << "\n";
  o << "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n          ";
  for (size_t i = 0; i < s.triangles.size(); ++i) o << 3 * (i + 1) << (i % 20 == 19 ? "\n          " : " ");
  o << "\n        </DataArray>\n      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

}  // namespace cosim::meshing
