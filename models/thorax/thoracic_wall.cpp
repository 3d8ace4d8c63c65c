// costa/models/thorax/thoracic_wall.cpp — ribs, cartilage, sternum and thoracic wall (see .h).
#include "models/thorax/thoracic_wall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "deformable/materials/registry.h"
#include "models/thorax/hex_smooth.h"
#include "models/thorax/rib_geometry.h"
#include "src/core/error.h"

namespace costa::models {

int ThoraxMesh::part(const std::string& name) const {
  const auto it = parts.find(name);
  if (it == parts.end()) throw InputError("thorax: no part named '" + name + "'");
  return it->second;
}

namespace {

using V3 = Eigen::Vector3d;

/// Rib-plane angles {ψ lateral swing, β pump handle, γ bucket handle} [deg], left ribs 1..12.
/// Chosen by eye (header): the lateral swing grows down the cage (lower ribs open outward), the
/// pump handle is 40–48° (anterior ends 3–4 vertebral levels below the heads, as in adults),
/// the bucket handle −20…−25° (lateral shafts below the chords).
constexpr double kRibAngles[12][3] = {{30, 40, -20}, {35, 42, -25}, {37, 44, -25}, {38, 45, -25},
                                      {39, 46, -25}, {40, 47, -25}, {41, 48, -25}, {42, 48, -25},
                                      {43, 48, -25}, {44, 48, -25}, {45, 50, -25}, {50, 62, -25}};

/// Half-width of the sternum at the cartilage attachment of ribs 1..7 [m] (ASSUMED: manubrium
/// ~50 mm wide at rib 1, body ~30 mm).
constexpr double kSternumHalfWidth[7] = {0.025, 0.016, 0.014, 0.014, 0.014, 0.014, 0.014};
/// Posterior bridge: the inner surface crosses behind the spine on the chord between the left
/// and right rib angles. Anterior midline of rows 9..12 (below the xiphoid): every 30 mm below
/// the xiphoid tip, at its x (ASSUMED flat upper-abdominal front).
constexpr double kLowerFrontSpacing = 0.03;

struct Res {
  int nh, nb, nr, nc, ns, v, l;  // neck, bridge, rib, cartilage, sternal, sub-rows, layers
};
Res resolutionOf(const std::string& r) {
  if (r == "coarse") return {2, 2, 8, 3, 1, 1, 1};
  if (r == "standard") return {3, 3, 16, 5, 2, 2, 2};
  throw InputError("thorax: resolution '" + r + "': expected coarse or standard");
}

V3 rotateLeft(int rib, double X, double Y) {
  const double d2r = M_PI / 180.0;
  const double psi = kRibAngles[rib - 1][0] * d2r, beta = kRibAngles[rib - 1][1] * d2r,
               gam = kRibAngles[rib - 1][2] * d2r;
  // R_x(γ): (X, Y, 0) → (X, Y cos γ, Y sin γ)
  double x = X, y = Y * std::cos(gam), z = Y * std::sin(gam);
  // R_y(β) with the distal end dropping for β > 0: x' = x cos β + z sin β, z' = −x sin β + z cos β
  const double x2 = x * std::cos(beta) + z * std::sin(beta), z2 = -x * std::sin(beta) + z * std::cos(beta);
  // R_z(ψ)
  const double x3 = x2 * std::cos(psi) - y * std::sin(psi), y3 = x2 * std::sin(psi) + y * std::cos(psi);
  return {x3, y3, z2};
}

/// n + 1 points equally spaced in arc length along the polyline p.
std::vector<V3> resample(const std::vector<V3>& p, int n) {
  std::vector<double> cum(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) cum[i] = cum[i - 1] + (p[i] - p[i - 1]).norm();
  std::vector<V3> out;
  std::size_t k = 1;
  for (int i = 0; i <= n; ++i) {
    const double s = cum.back() * i / n;
    while (k + 1 < cum.size() && cum[k] < s) ++k;
    const double w = cum[k] > cum[k - 1] ? std::clamp((s - cum[k - 1]) / (cum[k] - cum[k - 1]), 0.0, 1.0) : 0.0;
    out.push_back(p[k - 1] + w * (p[k] - p[k - 1]));
  }
  out.front() = p.front();
  out.back() = p.back();
  return out;
}

std::vector<V3> line(const V3& a, const V3& b, int n) {
  std::vector<V3> out;
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

/// Sternum mid-thickness x at height z (piecewise linear through the Anatomy landmarks).
double sternumX(const Anatomy& a, double z) {
  const V3 pts[4] = {a.jugular_notch_G, a.sternal_angle_G, a.xiphisternal_G, a.xiphoid_G};
  if (z >= pts[0].z()) return pts[0].x();
  for (int i = 0; i < 3; ++i)
    if (z >= pts[i + 1].z()) {
      const double w = (pts[i].z() - z) / std::max(1e-12, pts[i].z() - pts[i + 1].z());
      return pts[i].x() + w * (pts[i + 1].x() - pts[i].x());
    }
  return pts[3].x();
}

/// Signed volume of a hex (8 positions, LS-DYNA order): six tetrahedra about the diagonal 0–6
/// (exact for planar faces; a unit cube gives +1).
double hexVolume(const V3* x) {
  auto tet = [](const V3& a, const V3& b, const V3& c, const V3& d) {
    return (b - a).cross(c - a).dot(d - a) / 6.0;
  };
  return tet(x[0], x[1], x[2], x[6]) + tet(x[0], x[2], x[3], x[6]) + tet(x[0], x[5], x[1], x[6]) +
         tet(x[0], x[4], x[5], x[6]) + tet(x[0], x[3], x[7], x[6]) + tet(x[0], x[7], x[4], x[6]);
}

fe::SolidMaterial placeholderRubber(double density) {
  // ASSUMED placeholder until the tissue owner's Table 3.1 curves (McElhaney 1965, Van
  // Sligtenhorst 2003) are given through ThoraxOptions::tissueMaterial: engineering stress vs
  // engineering strain at 1 /s and 1000 /s, soft and stiffening, the fast curve 10× the slow.
  // Card parameters as thesis Table 3.1 (K = 2480 MPa, MU 0.1, RTYPE 1, AVGOPT 1, TENSION 0).
  const std::vector<double> e{-0.5, -0.3, -0.1, 0.0, 0.1, 0.3, 0.5};
  const std::vector<double> slow{-0.6e6, -0.15e6, -0.03e6, 0.0, 0.025e6, 0.1e6, 0.25e6};
  std::vector<double> fast(slow);
  for (double& v : fast) v *= 10.0;
  fe::MaterialCurves curves;
  curves.tables["TBID"] = {{1.0, LoadCurve(e, slow)}, {1000.0, LoadCurve(e, fast)}};
  const std::map<std::string, double> card{{"RO", density}, {"K", 2.48e9}, {"MU", 0.1},
                                           {"G", 0.0},      {"SIGF", 0.0}, {"SGL", 1.0},
                                           {"SW", 1.0},     {"ST", 1.0},   {"TENSION", 0.0},
                                           {"RTYPE", 1.0},  {"AVGOPT", 1.0}};
  return fe::solidMaterial(
      fe::makeMaterial("simplified_rubber", card, "models/thorax placeholder rubber", curves));
}

}  // namespace

fe::SolidMaterial thoracicWallMaterial(const ThoraxOptions& o) {
  return o.tissueMaterial ? *o.tissueMaterial : placeholderRubber(o.tissueDensity);
}

std::array<double, 3> ribPlaneAnglesDeg(int rib) {
  if (rib < 1 || rib > 12) throw InputError("ribPlaneAnglesDeg: rib must be 1..12");
  return {kRibAngles[rib - 1][0], kRibAngles[rib - 1][1], kRibAngles[rib - 1][2]};
}

std::array<double, 4> sectionExtent(const std::vector<double>& X,
                                    const std::vector<std::array<int, 4>>& quads, double z0) {
  std::array<double, 4> e{std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity()};
  auto add = [&](double x, double y) {
    e[0] = std::min(e[0], x);
    e[1] = std::max(e[1], x);
    e[2] = std::min(e[2], y);
    e[3] = std::max(e[3], y);
  };
  for (const auto& q : quads)
    for (int k = 0; k < 4; ++k) {
      const double* a = &X[3 * q[k]];
      const double* b = &X[3 * q[(k + 1) % 4]];
      const double da = a[2] - z0, db = b[2] - z0;
      if (da == 0) add(a[0], a[1]);
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
        const double w = da / (da - db);
        add(a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]));
      }
    }
  return e;
}

