#include "meshing/render.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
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

// ambient: the darkest shade (a facet seen edge-on); 1 = no shading.
void Triangle(Canvas& c, const View& v, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& d,
              const Eigen::Vector3d& colour, double ambient = 0.35) {
  const Eigen::Vector3d n = (v.R * (b - a)).cross(v.R * (d - a));
  if (n.norm() == 0) return;
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.5, 1.0).normalized();
  const double shade = ambient + (1 - ambient) * std::abs(n.normalized().dot(light));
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

// Ground axes: X anterior, Y up, Z right. Rows: screen x, screen y (up), towards the viewer.
Eigen::Matrix3d ViewRotation(const std::string& name) {
  Eigen::Matrix3d m;
  const Eigen::RowVector3d X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  if (name == "anterior") {  // from the front: the subject's right on the left, as a person facing us
    m << -Z, Y, X;
  } else if (name == "lateral") {  // from the right: anterior to the right
    m << X, Y, Z;
  } else if (name == "posterior") {  // from behind: the subject's right on the right
    m << Z, Y, -X;
  } else if (name == "superior") {  // from above: anterior up, the subject's right on the right
    m << Z, X, Y;
  } else {
    throw std::invalid_argument("render: unknown view '" + name + "' (anterior, lateral, posterior, superior)");
  }
  return m;
}

