// costa/deformable/elements/fluid_cavity.cpp — see fluid_cavity.h (equations, sources).
#include "deformable/elements/fluid_cavity.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "src/core/error.h"

namespace costa::fe::cavity {

namespace {

inline void cross(const double* u, const double* w, double* out) {
  out[0] = u[1] * w[2] - u[2] * w[1];
  out[1] = u[2] * w[0] - u[0] * w[2];
  out[2] = u[0] * w[1] - u[1] * w[0];
}

/// V = Σ_tri ⅙ p̃·(q̃×m̃) over the centroid split of every quad (fluid_cavity.h) and, if grad,
/// its exact gradient. node(f, k) gives the Mesh node index of corner k of face f and slot(f, k)
/// its gradient slot (3 doubles each).
template <class Node, class Slot>
double volumeCore(int nfaces, const double* x, Node&& node, Slot&& slot, double* grad,
                  int nslots) {
  if (grad) std::fill(grad, grad + 3 * nslots, 0.0);
  if (nfaces == 0) return 0.0;
  const double* y0 = &x[3 * node(0, 0)];
  const double o[3] = {y0[0], y0[1], y0[2]};
  double V6 = 0;  // 6 V
  for (int f = 0; f < nfaces; ++f) {
    double p[4][3], m[3] = {0, 0, 0};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) {
        p[k][i] = x[3 * node(f, k) + i] - o[i];
        m[i] += 0.25 * p[k][i];
      }
    double gm[3] = {0, 0, 0};  // ∂(6V)/∂m of this face
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) & 3;
      if (node(f, k) == node(f, l)) continue;  // zero edge of a triangle face (a, b, c, c)
      double qm[3], mp[3], pq[3];
      cross(p[l], m, qm);
      V6 += p[k][0] * qm[0] + p[k][1] * qm[1] + p[k][2] * qm[2];
      if (!grad) continue;
      cross(m, p[k], mp);
      cross(p[k], p[l], pq);
      double* gk = &grad[3 * slot(f, k)];
      double* gl = &grad[3 * slot(f, l)];
      for (int i = 0; i < 3; ++i) {
        gk[i] += qm[i] / 6.0;
        gl[i] += mp[i] / 6.0;
        gm[i] += pq[i] / 6.0;
      }
    }
    if (!grad) continue;
    for (int k = 0; k < 4; ++k) {
      if (k > 0 && node(f, k) == node(f, k - 1)) continue;  // a repeated corner counts once
      // ∂m/∂x_k = ¼ I per distinct corner of a quad; a triangle (a,b,c,c) has m = (a+b+2c)/4:
      // the repeated corner gets 2/4.
      const double w = (k < 3 && node(f, k) == node(f, k + 1)) ? 0.5 : 0.25;
      double* gk = &grad[3 * slot(f, k)];
      for (int i = 0; i < 3; ++i) gk[i] += w * gm[i];
    }
  }
  return V6 / 6.0;
}

}  // namespace

double volume(const FluidCavity& c, const double* x, double* grad) {
  const int* lf = c.localFaces.data();
  const int* nodes = c.nodes.data();
  return volumeCore(
      c.faceCount(), x, [&](int f, int k) { return nodes[lf[4 * f + k]]; },
      [&](int f, int k) { return lf[4 * f + k]; }, grad, static_cast<int>(c.nodes.size()));
}

double volumeOfFaces(const std::vector<int>& faces, const double* x) {
  return volumeCore(
      static_cast<int>(faces.size() / 4), x, [&](int f, int k) { return faces[4 * f + k]; },
      [](int, int) { return 0; }, nullptr, 0);
}

double pressure(const FluidCavity& c, double V) {
  return c.initialPressure_Pa + c.bulkModulus_Pa * std::log(c.refVolume_m3 / V);
}

double energy(const FluidCavity& c, double V) {
  const double r = V / c.refVolume_m3;
  return c.initialPressure_Pa * (c.refVolume_m3 - V) +
         c.bulkModulus_Pa * c.refVolume_m3 * (1.0 - r + r * std::log(r));
}

double omegaSquared(const FluidCavity& c, double V, const double* grad, const double* mass,
                    const std::uint8_t* dofKind) {
  double s = 0;
  for (std::size_t a = 0; a < c.nodes.size(); ++a) {
    const int n = c.nodes[a];
    for (int d = 0; d < 3; ++d) {
      if (dofKind && dofKind[3 * n + d] != 0) continue;
      s += grad[3 * a + d] * grad[3 * a + d] / mass[n];
    }
  }
  return c.bulkModulus_Pa / V * s;
}

