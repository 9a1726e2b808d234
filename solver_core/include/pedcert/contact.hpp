// Surface-to-surface penalty contact with Coulomb friction; detection apart from resolution.
//
// Formulation (documented choice): symmetric two-pass node-to-segment. For every interface,
// pass 0 pushes the nodes of side A out of the segments of side B, pass 1 the nodes of B
// out of the segments of A, so neither side is a master (no bias); for eq. 6 the passes get
// half weights where both carry the contact patch (below), so the patch is not counted twice.
// Segments are 4-node quads (bilinear) or triangles (4th node repeated). Solid faces
// (thickness 0) are one-sided: the normal (n1-n0)x(n3-n0) must point out of the body.
// Shell segments (thickness t > 0) are two-sided with offset t/2: a node is pushed to the
// side it is on when contact begins, and keeps that side while in contact.
//
// Stiffness of a node j against segment b:
//   soft = 2 (default, thesis eq. 6): k_j = w 0.5 f_s m1 m2/(m1+m2) / dt_c^2, m1 = contact mass
//     of node j (its tributary share of its surface), m2 = the share of segment b's mass that
//     node j carries, m2 = M_b A_j / sum_{i on b} A_i (A: tributary contact areas of the slave
//     nodes in contact with b in this pass, this cycle; at most M_b), w = 1/2 when a node of b
//     is itself in contact (as a slave of the opposite pass) this cycle, else 1. dt_c the step
//     at the first cycle, raised only when the step grows by more than 5 % (thesis 2.2.3).
//     Why: with the whole M_b per slave, N slaves on one segment gave N times eq. 6 (the
//     segment's nodes then oscillate at omega dt = sqrt(0.5 f_s N): unstable for a fine mesh
//     under a coarse one), and the two symmetric passes doubled it again on matching meshes.
//     Derivation: two surfaces of masses M1, M2 with uniform mass per area over the contact
//     patch (m1_j = M1 A_j/A): pass 0 gives sum_j 0.5 f_s (M1 A_j/A)(M2 A_j/A)/((M1+M2) A_j/A)
//     = 0.5 f_s M1 M2/(M1+M2) (eq. 6 exactly, any number of slaves), pass 1 the same; the half
//     weights make the sum eq. 6 when both passes carry the patch, and a pass alone (the nodes
//     of the other side lie outside the patch: a small body on a large segment) keeps w = 1.
//     The shares and weights change as contacts open and close around a node, so the elastic
//     normal force is incremental while a contact stays on the same segment, F_el += k (g_old -
//     g), clamped at 0 (F_el = k (-g) when k is constant): a stiffness that changes while the
//     node penetrates then can only lose, never create, spring energy.
//     Damping is weighted like the stiffness (c = w 2 zeta sqrt(k0 m*)), so the interface
//     damping ratio stays zeta. Checked in tests/verification/test_contact_review.py. The thesis text shows (1/dt_c) - the square is lost in the text
//     conversion; k must be kN/mm = kg/ms^2, so it is 1/dt_c^2 (LS-DYNA theory manual).
//   soft = 0 (thesis eq. 4): k = f_si * K A^2 / V (solid face) or K A / diagonal (shell),
//     the per-segment value supplied in contact_segment_k (computed on the Python side).
// Segment mass: the contact mass of each node is split over the segments that hold it in
// proportion to their area; a segment's mass is the sum of its shares. Contact mass of a node:
// its lumped mass (deformable); body_mass * (node's tributary contact area / body's contact
// area) for a rigid-body node; +inf for a massless fully fixed node (it cannot move).
//
// Detection: a node is in contact with up to kSlots candidate segments it projects onto (edge
// tolerance 0.02 in natural coordinates) with g < 0 (contact_detect.cpp states the rules). Per
// slot: the segment of its contact last cycle while it still projects onto it (a node in
// contact is not released for depth: it is pushed out, not let through); else a neighbour whose
// normal agrees with the last one (within 60 deg) at a depth the last one explains; else a
// segment it entered this step: depth <= 1.5 dt max(0, -v_n), v_n its normal velocity relative
// to the segment point, and below depth_max (DEPTH fraction x sqrt(segment area) + t/2). A
// node lying in the plane of a face (v_n = 0) or behind a face it never moved through (near a
// solid's edge) is not in contact with it. Among the admissible segments the smallest
// penetration wins. Slot 1 takes a face whose normal differs by more than 60 deg from slot
// 0's (a concave corner). The first cycle accepts all (initial penetrations, counted and
// reported at init, are pushed out). Contact work: each force is paired with the relative
// velocity of its own pair (segment, shape functions) over each step.
// Normal force: F_n = max(0, F_el - c v_n), F_el = k (-g) (incremental, above), c = 2 zeta sqrt(k m*) (VDC as a fraction of
// critical), applied while the node penetrates. The clamp forbids adhesion (LS-DYNA does the
// same): a linear Kelvin-Voigt contact would pull while separating (25 % of the peak force at
// VDC 20 %); the clamped one releases when k(-g) = c v_n, before the spring is unloaded, so the
// restitution and contact time are those of the clamped oscillator (verification_contact.
// clamped_oscillator, integrated from its ODE). Friction: elastic trial force
// f* = P(f_old) - k v_t dt, returned to |f_t| <= mu max(F_n, 0), with
// mu = FD + (FS - FD) exp(-DC |v_t|) (LS-DYNA convention).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "pedcert/fields.hpp"