ThoraxMesh buildThorax(fe::MeshBuilder& mb, const Anatomy& an, const ThoraxOptions& o) {
  const Res rs = resolutionOf(o.resolution);
  if (o.cartilage != "thesis" && o.cartilage != "literature")
    throw InputError("thorax: cartilage '" + o.cartilage + "': expected thesis or literature");
  if (!(o.cartilageYoungs_Pa >= 0) || !std::isfinite(o.cartilageYoungs_Pa))
    throw InputError("thorax: cartilageYoungs_Pa: expected >= 0 Pa (0: the `cartilage` value)");
  if (o.sternocostal != "rigid" && o.sternocostal != "compliant")
    throw InputError("thorax: sternocostal '" + o.sternocostal + "': expected rigid or compliant");
  if (o.wallElement != "one_point" && o.wallElement != "selective")
    throw InputError("thorax: wallElement '" + o.wallElement + "': expected one_point or selective");
  const auto ribs = readHolcombeRibs("M");
  if (!(o.ribScale > 0.5 && o.ribScale < 2.0))
    throw InputError("thorax: ribScale " + std::to_string(o.ribScale) + ": expected 0.5 < scale < 2");
  ThoraxMesh out;
  for (auto& pair : out.sternocostalJointElements) pair = {-1, -1};

  // ---------------------------------------------------------------- geometry (left side)
  const int H = rs.nb + rs.nr + rs.nc + rs.ns;  // half-ring segments, B (j = 0) .. M (j = H)
  const int N = 2 * H;                           // ring nodes
  std::array<std::vector<V3>, 12> neck;          // head .. just before the rib angle
  std::array<std::vector<V3>, 12> halfRing;      // j = 0..H (left)
  std::array<V3, 12> ribPlaneNormal;
  for (int r = 0; r < 12; ++r) {
    const int rib = r + 1;
    const V3 head = an.costovertebral_G[r][0];
    // The right side is built as the mirror image of the left (y → −y).
    const V3 right = an.costovertebral_G[r][1];
    if ((right - V3(head.x(), -head.y(), head.z())).norm() > 1e-6)
      throw InputError("thorax: rib " + std::to_string(rib) +
                       " heads are not mirror images (the thorax is built symmetric)");
    const auto path2 = ribCentroidalPath(ribs[r], 401);
    std::vector<V3> p3;
    for (const auto& q : path2) p3.push_back(head + o.ribScale * rotateLeft(rib, q[0], q[1]));
    ribPlaneNormal[r] = rotateLeft(rib, 1, 0).cross(rotateLeft(rib, 0, 1)).normalized();
    // Rib angle: the most posterior point, kept within 8–50 % of the path.
    std::size_t ia = 0;
    for (std::size_t i = 0; i < p3.size(); ++i)
      if (p3[i].x() < p3[ia].x()) ia = i;
    ia = std::clamp<std::size_t>(ia, p3.size() * 8 / 100, p3.size() / 2);
    neck[r] = resample(std::vector<V3>(p3.begin(), p3.begin() + ia + 1), rs.nh);
    const std::vector<V3> shaft = resample(std::vector<V3>(p3.begin() + ia, p3.end()), rs.nr);
    const V3 A = shaft.front(), D = shaft.back();
    const V3 B(A.x(), 0.0, A.z());
    std::vector<V3> ring = line(B, A, rs.nb);
    ring.insert(ring.end(), shaft.begin() + 1, shaft.end());
    if (rib <= 7) {
      double z = an.sternal_angle_G.z();
      if (rib == 1) z = an.jugular_notch_G.z() - 0.5 * (an.jugular_notch_G.z() - an.sternal_angle_G.z());
      if (rib >= 3)
        z = an.sternal_angle_G.z() + (rib - 2) / 5.0 * (an.xiphisternal_G.z() - an.sternal_angle_G.z());
      const V3 S(sternumX(an, z), kSternumHalfWidth[r], z), M(sternumX(an, z), 0.0, z);
      const auto c = line(D, S, rs.nc), s = line(S, M, rs.ns);
      ring.insert(ring.end(), c.begin() + 1, c.end());
      ring.insert(ring.end(), s.begin() + 1, s.end());
    } else {
      const double z = rib == 8 ? an.xiphoid_G.z() : an.xiphoid_G.z() - kLowerFrontSpacing * (rib - 8);
      const V3 M(an.xiphoid_G.x(), 0.0, z);
      const V3 C(M.x(), D.y(), 0.5 * (D.z() + M.z()));  // convex front: forward, then medial
      std::vector<V3> bez;
      for (int i = 0; i <= 100; ++i) {
        const double t = i / 100.0;
        bez.push_back((1 - t) * (1 - t) * D + 2 * t * (1 - t) * C + t * t * M);
      }
      const auto a = resample(bez, rs.nc + rs.ns);
      ring.insert(ring.end(), a.begin() + 1, a.end());
    }
    if (static_cast<int>(ring.size()) != H + 1) throw InputError("thorax: ring size mismatch");
    halfRing[r] = ring;
  }
  // Rings (rib rows and interpolated sub-rows), full circle j = 0..N−1.
  // The wall spans rib rows 1..10; the floating ribs 11–12 are beams only (their rings would
  // cross the row above: they lie deep in the posterior muscles).
  constexpr int kWallRows = 10;
  const int R = (kWallRows - 1) * rs.v + 1;
  std::vector<std::vector<V3>> ringIn(R, std::vector<V3>(N));
  auto full = [&](const std::vector<V3>& half, int j) {
    if (j <= H) return half[j];
    V3 p = half[N - j];
    p.y() = -p.y();
    return p;
  };
  for (int r = 0; r < kWallRows; ++r)
    for (int j = 0; j < N; ++j) ringIn[r * rs.v][j] = full(halfRing[r], j);
  for (int r = 0; r + 1 < kWallRows; ++r)
    for (int s = 1; s < rs.v; ++s)
      for (int j = 0; j < N; ++j)
        ringIn[r * rs.v + s][j] =
            ringIn[r * rs.v][j] + (static_cast<double>(s) / rs.v) * (ringIn[(r + 1) * rs.v][j] - ringIn[r * rs.v][j]);
  // Horizontal outward normals: n = ẑ × t along the ring (the ring runs clockwise seen from
  // above: back → left → front → right).
  std::vector<std::vector<V3>> nrm(R, std::vector<V3>(N));
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j) {
      V3 t = ringIn[r][(j + 1) % N] - ringIn[r][(j + N - 1) % N];
      V3 n(-t.y(), t.x(), 0.0);
      if (n.norm() < 1e-12) throw InputError("thorax: degenerate ring (zero tangent)");
      nrm[r][j] = n.normalized();
    }
  // Calibration of the wall thickness on the inner section at the chest level.
  std::vector<double> Xin;
  std::vector<std::array<int, 4>> qin;
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j)
      for (int d = 0; d < 3; ++d) Xin.push_back(ringIn[r][j][d]);
  for (int r = 0; r + 1 < R; ++r)
    for (int j = 0; j < N; ++j)
      qin.push_back({r * N + j, r * N + (j + 1) % N, (r + 1) * N + (j + 1) % N, (r + 1) * N + j});
  const double z0 = an.chest_level_z_m;
  const auto ein = sectionExtent(Xin, qin, z0);
  if (!std::isfinite(ein[0]))
    throw InputError("thorax: the chest level z = " + std::to_string(z0) + " m misses the wall");
  out.thicknessFront = an.chest_centre_x_m + 0.5 * an.chest_depth_rib6_m - ein[1];
  out.thicknessBack = ein[0] - (an.chest_centre_x_m - 0.5 * an.chest_depth_rib6_m);
  out.thicknessSide = 0.5 * an.chest_width_m - ein[3];
  for (double t : {out.thicknessFront, out.thicknessBack, out.thicknessSide})
    if (!(t > 0.005))
      throw InputError("thorax: the cage is too large for the chest depth/width targets (wall "
                       "thickness " + std::to_string(1e3 * t) + " mm < 5 mm)");
  auto thickness = [&](const V3& n) {
    const double fx = std::max(n.x(), 0.0), bx = std::max(-n.x(), 0.0);
    return out.thicknessFront * fx * fx + out.thicknessBack * bx * bx + out.thicknessSide * n.y() * n.y();
  };
  // Wall thickness at each ring node along its normal [m]: t(n) above, or the recess floor.
  std::vector<std::vector<double>> depth(R, std::vector<double>(N));
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j) depth[r][j] = thickness(nrm[r][j]);
  // Scapular recess (ThoraxOptions::scapularRecess, issue #6 (b)). Why a recess: the FE scapula
  // of models/shoulder must glide on a master surface of the cage, but it lies 12 mm behind the
  // ribs, inside this one-hex wall (≈ 33–50 mm thick where it lies). Of the three ways (split the
  // layer under the scapula, a recess, or move the blade onto the skin), the recess keeps the
  // wall one structured hex layer (no hanging or duplicated nodes at a split's rim), keeps the
  // blade where the anatomy puts it (12 mm behind the ribs: subscapularis and serratus), and
  // leaves the tissue outside the scapula (infraspinatus, trapezius, deltoid) to models/shoulder,
  // which builds it as its own hex layer ON the blade (it moves with the scapula, as the
  // infraspinatus does; the trapezius's sliding over it is not modelled). A cell is recessed when
  // one of the blade's points lies inside its hex (inner face to the skin pushed margin_m
  // further out; the 6-tet split of hexVolume); every corner of such a cell gets the floor
  // depth (the neighbours taper over one cell). The skin section, the chest bands and
  // skinQuads follow the built nodes (the floor is skin where the layer does not cover it).
  std::array<std::vector<std::pair<int, int>>, 2> recessFloor;  // (ring, position) [side]
  if (o.scapularRecess) {
    const auto& rc = *o.scapularRecess;
    if (rc.points_m.empty() || !(rc.floorDepth_m > 0.002) || rc.margin_m < 0)
      throw InputError("thorax: scapularRecess needs blade points (x, y, z) [m], floorDepth_m > 2 mm and "
                       "margin_m >= 0");
    auto inTet = [](const V3& p, const V3& a, const V3& b, const V3& c, const V3& d) {
      const double v = (b - a).cross(c - a).dot(d - a);
      if (std::fabs(v) < 1e-18) return false;
      const double l1 = (p - a).cross(c - a).dot(d - a) / v, l2 = (b - a).cross(p - a).dot(d - a) / v,
                   l3 = (b - a).cross(c - a).dot(p - a) / v;
      return l1 >= 0 && l2 >= 0 && l3 >= 0 && l1 + l2 + l3 <= 1;
    };
    auto inHex = [&](const V3& p, const std::array<V3, 8>& x) {
      return inTet(p, x[0], x[1], x[2], x[6]) || inTet(p, x[0], x[2], x[3], x[6]) || inTet(p, x[0], x[5], x[1], x[6]) ||
             inTet(p, x[0], x[4], x[5], x[6]) || inTet(p, x[0], x[3], x[7], x[6]) || inTet(p, x[0], x[7], x[4], x[6]);
    };
    for (int side = 0; side < 2; ++side) {
      std::set<std::pair<int, int>> floor;
      for (int r = 0; r + 1 < R; ++r)
        for (int jj = 0; jj < H; ++jj) {
          const int j = side == 0 ? jj : N - jj - 1;  // the mirror cell on the right
          const int j1 = (j + 1) % N;
          const int q[4][2] = {{r, j}, {r, j1}, {r + 1, j1}, {r + 1, j}};
          std::array<V3, 8> x;
          for (int c = 0; c < 4; ++c) {
            const int rr = q[c][0], jq = q[c][1];
            x[c] = ringIn[rr][jq];
            x[c + 4] = ringIn[rr][jq] + (depth[rr][jq] + rc.margin_m) * nrm[rr][jq];
            if (side == 1) x[c].y() = -x[c].y(), x[c + 4].y() = -x[c + 4].y();  // compare on the left
          }
          bool hit = false;
          for (const auto& pt : rc.points_m)
            if (inHex(V3(pt[0], pt[1], pt[2]), x)) {
              hit = true;
              break;
            }
          if (!hit) continue;
          ++out.recessCells[side];
          for (const auto& rj : q) floor.insert({rj[0], rj[1]});
        }
      for (const auto& [r, j] : floor) {
        if (rc.floorDepth_m >= depth[r][j])
          throw InputError("thorax: scapularRecess floorDepth_m " + std::to_string(1e3 * rc.floorDepth_m) +
                           " mm is not thinner than the wall there (" + std::to_string(1e3 * depth[r][j]) + " mm)");
        depth[r][j] = rc.floorDepth_m;
      }
      recessFloor[side].assign(floor.begin(), floor.end());
    }
  }

  // ---------------------------------------------------------------- wall node positions
  // P(r, j, k) = ring node + (k / L) t(r, j) n(r, j): the straight offset of the inner surface
  // along its horizontal normal, then quality smoothing of the outer nodes where that offset makes
  // hexes outside the limits of models/body/mesh_quality.h (see the comment below).
  const int L = rs.l;
  auto pid = [&](int r, int j, int k) { return (r * N + j) * (L + 1) + k; };
  std::vector<V3> P(static_cast<std::size_t>(R) * N * (L + 1));
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k <= L; ++k) P[pid(r, j, k)] = ringIn[r][j] + (static_cast<double>(k) / L) * depth[r][j] * nrm[r][j];
  // Wall mesh quality (models/thorax/README.md "Wall mesh quality at the neck"). The straight
  // offset leaves hexes outside the limits in three places, each from the rule that builds it:
  //  (a) the rib-angle cells of rows 1–3 at the neck: there the wall is a roof (the small,
  //      steeply sloping rib 1 lies inside rib 2 seen from above), so the horizontal offset
  //      direction nearly lies in the inner face and the hex is sheared flat (coarse min scaled
  //      Jacobian 0.159);
  //  (b) the costal margin between rows 7 and 8: row 7 runs along its cartilage up to the sternum,
  //      row 8 along its convex front down to the xiphoid, so the cells between twist;
  //  (c) the cells next to the scapular recess: the wall tapers from the floor (9 mm) to the full
  //      thickness (35–50 mm) over one cell.
  // The fix keeps every inner node where it is (the rib, cartilage and sternum nodes and the
  // wall's inner surface: the skeleton's geometry) and moves only the wall's mid-layer and skin
  // nodes of the hexes outside the limits, by the max–min quality smoother of hex_smooth.h (a
  // node moves only while a hex of its own is below target, so the wall elsewhere is unchanged):
  // a skin node only within the skin's tangent plane, a recess floor node (the master surface
  // the scapula glides on) only at its distance floorDepth_m from its inner node. The chest
  // section at Anatomy::chest_level_z_m is measured after it (chestDepth / chestWidth). Why a
  // smoother and not another offset rule: a 3-D surface normal instead of the horizontal one
  // would move the whole skin (and the calibration of t_f, t_b, t_s, which is defined with the
  // horizontal normal), and (b), (c) are not offset faults at all. The left half is smoothed
  // (cells j = 0..H−1) with its midline nodes (j = 0, H) held in the plane y = 0, and mirrored
  // to the right, so the wall stays mirror-symmetric as the ribs are.
  if (o.smoothWall) {
    std::vector<std::array<int, 8>> cells;
    for (int r = 0; r + 1 < R; ++r)
      for (int j = 0; j < H; ++j)
        for (int k = 0; k < L; ++k)
          cells.push_back({pid(r, j, k), pid(r, j + 1, k), pid(r + 1, j + 1, k), pid(r + 1, j, k),
                           pid(r, j, k + 1), pid(r, j + 1, k + 1), pid(r + 1, j + 1, k + 1), pid(r + 1, j, k + 1)});
    const std::vector<V3> P0 = P;
    std::pair<double, int> rep0;  // least q and hexes with q < 1 of the straight offset
    std::vector<char> fixed(P.size(), 0), floorNode(P.size(), 0);
    for (int r = 0; r < R; ++r)
      for (int j = 0; j < N; ++j) fixed[pid(r, j, 0)] = 1;
    for (int side = 0; side < 2; ++side)
      for (const auto& [r, j] : recessFloor[side]) floorNode[pid(r, j, L)] = 1;
    HexSmoothOptions so;
    so.keep_z = false;  // the wall's cells are not level: move in 3-D
    // Skin tangent planes of the straight offset: n_s = t_j × t_r at each skin node, t_j and t_r
    // the central differences along the ring and between rows (one-sided at the top and
    // bottom rows). A skin node slides in its plane (below), so the skin surface the impactors,
    // belts and chest bands meet stays where the calibrated offset put it (to second order in
    // the move: the skin's curvature over ≤ 1 cell).
    std::vector<V3> skinNormal(P.size(), V3::Zero());
    for (int r = 0; r < R; ++r)
      for (int j = 0; j < N; ++j) {
        const V3 tj = P0[pid(r, (j + 1) % N, L)] - P0[pid(r, (j + N - 1) % N, L)];
        const V3 tr = P0[pid(std::min(r + 1, R - 1), j, L)] - P0[pid(std::max(r - 1, 0), j, L)];
        const V3 ns = tj.cross(tr);
        if (!(ns.norm() > 0)) throw InputError("thorax: degenerate skin grid at ring " + std::to_string(r));
        skinNormal[pid(r, j, L)] = ns.normalized();
      }
    auto accept = [&](int n, V3& c, const std::vector<V3>&) {
      if (fixed[n]) return false;
      const int j = (n / (L + 1)) % N;
      if (n % (L + 1) == L && !floorNode[n]) c -= (c - P0[n]).dot(skinNormal[n]) * skinNormal[n];
      if (j == 0 || j == H) c.y() = 0.0;  // midline nodes stay on the symmetry plane
      if (floorNode[n]) {
        // A recess floor node keeps its distance floorDepth_m from its inner node (it may turn
        // about it, off the horizontal normal): the floor never rises toward the blade, which
        // lies ≥ 3 mm outside it (12 mm behind the ribs, floor 9 mm).
        const V3& a = P[n - L];
        const double d = (P0[n] - a).norm();
        if (!((c - a).norm() > 0)) return false;
        c = a + d * (c - a).normalized();
      }
      return true;
    };
    // With several layers (standard) the skin nodes are first placed on the whole-thickness
    // cells (inner to skin), the mid-layer nodes then put back on their straight edge, and the
    // layered cells smoothed last: smoothing the layers from the start lets a thin layer pin a
    // skin node (measured: 4 hexes of the standard wall at rib 1's angle stayed at scaled
    // Jacobian 0.21 that way; none does in two stages).
    if (L > 1) {
      std::vector<std::array<int, 8>> whole;
      for (int r = 0; r + 1 < R; ++r)
        for (int j = 0; j < H; ++j)
          whole.push_back({pid(r, j, 0), pid(r, j + 1, 0), pid(r + 1, j + 1, 0), pid(r + 1, j, 0),
                           pid(r, j, L), pid(r, j + 1, L), pid(r + 1, j + 1, L), pid(r + 1, j, L)});
      // A whole-thickness cell is L layers thick: its aspect-ratio limit is L times the
      // element's (what is measured on it is the layers' shape, not its own slenderness).
      HexSmoothOptions so1 = so;
      so1.limits.max_aspect_ratio *= L;
      smoothHexes(P, whole, accept, so1);
      for (int r = 0; r < R; ++r)
        for (int j = 0; j <= H; ++j)
          for (int k = 1; k < L; ++k)
            P[pid(r, j, k)] = P[pid(r, j, 0)] + (static_cast<double>(k) / L) * (P[pid(r, j, L)] - P[pid(r, j, 0)]);
    }
    const HexSmoothReport rep = smoothHexes(P, cells, accept, so);
    if (L > 1) {  // the straight offset's quality, for the report
      double qmin = 1e300;
      int below = 0;
      for (const auto& c : cells) {
        std::array<V3, 8> x;
        for (int i = 0; i < 8; ++i) x[i] = P0[c[i]];
        const double q = hexQualityScore(x, so.limits);
        qmin = std::min(qmin, q);
        below += q < 1 ? 1 : 0;
      }
      rep0 = {qmin, below};
    }
    for (int r = 0; r < R; ++r)
      for (int j = H + 1; j < N; ++j)
        for (int k = 0; k <= L; ++k) {
          V3 q = P[pid(r, N - j, k)];
          q.y() = -q.y();
          P[pid(r, j, k)] = q;
        }
    if (L == 1) rep0 = {rep.min_q_before, rep.below_before};
    out.wallQualityBefore = rep0.first;
    out.wallQualityAfter = rep.min_q_after;
    out.wallHexesBelowBefore = 2 * rep0.second;
    out.wallHexesBelowAfter = 2 * rep.below_after;
    for (std::size_t n = 0; n < P.size(); ++n) {
      const double d = (P[n] - P0[n]).norm();
      if (d > 1e-9) ++out.wallNodesMoved;  // (the mid-layer nodes put back on their edge move by round-off)
      if (n % (L + 1) == static_cast<std::size_t>(L)) out.wallSkinMaxMove_m = std::max(out.wallSkinMaxMove_m, d);
    }
  }

  // ---------------------------------------------------------------- materials and parts
  const fe::SolidMaterial bone =
      ribBoneMaterial(o.ribMaterial, o.ribDensity, o.ribYoungs, o.ribFailureStress, -1.0, o.ribFracture);
  const int matBone = mb.addMaterial("thorax_bone", bone);
  // Ribs: the same bone unless a rib-only plastic failure strain is set (then a second card;
  // the sternum keeps `bone`).
  const int matRib = o.ribMaterial == "plasticity" && o.ribPlasticFailureStrain >= 0
                         ? mb.addMaterial("rib_bone", ribBoneMaterial(o.ribMaterial, o.ribDensity, o.ribYoungs,
                                                                      o.ribFailureStress, o.ribPlasticFailureStrain))
                         : matBone;
  const double Ecart = o.cartilageYoungs_Pa > 0 ? o.cartilageYoungs_Pa : o.cartilage == "thesis" ? 400e6 : 40e6;
  const int matCart = mb.addMaterial(
      "costal_cartilage", fe::MaterialCardOf<fe::LinearElastic>{
                              fe::LinearElastic::Params{o.cartilageDensity, Ecart, 0.4}});
  const int matTissue = mb.addMaterial(
      "thoracic_wall", thoracicWallMaterial(o));
  auto beamPart = [&](const std::string& name, int mat, const fe::BeamSection& sec, double erosionFraction = 1.0) {
    fe::Part p;
    p.name = name;
    p.material = mat;
    p.type = fe::ElementType::kBeam2;
    p.erosionFraction = erosionFraction;
    p.section = mb.addBeamSection(sec);
    const int idx = mb.addPart(p);
    out.parts[name] = idx;
    return idx;
  };
  std::array<std::array<int, 2>, 12> ribPart{};
  if (!(o.ribErosionFraction > 0 && o.ribErosionFraction <= 1))
    throw InputError("thorax: ribErosionFraction must be in (0, 1], got " + std::to_string(o.ribErosionFraction));
  for (int r = 0; r < 12; ++r)
    for (int s = 0; s < 2; ++s) {
      ribPart[r][s] = beamPart("rib" + std::to_string(r + 1) + (s == 0 ? "_left" : "_right"),
                               matRib, ribSection(r + 1, o.solidRibSections, 2, 8, o.ribCortex_m, o.ribSectionScale),
                               o.ribErosionFraction);
    }
  // ASSUMED sections: cartilage solid ellipse 10 × 14 mm; sternum 30 × 11 mm (manubrium 36 ×
  // 12 mm), solid (uniform material, thesis 2.3.1).
  const int pCart = beamPart("costal_cartilage", matCart, fe::ellipticSection(0.005, 0.007, 0, 0, 2, 8, "cartilage"));
  const int pMan = beamPart("manubrium", matBone, fe::ellipticSection(0.018, 0.006, 0, 0, 2, 8, "manubrium"));
  const int pBody = beamPart("sternum_body", matBone, fe::ellipticSection(0.015, 0.0055, 0, 0, 2, 8, "sternum"));
  const int pXiph = beamPart("xiphoid", matBone, fe::ellipticSection(0.010, 0.004, 0, 0, 2, 8, "xiphoid"));
  // Compliant sternocostal joints (pairs 2–7): the last cartilage element of each chain gets a
  // near-pin section. Basis: the thesis (2.1) joins pairs 2–7 to the sternum by spherical joints
  // with Schultz et al. 1974 moment–rotation curves, which are not available here; the number
  // used is the order of a synovial rib articulation measured recently — Lebschy et al. 2024
  // (J Biomech 163:111923), costo-vertebral: ±0.1 N·m gave a median range of motion of 13.2°,
  // i.e. 0.2 N·m / 0.23 rad ≈ 0.9 N·m/rad — ASSUMED to hold for the sternocostal joints:
  // k_θ = kSternocostalJointStiffness_Nm_per_rad = 1 N·m/rad. The element's relative end
  // rotation under a uniform moment is θ = M l / (E I), so I = k_θ l / E with E the cartilage
  // modulus and l the mean length of the joint elements (one section for all of them); the
  // torsion constant likewise J_t = k_θ l / G. Section: 8 points on a circle of radius ρ with
  // the cartilage's area A (axial stiffness unchanged): I_y = I_z = A ρ² / 2, so
  // ρ = √(2 I / A). For comparison the thesis cartilage element (E 400 MPa, 10 × 14 mm ellipse,
  // l ≈ 20 mm) has E I / l ≈ 14 N·m/rad.
  int pJoint = -1;
  const int j0cJ = rs.nb + rs.nr;  // distal rib end in the ring (j0c below)
  if (o.sternocostal == "compliant") {
    double lsum = 0;
    for (int r = 1; r < 7; ++r)
      lsum += (ringIn[r * rs.v][j0cJ + rs.nc] - ringIn[r * rs.v][j0cJ + rs.nc - 1]).norm();
    const double l = lsum / 6, kt = kSternocostalJointStiffness_Nm_per_rad;
    const fe::BeamSection cartSec = fe::ellipticSection(0.005, 0.007, 0, 0, 2, 8, "cartilage");
    const double A = cartSec.area;
    const double I = std::min(kt * l / Ecart, std::min(cartSec.Iy, cartSec.Iz));
    const double rho = std::sqrt(2 * I / A);
    const double G = Ecart / (2 * (1 + 0.4));
    std::vector<fe::SectionPoint> pts;
    for (int k = 0; k < 8; ++k) {
      const double th = (k + 0.5) * M_PI / 4;
      pts.push_back({rho * std::cos(th), rho * std::sin(th), A / 8});
    }
    pJoint = beamPart("sternocostal_joint", matCart,
                      fe::genericSection(pts, kt * l / G, "sternocostal_joint"));
  }
  fe::Part wall;
  wall.name = "thoracic_wall";
  wall.material = matTissue;
  // ThoraxOptions::wallElement: one-point + hourglass control (default) or selective-reduced.
  wall.type = o.wallElement == "selective" ? fe::ElementType::kHex8Selective : fe::ElementType::kHex8OnePoint;
  out.parts["thoracic_wall"] = mb.addPart(wall);
  const int pWall = out.parts["thoracic_wall"];

  // ---------------------------------------------------------------- nodes
  std::vector<int> node(static_cast<std::size_t>(R) * N * (L + 1));
  auto nid = [&](int r, int j, int k) -> int& { return node[(static_cast<std::size_t>(r) * N + j) * (L + 1) + k]; };
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k <= L; ++k) {
        const V3& p = P[pid(r, j, k)];
        nid(r, j, k) = mb.addNode(p.x(), p.y(), p.z());
      }
  auto mirrorJ = [&](int j, int side) { return side == 0 ? j : (N - j) % N; };
  for (int side = 0; side < 2; ++side)
    for (const auto& [r, j] : recessFloor[side]) out.recessFloorNodes[side].push_back(nid(r, j, L));

  // ---------------------------------------------------------------- beams
  auto beam = [&](int part, int a, int b, const V3& yAxis) {
    ++out.beamCount;
    return mb.addBeam(part, a, b, {yAxis.x(), yAxis.y(), yAxis.z()});
  };
  auto position = [&](int r, int j) { return ringIn[r][j]; };
  for (int r = 0; r < 12; ++r) {
    const int rr = r * rs.v;
    for (int s = 0; s < 2; ++s) {
      V3 zl = ribPlaneNormal[r];
      if (s == 1) zl.y() = -zl.y();
      std::vector<int> ids;
      std::vector<V3> pos;
      for (int i = 0; i < rs.nh; ++i) {  // neck: beam-only nodes
        V3 p = neck[r][i];
        if (s == 1) p.y() = -p.y();
        ids.push_back(mb.addNode(p.x(), p.y(), p.z()));
        pos.push_back(p);
      }
      for (int j = rs.nb; j <= rs.nb + rs.nr; ++j) {
        if (r < kWallRows) {
          ids.push_back(nid(rr, mirrorJ(j, s), 0));
          pos.push_back(position(rr, mirrorJ(j, s)));
        } else {  // floating rib: own nodes
          V3 p = halfRing[r][j];
          if (s == 1) p.y() = -p.y();
          ids.push_back(mb.addNode(p.x(), p.y(), p.z()));
          pos.push_back(p);
        }
      }
      double len = 0;
      for (std::size_t i = 0; i + 1 < ids.size(); ++i) {
        out.ribElements[r][s].push_back(
            beam(ribPart[r][s], ids[i], ids[i + 1], zl.cross(pos[i + 1] - pos[i])));
        const double le = (pos[i + 1] - pos[i]).norm();
        out.ribElementArcLength[r][s].push_back(len + 0.5 * le);
        len += le;
      }
      out.ribLength[r][s] = len;
      for (double a : out.ribElementArcLength[r][s]) out.ribElementArcFraction[r][s].push_back(a / len);
      out.ribNodes[r][s] = ids;
      out.ribHeadNode[r][s] = ids.front();
    }
  }
  const int j0c = rs.nb + rs.nr;  // distal rib end in the ring
  std::array<std::array<std::vector<int>, 2>, 12> cart;
  std::array<std::array<std::vector<V3>, 2>, 12> cartPos;
  for (int r = 0; r < 12; ++r) {
    const int rr = r * rs.v;
    for (int s = 0; s < 2; ++s) {
      std::vector<int>& c = cart[r][s];
      std::vector<V3>& cp = cartPos[r][s];
      if (r < 7) {  // along the ring to the sternum
        for (int j = j0c; j <= j0c + rs.nc; ++j) {
          c.push_back(nid(rr, mirrorJ(j, s), 0));
          cp.push_back(position(rr, mirrorJ(j, s)));
        }
      } else if (r >= 10) {  // floating: a free tip of 2 × 15 mm along the rib's end tangent
        const std::vector<int>& rn = out.ribNodes[r][s];
        V3 a = halfRing[r][j0c], a0 = halfRing[r][j0c - 1];
        if (s == 1) {
          a.y() = -a.y();
          a0.y() = -a0.y();
        }
        const V3 d = (a - a0).normalized();
        c.push_back(rn.back());
        cp.push_back(a);
        for (int k = 1; k <= 2; ++k) {
          const V3 q = a + 0.015 * k * d;
          c.push_back(mb.addNode(q.x(), q.y(), q.z()));
          cp.push_back(q);
        }
      } else {  // 8–10: to 60 % along the cartilage of the rib above (beam-only nodes between)
        const std::size_t it = static_cast<std::size_t>(std::lround(0.6 * (cart[r - 1][s].size() - 1)));
        const V3 a = position(rr, mirrorJ(j0c, s)), b = cartPos[r - 1][s][it];
        c.push_back(nid(rr, mirrorJ(j0c, s), 0));
        cp.push_back(a);
        for (int i = 1; i < rs.nc; ++i) {
          const V3 q = a + (static_cast<double>(i) / rs.nc) * (b - a);
          c.push_back(mb.addNode(q.x(), q.y(), q.z()));
          cp.push_back(q);
        }
        c.push_back(cart[r - 1][s][it]);
        cp.push_back(b);
      }
      for (std::size_t i = 0; i + 1 < c.size(); ++i) {
        // section y axis along the wall's outward normal (horizontal, at the distal rib end)
        const V3 d = (cp[i + 1] - cp[i]).normalized();
        V3 n = r < kWallRows ? nrm[rr][mirrorJ(j0c, s)] : V3(0, 0, 1);
        if (std::fabs(n.dot(d)) > 0.9) n = V3(0, 0, 1);
        const bool joint = pJoint >= 0 && r >= 1 && r < 7 && i + 2 == c.size();
        const int e = beam(joint ? pJoint : pCart, c[i], c[i + 1], n);
        if (joint) out.sternocostalJointElements[r - 1][s] = e;
      }
      for (int id : c) out.cartilageNodes.push_back(id);
      out.cartilageChains[r][s] = c;
    }
  }
  // Sternum: cross beams from the cartilage attachment to the midline (rows 1–7), midline beams
  // from the jugular notch through rows 1..8 (xiphoid tip).
  for (int r = 0; r < 7; ++r)
    for (int s = 0; s < 2; ++s)
      for (int j = j0c + rs.nc; j < H; ++j)
        beam(r == 0 ? pMan : pBody, nid(r * rs.v, mirrorJ(j, s), 0), nid(r * rs.v, mirrorJ(j + 1, s), 0),
             V3(0, 0, 1));
  {
    const V3 J = an.jugular_notch_G;
    out.jugularNode = mb.addNode(J.x(), 0.0, J.z());
    beam(pMan, out.jugularNode, nid(0, H, 0), V3(0, 1, 0));
    out.sternumNodes.push_back(out.jugularNode);
    for (int r = 0; r < 7 * rs.v; ++r) {
      const int part = r < rs.v ? pMan : (r < 6 * rs.v ? pBody : pXiph);
      beam(part, nid(r, H, 0), nid(r + 1, H, 0), V3(0, 1, 0));
    }
    for (int r = 0; r <= 7 * rs.v; ++r) out.sternumNodes.push_back(nid(r, H, 0));
    for (int r = 0; r < 7; ++r)
      for (int s = 0; s < 2; ++s)
        for (int j = j0c + rs.nc; j < H; ++j) out.sternumNodes.push_back(nid(r * rs.v, mirrorJ(j, s), 0));
  }

  // ---------------------------------------------------------------- hexes
  // Orientation: inner quad (r,j),(r,j+1),(r+1,j+1),(r+1,j) then the outer layer; flipped to
  // (r,j),(r+1,j),(r+1,j+1),(r,j+1) if that gives a negative volume (decided once, on the
  // first hex, and checked on every one).
  auto corners = [&](int r, int j, int k, bool flip, std::array<int, 8>& ids) {
    const int j1 = (j + 1) % N;
    const int q[4][2] = {{r, j}, {r, j1}, {r + 1, j1}, {r + 1, j}};
    const int order[4] = {0, flip ? 3 : 1, 2, flip ? 1 : 3};
    for (int c = 0; c < 4; ++c) {
      ids[c] = nid(q[order[c]][0], q[order[c]][1], k);
      ids[c + 4] = nid(q[order[c]][0], q[order[c]][1], k + 1);
    }
  };
  auto volumeOf = [&](int r, int j, int k, bool flip) {
    const int j1 = (j + 1) % N;
    const int q[4][2] = {{r, j}, {r, j1}, {r + 1, j1}, {r + 1, j}};
    const int order[4] = {0, flip ? 3 : 1, 2, flip ? 1 : 3};
    V3 x[8];
    for (int c = 0; c < 4; ++c) {
      const int rr = q[order[c]][0], jj = q[order[c]][1];
      x[c] = P[pid(rr, jj, k)];
      x[c + 4] = P[pid(rr, jj, k + 1)];
    }
    return hexVolume(x);
  };
  const bool flip = volumeOf(0, 0, 0, false) < 0;
  for (int r = 0; r + 1 < R; ++r)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < L; ++k) {
        const double V = volumeOf(r, j, k, flip);
        if (!(V > 0))
          throw InputError("thorax: inverted wall hex at ring " + std::to_string(r) + ", position " +
                           std::to_string(j) + ", layer " + std::to_string(k));
        std::array<int, 8> ids{};
        corners(r, j, k, flip, ids);
        mb.addElement(pWall, std::vector<int>(ids.begin(), ids.end()));
        out.tissueMass += V * (o.tissueMaterial ? fe::densityOf(*o.tissueMaterial) : o.tissueDensity);
        ++out.hexCount;
      }

  // ---------------------------------------------------------------- surfaces and node sets
  for (int r = 0; r + 1 < R; ++r)
    for (int j = 0; j < N; ++j) {
      const int j1 = (j + 1) % N;
      // (r,j),(r+1,j),(r+1,j1),(r,j1) has normal t_r × t_j… pick the order whose normal points
      // along the outward normal nrm.
      std::array<int, 4> qo{nid(r, j, L), nid(r, j1, L), nid(r + 1, j1, L), nid(r + 1, j, L)};
      const V3 a = ringIn[r][j], b = ringIn[r][j1], c = ringIn[r + 1][j1];
      const bool outward = (b - a).cross(c - a).dot(nrm[r][j]) > 0;
      if (!outward) std::swap(qo[1], qo[3]);
      out.skinQuads.push_back(qo);
      std::array<int, 4> qi{nid(r, j, 0), nid(r, j1, 0), nid(r + 1, j1, 0), nid(r + 1, j, 0)};
      if (outward) std::swap(qi[1], qi[3]);  // inner faces: normal into the cavity
      out.innerQuads.push_back(qi);
    }
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j) {
      out.skinNodes.push_back(nid(r, j, L));
      out.innerNodes.push_back(nid(r, j, 0));
      // the bridge proper: not the rib-angle nodes (j = nb, N − nb), which belong to the ribs
      if (j < rs.nb || j > N - rs.nb) out.posteriorNodes.push_back(nid(r, j, 0));
    }
  auto band = [&](int r) {
    std::vector<int> b;
    for (int j = 0; j < N; ++j) b.push_back(nid(r, j, L));
    return b;
  };
  out.chestBandRib4 = band(3 * rs.v);
  out.chestBandXiphoid = band(7 * rs.v);  // row 8's anterior midline is the xiphoid tip
  out.chestBandRib10 = band(9 * rs.v);
  auto lateral = [&](int r, int s) {
    int best = out.ribNodes[r][s].front();
    double by = -1;
    for (std::size_t i = 0; i < out.ribNodes[r][s].size(); ++i) {
      // positions: neck nodes first (not in the ring), then ring nodes
      const int idx = static_cast<int>(i) - rs.nh;
      const V3 p = idx < 0 ? neck[r][static_cast<std::size_t>(i)] : position(r * rs.v, rs.nb + idx);
      if (std::fabs(p.y()) > by) {
        by = std::fabs(p.y());
        best = out.ribNodes[r][s][i];
      }
    }
    return best;
  };
  for (int s = 0; s < 2; ++s) {
    out.accelerometerRib4[s] = lateral(3, s);
    out.accelerometerRib8[s] = lateral(7, s);
  }
  // Measured skin section (the calibration target).
  std::vector<double> Xout;
  std::vector<std::array<int, 4>> qout;
  for (int r = 0; r < R; ++r)
    for (int j = 0; j < N; ++j) {
      const V3& p = P[pid(r, j, L)];
      for (int d = 0; d < 3; ++d) Xout.push_back(p[d]);
    }
  const auto eo = sectionExtent(Xout, qin, z0);
  out.chestDepth = eo[1] - eo[0];
  out.chestWidth = eo[3] - eo[2];
  return out;
}

}  // namespace costa::models