// A 5 x 7 pixel font for the colour bar's numbers: seven rows of five per glyph, top down.
const char* const* Glyph(char ch) {
  static const char* const kD0[7] = {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "};
  static const char* const kD1[7] = {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "};
  static const char* const kD2[7] = {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"};
  static const char* const kD3[7] = {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "};
  static const char* const kD4[7] = {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "};
  static const char* const kD5[7] = {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "};
  static const char* const kD6[7] = {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "};
  static const char* const kD7[7] = {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "};
  static const char* const kD8[7] = {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "};
  static const char* const kD9[7] = {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "};
  static const char* const kDot[7] = {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "};
  static const char* const kMinus[7] = {"     ", "     ", "     ", " ### ", "     ", "     ", "     "};
  static const char* const kPlus[7] = {"     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     "};
  static const char* const kE[7] = {"     ", "     ", " ### ", "#   #", "#####", "#    ", " ### "};
  switch (ch) {
    case '0': return kD0;
    case '1': return kD1;
    case '2': return kD2;
    case '3': return kD3;
    case '4': return kD4;
    case '5': return kD5;
    case '6': return kD6;
    case '7': return kD7;
    case '8': return kD8;
    case '9': return kD9;
    case '.': return kDot;
    case '-': return kMinus;
    case '+': return kPlus;
    case 'e': return kE;
    default: return nullptr;
  }
}

// Draws `text` with its top-left corner at (x, y), each font pixel `px` image pixels.
void DrawText(Image& im, int x, int y, const std::string& text, int px, const Eigen::Vector3d& colour) {
  for (char ch : text) {
    if (const char* const* g = Glyph(ch)) {
      for (int r = 0; r < 7; ++r)
        for (int col = 0; col < 5; ++col) {
          if (g[r][col] != '#') continue;
          for (int dy = 0; dy < px; ++dy)
            for (int dx = 0; dx < px; ++dx) {
              const int X = x + col * px + dx, Y = y + r * px + dy;
              if (X < 0 || Y < 0 || X >= im.width || Y >= im.height) continue;
              for (int k = 0; k < 3; ++k)
                im.rgb[3 * (static_cast<size_t>(Y) * im.width + X) + k] =
                    static_cast<unsigned char>(std::clamp(colour[k], 0.0, 1.0) * 255);
            }
        }
    }
    x += 6 * px;
  }
}

std::string BarNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v == 0 ? 0.0 : v);
  return b;
}

}  // namespace

Eigen::Vector3d FieldColour(double t) {
  // Viridis at 0, 1/4, 1/2, 3/4, 1 (#440154 #3b528b #21918c #5ec962 #fde725), linear between.
  static const Eigen::Vector3d k[5] = {{0x44, 0x01, 0x54}, {0x3b, 0x52, 0x8b}, {0x21, 0x91, 0x8c},
                                       {0x5e, 0xc9, 0x62}, {0xfd, 0xe7, 0x25}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(std::floor(t)));
  return (k[i] + (t - i) * (k[i + 1] - k[i])) / 255.0;
}

Image RenderFieldImage(const std::vector<fem::TriSurface>& bones, const fem::Mesh& mesh,
                       const Eigen::MatrixXd& displacement, const std::vector<double>& values,
                       const Eigen::Matrix3d& R_GF, const FieldImageOptions& o) {
  if (displacement.size() != 0 && (displacement.rows() != mesh.NumNodes() || displacement.cols() != 3))
    throw std::invalid_argument("RenderFieldImage: displacement is " + std::to_string(displacement.rows()) + " x " +
                                std::to_string(displacement.cols()) + ", the mesh has " +
                                std::to_string(mesh.NumNodes()) + " nodes");
  if (static_cast<int>(values.size()) != mesh.NumElements())
    throw std::invalid_argument("RenderFieldImage: " + std::to_string(values.size()) + " element values, the mesh has " +
                                std::to_string(mesh.NumElements()) + " elements");
  if (o.views.empty()) throw std::invalid_argument("RenderFieldImage: no views");
  std::vector<Eigen::Matrix3d> rot;
  for (const std::string& v : o.views) rot.push_back(ViewRotation(v));
  std::vector<Eigen::Vector3d> x(mesh.nodes);
  if (displacement.size() != 0)
    for (int i = 0; i < mesh.NumNodes(); ++i) x[i] += displacement.row(i).transpose();
  double lo = o.lo, hi = o.hi;
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    double a = std::numeric_limits<double>::infinity(), b = -a;
    for (double v : values)
      if (std::isfinite(v)) a = std::min(a, v), b = std::max(b, v);
    if (!std::isfinite(lo)) lo = std::isfinite(a) ? a : 0;
    if (!std::isfinite(hi)) hi = std::isfinite(b) ? b : 1;
  }
  if (!(hi > lo)) hi = lo + 1e-9 * std::max(1.0, std::abs(lo));
  Eigen::Vector3d blo = o.box_lo, bhi = o.box_hi;
  if (!blo.allFinite() || !bhi.allFinite()) {
    blo = Eigen::Vector3d::Constant(1e300), bhi = -blo;
    for (const auto& p : x) blo = blo.cwiseMin(p), bhi = bhi.cwiseMax(p);
    for (const auto& s : bones)
      for (const auto& p : s.vertices) blo = blo.cwiseMin(p), bhi = bhi.cwiseMax(p);
    if (!blo.allFinite() || !bhi.allFinite()) blo.setZero(), bhi.setOnes();
  }
  const Eigen::Vector3d centre = 0.5 * (blo + bhi);
  const double extent = std::max(1e-9, (bhi - blo).maxCoeff());
  const int bar_w = o.colour_bar ? 130 : 0;
  const int nv = static_cast<int>(rot.size());
  const double view_w = static_cast<double>(o.width - bar_w) / nv;
  const double scale = 0.92 * std::min(view_w, static_cast<double>(o.height)) / extent;
  Canvas c(o.width, o.height);
  const std::vector<fem::Facet> boundary = fem::BoundaryFacets(mesh);
  const Eigen::Vector3d bone_colour(0.86, 0.85, 0.82), none(0.7, 0.7, 0.72);
  for (int k = 0; k < nv; ++k) {
    const View v{rot[k] * R_GF, centre, scale, static_cast<int>((k + 0.5) * view_w), o.height / 2};
    for (const auto& s : bones)
      for (const auto& t : s.triangles) Triangle(c, v, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]], bone_colour);
    for (const auto& f : boundary) {
      const double val = values[f.element];
      const Eigen::Vector3d col = std::isfinite(val) ? FieldColour((val - lo) / (hi - lo)) : none;
      const auto& n = f.nodes;
      if (f.num_nodes == 6) {
        Triangle(c, v, x[n[0]], x[n[3]], x[n[5]], col, 0.6);
        Triangle(c, v, x[n[3]], x[n[1]], x[n[4]], col, 0.6);
        Triangle(c, v, x[n[5]], x[n[4]], x[n[2]], col, 0.6);
        Triangle(c, v, x[n[3]], x[n[4]], x[n[5]], col, 0.6);
      } else {
        Triangle(c, v, x[n[0]], x[n[1]], x[n[2]], col, 0.6);
      }
    }
  }
  if (o.colour_bar) {
    // Bar: 24 px wide, from 10 % to 90 % of the height; lo at the bottom.
    const int bx = o.width - bar_w + 16, by0 = o.height / 10, by1 = o.height - o.height / 10;
    const Eigen::Vector3d black(0, 0, 0);
    for (int y = by0; y <= by1; ++y) {
      const Eigen::Vector3d col = FieldColour(static_cast<double>(by1 - y) / std::max(1, by1 - by0));
      for (int xx = bx; xx < bx + 24; ++xx)
        for (int k = 0; k < 3; ++k)
          c.img.rgb[3 * (static_cast<size_t>(y) * o.width + xx) + k] = static_cast<unsigned char>(col[k] * 255);
    }
    for (int i = 0; i <= 4; ++i) {
      const int y = by1 - static_cast<int>(std::lround(i * (by1 - by0) / 4.0));
      for (int xx = bx + 24; xx < bx + 30; ++xx)
        for (int k = 0; k < 3; ++k) c.img.rgb[3 * (static_cast<size_t>(y) * o.width + xx) + k] = 0;
      DrawText(c.img, bx + 34, y - 7, BarNumber(lo + (hi - lo) * i / 4.0), 2, black);
    }
  }
  return c.img;
}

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
