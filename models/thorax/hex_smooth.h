// costa/models/thorax/hex_smooth.h — an optimisation-based smoother for hex meshes: nodes moved
// one at a time to raise the worst quality of the hexes around them (a local max–min pattern
// search), each move checked by a caller's predicate (what keeps a node inside its organ).
//
// Quality of a hex, normalised against the limits of models/body/mesh_quality.h, from the one
// hex measure both use (deformable/element_shape.h hexShape; the organs need not link the body
// library):
//   q = min( J_s / J_min, AR_max / AR, α_min / α_lim,lo, (180° − α_max) / (180° − α_lim,hi) )
// with J_s the least corner scaled Jacobian e₁·(e₂×e₃)/(|e₁||e₂||e₃|), AR the longest over the
// shortest edge, α the face corner angles [deg]. q ≥ 1: within every limit; q ≤ 0: a corner
// inverted or degenerate (J_s ≤ 0, the J_s term is then returned as is).
//
// The pattern search (a numerical method, not a published one): for every node of a hex with
// q < target, try p + s·d for the directions d (the 8 in-plane ±x, ±y and diagonals, or the 26
// of the unit cube), s from s₀ = step_fraction × the node's shortest edge, halved after a
// sweep without a gain, down to min_step_m; a move is taken when it raises
// min(target, min over the node's hexes of q) — or, that unchanged, the sum of min(target, q)
// over them — and the predicate accepts it. No move lowers the worst quality of any hex below
// min(its own before, target), so the mesh's worst q never falls; once every hex is at target
// nothing moves (the smoother leaves good regions as they are).
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "models/body/mesh_quality.h"

namespace costa::models {

/// The limits are models/body's mesh-quality limits (mesh_quality.h, QualityLimits).
using HexQualityLimits = QualityLimits;

/// Normalised quality q of a hex (LS-DYNA node order, positive volume), see the file comment.
double hexQualityScore(const std::array<Eigen::Vector3d, 8>& p, const HexQualityLimits& limits = {});

struct HexSmoothOptions {
  HexQualityLimits limits;
  double target = 1.1;          ///< stop raising a hex past this q (a margin inside the limits)
  int max_sweeps = 60;
  double step_fraction = 0.25;  ///< first step as a fraction of the node's shortest edge
  double min_step_m = 1e-4;
  bool keep_z = true;           ///< move nodes only in their z plane (the organs' level meshes)
};

struct HexSmoothReport {
  double min_q_before = 0, min_q_after = 0;
  int below_before = 0, below_after = 0;  ///< hexes with q < 1 (outside a limit)
  int moves = 0, sweeps = 0;
};

/// Moves the nodes x (in place) of the hexes `hexes` (indices into x, 8 per hex). `accept(n,
/// candidate, x)` says whether node n may move to `candidate` (x: the current positions, node n
/// still at its old place); it may also replace the candidate by a corrected one (e.g. projected
/// back onto a surface) and return true. Hexes of negative volume are re-ordered for the measure
/// only (the caller's order is not changed).
HexSmoothReport smoothHexes(std::vector<Eigen::Vector3d>& x, const std::vector<std::array<int, 8>>& hexes,
                            const std::function<bool(int, Eigen::Vector3d&, const std::vector<Eigen::Vector3d>&)>& accept,
                            const HexSmoothOptions& options = {});

}  // namespace costa::models
