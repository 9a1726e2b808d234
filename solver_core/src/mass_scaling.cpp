#include "pedcert/mass_scaling.hpp"

#include <cmath>

#include "pedcert/state.hpp"

namespace pedcert {

double scale_element_mass_general(double dt_phys, double m_phys, double& m_added, double tssfac, double target,
                                  const int64_t* nodes, int nn, State& s) {
  // The step scales with sqrt(mass): dt = dt_phys * sqrt((m + m_added) / m).
  // (Unscaled: (m + 0) / m is exactly 1, so the sqrt is skipped without changing a bit.)
  const double dt_now = m_added == 0.0 ? dt_phys : dt_phys * std::sqrt((m_phys + m_added) / m_phys);
  if (!(target > 0.0) || tssfac * dt_now >= target) return dt_now;
  const double r = target / (tssfac * dt_phys);
  const double need = m_phys * r * r - m_phys;  // total added mass the element needs
  const double extra = need - m_added;
  if (extra > 0.0) {
    m_added = need;
    for (int a = 0; a < nn; ++a) {
      if (s.node_body[nodes[a]] >= 0) continue;  // rigid-body nodes take no scaled mass
      s.node_mass[nodes[a]] += extra / nn;
      s.node_mass_added[nodes[a]] += extra / nn;
    }
  }
  return target / tssfac;
}

}  // namespace pedcert
