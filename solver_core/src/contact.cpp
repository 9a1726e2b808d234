// Contact stage: load and validate the interfaces, run detection and resolution each cycle,
// record resultant forces, energies and penetration. Formulation: see contact.hpp.
#include "pedcert/contact.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <map>
#include <cmath>
#include <limits>

#include "pedcert/state.hpp"

namespace pedcert {

std::vector<std::string> decode_names(const FieldMap& f, const std::string& field, int64_t rows) {
  std::vector<std::string> out;
  if (rows == 0) return out;
  auto codes = take_i64(f, field, {rows, -1});
  const int64_t len = int64_t(codes.size()) / rows;
  for (int64_t r = 0; r < rows; ++r) {
    std::string s;
    for (int64_t c = 0; c < len; ++c) {
      const int64_t ch = codes[r * len + c];
      if (ch == 0) break;
      if (ch < 33 || ch > 126) throw InputError("model field '" + field + "' row " + std::to_string(r) + " holds a non-printable character");
      s.push_back(char(ch));
    }
    if (s.empty()) throw InputError("model field '" + field + "' row " + std::to_string(r) + " is an empty name");
    out.push_back(s);
  }
  return out;
}

static void check_ptr(const std::vector<int64_t>& ptr, const std::string& name) {
  if (ptr.empty() || ptr.front() != 0) throw InputError("model field '" + name + "' must start at 0");
  for (size_t i = 1; i < ptr.size(); ++i)
    if (ptr[i] < ptr[i - 1]) throw InputError("model field '" + name + "' must not decrease");
}

// Sorted unique nodes of a segment list.
static void side_nodes(const ContactModel& c, const std::vector<int64_t>& ptr, const std::vector<int64_t>& seg,
                       std::vector<int64_t>& nptr, std::vector<int64_t>& nodes) {
  nptr.assign(1, 0);
  for (int64_t i = 0; i < c.nif; ++i) {
    std::vector<int64_t> tmp;
    for (int64_t j = ptr[i]; j < ptr[i + 1]; ++j)
      for (int k = 0; k < 4; ++k) tmp.push_back(c.seg_node[4 * seg[j] + k]);
    std::sort(tmp.begin(), tmp.end());
    tmp.erase(std::unique(tmp.begin(), tmp.end()), tmp.end());
    nodes.insert(nodes.end(), tmp.begin(), tmp.end());
    nptr.push_back(int64_t(nodes.size()));
  }
}

void contact_load(const FieldMap& f, Model& m) {
  ContactModel& c = m.contact;
  c.nseg = field_rows(f, "contact_segment_node");
  c.nif = field_rows(f, "contact_interface_param");
  if (c.nif == 0) {  // segments without an interface would be silently inert: reject
    for (const auto& kv : f)
      if (kv.first.rfind("contact_", 0) == 0)
        throw InputError("model field '" + kv.first + "' given without 'contact_interface_param'");
    return;
  }
  const int64_t n = m.node.n;
  c.seg_node = take_i64(f, "contact_segment_node", {c.nseg, 4});
  check_index(c.seg_node, n, "contact_segment_node");
  for (int64_t s = 0; s < c.nseg; ++s) {
    const int64_t* q = &c.seg_node[4 * s];
    if (q[0] == q[1] || q[0] == q[2] || q[1] == q[2] || (q[3] != q[2] && (q[3] == q[0] || q[3] == q[1])))
      throw InputError("model field 'contact_segment_node': segment " + std::to_string(s) +
                       " repeats a node (a triangle repeats its third node as the fourth)");
  }
  // Thickness < 0 (or the field absent): the thickness of the shell element with the same
  // nodes (shell stage, loaded before contact), or 0 (a solid face) when there is none.
  c.seg_thick = take_f64(f, "contact_segment_thickness", {c.nseg}, false);
  if (c.seg_thick.empty()) c.seg_thick.assign(c.nseg, -1.0);
  {
    std::map<std::array<int64_t, 4>, double> shell_t;
    auto key = [](const int64_t* q) {
      std::array<int64_t, 4> k = {q[0], q[1], q[2], q[3]};
      std::sort(k.begin(), k.end());
      return k;
    };
    bool need = false;
    for (double t : c.seg_thick) need = need || t < 0.0;
    if (need)
      for (int64_t e = 0; e < m.shell.n; ++e) shell_t.emplace(key(&m.shell.elem_node[4 * e]), m.shell.elem_thickness[e]);
    for (int64_t s = 0; s < c.nseg; ++s) {
      if (!std::isfinite(c.seg_thick[s])) throw InputError("model field 'contact_segment_thickness': segment " + std::to_string(s) + " is not finite");
      if (c.seg_thick[s] < 0.0) {
        auto it = shell_t.find(key(&c.seg_node[4 * s]));
        c.seg_thick[s] = it == shell_t.end() ? 0.0 : it->second;
      }
    }
  }
  c.seg_part = take_i64(f, "contact_segment_part", {c.nseg}, false);
  if (c.seg_part.empty()) c.seg_part.assign(c.nseg, -1);
  c.seg_k = take_f64(f, "contact_segment_k", {c.nseg}, false);

  c.if_param = take_f64(f, "contact_interface_param", {c.nif, kContactParams});
  c.if_name = decode_names(f, "contact_interface_name", c.nif);
  for (int64_t i = 0; i < c.nif; ++i)
    for (int64_t j = 0; j < i; ++j)
      if (c.if_name[i] == c.if_name[j]) throw InputError("model field 'contact_interface_name': '" + c.if_name[i] + "' given twice");
  for (int64_t i = 0; i < c.nif; ++i) {
    const std::string who = "model field 'contact_interface_param': interface '" + c.if_name[i] + "' ";
    for (int k = 0; k < kContactParams; ++k)
      if (!std::isfinite(c.param(i, k)) || c.param(i, k) < 0.0) throw InputError(who + "column " + std::to_string(k) + " must be finite and >= 0");
    const double soft = c.param(i, kSoft);
    if (soft != 0.0 && soft != 2.0) throw InputError(who + "soft must be 0 (eq. 4) or 2 (eq. 6)");
    if (soft == 0.0 && c.seg_k.empty()) throw InputError(who + "uses soft = 0 but 'contact_segment_k' is missing");
    if (soft == 2.0 && !(c.param(i, kSfs) > 0.0)) throw InputError(who + "needs a positive f_s (SFS)");
    if (soft == 0.0 && !(c.param(i, kPenScale) > 0.0)) throw InputError(who + "needs a positive penalty scale");
    // f_s beyond 2 puts omega*dt of one contact spring past the central-difference limit (sqrt(0.5 f_s) < 1).
    if (soft == 2.0 && c.param(i, kSfs) > 2.0) throw InputError(who + "f_s = " + std::to_string(c.param(i, kSfs)) + " > 2 is unstable");
    if (c.param(i, kZeta) >= 1.0) throw InputError(who + "damping must be below critical (VDC < 100 %)");
    if (!(c.param(i, kDepth) > 0.0)) throw InputError(who + "depth fraction must be positive");
  }
  c.a_ptr = take_i64(f, "contact_interface_a_ptr", {c.nif + 1});
  c.b_ptr = take_i64(f, "contact_interface_b_ptr", {c.nif + 1});
  check_ptr(c.a_ptr, "contact_interface_a_ptr");
  check_ptr(c.b_ptr, "contact_interface_b_ptr");
  c.a_seg = take_i64(f, "contact_interface_a_seg", {c.a_ptr.back()});
  c.b_seg = take_i64(f, "contact_interface_b_seg", {c.b_ptr.back()});
  check_index(c.a_seg, c.nseg, "contact_interface_a_seg");
  check_index(c.b_seg, c.nseg, "contact_interface_b_seg");
  for (int64_t i = 0; i < c.nif; ++i) {
    if (c.a_ptr[i + 1] == c.a_ptr[i] || c.b_ptr[i + 1] == c.b_ptr[i])
      throw InputError("contact interface '" + c.if_name[i] + "' has an empty side");
    // Single-surface (self) contact is not implemented: a segment on both sides would touch its neighbours.
    std::vector<int64_t> a(c.a_seg.begin() + c.a_ptr[i], c.a_seg.begin() + c.a_ptr[i + 1]);
    std::vector<int64_t> b(c.b_seg.begin() + c.b_ptr[i], c.b_seg.begin() + c.b_ptr[i + 1]);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::vector<int64_t> both;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
    if (!both.empty())
      throw InputError("contact interface '" + c.if_name[i] + "': segment " + std::to_string(both[0]) +
                       " is on both sides (single-surface contact is not supported)");
  }
  c.exclude = take_i64(f, "contact_exclude", {-1, 3}, false);
  for (size_t e = 0; e < c.exclude.size() / 3; ++e)
    if (c.exclude[3 * e] < -1 || c.exclude[3 * e] >= c.nif)
      throw InputError("model field 'contact_exclude' row " + std::to_string(e) + ": interface out of range");
  side_nodes(c, c.a_ptr, c.a_seg, c.a_nodes_ptr, c.a_nodes);
  side_nodes(c, c.b_ptr, c.b_seg, c.b_nodes_ptr, c.b_nodes);
  c.a_seg_local.resize(4 * c.a_seg.size());
  for (int64_t i = 0; i < c.nif; ++i)
    for (int64_t j = c.a_ptr[i]; j < c.a_ptr[i + 1]; ++j)
      for (int a = 0; a < 4; ++a)
        c.a_seg_local[4 * j + a] = int64_t(std::lower_bound(c.a_nodes.begin() + c.a_nodes_ptr[i], c.a_nodes.begin() + c.a_nodes_ptr[i + 1],
                                                            c.seg_node[4 * c.a_seg[j] + a]) - c.a_nodes.begin());

  // Force groups: (interface, node) entries; the node must be a side-A node of that interface.
  c.ngroup = field_rows(f, "contact_group_name");
  c.group_name = decode_names(f, "contact_group_name", c.ngroup);
  if (c.ngroup > 0) {
    c.group_ptr = take_i64(f, "contact_group_ptr", {c.ngroup + 1});
    check_ptr(c.group_ptr, "contact_group_ptr");
    c.group_if = take_i64(f, "contact_group_interface", {c.group_ptr.back()});
    auto gnode = take_i64(f, "contact_group_node", {c.group_ptr.back()});
    check_index(c.group_if, c.nif, "contact_group_interface");
    check_index(gnode, n, "contact_group_node");
    c.group_local.resize(gnode.size());
    for (size_t e = 0; e < gnode.size(); ++e) {
      const int64_t i = c.group_if[e];
      auto b = c.a_nodes.begin() + c.a_nodes_ptr[i], en = c.a_nodes.begin() + c.a_nodes_ptr[i + 1];
      auto it = std::lower_bound(b, en, gnode[e]);
      if (it == en || *it != gnode[e])
        throw InputError("model field 'contact_group_node' entry " + std::to_string(e) + ": node " +
                         std::to_string(gnode[e]) + " is not on side A of interface '" + c.if_name[i] + "'");
      c.group_local[e] = int64_t(it - c.a_nodes.begin());
    }
  }
}

static void setup_pass(const Model& m, ContactPass& p, int64_t iface, int side) {
  const ContactModel& c = m.contact;
  p.iface = iface;
  p.side = side;
  const auto& ptr = side == 0 ? c.a_nodes_ptr : c.b_nodes_ptr;
  const auto& nodes = side == 0 ? c.a_nodes : c.b_nodes;
  p.slave.assign(nodes.begin() + ptr[iface], nodes.begin() + ptr[iface + 1]);
  // A slave node's own offset: the thickest segment of its surface holding it.
  const auto& sptr = side == 0 ? c.a_ptr : c.b_ptr;
  const auto& sseg = side == 0 ? c.a_seg : c.b_seg;
  p.slave_thick.assign(p.slave.size(), 0.0);
  for (int64_t j = sptr[iface]; j < sptr[iface + 1]; ++j)
    for (int k = 0; k < 4; ++k) {
      const int64_t node = c.seg_node[4 * sseg[j] + k];
      const size_t loc = size_t(std::lower_bound(p.slave.begin(), p.slave.end(), node) - p.slave.begin());
      p.slave_thick[loc] = std::max(p.slave_thick[loc], c.seg_thick[sseg[j]]);
    }
  const size_t nc = kSlots * p.slave.size();  // contacts: kSlots per slave node
  p.ft.assign(3 * nc, 0.0);
  p.f.assign(3 * nc, 0.0);
  p.f_prev.assign(3 * nc, 0.0);
  p.N.assign(4 * nc, 0.0);
  p.seg.assign(nc, -1);
  p.seg_pos.assign(nc, -1);
  p.nrm.assign(3 * nc, 0.0);
  p.N_prev.assign(4 * nc, 0.0);
  p.seg_prev.assign(nc, -1);
  p.gap.assign(nc, 0.0);
  p.nrm_prev.assign(3 * nc, 0.0);
  p.gap_prev.assign(nc, 0.0);
  p.kmin_over_m.assign(nc, 0.0);
  p.fel.assign(nc, 0.0);
  p.gap_last.assign(nc, 0.0);
}

void contact_init(const Model& m, State& s) {
  const ContactModel& c = m.contact;
  ContactState& cs = s.contact;
  if (c.nif == 0) return;
  // Segment sizes and the default search margins.
  cs.seg_size.assign(c.nseg, 0.0);
  for (int64_t e = 0; e < c.nseg; ++e) {
    const int64_t* q = &c.seg_node[4 * e];
    double d1[3], d2[3];
    for (int k = 0; k < 3; ++k) {
      d1[k] = s.node_x[3 * q[2] + k] - s.node_x[3 * q[0] + k];
      d2[k] = s.node_x[3 * q[3] + k] - s.node_x[3 * q[1] + k];
    }
    if (q[3] == q[2])
      for (int k = 0; k < 3; ++k) d2[k] = s.node_x[3 * q[2] + k] - s.node_x[3 * q[1] + k], d1[k] = s.node_x[3 * q[1] + k] - s.node_x[3 * q[0] + k];
    const double cx = d1[1] * d2[2] - d1[2] * d2[1], cy = d1[2] * d2[0] - d1[0] * d2[2], cz = d1[0] * d2[1] - d1[1] * d2[0];
    const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
    if (!(area > 0.0)) throw InputError("contact segment " + std::to_string(e) + " has zero area");
    cs.seg_size[e] = std::sqrt(area);
  }
  cs.margin.assign(c.nif, 0.0);
  cs.builds.assign(c.nif, 0);
  for (int64_t i = 0; i < c.nif; ++i) {
    double mean = 0.0;
    int64_t cnt = 0;
    for (int64_t j = c.a_ptr[i]; j < c.a_ptr[i + 1]; ++j, ++cnt) mean += cs.seg_size[c.a_seg[j]];
    for (int64_t j = c.b_ptr[i]; j < c.b_ptr[i + 1]; ++j, ++cnt) mean += cs.seg_size[c.b_seg[j]];
    mean /= double(cnt);
    cs.margin[i] = c.param(i, kMargin) > 0.0 ? c.param(i, kMargin) : 0.5 * mean;
  }
  cs.x_build.assign(c.nif, {});
  cs.pass.resize(2 * c.nif);
  for (int64_t i = 0; i < c.nif; ++i)
    for (int side = 0; side < 2; ++side) setup_pass(m, cs.pass[2 * i + side], i, side);
  for (int64_t i = 0; i < c.nif; ++i) contact_build_candidates(m, s, cs, i);

  // Initial penetration check on the reference configuration.
  cs.if_init_pen.assign(c.nif, 0.0);
  cs.if_init_count.assign(c.nif, 0);
  contact_segment_geometry(m, s, cs);
  for (auto& p : cs.pass) {
    contact_detect_pass(m, s, cs, p);
    const size_t ns = p.slave.size();
    for (size_t j = 0; j < ns; ++j) {
      bool pen = false;
      for (int sl = 0; sl < kSlots; ++sl) {
        const size_t r = sl * ns + j;
        if (p.seg[r] >= 0 && p.gap[r] < 0.0) {
          pen = true;
          cs.if_init_pen[p.iface] = std::max(cs.if_init_pen[p.iface], -p.gap[r]);
        }
      }
      cs.if_init_count[p.iface] += pen ? 1 : 0;
    }
    std::fill(p.seg.begin(), p.seg.end(), -1);
    std::fill(p.gap.begin(), p.gap.end(), 0.0);
  }
  cs.if_force.assign(3 * c.nif, 0.0);
  cs.if_energy.assign(c.nif, 0.0);
  cs.if_elastic.assign(c.nif, 0.0);
  cs.if_pen.assign(c.nif, 0.0);
  cs.a_force.assign(3 * c.a_nodes.size(), 0.0);
  cs.group_force.assign(c.ngroup, 0.0);
  for (int64_t i = 0; i < c.nif; ++i) {
    const std::string b = "contact_" + c.if_name[i] + "_";
    for (const char* suffix : {"force", "fx", "fy", "fz", "energy", "elastic_energy", "pen_max", "init_pen_nodes",
                               "init_pen_max", "builds"})
      cs.col_if.push_back(s.rec.add(b + suffix));
  }
  cs.col_elastic = s.rec.add("contact_elastic_energy");
  // Per force group: the resultant, then its components (rcforc of a force transducer).
  for (int64_t g = 0; g < c.ngroup; ++g) {
    cs.col_group.push_back(s.rec.add("force_" + c.group_name[g]));
    for (const char* ax : {"_fx", "_fy", "_fz"}) s.rec.add("force_" + c.group_name[g] + ax);
  }
}

static double max_move_since_build(const Model& m, const State& s, const ContactState& cs, int64_t i) {
  const ContactModel& c = m.contact;
  double d2max = 0.0;
  const double* xb = cs.x_build[i].data();
  int64_t r = 0;  // row in this interface's build positions
  auto scan = [&](const std::vector<int64_t>& nodes, int64_t a, int64_t b) {
    for (int64_t j = a; j < b; ++j, ++r) {
      const int64_t nd = nodes[j];
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double d = s.node_x[3 * nd + k] - xb[3 * r + k];
        d2 += d * d;
      }
      d2max = std::max(d2max, d2);
    }
  };
  scan(c.a_nodes, c.a_nodes_ptr[i], c.a_nodes_ptr[i + 1]);
  scan(c.b_nodes, c.b_nodes_ptr[i], c.b_nodes_ptr[i + 1]);
  return std::sqrt(d2max);
}

