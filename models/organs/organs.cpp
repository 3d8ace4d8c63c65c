// costa/models/organs/organs.cpp — generators of the thoracic organs (organs.h).
//
// Sources of the numbers (cited again where used):
//   [MD]   Moore & Dalley, Clinically Oriented Anatomy (4th ed. 1999 / 2002, the thesis's
//          anatomy text): positions of the heart, aorta, vena cava, lungs, diaphragm.
//   [Gray] Gray's Anatomy (20th ed., 1918), "The Heart": 12 cm long, 8–9 cm broad, 6 cm thick
//          (the emptied heart).
//   [ICRP] ICRP Publication 89 (2002), reference adult male: heart wall 0.33 kg, lungs 1.2 kg
//          (with their blood).
//   [ICRU] ICRU Report 46 (1992): densities — inflated lung 260, blood 1060, heart 1050,
//          skeletal muscle 1050 kg/m³.
//   [Wolak] Wolak et al., JACC Cardiovasc Imaging 1 (2008) 200–209: CT aortic diameters of
//          men, ascending ~34 mm, descending ~25 mm.
//   [Guc]  Guccione, McCulloch & Waldman, J Biomech Eng 113 (1991) 42–55: C = 0.88 kPa,
//          b1 = 18.5, b2 = 3.58, b3 = 1.63 (thesis eq. 2.3–2.4, Deng 1999).
//   [Vaw]  Vawter 1980 lung constants (thesis eq. 2.1–2.2, Deng 1999) as printed in the
//          *MAT_LUNG_TISSUE card "LUNG_01" of "Development of a thorax finite element model
//          for thoracic injury assessment", 8th European LS-DYNA Users Conference (2011):
//          K 1e5 Pa, C 0.5035 N/m, Δ 2.5e-4 m, α 0.183, β −0.291, C1 0.004825 N/m, C2 2.71,
//          ρ 200 kg/m³.
//   [MM]   Mohan & Melvin 1982 (thesis Table 2.4): aorta dynamic uniaxial 3.53 MPa at 0.64
//          strain.
//   [Str]  Streeter et al., Circ Res 24 (1969) 339–347: myocardial fibre helix angle from
//          about +60° (endocardium) to −60° (epicardium).
#include "models/organs/organs.h"
#include "models/thorax/hex_smooth.h"

#include "models/organs/inner_wall.h"
#include "models/thorax/thoracic_wall.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <tuple>

#include "deformable/elements/fluid_cavity.h"
#include "deformable/materials/registry.h"
#include "models/tissue/tissue_materials.h"
#include "src/core/error.h"

namespace costa::models {

using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------------ resolution

struct Resolution {
  int heart_n;        ///< cells along an edge of the heart's O-grid core block
  int heart_layers;   ///< myocardial cell layers
  int lung_nu, lung_nv;  ///< cells medial→lateral, posterior→anterior
  double lung_h_m;    ///< target layer height
  int tube_n;         ///< cells along a side of a vessel section's butterfly block (4n on its ring)
  double tube_h_m;    ///< station spacing along a vessel
  int dia_n;          ///< cells along a side of the diaphragm disc's butterfly block (even)
};

Resolution resolutionOf(const std::string& name) {
  if (name == "coarse") return {4, 1, 4, 8, 0.025, 4, 0.016, 8};
  if (name == "standard") return {6, 2, 6, 12, 0.014, 6, 0.012, 12};
  throw InputError("organs: resolution '" + name + "': expected coarse or standard");
}

// ------------------------------------------------------------------ landmarks

int vertebraIndexOf(const Anatomy& a, const std::string& name) {
  for (size_t i = 0; i < a.vertebra_names.size(); ++i)
    if (a.vertebra_names[i] == name) return static_cast<int>(i);
  throw InputError("organs: anatomy has no vertebra '" + name + "' (expected T1..T12)");
}

/// Thoracic vertebral body centres T1..T12 (superior to inferior).
struct Spine {
  std::vector<std::string> names;
  std::vector<Vector3d> centre;
  std::vector<double> depth, width;
  /// Centre at height z (linear between bodies, clamped).
  Vector3d at(double z) const {
    if (z >= centre.front().z()) return centre.front();
    if (z <= centre.back().z()) return centre.back();
    for (size_t i = 0; i + 1 < centre.size(); ++i) {
      if (z <= centre[i].z() && z >= centre[i + 1].z()) {
        const double t = (centre[i].z() - z) / (centre[i].z() - centre[i + 1].z());
        return (1 - t) * centre[i] + t * centre[i + 1];
      }
    }
    return centre.back();
  }
  /// Name of the body nearest in z.
  int nearest(double z) const {
    int best = 0;
    for (size_t i = 0; i < centre.size(); ++i)
      if (std::fabs(centre[i].z() - z) < std::fabs(centre[best].z() - z)) best = static_cast<int>(i);
    return best;
  }
};

Spine thoracicSpine(const Anatomy& a) {
  Spine s;
  for (int k = 1; k <= 12; ++k) {
    const std::string n = "T" + std::to_string(k);
    const int i = vertebraIndexOf(a, n);
    s.names.push_back(n);
    s.centre.push_back(a.vertebra_centre_G.at(i));
    s.depth.push_back(i < static_cast<int>(a.vertebra_depth_m.size()) ? a.vertebra_depth_m[i] : 0.028);
    s.width.push_back(i < static_cast<int>(a.vertebra_width_m.size()) ? a.vertebra_width_m[i] : 0.035);
  }
  return s;
}

/// Mid-thickness x of the sternum at height z: linear through the jugular notch, sternal
/// angle, xiphisternal junction and xiphoid tip; clamped above and below.
double sternumX(const Anatomy& a, double z) {
  const std::array<Vector3d, 4> p = {a.jugular_notch_G, a.sternal_angle_G, a.xiphisternal_G,
                                     a.xiphoid_G};
  if (z >= p[0].z()) return p[0].x();
  for (int i = 0; i < 3; ++i) {
    if (z <= p[i].z() && z >= p[i + 1].z() && p[i].z() > p[i + 1].z()) {
      const double t = (p[i].z() - z) / (p[i].z() - p[i + 1].z());
      return (1 - t) * p[i].x() + t * p[i + 1].x();
    }
  }
  return p[3].x();
}

double meanZ(const std::array<Vector3d, 2>& v) { return 0.5 * (v[0].z() + v[1].z()); }

// ------------------------------------------------------------------ mesh emission

/// Collects what the generators add: node coordinates (by builder index), part masses.
struct Emitter {
  fe::MeshBuilder& b;
  OrgansMesh& out;
  int base;                      ///< builder node index of the first organ node
  std::vector<Vector3d> X;       ///< coordinates of nodes base, base+1, ...

