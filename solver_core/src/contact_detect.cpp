// Contact detection: bucket-grid broad phase (candidate segments per slave node) and the
// narrow phase (closest projection onto a bilinear quad or a triangle: gap, normal, shape
// functions). No forces here; contact_force.cpp resolves what this finds.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pedcert/contact.hpp"
#include "pedcert/state.hpp"

#ifdef PEDCERT_OPENMP
#include <omp.h>
#endif

namespace pedcert {

namespace {

constexpr double kEdgeTol = 0.02;  // natural-coordinate tolerance: no dead strip between segments

inline void seg_coords(const ContactModel& c, const State& s, int64_t e, double xs[4][3]) {
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < 3; ++k) xs[a][k] = s.node_x[3 * c.seg_node[4 * e + a] + k];
}

inline bool is_tri(const ContactModel& c, int64_t e) { return c.seg_node[4 * e + 3] == c.seg_node[4 * e + 2]; }

// Deepest accepted penetration of a slave against segment e: beyond it the node is taken to
// have passed through (or to belong to the far side of a thin part) and is ignored.
inline double depth_max(const ContactModel& c, const ContactState& cs, int64_t iface, int64_t e) {
  return c.param(iface, kDepth) * cs.seg_size[e] + 0.5 * c.seg_thick[e];
}

// Cheap rejection before the projection, from the segment's geometry of this cycle: the node
// must lie within the slab [-depth, offset] about the mean plane (plus the warp) and within
// the circumscribed circle (plus the edge tolerance).
inline bool near_segment(const double* x, const double* geo, double offset, double depth, bool two_sided) {
  const double dx[3] = {x[0] - geo[0], x[1] - geo[1], x[2] - geo[2]};
  const double h = dx[0] * geo[3] + dx[1] * geo[4] + dx[2] * geo[5];
  if (two_sided ? std::abs(h) > offset + depth + geo[7] : (h > offset + geo[7] || h < -depth - geo[7])) return false;
  const double in2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] - h * h;
  return in2 <= geo[6] * geo[6];
}

bool excluded(const ContactModel& c, int64_t iface, int64_t p, int64_t q) {
  if (p < 0 || q < 0) return false;
  for (size_t r = 0; r < c.exclude.size() / 3; ++r) {
    const int64_t* e = &c.exclude[3 * r];
    if (e[0] != -1 && e[0] != iface) continue;
    if ((e[1] == p && e[2] == q) || (e[1] == q && e[2] == p)) return true;
  }
  return false;
}

}  // namespace