namespace pedcert {

struct Model;
struct State;

// Columns of contact_interface_param (ni, kContactParams).
enum ContactParam : int {
  kFs = 0,           // static friction coefficient
  kFd = 1,           // dynamic friction coefficient
  kDc = 2,           // exponential decay coefficient, ms/mm
  kZeta = 3,         // viscous damping, fraction of critical (VDC/100)
  kSoft = 4,         // 2: segment-based soft constraint (eq. 6); 0: standard penalty (eq. 4)
  kSfs = 5,          // f_s of eq. 6
  kPenScale = 6,     // f_si of eq. 4
  kDepth = 7,        // deepest accepted penetration as a fraction of the segment size
  kMargin = 8,       // mm, broad-phase search margin (0: half the mean segment size)
  kContactParams = 9
};

// Channels of each interface: contact_<name>_<suffix>.
constexpr int kIfChannels = 10;

struct ContactModel {
  int64_t nseg = 0;
  std::vector<int64_t> seg_node;     // (nseg, 4) node rows; triangles repeat node 2 as node 3
  std::vector<double> seg_thick;     // (nseg,) mm, shell thickness (offset t/2), 0 for solid faces
  std::vector<int64_t> seg_part;     // (nseg,) part index, for exclusions (-1: none)
  std::vector<double> seg_k;         // (nseg,) kN/mm, eq. 4 stiffness before f_si (empty: none)

  int64_t nif = 0;
  std::vector<std::string> if_name;  // (ni,) channel names
  std::vector<double> if_param;      // (ni, kContactParams)
  std::vector<int64_t> a_ptr, a_seg;  // CSR: side A segments of each interface
  std::vector<int64_t> b_ptr, b_seg;  // CSR: side B segments
  std::vector<int64_t> exclude;      // (ne, 3) interface (-1: all), part p, part q

  // Derived at load: the slave nodes of each pass, sorted. Pass p of interface i has
  // slave nodes from side (p == 0 ? A : B) and master segments from the other side.
  std::vector<int64_t> a_nodes_ptr, a_nodes;  // CSR per interface
  std::vector<int64_t> b_nodes_ptr, b_nodes;
  std::vector<int64_t> a_seg_local;  // (len(a_seg), 4) index of each side-A segment's nodes in a_nodes

  // Force groups: the force on a set of side-A nodes, summed over interfaces.
  int64_t ngroup = 0;
  std::vector<std::string> group_name;
  std::vector<int64_t> group_ptr;    // (ng+1,)
  std::vector<int64_t> group_if;     // (nnz,) interface
  std::vector<int64_t> group_local;  // (nnz,) index into that interface's side-A node list