  Emitter(fe::MeshBuilder& builder, OrgansMesh& o) : b(builder), out(o), base(builder.nodeCount()) {}
  int node(const Vector3d& p) {
    const int i = b.addNode(p.x(), p.y(), p.z());
    if (i != base + static_cast<int>(X.size()))
      throw InputError("organs: builder node indices are not sequential");
    X.push_back(p);
    out.nodes.push_back(i);
    return i;
  }
  const Vector3d& at(int i) const { return X.at(i - base); }
};

/// Appends quad q (builder node indices) to `faces`, ordered so that its right-hand normal
/// (x2 − x0) × (x3 − x1) points along `outward` (away from the fluid): a closed cavity surface.
void appendOutwardQuad(const Emitter& em, std::array<int, 4> q, const Vector3d& outward, std::vector<int>& faces) {
  if ((em.at(q[2]) - em.at(q[0])).cross(em.at(q[3]) - em.at(q[1])).dot(outward) < 0) std::swap(q[1], q[3]);
  faces.insert(faces.end(), q.begin(), q.end());
}

/// A closed organ surface (`faces`, outward quads of builder nodes) registered as the solver's
/// closed-volume fluid (deformable/elements/fluid_cavity.h: p = K ln(V0/V), f = −p ∂V/∂x; ρ V0
/// lumped onto the face nodes by area share in Mesh::mass; its energy credited to `part`; ζ the
/// volume mode's damping ratio). V0 [m³] by the solver's own rule (fe::cavity::volumeOfFaces,
/// each quad split at its centroid into 4 triangles); InputError if it is not positive.
OrganFluidCavity addOrganCavity(Emitter& em, const std::string& name, std::vector<int> faces, double density_kg_m3,
                                double bulk_modulus_Pa, int part, double damping_ratio) {
  std::vector<double> x(3 * em.X.size());  // the organ nodes' coordinates, local indices
  for (std::size_t i = 0; i < em.X.size(); ++i)
    for (int d = 0; d < 3; ++d) x[3 * i + d] = em.X[i][d];
  std::vector<int> local = faces;
  for (int& n : local) n -= em.base;
  OrganFluidCavity cav;
  cav.name = name;
  cav.faces = std::move(faces);
  cav.density_kg_m3 = density_kg_m3;
  cav.bulk_modulus_Pa = bulk_modulus_Pa;
  cav.volume_m3 = fe::cavity::volumeOfFaces(local, x.data());
  if (!(cav.volume_m3 > 0)) throw InputError("organs: the fluid cavity " + name + " has no positive volume");
  fe::FluidCavity fc;
  fc.name = cav.name;
  fc.faces = cav.faces;
  fc.bulkModulus_Pa = cav.bulk_modulus_Pa;
  fc.part = part;
  fc.dampingRatio = damping_ratio;
  cav.cavity = em.b.addFluidCavity(fc, cav.density_kg_m3);
  return cav;
}

/// Exact volume of a trilinear hex: 2×2×2 Gauss quadrature of det J (det J is at most
/// quadratic in each coordinate, so the rule is exact) [m³].
double hexVolume(const double x[8][3]) {
  static const double xi[8] = {-1, 1, 1, -1, -1, 1, 1, -1};
  static const double et[8] = {-1, -1, 1, 1, -1, -1, 1, 1};
  static const double ze[8] = {-1, -1, -1, -1, 1, 1, 1, 1};
  const double g = 1.0 / std::sqrt(3.0);
  double v = 0;
  for (int a = 0; a < 8; ++a) {
    const double r = g * xi[a], s = g * et[a], t = g * ze[a];
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (int n = 0; n < 8; ++n) {
      const double dr = 0.125 * xi[n] * (1 + s * et[n]) * (1 + t * ze[n]);
      const double ds = 0.125 * et[n] * (1 + r * xi[n]) * (1 + t * ze[n]);
      const double dt = 0.125 * ze[n] * (1 + r * xi[n]) * (1 + s * et[n]);
      for (int c = 0; c < 3; ++c) {
        J(c, 0) += dr * x[n][c];
        J(c, 1) += ds * x[n][c];
        J(c, 2) += dt * x[n][c];
      }
    }
    v += J.determinant();
  }
  return v;
}

/// Adds one hex; the node order is flipped (bottom face reversed) when the given order is
/// left-handed, so every element has a positive volume. Returns ρ·V added to `part_name`.
void addHex(Emitter& em, int part, const std::string& part_name, double density,
            std::array<int, 8> n) {
  double x[8][3];
  auto fill = [&] {
    for (int k = 0; k < 8; ++k)
      for (int c = 0; c < 3; ++c) x[k][c] = em.at(n[k])[c];
  };
  fill();
  if (hexVolume(x) < 0) {
    std::swap(n[1], n[3]);
    std::swap(n[5], n[7]);
    fill();
  }
  const double v = hexVolume(x);
  if (!(v > 0))
    throw InputError("organs: degenerate hex in part '" + part_name + "' (volume " +
                     std::to_string(v) + " m^3)");
  em.b.addElement(part, std::vector<int>(n.begin(), n.end()));
  em.out.part_mass_kg[part_name] += density * v;
}

/// Hexes of a structured node grid g[(k*(nj+1)+j)*(ni+1)+i]; `select(i,j,k)` picks the part
/// of each cell (−1: none).
void addGridHexes(Emitter& em, const std::vector<int>& g, int ni, int nj, int nk,
                  const std::function<int(int, int, int)>& select,
                  const std::map<int, std::pair<std::string, double>>& parts) {
  auto id = [&](int i, int j, int k) { return g[(k * (nj + 1) + j) * (ni + 1) + i]; };
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const int p = select(i, j, k);
        if (p < 0) continue;
        const auto& info = parts.at(p);
        addHex(em, p, info.first, info.second,
               {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
      }
}

/// The tip cells of a lung's C-grid P[(k*(nv+1)+j)*(nu+1)+i] by level k: for end 0 the rows
/// j = 0, 1 (cells j = 0), for end 1 the rows j = nv − 1, nv (cells j = nv − 1); every i.
struct LungTipLevel {
  std::array<double, 2> edge_m{0.0, 0.0};    ///< longest vertical edge in the layers below and above [m]
  std::array<bool, 2> outside{false, false};  ///< a tip cell below or above outside the limits
};

std::vector<LungTipLevel> lungTipLevels(const std::vector<Vector3d>& P, int nu, int nv, int nz) {
  auto gid = [&](int i, int j, int k) { return (k * (nv + 1) + j) * (nu + 1) + i; };
  std::vector<LungTipLevel> out(nz + 1);
  for (int k = 0; k < nz; ++k)  // layer k: levels k and k + 1
    for (int e = 0; e < 2; ++e) {
      const int j0 = e ? nv - 1 : 0;
      double l = 0;
      bool bad = false;
      for (int i = 0; i <= nu; ++i)
        for (const int j : {j0, j0 + 1}) l = std::max(l, (P[gid(i, j, k + 1)] - P[gid(i, j, k)]).norm());
      for (int i = 0; i < nu; ++i) {
        std::array<Vector3d, 8> c = {P[gid(i, j0, k)],         P[gid(i + 1, j0, k)],     P[gid(i + 1, j0 + 1, k)],
                                     P[gid(i, j0 + 1, k)],     P[gid(i, j0, k + 1)],     P[gid(i + 1, j0, k + 1)],
                                     P[gid(i + 1, j0 + 1, k + 1)], P[gid(i, j0 + 1, k + 1)]};
        if ((c[1] - c[0]).cross(c[3] - c[0]).dot(c[4] - c[0]) < 0) {  // the right lung is mirrored
          std::swap(c[1], c[3]);
          std::swap(c[5], c[7]);
        }
        bad = bad || hexQualityScore(c) < 1;
      }
      for (const int kk : {k, k + 1}) {
        out[kk].edge_m[e] = std::max(out[kk].edge_m[e], l);
        out[kk].outside[e] = out[kk].outside[e] || bad;
      }
    }
  return out;
}

/// Quality smoothing of a lung's C-grid P[(k*(nv+1)+j)*(nu+1)+i] (OrganOptions::
/// lung_smoothing_sweeps; models/thorax/hex_smooth.h): every node moves in its level plane
/// (z kept) and stays inside its level's section as built — the polygon of the section's
/// boundary nodes (medial i = 0, lateral i = nu, tips j = 0 and j = nv); a candidate outside
/// it is projected onto its nearest edge (boundary nodes slide along the section), and a
/// boundary node's move is refused when the chord to a ring neighbour would leave the polygon.
/// So the lung only shrinks: no node leaves the envelope/wall or comes nearer an obstacle.
void smoothLungGrid(std::vector<Vector3d>& P, int nu, int nv, int nz, int sweeps) {
  const int per_level = (nu + 1) * (nv + 1);
  auto gid = [&](int i, int j, int k) { return (k * (nv + 1) + j) * (nu + 1) + i; };
  // the boundary ring of level 0's index pattern: medial tip-to-tip, the j = nv tip, lateral
  // back, the j = 0 tip
  std::vector<int> ring;  // in-level indices
  for (int j = 0; j <= nv; ++j) ring.push_back(gid(0, j, 0));
  for (int i = 1; i <= nu; ++i) ring.push_back(gid(i, nv, 0));
  for (int j = nv - 1; j >= 0; --j) ring.push_back(gid(nu, j, 0));
  for (int i = nu - 1; i >= 1; --i) ring.push_back(gid(i, 0, 0));
  std::vector<int> ring_pos(per_level, -1);
  for (std::size_t r = 0; r < ring.size(); ++r) ring_pos[ring[r]] = static_cast<int>(r);
  const int nr = static_cast<int>(ring.size());
  std::vector<std::vector<Eigen::Vector2d>> poly(nz + 1);
  for (int k = 0; k <= nz; ++k)
    for (int r : ring) poly[k].push_back(P[k * per_level + r].head<2>());
  constexpr double kTol = 1e-7;  // [m] on the polygon counts as inside
  auto nearestOnPolygon = [&](const std::vector<Eigen::Vector2d>& pg, const Eigen::Vector2d& q, double& dist) {
    Eigen::Vector2d best = pg[0];
    dist = 1e300;
    for (int a = 0; a < nr; ++a) {
      const Eigen::Vector2d& u = pg[a];
      const Eigen::Vector2d& w = pg[(a + 1) % nr];
      const Eigen::Vector2d e = w - u;
      const double t = std::clamp(e.squaredNorm() > 0 ? (q - u).dot(e) / e.squaredNorm() : 0.0, 0.0, 1.0);
      const Eigen::Vector2d c = u + t * e;
      const double d = (q - c).norm();
      if (d < dist) {
        dist = d;
        best = c;
      }
    }
    return best;
  };
  auto inside = [&](const std::vector<Eigen::Vector2d>& pg, const Eigen::Vector2d& q) {
    double d;
    nearestOnPolygon(pg, q, d);
    if (d <= kTol) return true;
    bool in = false;  // crossing number
    for (int a = 0, b = nr - 1; a < nr; b = a++)
      if ((pg[a].y() > q.y()) != (pg[b].y() > q.y()) &&
          q.x() < (pg[b].x() - pg[a].x()) * (q.y() - pg[a].y()) / (pg[b].y() - pg[a].y()) + pg[a].x())
        in = !in;
    return in;
  };
  std::vector<std::array<int, 8>> hexes;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i)
        hexes.push_back({gid(i, j, k), gid(i + 1, j, k), gid(i + 1, j + 1, k), gid(i, j + 1, k), gid(i, j, k + 1),
                         gid(i + 1, j, k + 1), gid(i + 1, j + 1, k + 1), gid(i, j + 1, k + 1)});
  HexSmoothOptions so;
  so.max_sweeps = sweeps;
  smoothHexes(P, hexes, [&](int n, Vector3d& c, const std::vector<Vector3d>& x) {
    const int k = n / per_level, r = ring_pos[n % per_level];
    const auto& pg = poly[k];
    Eigen::Vector2d q = c.head<2>();
    if (!inside(pg, q)) {
      double d;
      q = nearestOnPolygon(pg, q, d);
      c.head<2>() = q;
    }
    if (r >= 0) {  // chords to the ring neighbours stay inside
      for (const int rn : {(r + 1) % nr, (r + nr - 1) % nr}) {
        const Eigen::Vector2d m = 0.5 * (q + x[k * per_level + ring[rn]].head<2>());
        if (!inside(pg, m)) return false;
      }
    }
    return true;
  }, so);
  if (std::getenv("COSTA_ORGANS_DEBUG")) {
    for (std::size_t e = 0; e < hexes.size(); ++e) {
      std::array<Vector3d, 8> c;
      for (int q = 0; q < 8; ++q) c[q] = P[hexes[e][q]];
      double s = 0;
      for (int i = 0; i < 4; ++i) s += (c[(i + 1) % 4] - c[i]).dot((c[(i + 3) % 4] - c[i]).cross(c[i + 4] - c[i]));
      if (s < 0) { std::swap(c[1], c[3]); std::swap(c[5], c[7]); }
      const double q = hexQualityScore(c);
      if (q >= 1) continue;
      const int i = e % nu, j = (e / nu) % nv, k = e / (nu * nv);
      std::fprintf(stderr, "lungdbg nu %d nv %d nz %d cell i %d j %d k %d q %.3f  u %.1f %.1f v %.1f %.1f z %.1f %.1f mm\n", nu, nv, nz, i, j, k, q,
                   1e3 * (P[gid(i + 1, j, k)] - P[gid(i, j, k)]).norm(), 1e3 * (P[gid(i + 1, j + 1, k)] - P[gid(i, j + 1, k)]).norm(),
                   1e3 * (P[gid(i, j + 1, k)] - P[gid(i, j, k)]).norm(), 1e3 * (P[gid(i + 1, j + 1, k)] - P[gid(i + 1, j, k)]).norm(),
                   1e3 * (P[gid(i, j, k + 1)] - P[gid(i, j, k)]).norm(), 1e3 * (P[gid(i + 1, j + 1, k + 1)] - P[gid(i + 1, j + 1, k)]).norm());
    }
  }
}

// ------------------------------------------------------------------ parametric maps

/// Equal-angle cubed-sphere direction of a point g on the cube surface (|g|∞ = 1):
/// tan(π g / 4) normalised (Ronchi et al. 1996).
Vector3d cubedSphereDirection(const Vector3d& g) {
  const Vector3d t(std::tan(kPi / 4 * g.x()), std::tan(kPi / 4 * g.y()), std::tan(kPi / 4 * g.z()));
  return t.normalized();
}

/// Direction of the SVC from the top of the ascending aorta with OrganOptions::wall, measured
/// from the right (−y) toward posterior (−x) [rad] (ASSUMED, see the SVC's placement).
constexpr double kSvcBehind = 70.0 * kPi / 180.0;

/// Blood layers of the heart's O-grid shells (between its core block and the myocardium).
constexpr int kHeartBloodLayers = 1;

/// Square [−1,1]² → unit disc, ring-wise blend of the square ring (inside) and the circle
/// (outer ring): k = max(|u|,|v|), c = (u,v)/k on the unit square, q = c/|c|,
/// p = k·((1−k) c + k q). Concentric rings, the outer one exactly the unit circle.
Eigen::Vector2d squareToDisc(double u, double v) {
  const double k = std::max(std::fabs(u), std::fabs(v));
  if (k <= 0) return {0, 0};
  const Eigen::Vector2d c(u / k, v / k);
  const Eigen::Vector2d q = c.normalized();
  return k * ((1 - k) * c + k * q);
}

/// Ordered boundary of an n×n grid (counter-clockwise in (i,j)): 4n entries of (i,j).
std::vector<std::array<int, 2>> gridBoundary(int n) {
  std::vector<std::array<int, 2>> r;
  for (int i = 0; i < n; ++i) r.push_back({i, 0});
  for (int j = 0; j < n; ++j) r.push_back({n, j});
  for (int i = n; i > 0; --i) r.push_back({i, n});
  for (int j = n; j > 0; --j) r.push_back({0, j});
  return r;
}

/// A butterfly (O-grid) section of the unit disc, the usual cure for a square grid mapped into
/// a circle (whose four corner cells get two edges on the circle: a 162° corner at n = 4,
/// 169° at n = 6, beyond the 160° limit of models/body/mesh_quality.h): an n×n inner block of
/// nodes s·((1 − w)(u, v) + w·squareToDisc(u, v)), (u, v) ∈ [−1, 1]² on the grid, and `rings`
/// layers of 4n cells from the block's boundary out to the circle, each ring node on the
/// straight line from its block boundary node to its circle point (equal_angle: the boundary's
/// half sides mapped to equal π/4 arcs, the equal-angle map of Ronchi et al. 1996 in 2-D; else
/// the boundary node's own direction, the same circle points as squareToDisc's). s, w, rings
/// chosen by measuring the section's least angle / least edge (models/organs/README.md,
/// session 7).
struct SectionGrid {
  std::vector<Eigen::Vector2d> p;          ///< nodes in the unit disc
  std::vector<std::array<int, 4>> quads;   ///< counter-clockwise in (u, v)
  std::vector<int> boundary;               ///< the 4n circle nodes, in gridBoundary(n)'s order
};

int ij0(const std::array<int, 2>& ij, int n) { return ij[1] * (n + 1) + ij[0]; }

SectionGrid butterflySection(int n, int rings, double s, double w, bool equal_angle) {
  SectionGrid g;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double u = 2.0 * i / n - 1, v = 2.0 * j / n - 1;
      g.p.push_back(s * ((1 - w) * Eigen::Vector2d(u, v) + w * squareToDisc(u, v)));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      g.quads.push_back({j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i});
  const auto bnd = gridBoundary(n);
  const int m = static_cast<int>(bnd.size());
  std::vector<int> prev;
  for (const auto& ij : bnd) prev.push_back(ij[1] * (n + 1) + ij[0]);
  std::vector<Eigen::Vector2d> circle;
  for (const auto& ij : bnd) {
    const double u = 2.0 * ij[0] / n - 1, v = 2.0 * ij[1] / n - 1;
    double th;
    if (!equal_angle) {
      th = std::atan2(v, u);
    } else if (u >= 1 - 1e-12) {
      th = kPi / 4 * v;
    } else if (v >= 1 - 1e-12) {
      th = kPi / 2 - kPi / 4 * u;
    } else if (u <= -1 + 1e-12) {
      th = kPi - kPi / 4 * v;
    } else {
      th = 3 * kPi / 2 + kPi / 4 * u;
    }
    circle.emplace_back(std::cos(th), std::sin(th));
  }
  for (int l = 1; l <= rings; ++l) {
    const double t = double(l) / rings;
    std::vector<int> cur;
    for (int b = 0; b < m; ++b) {
      const Eigen::Vector2d& inner = g.p[static_cast<size_t>(ij0(bnd[b], n))];
      cur.push_back(static_cast<int>(g.p.size()));
      g.p.push_back((1 - t) * inner + t * circle[b]);
    }
    // ring cell b: block-side edge (b, b+1) inward, counter-clockwise with the outward layer
    for (int b = 0; b < m; ++b) {
      const int b1 = (b + 1) % m;
      g.quads.push_back({prev[b], cur[b], cur[b1], prev[b1]});
    }
    prev = cur;
  }
  g.boundary = prev;
  return g;
}

// ------------------------------------------------------------------ obstacles

/// Something the lungs must wrap: its lateral extent [y_lo, y_hi] at (x, z) (empty: lo > hi).
struct Obstacle {
  std::function<bool(double x, double z, double& lo, double& hi)> extent;
};

/// A rotated ellipsoid (centre c, axes = columns of R, semi-axes s).
struct Ellipsoid {
  Vector3d c;
  Eigen::Matrix3d R;
  Vector3d s;
  /// Ellipse norm ρ(p) = |diag(1/s) Rᵀ (p − c)| (< 1 inside).
  double norm(const Vector3d& p) const {
    const Vector3d q = R.transpose() * (p - c);
    return std::sqrt(std::pow(q.x() / s.x(), 2) + std::pow(q.y() / s.y(), 2) +
                     std::pow(q.z() / s.z(), 2));
  }
  /// Half-extent along the unit direction n: √(Σ s_i² (R_i·n)²).
  double support(const Vector3d& n) const {
    double h = 0;
    for (int i = 0; i < 3; ++i) h += std::pow(s[i] * R.col(i).dot(n), 2);
    return std::sqrt(h);
  }
  /// Distance [m] from p to the surface (exact for p outside: the nearest point
  /// x_i = s_i² q_i / (s_i² + t) with Σ (s_i q_i / (s_i² + t))² = 1, t ≥ 0 by bisection, q the
  /// local coordinates); for p inside a negative first-order estimate −(1 − ρ)·min s.
  double distance(const Vector3d& p, Vector3d* nearest = nullptr) const {
    const Vector3d q = R.transpose() * (p - c);
    const double rho = norm(p);
    if (rho <= 1) {
      if (nearest) *nearest = c + (p - c) / std::max(rho, 1e-12);
      return -(1 - rho) * s.minCoeff();
    }
    auto F = [&](double t) {
      double f = 0;
      for (int i = 0; i < 3; ++i) f += std::pow(s[i] * q[i] / (s[i] * s[i] + t), 2);
      return f - 1;
    };
    double lo = 0, hi = s.maxCoeff() * q.norm() + 1.0;
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (lo + hi);
      if (F(m) > 0) lo = m; else hi = m;
    }
    const double t = 0.5 * (lo + hi);
    Vector3d x;
    for (int i = 0; i < 3; ++i) x[i] = s[i] * s[i] * q[i] / (s[i] * s[i] + t);
    if (nearest) *nearest = c + R * x;
    return (q - x).norm();
  }
  /// The y interval of the line {(x, ·, z)} inside the ellipsoid inflated by `grow` [m].
  bool yExtent(double x, double z, double grow, double& lo, double& hi) const {
    const Vector3d sg = s.array() + grow;
    Eigen::Matrix3d M = R * Eigen::Vector3d(1 / (sg.x() * sg.x()), 1 / (sg.y() * sg.y()),
                                            1 / (sg.z() * sg.z()))
                                .asDiagonal() *
                        R.transpose();
    const double qx = x - c.x(), qz = z - c.z();
    const double A = M(1, 1), B = 2 * (M(0, 1) * qx + M(1, 2) * qz),
                 C = M(0, 0) * qx * qx + 2 * M(0, 2) * qx * qz + M(2, 2) * qz * qz - 1;
    const double disc = B * B - 4 * A * C;
    if (disc < 0) return false;
    const double r = std::sqrt(disc);
    lo = c.y() + (-B - r) / (2 * A);
    hi = c.y() + (-B + r) / (2 * A);
    return true;
  }
};

/// A swept tube as spheres along its centreline (dense samples, radius per sample).
Obstacle tubeObstacle(std::vector<Vector3d> centres, std::vector<double> radii, double grow) {
  return {[centres = std::move(centres), radii = std::move(radii), grow](double x, double z,
                                                                         double& lo, double& hi) {
    bool any = false;
    for (size_t i = 0; i < centres.size(); ++i) {
      const double r = radii[i] + grow;
      const double d2 = std::pow(x - centres[i].x(), 2) + std::pow(z - centres[i].z(), 2);
      if (d2 >= r * r) continue;
      const double h = std::sqrt(r * r - d2);
      if (!any) {
        lo = centres[i].y() - h;
        hi = centres[i].y() + h;
        any = true;
      } else {
        lo = std::min(lo, centres[i].y() - h);
        hi = std::max(hi, centres[i].y() + h);
      }
    }
    return any;
  }};
}

// ------------------------------------------------------------------ vessel sweep

struct Centreline {
  std::vector<Vector3d> p;
  std::vector<double> r;
};

/// Resamples a dense polyline (with radii) at uniform arc-length spacing ≈ h.
Centreline resample(const Centreline& dense, double h) {
  std::vector<double> s(dense.p.size(), 0.0);
  for (size_t i = 1; i < dense.p.size(); ++i) s[i] = s[i - 1] + (dense.p[i] - dense.p[i - 1]).norm();
  const int n = std::max(2, static_cast<int>(std::lround(s.back() / h)));
  Centreline out;
  size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double sk = s.back() * k / n;
    while (j + 2 < s.size() && s[j + 1] < sk) ++j;
    const double t = (s[j + 1] > s[j]) ? std::clamp((sk - s[j]) / (s[j + 1] - s[j]), 0.0, 1.0) : 0.0;
    out.p.push_back((1 - t) * dense.p[j] + t * dense.p[j + 1]);
    out.r.push_back((1 - t) * dense.r[j] + t * dense.r[j + 1]);
  }
  return out;
}

struct Tube {
  /// per station: the section's nodes (SectionGrid order; fluid tubes: −1 inside the
  /// intermediate sections, which have their ring only)
  std::vector<std::vector<int>> station_nodes;
  std::vector<std::vector<int>> ring_nodes;     ///< per station: the 4n boundary nodes
  std::vector<Vector3d> centre;
  std::vector<double> radius;
  /// fluid tubes: the closed surface (wall quads + the two end caps), 4 node indices per quad,
  /// right-hand normal OUT of the fluid
  std::vector<int> cavity_faces;
};

/// The vessels' section: a butterfly of n×n inner cells and one ring of 4n cells (the wall ring
/// the same 4n circle points as the square grid of sessions 1–6, so the wall shells, their mass
/// and the fluid cavities' V0 do not change). s: the block's half-side, chosen by measuring the
/// section (n = 4: s 0.52, least edge 0.26 r, angles 63–135°; n = 6: s 0.56, least edge 0.19 r,
/// angles 56–135°), against the square grid's 57–162° (n = 4) and 54–169° (n = 6).
/// Largest tilt of a vessel's end section against its end chord [rad] (sweepTube).
constexpr double kMaxEndTilt = 20.0 * kPi / 180.0;

SectionGrid vesselSection(int n) { return butterflySection(n, 1, n <= 4 ? 0.52 : 0.56, 0.0, false); }

