// Selective mass scaling, like LS-DYNA's DT2MS < 0: an element whose scaled step
// tssfac * dt_e falls below the target gets just enough mass that it reaches the target.
// The added mass goes to the element's nodes in equal shares and is tracked apart
// (State::node_mass_added), so gravity and kinetic energy see only the physical mass.
#pragma once
#include <cstdint>

namespace pedcert {

struct State;

// dt_phys: the element's step with its physical mass (ms). m_phys: its physical mass (kg).
// m_added: mass already added to this element (kg, updated). nodes: its `nn` distinct nodes.
// Returns the element's step with the added mass (ms).
double scale_element_mass_general(double dt_phys, double m_phys, double& m_added, double tssfac, double target,
                                  const int64_t* nodes, int nn, State& s);

// Called for every element and step: the common case (no mass added, step above the target) is
// decided inline, with the same result as the general function.
inline double scale_element_mass(double dt_phys, double m_phys, double& m_added, double tssfac, double target,
                                 const int64_t* nodes, int nn, State& s) {
  if (m_added == 0.0 && (!(target > 0.0) || tssfac * dt_phys >= target)) return dt_phys;
  return scale_element_mass_general(dt_phys, m_phys, m_added, tssfac, target, nodes, nn, s);
}

}  // namespace pedcert
