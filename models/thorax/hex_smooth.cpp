// costa/models/thorax/hex_smooth.cpp — see hex_smooth.h.
#include "models/thorax/hex_smooth.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "deformable/element_shape.h"

namespace costa::models {

namespace {
using V3 = Eigen::Vector3d;
constexpr double kRadToDeg = 57.29577951308232;
}  // namespace

double hexQualityScore(const std::array<V3, 8>& p, const HexQualityLimits& lim) {
  // The measures of deformable/element_shape.h (the ones models/body/mesh_quality reports).
  const fe::HexShape s = fe::hexShape(p);
  const double j = s.min_scaled_jacobian;
  if (!(j > 0)) return j;  // inverted or degenerate: below every valid element
  const double lmin = s.min_edge_m, lmax = s.max_edge_m;
  // [rad] → [deg] (monotone: the least / largest angle gives the least / largest in degrees)
  const double amin = std::min(180.0, s.min_angle_rad * kRadToDeg), amax = std::max(0.0, s.max_angle_rad * kRadToDeg);
  double q = j / lim.min_scaled_jacobian;
  q = std::min(q, lmin > 0 ? lim.max_aspect_ratio * lmin / lmax : 0.0);
  q = std::min(q, amin / lim.min_angle_deg);
  q = std::min(q, (180.0 - amax) / (180.0 - lim.max_angle_deg));
  return q;
}

HexSmoothReport smoothHexes(std::vector<V3>& x, const std::vector<std::array<int, 8>>& hexes_in,
                            const std::function<bool(int, V3&, const std::vector<V3>&)>& accept,
                            const HexSmoothOptions& o) {
  // Orient every hex positively (the measure's corner order needs it).
  std::vector<std::array<int, 8>> hexes = hexes_in;
  auto corners = [&](const std::array<int, 8>& h) {
    std::array<V3, 8> p;
    for (int k = 0; k < 8; ++k) p[k] = x[h[k]];
    return p;
  };
  for (auto& h : hexes) {
    const std::array<V3, 8> p = corners(h);
    // signed volume ∝ (diagonal 0→6) · ((1−0)+(2−3)) × ((3−0)+(2−1)) roughly; the sign of the
    // mean corner triple product is enough here.
    double s = 0;
    for (int i = 0; i < 4; ++i) s += (p[(i + 1) % 4] - p[i]).dot((p[(i + 3) % 4] - p[i]).cross(p[i + 4] - p[i]));
    if (s < 0) {
      std::swap(h[1], h[3]);
      std::swap(h[5], h[7]);
    }
  }
  const int n_nodes = static_cast<int>(x.size());
  std::vector<std::vector<int>> node_hexes(n_nodes);
  for (int e = 0; e < static_cast<int>(hexes.size()); ++e)
    for (int k = 0; k < 8; ++k) node_hexes[hexes[e][k]].push_back(e);
  std::vector<double> q(hexes.size());
  for (std::size_t e = 0; e < hexes.size(); ++e) q[e] = hexQualityScore(corners(hexes[e]), o.limits);

  HexSmoothReport r;
  r.min_q_before = q.empty() ? 1 : *std::min_element(q.begin(), q.end());
  r.below_before = static_cast<int>(std::count_if(q.begin(), q.end(), [](double v) { return v < 1; }));

  std::vector<V3> dirs;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (o.keep_z && dz != 0) continue;
        dirs.push_back(V3(dx, dy, dz).normalized());
      }
  // Per-node step: step_fraction × the shortest edge at the node at the start.
  std::vector<double> step(n_nodes, 0.0);
  for (int n = 0; n < n_nodes; ++n) {
    double lmin = 1e300;
    for (int e : node_hexes[n])
      for (const auto& ed : fe::kHexEdges) {
        const int a = hexes[e][ed[0]], b = hexes[e][ed[1]];
        if (a == n || b == n) lmin = std::min(lmin, (x[a] - x[b]).norm());
      }
    step[n] = node_hexes[n].empty() ? 0.0 : o.step_fraction * lmin;
  }
  auto score = [&](int n, double& worst, double& sum) {
    worst = 1e300;
    sum = 0;
    for (int e : node_hexes[n]) {
      const double v = std::min(o.target, hexQualityScore(corners(hexes[e]), o.limits));
      worst = std::min(worst, v);
      sum += v;
    }
  };
  for (int sweep = 0; sweep < o.max_sweeps; ++sweep) {
    bool any_below = false, any_step = false;
    for (int n = 0; n < n_nodes; ++n) {
      if (node_hexes[n].empty() || step[n] < o.min_step_m) continue;
      bool below = false;
      for (int e : node_hexes[n]) below = below || q[e] < o.target;
      if (!below) continue;
      any_below = true;
      any_step = true;
      double w0, s0;
      score(n, w0, s0);
      const V3 p0 = x[n];
      V3 best = p0;
      double bw = w0, bs = s0;
      for (const V3& d : dirs) {
        V3 c = p0 + step[n] * d;
        if (!accept(n, c, x)) continue;
        x[n] = c;
        double w, s;
        score(n, w, s);
        x[n] = p0;
        if (w > bw + 1e-12 || (w >= bw - 1e-12 && s > bs + 1e-12)) {
          best = c;
          bw = w;
          bs = s;
        }
      }
      if (best != p0) {
        x[n] = best;
        for (int e : node_hexes[n]) q[e] = hexQualityScore(corners(hexes[e]), o.limits);
        ++r.moves;
      } else {
        step[n] *= 0.5;  // no gain at this step: refine
      }
    }
    r.sweeps = sweep + 1;
    if (!any_below || !any_step) break;
  }
  r.min_q_after = q.empty() ? 1 : *std::min_element(q.begin(), q.end());
  r.below_after = static_cast<int>(std::count_if(q.begin(), q.end(), [](double v) { return v < 1; }));
  return r;
}

}  // namespace costa::models