/// Sweeps a butterfly disc section (vesselSection(n)) along the centreline (parallel-transport
/// frames), blood hexes in `blood_part`, Belytschko–Tsay wall quads on the outer surface in
/// `wall_part` (sharing the outer nodes). `fluid` (OrganOptions::vessel_blood = "fluid_cavity"):
/// no blood hexes and no nodes inside the intermediate sections; the two end sections are
/// closed by caps of wall shells (the section's quads) and the wall + caps are returned as a
/// closed surface (Tube::cavity_faces) for a deformable/ FluidCavity.
Tube sweepTube(Emitter& em, const Centreline& cl, int n, int blood_part, const std::string& blood_name,
               double blood_density, int wall_part, const std::string& wall_name,
               double wall_density, double wall_thickness, const Vector3d& t_start,
               const Vector3d& t_end, bool fluid = false) {
  Tube t;
  const SectionGrid sec = vesselSection(n);
  std::vector<char> on_ring(sec.p.size(), 0);
  for (int id : sec.boundary) on_ring[static_cast<size_t>(id)] = 1;
  const int ns = static_cast<int>(cl.p.size());
  Vector3d n1 = Vector3d::UnitX();
  for (int k = 0; k < ns; ++k) {
    // tangent: central difference; at the ends the given directions (zero: one-sided)
    Vector3d tan = (cl.p[std::min(k + 1, ns - 1)] - cl.p[std::max(k - 1, 0)]).normalized();
    if (k == 0 && t_start.norm() > 0) tan = t_start.normalized();
    if (k == ns - 1 && t_end.norm() > 0) tan = t_end.normalized();
    if ((k == 0 || k == ns - 1) && ns > 1) {
      // An end section given its own normal is tilted at most kMaxEndTilt from the end chord's
      // normal plane: a section of radius r tilted by α against a chord of length h shortens
      // the cells on one side to h − 2 r tan α, folded beyond tan α = h / (2 r) (the descending
      // aorta's last cell in the fitted thesis cavity had a scaled Jacobian of −0.25).
      const Vector3d chord = (k == 0 ? cl.p[1] - cl.p[0] : cl.p[k] - cl.p[k - 1]).normalized();
      const double c = std::clamp(tan.dot(chord), -1.0, 1.0);
      if (std::acos(c) > kMaxEndTilt) {
        const Vector3d perp = (tan - c * chord).normalized();
        tan = std::cos(kMaxEndTilt) * chord + std::sin(kMaxEndTilt) * perp;
      }
    }
    if (k == 0) {
      const Vector3d ref = std::fabs(tan.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
      n1 = (ref - ref.dot(tan) * tan).normalized();
    } else {
      n1 = (n1 - n1.dot(tan) * tan).normalized();
    }
    const Vector3d n2 = tan.cross(n1);
    std::vector<int> nodes;
    const bool full = !fluid || k == 0 || k == ns - 1;  // fluid: interior nodes at the caps only
    for (size_t q = 0; q < sec.p.size(); ++q) {
      if (!full && !on_ring[q]) {
        nodes.push_back(-1);
        continue;
      }
      const Eigen::Vector2d& d = sec.p[q];
      nodes.push_back(em.node(cl.p[k] + cl.r[k] * (d.x() * n1 + d.y() * n2)));
    }
    std::vector<int> ring;
    for (int id : sec.boundary) ring.push_back(nodes[static_cast<size_t>(id)]);
    t.station_nodes.push_back(std::move(nodes));
    t.ring_nodes.push_back(std::move(ring));
    t.centre.push_back(cl.p[k]);
    t.radius.push_back(cl.r[k]);
  }
  // Blood hexes between consecutive stations (the section's quads are counter-clockwise in
  // (n1, n2), n1 × n2 = the tangent: positive hexes).
  for (int k = 0; k + 1 < ns && !fluid; ++k) {
    const auto& a = t.station_nodes[k];
    const auto& b = t.station_nodes[k + 1];
    for (const auto& q : sec.quads)
      addHex(em, blood_part, blood_name, blood_density,
             {a[q[0]], a[q[1]], a[q[2]], a[q[3]], b[q[0]], b[q[1]], b[q[2]], b[q[3]]});
  }
  // Wall shells on the outer surface.
  for (int k = 0; k + 1 < ns; ++k) {
    const auto& ra = t.ring_nodes[k];
    const auto& rb = t.ring_nodes[k + 1];
    const int m = static_cast<int>(ra.size());
    for (int q = 0; q < m; ++q) {
      const int q1 = (q + 1) % m;
      em.b.addElement(wall_part, {ra[q], ra[q1], rb[q1], rb[q]});
      const Vector3d& p0 = em.at(ra[q]);
      const Vector3d& p1 = em.at(ra[q1]);
      const Vector3d& p2 = em.at(rb[q1]);
      const Vector3d& p3 = em.at(rb[q]);
      const double area = 0.5 * ((p2 - p0).cross(p3 - p1)).norm();
      em.out.part_mass_kg[wall_name] += wall_density * wall_thickness * area;
    }
  }
  if (!fluid) return t;
  // Fluid tube: end caps (wall shells on the section's quads) and the closed cavity surface,
  // each quad oriented away from the fluid: wall quads away from the local centreline point,
  // caps along the outward tangent.
  for (int k = 0; k + 1 < ns; ++k) {
    const auto& ra = t.ring_nodes[k];
    const auto& rb = t.ring_nodes[k + 1];
    const int m = static_cast<int>(ra.size());
    const Vector3d axis = 0.5 * (t.centre[k] + t.centre[k + 1]);
    for (int q = 0; q < m; ++q) {
      const int q1 = (q + 1) % m;
      const Vector3d mid = 0.25 * (em.at(ra[q]) + em.at(ra[q1]) + em.at(rb[q1]) + em.at(rb[q]));
      appendOutwardQuad(em, {ra[q], ra[q1], rb[q1], rb[q]}, mid - axis, t.cavity_faces);
    }
  }
  for (const int k : {0, ns - 1}) {
    const auto& s = t.station_nodes[k];
    const Vector3d outward = k == 0 ? Vector3d(t.centre[0] - t.centre[1]) : Vector3d(t.centre[k] - t.centre[k - 1]);
    for (const auto& sq : sec.quads) {
      const std::array<int, 4> q{s[sq[0]], s[sq[1]], s[sq[2]], s[sq[3]]};
      em.b.addElement(wall_part, {q[0], q[1], q[2], q[3]});
      const double area = 0.5 * ((em.at(q[2]) - em.at(q[0])).cross(em.at(q[3]) - em.at(q[1]))).norm();
      em.out.part_mass_kg[wall_name] += wall_density * wall_thickness * area;
      appendOutwardQuad(em, q, outward, t.cavity_faces);
    }
  }
  return t;
}

// ------------------------------------------------------------------ material cards

struct Cards {
  int heart, heart_blood, lung, blood, vessel_wall, diaphragm;
  double rho_heart, rho_blood, rho_lung, rho_wall, rho_diaphragm;
};

Cards addMaterials(fe::MeshBuilder& b, bool thesis, const Vector3d& fibre, double k_blood, bool muscle_heart) {
  Cards c{};
  // Densities. "thesis": the thesis lists no organ densities; its model's soft tissue is
  // water (thesis 3.7.1, Deng 1999: "the density of water ... the major component of soft
  // tissue") and the lung card's own ρ = 200 kg/m³ [Vaw]. "filled": [ICRU].
  c.rho_heart = thesis ? 1000.0 : 1050.0;
  c.rho_blood = thesis ? 1000.0 : 1060.0;
  c.rho_lung = thesis ? 200.0 : 260.0;
  c.rho_wall = thesis ? 1000.0 : 1050.0;
  c.rho_diaphragm = thesis ? 1000.0 : 1050.0;
  const std::string src = "models/organs/organs.cpp";
  // Blood-like solid (thesis 2.3.3–2.3.4: "linear elastic fluid" / "linear elastic solid"):
  // bulk modulus K (default water's 2.2 GPa, OrganOptions), ν = 0.4999 → E = 3K(1 − 2ν)
  // (1.32 MPa for water's K), shear modulus G = E/(2(1+ν)) (0.44 MPa): a near-fluid solid;
  // ASSUMED, the thesis gives no value.
  const double nu_blood = 0.4999;
  const double e_blood = 3 * k_blood * (1 - 2 * nu_blood);
  auto solid = [&](const std::string& name, const std::string& type,
                   const std::map<std::string, double>& p) {
    return b.addMaterial(name, fe::solidMaterial(fe::makeMaterial(type, p, src + ": " + name)));
  };
  // Heart: Guccione [Guc]; the Lagrange multiplier replaced by the bulk penalty K/2 (ln J)²
  // with K = 2.2 GPa (water, as the LS-DYNA heart cards of thorax models, e.g. [Vaw]'s paper:
  // K 2.2e9). Card fibre: the heart's breadth axis, used only if applyHeartFibres is not called.
  // OrganOptions::heart_myocardium = "muscle": models/tissue's rate-dependent muscle card
  // (thesis Table 3.1, simplified rubber, K 2.48 GPa) at the heart's density instead — an
  // ASSUMED stand-in for the myocardium at impact rates (Guccione's constants are passive,
  // quasi-static: C = 0.88 kPa, small-strain shear C·b/2 ≈ 1 kPa).
  // TENSION −1 (not Table 3.1's 0): the rate term then only dissipates (unloading on the
  // lowest-rate curve, deformable/materials/simplified_rubber.h). With TENSION 0 the ringing
  // heart returned more work than it took: kroell 6.67 with the impact-study options (K5,
  // models/organs/README.md, 2026-12-14) drove its internal energy to −21 J at 36 ms and −60 J
  // at 49.8 ms (node speeds to 37 m/s) until the heart–diaphragm contact blew up. The body's
  // muscle-card flesh keeps TENSION 0 (cases/sled/README.md, myocardium bullet).
  if (muscle_heart)
    c.heart = b.addMaterial("heart_myocardium", fe::solidMaterial(heartMuscleCard(c.rho_heart)));
  else
    c.heart = solid("heart_myocardium", "guccione_heart",
                    {{"RO", c.rho_heart}, {"K", 2.2e9}, {"C", 880.0}, {"B1", 18.5}, {"B2", 3.58},
                     {"B3", 1.63}, {"AX", fibre.x()}, {"AY", fibre.y()}, {"AZ", fibre.z()}});
  c.heart_blood = solid("heart_blood", "elastic", {{"RO", c.rho_blood}, {"E", e_blood}, {"PR", nu_blood}});
  c.blood = solid("vessel_blood", "elastic", {{"RO", c.rho_blood}, {"E", e_blood}, {"PR", nu_blood}});
  // Lung [Vaw] (thesis eq. 2.1–2.2 with the documented departures of lung.h).
  c.lung = solid("lung", "lung_tissue",
                 {{"RO", c.rho_lung}, {"K", 1e5}, {"C", 0.5035}, {"DELTA", 2.5e-4}, {"ALPHA", 0.183},
                  {"BETA", -0.291}, {"C1", 0.004825}, {"C2", 2.71}});
  // Vessel wall: linear elastic as the thesis (2.3.4, after Abe 1996); E = 5 MPa ASSUMED: the
  // secant to failure of the dynamic uniaxial aorta tests [MM] (3.53 MPa / 0.64 ≈ 5.5 MPa).
  c.vessel_wall = solid("vessel_wall", "elastic", {{"RO", c.rho_wall}, {"E", 5e6}, {"PR", 0.45}});
  // Diaphragm: passive muscle, linear elastic E = 1 MPa, ν = 0.45 (ASSUMED: passive skeletal
  // muscle is 0.1–1 MPa at small strain; the central tendon, much stiffer, is not separated).
  c.diaphragm = solid("diaphragm", "elastic", {{"RO", c.rho_diaphragm}, {"E", 1e6}, {"PR", 0.45}});
  return c;
}

int addSolidPart(fe::MeshBuilder& b, OrgansMesh& out, const std::string& name, int material,
                 fe::ElementType type = fe::ElementType::kHex8OnePoint) {
  fe::Part p;
  p.name = name;
  p.material = material;
  p.type = type;
  const int i = b.addPart(p);
  out.part[name] = i;
  out.part_mass_kg[name] = 0;
  return i;
}

// Lateral width of the cage's inner surface per rib level relative to rib 6 (ribs 1..10).
// ASSUMED shape of the barrel-shaped cage (widest at ribs 7–8, the apex narrow), read from
// the frontal outline of the cage in [MD]; the rib-6 value is the thesis target.
constexpr double kLateralFraction[10] = {0.58, 0.72, 0.83, 0.91, 0.96, 1.00, 1.02, 1.03, 1.02, 1.00};

}  // namespace

// ====================================================================== envelope

CavityLevel CavityEnvelope::at(double z) const {
  if (levels.empty()) throw InputError("organs: empty cavity envelope");
  if (z <= levels.front().z) return levels.front();
  if (z >= levels.back().z) return levels.back();
  for (size_t i = 0; i + 1 < levels.size(); ++i) {
    const CavityLevel& a = levels[i];
    const CavityLevel& b = levels[i + 1];
    if (z >= a.z && z <= b.z) {
      const double t = (b.z > a.z) ? (z - a.z) / (b.z - a.z) : 0.0;
      return {z, (1 - t) * a.x_centre + t * b.x_centre, (1 - t) * a.semi_ap + t * b.semi_ap,
              (1 - t) * a.semi_lat + t * b.semi_lat};
    }
  }
  return levels.back();
}

double CavityEnvelope::clearance(const Vector3d& p) const {
  const CavityLevel l = at(p.z());
  // Distance from (u, v) = (x − x_c, y) to the ellipse (u/a)² + (v/b)² = 1 in the horizontal
  // plane: nearest point (a cos θ, b sin θ) with (P(θ) − q)·P'(θ) = 0, by Newton from the best
  // of 32 samples (the distance function is smooth near its minimum). Signed: > 0 inside.
  const double u = p.x() - l.x_centre, v = p.y(), A = l.semi_ap, B = l.semi_lat;
  auto dist2 = [&](double th) { return std::pow(A * std::cos(th) - u, 2) + std::pow(B * std::sin(th) - v, 2); };
  double th = 0, best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 32; ++i) {
    const double t = 2 * kPi * i / 32, d2 = dist2(t);
    if (d2 < best) {
      best = d2;
      th = t;
    }
  }
  for (int it = 0; it < 30; ++it) {
    const double c = std::cos(th), s = std::sin(th);
    const double f = (A * c - u) * (-A * s) + (B * s - v) * (B * c);
    const double df = A * A * s * s - (A * c - u) * A * c + B * B * c * c - (B * s - v) * B * s;
    if (!(df > 0)) break;
    const double step = std::clamp(f / df, -0.2, 0.2);
    th -= step;
    if (std::fabs(step) < 1e-14) break;
  }
  const double dist = std::sqrt(std::min(best, dist2(th)));
  const double rho2 = std::pow(u / A, 2) + std::pow(v / B, 2);
  const double radial = rho2 <= 1 ? dist : -dist;
  return std::min({radial, p.z() - z_bottom(), z_top() - p.z()});
}

CavityEnvelope cavityEnvelope(const Anatomy& a, const OrganOptions& o) {
  const Spine spine = thoracicSpine(a);
  CavityEnvelope env;
  // Diaphragm: its lower surface at the mean of the xiphoid tip and the rib-10 heads
  // (issue #6 brief: "closing the cavity at the xiphoid/rib-10 level").
  const double z_dia = 0.5 * (a.xiphoid_G.z() + meanZ(a.costovertebral_G[9]));
  // Posterior inner surface: the posterior skin plus the wall, following the spine's curve:
  // x_post(z) = x_vertebra(z) − (posterior skin→vertebra − wall).
  const double post_offset = a.posterior_skin_to_vertebra_m - o.wall_thickness_m;
  // Anterior inner surface: the posterior face of the sternum, x_st(z) − t_st/2.
  const double half_width6 = 0.5 * a.chest_width_m - o.wall_thickness_m;
  auto level = [&](double z, double lat_fraction) {
    const double x_ant = sternumX(a, z) - 0.5 * a.sternum_thickness_m;
    const double x_post = spine.at(z).x() - post_offset;
    if (!(x_ant > x_post + 0.05))
      throw InputError("organs: landmarks leave no antero-posterior room at z = " +
                       std::to_string(z) + " m (sternum x " + std::to_string(x_ant) +
                       ", posterior wall x " + std::to_string(x_post) + ")");
    return CavityLevel{z, 0.5 * (x_ant + x_post), 0.5 * (x_ant - x_post), half_width6 * lat_fraction};
  };
  std::vector<CavityLevel> lv;
  for (int r = 0; r < 10; ++r) {
    const double z = meanZ(a.costovertebral_G[r]);
    if (z > z_dia) lv.push_back(level(z, kLateralFraction[r]));
  }
  // The bottom level at the diaphragm with the fraction of the rib just above.
  double frac_bottom = kLateralFraction[9];
  for (int r = 9; r >= 0; --r)
    if (meanZ(a.costovertebral_G[r]) > z_dia) {
      frac_bottom = kLateralFraction[r];
      break;
    }
  lv.push_back(level(z_dia, frac_bottom));
  std::sort(lv.begin(), lv.end(), [](const CavityLevel& p, const CavityLevel& q) { return p.z < q.z; });
  env.levels = lv;
  return env;
}