void prepare(FluidCavity& c, double density, const double* X, const std::vector<int>& nodeIds) {
  const std::string where = "fluid cavity '" + c.name + "'";
  const int nodeCount = static_cast<int>(nodeIds.size());
  if (!(c.bulkModulus_Pa > 0) || !std::isfinite(c.bulkModulus_Pa))
    throw InputError(where + ": bulk modulus must be > 0 [Pa]");
  if (!(density > 0) || !std::isfinite(density))
    throw InputError(where + ": fluid density must be > 0 [kg/m^3]");
  if (!std::isfinite(c.initialPressure_Pa))
    throw InputError(where + ": initial pressure must be finite [Pa]");
  if (!(c.dampingRatio >= 0 && c.dampingRatio < 10))
    throw InputError(where + ": damping ratio must be in [0, 10)");
  if (c.faces.empty() || c.faces.size() % 4 != 0)
    throw InputError(where + ": faces need 4 node indices per quad (got " +
                     std::to_string(c.faces.size()) + " indices)");
  const int nf = static_cast<int>(c.faces.size() / 4);
  auto id = [&](int n) { return std::to_string(nodeIds[n]); };
  for (int f = 0; f < nf; ++f) {
    const int* q = &c.faces[4 * f];
    for (int k = 0; k < 4; ++k)
      if (q[k] < 0 || q[k] >= nodeCount)
        throw InputError(where + ": face " + std::to_string(f) + ": node index " +
                         std::to_string(q[k]) + " does not exist");
    const bool distinct3 = q[0] != q[1] && q[0] != q[2] && q[1] != q[2];
    const bool ok = distinct3 && (q[3] == q[2] || (q[3] != q[0] && q[3] != q[1]));
    if (!ok)
      throw InputError(where + ": face " + std::to_string(f) + " (nodes " + id(q[0]) + " " +
                       id(q[1]) + " " + id(q[2]) + " " + id(q[3]) +
                       ") is degenerate (only a triangle a b c c may repeat a node)");
  }
  // Closure: every undirected edge {i, j} appears once as i→j and once as j→i.
  struct EdgeUse {
    int forward = 0, backward = 0;  ///< traversals low→high and high→low
    int firstFace = -1;
  };
  std::map<std::pair<int, int>, EdgeUse> edges;
  for (int f = 0; f < nf; ++f) {
    const int* q = &c.faces[4 * f];
    for (int k = 0; k < 4; ++k) {
      const int a = q[k], b = q[(k + 1) & 3];
      if (a == b) continue;
      EdgeUse& e = edges[{std::min(a, b), std::max(a, b)}];
      if (e.firstFace < 0) e.firstFace = f;
      (a < b ? e.forward : e.backward) += 1;
      if (e.forward > 1 || e.backward > 1)
        throw InputError(
            where + ": edge " + id(a) + "-" + id(b) + " (node ids) is traversed in the same "
            "direction by face " + std::to_string(e.firstFace) + " and face " +
            std::to_string(f) +
            (e.forward + e.backward > 2 ? " (or shared by more than two faces)" : "") +
            ": faces not consistently oriented (every face's right-hand normal must point out "
            "of the fluid)");
    }
  }
  for (const auto& [key, e] : edges)
    if (e.forward != 1 || e.backward != 1)
      throw InputError(where + ": edge " + id(key.first) + "-" + id(key.second) +
                       " (node ids) belongs to face " + std::to_string(e.firstFace) +
                       " only: the surface is not closed (every edge must be shared by exactly "
                       "two faces)");
  const double V0 = volumeOfFaces(c.faces, X);
  if (!(V0 > 0))
    throw InputError(where + ": enclosed volume V0 = " + std::to_string(V0) +
                     " m^3 is not positive: the faces' right-hand normals point INTO the fluid "
                     "(reverse every face's node order) or the surface is degenerate");
  c.density_kg_m3 = density;
  c.refVolume_m3 = V0;
  c.fluidMass_kg = density * V0;
  c.nodes = c.faces;
  std::sort(c.nodes.begin(), c.nodes.end());
  c.nodes.erase(std::unique(c.nodes.begin(), c.nodes.end()), c.nodes.end());
  c.localFaces.resize(c.faces.size());
  for (std::size_t k = 0; k < c.faces.size(); ++k)
    c.localFaces[k] = static_cast<int>(
        std::lower_bound(c.nodes.begin(), c.nodes.end(), c.faces[k]) - c.nodes.begin());
  // Area shares: each split triangle (p, q, m) gives half its area to p and half to q.
  std::vector<double> share(c.nodes.size(), 0.0);
  double total = 0;
  for (int f = 0; f < nf; ++f) {
    const int* q = &c.faces[4 * f];
    double m[3] = {0, 0, 0};
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) m[i] += 0.25 * X[3 * q[k] + i];
    for (int k = 0; k < 4; ++k) {
      const int a = q[k], b = q[(k + 1) & 3];
      if (a == b) continue;
      double u[3], w[3], n[3];
      for (int i = 0; i < 3; ++i) {
        u[i] = X[3 * b + i] - X[3 * a + i];
        w[i] = m[i] - X[3 * a + i];
      }
      cross(u, w, n);
      const double A = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      share[c.localFaces[4 * f + k]] += 0.5 * A;
      share[c.localFaces[4 * f + ((k + 1) & 3)]] += 0.5 * A;
      total += A;
    }
  }
  if (!(total > 0)) throw InputError(where + ": the surface has zero area");
  c.nodeMass_kg.resize(c.nodes.size());
  for (std::size_t a = 0; a < c.nodes.size(); ++a)
    c.nodeMass_kg[a] = c.fluidMass_kg * share[a] / total;
}

}  // namespace costa::fe::cavity