bool contact_project(const double* p, const double xs[4][3], bool tri, double tol, double N[4], double n[3],
                     double& g) {
  if (tri) {
    double e1[3], e2[3], r[3];
    for (int k = 0; k < 3; ++k) e1[k] = xs[1][k] - xs[0][k], e2[k] = xs[2][k] - xs[0][k], r[k] = p[k] - xs[0][k];
    const double a11 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
    const double a12 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    const double a22 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    const double b1 = r[0] * e1[0] + r[1] * e1[1] + r[2] * e1[2];
    const double b2 = r[0] * e2[0] + r[1] * e2[1] + r[2] * e2[2];
    const double det = a11 * a22 - a12 * a12;
    if (!(det > 0.0)) return false;
    const double u = (a22 * b1 - a12 * b2) / det, v = (a11 * b2 - a12 * b1) / det;
    N[0] = 1.0 - u - v, N[1] = u, N[2] = v, N[3] = 0.0;
    const double t = 0.5 * tol;  // barycentric tolerance comparable to the quad's
    if (N[0] < -t || N[1] < -t || N[2] < -t) return false;
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
  } else {
    // Gauss-Newton on the bilinear patch x(xi, eta) from the centre; 6 iterations are
    // ample for the mildly warped segments of a crash mesh.
    double xi = 0.0, eta = 0.0, xx[3], dxi[3], deta[3];
    for (int it = 0; it < 6; ++it) {
      const double m0 = (1 - xi) * (1 - eta), m1 = (1 + xi) * (1 - eta), m2 = (1 + xi) * (1 + eta), m3 = (1 - xi) * (1 + eta);
      for (int k = 0; k < 3; ++k) {
        xx[k] = 0.25 * (m0 * xs[0][k] + m1 * xs[1][k] + m2 * xs[2][k] + m3 * xs[3][k]);
        dxi[k] = 0.25 * ((1 - eta) * (xs[1][k] - xs[0][k]) + (1 + eta) * (xs[2][k] - xs[3][k]));
        deta[k] = 0.25 * ((1 - xi) * (xs[3][k] - xs[0][k]) + (1 + xi) * (xs[2][k] - xs[1][k]));
      }
      double r[3] = {p[0] - xx[0], p[1] - xx[1], p[2] - xx[2]};
      const double a11 = dxi[0] * dxi[0] + dxi[1] * dxi[1] + dxi[2] * dxi[2];
      const double a12 = dxi[0] * deta[0] + dxi[1] * deta[1] + dxi[2] * deta[2];
      const double a22 = deta[0] * deta[0] + deta[1] * deta[1] + deta[2] * deta[2];
      const double b1 = r[0] * dxi[0] + r[1] * dxi[1] + r[2] * dxi[2];
      const double b2 = r[0] * deta[0] + r[1] * deta[1] + r[2] * deta[2];
      const double det = a11 * a22 - a12 * a12;
      if (!(det > 0.0)) return false;
      const double dx = (a22 * b1 - a12 * b2) / det, de = (a11 * b2 - a12 * b1) / det;
      xi += dx, eta += de;
      if (std::abs(xi) > 3.0 || std::abs(eta) > 3.0) return false;
      if (std::abs(dx) + std::abs(de) < 1e-12) break;
    }
    if (std::abs(xi) > 1.0 + tol || std::abs(eta) > 1.0 + tol) return false;
    N[0] = 0.25 * (1 - xi) * (1 - eta), N[1] = 0.25 * (1 + xi) * (1 - eta);
    N[2] = 0.25 * (1 + xi) * (1 + eta), N[3] = 0.25 * (1 - xi) * (1 + eta);
    for (int k = 0; k < 3; ++k) {
      dxi[k] = 0.25 * ((1 - eta) * (xs[1][k] - xs[0][k]) + (1 + eta) * (xs[2][k] - xs[3][k]));
      deta[k] = 0.25 * ((1 - xi) * (xs[3][k] - xs[0][k]) + (1 + xi) * (xs[2][k] - xs[1][k]));
    }
    n[0] = dxi[1] * deta[2] - dxi[2] * deta[1];
    n[1] = dxi[2] * deta[0] - dxi[0] * deta[2];
    n[2] = dxi[0] * deta[1] - dxi[1] * deta[0];
  }
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(nn > 0.0)) return false;
  for (int k = 0; k < 3; ++k) n[k] /= nn;
  double xp[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < 3; ++k) xp[k] += N[a] * xs[a][k];
  g = (p[0] - xp[0]) * n[0] + (p[1] - xp[1]) * n[1] + (p[2] - xp[2]) * n[2];
  return true;
}