double OrgansMesh::total_mass_kg() const {
  double m = 0;
  for (const auto& [name, v] : part_mass_kg) m += v;
  return m;
}

double minScaledJacobian(const double x[8][3]) {
  double mn = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    int a, b, c;
    if (k < 4) {
      a = (k + 1) % 4;
      b = (k + 3) % 4;
      c = k + 4;
    } else {
      a = 4 + (k - 4 + 3) % 4;
      b = 4 + (k - 4 + 1) % 4;
      c = k - 4;
    }
    Vector3d e[3];
    const int nb[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) e[i] = Vector3d(x[nb[i]][0] - x[k][0], x[nb[i]][1] - x[k][1], x[nb[i]][2] - x[k][2]);
    const double len = e[0].norm() * e[1].norm() * e[2].norm();
    mn = std::min(mn, len > 0 ? e[0].cross(e[1]).dot(e[2]) / len : -1.0);
  }
  return mn;
}

// ====================================================================== organs

namespace {

/// The cavity envelope inscribed in the thoracic wall's inner surface: levels every ≈ 10 mm from
/// the landmark envelope's bottom (diaphragm) to its top (rib-1 heads); at each height z, 72
/// horizontal rays from (x_c, 0, z) of the landmark level give the wall's section (a ray that
/// misses — the open thoracic inlet above the anterior part of the rib-1 ring — takes the
/// landmark ellipse's point instead); the level is the ellipse centred on y = 0 of largest area
/// a·b with no section point inside it, over centres x_c ± 30 mm (1 mm steps in a, 2.5 mm in
/// x_c). Between the rays the section may come a little closer: buildOrgans measures and
/// corrects that on the built nodes.
CavityEnvelope envelopeInsideWall(const InnerWall& wall, const CavityEnvelope& landmarks) {
  CavityEnvelope env;
  const double z0 = landmarks.z_bottom(), z1 = landmarks.z_top();
  const int nz = std::max(2, static_cast<int>(std::ceil((z1 - z0) / 0.010)));
  const int nr = 72;
  for (int k = 0; k <= nz; ++k) {
    const double z = z0 + (z1 - z0) * k / nz;
    const CavityLevel g = landmarks.at(z);
    std::vector<Eigen::Vector2d> pts;
    int misses = 0;
    for (int r = 0; r < nr; ++r) {
      const double ph = 2 * kPi * r / nr;
      const Vector3d u(std::cos(ph), std::sin(ph), 0);
      const double t = wall.ray(Vector3d(g.x_centre, 0, z), u);
      if (t > 0) {
        pts.emplace_back(g.x_centre + t * u.x(), t * u.y());
      } else {
        ++misses;
        // the level below's ellipse along u (the landmark one at the bottom level):
        // ρ = 1/√(cos²/a² + sin²/b²) from its centre
        const CavityLevel& b = env.levels.empty() ? g : env.levels.back();
        const double rho = 1 / std::sqrt(std::pow(u.x() / b.semi_ap, 2) + std::pow(u.y() / b.semi_lat, 2));
        pts.emplace_back(b.x_centre + rho * u.x(), rho * u.y());
      }
    }
    // The wall's top: above the last height where at most a quarter of the rays miss, the
    // cage is open (the thoracic inlet): the envelope ends there.
    if (misses > nr / 4 && env.levels.size() >= 2) break;
    double best = -1;
    CavityLevel lv{z, g.x_centre, 0, 0};
    for (int ic = -12; ic <= 12; ++ic) {
      const double xc = g.x_centre + 0.0025 * ic;
      double ymax = 0;
      for (const auto& q : pts) ymax = std::max(ymax, std::fabs(q.y()));
      for (double sa = 0.02; sa <= 0.25; sa += 0.001) {
        // largest b: every point (dx, dy) with |dx| < a needs (dx/a)² + (dy/b)² ≥ 1
        double sb = ymax;
        bool ok = true;
        for (const auto& q : pts) {
          const double dx = q.x() - xc, dy = q.y();
          const double f = 1 - (dx / sa) * (dx / sa);
          if (f <= 0) continue;
          sb = std::min(sb, std::fabs(dy) / std::sqrt(f));
          if (std::fabs(dy) < 1e-9) ok = false;  // a point on the axis inside the ellipse
        }
        if (!ok || sb <= 0.02) continue;
        if (sa * sb > best) {
          best = sa * sb;
          lv = {z, xc, sa, sb};
        }
      }
    }
    if (!(best > 0))
      throw InputError("organs: the thoracic wall's inner section at z = " + std::to_string(z) +
                       " m leaves no room for the organs");
    env.levels.push_back(lv);
    if (std::getenv("COSTA_ORGANS_DEBUG"))
      std::fprintf(stderr, "wall level z %.4f: landmark xc %.4f a %.4f b %.4f | wall xc %.4f a %.4f b %.4f (%d rays missed)\n",
                   z, g.x_centre, g.semi_ap, g.semi_lat, lv.x_centre, lv.semi_ap, lv.semi_lat, misses);
  }
  return env;
}

/// The organs inside the envelope `envelope`; the diaphragm's rim `dia_inset_m` inside it.
OrgansMesh buildOrgansIn(fe::MeshBuilder& builder, const Anatomy& a, const OrganOptions& o,
                         const CavityEnvelope& envelope, double dia_inset_m) {
  const bool thesis = o.cavity == "thesis";
  Resolution res = resolutionOf(o.resolution);
  if (o.heart_wall_layers != 0) res.heart_layers = o.heart_wall_layers;  // checkOrganOptions: 1..8
  const bool fluid_heart = o.heart_blood == "fluid_cavity";
  const bool muscle_heart = o.heart_myocardium == "muscle";
  const bool fluid_vessels = o.vessel_blood == "fluid_cavity";
  // The part a vessel's glues and contacts attach to: its blood hexes, or (fluid) its wall shells.
  const std::string aorta_body = fluid_vessels ? "aorta_wall" : "aorta_blood";
  const std::string svc_body = fluid_vessels ? "svc_wall" : "svc_blood";
  const bool smooth_lung = o.lung_mesh == "smooth";
  if (smooth_lung) res.lung_nu = o.resolution == "coarse" ? 2 : 3;
  const double gap = thesis ? o.thesis_gap_m : o.filled_gap_m;

  OrgansMesh out;
  out.envelope = envelope;
  const CavityEnvelope& env = out.envelope;
  const Spine spine = thoracicSpine(a);
  Emitter em(builder, out);

  // ---------------- diaphragm geometry
  // One hex layer, 5 mm thick (ASSUMED, the upper end of the measured thickness: ultrasound in
  // the zone of apposition 1.7 ± 0.2 mm at FRC, 4.5 ± 0.9 mm at TLC — Ueki et al., Thorax 50
  // (1995) 1157–61 — and 1.2–2.3 mm across the dome, Ultrasound Med Biol 48 (2022) 1833–39;
  // one layer so that the diaphragm's faces can take part in hex surface contact and tied
  // contact, and not thinner: its cells' stable step and aspect).
  const double t_dia = 0.005;
  const double z_dia = env.z_bottom();
  out.z_diaphragm_m = z_dia;
  const double z_floor = z_dia + t_dia + gap;  // lowest z of the organs above the diaphragm

  // ---------------- heart geometry
  // Long axis base → apex pointing left, anterior and inferior (ASSUMED direction
  // (0.40, 0.78, −0.45)/|·|: ≈ 63° from the sagittal plane, ≈ 27° below the horizontal; the
  // apex at the left 5th intercostal space, the heart lying on the diaphragm [MD]).
  // Semi-axes 60 × 46 × 32 mm (long, breadth, antero-posterior thickness): [Gray]'s
  // 12 × 8.5 × 6 cm, slightly enlarged (ASSUMED) — a full-size in-vivo heart (≈ 0.75 L with
  // its chamber blood) does not fit between the sternum and the spine of this cage together
  // with the descending aorta, so the heart here holds less blood than a living one.
  Ellipsoid heart;
  const Vector3d d = Vector3d(0.40, 0.78, -0.45).normalized();
  const Vector3d e3 = (Vector3d::UnitX() - Vector3d::UnitX().dot(d) * d).normalized();
  const Vector3d e2 = d.cross(e3);
  heart.R.col(0) = d;
  heart.R.col(1) = e2;
  heart.R.col(2) = e3;
  heart.s = Vector3d(0.060, 0.046, 0.032);
  // Placement: 25 mm left of the midline (ASSUMED: two thirds of the heart left of the
  // midline [MD]); resting on the diaphragm; its anterior surface behind the sternum; then
  // pushed inward until every surface point clears the envelope by the gap.
  {
    const double hz = heart.support(Vector3d::UnitZ()), hx = heart.support(Vector3d::UnitX());
    const double cz = z_floor + hz;
    const CavityLevel l = env.at(cz);
    heart.c = Vector3d(l.x_centre + l.semi_ap - gap - hx, 0.025, cz);
    // Sample directions: a 24 × 13 grid and those of the mesh's surface nodes (the outer
    // layer of the O-grid lies exactly on the ellipsoid at the cubed-sphere directions).
    std::vector<Vector3d> dirs;
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j <= 12; ++j) {
        const double th = kPi * j / 12, ph = 2 * kPi * i / 24;
        dirs.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      }
    {
      const int n = res.heart_n;
      for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
          for (int i = 0; i <= n; ++i)
            if (i == 0 || j == 0 || k == 0 || i == n || j == n || k == n)
              dirs.push_back(cubedSphereDirection(Vector3d(2.0 * i / n - 1, 2.0 * j / n - 1, 2.0 * k / n - 1)));
    }
    for (int it = 0; it < 400; ++it) {
      double worst = std::numeric_limits<double>::infinity();
      Vector3d wp;
      for (const Vector3d& u : dirs) {
        {
          const Vector3d p = heart.c + heart.R * (heart.s.array() * u.array()).matrix();
          const double cl = env.clearance(p) - gap - ((p.z() < z_floor) ? (z_floor - p.z()) : 0.0);
          if (cl < worst) {
            worst = cl;
            wp = p;
          }
        }
      }
      if (worst >= 0) break;
      const CavityLevel l2 = env.at(wp.z());
      Vector3d inward(l2.x_centre - wp.x(), -wp.y(), 0);
      if (wp.z() < z_floor + 1e-3 || env.z_top() - wp.z() < gap) inward = Vector3d(0, 0, wp.z() < z_floor + 1e-3 ? 1 : -1);
      heart.c += 0.001 * inward.normalized();
    }
  }
  out.heart_centre = heart.c;
  out.heart_axes = heart.R;
  out.heart_semi_axes = heart.s;
  out.geometry_m["heart_centre_x"] = heart.c.x();
  out.geometry_m["heart_centre_y"] = heart.c.y();
  out.geometry_m["heart_centre_z"] = heart.c.z();
  out.geometry_m["heart_semi_long"] = heart.s.x();
  out.geometry_m["heart_semi_breadth"] = heart.s.y();
  out.geometry_m["heart_semi_thickness"] = heart.s.z();

