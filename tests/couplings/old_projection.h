// tests/couplings/old_projection.h — the closest-point projection on a bilinear face as it was
// until 2026-12-14 (8 clamped Newton steps from the centre, no convergence check), kept to show
// its state after 8 iterations (test_projection_convergence.cpp) and to time it against today's
// projectOnSegment (bench/bench_projection.cpp). Not used by the model.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "couplings/primitives.h"

namespace costa::couplings::old_projection {

/// ξ, η after at most 8 Newton steps on the orthogonality conditions (x(ξ,η) − p)·x_ξ = 0,
/// (x(ξ,η) − p)·x_η = 0 (exact Jacobian with the x_ξη term), each clamped to [−L, L]²,
/// L = 1 + 1e-3; stops early when |Δξ| + |Δη| < 1e-13 or the Jacobian is singular.
inline void project(const std::array<Vec3, 4>& x, const Vec3& p, double* xiOut, double* etaOut) {
  constexpr double kXi[4] = {-1, 1, 1, -1}, kEta[4] = {-1, -1, 1, 1};
  constexpr double kL = 1.0 + 1e-3;
  double xi = 0, eta = 0;
  for (int it = 0; it < 8; ++it) {
    Vec3 xs = Vec3::Zero(), xe = Vec3::Zero(), xse = Vec3::Zero(), pt = Vec3::Zero();
    for (int a = 0; a < 4; ++a) {
      pt += 0.25 * (1 + xi * kXi[a]) * (1 + eta * kEta[a]) * x[a];
      xs += 0.25 * kXi[a] * (1 + eta * kEta[a]) * x[a];
      xe += 0.25 * kEta[a] * (1 + xi * kXi[a]) * x[a];
      xse += 0.25 * kXi[a] * kEta[a] * x[a];
    }
    const Vec3 d = pt - p;
    const double f1 = d.dot(xs), f2 = d.dot(xe);
    const double j11 = xs.dot(xs), j22 = xe.dot(xe), j12 = xs.dot(xe) + d.dot(xse);
    const double det = j11 * j22 - j12 * j12;
    if (!(std::fabs(det) > 0)) break;
    const double dxi = -(j22 * f1 - j12 * f2) / det, deta = -(-j12 * f1 + j11 * f2) / det;
    xi = std::clamp(xi + dxi, -kL, kL);
    eta = std::clamp(eta + deta, -kL, kL);
    if (std::fabs(dxi) + std::fabs(deta) < 1e-13) break;
  }
  *xiOut = xi;
  *etaOut = eta;
}

}  // namespace costa::couplings::old_projection