// Bucket grid over the master segments' search boxes; every slave node inside a box becomes
// a candidate of that segment. Boxes are grown by the offsets, the accepted depth and the
// margin, so the lists stay complete until some node has moved half the margin.
void contact_build_candidates(const Model& m, const State& s, ContactState& cs, int64_t iface) {
  const ContactModel& c = m.contact;
  cs.builds[iface] += 1;
  for (int side = 0; side < 2; ++side) {
    ContactPass& p = cs.pass[2 * iface + side];
    const auto& mptr = side == 0 ? c.b_ptr : c.a_ptr;
    const auto& mseg = side == 0 ? c.b_seg : c.a_seg;
    const int64_t nm = mptr[iface + 1] - mptr[iface];
    double tslave = 0.0;
    for (double t : p.slave_thick) tslave = std::max(tslave, t);
    // Master boxes.
    std::vector<double> box(6 * nm);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, ext = 0.0;
    for (int64_t j = 0; j < nm; ++j) {
      const int64_t e = mseg[mptr[iface] + j];
      const double grow = 0.5 * c.seg_thick[e] + 0.5 * tslave + depth_max(c, cs, iface, e) + cs.margin[iface];
      double* b = &box[6 * j];
      for (int k = 0; k < 3; ++k) b[k] = 1e300, b[3 + k] = -1e300;
      for (int a = 0; a < 4; ++a)
        for (int k = 0; k < 3; ++k) {
          const double x = s.node_x[3 * c.seg_node[4 * e + a] + k];
          b[k] = std::min(b[k], x - grow);
          b[3 + k] = std::max(b[3 + k], x + grow);
        }
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], b[k]), hi[k] = std::max(hi[k], b[3 + k]);
      ext += std::max({b[3] - b[0], b[4] - b[1], b[5] - b[2]});
    }
    ext /= double(std::max<int64_t>(nm, 1));
    // Cell size: the mean box extent, enlarged until the grid has at most ~2 cells per segment.
    double h = std::max(ext, 1e-9);
    int64_t dims[3];
    for (;;) {
      int64_t total = 1;
      for (int k = 0; k < 3; ++k) {
        dims[k] = std::max<int64_t>(1, int64_t(std::ceil((hi[k] - lo[k]) / h)));
        total *= dims[k];
      }
      if (total <= 2 * nm + 8) break;
      h *= 1.26;
    }
    auto cell_of = [&](double x, int k) {
      return std::min<int64_t>(dims[k] - 1, std::max<int64_t>(0, int64_t(std::floor((x - lo[k]) / h))));
    };
    const int64_t ncell = dims[0] * dims[1] * dims[2];
    std::vector<int64_t> cptr(ncell + 1, 0), cseg;
    for (int pass = 0; pass < 2; ++pass) {  // count, then fill (segments in index order per cell)
      std::vector<int64_t> fill = cptr;
      if (pass == 1) cseg.assign(cptr[ncell], 0);
      for (int64_t j = 0; j < nm; ++j) {
        const double* b = &box[6 * j];
        const int64_t i0 = cell_of(b[0], 0), i1 = cell_of(b[3], 0), j0 = cell_of(b[1], 1), j1 = cell_of(b[4], 1);
        const int64_t k0 = cell_of(b[2], 2), k1 = cell_of(b[5], 2);
        for (int64_t kk = k0; kk <= k1; ++kk)
          for (int64_t jj = j0; jj <= j1; ++jj)
            for (int64_t ii = i0; ii <= i1; ++ii) {
              const int64_t cell = ii + dims[0] * (jj + dims[1] * kk);
              if (pass == 0) cptr[cell + 1] += 1;
              else cseg[fill[cell]++] = j;
            }
      }
      if (pass == 0)
        for (int64_t q = 0; q < ncell; ++q) cptr[q + 1] += cptr[q];
    }
    // Slave queries. Parts of each slave node, for the exclusions.
    const auto& sptr = side == 0 ? c.a_ptr : c.b_ptr;
    const auto& sseg = side == 0 ? c.a_seg : c.b_seg;
    std::vector<std::vector<int64_t>> parts(p.slave.size());
    if (!c.exclude.empty())
      for (int64_t j = sptr[iface]; j < sptr[iface + 1]; ++j)
        for (int a = 0; a < 4; ++a) {
          const int64_t node = c.seg_node[4 * sseg[j] + a];
          auto& v = parts[size_t(std::lower_bound(p.slave.begin(), p.slave.end(), node) - p.slave.begin())];
          if (std::find(v.begin(), v.end(), c.seg_part[sseg[j]]) == v.end()) v.push_back(c.seg_part[sseg[j]]);
        }
    p.cand_ptr.assign(1, 0);
    p.cand_seg.clear();
    p.cand_pos.clear();
    for (size_t q = 0; q < p.slave.size(); ++q) {
      const int64_t node = p.slave[q];
      const double* x = &s.node_x[3 * node];
      const int64_t cell = cell_of(x[0], 0) + dims[0] * (cell_of(x[1], 1) + dims[1] * cell_of(x[2], 2));
      for (int64_t r = cptr[cell]; r < cptr[cell + 1]; ++r) {
        const int64_t j = cseg[r];
        const double* b = &box[6 * j];
        if (x[0] < b[0] || x[0] > b[3] || x[1] < b[1] || x[1] > b[4] || x[2] < b[2] || x[2] > b[5]) continue;
        const int64_t e = mseg[mptr[iface] + j];
        const int64_t* sn = &c.seg_node[4 * e];
        if (sn[0] == node || sn[1] == node || sn[2] == node || sn[3] == node) continue;  // own segment
        bool skip = false;
        for (int64_t part : parts[q]) skip = skip || excluded(c, iface, part, c.seg_part[e]);
        if (!skip) p.cand_seg.push_back(e), p.cand_pos.push_back(j);
      }
      p.cand_ptr.push_back(int64_t(p.cand_seg.size()));
    }
  }
  // Remember where the interface's nodes were.
  std::vector<double>& xb = cs.x_build[iface];
  xb.clear();
  for (const auto* list : {&c.a_nodes, &c.b_nodes}) {
    const auto& ptr = list == &c.a_nodes ? c.a_nodes_ptr : c.b_nodes_ptr;
    for (int64_t j = ptr[iface]; j < ptr[iface + 1]; ++j)
      for (int k = 0; k < 3; ++k) xb.push_back(s.node_x[3 * (*list)[j] + k]);
  }
}