  // ---------------- great vessels geometry
  // Radii [Wolak]: ascending 16 mm (32 mm diameter), arch 14 mm, descending 12.5 mm; SVC
  // 10 mm (2 cm diameter [MD]). Wall thickness 2 mm (aorta) and 1 mm (SVC) (ASSUMED, typical
  // adult values).
  const double r_asc = 0.016, r_arch = 0.014, r_desc = 0.0125, r_svc = 0.010;
  const double t_aorta = 0.002, t_svc = 0.001;
  // A vessel leaves the heart at the surface point p(n) whose outward normal is n
  // (p = c + R S² Rᵀ n / |S Rᵀ n|), its first section in the plane normal to n, offset by the
  // gap: the convex heart lies behind that plane, so the section clears it.
  auto surfacePointWithNormal = [&](const Vector3d& n) {
    const Vector3d q = heart.R.transpose() * n;
    const Vector3d s2q = (heart.s.array().square() * q.array()).matrix();
    return Vector3d(heart.c + heart.R * s2q / (heart.s.array() * q.array()).matrix().norm());
  };
  // Chaikin corner cutting (4 rounds, end points and end tangents kept): a smooth curve
  // (quadratic B-spline) through the control polygon's region, so the swept sections do not
  // fold at the bends.
  auto chaikin = [](std::vector<Vector3d> p) {
    for (int round = 0; round < 4; ++round) {
      std::vector<Vector3d> q{p.front()};
      for (size_t i = 0; i + 1 < p.size(); ++i) {
        if (i > 0) q.push_back(0.75 * p[i] + 0.25 * p[i + 1]);
        if (i + 2 < p.size()) q.push_back(0.25 * p[i] + 0.75 * p[i + 1]);
      }
      q.push_back(p.back());
      p = std::move(q);
    }
    return p;
  };
  // Densifies a polyline to ≤ 2 mm segments (for resampling and the lung obstacles).
  auto densify = [](const std::vector<Vector3d>& p) {
    std::vector<Vector3d> q{p.front()};
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      const int n = std::max(1, static_cast<int>(std::ceil((p[i + 1] - p[i]).norm() / 0.002)));
      for (int k = 1; k <= n; ++k) q.push_back(p[i] + (p[i + 1] - p[i]) * (double(k) / n));
    }
    return q;
  };
  // Aortic root at the heart's base, where the surface normal is n = (−d + ẑ/2)/|·|, leaving
  // along n (up, back and to the right, as the ascending aorta leaves the left ventricle
  // between the atria [MD]; the ẑ/2 tilt, ASSUMED, keeps the root from pointing so far right
  // that the limb must swing back in an S-bend tighter than its radius).
  const Vector3d n_ao = (-d + 0.5 * Vector3d::UnitZ()).normalized();
  const Vector3d p0 = surfacePointWithNormal(n_ao) + (gap + 0.001) * n_ao;
  // Arch summit (centreline): 10 mm + r below the jugular notch — ASSUMED, 15 mm higher than
  // [MD]'s "top of the arch 25 mm below the notch", because this cage's manubrium is 40 mm
  // (not ~50 mm) and the ellipsoidal heart has no recessed base, so the arch needs the room.
  // Below the cavity's top less the gap in any case (the wall's open top may be lower than
  // the jugular notch).
  double z_summit = std::min(a.jugular_notch_G.z() - 0.010, env.z_top() - gap) - r_arch;
  const double z_limb_top = std::max(z_summit - 0.02, p0.z() + 0.03);
  z_summit = std::max(z_summit, z_limb_top + 0.02);
  const double z_arch_base = z_limb_top;
  // Descending aorta on the left antero-lateral side of the vertebral bodies [MD]: offset from
  // the body centre (dx anterior, dy left) from (12, 32) mm below the arch to (26, 12) mm at
  // the diaphragm (toward the aortic hiatus at T12, on the midline). ASSUMED; control points
  // moved off the heart where needed.
  auto descOffset = [&](double z) {
    const double t = std::clamp((z_arch_base - z) / (z_arch_base - z_floor), 0.0, 1.0);
    return Eigen::Vector2d(0.012 + t * (0.026 - 0.012), 0.032 + t * (0.012 - 0.032));
  };
  // Moves p along the heart's outward normal until its distance to the heart is ≥ r + gap.
  auto clearHeart = [&](Vector3d p, double r) {
    for (int it = 0; it < 400; ++it) {
      Vector3d x;
      if (heart.distance(p, &x) >= r + gap) break;
      const Vector3d n = (p - x).norm() > 1e-9 ? Vector3d((p - x).normalized()) : Vector3d::UnitZ();
      p += 0.0005 * n;
    }
    return p;
  };
  auto descPoint = [&](double z) {
    const Vector3d sp = spine.at(z);
    const Eigen::Vector2d off = descOffset(z);
    return clearHeart(Vector3d(sp.x() + off.x(), sp.y() + off.y(), z), r_desc);
  };
  Centreline aorta_dense;
  Vector3d p1, p2;
  {
    std::vector<Vector3d> ctrl;
    ctrl.push_back(p0);
    // straight root (two collinear control points h/2 apart, so the smoothed curve stays
    // straight for about one station): its sections clear the convex heart
    ctrl.push_back(p0 + 0.5 * res.tube_h_m * n_ao);
    ctrl.push_back(p0 + 1.0 * res.tube_h_m * n_ao);
    // Top of the ascending limb 8 mm left of and 5 mm anterior of the straight root's end, so
    // the limb rises nearly straight (ASSUMED; [MD]: the ascending aorta rises just right of
    // the midline behind the sternum — here 30–40 mm right, the price of the ellipsoidal heart).
    p1 = clearHeart(Vector3d(ctrl.back().x() + 0.005, ctrl.back().y() + 0.008, z_limb_top), r_asc);
    if (p1.z() < ctrl.back().z() + 0.015) p1.z() = ctrl.back().z() + 0.015;
    p2 = descPoint(z_limb_top);
    ctrl.push_back(p1);
    ctrl.push_back(clearHeart(Vector3d(0.5 * (p1.x() + p2.x()), 0.5 * (p1.y() + p2.y()), z_summit + 0.01), r_arch));
    ctrl.push_back(p2);
    // descending control points every 25 mm, then a vertical last 12 mm so the distal section
    // lies flat above the diaphragm
    const double z_end = z_floor, z_v = z_floor + 0.012;
    const int nd = std::max(1, static_cast<int>(std::ceil((z_limb_top - z_v) / 0.025)));
    for (int i = 1; i <= nd; ++i) ctrl.push_back(descPoint(z_limb_top + (z_v - z_limb_top) * i / nd));
    const Vector3d last = ctrl.back();
    ctrl.push_back(Vector3d(last.x(), last.y(), z_end));
    // Relaxation: where the smoothed curve comes closer to the heart than r + gap + the
    // chord sagitta, move the nearest free control point (not the two of the root, not the
    // last) 1 mm along the heart's outward normal; repeat until clear.
    const double sag = res.tube_h_m * res.tube_h_m / (8 * 0.02);
    std::vector<Vector3d> smooth;
    std::vector<int> moves(ctrl.size(), 0);
    for (int it = 0; it < 200; ++it) {
      smooth = densify(chaikin(ctrl));
      bool moved = false;
      for (const Vector3d& q : smooth) {
        Vector3d x;
        const double rr = q.z() > z_arch_base ? r_asc : r_desc;
        if (heart.distance(q, &x) >= rr + gap + sag) continue;
        size_t k = 3;
        for (size_t j = 3; j + 1 < ctrl.size(); ++j)
          if ((ctrl[j] - q).norm() < (ctrl[k] - q).norm()) k = j;
        if (moves[k] >= 10) continue;  // at most 10 mm per control point
        ++moves[k];
        ctrl[k] += 0.001 * (q - x).normalized();
        moved = true;
        break;
      }
      if (!moved) break;
    }
    aorta_dense.p = densify(smooth);
    // radii by arc length: ascending to P1, arch to P2, then descending
    std::vector<double> sacc(aorta_dense.p.size(), 0.0);
    for (size_t i = 1; i < sacc.size(); ++i) sacc[i] = sacc[i - 1] + (aorta_dense.p[i] - aorta_dense.p[i - 1]).norm();
    size_t i1 = 0, i2 = 0;
    for (size_t i = 0; i < aorta_dense.p.size(); ++i) {
      if ((aorta_dense.p[i] - p1).norm() < (aorta_dense.p[i1] - p1).norm()) i1 = i;
      if ((aorta_dense.p[i] - p2).norm() < (aorta_dense.p[i2] - p2).norm()) i2 = i;
    }
    if (i2 <= i1) i2 = i1 + 1;
    for (size_t i = 0; i < aorta_dense.p.size(); ++i) {
      double r;
      if (i <= i1) r = r_asc;
      else if (i >= i2) r = r_desc;
      else {
        const double t = (sacc[i] - sacc[i1]) / std::max(1e-9, sacc[i2] - sacc[i1]);
        r = t < 0.5 ? r_asc + 2 * t * (r_arch - r_asc) : r_arch + (2 * t - 1) * (r_desc - r_arch);
      }
      aorta_dense.r.push_back(r);
    }
  }
  const Centreline aorta_cl = resample(aorta_dense, res.tube_h_m);
  // SVC [MD]: vertical, from behind the 1st right costal cartilage (10 mm below the jugular
  // notch, ASSUMED) down to the right atrium, right of (and clear of) the ascending aorta:
  // its axis at y = (the least y of the aorta's surface in the SVC's height range) − r − gap −
  // 2 sagittas, x 5 mm behind the top of the ascending limb (ASSUMED); it ends where its
  // section comes within the gap of the heart (glued there) — or at the heart's centre height
  // when it misses the heart.
  const double sag_t = res.tube_h_m * res.tube_h_m / (8 * 0.02);
  double z_svc_top = std::min(a.jugular_notch_G.z() - 0.010, env.z_top() - gap);
  // Right of the top of the ascending limb by r_aorta + r + gap + 2 sagittas.
  // With OrganOptions::wall the SVC sits right and kSvcBehind behind the limb (the narrow upper
  // cage of models/thorax has no room lateral of it; the real SVC is right-posterolateral of
  // the ascending aorta [MD]).
  const double svc_back = o.wall ? std::sin(kSvcBehind) : 0.0, svc_right = o.wall ? std::cos(kSvcBehind) : 1.0;
  double x_svc = p1.x() - svc_back * (r_asc + r_svc + gap + 2 * sag_t);
  double y_svc = p1.y() - svc_right * (r_asc + r_svc + gap + 2 * sag_t);
  double z_svc_bot = z_svc_top - 0.03;
  std::string svc_stop = "heart";
  {
    auto ringClear = [&](double z) {
      for (int i = 0; i < 16; ++i) {
        const double ph = 2 * kPi * i / 16;
        const Vector3d q(x_svc + r_svc * std::cos(ph), y_svc + r_svc * std::sin(ph), z);
        if (heart.distance(q) < gap + sag_t) {
          svc_stop = "heart";
          return false;
        }
        for (size_t k = 0; k < aorta_dense.p.size(); ++k)
          if ((q - aorta_dense.p[k]).norm() < aorta_dense.r[k] + gap + 2 * sag_t) {
            svc_stop = aorta_body;
            return false;
          }
      }
      return true;
    };
    // the top 30 mm must be clear (else move right), then extend down while clear
    for (int it = 0; it < 100; ++it) {
      bool ok = true;
      for (double z = z_svc_bot; z <= z_svc_top + 1e-9 && ok; z += 0.001) ok = ringClear(z);
      if (ok) break;
      y_svc -= 0.001;
    }
    while (z_svc_bot > heart.c.z() && ringClear(z_svc_bot - 0.001)) z_svc_bot -= 0.001;
    // The top ring inside the cavity envelope with the gap (with OrganOptions::wall the
    // envelope is the wall's, narrow at the thoracic inlet): lower the top while it is not,
    // keeping at least 15 mm of vein (4 mm margin: the envelope only approximates the wall).
    auto ringInside = [&](double z) {
      for (int i = 0; i < 16; ++i) {
        const double ph = 2 * kPi * i / 16;
        if (env.clearance(Vector3d(x_svc + r_svc * std::cos(ph), y_svc + r_svc * std::sin(ph), z)) < gap + 0.004) return false;
      }
      return true;
    };
    while (z_svc_top > z_svc_bot + 0.015 && !ringInside(z_svc_top)) z_svc_top -= 0.001;
  }
  Centreline svc_dense;
  for (int i = 0; i <= 40; ++i) {
    svc_dense.p.push_back(Vector3d(x_svc, y_svc, z_svc_bot + (z_svc_top - z_svc_bot) * i / 40.0));
    svc_dense.r.push_back(r_svc);
  }
  const Centreline svc_cl = resample(svc_dense, res.tube_h_m);
  out.aorta_centreline = aorta_cl.p;
  out.aorta_radius = aorta_cl.r;
  out.svc_centreline = svc_cl.p;
  out.svc_radius = svc_cl.r;
  out.geometry_m["aorta_radius_ascending"] = r_asc;
  out.geometry_m["aorta_radius_descending"] = r_desc;
  out.geometry_m["aorta_arch_summit_z"] = z_summit + r_arch;
  out.geometry_m["aorta_ascent"] = z_arch_base - p0.z();
  out.geometry_m["aorta_root_z"] = p0.z();
  out.geometry_m["svc_radius"] = r_svc;

  // ---------------- materials and parts
  if (!(o.blood_bulk_modulus_Pa >= 1e6 && o.blood_bulk_modulus_Pa <= 1e10))
    throw InputError("organs: blood_bulk_modulus_Pa must be in [1e6, 1e10] Pa");
  const Cards cards = addMaterials(builder, thesis, e2, o.blood_bulk_modulus_Pa, muscle_heart);
  // Heart and blood: selective-reduced hexes (2×2×2 deviatoric + mean dilatation, no
  // hourglass modes): with one-point hexes the viscous hourglass control (∝ ρ c of the bulk
  // wave) dissipated several times the internal energy of these soft, near-incompressible parts.
  const fe::ElementType sri = fe::ElementType::kHex8Selective;
  if (o.heart_element != "hex8_sri" && o.heart_element != "hex8_1pt")
    throw InputError("organs: heart_element '" + o.heart_element + "': expected hex8_sri or hex8_1pt");
  const int p_heart = addSolidPart(builder, out, "heart", cards.heart,
                                   o.heart_element == "hex8_sri" ? sri : fe::ElementType::kHex8OnePoint);
  // With the fluid cavity there is no heart_blood part (the cavity carries the blood).
  const int p_heart_blood = fluid_heart ? -1 : addSolidPart(builder, out, "heart_blood", cards.heart_blood, sri);
  const int p_lung_l = addSolidPart(builder, out, "left_lung", cards.lung);
  const int p_lung_r = addSolidPart(builder, out, "right_lung", cards.lung);
  // With fluid vessels (OrganOptions::vessel_blood) no blood parts: capped fluid cavities.
  const int p_aorta_blood = fluid_vessels ? -1 : addSolidPart(builder, out, "aorta_blood", cards.blood, sri);
  const int p_svc_blood = fluid_vessels ? -1 : addSolidPart(builder, out, "svc_blood", cards.blood, sri);
  const int p_dia = addSolidPart(builder, out, "diaphragm", cards.diaphragm);
  auto addShellPart = [&](const std::string& name, double t) {
    fe::ShellSection sec;
    sec.name = name;
    sec.thickness = t;
    sec.points = 2;
    fe::Part p;
    p.name = name;
    p.material = cards.vessel_wall;
    p.type = fe::ElementType::kShell4;
    p.section = builder.addShellSection(sec);
    const int i = builder.addPart(p);
    out.part[name] = i;
    out.part_mass_kg[name] = 0;
    return i;
  };
  const int p_aorta_wall = addShellPart("aorta_wall", t_aorta);
  const int p_svc_wall = addShellPart("svc_wall", t_svc);

  // ---------------- heart mesh: cubed-sphere O-grid
  // An inner block of nc³ hexes (blood) and six shell blocks, one per face of it, each face's
  // nc × nc cells swept out radially: kHeartBloodLayers layers of blood to the sphere of radius
  // f (the blood–myocardium interface) and heart_layers of myocardium to the unit sphere, all
  // in the unit ball, then scaled by the semi-axes and rotated (x = c + R diag(s) u). Shell
  // directions are the equal-angle cubed-sphere map d(g) = tan(π g/4)/|tan(π g/4)| of the
  // face point g ∈ [−1, 1]³ (|g|∞ = 1) — Ronchi, Iacono & Paolucci, J Comput Phys 124 (1996)
  // 93–114 — so every shell cell has four nodes on each of its two spherical faces. The
  // first version of this mesh was a concentric "cube onion", whose corner cells had seven of
  // their eight nodes on the outer surface (scaled Jacobian 0.09 coarse, 0.05 standard).
  // Core nodes: u = rc f ((1 − β) g + β |g|∞ d(g/|g|∞)), a rounded cube (rc = 0.6, β = 0.6:
  // chosen by measuring the least scaled Jacobian, 0.50 coarse / 0.52 standard for these
  // semi-axes, against 0.39 for a flat cube).
  {
    // With the fluid cavity (OrganOptions::heart_blood) no core block and no blood layers:
    // layer 0 is the blood–myocardium interface (the sphere of radius f) itself.
    const int nc = res.heart_n, Lb = fluid_heart ? 0 : kHeartBloodLayers, Lm = res.heart_layers;
    const double rc = 0.6, beta = 0.6;
    // Core scale f: the myocardium (outer Lm layers) gets 0.33 kg of tissue at 1050 kg/m³
    // [ICRP] — the heart wall's volume 3.1e-4 m³ — a calibration of f, not a check.
    const double v_myo_target = 0.33 / 1050.0;
    auto gOf = [&](int i) { return 2.0 * i / nc - 1; };
    auto coreUnit = [&](const Vector3d& g, double f) {
      const double m = g.cwiseAbs().maxCoeff();
      if (m <= 0) return Vector3d(Vector3d::Zero());
      return Vector3d(rc * f * ((1 - beta) * g + beta * m * cubedSphereDirection(g / m)));
    };
    // layer l = 0 (core face) .. Lb (interface, radius f) .. Lb + Lm (surface)
    auto shellUnit = [&](const Vector3d& g, int l, double f) {
      const Vector3d d = cubedSphereDirection(g);
      if (l <= Lb && Lb > 0) {
        const double t = double(l) / Lb;
        return Vector3d((1 - t) * coreUnit(g, f) + t * f * d);
      }
      const double t = double(l - Lb) / Lm;
      return Vector3d(((1 - t) * f + t) * d);
    };
    auto toG = [&](const Vector3d& u) { return Vector3d(heart.c + heart.R * (heart.s.array() * u.array()).matrix()); };
    // Face blocks: axis ax, sign sg; face cell (p, q) has corners g(p..p+1, q..q+1).
    auto faceG = [&](int ax, int sg, int p, int q) {
      Vector3d g;
      g[ax] = sg;
      g[(ax + 1) % 3] = gOf(p);
      g[(ax + 2) % 3] = gOf(q);
      return g;
    };
    auto hexVolumeOf = [&](const std::array<Vector3d, 8>& x) {
      double xx[8][3];
      for (int k = 0; k < 8; ++k)
        for (int c = 0; c < 3; ++c) xx[k][c] = x[k][c];
      return std::fabs(hexVolume(xx));
    };
    auto myocardiumVolume = [&](double f) {
      double v = 0;
      for (int ax = 0; ax < 3; ++ax)
        for (int sg : {-1, 1})
          for (int p = 0; p < nc; ++p)
            for (int q = 0; q < nc; ++q)
              for (int l = Lb; l < Lb + Lm; ++l) {
                const Vector3d g[4] = {faceG(ax, sg, p, q), faceG(ax, sg, p + 1, q), faceG(ax, sg, p + 1, q + 1),
                                       faceG(ax, sg, p, q + 1)};
                std::array<Vector3d, 8> x;
                for (int c = 0; c < 4; ++c) {
                  x[c] = toG(shellUnit(g[c], l, f));
                  x[c + 4] = toG(shellUnit(g[c], l + 1, f));
                }
                v += hexVolumeOf(x);
              }
      return v;
    };
    // bisection: the myocardium volume falls as f grows
    double f_lo = 0.2, f_hi = 0.95;
    if (myocardiumVolume(f_lo) < v_myo_target) throw InputError("organs: heart too small for its myocardium");
    for (int it = 0; it < 50; ++it) {
      const double fm = 0.5 * (f_lo + f_hi);
      if (myocardiumVolume(fm) > v_myo_target) f_lo = fm; else f_hi = fm;
    }
    const double f = 0.5 * (f_lo + f_hi);
    out.geometry_m["heart_core_scale"] = f;
    // Nodes: core grid (i, j, k) ∈ [0, nc]³; shell nodes for layers 1..Lb+Lm keyed by their
    // core-surface node (shared between neighbouring faces along the core's edges).
    auto coreKey = [&](int i, int j, int k) { return (k * (nc + 1) + j) * (nc + 1) + i; };
    std::vector<int> core((nc + 1) * (nc + 1) * (nc + 1), -1);
    for (int k = 0; k <= nc && !fluid_heart; ++k)
      for (int j = 0; j <= nc; ++j)
        for (int i = 0; i <= nc; ++i)
          core[coreKey(i, j, k)] = em.node(toG(coreUnit(Vector3d(gOf(i), gOf(j), gOf(k)), f)));
    std::map<std::pair<int, int>, int> shell;  // (core key, layer) → node
    auto keyOfG = [&](const Vector3d& g) {
      auto idx = [&](double x) { return static_cast<int>(std::lround((x + 1) * nc / 2)); };
      return coreKey(idx(g.x()), idx(g.y()), idx(g.z()));
    };
    auto shellNode = [&](const Vector3d& g, int l) {
      const int key = keyOfG(g);
      if (l == 0 && !fluid_heart) return core[key];
      auto it = shell.find({key, l});
      if (it != shell.end()) return it->second;
      const int id = em.node(toG(shellUnit(g, l, f)));
      shell[{key, l}] = id;
      return id;
    };
    for (int l = fluid_heart ? 0 : 1; l <= Lb + Lm; ++l)
      for (int ax = 0; ax < 3; ++ax)
        for (int sg : {-1, 1})
          for (int p = 0; p <= nc; ++p)
            for (int q = 0; q <= nc; ++q) shellNode(faceG(ax, sg, p, q), l);
    // Blood: the core block, then the blood layers of the shells; then the myocardium (so the
    // heart part's element order is the loop order of the fibres below).
    for (int k = 0; k < nc && !fluid_heart; ++k)
      for (int j = 0; j < nc; ++j)
        for (int i = 0; i < nc; ++i)
          addHex(em, p_heart_blood, "heart_blood", cards.rho_blood,
                 {core[coreKey(i, j, k)], core[coreKey(i + 1, j, k)], core[coreKey(i + 1, j + 1, k)],
                  core[coreKey(i, j + 1, k)], core[coreKey(i, j, k + 1)], core[coreKey(i + 1, j, k + 1)],
                  core[coreKey(i + 1, j + 1, k + 1)], core[coreKey(i, j + 1, k + 1)]});
    auto shellCells = [&](int l0, int l1, int part, const std::string& name, double rho, bool fibres) {
      for (int ax = 0; ax < 3; ++ax)
        for (int sg : {-1, 1})
          for (int p = 0; p < nc; ++p)
            for (int q = 0; q < nc; ++q)
              for (int l = l0; l < l1; ++l) {
                const Vector3d g[4] = {faceG(ax, sg, p, q), faceG(ax, sg, p + 1, q), faceG(ax, sg, p + 1, q + 1),
                                       faceG(ax, sg, p, q + 1)};
                addHex(em, part, name, rho,
                       {shellNode(g[0], l), shellNode(g[1], l), shellNode(g[2], l), shellNode(g[3], l),
                        shellNode(g[0], l + 1), shellNode(g[1], l + 1), shellNode(g[2], l + 1), shellNode(g[3], l + 1)});
                if (!fibres || muscle_heart) continue;  // the muscle card is isotropic
                // Fibre: helix angle α = 60° − 120° ξ, ξ ∈ (0, 1) the transmural position
                // (endo → epi) [Str]; f = cos α e_circ + sin α e_long, e_long = long axis d,
                // e_circ = d × radial (radial: the cell centre's offset from the axis).
                Vector3d pc = Vector3d::Zero();
                for (int c = 0; c < 4; ++c) pc += 0.125 * (toG(shellUnit(g[c], l, f)) + toG(shellUnit(g[c], l + 1, f)));
                Vector3d rad = pc - heart.c;
                rad -= rad.dot(d) * d;
                if (rad.norm() < 1e-9) rad = e3;
                rad.normalize();
                const Vector3d circ = d.cross(rad).normalized();
                const double xi = (l - Lb + 0.5) / Lm;
                const double alpha = (60.0 - 120.0 * xi) * kPi / 180.0;
                out.heart_fibres.push_back((std::cos(alpha) * circ + std::sin(alpha) * d).normalized());
              }
    };
    if (!fluid_heart) shellCells(0, Lb, p_heart_blood, "heart_blood", cards.rho_blood, false);
    shellCells(Lb, Lb + Lm, p_heart, "heart", cards.rho_heart, true);
    if (fluid_heart) {
      // The cavity: the myocardium's inner faces (layer 0 = the interface), 6 nc² quads,
      // ordered so the right-hand normal points away from the heart centre, i.e. OUT of the
      // fluid (into the myocardium); its energy credited to the heart part.
      std::vector<int> faces;
      for (int ax = 0; ax < 3; ++ax)
        for (int sg : {-1, 1})
          for (int p = 0; p < nc; ++p)
            for (int q = 0; q < nc; ++q) {
              const Vector3d g[4] = {faceG(ax, sg, p, q), faceG(ax, sg, p + 1, q), faceG(ax, sg, p + 1, q + 1),
                                     faceG(ax, sg, p, q + 1)};
              const std::array<int, 4> n{shellNode(g[0], 0), shellNode(g[1], 0), shellNode(g[2], 0), shellNode(g[3], 0)};
              const Vector3d centroid = 0.25 * (em.at(n[0]) + em.at(n[1]) + em.at(n[2]) + em.at(n[3]));
              appendOutwardQuad(em, n, centroid - heart.c, faces);
            }
      out.fluid_cavities.push_back(addOrganCavity(em, "heart_blood", std::move(faces), cards.rho_blood,
                                                  o.blood_bulk_modulus_Pa, p_heart, o.cavity_damping_ratio));
    }
    // Heart nodes: outer surface and the inferior ones (for the diaphragm ligaments).
    std::vector<int> outer, inferior;
    double zmin = std::numeric_limits<double>::infinity();
    for (const auto& [key, id] : shell)
      if (key.second == Lb + Lm) {
        outer.push_back(id);
        zmin = std::min(zmin, em.at(id).z());
      }
    std::sort(outer.begin(), outer.end());
    for (int id : outer)
      if (em.at(id).z() < zmin + 0.012) inferior.push_back(id);
    out.node_sets["heart_surface"] = outer;
    out.node_sets["heart_inferior"] = inferior;
  }

  // ---------------- vessels
  // The root section lies in the heart's tangent plane (normal n_ao); the distal section is
  // horizontal above the diaphragm; the SVC is vertical.
  const Tube aorta = sweepTube(em, aorta_cl, res.tube_n, p_aorta_blood, "aorta_blood", cards.rho_blood,
                               p_aorta_wall, "aorta_wall", cards.rho_wall, t_aorta, n_ao,
                               -Vector3d::UnitZ(), fluid_vessels);
  const Tube svc = sweepTube(em, svc_cl, res.tube_n, p_svc_blood, "svc_blood", cards.rho_blood,
                             p_svc_wall, "svc_wall", cards.rho_wall, t_svc, Vector3d::UnitZ(),
                             Vector3d::UnitZ(), fluid_vessels);
  if (fluid_vessels) {
    // Capped vessel cavities: p = K ln(V0/V) (deformable/elements/fluid_cavity.h), K the
    // blood's bulk modulus, ρ V0 lumped onto the wall and cap nodes, energy credited to the
    // wall part. The caps close the vessels where they end in this model (the aortic root on
    // the heart, the descending aorta at the diaphragm, the SVC's two ends): no flow in or out
    // (ASSUMED: over an impact's 0.1 s the blood displaced through the real openings is taken
    // as nil, as the heart's cavity does).
    out.fluid_cavities.push_back(addOrganCavity(em, "aorta_blood", aorta.cavity_faces, cards.rho_blood,
                                                o.blood_bulk_modulus_Pa, p_aorta_wall, o.cavity_damping_ratio));
    out.fluid_cavities.push_back(addOrganCavity(em, "svc_blood", svc.cavity_faces, cards.rho_blood,
                                                o.blood_bulk_modulus_Pa, p_svc_wall, o.cavity_damping_ratio));
  }
  out.node_sets["aorta_root"] = aorta.station_nodes.front();
  out.node_sets["aorta_distal"] = aorta.station_nodes.back();
  out.node_sets["svc_superior"] = svc.station_nodes.back();
  out.geometry_m["svc_length"] = z_svc_top - z_svc_bot;
  out.node_sets["svc_inferior"] = svc.station_nodes.front();
  {
    // Arch summit ring (the thesis's beams from the arch to the first ribs attach here).
    size_t top = 0;
    for (size_t k = 0; k < aorta.centre.size(); ++k)
      if (aorta.centre[k].z() > aorta.centre[top].z()) top = k;
    out.node_sets["aorta_arch_summit"] = aorta.ring_nodes[top];
  }

  // ---------------- diaphragm mesh: an elliptic disc, one hex layer
  // A butterfly section (dia_n × dia_n inner block, 2 rings of 4 dia_n cells, block half-side
  // 0.62, rounded w = 0.4, equal-angle circle points: chosen by measuring the section on
  // ellipses of axis ratio 1–1.5, angles 53–139°, longest edge 0.29 of the AP semi-axis) instead
  // of the square grid of sessions 1–6, whose four rim corner cells had 172–175° corners and
  // scaled Jacobians 0.08–0.13 (models/organs/README.md, session 7).
  {
    const SectionGrid sec = butterflySection(res.dia_n, 2, 0.62, 0.4, true);
    const int np = static_cast<int>(sec.p.size());
    const CavityLevel l0 = env.at(z_dia), l1 = env.at(z_dia + t_dia);
    std::vector<int> g(static_cast<size_t>(2 * np));
    for (int k = 0; k <= 1; ++k) {
      const CavityLevel& l = k == 0 ? l0 : l1;
      const double z = z_dia + k * t_dia;
      // dia_inset_m inside the envelope (0.5 mm without a wall: the rim nodes inside it)
      const double ax = l.semi_ap - dia_inset_m, by = l.semi_lat - dia_inset_m;
      for (int q = 0; q < np; ++q) {
        const Eigen::Vector2d& dd = sec.p[static_cast<size_t>(q)];
        g[static_cast<size_t>(k * np + q)] = em.node(Vector3d(l.x_centre + ax * dd.x(), by * dd.y(), z));
      }
    }
    // quads counter-clockwise seen from +z, the second level above: positive hexes
    for (const auto& q : sec.quads)
      addHex(em, p_dia, "diaphragm", cards.rho_diaphragm,
             {g[q[0]], g[q[1]], g[q[2]], g[q[3]], g[np + q[0]], g[np + q[1]], g[np + q[2]], g[np + q[3]]});
    std::vector<int> rim, crura, top;
    for (int k = 0; k <= 1; ++k)
      for (int id : sec.boundary) rim.push_back(g[static_cast<size_t>(k * np + id)]);
    for (int q = 0; q < np; ++q) top.push_back(g[static_cast<size_t>(np + q)]);
    // Crura: the rim nodes behind the envelope centre within 60 mm of the midline, tied to the
    // vertebra nearest the diaphragm (the real crura reach L1–L3; ASSUMED simplification).
    for (int id : rim) {
      const Vector3d& p = em.at(id);
      if (p.x() < l0.x_centre && std::fabs(p.y()) < 0.06) crura.push_back(id);
    }
    out.node_sets["diaphragm_rim"] = rim;
    out.node_sets["diaphragm_top"] = top;
    const int v = spine.nearest(z_dia);
    out.spine_ties.push_back({"diaphragm_crura_" + spine.names[v], spine.names[v], crura});
  }

  // ---------------- lungs
  // Obstacles the lungs wrap (each grown by the gap): heart, aorta, SVC, the vertebral
  // column (the body as a circle of half its depth around its centre, and behind the rib
  // heads a block as wide as the rib heads plus 12 mm), and the unmodelled midline structures
  // (trachea, oesophagus: |y| < 12 mm, ASSUMED).
  std::vector<Obstacle> obstacles;
  obstacles.push_back({[&](double x, double z, double& lo, double& hi) { return heart.yExtent(x, z, gap, lo, hi); }});
  {
    // + the sagitta of the stations' chords on a 20 mm bend, h²/(8R): the meshed tube follows
    // the chords, not the smooth centreline.
    const double sag = res.tube_h_m * res.tube_h_m / (8 * 0.02);
    obstacles.push_back(tubeObstacle(aorta_dense.p, aorta_dense.r, gap + sag));
    obstacles.push_back(tubeObstacle(svc_dense.p, svc_dense.r, gap + sag));
  }
  std::array<double, 12> cv_y{}, cv_x{}, cv_z{};
  for (int r = 0; r < 12; ++r) {
    cv_y[r] = 0.5 * (std::fabs(a.costovertebral_G[r][0].y()) + std::fabs(a.costovertebral_G[r][1].y()));
    cv_x[r] = 0.5 * (a.costovertebral_G[r][0].x() + a.costovertebral_G[r][1].x());
    cv_z[r] = meanZ(a.costovertebral_G[r]);
  }
  auto ribHead = [&](double z, double& x, double& y) {
    int best = 0;
    for (int r = 0; r < 12; ++r)
      if (std::fabs(cv_z[r] - z) < std::fabs(cv_z[best] - z)) best = r;
    x = cv_x[best];
    y = cv_y[best];
  };
  obstacles.push_back({[&](double x, double z, double& lo, double& hi) {
    const Vector3d s = spine.at(z);
    const int vi = spine.nearest(z);
    const double rb = 0.5 * spine.depth[vi] + gap;
    double cx, cy;
    ribHead(z, cx, cy);
    double half = -1;
    if (std::fabs(x - s.x()) < rb) half = std::sqrt(rb * rb - std::pow(x - s.x(), 2));
    if (x <= cx + 0.005) half = std::max(half, cy + 0.012 + gap);
    if (half < 0) return false;
    lo = s.y() - half;
    hi = s.y() + half;
    return true;
  }});
  const double y_core = 0.012 + gap;
  // Least width of a lung section at its two ends [m] (a numerical choice, session 8): the
  // tip cells are kLungTip / nu wide across, and their vertical edges up to √(1 + s²) × the
  // layer height with the tip slope s = kTipSlope below; kLungTip = max(15 mm, 0.2 nu h) keeps
  // that ratio ≤ √1.25 / 0.2 = 5.6 (aspect ≤ 8 with margin): 20 mm coarse C-grid (nu 4, h 25 mm),
  // 16.8 mm standard (nu 6, h 14 mm), 15 mm for the smooth lungs (nu 2–3). The recesses beyond
  // are void (the session-7 mesh cut at 15 mm for every mesh: tip cells 3.75 mm × 25–50 mm).
  const double kLungTip = std::max(0.015, 0.2 * res.lung_nu * res.lung_h_m);
  // Grading of the nodes along a section (a numerical choice, session 8): v = t − a sin(2πt)/(2π)
  // for t = j / nv, a = 0.4: the cells at the two tips are (1 − a) = 0.6 of the mean length
  // along the section, those in the middle 1.4 (the narrow tips get the short cells).
  constexpr double kLungTipGrade = 0.4;
  // The medial surface dilated in z as in x (a 45° cone, slope 1 beyond the half-layer window,
  // over ±3 half-layers): y_s(x, z) = max over z' of y(x, z') − max(0, |z − z'| − Δz/2). Without
  // it the heart's and the vessels' lateral steps between two levels sheared the cells above
  // and below them (vertical edges 45–50 mm on a 25 mm layer: aspect 10–14 in session 7).
  constexpr double kMedialSlopeZ = 1.0;
  constexpr int kMedialConeHalfLayers = 3;
  auto medialRaw = [&](double x, double z, int side) {
    double y = y_core;
    for (const auto& ob : obstacles) {
      double lo, hi;
      if (!ob.extent(x, z, lo, hi)) continue;
      y = std::max(y, side > 0 ? hi : -lo);
    }
    return y;  // distance from the midline to the lung's medial surface on this side
  };
  const double z_lung_bot = z_floor, z_lung_top0 = env.z_top() - gap;
  // Smoothed medial boundary: y_s(x, z) = max over (x', z') of y(x', z') − |x − x'| − |z − z'|
  // (a 45° cone dilation: steps of the obstacles become ramps, and the surface still clears
  // every obstacle).
  const int nxs = 161;
  auto buildLung = [&](int side, int part, const std::string& name) {
    const int nu = res.lung_nu, nv = res.lung_nv;
    // The lung's top: the cavity's top less the gap, or lower where the mediastinum leaves no
    // room (the narrow upper cage of models/thorax): the highest height, in 5 mm steps, whose
    // section has room.
    double z_lung_top = z_lung_top0;
    int nz = std::max(2, static_cast<int>(std::lround((z_lung_top - z_lung_bot) / res.lung_h_m)));
    std::vector<int> g;
    std::vector<int> medial_nodes, hilum;
    std::vector<Vector3d> P;   // node positions, g's order (emitted after the smoothing)
    std::vector<char> hilum_at;
    const double z_hilum = spine.centre[5].z();  // T6 [MD: the hila at T5–T7]
    // One level k at height z: false when the section has no room (emit = false: only the check).
    // tips: in/out [x_lo, x_hi] of the section's ends (smooth_lung: measured first, limited in
    // z, then imposed as a sub-interval when emitting).
    // tip_w: the least width of the section at its posterior (j = 0) and anterior (j = nv)
    // ends: kLungTip, or wider where a tip slides between levels (the tip rounds below).
    auto level = [&](int k, double z, bool emit, double* tips, const std::array<double, 2>& tip_w) -> bool {
      const CavityLevel l = env.at(z);
      // The lung's lateral surface: the envelope ellipse offset inward by the gap along its
      // normal, o(θ) = (x_c + a cos θ, b sin θ) − g n̂(θ), n̂ ∝ (cos θ / a, sin θ / b) (a smooth
      // curve: g is far below the least radius of curvature min(a²/b, b²/a)); θ ∈ [0, π] on
      // the left (y > 0), x decreasing with θ.
      const double A = l.semi_ap, B = l.semi_lat;
      auto arc = [&](double th) {
        const Eigen::Vector2d n = Eigen::Vector2d(std::cos(th) / A, std::sin(th) / B).normalized();
        return Eigen::Vector2d(l.x_centre + A * std::cos(th) - gap * n.x(), B * std::sin(th) - gap * n.y());
      };
      auto thetaOfX = [&](double x) {
        double lo = 0, hi = kPi;  // arc(lo).x is the largest x
        if (x >= arc(0).x()) return 0.0;
        if (x <= arc(kPi).x()) return kPi;
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (lo + hi);
          if (arc(m).x() > x) lo = m; else hi = m;
        }
        return 0.5 * (lo + hi);
      };
      // Medial distance, dilated so that the lung's faces (chords between nodes) stay clear of
      // the obstacles: y_s(x, z) = max of y(x', z') over |z' − z| ≤ Δz and |x' − x| ≤ Δx, then a
      // 45° cone (steps become ramps). With Δz, Δx the full layer and medial node spacings a
      // face between two nodes would lie beyond both nodes' windows, i.e. clear of every
      // obstacle; half spacings are used (the gap grown into the obstacles covers the rest at
      // these resolutions — checked by the tests: no organ node inside another organ).
      const double dz_win = 0.5 * (z_lung_top - z_lung_bot) / nz;
      std::vector<double> xs(nxs), ys(nxs, 0.0), yz(nxs, 0.0);
      for (int i = 0; i < nxs; ++i) xs[i] = l.x_centre - (A - gap) + 2 * (A - gap) * i / (nxs - 1);
      const int nzw = 8;
      for (int w = -nzw; w <= nzw; ++w) {
        const double zz = z + dz_win * w / nzw;
        for (int i = 0; i < nxs; ++i) yz[i] = std::max(yz[i], medialRaw(xs[i], zz, side));
      }
      // the z cone beyond the window, sampled every half window (a smoothing, not a clearance:
      // the clearance is the window's, sampled finely above)
      for (int w = 3; w <= 2 * kMedialConeHalfLayers; ++w)
        for (const int sgn : {-1, 1}) {
          const double dzz = 0.5 * dz_win * w;
          const double zz = z + sgn * dzz;
          for (int i = 0; i < nxs; ++i) yz[i] = std::max(yz[i], medialRaw(xs[i], zz, side) - kMedialSlopeZ * (dzz - dz_win));
        }
      // Δx: the node spacing along the medial curve ≤ its length / nv; the length is at most
      // the x span plus twice the medial excursion.
      const double excursion = *std::max_element(yz.begin(), yz.end()) - y_core;
      const double dx_win = 0.5 * (xs.back() - xs.front() + 2 * excursion) / nv;
      for (int i = 0; i < nxs; ++i) {
        double m = 0;
        for (int j = 0; j < nxs; ++j) {
          const double dxj = std::fabs(xs[i] - xs[j]);
          m = std::max(m, dxj <= dx_win ? yz[j] : yz[j] - (dxj - dx_win));
        }
        ys[i] = m;
      }
      auto wall = [&](double x) { return std::max(0.0, arc(thetaOfX(x)).y()); };
      // longest run where the wall is at least the lesser tip width lateral of the medial
      // surface; its ends then move inward to where the width exceeds each end's own tip width
      auto wide = [&](int i, double w) { return wall(xs[i]) - ys[i] > w; };
      int best_lo = -1, best_hi = -1, run_lo = -1;
      for (int i = 0; i < nxs; ++i) {
        const bool ok = wide(i, std::min(tip_w[0], tip_w[1]));
        if (ok && run_lo < 0) run_lo = i;
        if ((!ok || i == nxs - 1) && run_lo >= 0) {
          const int run_hi = ok ? i : i - 1;
          if (run_hi - run_lo > best_hi - best_lo) {
            best_lo = run_lo;
            best_hi = run_hi;
          }
          run_lo = -1;
        }
      }
      if (best_lo >= 0) {
        while (best_lo < best_hi && !wide(best_lo, tip_w[0])) ++best_lo;
        while (best_hi > best_lo && !wide(best_hi, tip_w[1])) --best_hi;
      }
      if (best_lo < 0 || best_hi - best_lo < 8) {
        if (!emit) return false;
        std::ostringstream m;
        m << "organs: no room for the " << name << " at z = " << z << " m (cavity half-width " << B
          << " m, mediastinum reaches " << *std::max_element(ys.begin(), ys.end()) << " m)";
        throw InputError(m.str());
      }
      auto ym = [&](double x) {  // interpolated smoothed medial distance
        const double t = (x - xs[0]) / (xs[1] - xs[0]);
        const int i = std::clamp(static_cast<int>(t), 0, nxs - 2);
        const double f = std::clamp(t - i, 0.0, 1.0);
        return (1 - f) * ys[i] + f * ys[i + 1];
      };
      if (!emit && !tips) return true;
      // Ends of the section: where the lung's width wall − y_m falls to kLungTip (the crescent's
      // tips, the costomediastinal and paravertebral recesses, are cut off there: a cell in a tip
      // that runs out to zero width has a corner angle near 0 — scaled Jacobian ≈ 0.03 in the
      // first version of this mesh — and aspect ratio ≫ 8 against the layer height).
      auto root = [&](double xa, double xb, double w) {
        for (int it = 0; it < 60; ++it) {
          const double xm = 0.5 * (xa + xb);
          if ((wall(xm) - ym(xm) > w) == (wall(xa) - ym(xa) > w)) xa = xm; else xb = xm;
        }
        return 0.5 * (xa + xb);
      };
      double x_lo = best_lo > 0 ? root(xs[best_lo - 1], xs[best_lo], tip_w[0]) : xs[0];
      double x_hi = best_hi < nxs - 1 ? root(xs[best_hi], xs[best_hi + 1], tip_w[1]) : xs[nxs - 1];
      if (tips && !emit) {
        tips[0] = x_lo;
        tips[1] = x_hi;
        return true;
      }
      if (tips) {  // a sub-interval of the feasible run stays feasible (width > kLungTip)
        x_lo = std::max(x_lo, tips[0]);
        x_hi = std::min(x_hi, tips[1]);
        if (!(x_hi > x_lo + 1e-3)) throw InputError("organs: " + name + " section collapsed by the tip limit");
      }
      // medial curve by arc length
      const int nm = 200;
      std::vector<Eigen::Vector2d> mc(nm + 1);
      std::vector<double> ms(nm + 1, 0.0);
      for (int i = 0; i <= nm; ++i) {
        const double x = x_lo + (x_hi - x_lo) * i / nm;
        mc[i] = Eigen::Vector2d(x, std::min(ym(x), wall(x)));
        if (i) ms[i] = ms[i - 1] + (mc[i] - mc[i - 1]).norm();
      }
      auto medial = [&](double v) {
        const double s = v * ms.back();
        int i = 0;
        while (i + 1 < nm && ms[i + 1] < s) ++i;
        const double f = (ms[i + 1] > ms[i]) ? std::clamp((s - ms[i]) / (ms[i + 1] - ms[i]), 0.0, 1.0) : 0.0;
        return Eigen::Vector2d((1 - f) * mc[i] + f * mc[i + 1]);
      };
      // lateral (wall) side: the offset arc between the tips, by arc length
      const double th_lo = thetaOfX(x_lo), th_hi = thetaOfX(x_hi);
      std::vector<double> as(nm + 1, 0.0);
      for (int i = 1; i <= nm; ++i)
        as[i] = as[i - 1] + (arc(th_lo + (th_hi - th_lo) * i / nm) - arc(th_lo + (th_hi - th_lo) * (i - 1) / nm)).norm();
      auto lateral = [&](double v) {
        const double s = v * as.back();
        int i = 0;
        while (i + 1 < nm && as[i + 1] < s) ++i;
        const double f = (as[i + 1] > as[i]) ? std::clamp((s - as[i]) / (as[i + 1] - as[i]), 0.0, 1.0) : 0.0;
        return arc(th_lo + (th_hi - th_lo) * (i + f) / nm);
      };
      // C-grid: u across the lung (medial → wall, straight transversals), v along it (tip to
      // tip, by arc length on both sides): every corner of the section is a corner of the grid.
      for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
          const double u = double(i) / nu, t = double(j) / nv;
          const double v = t - kLungTipGrade * std::sin(2 * kPi * t) / (2 * kPi);
          const Eigen::Vector2d p = (1 - u) * medial(v) + u * lateral(v);
          const int gi = (k * (nv + 1) + j) * (nu + 1) + i;
          P[gi] = Vector3d(p.x(), side * p.y(), z);
          hilum_at[gi] = i == 0 && std::fabs(z - z_hilum) < 0.03 && v > 0.3 && v < 0.7;
        }
      return true;
    };
    if (std::getenv("COSTA_ORGANS_DEBUG")) {
      std::string m;
      for (double zz = z_lung_bot; zz <= z_lung_top0 + 1e-9; zz += 0.005) m += level(0, zz, false, nullptr, {kLungTip, kLungTip}) ? '+' : '.';
      std::fprintf(stderr, "%s feasible from z %.4f in 5 mm steps: %s\n", name.c_str(), z_lung_bot, m.c_str());
    }
    for (double zz = z_lung_bot; zz <= z_lung_top0 + 1e-9; zz += 0.005) {
      if (level(0, std::min(zz, z_lung_top0), false, nullptr, {kLungTip, kLungTip})) continue;
      z_lung_top = zz - 0.005;
      break;
    }
    if (z_lung_top < z_lung_bot + 2 * res.lung_h_m)
      throw InputError("organs: no room for the " + name + " above z = " + std::to_string(z_lung_bot) + " m");
    nz = std::max(2, static_cast<int>(std::lround((z_lung_top - z_lung_bot) / res.lung_h_m)));
    {
      // Tips limited in z (both lung meshes since session 8; session 7: only "smooth", s = 1):
      // x_lo'(z_k) = max over k' of x_lo(z_k') − s |z_k − z_k'|, x_hi'(z_k) = min of x_hi(z_k') +
      // s |z_k − z_k'|, s = 0.5 (a numerical choice: measured in the 32 layouts of
      // tests/models_organs test_organs_quality, s = 1 left tip cells at aspect 9–14): a tip
      // moves at most s·Δz between levels, so the cells' vertical edges stay ≤ √(1 + s²)·Δz.
      // Only shrinks a section (the cut tips are void).
      // The top level's section must be long enough for nv cells along it: its x span at
      // least nv × 5 mm (a numerical choice: with ≈ 35 mm vertical edges the aspect stays
      // ≤ 8); else the top drops in 5 mm steps (the cage's narrow inlet leaves a short stub).
      constexpr double kTipSlope = 0.5;
      constexpr double kMinAlongCell = 0.005;
      // the tip cells' aspect aimed at by the tip rounds: kLungTip's ratio √1.25 / 0.2 ≈ 5.6
      // (margin below the limit 8 for the smoother, which may thin a boundary cell)
      constexpr double kTipAspect = 5.6;
      constexpr int kTipRounds = 6;
      constexpr double kTipGrow = 1.15;
      std::vector<std::array<double, 2>> tip, lim, tip_w;
      std::vector<double> zk;
      for (int round = 0;; ++round) {
        for (;;) {
          nz = std::max(2, static_cast<int>(std::lround((z_lung_top - z_lung_bot) / res.lung_h_m)));
          if (static_cast<int>(tip_w.size()) != nz + 1) tip_w.assign(nz + 1, {kLungTip, kLungTip});
          tip.assign(nz + 1, {0, 0});
          lim.assign(nz + 1, {0, 0});
          zk.assign(nz + 1, 0);
          for (int k = 0; k <= nz; ++k) {
            zk[k] = z_lung_bot + (z_lung_top - z_lung_bot) * k / nz;
            // a widened end validated at another zk (the top lowered, nz kept) may have no room
            if (!level(k, zk[k], false, tip[k].data(), tip_w[k])) {
              tip_w[k] = {kLungTip, kLungTip};
              level(k, zk[k], false, tip[k].data(), tip_w[k]);
            }
          }
          for (int k = 0; k <= nz; ++k) {
            lim[k] = tip[k];
            for (int q = 0; q <= nz; ++q) {
              lim[k][0] = std::max(lim[k][0], tip[q][0] - kTipSlope * std::fabs(zk[k] - zk[q]));
              lim[k][1] = std::min(lim[k][1], tip[q][1] + kTipSlope * std::fabs(zk[k] - zk[q]));
            }
          }
          if (lim[nz][1] - lim[nz][0] >= nv * kMinAlongCell || z_lung_top - 0.005 < z_lung_bot + 2 * res.lung_h_m) break;
          z_lung_top -= 0.005;
        }
        out.geometry_m[name + "_top_z"] = z_lung_top;
        g.assign((nu + 1) * (nv + 1) * (nz + 1), -1);
        P.assign(g.size(), Vector3d::Zero());
        hilum_at.assign(g.size(), 0);
        for (int k = 0; k <= nz; ++k) level(k, zk[k], true, lim[k].data(), tip_w[k]);
        if (o.lung_smoothing_sweeps > 0) smoothLungGrid(P, nu, nv, nz, o.lung_smoothing_sweeps);
        // Tip rounds (session 9): where a tip slides between levels (along the medial surface,
        // whose z slope the 45° cone allows up to 1, not only the kTipSlope of its x) the tip
        // cells' vertical edges L reach ≈ 1.5–1.8 Δz, against kLungTip / nu across (standard:
        // 21–25 mm vs 2.8 mm: aspect 7.5–9 before the smoother, to 14 after it where it thinned
        // a lateral cell). Where a tip cell of the smoothed lung is outside the limits, both
        // levels of its layer get that end widened to max(nu·L / kTipAspect, kTipGrow × its
        // width), L the longest vertical edge of the tip cells above and below the level (kept
        // where the level has no room that wide); the tips are recomputed and the lung emitted
        // and smoothed again (≤ kTipRounds rounds). A lung whose tip cells are all within the
        // limits is not changed.
        if (round == kTipRounds) break;
        const std::vector<LungTipLevel> tl = lungTipLevels(P, nu, nv, nz);
        bool widened = false;
        for (int k = 0; k <= nz; ++k) {
          std::array<double, 2> w = tip_w[k];
          for (int e = 0; e < 2; ++e)
            if (tl[k].outside[e]) w[e] = std::max(nu * tl[k].edge_m[e] / kTipAspect, kTipGrow * w[e]);
          if (w == tip_w[k]) continue;
          std::array<double, 2> t;
          if (!level(k, zk[k], false, t.data(), w)) continue;  // no room that wide: kept
          tip_w[k] = w;
          widened = true;
        }
        if (!widened) break;
      }
    }
    for (std::size_t gi = 0; gi < P.size(); ++gi) {
      g[gi] = em.node(P[gi]);
      if (gi % (nu + 1) == 0) medial_nodes.push_back(g[gi]);
      if (hilum_at[gi]) hilum.push_back(g[gi]);
    }
    addGridHexes(em, g, nu, nv, nz, [&](int, int, int) { return part; }, {{part, {name, cards.rho_lung}}});
    out.node_sets[name + "_medial"] = medial_nodes;
    out.node_sets[name + "_hilum"] = hilum;
  };
  buildLung(+1, p_lung_l, "left_lung");
  buildLung(-1, p_lung_r, "right_lung");

  // ---------------- ties, glues, contacts
  // Posterior aorta → T4..T10: aorta surface nodes within half a vertebral pitch (in z) of a
  // body's centre, facing it (outward normal within 60° of the direction to the body) and
  // within 50 mm of it.
  for (int vi = 3; vi <= 9; ++vi) {
    const Vector3d vc = spine.centre[vi];
    const double pitch = 0.5 * std::fabs(spine.centre[vi - 1].z() - spine.centre[vi + 1].z());
    std::vector<int> nodes;
    for (size_t k = 0; k < aorta.centre.size(); ++k) {
      if (std::fabs(aorta.centre[k].z() - vc.z()) > 0.5 * pitch) continue;
      const Vector3d to = Vector3d(vc.x() - aorta.centre[k].x(), vc.y() - aorta.centre[k].y(), 0);
      if ((to.norm()) > 0.05) continue;
      for (int id : aorta.ring_nodes[k]) {
        Vector3d nrm = em.at(id) - aorta.centre[k];
        nrm.z() = 0;
        if (nrm.norm() > 0 && nrm.normalized().dot(to.normalized()) > 0.5) nodes.push_back(id);
      }
    }
    if (!nodes.empty()) out.spine_ties.push_back({"aorta_" + spine.names[vi], spine.names[vi], nodes});
  }
  out.glues.push_back({"aorta_root_to_heart", out.node_sets["aorta_root"], "heart", p_heart});
  out.glues.push_back({"svc_to_" + svc_stop, out.node_sets["svc_inferior"], svc_stop, out.part[svc_stop]});
  out.glues.push_back({"heart_to_diaphragm", out.node_sets["heart_inferior"], "diaphragm", p_dia});
  out.glues.push_back({"aorta_to_diaphragm", out.node_sets["aorta_distal"], "diaphragm", p_dia});
  // Lung hilum → the nearest of heart / aorta / SVC within 20 mm (the pulmonary vessels and
  // bronchi; "via the great vessels").
  for (const std::string lung : {"left_lung", "right_lung"}) {
    std::map<std::string, std::vector<int>> by_master;
    for (int id : out.node_sets[lung + "_hilum"]) {
      const Vector3d& p = em.at(id);
      double best = 0.02;
      std::string m;
      const double dh = (heart.norm(p) - 1) * heart.s.minCoeff();
      if (dh < best) { best = dh; m = "heart"; }
      for (const auto& [tube, tname] : {std::pair<const Tube*, std::string>{&aorta, aorta_body},
                                        std::pair<const Tube*, std::string>{&svc, svc_body}}) {
        for (size_t k = 0; k < tube->centre.size(); ++k) {
          const double dt = (p - tube->centre[k]).norm() - tube->radius[k];
          if (dt < best) { best = dt; m = tname; }
        }
      }
      if (!m.empty()) by_master[m].push_back(id);
    }
    for (auto& [m, nodes] : by_master)
      out.glues.push_back({lung + "_hilum_to_" + m, nodes, m, out.part[m]});
  }
  for (const std::string organ : {"left_lung", "right_lung", "heart"})
    out.contacts.push_back({organ + "_vs_thoracic_wall", out.part[organ], "thoracic_wall", -1});
  for (const std::string lung : {"left_lung", "right_lung"})
    for (const std::string& other : {std::string("heart"), aorta_body, svc_body, std::string("diaphragm")}) {
      // Fluid vessels: the vessel wall shells are the masters (two-sided, the contact surface
      // half the wall thickness off the mid-surface: couplings/surface_contact.h SHELL MASTERS).
      out.contacts.push_back({lung + "_vs_" + other, out.part[lung], other, out.part[other]});
    }
  out.contacts.push_back({"heart_vs_diaphragm", p_heart, "diaphragm", p_dia});

  // ---------------- masses per organ
  auto mass = [&](std::initializer_list<const char*> parts) {
    double m = 0;
    std::vector<std::string> names;
    for (const char* p : parts) {
      m += out.part_mass_kg.at(p);
      names.emplace_back(p);
    }
    return std::make_pair(m, names);
  };
  {
    auto [m, n] = mass({"heart"});
    out.organ_mass["heart"] = {m, 0.33, "ICRP 89 (2002) reference male heart wall (tissue without blood)", n};
  }
  {
    if (fluid_heart) {
      // No part: the fluid cavity's ρ V0 (lumped onto its face nodes by the solver's mesh).
      const OrganFluidCavity& c = out.fluid_cavities.at(0);  // the heart's is the first
      out.organ_mass["heart_blood"] = {c.density_kg_m3 * c.volume_m3, 0, "fluid cavity rho*V0", {}};
    } else {
      auto [m, n] = mass({"heart_blood"});
      out.organ_mass["heart_blood"] = {m, 0, "", n};
    }
  }
  {
    auto [m, n] = mass({"left_lung", "right_lung"});
    out.organ_mass["lungs"] = {m, 1.2, "ICRP 89 (2002) reference male lungs with their blood", n};
  }
  if (fluid_vessels) {
    // wall (and caps) + the cavity's ρ V0
    for (const auto& [organ, wall, cname] : {std::tuple<const char*, const char*, const char*>{"aorta", "aorta_wall", "aorta_blood"},
                                             std::tuple<const char*, const char*, const char*>{"svc", "svc_wall", "svc_blood"}}) {
      auto [m, n] = mass({wall});
      for (const auto& c : out.fluid_cavities)
        if (c.name == cname) m += c.density_kg_m3 * c.volume_m3;
      out.organ_mass[organ] = {m, 0, "wall + fluid cavity rho*V0", n};
    }
  } else {
    {
      auto [m, n] = mass({"aorta_wall", "aorta_blood"});
      out.organ_mass["aorta"] = {m, 0, "", n};
    }
    {
      auto [m, n] = mass({"svc_wall", "svc_blood"});
      out.organ_mass["svc"] = {m, 0, "", n};
    }
  }
  {
    auto [m, n] = mass({"diaphragm"});
    out.organ_mass["diaphragm"] = {m, 0, "", n};
  }
  out.geometry_m["gap"] = gap;
  out.geometry_m["z_diaphragm"] = z_dia;
  out.geometry_m["diaphragm_thickness"] = t_dia;
  return out;
}

}  // namespace

