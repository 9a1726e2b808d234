// The whole time loop: steps until the end time, the termination channel, or a failure.
// Failures keep the history recorded so far and say what and when.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "pedcert/kernel.hpp"

#ifdef PEDCERT_OPENMP
#include <omp.h>
#endif

namespace pedcert {

std::atomic<bool> interrupt_requested{false};

static bool finite_state(const State& s, int64_t& bad_node) {
  for (size_t j = 0; j < s.node_x.size(); ++j)
    if (!std::isfinite(s.node_x[j]) || !std::isfinite(s.node_v[j])) {
      bad_node = int64_t(j / 3);
      return false;
    }
  return true;
}

static void fail(State& s, Status st, const std::string& what) {
  std::ostringstream o;
  o << what << " at t = " << s.time << " ms (step " << s.step << ")";
  s.status = st;
  s.message = o.str();
}

void run(const Model& m, State& s, const Progress& progress) {
#ifdef PEDCERT_OPENMP
  omp_set_num_threads(m.control.threads);
#endif
  using clock = std::chrono::steady_clock;
  auto last_report = clock::now();
  bool have_e0 = false;
  double e0 = 0.0;
  while (s.status == Status::ok) {
    // A relaxed load per step: no arithmetic changes, and a pending Ctrl-C stops within one step.
    if (interrupt_requested.load(std::memory_order_relaxed)) {
      fail(s, Status::error, "interrupted");
      break;
    }
    if (s.step >= m.control.max_steps) {
      fail(s, Status::error, "step limit control_max_steps reached");
      break;
    }
    try {
      step(m, s);  // sets Status::finished after sampling the final state
    } catch (const KernelError& e) {
      fail(s, Status::unstable, e.what());
      break;
    }
    // Cheap health checks every 64 steps: non-finite motion, time-step collapse.
    if ((s.step & 63) == 0) {
      int64_t bad = -1;
      if (!finite_state(s, bad)) {
        fail(s, Status::unstable, "non-finite position or velocity at node " + std::to_string(bad));
        break;
      }
      if (!have_e0) {  // first check: the state after 64 steps is the reference
        e0 = s.energy.total() - s.energy.external_work;
        have_e0 = true;
      }
      // Negative contact energy is energy the interfaces created, even when it balances the books.
      const double created =
          s.energy.total() - s.energy.external_work - e0 + std::max(0.0, -s.energy.contact);
      const double entered = std::max(std::abs(e0 + s.energy.external_work), std::abs(s.energy.external_work));
      if (m.control.energy_abort_ratio > 0.0 && created > m.control.energy_abort_floor &&
          created > m.control.energy_abort_ratio * entered) {
        std::ostringstream o;
        o << "energy balance broken: " << created << " J created against " << entered
          << " J put in (control_energy_abort_ratio " << m.control.energy_abort_ratio << ")";
        fail(s, Status::unstable, o.str());
        break;
      }
      if (s.dt < m.control.dt_abort_ratio * s.dt_first) {
        std::ostringstream o;
        o << "time step collapsed to " << s.dt << " ms (first step " << s.dt_first << " ms), set by "
          << controlling_element(m, s);
        fail(s, Status::unstable, o.str());
        break;
      }
      if (progress && (s.step & 1023) == 0) {
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_report).count() >= m.control.progress_every_s) {
          last_report = now;
          if (!progress(s.time, s.step)) {
            fail(s, Status::error, "cancelled by the caller");
            break;
          }
        }
      }
    }
  }
}

}  // namespace pedcert
