// costa/models/tissue/ellipsoid_mesh.cpp — cubed-sphere ellipsoidal shells and hex quality.
#include "models/tissue/ellipsoid_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "deformable/elements/hex8_1pt.h"
#include "src/core/error.h"

namespace costa {
namespace models {
namespace {

// Corner k of an LS-DYNA hex and its three edge neighbours in right-handed order.
constexpr int kCorner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                               {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                               {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

Vec3 point(const std::vector<double>& X, int n) { return Vec3(X[3 * n], X[3 * n + 1], X[3 * n + 2]); }

// Quads of the six faces of the lattice box [0, box[0]] × [0, box[1]] × [0, box[2]], outward-oriented
// (counter-clockwise seen from outside), as surface slots: `slotOf(idx)` maps a surface lattice
// point (one index at 0 or box[A]) to its slot, creating it on first use (the slot order is the
// order of first use, which fixes the node numbering).
template <class SlotOf>
std::vector<std::array<int, 4>> boxSurfaceQuads(const std::array<int, 3>& box, SlotOf&& slotOf) {
  std::vector<std::array<int, 4>> quads;
  for (int A = 0; A < 3; ++A) {
    const int B = (A + 1) % 3, C = (A + 2) % 3;  // e_B × e_C = e_A
    for (int sgn = -1; sgn <= 1; sgn += 2)
      for (int p = 0; p < box[B]; ++p)
        for (int qq = 0; qq < box[C]; ++qq) {
          auto at = [&](int pp, int q2) {
            std::array<int, 3> idx{};
            idx[A] = sgn > 0 ? box[A] : 0;
            idx[B] = pp;
            idx[C] = q2;
            return slotOf(idx);
          };
          const int s00 = at(p, qq), s10 = at(p + 1, qq), s11 = at(p + 1, qq + 1), s01 = at(p, qq + 1);
          if (sgn > 0) quads.push_back({s00, s10, s11, s01});
          else quads.push_back({s00, s01, s11, s10});
        }
  }
  return quads;
}

// Nodes layer-major (layer l = 0 the core surface … L the skin), S surface slots per layer, at
// x_G = R · positionE(l, s) + p (E frame → ground), and one hex per quad and layer (the quad's
// nodes on layer l, then on layer l + 1). Fills out.nodes, core_nodes, skin_nodes, elements and
// quality.
template <class PositionE>
void extrudeShell(fe::MeshBuilder& builder, int part, const EllipsoidShellSpec& spec,
                  const std::vector<std::array<int, 4>>& quads, int S, int L, PositionE&& positionE,
                  EllipsoidShellMesh& out) {
  std::vector<double> X;  // local copy for the quality report
  X.reserve(3 * S * (L + 1));
  std::vector<int> node(S * (L + 1));
  for (int l = 0; l <= L; ++l)
    for (int s = 0; s < S; ++s) {
      const Vec3 xG = spec.X_GE.R_GB * positionE(l, s) + spec.X_GE.p_GB;
      node[l * S + s] = builder.addNode(xG.x(), xG.y(), xG.z());
      X.insert(X.end(), {xG.x(), xG.y(), xG.z()});
      out.nodes.push_back(node[l * S + s]);
      if (l == 0) out.core_nodes.push_back(node[s]);
      if (l == L) out.skin_nodes.push_back(node[l * S + s]);
    }
  std::vector<int> localConn;
  localConn.reserve(quads.size() * L * 8);
  std::vector<int> nodes(8);
  for (int l = 0; l < L; ++l)
    for (const auto& qd : quads) {
      for (int c = 0; c < 4; ++c) {
        localConn.push_back(l * S + qd[c]);
        nodes[c] = node[l * S + qd[c]];
      }
      for (int c = 0; c < 4; ++c) {
        localConn.push_back((l + 1) * S + qd[c]);
        nodes[4 + c] = node[(l + 1) * S + qd[c]];
      }
      out.elements.push_back(builder.addElement(part, nodes));
    }
  out.quality = hexQuality(X, localConn);
}

}  // namespace

HexQuality hexQuality(const std::vector<double>& X, const std::vector<int>& conn) {
  HexQuality q;
  q.elements = static_cast<int>(conn.size() / 8);
  constexpr double kDeg = 180.0 / M_PI;
  for (int e = 0; e < q.elements; ++e) {
    const int* n = &conn[8 * e];
    Vec3 x[8];
    for (int k = 0; k < 8; ++k) x[k] = point(X, n[k]);
    bool inverted = false;
    for (int k = 0; k < 8; ++k) {
      const Vec3 e1 = x[kCorner[k][0]] - x[k], e2 = x[kCorner[k][1]] - x[k], e3 = x[kCorner[k][2]] - x[k];
      const double l1 = e1.norm(), l2 = e2.norm(), l3 = e3.norm();
      const double sj = e1.dot(e2.cross(e3)) / (l1 * l2 * l3);
      if (!(sj > 0)) inverted = true;
      q.min_scaled_jacobian = std::min(q.min_scaled_jacobian, sj);
      const double angles[3] = {std::acos(std::clamp(e1.dot(e2) / (l1 * l2), -1.0, 1.0)),
                                std::acos(std::clamp(e2.dot(e3) / (l2 * l3), -1.0, 1.0)),
                                std::acos(std::clamp(e3.dot(e1) / (l3 * l1), -1.0, 1.0))};
      for (double a : angles) {
        q.min_angle_deg = std::min(q.min_angle_deg, a * kDeg);
        q.max_angle_deg = std::max(q.max_angle_deg, a * kDeg);
      }
    }
    if (inverted) ++q.inverted;
    double lmin = 1e30, lmax = 0;
    for (const auto& ed : kEdges) {
      const double l = (x[ed[1]] - x[ed[0]]).norm();
      lmin = std::min(lmin, l);
      lmax = std::max(lmax, l);
    }
    q.min_edge_m = std::min(q.min_edge_m, lmin);
    q.max_edge_m = std::max(q.max_edge_m, lmax);
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, lmax / lmin);
    q.volume_m3 += fe::hex8::referenceVolume(X.data(), n);
  }
  return q;
}

HexQuality hexQuality(const fe::Mesh& mesh, int part) {
  std::vector<int> conn;
  for (const auto& b : mesh.blocks)
    if (b.part == part && b.nodesPerElement == 8) conn.insert(conn.end(), b.conn.begin(), b.conn.end());
  return hexQuality(mesh.X, conn);
}

std::string describe(const HexQuality& q) {
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "elements %d, volume %.6g m^3, scaled Jacobian >= %.3f (%d inverted), angles "
                "[%.1f, %.1f] deg, aspect ratio <= %.2f, edges [%.1f, %.1f] mm",
                q.elements, q.volume_m3, q.min_scaled_jacobian, q.inverted, q.min_angle_deg,
                q.max_angle_deg, q.max_aspect_ratio, 1e3 * q.min_edge_m, 1e3 * q.max_edge_m);
  return buf;
}

EllipsoidShellMesh meshEllipsoidShell(fe::MeshBuilder& builder, int part,
                                      const EllipsoidShellSpec& spec) {
  const Vec3& a = spec.semi_axes_m;
  const double f = spec.core_fraction, h = spec.element_size_m;
  if (!(a.minCoeff() > 0)) throw InputError("ellipsoid shell: semi-axes must be > 0 m");
  if (!(f > 0 && f < 1)) throw InputError("ellipsoid shell: core_fraction must be in (0, 1)");
  if (!(h > 0)) throw InputError("ellipsoid shell: element_size_m must be > 0");
  if (spec.min_divisions < 1 || spec.layers < 0)
    throw InputError("ellipsoid shell: min_divisions must be >= 1 and layers >= 0");
  EllipsoidShellMesh out;
  out.part = part;
  std::array<int, 3> n{};
  for (int i = 0; i < 3; ++i)
    n[i] = std::max(spec.min_divisions, static_cast<int>(std::ceil(0.5 * M_PI * a[i] / h - 1e-9)));
  out.divisions = n;
  const Vec3 c = f * a;
  out.core_semi_axes_m = c;
  const int L = spec.layers > 0 ? spec.layers
                                : std::max(1, static_cast<int>(std::lround((1 - f) * a.mean() / h)));
  out.layers = L;
  out.closed_form_volume_m3 = 4.0 / 3.0 * M_PI * a.prod() * (1 - f * f * f);

  // Surface lattice points (i, j, k), one index at 0 or n: key → surface slot.
  std::map<std::array<int, 3>, int> slot;
  std::vector<Vec3> dir;  // unit-sphere direction per slot
  auto surfaceSlot = [&](const std::array<int, 3>& idx) {
    auto it = slot.find(idx);
    if (it != slot.end()) return it->second;
    Vec3 w;
    for (int i = 0; i < 3; ++i)
      w[i] = std::tan(0.25 * M_PI * (-1.0 + 2.0 * idx[i] / n[i]));
    dir.push_back(w.normalized());
    const int s = static_cast<int>(dir.size()) - 1;
    slot.emplace(idx, s);
    return s;
  };
  const std::vector<std::array<int, 4>> quads = boxSurfaceQuads(n, surfaceSlot);
  const int S = static_cast<int>(dir.size());
  // Nodes: layer-major, x_E = s_l a∘d, s_l a the semi-axes of layer l.
  extrudeShell(builder, part, spec, quads, S, L,
               [&](int l, int s) -> Vec3 {
                 const Vec3 al = c + (a - c) * (static_cast<double>(l) / L);
                 return al.cwiseProduct(dir[s]);
               },
               out);
  return out;
}

EllipsoidShellMesh meshCapsuleShell(fe::MeshBuilder& builder, int part, const EllipsoidShellSpec& spec,
                                    const CapsuleShellSpec& capsule) {
  const Vec3& a = spec.semi_axes_m;
  const double f = spec.core_fraction, h = spec.element_size_m;
  if (!(a.minCoeff() > 0)) throw InputError("capsule shell: semi-axes must be > 0 m");
  if (!(f > 0 && f < 1)) throw InputError("capsule shell: core_fraction must be in (0, 1)");
  if (!(h > 0)) throw InputError("capsule shell: element_size_m must be > 0");
  if (spec.min_divisions < 1 || spec.layers < 0)
    throw InputError("capsule shell: min_divisions must be >= 1 and layers >= 0");
  const double bj = capsule.junction_polar_angle_rad;
  if (!(bj > 0 && bj < 0.5 * M_PI)) throw InputError("capsule shell: junction_polar_angle_rad must be in (0, pi/2)");
  // Long axis k; cross axes (i, j) = (k+1, k+2) cyclic, so (e_i, e_j, e_k) is right-handed.
  int k = 0;
  for (int d = 1; d < 3; ++d)
    if (a[d] > a[k]) k = d;
  const int ia = (k + 1) % 3, ja = (k + 2) % 3;
  const double ai = a[ia], aj = a[ja], C = a[k], abar = 0.5 * (ai + aj);
  const int ni = std::max(spec.min_divisions, static_cast<int>(std::ceil(0.5 * M_PI * ai / h - 1e-9)));
  const int nj = std::max(spec.min_divisions, static_cast<int>(std::ceil(0.5 * M_PI * aj / h - 1e-9)));
  const int m = std::max(1, static_cast<int>(std::lround(0.5 * std::min(ni, nj))));
  const double zj = C * std::cos(bj), rj = std::sin(bj);
  const int ncyl = std::max(1, static_cast<int>(std::ceil(2 * zj / h - 1e-9)));
  const int NZ = 2 * m + ncyl;
  const double t = (1 - f) * abar;
  const double Hc = (C - zj) - capsule.tip_fraction * t;
  if (!(capsule.tip_fraction >= 0) || !(Hc > 0))
    throw InputError("capsule shell: tip_fraction must be >= 0 and leave a core cap (H_c = " +
                     std::to_string(Hc) + " m)");
  const int L = spec.layers > 0 ? spec.layers : std::max(1, static_cast<int>(std::lround(t / h)));
  EllipsoidShellMesh out;
  out.part = part;
  out.capsule = true;
  out.layers = L;
  out.divisions[ia] = ni;
  out.divisions[ja] = nj;
  out.divisions[k] = NZ;
  out.core_semi_axes_m[ia] = f * ai;
  out.core_semi_axes_m[ja] = f * aj;
  out.core_semi_axes_m[k] = zj + Hc;
  // Ellipsoid − core tube ∫ π f² a_i a_j (1 − z²/C²) dz over [−z_j, z_j] − 2 semi-ellipsoid caps
  // (2/3) π (f r_j)² a_i a_j H_c.
  out.closed_form_volume_m3 = 4.0 / 3.0 * M_PI * ai * aj * C -
                              M_PI * f * f * ai * aj * (2 * zj - 2 * zj * zj * zj / (3 * C * C)) -
                              2 * (2.0 / 3.0) * M_PI * f * f * rj * rj * ai * aj * Hc;
  // Lattice points (u, v, w) on the box surface, u ∈ [0, n_i], v ∈ [0, n_j], w ∈ [0, NZ]: rows
  // w ≤ m lower cap, w ≥ m + n_cyl upper cap, between them the tube.
  const std::array<int, 3> box{ni, nj, NZ};
  std::map<std::array<int, 3>, int> slot;
  std::vector<Vec3> coreE, skinE;  // E-frame positions per slot
  auto placeE = [&](double x, double y, double z) {
    Vec3 p;
    p[ia] = x;
    p[ja] = y;
    p[k] = z;
    return p;
  };
  auto surfaceSlot = [&](const std::array<int, 3>& idx) {
    auto it = slot.find(idx);
    if (it != slot.end()) return it->second;
    const int w = idx[2];
    const double tu = std::tan(0.25 * M_PI * (-1.0 + 2.0 * idx[0] / ni));
    const double tv = std::tan(0.25 * M_PI * (-1.0 + 2.0 * idx[1] / nj));
    if (w > m && w < m + ncyl) {  // tube row: z = s z_j, radial lines normal to the axis
      const double s = -1.0 + 2.0 * (w - m) / ncyl, z = s * zj;
      const double r = std::hypot(tu, tv), cphi = tu / r, sphi = tv / r;
      const double rs = std::sqrt(std::max(0.0, 1 - z * z / (C * C)));
      skinE.push_back(placeE(ai * rs * cphi, aj * rs * sphi, z));
      coreE.push_back(placeE(f * ai * rs * cphi, f * aj * rs * sphi, z));
    } else {  // cap (w = m and w = m + n_cyl are the junction rows, shared with the tube)
      const double side = w <= m ? -1.0 : 1.0;
      const int kk = w <= m ? m - w : w - m - ncyl;  // 0 at the junction, m at the end face
      const Vec3 d = Vec3(tu, tv, std::tan(0.25 * M_PI * kk / m)).normalized();
      const double q = std::acos(std::clamp(d.z(), -1.0, 1.0)) / (0.5 * M_PI);
      const double r = std::hypot(d.x(), d.y());
      const double cphi = r > 1e-14 ? d.x() / r : 1.0, sphi = r > 1e-14 ? d.y() / r : 0.0;
      const double b = q * bj, g = q * 0.5 * M_PI;
      skinE.push_back(placeE(ai * std::sin(b) * cphi, aj * std::sin(b) * sphi, side * C * std::cos(b)));
      coreE.push_back(placeE(f * rj * std::sin(g) * ai * cphi, f * rj * std::sin(g) * aj * sphi,
                             side * (zj + Hc * std::cos(g))));
    }
    const int sl = static_cast<int>(skinE.size()) - 1;
    slot.emplace(idx, sl);
    return sl;
  };
  const std::vector<std::array<int, 4>> quads = boxSurfaceQuads(box, surfaceSlot);
  const int S = static_cast<int>(skinE.size());
  extrudeShell(builder, part, spec, quads, S, L,
               [&](int l, int s) -> Vec3 {
                 const double w = static_cast<double>(l) / L;
                 return coreE[s] + w * (skinE[s] - coreE[s]);
               },
               out);
  return out;
}

EllipsoidShellMesh meshSegmentShell(fe::MeshBuilder& builder, int part, const EllipsoidShellSpec& spec) {
  const Vec3& a = spec.semi_axes_m;
  if (a.minCoeff() > 0 && a.maxCoeff() / a.minCoeff() > kSlenderAxisRatio)
    return meshCapsuleShell(builder, part, spec);
  return meshEllipsoidShell(builder, part, spec);
}

}  // namespace models
}  // namespace costa