void checkOrganOptions(const OrganOptions& o, const std::string& key_prefix) {
  auto choice = [&](const char* name, const std::string& value, const char* a, const char* b) {
    if (value != a && value != b)
      throw InputError(key_prefix + name + ": expected " + a + " or " + b + ", got `" + value + "`");
  };
  auto range = [&](const char* name, const std::string& value, bool ok, const char* expected) {
    if (!ok) throw InputError(key_prefix + name + ": expected " + expected + ", got " + value);
  };
  choice("cavity", o.cavity, "thesis", "filled");
  choice("resolution", o.resolution, "coarse", "standard");
  const int layers = o.heart_wall_layers, sweeps = o.lung_smoothing_sweeps;
  const double zeta = o.cavity_damping_ratio;
  range("heart_wall_layers", std::to_string(layers), layers >= 0 && layers <= 8,
        "0 (the resolution's default) or 1..8");
  choice("heart_blood", o.heart_blood, "solid", "fluid_cavity");
  choice("heart_myocardium", o.heart_myocardium, "guccione", "muscle");
  choice("vessel_blood", o.vessel_blood, "solid", "fluid_cavity");
  range("cavity_damping_ratio", std::to_string(zeta), zeta >= 0 && zeta < 10, "0 <= zeta < 10");
  choice("lung_mesh", o.lung_mesh, "cgrid", "smooth");
  range("lung_smoothing_sweeps", std::to_string(sweeps), sweeps >= 0 && sweeps <= 1000, "0 (off) .. 1000");
}