void contact_segment_geometry(const Model& m, const State& s, ContactState& cs) {
  const ContactModel& c = m.contact;
  cs.seg_geo.resize(8 * c.nseg);
  const int64_t ns = c.nseg;
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static) if (ns > 512)
#endif
  for (int64_t e = 0; e < ns; ++e) {
    double xs[4][3], ctr[3], d1[3], d2[3], n[3];
    seg_coords(c, s, e, xs);
    for (int k = 0; k < 3; ++k) {
      ctr[k] = 0.25 * (xs[0][k] + xs[1][k] + xs[2][k] + xs[3][k]);
      d1[k] = xs[2][k] - xs[0][k];
      d2[k] = xs[3][k] - xs[1][k];
    }
    n[0] = d1[1] * d2[2] - d1[2] * d2[1];
    n[1] = d1[2] * d2[0] - d1[0] * d2[2];
    n[2] = d1[0] * d2[1] - d1[1] * d2[0];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double* g = &cs.seg_geo[8 * e];
    double r2 = 0.0, warp = 0.0;
    for (int a = 0; a < 4; ++a) {
      double q2 = 0.0, h = 0.0;
      for (int k = 0; k < 3; ++k) q2 += (xs[a][k] - ctr[k]) * (xs[a][k] - ctr[k]), h += (xs[a][k] - ctr[k]) * n[k];
      r2 = std::max(r2, q2);
      warp = nn > 0.0 ? std::max(warp, std::abs(h) / nn) : 0.0;
    }
    for (int k = 0; k < 3; ++k) g[k] = ctr[k], g[3 + k] = nn > 0.0 ? n[k] / nn : 0.0;
    // Degenerate (zero normal): an infinite radius and slab hand the case to the projection.
    g[6] = nn > 0.0 ? std::sqrt(r2) * (1.0 + kEdgeTol) + warp : std::numeric_limits<double>::infinity();
    g[7] = nn > 0.0 ? warp : std::numeric_limits<double>::infinity();
  }
}

