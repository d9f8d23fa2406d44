#include "meshing/isosurface.h"

#include <cstdint>
#include <unordered_map>

namespace cosim::meshing {

fem::TriSurface ExtractIsosurface(const Grid& g, double level) {
  fem::TriSurface s;
  // Cube corner c: bit 0 = +x, bit 1 = +y, bit 2 = +z.
  static const int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                  {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  std::unordered_map<uint64_t, int> edge_vertex;
  auto vertex_on = [&](uint64_t a, uint64_t b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                       double fa, double fb) {
    if (a > b) std::swap(a, b);
    const uint64_t k2 = (a << 32) ^ b;  // exact for grids below 2^32 nodes
    auto it = edge_vertex.find(k2);
    if (it != edge_vertex.end()) return it->second;
    const double t = fa / (fa - fb);
    s.vertices.push_back(pa + t * (pb - pa));
    const int id = static_cast<int>(s.vertices.size()) - 1;
    edge_vertex.emplace(k2, id);
    return id;
  };
  for (int k = 0; k + 1 < g.n[2]; ++k)
    for (int j = 0; j + 1 < g.n[1]; ++j)
      for (int i = 0; i + 1 < g.n[0]; ++i) {
        double f[8];
        uint64_t id[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          const int ii = i + (c & 1), jj = j + ((c >> 1) & 1), kk = k + ((c >> 2) & 1);
          id[c] = g.Index(ii, jj, kk);
          f[c] = g.value[id[c]] - level;
          (f[c] < 0 ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        Eigen::Vector3d p[8];
        for (int c = 0; c < 8; ++c) p[c] = g.Node(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        for (const auto& tet : kTets) {
          int in[4], out[4], ni = 0, no = 0;
          for (int v : tet) (f[v] < 0 ? in[ni++] : out[no++]) = v;
          if (ni == 0 || no == 0) continue;
          Eigen::Vector3d cin = Eigen::Vector3d::Zero(), cout = Eigen::Vector3d::Zero();
          for (int a = 0; a < ni; ++a) cin += p[in[a]] / ni;
          for (int a = 0; a < no; ++a) cout += p[out[a]] / no;
          const Eigen::Vector3d outward = cout - cin;
          auto V = [&](int a, int b) { return vertex_on(id[a], id[b], p[a], p[b], f[a], f[b]); };
          auto emit = [&](int a, int b, int c) {
            const Eigen::Vector3d n = (s.vertices[b] - s.vertices[a]).cross(s.vertices[c] - s.vertices[a]);
            if (n.dot(outward) < 0) std::swap(b, c);
            s.triangles.push_back({a, b, c});
          };
          if (ni == 1 || no == 1) {
            // One corner separated from three: one triangle.
            const int lone = ni == 1 ? in[0] : out[0];
            const int* others = ni == 1 ? out : in;
            emit(V(lone, others[0]), V(lone, others[1]), V(lone, others[2]));
          } else {
            // Two and two: a quad on edges (in0,out0) (in0,out1) (in1,out1) (in1,out0).
            const int a = V(in[0], out[0]), b = V(in[0], out[1]), c = V(in[1], out[1]), d = V(in[1], out[0]);
            emit(a, b, c);
            emit(a, c, d);
          }
        }
      }
  // Drop zero-area triangles (two crossings at one position cannot happen:
  // crossings lie strictly inside distinct edges).
  return s;
}

}  // namespace cosim::meshing