OrgansMesh buildOrgans(fe::MeshBuilder& builder, const Anatomy& a, const OrganOptions& o) {
  checkOrganOptions(o);
  const double gap = o.cavity == "thesis" ? o.thesis_gap_m : o.filled_gap_m;
  if (!(gap > 0) || gap > 0.03) throw InputError("organs: gap must be in (0, 0.03] m");
  const CavityEnvelope landmarks = cavityEnvelope(a, o);
  if (!o.wall) return buildOrgansIn(builder, a, o, landmarks, 0.0005);

  // ---- fit inside the thorax's inner wall (OrganOptions::wall)
  // The wall's node coordinates: the builder keeps them private, so a copy of it is built
  // (lumped masses and colours of the copy are discarded).
  const fe::Mesh wall_mesh = fe::MeshBuilder(builder).build();
  const InnerWall wall(wall_mesh.X, o.wall->innerQuads);
  CavityEnvelope env = envelopeInsideWall(wall, landmarks);
  // Clearance to the wall: the layout's gap for every organ; the diaphragm closes the cavity,
  // so it keeps the filled layout's small gap in both layouts (ASSUMED: a 10 mm void around
  // its rim would open the cavity floor).
  const double dia_clear = std::min(gap, o.filled_gap_m);
  double dia_inset = dia_clear;
  double least = 0, least_prev = -std::numeric_limits<double>::infinity();
  // Iteration: build into a scratch builder, measure each organ node's signed distance to the
  // wall, and where a node comes closer than its clearance δ, move the envelope's levels
  // around its height inward by δ + 0.5 mm along the ellipse normal (anterior, posterior and
  // lateral sides separately), or the diaphragm's rim inward. Stops when every node clears.
  // The layout's gap, or — where the cage leaves no room for a lung with it — the largest of
  // gap − 2 mm, gap − 4 mm, ... (≥ filled_gap_m) that fits (reported as geometry_m["gap"]).
  OrganOptions oc = o;
  for (;;) {
    try {
      fe::MeshBuilder scratch;
      buildOrgansIn(scratch, a, oc, env, dia_inset);
      break;
    } catch (const InputError&) {
      double& g = oc.cavity == "thesis" ? oc.thesis_gap_m : oc.filled_gap_m;
      if (g - 0.002 < o.filled_gap_m - 1e-12) throw;
      g -= 0.002;
    }
  }
  const double gap_used = oc.cavity == "thesis" ? oc.thesis_gap_m : oc.filled_gap_m;
  for (int it = 0; it < 12; ++it) {
    fe::MeshBuilder scratch;
    const OrgansMesh trial = buildOrgansIn(scratch, a, oc, env, dia_inset);
    const fe::Mesh m = scratch.build();
    // node kind: 0 heart/lungs (they follow the envelope), 1 diaphragm, 2 vessels
    std::vector<char> kind(m.nodeCount(), 2);
    for (const auto& blk : m.blocks) {
      const std::string& pn = m.parts[blk.part].name;
      const char k = pn == "diaphragm" ? 1 : (pn == "heart" || pn == "heart_blood" || pn == "left_lung" || pn == "right_lung") ? 0 : 2;
      for (int n : blk.conn) kind[n] = std::min(kind[n], k);
    }
    const int nl = static_cast<int>(env.levels.size());
    std::vector<double> ant(nl, 0), post(nl, 0), lat(nl, 0);
    double dia_deficit = 0;
    least = std::numeric_limits<double>::infinity();
    for (int n = 0; n < m.nodeCount(); ++n) {
      const Vector3d p(m.X[3 * n], m.X[3 * n + 1], m.X[3 * n + 2]);
      const double sd = wall.signedDistance(p);
      const double need = kind[n] == 1 ? dia_clear : gap_used;
      if (sd - need < least && std::getenv("COSTA_ORGANS_DEBUG"))
        std::fprintf(stderr, "  worst so far: node kind %d at (%.4f %.4f %.4f) sd %.4f\n", kind[n], p.x(), p.y(), p.z(), sd);
      least = std::min(least, sd - need);
      const double deficit = need - sd;
      if (deficit <= 0) continue;
      if (kind[n] == 1) {
        dia_deficit = std::max(dia_deficit, deficit);
        continue;
      }
      // (The vessels follow the spine, the heart and the jugular notch; only the SVC's top
      // follows the envelope, so a vessel's deficit moves the envelope too.)
      const CavityLevel l = env.at(p.z());
      Eigen::Vector2d nrm((p.x() - l.x_centre) / (l.semi_ap * l.semi_ap), p.y() / (l.semi_lat * l.semi_lat));
      if (!(nrm.norm() > 0)) continue;
      nrm.normalize();
      const double dd = deficit + 0.0005;
      int i0 = 0;
      while (i0 + 1 < nl && env.levels[i0 + 1].z < p.z()) ++i0;
      for (int i : {i0, std::min(i0 + 1, nl - 1)}) {
        if (nrm.x() > 0) ant[i] = std::max(ant[i], dd * nrm.x());
        else post[i] = std::max(post[i], -dd * nrm.x());
        lat[i] = std::max(lat[i], dd * std::fabs(nrm.y()));
      }
    }
    if (std::getenv("COSTA_ORGANS_DEBUG")) std::fprintf(stderr, "wall fit iteration %d: least clearance - gap %.4f m\n", it, least);
    if (least >= 0) break;
    if (it >= 2 && least <= least_prev + 1e-5) break;  // no more progress: the rest is reported
    least_prev = least;
    dia_inset += dia_deficit > 0 ? dia_deficit + 0.0005 : 0.0;
    for (int i = 0; i < nl; ++i) {
      CavityLevel& l = env.levels[i];
      const double x_ant = l.x_centre + l.semi_ap - ant[i], x_post = l.x_centre - l.semi_ap + post[i];
      l.x_centre = 0.5 * (x_ant + x_post);
      l.semi_ap = 0.5 * (x_ant - x_post);
      l.semi_lat -= lat[i];
      // at most down to 30 mm semi-axes (a deficit left then is measured, not hidden:
      // geometry_m["wall_least_clearance_minus_gap"] < 0)
      l.semi_ap = std::max(l.semi_ap, 0.03);
      l.semi_lat = std::max(l.semi_lat, 0.03);
    }
  }
  OrgansMesh out = buildOrgansIn(builder, a, oc, env, dia_inset);
  out.geometry_m["layout_gap"] = gap;
  out.geometry_m["wall_least_clearance_minus_gap"] = least;
  out.geometry_m["diaphragm_wall_clearance"] = dia_clear;
  return out;
}