  double param(int64_t i, int c) const { return if_param[i * kContactParams + c]; }
};

// Contact slots per slave node: a node may touch two faces of different normal at once (a
// concave corner: floor and wall); slot 1 only holds a face whose normal differs from slot 0's
// by more than 60 degrees. Per-contact arrays below are (kSlots * ns, ...), row slot * ns + q.
constexpr int kSlots = 2;

// Candidate (slave node, master segment) lists of one pass, valid while no node of the
// interface has moved more than half the search margin since they were built.
struct ContactPass {
  int64_t iface = 0, side = 0;         // side 0: slaves from A, masters from B
  std::vector<int64_t> slave;          // (ns,) node rows
  std::vector<double> slave_thick;     // (ns,) mm, thickness of the slave's own surface
  std::vector<int64_t> cand_ptr, cand_seg;  // CSR candidates per slave (global segment rows)
  std::vector<int64_t> cand_pos;       // position of each candidate in its side's segment list
  // Friction history and results of the last evaluation, per contact (kSlots * ns rows).
  std::vector<double> ft;              // (., 3) kN, tangential force carried over
  std::vector<double> f;               // (., 3) kN, total force on the slave node
  std::vector<double> f_prev;          // (., 3) kN, previous cycle's, for the work integral
  std::vector<double> N;               // (., 4) shape functions at the projection
  std::vector<double> nrm;             // (., 3) unit outward normal of the segment there
  std::vector<int64_t> seg;            // (.,) segment in contact, -1 if none
  std::vector<int64_t> seg_pos;        // (.,) its position in the master side's segment list
  std::vector<double> N_prev;          // (., 4) last cycle's, for the work of a released pair
  std::vector<int64_t> seg_prev;       // (.,)
  std::vector<double> gap;             // (.,) mm, gap (negative: penetration), 0 if none
  std::vector<double> nrm_prev;        // (., 3) last cycle's nrm (swapped with nrm each detection)
  std::vector<double> gap_prev;        // (.,) mm, last cycle's gap
  std::vector<double> kmin_over_m;     // (.,) 1/ms^2, k/m* of the active pair (stable step)
  std::vector<double> fel;             // (.,) kN, elastic normal force (incremental, see contact_force.cpp)
  std::vector<double> gap_last;        // (.,) mm, gap of the last evaluation
  std::vector<double> work, stored;    // (.,) J, per-contact scratch of the resolution (kept to avoid reallocation)
};

struct ContactState {
  std::vector<ContactPass> pass;       // 2 per interface
  // Per interface: positions of its side-A nodes then its side-B nodes (CSR order) at its own
  // last build, (nA_i + nB_i, 3) mm. Per interface, not per model: a node shared by two
  // interfaces must not have its reference overwritten by the other interface's rebuild, or
  // this interface would measure movement from the wrong build and never rebuild.
  std::vector<std::vector<double>> x_build;
  std::vector<int64_t> builds;         // (ni,) number of candidate builds
  std::vector<double> margin;          // (ni,) mm
  std::vector<double> seg_mass;        // (nseg,) kg (inf: immovable)
  std::vector<double> node_cmass;      // (n,) kg contact mass of each node
  std::vector<double> node_area;       // (n,) mm^2 tributary contact area of each node (all its segments)
  std::vector<double> seg_slave_area;  // (nseg,) mm^2 scratch: area of the slaves on each segment this pass (0 between uses)
  std::vector<uint8_t> node_flag;      // (n,) scratch: slave in contact in the opposite pass (0 between uses)
  std::vector<double> seg_size;        // (nseg,) mm, characteristic size (sqrt of area)
  std::vector<double> seg_geo;         // (nseg, 8) this cycle: centroid, unit normal, radius, warp
  bool masses_ready = false;
  double dt_c = 0.0;                   // ms, step of the soft-constraint stiffness
  std::vector<double> if_force;        // (ni, 3) kN, resultant on side A
  std::vector<double> if_energy;       // (ni,) J, work done into the interface (stored + dissipated)
  std::vector<double> if_elastic;      // (ni,) J, energy stored in the penalty springs now
  std::vector<double> if_pen;          // (ni,) mm, current maximum penetration
  std::vector<double> if_init_pen;     // (ni,) mm, maximum initial penetration
  std::vector<int64_t> if_init_count;  // (ni,) slave nodes penetrating at t = 0
  std::vector<double> a_force;         // per interface, (nA, 3) kN on side-A nodes (CSR by a_nodes_ptr)
  std::vector<int64_t> col_if, col_group;  // recorder columns (kIfChannels per interface)
  int64_t col_elastic = -1;            // contact_elastic_energy, all interfaces
  std::vector<double> group_force;     // (ng,) kN
};

void contact_load(const FieldMap& f, Model& m);
void contact_init(const Model& m, State& s);
void contact_forces(const Model& m, State& s);
double contact_stable_dt(const Model& m, const State& s);  // +inf when the stage sets no limit
void contact_record(const Model& m, State& s);

// Detection (contact_detect.cpp).
void contact_build_candidates(const Model& m, const State& s, ContactState& cs, int64_t iface);
// Closest projection of p onto segment nodes xs (4x3; triangle if node 3 == node 2):
// returns false when the projection falls outside the segment (edge tolerance tol).
// N: shape functions; n: unit outward normal at the projection; g: signed distance along n.
bool contact_project(const double* p, const double xs[4][3], bool tri, double tol, double N[4],
                     double n[3], double& g);
// Centroid, normal, radius and warp of every segment at the current positions.
void contact_segment_geometry(const Model& m, const State& s, ContactState& cs);
// Evaluate one pass's gaps and shape functions (no forces).
void contact_detect_pass(const Model& m, const State& s, ContactState& cs, ContactPass& ps);

// Resolution (contact_force.cpp).
// opp: the other pass of the same interface (its contacts of this cycle set the half weights).
void contact_resolve_pass(const Model& m, State& s, ContactState& cs, ContactPass& ps, const ContactPass& opp);
void contact_prepare_masses(const Model& m, const State& s, ContactState& cs);

// Shared Coulomb return map: trial tangential force ft (in/out), current normal force fn,
// tangential slip velocity vt, tangential stiffness kt, step dt; mu from FS, FD, DC.
void coulomb_return(double ft[3], const double n[3], double fn, const double vt[3], double kt, double dt,
                    double fs, double fd, double dc);

// Decode a name passed as character codes (nrows, L) int64.
std::vector<std::string> decode_names(const FieldMap& f, const std::string& field, int64_t rows);

}  // namespace pedcert