// Which segments a penetrating slave node is in contact with. Node-to-segment takes one face
// per contact slot (contact.hpp: slot 1 only for a face whose normal differs by > 60 deg from
// slot 0's, a concave corner). For each slot, in this order:
//  - tracked: the segment of the slot's contact last cycle, kept while the node still projects
//    onto it (a node in contact is pushed out, not let through: no release for depth within
//    one step's reach);
//  - continuation: when the tracked segment no longer holds the node (it slid off), a segment
//    whose normal agrees with the slot's last normal (within 60 deg: a neighbour on the same,
//    possibly curved, surface) at a depth the last one explains;
//  - crossing: any other segment, only if the node entered it during this step, i.e. its
//    depth is no more than the approach along that segment's normal over one step,
//    1.5 dt max(0, -v_n), v_n of the node relative to the segment point, and above the
//    round-off of the coordinates. A node lying in the plane of a face (v_n = 0: the corner
//    of a face sliding on or along another body's edge), or inside a solid behind a face it
//    never moved through (a node past a block's top edge, behind the side face's plane), is
//    not in contact with that face: taking it would give the node the normal of a face it is
//    not facing and release the tracked spring's energy.
// Among the admissible segments the smallest penetration wins. On a flat segmented surface
// neighbours give the same gap, so the force is continuous when a node slides across.
// The first cycle accepts every penetration up to the depth limit (initial penetrations,
// reported at init, are pushed out).
// Shell segments (thickness > 0) are two-sided, like LS-DYNA's automatic contacts: a node
// newly in contact is pushed to the side of the mid-surface it is on; while it stays in
// contact it keeps the side of its last contact normal (of the slot whose normal is nearly
// parallel), so it is not pulled through when it crosses the mid-surface, and a mesh with
// inconsistent shell normals works. Solid faces (thickness 0) are one-sided along their
// outward normal.
namespace {
constexpr double kAgree = 0.5;  // cos 60 deg: normals of one surface's neighbouring segments

struct Candidate {
  int64_t e, pos;
  double g, vn, va, N[4], n[3];
};

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

void contact_detect_pass(const Model& m, const State& s, ContactState& cs, ContactPass& p) {
  const ContactModel& c = m.contact;
  const int64_t ns = int64_t(p.slave.size());
  // Last cycle's results become the "previous" buffers by swapping (every row of seg, seg_pos, N, nrm
  // and gap is written below, so the swapped-in old arrays need no clearing): no copy, no allocation.
  p.seg_prev.swap(p.seg);
  p.N_prev.swap(p.N);
  p.nrm_prev.swap(p.nrm);
  p.gap_prev.swap(p.gap);
  const std::vector<double>& nrm_prev = p.nrm_prev;
  const std::vector<double>& gap_prev = p.gap_prev;
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static) if (ns > 512)  // small passes: threads cost more than they save
#endif
  for (int64_t q = 0; q < ns; ++q) {
    if (p.cand_ptr[q] == p.cand_ptr[q + 1]) {  // no candidate segment: no contact in either slot
      for (int sl = 0; sl < kSlots; ++sl) {
        const int64_t row = sl * ns + q;
        p.seg[row] = -1;
        p.seg_pos[row] = -1;
        p.gap[row] = 0.0;
        for (int a = 0; a < 4; ++a) p.N[4 * row + a] = 0.0;
        for (int kk = 0; kk < 3; ++kk) p.nrm[3 * row + kk] = 0.0;
      }
      continue;
    }
    const double* x = &s.node_x[3 * p.slave[q]];
    const double* v = &s.node_v[3 * p.slave[q]];
    const double vs = std::sqrt(dot3(v, v));
    const double dt = s.dt_prev;
    int64_t tracked[kSlots];
    const double* n_last[kSlots];
    double prev_depth[kSlots];
    for (int sl = 0; sl < kSlots; ++sl) {
      tracked[sl] = p.seg_prev[sl * ns + q];
      n_last[sl] = &nrm_prev[3 * (sl * ns + q)];
      prev_depth[sl] = tracked[sl] >= 0 ? -gap_prev[sl * ns + q] : 0.0;
    }
    double depth_any = std::max(prev_depth[0], prev_depth[1]);
    // Every candidate the node penetrates, with its gap, normal and relative normal velocity.
    thread_local std::vector<Candidate> cand;  // reused: no allocation per node and cycle
    cand.clear();
    for (int64_t r = p.cand_ptr[q]; r < p.cand_ptr[q + 1]; ++r) {
      const int64_t e = p.cand_seg[r];
      const bool two_sided = c.seg_thick[e] > 0.0;
      const double offset = 0.5 * (c.seg_thick[e] + p.slave_thick[q]);
      const double depth_pf = std::max(depth_max(c, cs, p.iface, e), 2.0 * depth_any + cs.margin[p.iface]);
      if (!near_segment(x, &cs.seg_geo[8 * e], offset, depth_pf, two_sided)) continue;
      Candidate k;
      double xs[4][3];
      seg_coords(c, s, e, xs);
      if (!contact_project(x, xs, is_tri(c, e), kEdgeTol, k.N, k.n, k.g)) continue;
      if (two_sided) {
        // The side of the slot whose last normal is (anti)parallel to this segment's; a new contact: the node's side.
        int ref = -1;
        for (int sl = 0; sl < kSlots && ref < 0; ++sl)
          if (tracked[sl] >= 0 && std::abs(dot3(k.n, n_last[sl])) >= kAgree) ref = sl;
        const bool flip = ref >= 0 ? dot3(k.n, n_last[ref]) < 0.0 : k.g < 0.0;
        if (flip) k.g = -k.g, k.n[0] = -k.n[0], k.n[1] = -k.n[1], k.n[2] = -k.n[2];
      }
      k.g -= offset;
      if (k.g >= 0.0) continue;
      double vrel[3] = {v[0], v[1], v[2]};
      k.va = 0.0;
      for (int a = 0; a < 4; ++a) {
        const double* w = &s.node_v[3 * c.seg_node[4 * e + a]];
        for (int kk = 0; kk < 3; ++kk) vrel[kk] -= k.N[a] * w[kk];
        k.va = std::max(k.va, dot3(w, w));
      }
      k.va = std::sqrt(k.va);
      k.vn = dot3(vrel, k.n);
      k.e = e, k.pos = p.cand_pos[r];
      cand.push_back(k);
    }
    const double round_off = 64.0 * std::numeric_limits<double>::epsilon() *
                             std::max({std::abs(x[0]), std::abs(x[1]), std::abs(x[2])});
    // Is candidate k admissible for slot sl (rules above)? tracked_ok: the slot's tracked
    // segment still holds the node (then only it is admissible).
    auto admissible = [&](const Candidate& k, int sl) {
      const double dmax = depth_max(c, cs, p.iface, k.e);
      if (s.step == 0) return -k.g < dmax;
      if (k.e == tracked[sl]) {
        const double reach = 1.5 * dt * (vs + k.va) + 1.5 * prev_depth[sl] + 1e-9 * cs.seg_size[k.e];
        return -k.g < std::max(dmax, reach);
      }
      const bool crossing = -k.g > round_off + 1e-15 * cs.seg_size[k.e] &&
                            -k.g <= 1.5 * dt * std::max(0.0, -k.vn) && -k.g < dmax;
      const bool continuation = tracked[sl] >= 0 && dot3(k.n, n_last[sl]) >= kAgree &&
                                -k.g <= 1.5 * prev_depth[sl] + 1.5 * dt * std::abs(k.vn) + 1e-9 * cs.seg_size[k.e];
      return crossing || continuation;
    };
    int chosen[kSlots] = {-1, -1};
    // The tracked contacts that still hold the node.
    bool held[kSlots] = {false, false};
    for (int sl = 0; sl < kSlots; ++sl)
      for (size_t j = 0; j < cand.size(); ++j)
        if (cand[j].e == tracked[sl] && admissible(cand[j], sl)) held[sl] = true, chosen[sl] = int(j);
    for (int sl = 0; sl < kSlots; ++sl) {
      const int other = 1 - sl;
      // A slot 1 contact whose normal now agrees with slot 0's is the same face family: drop it.
      auto clashes = [&](const Candidate& k) {
        if (chosen[other] < 0) return false;
        return k.e == cand[chosen[other]].e || dot3(k.n, cand[chosen[other]].n) >= kAgree;
      };
      if (held[sl] && !(sl == 1 && clashes(cand[chosen[sl]]))) continue;
      chosen[sl] = -1;
      if (sl == 1 && chosen[0] < 0 && !held[0]) continue;  // slot 1 only beside a slot 0 contact
      for (size_t j = 0; j < cand.size(); ++j) {
        const Candidate& k = cand[j];
        if (clashes(k) || (held[other] && k.e == tracked[other]) || !admissible(k, sl)) continue;
        if (chosen[sl] < 0 || k.g > cand[chosen[sl]].g) chosen[sl] = int(j);
      }
    }
    for (int sl = 0; sl < kSlots; ++sl) {
      const int64_t row = sl * ns + q;
      const Candidate* k = chosen[sl] >= 0 ? &cand[chosen[sl]] : nullptr;
      p.seg[row] = k ? k->e : -1;
      p.seg_pos[row] = k ? k->pos : -1;
      p.gap[row] = k ? k->g : 0.0;
      for (int a = 0; a < 4; ++a) p.N[4 * row + a] = k ? k->N[a] : 0.0;
      for (int kk = 0; kk < 3; ++kk) p.nrm[3 * row + kk] = k ? k->n[kk] : 0.0;
    }
  }
}

}  // namespace pedcert