void applyHeartFibres(const fe::Mesh& mesh, const OrgansMesh& organs, fe::State& state) {
  if (organs.heart_fibres.empty()) return;  // heart_myocardium = "muscle": no fibres (isotropic)
  const auto it = organs.part.find("heart");
  if (it == organs.part.end()) throw InputError("organs: no heart part to write fibres into");
  for (size_t b = 0; b < mesh.blocks.size(); ++b) {
    if (mesh.blocks[b].part != it->second) continue;
    auto* h = std::get_if<std::vector<fe::Guccione::History>>(&state.blocks.at(b).history);
    if (!h) throw InputError("organs: the heart block's material is not guccione_heart");
    const int ne = mesh.blocks[b].size();
    if (ne != static_cast<int>(organs.heart_fibres.size()))
      throw InputError("organs: heart block has " + std::to_string(ne) + " elements, fibres for " +
                       std::to_string(organs.heart_fibres.size()));
    const int npe = mesh.blocks[b].pointsPerElement;
    for (int e = 0; e < ne; ++e)
      for (int q = 0; q < npe; ++q)
        for (int c = 0; c < 3; ++c) (*h)[e * npe + q].fiber[c] = organs.heart_fibres[e][c];
    return;
  }
  throw InputError("organs: no element block for the heart part");
}

std::vector<int> nodesOutsideEnvelope(const fe::Mesh& mesh, const OrgansMesh& organs, double tol_m) {
  std::vector<int> bad;
  for (int i : organs.nodes) {
    const Vector3d p(mesh.X[3 * i], mesh.X[3 * i + 1], mesh.X[3 * i + 2]);
    if (!organs.envelope.contains(p, tol_m)) bad.push_back(i);
  }
  return bad;
}

fe::MaterialCard heartMuscleCard(double density_kg_m3) { return muscleCard(density_kg_m3, -1); }

}  // namespace costa::models
