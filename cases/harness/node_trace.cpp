// costa/cases/harness/node_trace.cpp — see node_trace.h.
#include "cases/harness/node_trace.h"

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "deformable/mesh.h"
#include "deformable/state.h"
#include "src/core/error.h"

namespace costa::cases {

void readNodeTraceKeys(Settings& s, NodeTraceKeys& k) {
  k.parts = s.text("trace_parts", k.parts);
  k.near_part = s.text("trace_near_part", k.near_part);
  k.near_m = s.number("trace_near_m", k.near_m);
  k.from_s = s.number("trace_from_s", k.from_s);
  k.to_s = s.number("trace_to_s", k.to_s);
  auto text = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (!(k.near_m > 0) || !std::isfinite(k.near_m))
    throw InputError("--set trace_near_m: expected a distance > 0 m, got " + text(k.near_m));
  if (!(k.from_s >= 0) || !std::isfinite(k.from_s))
    throw InputError("--set trace_from_s: expected a time >= 0 s, got " + text(k.from_s));
  if (!(k.to_s >= k.from_s) || !std::isfinite(k.to_s))
    throw InputError("--set trace_to_s: expected a time >= trace_from_s (" + text(k.from_s) + " s), got " +
                     text(k.to_s));
  if (!k.near_part.empty() && k.parts.empty())
    throw InputError("--set trace_near_part: needs trace_parts (the parts whose nodes it is measured from)");
}

NodeTrace::NodeTrace(const NodeTraceKeys& keys, const fe::Mesh& mesh, const std::vector<double>& X0,
                     const std::string& out_dir)
    : keys_(keys) {
  if (!keys.on()) return;
  std::set<std::string> known;
  std::string list;
  for (const auto& p : mesh.parts) {
    known.insert(p.name);
    list += (list.empty() ? "" : ", ") + p.name;
  }
  std::set<std::string> names;
  std::stringstream ss(keys.parts);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    if (!known.count(item)) throw InputError("--set trace_parts: no FE part `" + item + "` (parts: " + list + ")");
    names.insert(item);
  }
  if (!keys.near_part.empty() && !known.count(keys.near_part))
    throw InputError("--set trace_near_part: no FE part `" + keys.near_part + "` (parts: " + list + ")");
  // Every node of the named parts, then the near part's nodes within R of one of them at t = 0.
  std::vector<int> owner(mesh.X.size() / 3, -1);
  std::set<int> traced;
  for (const auto& blk : mesh.blocks) {
    for (int a : blk.conn) owner[static_cast<std::size_t>(a)] = blk.part;
    if (names.count(mesh.parts[static_cast<std::size_t>(blk.part)].name)) traced.insert(blk.conn.begin(), blk.conn.end());
  }
  if (traced.empty()) throw InputError("--set trace_parts: no nodes in `" + keys.parts + "`");
  const std::vector<int> core(traced.begin(), traced.end());
  for (const auto& blk : mesh.blocks) {
    if (mesh.parts[static_cast<std::size_t>(blk.part)].name != keys.near_part) continue;
    for (int a : blk.conn)
      for (int b : core) {
        double r2 = 0;
        for (int q = 0; q < 3; ++q) r2 += std::pow(X0[3 * a + q] - X0[3 * b + q], 2);
        if (r2 < keys.near_m * keys.near_m) {
          traced.insert(a);
          break;
        }
      }
  }
  nodes_.assign(traced.begin(), traced.end());
  const std::string mesh_file = out_dir + "/trace_mesh.csv";
  std::ofstream mesh_out(mesh_file);
  if (!mesh_out) throw InputError("--set trace_parts: cannot write " + mesh_file);
  mesh_out << std::setprecision(9);
  for (int a : nodes_)
    mesh_out << "node," << a << "," << (owner[a] >= 0 ? mesh.parts[owner[a]].name : "") << "," << X0[3 * a] << ","
             << X0[3 * a + 1] << "," << X0[3 * a + 2] << "," << mesh.mass[a] << "\n";
  names.insert(keys.near_part);
  for (const auto& blk : mesh.blocks) {
    const std::string& pn = mesh.parts[static_cast<std::size_t>(blk.part)].name;
    if (!names.count(pn) || (blk.nodesPerElement != 8 && blk.nodesPerElement != 4)) continue;
    for (int e = 0; e < blk.size(); ++e) {
      mesh_out << "elem," << pn << "," << e;
      for (int j = 0; j < blk.nodesPerElement; ++j) mesh_out << "," << blk.conn[static_cast<std::size_t>(blk.nodesPerElement * e + j)];
      mesh_out << "\n";
    }
  }
  const std::string trace_file = out_dir + "/trace.csv";
  out_.open(trace_file);
  if (!out_) throw InputError("--set trace_parts: cannot write " + trace_file);
  out_ << std::setprecision(10) << "t_s,step,node,x,y,z,vx,vy,vz,fx,fy,fz\n";
}

void NodeTrace::sample(double t, long step, const fe::State& s) {
  if (nodes_.empty() || !(t >= keys_.from_s && t <= keys_.to_s)) return;
  for (int a : nodes_) {
    out_ << t << "," << step << "," << a;
    for (const std::vector<double>* v : {&s.x, &s.v, &s.fExt})
      for (int q = 0; q < 3; ++q) out_ << "," << (*v)[static_cast<std::size_t>(3 * a + q)];
    out_ << "\n";
  }
  rows_ += static_cast<long>(nodes_.size());
}

Json NodeTrace::summary() const {
  return {{"trace_parts", keys_.parts},
          {"trace_near_part", keys_.near_part},
          {"trace_near_m", keys_.near_m},
          {"trace_from_s", keys_.from_s},
          {"trace_to_s", keys_.to_s},
          {"nodes", nodes_.size()},
          {"rows", rows_},
          {"files", "trace.csv, trace_mesh.csv"},
          {"definition", "cases/harness/node_trace.h: every FE step with trace_from_s <= t <= trace_to_s, x, v and "
                         "fExt (of the step before) of each traced node"}};
}

}  // namespace costa::cases
