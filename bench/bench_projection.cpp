// bench/bench_projection.cpp — cost of the closest-point projection of a point on a bilinear
// master face, projectOnSegment (couplings/surface_contact.h, PROJECTION: projected Newton with
// backtracking, up to 30 iterations, converged when the projected gradient vanishes), against the
// 8-step clamped Newton it replaced on 2026-12-14 (tests/couplings/old_projection.h).
//
// Faces (argument 0 of BM_Projection):
//   0 flat      a 10 mm square face in z = 0, the point 2 mm above an interior point (the common
//               case: a slave node over a flat-ish master face)
//   1 flat-off  the same face, the point 3 mm beyond its edge (the closest point on the box bound)
//   2 twisted   the traced twisted thoracic-wall face 69 (hex 22) and node 743 at 77.129 ms of the
//               hybrid kroell run (tests/couplings/test_projection_convergence.cpp, step 73951): the
//               point 34 mm from the face, the closest point on the bound η = 1 + 1e-3
// Argument 1: 0 today's projectOnSegment, 1 the old 8-step Newton. Counter newton_iterations: the
// projected-Newton steps of projectOnSegment for that face (SegmentProjection::iterations; the
// old one always runs up to 8). Time per iteration = ns per projection (CPU time).
// Measured 2026-12-15 (2 cores, load average 4.8–5.5: the lead's long run and two engineers;
// --benchmark_repetitions=5, median CPU time per projection; wall time was ~2× CPU under the load):
//   face       projectOnSegment (iterations)   old 8-step Newton
//   flat           94.5 ns (1)                     51.2 ns (stops early: |Δ| < 1e-13)
//   flat-off       92.9 ns (1)                    199 ns   (all 8: its step to the minimum outside the box is clamped back each time)
//   twisted       129 ns   (2)                    203 ns   (8 steps, not converged: 8.8 / −22.9 mm)
// No body-sized NodeToSegmentPass benchmark exists yet; the coarse body step (bench_body_step.cpp)
// reports the contact stage as contact_us.
// Run: build/bin/costa-bench --benchmark_filter=Projection --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <array>

#include "couplings/surface_contact.h"
#include "tests/couplings/old_projection.h"

namespace {

using namespace costa;
using couplings::Vec3;

struct FacePoint {
  std::array<Vec3, 4> x;
  Vec3 p;
};

FacePoint facePoint(int which) {
  const std::array<Vec3, 4> flat = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0.01, 0.01, 0), Vec3(0, 0.01, 0)};
  if (which == 0) return {flat, Vec3(0.003, 0.006, 0.002)};
  if (which == 1) return {flat, Vec3(0.013, 0.006, 0.002)};
  // test_projection_convergence.cpp kSteps[4] (step 73951): nodes 44, 46, 47, 45 and node 743 [m].
  return {{Vec3(-0.217802949, -0.06209757506, 1.371088026), Vec3(-0.2235014339, -0.05656779311, 1.377376512),
           Vec3(-0.2247379343, -0.06771618778, 1.37673485), Vec3(-0.2001655695, -0.11246791, 1.370297677)},
          Vec3(-0.247108975, -0.09693383371, 1.381386691)};
}

void BM_Projection(benchmark::State& state) {
  FacePoint f = facePoint(static_cast<int>(state.range(0)));
  const bool old = state.range(1) == 1;
  double sink = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.p);
    benchmark::DoNotOptimize(f.x);
    if (old) {
      double xi = 0, eta = 0;
      couplings::old_projection::project(f.x, f.p, &xi, &eta);
      sink += xi + eta;
    } else {
      const couplings::SegmentProjection pr = couplings::projectOnSegment(f.x, f.p);
      sink += pr.xi + pr.eta;
    }
    benchmark::DoNotOptimize(sink);
  }
  const couplings::SegmentProjection pr = couplings::projectOnSegment(f.x, f.p);
  state.counters["newton_iterations"] = pr.iterations;
  state.counters["converged"] = pr.converged ? 1 : 0;
}
BENCHMARK(BM_Projection)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kNanosecond);

}  // namespace
