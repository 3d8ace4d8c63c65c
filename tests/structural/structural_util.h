// Shared helpers of the structural-element tests: materials, beam lines, zero-crossing periods.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "deformable/elements/beam2_bs.h"
#include "deformable/mesh.h"
#include "deformable/solver.h"

namespace costa::fe::test {

inline SolidMaterial elasticCard(double rho, double E, double nu) {
  return MaterialCardOf<LinearElastic>{LinearElastic::Params{rho, E, nu}};
}

/// A straight line of n beams from `a` to `b` in part `part`; returns the node indices.
inline std::vector<int> addBeamLine(MeshBuilder& mb, int part, std::array<double, 3> a,
                                    std::array<double, 3> b, int n,
                                    std::array<double, 3> yAxis = {0, 1, 0}) {
  std::vector<int> nodes;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    nodes.push_back(mb.addNode(a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]),
                               a[2] + s * (b[2] - a[2])));
  }
  for (int i = 0; i < n; ++i) mb.addBeam(part, nodes[i], nodes[i + 1], yAxis);
  return nodes;
}

/// One step of duration dt of one beam element from (0,0,0) to (L,0,0) (section y axis =
/// global y) in its straight state, with nodal velocities v (6) and angular velocities w (6):
/// the kernel's element result, and its nodal forces f (6) and moments m (6) added to f, m.
/// `h` holds the 2 × (section points) histories before the step (updated).
template <class M>
ElementResult beamStepFromStraight(const typename M::Params& p, std::vector<typename M::History>& h,
                                   const BeamSection& sec, double L, const double* v, const double* w,
                                   double dt, double* f, double* m, bool& allFailed) {
  std::vector<double> X = {0, 0, 0, L, 0, 0}, x(6), vv(v, v + 6);
  for (int i = 0; i < 6; ++i) x[i] = X[i] + dt * v[i];
  std::vector<Voigt6> s(2 * sec.size(), Voigt6{});
  double frame[3] = {0, 1, 0};
  const int nodes[2] = {0, 1};
  SolidStepInputs in{};
  in.X = X.data();
  in.x = x.data();
  in.v = vv.data();
  in.dt = dt;
  return beam2::force<M>(p, h.data(), s.data(), frame, nodes, L, sec, in, w, f, m, allFailed);
}

/// Sets node n's angular velocity ω [rad/s] after initialState and books its rotational kinetic
/// energy ½ J |ω|² into the initial energy.
inline void setSpin(const Mesh& mesh, State& s, int n, std::array<double, 3> w) {
  for (int d = 0; d < 3; ++d) {
    const double old = s.w[3 * n + d];
    s.w[3 * n + d] = w[d];
    const double dE = 0.5 * mesh.rotaryInertia[n] * (w[d] * w[d] - old * old);
    s.energy.kinetic += dE;
    s.energy.initial += dE;
  }
}

/// Period [s] from the zero crossings (linear interpolation) of a sampled signal y(t).
inline double periodFromCrossings(const std::vector<double>& t, const std::vector<double>& y,
                                  int* crossings = nullptr) {
  std::vector<double> tc;
  for (std::size_t i = 1; i < y.size(); ++i)
    if ((y[i - 1] < 0) != (y[i] < 0) && y[i] != y[i - 1])
      tc.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
  if (crossings) *crossings = static_cast<int>(tc.size());
  if (tc.size() < 2) return 0.0;
  return 2.0 * (tc.back() - tc.front()) / static_cast<double>(tc.size() - 1);
}

}  // namespace costa::fe::test