void contact_forces(const Model& m, State& s) {
  const ContactModel& c = m.contact;
  ContactState& cs = s.contact;
  if (c.nif == 0) return;
  // Soft-constraint step: the first step, raised only when the step grows by > 5 % (thesis 2.2.3).
  if (cs.dt_c == 0.0 || s.dt > 1.05 * cs.dt_c) cs.dt_c = s.dt;
  if (!cs.masses_ready) contact_prepare_masses(m, s, cs);
  // Broad phase: rebuild an interface's candidates once any of its nodes has moved half the margin.
  for (int64_t i = 0; i < c.nif; ++i)
    if (max_move_since_build(m, s, cs, i) > 0.5 * cs.margin[i]) contact_build_candidates(m, s, cs, i);

  std::fill(cs.if_force.begin(), cs.if_force.end(), 0.0);
  std::fill(cs.if_pen.begin(), cs.if_pen.end(), 0.0);
  std::fill(cs.if_elastic.begin(), cs.if_elastic.end(), 0.0);
  std::fill(cs.a_force.begin(), cs.a_force.end(), 0.0);
  contact_segment_geometry(m, s, cs);
  // Both passes of an interface are detected before either is resolved: each pass's weights
  // depend on the other's contacts of this cycle (contact.hpp).
  for (int64_t i = 0; i < c.nif; ++i) {
    ContactPass& p0 = cs.pass[2 * i];
    ContactPass& p1 = cs.pass[2 * i + 1];
    contact_detect_pass(m, s, cs, p0);
    contact_detect_pass(m, s, cs, p1);
    contact_resolve_pass(m, s, cs, p0, p1);
    contact_resolve_pass(m, s, cs, p1, p0);
  }
  double e = 0.0;
  for (double v : cs.if_energy) e += v;
  s.energy.contact = e;
}

