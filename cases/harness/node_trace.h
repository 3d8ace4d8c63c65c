// costa/cases/harness/node_trace.h — the diagnostic node trace of a hybrid case (off by default):
// every FE step in a time window, the position, velocity and external force of the nodes of some
// FE parts, and their mesh at t = 0, to recompute a contact (or any nodal event) offline. Used for
// the scapula–wall stop (couplings/README.md "Outside the element"). Read-only on the FE state:
// the physics is untouched.
//
// Keys (--set KEY=VALUE / --config; the pendulum, sled and ballistic hybrid cases alike, read with
// the HybridBodyKeys, cases/harness/body_keys.h):
//   trace_parts=P1,P2,...  FE part names whose every node is traced (empty, the default: off)
//   trace_near_part=Q      also the nodes of part Q within trace_near_m of a node of P1, P2, ...
//                          at t = 0 (empty: none)
//   trace_near_m=R         that distance [m], > 0 (default 0.05)
//   trace_from_s=T0, trace_to_s=T1   the window [s], 0 <= T0 <= T1 (default 0, 0: the first step)
// Files in the run's output folder:
//   trace.csv       t_s,step,node,x,y,z,vx,vy,vz,fx,fy,fz — one row per traced node (ascending)
//                   per FE step with T0 <= t <= T1, taken before the step (fe::State x [m], v [m/s]
//                   and fExt [N] of the step before: contact forces included); 10 digits.
//   trace_mesh.csv  `node,<index>,<part>,<X>,<Y>,<Z>,<mass kg>` per traced node (positions at
//                   t = 0 [m]), then `elem,<part>,<block-local element>,<nodes...>` for every hex
//                   or 4-node element of the parts P1, P2, ... and Q; 9 digits.
// Cost: one pass over the near part's nodes × the traced nodes at construction; per step in the
// window one row per node (~100 MB per 8 ms for 124 nodes at the coarse step).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "cases/harness/options.h"
#include "src/core/json_file.h"

namespace costa::fe {
struct Mesh;
struct State;
}  // namespace costa::fe

namespace costa::cases {

struct NodeTraceKeys {
  std::string parts;       ///< trace_parts: comma list of FE part names (empty: no trace)
  std::string near_part;   ///< trace_near_part (empty: none)
  double near_m = 0.05;    ///< trace_near_m [m]
  double from_s = 0;       ///< trace_from_s [s]
  double to_s = 0;         ///< trace_to_s [s]
  bool on() const { return !parts.empty(); }
};

/// Reads the trace_* keys from `s` into `keys` (absent: the value already there). InputError
/// naming the key for trace_near_m not > 0 (or not finite), trace_from_s < 0 or not finite,
/// trace_to_s < trace_from_s or not finite, or trace_near_part without trace_parts.
void readNodeTraceKeys(Settings& s, NodeTraceKeys& keys);

class NodeTrace {
public:
  /// Off (no files, sample() does nothing) when keys.parts is empty. Otherwise picks the nodes
  /// from `mesh` (parts, connectivity, masses) and `X0` (positions at t = 0, 3 per node), writes
  /// `out_dir`/trace_mesh.csv and opens `out_dir`/trace.csv with its header. InputError naming
  /// the key for a name of trace_parts or trace_near_part that is no FE part of the mesh (the
  /// message lists the parts), or for files that cannot be written.
  NodeTrace(const NodeTraceKeys& keys, const fe::Mesh& mesh, const std::vector<double>& X0,
            const std::string& out_dir);

  bool on() const { return !nodes_.empty(); }
  /// Writes the rows of step `step` at time t [s] (before the step) when T0 <= t <= T1.
  void sample(double t, long step, const fe::State& s);
  /// The traced nodes, ascending.
  const std::vector<int>& nodes() const { return nodes_; }
  /// summary.json "node_trace" block: the keys, the node count, the rows written, the files.
  Json summary() const;

private:
  NodeTraceKeys keys_;
  std::vector<int> nodes_;
  std::ofstream out_;
  long rows_ = 0;
};

}  // namespace costa::cases