double contact_stable_dt(const Model& m, const State& s) {
  const ContactModel& c = m.contact;
  const ContactState& cs = s.contact;
  double dt = std::numeric_limits<double>::infinity();
  // Standard-penalty pairs can be stiffer than the elements: limit by 2/omega of the active pairs.
  // Soft-constraint pairs are sized on the step itself (omega dt = sqrt(0.5 f_s)) and add no limit.
  for (const auto& p : cs.pass) {
    if (c.param(p.iface, kSoft) != 0.0) continue;
    for (double w2 : p.kmin_over_m)
      if (w2 > 0.0) dt = std::min(dt, 2.0 / std::sqrt(w2));
  }
  return dt;
}

void contact_record(const Model& m, State& s) {
  const ContactModel& c = m.contact;
  ContactState& cs = s.contact;
  for (int64_t i = 0; i < c.nif; ++i) {
    const double* F = &cs.if_force[3 * i];
    double* row = s.rec.row.data();
    const int64_t* col = &cs.col_if[kIfChannels * i];
    row[col[0]] = std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    row[col[1]] = F[0];
    row[col[2]] = F[1];
    row[col[3]] = F[2];
    row[col[4]] = cs.if_energy[i];
    row[col[5]] = cs.if_elastic[i];
    row[col[6]] = cs.if_pen[i];
    row[col[7]] = double(cs.if_init_count[i]);
    row[col[8]] = cs.if_init_pen[i];
    row[col[9]] = double(cs.builds[i]);
  }
  if (c.nif > 0) {
    double e = 0.0;
    for (double v : cs.if_elastic) e += v;
    s.rec.row[cs.col_elastic] = e;
  }
  for (int64_t g = 0; g < c.ngroup; ++g) {
    double F[3] = {0.0, 0.0, 0.0};
    for (int64_t e = c.group_ptr[g]; e < c.group_ptr[g + 1]; ++e)
      for (int k = 0; k < 3; ++k) F[k] += cs.a_force[3 * c.group_local[e] + k];
    s.rec.row[cs.col_group[g]] = std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    for (int k = 0; k < 3; ++k) s.rec.row[cs.col_group[g] + 1 + k] = F[k];
  }
}

}  // namespace pedcert
